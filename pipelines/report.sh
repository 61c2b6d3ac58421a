#!/bin/sh
# report.sh -- the paper's findings checked against the pipeline's data,
# under one plate-friction law or several side by side: for each finding of
# the paper (doc/model.md, "What the paper reports") and each of its
# sub-claims, what the paper says, what we measured with its error, and a
# verdict by a criterion stated in the report.  Generated; never edited by
# hand.
#
#   PRESET=... L=... (the preset, from the Makefile) sh report.sh LAW=OUT [LAW=OUT ...]
#
# OUT is a sweep's output folder (tables/ and figs/ made by make all).
# Errors are standard errors from the spread between realisations.  A is
# "above" B when A - B > 2 sqrt(sA^2 + sB^2), "equal" when |A - B| <= that.
set -eu
: "${PRESET:?}" "${L:?}" "${REALISATIONS:?}" "${TRANSIENT:?}" "${TIME:?}" "${NS:?}" "${GAMMAS:?}" "${ENS:?}"
: "${SIGMA:=0.44}" "${FIT_FROM:?}" "${FIT_TO:?}" "${TAIL_RANGES:=}" "${LONG_POINTS:=}" "${BIG_POINTS:=}"
: "${EINSTEIN_FITS:=}" "${LONG_TIME:=}" "${BIG_L:=}" "${PHI_MID_N:=}" "${LONG_REALISATIONS:=}" "${BIG_NS:=}"

# std_point P: the standard point a check's point is compared with: a long
# run's (G-e-n-tT) is G-e-n; the larger box's (G-e-n-LX) has N scaled with
# the area, so its standard point takes the N of NS at the place its N has
# in BIG_NS (the same phi)
std_point() {
    case $1 in
    *-t*) echo "${1%-t*}" ;;
    *-L*)
        core=${1%-L*}
        echo "${core%-n*}-n$(echo "$NS" | awk -v big="$BIG_NS" -v n="${core##*-n}" '{ k = split(big, b, " "); for (i = 1; i <= k; i++) if (b[i] == n) print $i }')"
        ;;
    *) echo "$1" ;;
    esac
}
[ $# -ge 1 ] || { echo "report.sh: give LAW=OUT for each sweep" >&2; exit 2; }
LAWS="" NL=0
for a in "$@"; do
    law=${a%%=*} out=${a#*=}
    [ -d "$out/tables" ] || { echo "report.sh: $out/tables: no such folder (make the sweep first)" >&2; exit 1; }
    NL=$((NL + 1))
    eval "OUT_$NL=\$out LAW_$NL=\$law"
    LAWS="$LAWS $law"
done
set -- $NS
NLOW=$1 NMID=$2 N3=$3 N4=$4 NHIGH=$5
set -- $GAMMAS
GA1=$1 GA2=$2
nreal=$(echo $REALISATIONS | wc -w)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

# law_words LAW: a law's name in words: contact or centre, with -rollX for
# rolling resistance X (make MU_ROLL=X)
law_words() {
    case $1 in
    *-roll*) echo "plate friction on the ${1%%-roll*} velocity, rolling resistance ${1##*-roll}" ;;
    *) echo "plate friction on the $1 velocity" ;;
    esac
}

# ---- reading the tables -------------------------------------------------------
# val KEY FILE: the first number of a '# KEY: value' line (empty if none)
val() { awk -v k="# $1:" 'index($0, k) == 1 { print $3; exit }' "$2" 2>/dev/null; }
# ve KEY FILE: "value stderr" of '# KEY:' and '# KEY-stderr:'
ve() { echo "$(val "$1" "$2") $(val "$1-stderr" "$2")"; }
D() { ve D "$T/D-$1.txt"; }
TG() { ve Tg "$T/vdf-$1.txt"; }
# peak P: P(0) over the Gaussian's, and its error, from the VDF's bin at c = 0
peak() { awk '!/^#/ && $1 * $1 < 1e-12 { printf "%.6g %.3g\n", $4 / $8, $7 / $8; exit }' "$T/vdf-$1.txt"; }
# tv P: distance from the Gaussian, (1/2) sum |P - G| dc (0 for a Gaussian,
# 1 at most), and its error with the bins' errors taken as independent
tv() { awk '/^# bin:/ { w = $3 } !/^#/ { d = $4 - $8; s += (d < 0 ? -d : d); v += $7 * $7 } END { printf "%.4f %.4f\n", 0.5 * s * w, 0.5 * sqrt(v) * w }' "$T/vdf-$1.txt"; }
slopes() { echo "$(ve slope-mid "$1") $(ve slope-outer "$1")"; }
gcont() { awk '/^# g-contact:/ { print $3, $4; exit }' "$T/rdf-$1.txt"; }
phi() { awk -v n="$1" -v L="${2:-$L}" -v s="$SIGMA" 'BEGIN { printf "%.2f", n * 3.14159265358979 * s * s / (4 * L * L) }'; }

