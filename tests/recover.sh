#!/usr/bin/env bash
# recover.sh -- gframe recover salvages every intact record of a damaged
# stream, after the damage too, and says which bytes and frames it lost
# (issue 15 item 1).  TAP.
#
# Streams of 501 frames (12 grains, quant with a key frame every 100, and
# f64); damage by flipping bytes.  The frames expected back are found here
# by walking record headers as gframe(5) lays them out (16-byte stream
# header; 24-byte record headers with the type and a little-endian u64
# payload length at byte 8), not by the code under test: every frame but
# the damaged one, and, for quant, but the delta frames after it up to the
# next key frame (flag bit 0 of the u16 at payload byte 22).
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
tap_bin
tap_need "$BIN/gransim" "$BIN/mksubstrate" "$BIN/gframe"
tap_tmp recover
G=$BIN/gframe

"$BIN/mksubstrate" -q --L 4 --n 100 --seed 3 -o s.gfr &&
    "$BIN/gransim" --substrate s.gfr --L 4 --n 12 --transient 0 --time 5 --every 0.01 -q -o q.gfr &&
    "$G" cat --encoding f64 -o f.gfr q.gfr || { echo "Bail out! could not make the streams"; exit 1; }

# records FILE: "offset key" a line for each frame record (key 1 for a key
# frame), walking the headers in one pass of awk over od's bytes
records() {
    od -An -tu1 -v "$1" | awk '
        { for (i = 1; i <= NF; i++) b[n++] = $i }
        function u64(o,   v, k) { v = 0; for (k = 7; k >= 0; k--) v = v * 256 + b[o + k]; return v }
        END {
            off = 16
            while (off + 24 <= n) {
                t = sprintf("%c%c%c%c", b[off], b[off + 1], b[off + 2], b[off + 3])
                len = u64(off + 8)
                if (t == "FRAM") print off, b[off + 24 + 22] % 2
                if (t == "END ") break
                off += 24 + len
            }
        }'
}
flip() { # FILE OFFSET: every bit of the byte at OFFSET
    local b
    b=$(od -An -tu1 -j "$2" -N1 "$1" | tr -d ' ')
    printf "\\$(printf %03o $((b ^ 255)))" | dd of="$1" bs=1 seek="$2" conv=notrunc 2>/dev/null
}
# lines FILE: the frames' number lines of a dump
lines() { "$G" dump "$1" 2>/dev/null | grep -v '^#'; }
# expect STREAM DAMAGED_FRAME_INDEX [delta]: the dump of STREAM without the
# frame of that index and, for a delta-coded (quant) stream, the non-key
# frames after it
expect() {
    local f=$1 bad=$2 delta=${3:-}
    records "$f" >recs.txt
    awk -v bad="$bad" -v delta="$delta" 'NR - 1 == bad { drop[NR - 1] = 1; on = delta != ""; next }
        on && $2 == 0 { drop[NR - 1] = 1; next } { on = 0 }
        END { for (k in drop) print k }' recs.txt | sort -n >dropped.txt
    lines "$f" | awk -v ng=12 'NR == FNR { d[$1] = 1; next } !(int((FNR - 1) / ng) in d)' dropped.txt -
}

# ---- one byte flipped a third of the way into a quant stream ---------------
records q.gfr >q.recs
nrec=$(wc -l <q.recs)
[ "$nrec" -eq 501 ]
ok $? "the quant stream has 501 frame records (found $nrec)"
size=$(wc -c <q.gfr)
at=$((size / 3))
bad=$(awk -v at="$at" '$1 <= at { k = NR - 1 } END { print k }' q.recs)
badoff=$(sed -n "$((bad + 1))p" q.recs | cut -d' ' -f1)
cp q.gfr qflip.gfr && flip qflip.gfr "$at"
"$G" recover -o qrec.gfr qflip.gfr 2>rec.err
s=$?
expect q.gfr "$bad" delta >want.txt
lost=$(($(wc -l <dropped.txt)))
[ $s -eq 0 ] && "$G" verify -q qrec.gfr && lines qrec.gfr | cmp -s - want.txt
ok $? "recover keeps every frame but the damaged one (frame $bad) and the $((lost - 1)) delta frames after it: $((501 - lost)) of 501 (status $s)"
[ $s -ne 0 ] && diag rec.err
grep -q "^gframe recover: qflip.gfr: record [0-9]* at byte $badoff: bad CRC" rec.err &&
    grep -q "^gframe recover: qflip.gfr: lost bytes $badoff to [0-9]* " rec.err
