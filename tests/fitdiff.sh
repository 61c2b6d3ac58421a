#!/usr/bin/env bash
# fitdiff.sh -- fitdiff on msd tables made here by awk, where every expected
# value has a closed form:
#  - MSD = 4 D t exactly with stderr = f MSD: D to rounding, its formal
#    error f D / sqrt(n) (sum of w t^2 = n / (4 f D)^2), slope 1, chi2 0;
#  - MSD = 4 D t + c with a constant stderr s, --intercept: D and c to
#    rounding, D's error s / (4 sqrt(sum (t - mean t)^2)), the log-log slope
#    equal to awk's least-squares slope of log MSD on log t, and a warning
#    because that slope is far from 1;
#  - stderr zero or missing: an unweighted fit, said so;
#  - several files: realisations averaged, D's error from the spread of
#    their fits (exact lines: sd of the D_k / sqrt(R)); --per-grain: from
#    the spread of the grains' fits;
#  - windows of fewer than 3 points refused (exit 1); malformed tables
#    refused with FILE:LINE; usage errors exit 2.
# Numbers are compared with a relative tolerance of 1e-12 (rounding of sums
# over at most 100 rows; awk computes in doubles too).  TAP for prove.

. "$(dirname "$0")/tap.bash"
tap_bin
F=$BIN/fitdiff
if [ ! -x "$F" ]; then
    echo "Bail out! no $F: build it with make, or set GRANULAR_BIN"
    exit 1
fi
tap_tmp fitdiff

# value KEY FILE: the number of a "# KEY: value" line
value() { sed -n "s/^# $1: \([^ ]*\).*/\1/p" "$2" | head -1; }
# close A B [TOL]: |A - B| <= TOL max(|B|, tiny)
close() { awk -v a="$1" -v b="$2" -v t="${3:-1e-12}" 'BEGIN { d = a - b; if (d < 0) d = -d; m = b < 0 ? -b : b; if (m < 1e-300) m = 1e-300; exit !(d <= t * m) }'; }

# ---- MSD = 4 D t exactly ------------------------------------------------------
# 100 lags t = 0.01 .. 1 s, D = 0.37, stderr 2 % of the MSD
awk 'BEGIN { print "# a hand-made msd table"; print "# columns: lag[s] msd[cm^2] stderr[cm^2] samples";
             for (k = 1; k <= 100; k++) { t = k * 0.01; m = 4 * 0.37 * t; printf "%.17g %.17g %.17g %d\n", t, m, 0.02 * m, 1000 - k } }' >exact.txt
"$F" exact.txt >fit.txt 2>err.txt
ok $? "fitdiff on MSD = 4 D t exactly"
D=$(value D fit.txt)
close "$D" 0.37
ok $? "D = $D: 0.37 to rounding"
close "$(value D-formal-stderr fit.txt)" "$(awk 'BEGIN { printf "%.17g", 0.02 * 0.37 / sqrt(100) }')" 1e-9
ok $? "formal error $(value D-formal-stderr fit.txt) = f D / sqrt(n) = 0.02 x 0.37 / 10"
close "$(value slope fit.txt)" 1
ok $? "log-log slope $(value slope fit.txt) is 1"
awk -v c="$(value chi2-reduced fit.txt)" 'BEGIN { exit !(c < 1e-20) }'
ok $? "chi2-reduced $(value chi2-reduced fit.txt) is 0"
[ "$(value points fit.txt)" = 100 ] && [ "$(sed -n 's/^# window: //p' fit.txt)" = "0.01 1" ]
ok $? "points 100, window 0.01 1"
grep -q 'formal least-squares error' err.txt
ok $? "a note says the formal error ignores the correlation between lags"
row=$(grep -v '^#' fit.txt)
[ "$(echo "$row" | wc -l)" = 1 ] && [ "$(echo "$row" | awk '{ print NF }')" = 9 ] && [ "$(echo "$row" | awk '{ print $1 }')" = "$D" ]
ok $? "one data row of 9 columns, D first"
grep -q '^# columns: D\[cm^2/s\] D_stderr\[cm^2/s\] intercept\[cm^2\]' fit.txt
ok $? "the columns are named with units"

"$F" --from 0.2 --to 0.5 exact.txt >w.txt 2>/dev/null
[ "$(value points w.txt)" = 31 ] && [ "$(sed -n 's/^# window: //p' w.txt)" = "0.20000000000000001 0.5" ]
ok $? "--from 0.2 --to 0.5 holds 31 points, both ends included"
close "$(value D w.txt)" 0.37
ok $? "... D still 0.37"

