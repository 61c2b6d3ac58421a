#!/bin/sh
# results.sh -- copy sweeps' results into the tracked results folder, for
# committing: each law's figures (PNG and data), point tables and report, the
# comparison of the laws (report and side-by-side figures), each stamped
# with the commit and options that made it.  Run by `make results`, the
# deliberate step; no other target writes there.  Trajectories are not
# copied.
#
#   sh results.sh RESULTS PRESET SIM_COMMIT COMPARE LAW=OUT [LAW=OUT ...]
#
# COMPARE "-" copies the laws given and no comparison (`make results-law`:
# one law's sweep finished before the other's).
#
# RESULTS/PRESET/ (contact law) and RESULTS/PRESET-LAW/ get one law each
# (RESULTS/PRESET-rollX/ the contact law with rolling resistance X);
# RESULTS/REPORT.md and RESULTS/compare/ the comparison for the paper preset
# (for another, RESULTS/PRESET-compare/ with its report inside).  The notes
# file of the preset in notes/, written by hand, is appended to the
# comparison's report.  Each folder is built beside its place and swapped in.
set -eu
res=$1 preset=$2 sim_commit=$3 compare=$4
shift 4
here=$(cd "$(dirname "$0")" && pwd)
commit=$(git -C "$here" rev-parse --short HEAD 2>/dev/null || echo unknown)
dirty=$(git -C "$here" status --porcelain --untracked-files=no 2>/dev/null | grep -q . && echo " (with uncommitted changes)" || true)
now=$(date -u +%Y-%m-%dT%H:%MZ)

# stamp OUT LAW: what made the results of one sweep
stamp() {
    out=$1 law=$2
    runs=$(ls "$out"/runs/*.gfr 2>/dev/null | wc -l)
    first=$(ls -tr "$out"/subs*/*.gfr "$out"/runs/*.gfr 2>/dev/null | head -1)
    last=$(ls -t "$out"/runs/*.gfr 2>/dev/null | head -1)
    hist=$(grep -h -m1 '^# history: gransim' "$out"/tables/vdf-*.txt 2>/dev/null | head -1 | sed 's/^# history: //')
    secs=$(cat "$out"/args/*.args 2>/dev/null | awk '{ for (i = 1; i < NF; i++) { if ($i == "--transient") t += $(i + 1); if ($i == "--time") t += $(i + 1) } } END { print t + 0 }')
    cat <<EOF
preset: $preset
plate friction: $law
simulator built from commit: $sim_commit
analysed and copied by commit: $commit$dirty, $now
sweep folder: $out
runs: $runs trajectories, $secs simulated seconds in all (transients included)
trajectories written from $(date -u -r "$first" +%Y-%m-%dT%H:%MZ 2>/dev/null || echo ?) to $(date -u -r "$last" +%Y-%m-%dT%H:%MZ 2>/dev/null || echo ?) (the sweep's wall-clock span)
a run's command: $hist
analysis options: $(cat "$out"/stamps/*.opts 2>/dev/null | awk '{ $NF = ""; $(NF - 1) = ""; print }' | sed 's/ *$//' | tr '\n' ';' | sed 's/;$//')
EOF
}

swap_in() { rm -rf "$2"; mv "$1" "$2"; }

for a in "$@"; do
    law=${a%%=*} out=${a#*=}
    case $law in
    contact) dest=$res/$preset ;;
    contact-roll*) dest=$res/$preset-${law#contact-} ;; # as its sweep folder: PRESET-rollX
    *) dest=$res/$preset-$law ;;
    esac
    rm -rf "$dest.tmp"
    mkdir -p "$dest.tmp/figs" "$dest.tmp/tables"
    cp "$out"/figs/*.png "$out"/figs/*.dat "$dest.tmp/figs/"
    # the points' tables over their realisations (not each realisation's MSD)
    for f in "$out"/tables/*.txt; do
        case $(basename "$f") in msd-*-r[0-9]*.txt) continue ;; esac
        cp "$f" "$dest.tmp/tables/"
    done
    cp "$out/REPORT.md" "$dest.tmp/REPORT.md"
    stamp "$out" "$law" >"$dest.tmp/STAMP"
    swap_in "$dest.tmp" "$dest"
    echo "results.sh: $dest"
done

[ "$compare" = - ] && exit 0
if [ "$preset" = paper ]; then cmp=$res/compare rep=$res/REPORT.md; else cmp=$res/$preset-compare rep=$cmp/REPORT.md; fi
notes=$here/notes/${preset}.md
rm -rf "$cmp.tmp"
mkdir -p "$cmp.tmp"
cp "$compare"/*.png "$cmp.tmp/"
{
    cat "$compare/REPORT.md"
    if [ -s "$notes" ]; then echo; cat "$notes"; fi
    echo
    echo "---"
    echo "Made from the simulator at commit $sim_commit, analysed by commit $commit$dirty on $now;"
    echo "side-by-side figures in \`$(basename "$cmp")/\`, each law's figures, tables and report in its own folder (STAMP says what made it)."
} >"$cmp.tmp/REPORT.md"
swap_in "$cmp.tmp" "$cmp"
[ "$rep" = "$cmp/REPORT.md" ] || mv "$cmp/REPORT.md" "$rep"
echo "results.sh: $rep, $cmp"