# ---- arithmetic on "value error" pairs ------------------------------------------
# above A SA B SB: 1 when A - B > 2 sqrt(SA^2 + SB^2)
above() { awk -v a="$1" -v sa="$2" -v b="$3" -v sb="$4" 'BEGIN { print (a != "" && b != "" && a - b > 2 * sqrt(sa * sa + sb * sb)) ? 1 : 0 }'; }
# z A SA B SB: (A - B) / sqrt(SA^2 + SB^2)
z() { awk -v a="$1" -v sa="$2" -v b="$3" -v sb="$4" 'BEGIN { s = sqrt(sa * sa + sb * sb); printf "%+.1f", (s > 0 ? (a - b) / s : 0) }'; }
# ratio A SA B SB: "A/B error"
ratio() { awk -v a="$1" -v sa="$2" -v b="$3" -v sb="$4" 'BEGIN { r = a / b; printf "%.3f %.3f\n", r, r * sqrt((sa / a)^2 + (sb / b)^2) }'; }
# pm V E: "V ± E" with the digits the error allows
pm() { awk -v v="$1" -v e="$2" 'BEGIN { if (e == "" || e + 0 <= 0) { printf "%.4g", v; exit }
    d = -int(log(e) / log(10) - 1.5); if (d < 0) d = 0; if (d > 8) d = 8; printf "%.*f ± %.*f", d, v, d, e }'; }
yes_no() { if [ "$1" = 1 ]; then echo "**yes**"; else echo "no"; fi; }

# ---- per law: one line "MEASURED|VERDICT" for a finding, by function --------------
# Each fN_x function reads the tables of $T (one law) and prints the cell
# text and 1 or 0.

f2() { # one grain's excursion (a single sample, as the paper's figure) and the ensemble MSD at the fit's end
    awk 'BEGIN { b = 0 } /^#/ { next } NF == 0 { if (n) b++; n = 0; next }
         { if (!n) { x0[b] = $1; y0[b] = $2 } d = ($1 - x0[b])^2 + ($2 - y0[b])^2; if (d > m[b]) m[b] = d; n++ }
         END { printf "%.1f %.1f\n", sqrt(m[0]), sqrt(m[1]) }' "$F/fig2.dat" >"$tmp/f2"
    read -r r1 r036 <"$tmp/f2"
    set -- $(awk -v t="$FIT_TO" '!/^#/ && $1 <= t * 1.0001 { v = $2; e = $3 } END { print v, e }' "$T/msd-G$GA1-e0.36-n$NLOW.txt") \
        $(awk -v t="$FIT_TO" '!/^#/ && $1 <= t * 1.0001 { v = $2; e = $3 } END { print v, e }' "$T/msd-G$GA1-e1.0-n$NLOW.txt")
    echo "grain 0 strays $r036 cm (e_n 0.36) vs $r1 cm (e_n 1); MSD($FIT_TO s) $(pm $1 $2) vs $(pm $3 $4) cm²|$(above $1 $2 $3 $4)"
}
f3a() { k=0 tot=0 txt=""
    for g in $GAMMAS; do for e in $ENS; do
        set -- $(D G$g-e$e-n$NLOW) $(D G$g-e$e-n$NHIGH)
        tot=$((tot + 1)); k=$((k + $(above $1 $2 $3 $4)))
    done; done
    echo "D(φ $(phi $NLOW)) above D(φ $(phi $NHIGH)) for $k of $tot (Γ, e_n)|$([ $k -eq $tot ] && echo 1 || echo 0)"; }
f3b() { g=$1
    set -- $(D G$g-e0.36-n$NLOW) $(D G$g-e1.0-n$NLOW)
    r=$(ratio $1 $2 $3 $4)
    echo "D(0.36)/D(1) = $(pm $r) ($(z $1 $2 $3 $4) SE)|$(above $1 $2 $3 $4)"; }
f3c() { set -- $(D G$GA1-e0.36-n$NLOW) $(D G$GA1-e1.0-n$NLOW); set -- $(ratio $1 $2 $3 $4)
    a=$1 sa=$2
    set -- $(D G$GA2-e0.36-n$NLOW) $(D G$GA2-e1.0-n$NLOW); set -- $(ratio $1 $2 $3 $4)
    echo "ratio $(pm $a $sa) at Γ $GA1 against $(pm $1 $2) at Γ $GA2|$(above $a $sa $1 $2)"; }
