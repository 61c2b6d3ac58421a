#!/usr/bin/env bash
# msd_vacf.sh -- msd --vacf, the velocity autocorrelation, against values
# known in closed form.  TAP.
#
#   - grains at constant velocities: VACF(lag) = <|v_xy|^2> at every lag,
#     and the Green-Kubo column, half its integral, is <|v_xy|^2> lag / 2;
#   - velocities that flip sign every frame: VACF(m frames) = (-1)^m <|v|^2>;
#   - a real run: the FFT equals the direct sum, and VACF(0) equals the
#     granular temperature vdf measures (T_g = <v_x^2> + <v_y^2>, the same
#     average over grains and frames).
. "$(dirname "$0")/tap.bash"
tap_bin
tap_need "$BIN/msd" "$BIN/gframe" "$BIN/gransim" "$BIN/vdf" "$BIN/mksubstrate"
tap_tmp msd_vacf

# 3 grains, 50 frames 0.1 s apart: positions follow the velocities
awk 'BEGIN { print "# L = 10"; print "# columns: t id x y z vx vy vz"
    split("1 -2 0.5", vx); split("0 1.5 -3", vy)
    for (k = 0; k < 50; k++) for (i = 1; i <= 3; i++) {
        t = 0.1 * k; printf "%.17g %d %.17g %.17g 0.3 %.17g %.17g 0\n", t, i - 1, 1 + vx[i] * t, 2 + vy[i] * t, vx[i], vy[i] } }' >const.txt
"$BIN/gframe" pack --encoding f64 -o const.gfr const.txt 2>/dev/null
"$BIN/msd" --vacf --max-lag 2 const.gfr >const.vacf 2>err.txt
s=$?
# <|v|^2> = (1 + 4 + 0.25 + 0 + 2.25 + 9) / 3 = 16.5 / 3 = 5.5
awk -v s=$s '!/^#/ { n++; if (($2 - 5.5)^2 > 1e-24 || ($5 - 2.75 * $1)^2 > 1e-24) bad++ } END { exit !(s == 0 && n == 21 && !bad) }' const.vacf
ok $? "constant velocities: VACF = <|v|^2> = 5.5 at lags 0 .. 2 s (21 lags), Green-Kubo column 5.5 lag / 2 (status $s)"

awk 'BEGIN { print "# L = 10"; print "# columns: t id x y z vx vy vz"
    for (k = 0; k < 40; k++) for (i = 0; i < 2; i++) { s = (k % 2 ? -1 : 1) * (i + 1)
        printf "%.17g %d %.17g 3 0.3 %.17g %.17g 0\n", 0.1 * k, i, 1 + (k % 2 ? 0.1 : 0), s, 2 * s } }' >flip.txt
"$BIN/gframe" pack --encoding f64 -o flip.gfr flip.txt 2>/dev/null
"$BIN/msd" --vacf --max-lag 1 flip.gfr >flip.vacf 2>/dev/null
# <|v|^2> = (1 + 4 + 4 + 16) / 2 = 12.5
awk '!/^#/ { m = n++; want = (m % 2 ? -12.5 : 12.5); if (($2 - want)^2 > 1e-24) bad++ } END { exit !(n == 11 && !bad) }' flip.vacf
ok $? "velocities flipping every frame: VACF(m) = (-1)^m x 12.5 at m = 0 .. 10"

"$BIN/mksubstrate" --L 4 --n 256 --seed 3 -q -o sub.gfr 2>/dev/null
"$BIN/gransim" --L 4 --n 16 --substrate sub.gfr --transient 0.1 --time 1 --every 0.01 -q -o run.gfr 2>/dev/null
"$BIN/msd" --vacf --max-lag 0.5 run.gfr >fft.vacf 2>/dev/null && "$BIN/msd" --vacf --direct --max-lag 0.5 run.gfr >direct.vacf 2>/dev/null
s=$?
paste <(grep -v '^#' fft.vacf) <(grep -v '^#' direct.vacf) |
    awk -v s=$s '{ n++; if (n == 1) c0 = $2; d = $2 - $7; if (d < 0) d = -d; if (d > 1e-12 * c0) bad++ } END { exit !(s == 0 && n == 51 && !bad) }'
# (lags 0 .. 0.5 s: the lag named 0.5 s, 50 frames, is stored as 0.5000175 s
# and taken, as a window's bound takes the frame it names; the tolerance:
# FFT rounding of sums of 101 products, relative to VACF(0))
ok $? "a run of 16 grains: the FFT VACF equals the direct sum at 51 lags (within 1e-12 of VACF(0); status $s)"
tg=$("$BIN/vdf" run.gfr 2>/dev/null | awk '/^# Tg:/ { print $3 }')
c0=$(awk '!/^#/ { print $2; exit }' fft.vacf)
awk -v a="$c0" -v b="$tg" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(b > 0 && d <= 1e-12 * b) }'
ok $? "VACF(0) = $c0 equals T_g = $tg from vdf (relative 1e-12)"

"$BIN/msd" --vacf --stream run.gfr >/dev/null 2>err.txt
s=$?
[ $s -eq 2 ] && grep -q '^msd: .*--vacf.*--stream' err.txt
ok $? "--vacf with --stream is refused with exit 2 (status $s)"
finish