ok $? "it names the damaged record at byte $badoff and the byte range lost"
grep -q "^gframe recover: qflip.gfr: frames lost: after t = .* up to t = .*: $lost frames at the stream's spacing of 14085 steps, $((lost - 1)) of them intact but delta-coded" rec.err
ok $? "it says which frames were lost: $lost between two kept frames, $((lost - 1)) of them for want of the lost one"
[ $? -ne 0 ] && diag rec.err

# ---- f64: nothing is delta-coded, one frame lost --------------------------------
records f.gfr >f.recs
size=$(wc -c <f.gfr)
at=$((size / 3))
bad=$(awk -v at="$at" '$1 <= at { k = NR - 1 } END { print k }' f.recs)
cp f.gfr fflip.gfr && flip fflip.gfr "$at"
"$G" recover -o frec.gfr fflip.gfr 2>rec.err
s=$?
expect f.gfr "$bad" >want.txt
[ $s -eq 0 ] && [ "$(wc -l <dropped.txt)" -eq 1 ] && lines frec.gfr | cmp -s - want.txt &&
    grep -q "frames lost: .*: 1 frame at the stream's spacing" rec.err
ok $? "an f64 stream loses only the damaged frame: 500 of 501 kept (status $s)"

# ---- a damaged record header: found again by scanning -----------------------------
off=$(sed -n 201p f.recs | cut -d' ' -f1)
cp f.gfr fhdr.gfr && flip fhdr.gfr $((off + 9))
"$G" recover -o fhdr-rec.gfr fhdr.gfr 2>rec.err
s=$?
expect f.gfr 200 >want.txt
[ $s -eq 0 ] && lines fhdr-rec.gfr | cmp -s - want.txt && grep -q "lost bytes $off to " rec.err
ok $? "a frame whose header length is damaged: the next record is found by scanning, 500 frames kept (status $s)"
[ $s -ne 0 ] && diag rec.err

# ---- two damages and a truncation ----------------------------------------------------
cp f.gfr f3.gfr
o1=$(sed -n 101p f.recs | cut -d' ' -f1) o2=$(sed -n 301p f.recs | cut -d' ' -f1) o3=$(sed -n 451p f.recs | cut -d' ' -f1)
flip f3.gfr $((o1 + 40)) && flip f3.gfr $((o2 + 40))
head -c $((o3 + 30)) f3.gfr >f3cut.gfr
"$G" recover -o f3rec.gfr f3cut.gfr 2>rec.err
s=$?
lines f.gfr | awk -v ng=12 '{ k = int((NR - 1) / ng) } k != 100 && k != 300 && k < 450' >want.txt
[ $s -eq 0 ] && "$G" verify -q f3rec.gfr && lines f3rec.gfr | cmp -s - want.txt &&
    [ "$(grep -c 'lost bytes' rec.err)" -eq 3 ] && grep -q 'nothing intact after them' rec.err &&
    grep -q 'kept 448 frames .* 3 damaged ranges' rec.err
ok $? "two flipped bytes and a cut: 448 frames kept, 3 ranges reported, the last to the end (status $s)"
[ $s -ne 0 ] && diag rec.err

"$G" recover -o good.gfr f.gfr 2>rec.err && grep -q 'no damage found; copied 501 frames' rec.err
ok $? "an intact stream is copied whole"

grep -q 'next intact record' "$TOP/man/man1/gframe.1" && grep -q 'lost bytes' "$TOP/man/man1/gframe.1"
ok $? "gframe(1) documents the resynchronisation and its report"

finish