f3d() { k=0 txt=""
    for g in $GAMMAS; do
        set -- $(D G$g-e1.0-n$NHIGH) $(D G$g-e0.36-n$NHIGH)
        txt="$txt Γ $g: D(1) $(pm $1 $2), D(0.36) $(pm $3 $4);"
        k=$((k + $(above $1 $2 $3 $4)))
    done
    txt=${txt# }
    echo "${txt%;}|$([ $k -ge 1 ] && echo 1 || echo 0)"; }
f4a() { k=0 tot=0
    for e in $ENS; do for n in $NS; do
        set -- $(TG G$GA2-e$e-n$n) $(TG G$GA1-e$e-n$n)
        tot=$((tot + 1)); k=$((k + $(above $1 $2 $3 $4)))
    done; done
    echo "T_g(Γ $GA2) above T_g(Γ $GA1) for $k of $tot (e_n, φ)|$([ $k -eq $tot ] && echo 1 || echo 0)"; }
f4b() { k=0 tot=0
    for g in $GAMMAS; do for n in $NS; do
        set -- $(TG G$g-e1.0-n$n) $(TG G$g-e0.66-n$n) $(TG G$g-e0.36-n$n)
        tot=$((tot + 1))
        [ "$(above $1 $2 $3 $4)$(above $3 $4 $5 $6)" = 11 ] && k=$((k + 1))
    done; done
    echo "T_g(1) > T_g(0.66) > T_g(0.36) for $k of $tot (Γ, φ)|$([ $k -eq $tot ] && echo 1 || echo 0)"; }
# tslope E: the weighted least-squares slope dT_g/dphi and its error, per Gamma: "g slope err"
tslope() { for g in $GAMMAS; do
        for n in $NS; do echo "$(phi $n) $(TG G$g-e$1-n$n)"; done |
            awk -v g=$g '{ w = 1 / ($3 * $3); sw += w; sx += w * $1; sy += w * $2; sxx += w * $1 * $1; sxy += w * $1 * $2; t[NR] = $2 }
                END { d = sw * sxx - sx * sx; b = (sw * sxy - sx * sy) / d; printf "%s %.4g %.3g %.3f\n", g, b, sqrt(sw / d), (t[NR] - t[1]) / t[1] }'
    done; }
f4c() { want=$1 e=$2 k=0 txt=""
    tslope $e >"$tmp/ts"
    while read -r g b sb rel; do
        txt="$txt Γ $g: $(pm $b $sb) cm²/s² per unit φ ($(awk -v r=$rel 'BEGIN { printf "%+.0f", 100 * r }') % from φ $(phi $NLOW) to $(phi $NHIGH));"
        if [ "$want" = up ]; then k=$((k + $(above $b $sb 0 0))); else k=$((k + $(above 0 0 $b $sb))); fi
    done <"$tmp/ts"
    echo "dT_g/dφ:${txt%;}|$([ $k -eq 2 ] && echo 1 || echo 0)"; }
f5a() { k=0 tot=0 lo=99 hi=0
    for g in $GAMMAS; do for e in $ENS; do
        [ "$g" = "$GA1" ] && [ "$e" = 0.36 ] && continue
        for n in $NS; do
            set -- $(peak G$g-e$e-n$n)
            tot=$((tot + 1))
            [ "$(awk -v r=$1 -v s=$2 'BEGIN { print (r - 1 > 2 * s && r > 1.2) }')" = 1 ] && k=$((k + 1))
            lo=$(awk -v a=$lo -v b=$1 'BEGIN { printf "%.2f", (b < a ? b : a) }'); hi=$(awk -v a=$hi -v b=$1 'BEGIN { printf "%.2f", (b > a ? b : a) }')
        done
    done; done
    echo "P(0)/P_G(0) above 1.2 (and 1 + 2 SE) at $k of $tot points; range $lo-$hi|$([ $k -eq $tot ] && echo 1 || echo 0)"; }
f5b() { k=0 txt=""
    for n in $NS; do set -- $(peak G$GA1-e0.36-n$n); txt="$txt $(printf '%.2f' $1)"
        [ "$(awk -v r=$1 'BEGIN { print (r > 0.9 && r < 1.1) }')" = 1 ] && k=$((k + 1)); done
    echo "P(0)/P_G(0) at φ $(phi $NLOW)-$(phi $NHIGH):$txt|$([ $k -eq 5 ] && echo 1 || echo 0)"; }
f6a() { k=0 txt=""
    for e in 0.66 1.0; do
        set -- $(peak G$GA1-e$e-n$NMID) $(peak G$GA1-e$e-n$NMID-mc0)
        txt="$txt e_n $e: $(pm $1 $2) → $(pm $3 $4);"
        [ "$(above $1 $2 $3 $4)$(awk -v r=$3 'BEGIN { print (r > 0.9 && r < 1.1) }')" = 11 ] && k=$((k + 1))
    done
    echo "P(0)/P_G(0), μ_c 0.25 → 0:${txt%;}|$([ $k -eq 2 ] && echo 1 || echo 0)"; }
f6b() { set -- $(tv G$GA1-e0.66-n$NMID-mc0) $(tv G$GA1-e0.36-n$NMID)
    echo "distance from the Gaussian $(pm $1 $2), against $(pm $3 $4) for Γ $GA1, e_n 0.36, φ $(phi $NMID) (the nearly Gaussian reference)|$(above $1 $2 $3 $4)"; }
f6c() { set -- $(tv G$GA1-e0.36-n$NMID-mc0) $(tv G$GA1-e0.66-n$NMID-mc0)
    echo "distance from the Gaussian $(pm $1 $2) (e_n 0.36) against $(pm $3 $4) (e_n 0.66)|$(above $1 $2 $3 $4)"; }
# tails_mean PREFIX POINTS...: the slopes of the tables PREFIX-POINT.txt
# ("tails" for the standard fit ranges, "tails-RANGE" for another) averaged
# over the points (phi): "mid smid outer souter", errors combined
tails_mean() { pre=$1; shift
    for p in "$@"; do slopes "$T/$pre-$p.txt"; done |
    awk '{ m += $1; vm += $2 * $2; o += $3; vo += $4 * $4; n++ } END { printf "%.6f %.3g %.6f %.3g\n", m / n, sqrt(vm) / n, o / n, sqrt(vo) / n }'; }
tails_range_mean() { r=$1; shift; tails_mean "tails-$(echo "$r" | tr : _)" "$@"; }
f78() { g=$1 e=$2 pmid=$3 pout=$4
    pts=""; for n in $NS; do pts="$pts G$g-e$e-n$n"; done
    set -- $(tails_mean tails $pts)
    main="mid $(pm $1 $2), outer $(pm $3 $4)"
    # the paper's number is reproduced when some fit range gives it within 2 SE
    okm=0 oko=0 mlo=9 mhi=-9 olo=9 ohi=-9
    for r in $TAIL_RANGES; do
        set -- $(tails_range_mean $r $pts)
        [ "$(awk -v a=$1 -v s=$2 -v p=$pmid 'BEGIN { d = a - p; print (d * d <= 4 * s * s + 0.0025) }')" = 1 ] && okm=1
        [ "$(awk -v a=$3 -v s=$4 -v p=$pout 'BEGIN { d = a - p; print (d * d <= 4 * s * s + 0.0025) }')" = 1 ] && oko=1
        mlo=$(awk -v a=$mlo -v b=$1 'BEGIN { print (b < a ? b : a) }'); mhi=$(awk -v a=$mhi -v b=$1 'BEGIN { print (b > a ? b : a) }')
        olo=$(awk -v a=$olo -v b=$3 'BEGIN { print (b < a ? b : a) }'); ohi=$(awk -v a=$ohi -v b=$3 'BEGIN { print (b > a ? b : a) }')
    done
    mlo=$(printf '%.3f' "$mlo") mhi=$(printf '%.3f' "$mhi") olo=$(printf '%.3f' "$olo") ohi=$(printf '%.3f' "$ohi")
    echo "$main (c 0.5-1.5, 1.5-3.5; over the fit ranges tried: mid $mlo to $mhi, outer $olo to $ohi)|$([ $okm$oko = 11 ] && echo 1 || echo 0)"; }
f9a() { k=0 txt=""
    for g in $GAMMAS; do
        set -- $(gcont G$g-e0.36-n$NHIGH) $(gcont G$g-e0.66-n$NHIGH) $(gcont G$g-e1.0-n$NHIGH)
        txt="$txt Γ $g: $(pm $1 $2), $(pm $3 $4), $(pm $5 $6);"
        [ "$(above $1 $2 $3 $4)$(above $3 $4 $5 $6)" = 11 ] && k=$((k + 1))
    done
    echo "g(σ) for e_n 0.36, 0.66, 1:${txt%;}|$([ $k -eq 2 ] && echo 1 || echo 0)"; }
f9b() { awk '!/^#/ && NF >= 3 && $1 >= 1 && $1 <= 4 { k = sprintf("%.4f", $1); if (FILENAME ~ /G'"$GA1"'-/) { a[k] = $2; sa[k] = $3 } else { b[k] = $2; sb[k] = $3 } }
        END { for (k in a) if (k in b) { s = sqrt(sa[k]^2 + sb[k]^2); d = a[k] - b[k]; if (d < 0) d = -d; n++; if (d > 2 * s) out++ }
              printf "%d %d\n", out, n }' "$T/rdf-G$GA1-e1.0-n$NHIGH.txt" "$T/rdf-G$GA2-e1.0-n$NHIGH.txt" >"$tmp/f9b"
    read -r out n <"$tmp/f9b"
    echo "$out of $n bins in 1-4 σ differ by more than 2 SE (5 % expected by chance)|$(awk -v o=$out -v n=$n 'BEGIN { print (o <= 0.1 * n) }')"; }
# peak_at R0 FILE: how many errors the highest bin within 0.08 sigma of R0 rises
# above the average of the bins 0.06 sigma either side of it
peak_at() { awk -v r0="$1" '!/^#/ && NF >= 3 { r[NR] = $1; g[NR] = $2; s[NR] = $3; n = NR }
    END { best = 0; for (i = 4; i <= n - 3; i++) if (r[i] > r0 - 0.08 && r[i] < r0 + 0.08) {
            side = (g[i - 3] + g[i + 3]) / 2; z = s[i] > 0 ? (g[i] - side) / s[i] : 0; if (z > best) best = z }
          printf "%.1f", best }' "$2"; }
f9c() { k=0 tot=0 worst=0
    for g in $GAMMAS; do for e in $ENS; do
        f=$T/rdf-G$g-e$e-n$NHIGH.txt
        for r0 in 1.4142 1.7321; do z=$(peak_at $r0 "$f"); tot=$((tot + 1))
            [ "$(awk -v z=$z 'BEGIN { print (z < 3) }')" = 1 ] && k=$((k + 1))
            worst=$(awk -v a=$worst -v b=$z 'BEGIN { print (b > a ? b : a) }'); done
    done; done
    echo "no bump of 3 SE at √2 or √3 in $k of $tot (curve, place); the largest $worst SE|$([ $k -eq $tot ] && echo 1 || echo 0)"; }
f9d() { z=$(peak_at 2.0 "$T/rdf-G$GA1-e0.36-n$NHIGH.txt")
    echo "bump near 2σ: $z SE above its sides|$(awk -v z=$z 'BEGIN { print (z >= 3) }')"; }
f10() { k=0 tot=0 txt=""
    for n in $NS; do
        [ "$(awk -v p=$(phi $n) 'BEGIN { print (p < 0.29) }')" = 1 ] || continue
        tot=$((tot + 1))
        set -- $(awk '!/^#/ && NF >= 3 && $1 >= 1 { if ($2 > m) { m = $2; r = $1; s = $3 } } END { printf "%.3f %.3f %.3f", r, m, s }' "$T/rdf-G$GA1-e1.0-n$n.txt") $(gcont G$GA1-e1.0-n$n)
        txt="$txt φ $(phi $n): max $(printf %.2f $2) at $1 σ, g(σ) $(printf %.2f $4);"
        [ "$(awk -v r=$1 'BEGIN { print (r > 1.1 && r < 1.4) }')$(above $2 $3 $4 $5)" = 11 ] && k=$((k + 1))
    done
    txt=${txt# }
    echo "${txt%;}|$([ $k -eq $tot ] && echo 1 || echo 0)"; }
# tailmean P [FILE]: mean of g - 1 over r >= 3 sigma, its error (the bins' errors
# taken as fully correlated: their mean, a conservative bound), and what the
# finite box alone predicts: sum_box rho' (g - 1) dA = 0 (every grain has
# exactly N - 1 others), so the excess within 3 sigma is missing elsewhere:
# -(rho' int_{r<3} (g - 1) dA) / (rho' A_far)
tailmean() { f=${2:-$T/rdf-$1.txt}
    awk '/^# L:/ { L = $3 } /^# sigma:/ { s = $3 } /^# bin:/ { w = $3 } /^# grains:/ { N = $3 }
        !/^#/ && NF >= 3 { if ($1 >= 3) { m += $2 - 1; e += $3; n++ } else near += ($2 - 1) * 2 * 3.14159265358979 * $1 * w }
        END { far = (L / s)^2 - 3.14159265358979 * 9; printf "%.5f %.5f %.5f\n", m / n, e / n, -near / far }' "$f"; }
f11a() { k=0 tot=0
    for e in 0.36 0.66; do for n in $NS; do set -- $(tailmean G$GA1-e$e-n$n); tot=$((tot + 1)); k=$((k + $(above 0 0 $1 $2))); done; done
    echo "below 1 beyond 2 SE for $k of $tot (e_n, φ)|$([ $k -eq $tot ] && echo 1 || echo 0)"; }
f11b() { for e in $ENS; do for n in $NS; do echo "$e $n $(tailmean G$GA1-e$e-n$n)"; done; done | sort -k3,3g | head -1 >"$tmp/f11b"
    read -r e n m s pr <"$tmp/f11b"
    echo "lowest: e_n $e, φ $(phi $n), $(pm $m $s)|$([ "$e$n" = "0.36$NLOW" ] && echo 1 || echo 0)"; }
f11c() { k=0 txt=""
    for n in $NS; do set -- $(tailmean G$GA1-e1.0-n$n); txt="$txt $(printf '%+.4f' $1)"
        [ "$(awk -v m=$1 -v s=$2 'BEGIN { print (m * m <= 4 * s * s) }')" = 1 ] && k=$((k + 1)); done
    echo "mean g - 1:$txt|$([ $k -eq 5 ] && echo 1 || echo 0)"; }

# ---- the table ------------------------------------------------------------------
# row ID "PAPER" FUNCTION ARGS...: one row, a measured cell and a verdict per law
row() { id=$1 paper=$2; shift 2
    line="| $id | $paper |"; any=0
    i=1
    while [ $i -le $NL ]; do
        eval "T=\$OUT_$i/tables F=\$OUT_$i/figs"
        if res=$("$@" 2>/dev/null) && [ -n "$res" ]; then
            cell=${res%|*} ok=${res##*|}
        else cell="(no data)" ok=0; fi
        [ "$ok" = 1 ] || [ "$ok" = - ] && any=1
        if [ "$ok" = - ]; then line="$line $cell | (qualitative) |"; else line="$line $cell | $(yes_no $ok) |"; fi
        i=$((i + 1))
    done
    echo "$line"
    [ $any = 1 ] || echo "$id" >>"$tmp/none"
}

cat <<EOF
# The paper's findings under $(if [ $NL -gt 2 ]; then echo "$NL laws side by side"; elif [ $NL -gt 1 ]; then echo "both plate-friction laws"; else law_words "$LAW_1"; fi)

Generated by \`make -C pipelines $(if [ $NL -gt 1 ]; then echo compare; else echo report; fi) PRESET=$PRESET\` (pipelines/report.sh) from
the sweeps in $(i=1; while [ $i -le $NL ]; do eval "printf '\`%s\` (%s) ' \"\$OUT_$i\" \"\$LAW_$i\""; i=$((i + 1)); done | sed 's/ $//'):
preset \`$PRESET\`, L = $L cm, $nreal realisations per point, $TRANSIENT s of
transient then $TIME s recorded, frames every 0.01 s.  The laws are the two
readings of plate friction in doc/model.md: on the velocity of the
contact point (\`contact\`, rigid-body mechanics, the default) or of the
grain's centre (\`centre\`).$(case "$LAWS" in *-roll*) printf '%s' "  A law named LAW-rollX is that reading with rolling resistance
μ_r = X on every surface (doc/model.md, \"Rolling resistance\")." ;; esac)

**Criterion.** Errors are standard errors (SE) from the spread between the
realisations.  "A above B" means A - B > 2 sqrt(SE_A² + SE_B²); "equal"
means |A - B| within that.  A finding with several points (every φ, both Γ)
holds when it holds at each.  Where the paper gives a number, we say which
range of our fits contains it.  "yes" says the measurement shows the
paper's finding by that criterion, "no" that it does not.  Where the paper's
words need a number: a "strong central peak" is P(0)/P_G(0) above 1.2 and
1 + 2 SE (5a); "nearly Gaussian" and "the peak disappears" are P(0)/P_G(0)
within 0.9-1.1 (5b, 6a); a tail slope "is" the paper's when some fit range
gives it within sqrt(4 SE² + 0.05²) (7, 8); curves "coincide" when at most
10 % of the bins in 1-4 σ differ by 2 SE (9b); a peak of g(r) is a bin 3 SE
above the mean of the bins 0.06 σ either side (9c, 9d); the "hill" of 10 is
a maximum between 1.1 and 1.4 σ above g(σ) by 2 SE.

## Findings

EOF
head="| # | the paper |" sep="|---|---|"
i=1; while [ $i -le $NL ]; do eval "l=\$LAW_$i"; head="$head $l: measured | $l: reproduced? |"; sep="$sep---|---|"; i=$((i + 1)); done
echo "$head"
echo "$sep"
row 1 "snapshot: short linear chains of grains" eval 'echo "see fig1.png; chains would show as the bump of g(r) near 2σ (9d)|-"'
row 2 "one grain at φ $(phi $NLOW), Γ $GA1: e_n 0.36 wanders much farther than e_n 1" f2
row 3a "D falls with φ" f3a
row 3b "at small φ, D grows as e_n falls (Γ $GA1)" f3b $GA1
row 3b "at small φ, D grows as e_n falls (Γ $GA2)" f3b $GA2
row 3c "... more strongly at Γ $GA1" f3c
row 3d "at large φ a crossover: D grows with e_n" f3d
row 4a "T_g grows with Γ" f4a
row 4b "T_g falls as e_n falls" f4b
row 4c "for e_n 1, T_g rises slowly with φ" f4c up 1.0
row 4d "for small e_n, T_g falls slowly with φ" f4c down 0.36
row 5a "strong central peak of the VDF: e_n 0.66 and 1 at Γ $GA1, every e_n at Γ $GA2, every φ" f5a
row 5b "nearly Gaussian at Γ $GA1, e_n 0.36 (grains rarely touch the ceiling)" f5b
row 6a "Γ $GA1, φ $(phi $NMID): without ceiling friction the peak disappears" f6a
row 6b "... e_n 0.66 without ceiling friction still clearly non-Gaussian" f6b
row 6c "... e_n 0.36 without ceiling friction deviates even more (not shown)" f6c
row 7 "tails at Γ $GA1, e_n 0.36: close to Gaussian, slopes -1.85 (mid), -1.97 (outer)" f78 $GA1 0.36 -1.85 -1.97
row 8 "tails at Γ $GA2, e_n 1: distorted, slopes -0.66 (mid), -1.94 (outer)" f78 $GA2 1.0 -0.66 -1.94
row 9a "φ $(phi $NHIGH): g at contact larger for smaller e_n" f9a
row 9b "φ $(phi $NHIGH): the e_n 1 curves of both Γ coincide" f9b
row 9c "no peak at √3 or √2" f9c
row 9d "a secondary peak near 2σ at Γ $GA1, e_n 0.36" f9d
row 10 "Γ $GA1, e_n 1, φ < 0.30: the maximum of g is a hill at 1.2-1.3 σ, not at contact" f10
row 11a "the tails of g(r) fall slightly below 1 for e_n < 1" f11a
row 11b "... most at φ $(phi $NLOW), e_n 0.36" f11b
row 11c "... and not for e_n 1" f11c
echo
if [ -s "$tmp/none" ]; then
    echo "$(if [ $NL -gt 1 ]; then echo "Reproduced by no law"; else echo "Not reproduced"; fi): $(sort -u -V "$tmp/none" | tr '\n' ' ' | sed 's/ $//; s/ /, /g')."
    echo
fi

# ---- details ----------------------------------------------------------------------
i=1
while [ $i -le $NL ]; do
    eval "T=\$OUT_$i/tables F=\$OUT_$i/figs law=\$LAW_$i"
    echo "## The numbers: $(law_words "$law")"
    echo
    echo "D (cm²/s) and T_g (cm²/s²) at each point, ± SE:"
    echo
    echo "| Γ | e_n | | $(for n in $NS; do printf 'φ %s | ' $(phi $n); done | sed 's/ | $//') |"
    echo "|---|---|---|$(for n in $NS; do printf -- '---|'; done)"
    for g in $GAMMAS; do for e in $ENS; do
        printf '| %s | %s | D |' $g $e
        for n in $NS; do set -- $(D G$g-e$e-n$n); printf ' %s |' "$(pm $1 $2)"; done; echo
        printf '| | | T_g |'
        for n in $NS; do set -- $(TG G$g-e$e-n$n); printf ' %s |' "$(pm $1 $2)"; done; echo
        printf '| | | P(0)/P_G(0) |'
        for n in $NS; do set -- $(peak G$g-e$e-n$n); printf ' %s |' "$(pm $1 $2)"; done; echo
    done; done
    echo
    echo "Without ceiling friction (Γ $GA1, φ $(phi $NMID)): $(for e in 0.36 0.66 1.0; do
        f=$T/vdf-G$GA1-e$e-n$NMID-mc0.txt; [ -s "$f" ] || continue
        set -- $(peak G$GA1-e$e-n$NMID-mc0) $(tv G$GA1-e$e-n$NMID-mc0) $(D G$GA1-e$e-n$NMID-mc0)
        printf 'e_n %s: P(0)/P_G(0) %s, distance from the Gaussian %s, D %s; ' $e "$(pm $1 $2)" "$(pm $3 $4)" "$(pm $5 $6)"; done | sed 's/; $/./')"
    echo
    if [ -n "$TAIL_RANGES" ]; then
        echo "Tail slopes (mid, outer), averaged over φ, for each fit range (c):"
        echo
        echo "| mid range | outer range | Γ $GA1, e_n 0.36 (paper -1.85, -1.97) | Γ $GA2, e_n 1 (paper -0.66, -1.94) |"
        echo "|---|---|---|---|"
        p7=""; p8=""; for n in $NS; do p7="$p7 G$GA1-e0.36-n$n"; p8="$p8 G$GA2-e1.0-n$n"; done
        for r in $TAIL_RANGES; do
            set -- $(echo $r | tr : ' ')
            printf '| %s-%s | %s-%s |' $1 $2 $3 $4
            set -- $(tails_range_mean $r $p7); printf ' %s, %s |' "$(pm $1 $2)" "$(pm $3 $4)"
            set -- $(tails_range_mean $r $p8); printf ' %s, %s |\n' "$(pm $1 $2)" "$(pm $3 $4)"
        done
        echo
    fi
    echo "Tails of g(r) at Γ $GA1: mean of g - 1 over r ≥ 3σ (± a conservative SE), and what the finite box alone predicts (the excess of pairs within 3σ, which a box of exactly N grains must lack elsewhere):"
    echo
    echo "| e_n | $(for n in $NS; do printf 'φ %s | ' $(phi $n); done | sed 's/ | $//') |"
    echo "|---|$(for n in $NS; do printf -- '---|'; done)"
    for e in $ENS; do
        printf '| %s |' $e
        for n in $NS; do set -- $(tailmean G$GA1-e$e-n$n); printf ' %+.4f ± %.4f (box: %+.4f) |' $1 $2 $3; done; echo
    done
    for p in $BIG_POINTS; do
        [ -s "$T/rdf-$p.txt" ] || continue
        base=$(std_point $p)
        set -- $(tailmean $base) $(tailmean $p)
        echo
        echo "The same in the larger box ($p, twice the area and N): $(printf '%+.4f ± %.4f (box: %+.4f)' $4 $5 $6) against $(printf '%+.4f ± %.4f (box: %+.4f)' $1 $2 $3) for $base at L = $L cm."
    done
    echo
    i=$((i + 1))
done

# ---- the Einstein law -------------------------------------------------------------
if [ -n "$LONG_POINTS$BIG_POINTS" ]; then
    echo "## The Einstein law: longer runs and a larger box"
    echo
    echo "The paper ran \"sets of longer runs (80 s) for three different sets of parameters, and one set of runs"
    echo "for a bigger system (L = 16 √2 = 22.63 cm)\" and found D independent of the run's length and the"
    echo "box.  Here: D fitted over $FIT_FROM-$FIT_TO s in the standard runs (realisations $REALISATIONS) and in"
    echo "runs of their own ($(echo $LONG_REALISATIONS | wc -w) realisations each), D over later windows, the local slope of log MSD"
    echo "against log t (1 for MSD = 4 D t), and the velocity autocorrelation C(t): a 2D long-time tail"
    echo "C ∝ 1/t would make the Green-Kubo D(t) = ½∫C grow as log t.  \"agree\": within 2 SE."
    echo "The Green-Kubo integral is taken by trapezoids over the frames, h apart: where C falls within"
    echo "one frame (C(h)/C(0) is in the last column) it comes out too high, by 10 % when C(h)/C(0) is"
    echo "1/3 (msd(1), --vacf): the MSD's D is the one to compare."
    echo
    i=1
    while [ $i -le $NL ]; do
        eval "T=\$OUT_$i/tables F=\$OUT_$i/figs law=\$LAW_$i"
        echo "### $(law_words "$law" | sed 's/^p/P/')"
        echo
        echo "| point | D, $TIME s runs | D, the check's runs | agree? | D over later windows | local slope: fit window, later | C(t)/C(0) at 1, 2, 5 s | C(t) | Green-Kubo D at $FIT_TO s; at the last lag |"
        echo "|---|---|---|---|---|---|---|---|---|"
        for p in $LONG_POINTS $BIG_POINTS; do
            [ -s "$T/D-$p.txt" ] || continue
            base=$(std_point $p)
            set -- $(D $base) $(D $p)
            agree=$(awk -v a=$1 -v sa=$2 -v b=$3 -v sb=$4 'BEGIN { d = a - b; print (d * d <= 4 * (sa * sa + sb * sb)) }')
            later=""
            for fw in $EINSTEIN_FITS; do
                f=$T/Dfit-$(echo $fw | tr : -)-$p.txt
                [ -s "$f" ] || continue
                set -- $(ve D "$f"); later="$later ${fw%:*}-${fw#*:} s: $(pm $1 $2);"
            done
            # the local slope of log MSD, weighted by d ln t, over the fit window and beyond
            sl=$(awk -v f0="$FIT_FROM" -v f1="$FIT_TO" '!/^#/ && $1 > 0 { n++; t[n] = $1; m[n] = $2 }
                END { for (i = 2; i <= n; i++) { s = log(m[i] / m[i - 1]) / log(t[i] / t[i - 1]); w = log(t[i] / t[i - 1])
                        if (t[i] > f0 && t[i] <= f1) { a += s * w; wa += w } else if (t[i] > f1) { b += s * w; wb += w } }
                      printf "%.3f, %s", a / wa, (wb > 0 ? sprintf("%.3f", b / wb) : "-") }' "$T/msd-$p.txt")
            vac=$(awk '!/^#/ { if (!n++) c0 = $2; for (k = 1; k <= 3; k++) if (!done[k] && $1 >= tt[k] * 0.9999) { v[k] = sprintf("%.4f ± %.4f", $2 / c0, $3 / c0); done[k] = 1 } }
                BEGIN { tt[1] = 1; tt[2] = 2; tt[3] = 5 } END { printf "%s; %s; %s", v[1], v[2], v[3] }' "$T/vacf-$p.txt")
            gk=$(awk -v f1="$FIT_TO" '!/^#/ { n++; if (n == 1) c0 = $2; if (n == 2) { c1 = $2 / c0; h = $1 } if ($1 <= f1 * 1.0001) a = $5; b = $5; t = $1 }
                END { printf "%.3f; %.3f at %.3g s (C(h)/C(0) %.2f, h %.2g s)", a, b, t, c1, h }' "$T/vacf-$p.txt")
            # from when on C is within 2 SE of 0 at every lag (no tail the
            # runs can see), and the largest |C|/SE beyond 1 s
            zero=$(awk '!/^#/ { n++; t[n] = $1; c[n] = $2; e[n] = $3 }
                END { z = t[n]; for (i = n; i >= 1; i--) { if (c[i] > 2 * e[i] || c[i] < -2 * e[i]) break; z = t[i] }
                      for (i = 1; i <= n; i++) if (t[i] >= 1 && e[i] > 0) { q = (c[i] < 0 ? -c[i] : c[i]) / e[i]; if (q > m) m = q }
                      printf "0 within 2 SE from %.3g s on; beyond 1 s at most %.1f SE", z, m }' "$T/vacf-$p.txt")
            set -- $(D $base) $(D $p)
            echo "| $p (against $base) | $(pm $1 $2) | $(pm $3 $4) | $(yes_no $agree) | ${later# } | $sl | $vac | $zero | $gk |"
        done
        echo
        i=$((i + 1))
    done
    echo "Figures: figE1.png (MSD/(4t) and the local slope), figE2.png (C(t) and the Green-Kubo D(t))."
    echo
fi