"$F" --intercept exact.txt >wi.txt 2>/dev/null
close "$(value D wi.txt)" 0.37 1e-11 && awk -v c="$(value intercept wi.txt)" 'BEGIN { exit !(c < 1e-13 && c > -1e-13) }'
ok $? "--intercept on MSD = 4 D t: D $(value D wi.txt), intercept $(value intercept wi.txt) = 0 to rounding"

# ---- MSD = 4 D t + c, constant errors -------------------------------------------
awk 'BEGIN { for (k = 1; k <= 100; k++) { t = k * 0.01; printf "%.17g %.17g %.17g\n", t, 4 * 0.21 * t + 0.05, 0.01 } }' >inter.txt
"$F" --intercept inter.txt >fi.txt 2>err.txt
ok $? "fitdiff --intercept on MSD = 4 D t + c"
close "$(value D fi.txt)" 0.21 1e-12
ok $? "D = $(value D fi.txt): 0.21 to rounding"
close "$(value intercept fi.txt)" 0.05 1e-12
ok $? "intercept = $(value intercept fi.txt): 0.05 to rounding"
want=$(awk 'BEGIN { for (k = 1; k <= 100; k++) { t = k * 0.01; s += t; } m = s / 100; for (k = 1; k <= 100; k++) { t = k * 0.01; q += (t - m)^2 } printf "%.17g", 0.01 / (4 * sqrt(q)) }')
close "$(value D-formal-stderr fi.txt)" "$want" 1e-9
ok $? "D's formal error $(value D-formal-stderr fi.txt) = s / (4 sqrt(sum (t - mean t)^2)) = $want"
slope=$(awk '{ x = log($1); y = log($2); n++; sx += x; sy += y; sxx += x * x; sxy += x * y }
             END { printf "%.17g", (n * sxy - sx * sy) / (n * sxx - sx * sx) }' inter.txt)
close "$(value slope fi.txt)" "$slope" 1e-9
ok $? "log-log slope $(value slope fi.txt) = awk's $slope"
grep -q 'slope over the window is' err.txt
ok $? "warns on stderr that the slope is far from 1"
"$F" --intercept --slope-tolerance 0.5 inter.txt >/dev/null 2>err.txt
! grep -q 'slope over the window' err.txt
ok $? "... not with --slope-tolerance 0.5"

# ---- weights missing ----------------------------------------------------------
awk '{ print $1, $2, 0, 5 }' exact.txt >zero.txt
"$F" zero.txt >fz.txt 2>err.txt
ok $? "stderr column of zeros: runs"
grep -q 'unweighted' err.txt && grep -q '^# weights: none' fz.txt
ok $? "... an unweighted fit, said on stderr and in the table"
close "$(value D fz.txt)" 0.37 && [ "$(value chi2-reduced fz.txt)" = nan ]
ok $? "... D 0.37, chi2-reduced nan"
awk '!/^#/ { print $1, $2 }' exact.txt | "$F" >f2.txt 2>err.txt
ok $? "two columns (no stderr) from a pipe"
grep -q 'no stderr column' err.txt && close "$(value D f2.txt)" 0.37
ok $? "... unweighted, D 0.37"

# ---- realisations and grains ------------------------------------------------------
for d in 0.3 0.4 0.5; do
    awk -v D=$d 'BEGIN { for (k = 1; k <= 50; k++) { t = k * 0.02; m = 4 * D * t; printf "%.17g %.17g %.17g\n", t, m, 0.05 * m } }' >r$d.txt
done
"$F" r0.3.txt r0.4.txt r0.5.txt >fr.txt 2>/dev/null
ok $? "fitdiff on 3 realisations"
close "$(value D fr.txt)" 0.4 1e-12
ok $? "D = $(value D fr.txt): the mean 0.4"
close "$(value D-stderr fr.txt)" "$(awk 'BEGIN { printf "%.17g", 0.1 / sqrt(3) }')" 1e-9
ok $? "D-stderr $(value D-stderr fr.txt) = sd(0.3, 0.4, 0.5) / sqrt(3)"
[ "$(value realisations fr.txt)" = 3 ] && [ "$(grep -c '^# input realisation:' fr.txt)" = 3 ]
ok $? "# realisations: 3, each input named"
awk 'NR % 2' r0.4.txt >odd.txt
"$F" r0.3.txt odd.txt >/dev/null 2>err.txt
[ $? = 1 ] && grep -q 'share their lags' err.txt
ok $? "realisations with other lags are refused"

# a per-grain table: 4 grains with D = 0.2, 0.3, 0.5, 0.6, and the table of their mean
awk 'BEGIN { for (k = 1; k <= 40; k++) { t = k * 0.05; printf "%.17g", t; split("0.2 0.3 0.5 0.6", D, " ");
             for (i = 1; i <= 4; i++) printf " %.17g", 4 * D[i] * t; printf "\n" } }' >pg.txt
