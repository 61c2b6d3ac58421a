# flips.awk -- chatter, counted from frames written at every step (gframe
# dump of one grain, f64: columns t id x y z vx vy vz wx wy wz), prepended
# with model.awk; set DT (the time step) and THR (cm/s^2) with -v.
# The step moves x(k+1) = x(k) + v(k) dt + a(k) dt^2/2, so the frames give
# the acceleration of every step exactly, a(k) = 2 (x(k+1) - x(k) - v(k) dt)
# / dt^2, to rounding: 2 ulp(x)/dt^2 = 2e-3 cm/s^2 at x ~ 2 cm.  A flip is a
# change of sign of a horizontal component between consecutive steps, both
# values beyond THR.  Also counted: sign changes of the slip on a flat floor,
# u = (vx - R wy, vy + R wx), and of the spin components, both beyond 1e-9.
# Prints "steps N force F slip U spin S".
function flip(a, b, thr) { return a * b < 0 && absv(a) > thr && absv(b) > thr }
BEGIN { model_init(); k = 0 }
{ x[k] = $3; y[k] = $4; vx[k] = $6; vy[k] = $7; wx[k] = $9; wy[k] = $10; wz[k] = $11; k++ }
END {
    for (i = 0; i + 1 < k; i++) { ax[i] = 2 * (x[i + 1] - x[i] - vx[i] * DT) / (DT * DT); ay[i] = 2 * (y[i + 1] - y[i] - vy[i] * DT) / (DT * DT) }
    for (i = 1; i + 1 < k; i++) {
        fa += flip(ax[i - 1], ax[i], THR) || flip(ay[i - 1], ay[i], THR)
        fu += flip(vx[i - 1] - RADIUS * wy[i - 1], vx[i] - RADIUS * wy[i], 1e-9) || flip(vy[i - 1] + RADIUS * wx[i - 1], vy[i] + RADIUS * wx[i], 1e-9)
        fw += flip(wx[i - 1], wx[i], 1e-9) || flip(wy[i - 1], wy[i], 1e-9) || flip(wz[i - 1], wz[i], 1e-9)
    }
    printf "steps %d force %d slip %d spin %d\n", k - 1, fa, fu, fw
}
