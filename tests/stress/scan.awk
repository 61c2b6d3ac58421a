# scan.awk -- one pass over the text of gframe dump (columns t id x y z vx vy
# vz [wx wy wz]), prepended with model.awk.  Set A (drive amplitude, cm),
# GAP (cm) and XIB (the overlap allowed, cm) with -v.  Counts words that are
# not finite numbers (nan, inf, junk), the grains whose height above the
# floor h = z - A sin(2 pi f t) leaves [sigma/2 - XIB, GAP - sigma/2 + XIB]
# (the plates, less what a contact may overlap), and reports the extremes:
#   frames N values N bad N out N hmin H hmax H vmax V wmax W
BEGIN { model_init(); hmin = 1e300; hmax = -1e300; vmax = 0; wmax = 0; frames = 0; last = ""; lo = RADIUS - XIB; hi = GAP - RADIUS + XIB }
/^#/ { next }
{
    for (c = 1; c <= NF; c++) { values++; if ($c !~ /^[-+]?([0-9]+\.?[0-9]*|\.[0-9]+)([eE][-+]?[0-9]+)?$/) bad++ }
    if ($1 != last) { frames++; last = $1 }
    h = $5 - zfloor(A, $1)
    if (h < hmin) hmin = h
    if (h > hmax) hmax = h
    if (h < lo || h > hi) out++
    v = sqrt($6 * $6 + $7 * $7 + $8 * $8); if (v > vmax) vmax = v
    if (NF >= 11) { w = sqrt($9 * $9 + $10 * $10 + $11 * $11); if (w > wmax) wmax = w }
}
END { printf "frames %d values %d bad %d out %d hmin %.6g hmax %.6g vmax %.6g wmax %.6g\n", frames, values, bad + 0, out + 0, hmin, hmax, vmax, wmax }