awk '{ m = ($2 + $3 + $4 + $5) / 4; printf "%.17g %.17g %.17g\n", $1, m, 0.1 * m }' pg.txt >pgm.txt
"$F" --per-grain pg.txt pgm.txt >fp.txt 2>err.txt
ok $? "fitdiff --per-grain"
close "$(value D fp.txt)" 0.4 1e-12 &&
    close "$(value D-stderr fp.txt)" "$(awk 'BEGIN { m = 0.4; s = (0.2-m)^2 + (0.3-m)^2 + (0.5-m)^2 + (0.6-m)^2; printf "%.17g", sqrt(s / 3 / 4) }')" 1e-9
ok $? "D $(value D fp.txt), D-stderr $(value D-stderr fp.txt) = sd of the 4 grains' D / 2"
! grep -q 'formal' err.txt && grep -q 'spread of the fits of the 4 grains' fp.txt
ok $? "... named as the spread between grains, without the formal-error note"
"$F" --per-grain pg.txt r0.3.txt >/dev/null 2>err.txt
[ $? = 1 ] && grep -q 'not all in it\|not the per-grain table' err.txt
ok $? "a per-grain table with other lags is refused"

# ---- refusals -----------------------------------------------------------------
"$F" --from 0.1 --to 0.11 exact.txt >/dev/null 2>err.txt
[ $? = 1 ] && grep -q 'holds 2 points' err.txt && grep -q 'at least 3' err.txt
ok $? "a 2-point window is refused (exit 1): $(cat err.txt)"
"$F" --from 0.1 --to 0.1 exact.txt >/dev/null 2>err.txt
[ $? = 1 ] && grep -q 'holds 1 point' err.txt
ok $? "a 1-point window is refused"
"$F" --from 5 exact.txt >/dev/null 2>err.txt
[ $? = 1 ]
ok $? "an empty window is refused"
printf '0.1 0.4 0.01\n0.2 abc 0.01\n' >bad.txt
"$F" bad.txt >/dev/null 2>err.txt
[ $? = 1 ] && grep -q "bad.txt:2: 'abc' is not a number" err.txt
ok $? "a bad number: FILE:LINE in the message ($(cat err.txt))"
printf '# h\n0.1 0.4 0.01\n0.2 0.8\n' >bad.txt
"$F" bad.txt >/dev/null 2>err.txt
[ $? = 1 ] && grep -q "bad.txt:3: 2 columns where line 2 has 3" err.txt
ok $? "a short row: FILE:LINE ($(cat err.txt))"
printf '0.1 0.4 0.01\n0.3 0.8 0.01\n0.2 1.2 0.01\n' >bad.txt
"$F" bad.txt >/dev/null 2>err.txt
[ $? = 1 ] && grep -q "bad.txt:3: .*lags must increase" err.txt
ok $? "lags that go back: refused ($(cat err.txt))"
printf '0.1 0.4 0.01x\n' >bad.txt
"$F" bad.txt >/dev/null 2>err.txt
[ $? = 1 ] && grep -q "not a number" err.txt
ok $? "trailing junk on a number: refused"
printf '# only a header\n' >bad.txt
"$F" bad.txt >/dev/null 2>err.txt
[ $? = 1 ] && grep -q "no data rows" err.txt
ok $? "no data rows: refused"
printf '0.1 0.4 -0.01\n0.2 0.8 0.01\n0.3 1.2 0.01\n' >bad.txt
"$F" bad.txt >/dev/null 2>err.txt
[ $? = 1 ] && grep -q "bad.txt:1: stderr" err.txt
ok $? "a negative stderr: refused"
"$F" nosuch.txt >/dev/null 2>err.txt
[ $? = 1 ] && grep -q "nosuch.txt: No such file" err.txt
ok $? "a missing file: exit 1 with strerror"
"$F" --from 2 --to 1 exact.txt >/dev/null 2>&1
[ $? = 2 ]
ok $? "--from after --to: usage error (2)"
"$F" --bogus exact.txt >/dev/null 2>&1
[ $? = 2 ]
ok $? "unknown option: usage error (2)"
"$F" --per-grain pg.txt r0.3.txt r0.4.txt >/dev/null 2>&1
[ $? = 2 ]
ok $? "--per-grain with several tables: usage error (2)"
"$F" -o out.txt exact.txt 2>/dev/null && [ "$(value D out.txt)" = "$D" ] && [ -z "$(ls | grep tmp)" ]
ok $? "-o FILE writes the table, no temporary left"

finish
