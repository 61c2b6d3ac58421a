#!/bin/sh
# cost_breakdown.sh -- where the jump integrator's time goes, in machine
# instructions counted by callgrind: a count does not depend on what else
# the shared machine runs, so two builds can be compared to the percent
# where wall times scatter by 10 %.  Numbers, not assertions.
#
#   sh bench/cost_breakdown.sh BIN_DIR DATA_DIR
#
# For two of the paper's scenes (L 16, 4100 scatterers: phi 0.35, Gamma 7.2,
# e_n 1, the costliest; phi 0.15, Gamma 3.5, e_n 0.36), a run brought to
# steady state (2 s after placement) is continued 0.1 s under callgrind.
# Printed: instructions per step, per grain-step searched for contacts and
# per grain-step in contact, and the share of each part of the step.  The
# grain-steps in contact are set by the physics (each contact lasts about
# t_n = 100 steps at the paper's dt); what an integrator can still remove is
# the cost of each.
set -eu
BIN=$1
D=$2
if ! command -v valgrind >/dev/null 2>&1 || ! command -v callgrind_annotate >/dev/null 2>&1; then
    echo "skipped: valgrind is not installed (apt-get install valgrind)"
    exit 0
fi
mkdir -p "$D"
[ -s "$D/sub.gfr" ] || "$BIN/mksubstrate" --seed 11 --quiet -o "$D/sub.gfr"
printf '%-22s %9s %9s %9s %9s   %s\n' scene "Ir/step" "Ir/awake" "Ir/contact" "awake/step" \
    "share: contacts, certificates, lists, queue, move+correct, frames, other"
for scene in "588 7.2 1" "252 3.5 0.36"; do
    # shellcheck disable=SC2086
    set -- $scene
    tag=n$1-G$2-e$3
    if [ ! -s "$D/$tag.ckpt" ]; then
        "$BIN/gransim" --substrate "$D/sub.gfr" --n "$1" --gamma "$2" --en "$3" --transient 2 --time 0.05 \
            --every 0.01 --seed 7 --checkpoint "$D/$tag.ckpt.tmp" -q -o "$D/$tag.gfr.tmp"
        mv "$D/$tag.gfr.tmp" "$D/$tag.gfr" && mv "$D/$tag.ckpt.tmp" "$D/$tag.ckpt"
    fi
    # the resume extends copies, so the stored state stays as made
    cp "$D/$tag.gfr" "$D/run.gfr" && cp "$D/$tag.ckpt" "$D/run.ckpt"
    valgrind --tool=callgrind --callgrind-out-file="$D/cg.$tag" "$BIN/gransim" --resume "$D/run.ckpt" \
        --time 0.15 -o "$D/run.gfr" 2>"$D/log.$tag" >/dev/null
    callgrind_annotate --auto=no --inclusive=no --show-percs=no "$D/cg.$tag" 2>/dev/null >"$D/ann.$tag"
    awk -v tag="$tag" -v n="$1" '
        FILENAME ~ /log\./ {
            if ($3 == "steps" && $4 == "in") steps = $2
            if ($0 ~ /searched for contacts/) { # "... with a contact: C %; searched for contacts: A %"
                for (q = 1; q <= NF; q++) if ($q ~ /^%/) p[++np] = $(q - 1)
                cpct = p[1]; apct = p[2]
            }
            next
        }
        /PROGRAM TOTALS/ { gsub(",", "", $1); tot = $1; next }
        $1 ~ /^[0-9,]+$/ && NF >= 2 {
            ir = $1; gsub(",", "", ir)
            # file:function [object]; inlined code is named by the function it runs in
            file = $2; sub(/:.*/, "", file); f = $2; sub(/^[^:]*:/, "", f)
            if (file ~ /gf_|gransim\.c/ || $0 ~ /libz/) k = "frames"
            else if (f ~ /^heap_/) k = "queue"
            else if (f ~ /free_time|floor_gap|fall_time/) k = "cert"
            else if (f ~ /refresh|build_|collect|near_ref|cell_|scat_prefetch|rebuild/) k = "lists"
            else if (f ~ /^(gs_walls|gs_pair|note|gs_contact)/) k = "contacts"
            else if (f ~ /^(gs_jump_step|gs_sim_step|gs_drive|gs_touched|prefetch|wake|certify|awake_pairs|correct_awake|sort_keys)/ || f ~ /memcpy|memset|memmove|qsort|msort/) k = "move"
            else k = "other"
            part[k] += ir
        }
        END {
            awake = n * apct / 100; inc = n * cpct / 100
            printf "%-22s %9.0f %9.0f %9.0f %9.2f   ", tag, tot / steps, tot / steps / awake, tot / steps / inc, awake
            split("contacts cert lists queue move frames other", o, " ")
            for (q = 1; q <= 7; q++) printf "%s%.1f", (q > 1 ? ", " : ""), 100 * part[o[q]] / tot
            printf " %%\n"
        }' "$D/log.$tag" "$D/ann.$tag"
done
echo "(Ir: instructions; awake: grain-steps searched for contacts; contact: grain-steps with a contact;"
echo " the whole process, frames every 0.01 s included; shares by function, inlined code counted where it runs)"
