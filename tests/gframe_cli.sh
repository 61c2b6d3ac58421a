#!/usr/bin/env bash
# gframe_cli.sh -- the gframe command line as a user meets it: round trips
# through text, damage found and recovered, trajectories joined and cut,
# pipes, messages and exit codes (0 ok, 1 data error, 2 usage error), and the
# man page covering every option.  TAP for prove:
#
#   GRANULAR_BIN=$PWD/build/bin prove tests/gframe_cli.sh
#
# The trajectory is small and written by awk, so every expected value is
# known here without running the code under test.  Record offsets, where a
# test needs them, are found by walking record headers as gframe(5) lays
# them out (16-byte stream header; 24-byte record headers holding the type
# and a little-endian u64 payload length at byte 8).

. "$(dirname "$0")/tap.bash"
tap_bin
TOP=$(cd "$(dirname "$0")/.." && pwd)
G=$BIN/gframe
if [ ! -x "$G" ]; then
    echo "Bail out! no $G: build it with make, or set GRANULAR_BIN"
    exit 1
fi

tap_tmp gframe_cli

# check DESCRIPTION COMMAND...: passed when COMMAND succeeds
check() {
    local desc=$1
    shift
    "$@"
    ok $? "$desc"
}
# numbers FILE: the number lines of a dump (header lines dropped)
numbers() { grep -v '^#' "$1"; }

# ---- the trajectory ----------------------------------------------------
# 4 grains, 8 frames at t = 0, 0.25, ... 1.75 s, in a box of side L = 5 cm;
# x runs from -3 to 18 and y from -4 to 9, so positions leave the box on
# both sides.  Values come from sin and cos, so they use all 17 digits.
NG=4
NF=8
L=5
mktraj() { # FIRST LAST: frames FIRST..LAST with the header
    awk -v first="$1" -v last="$2" -v ng=$NG -v L=$L 'BEGIN {
        print "# L = " L
        print "# gap = 1"
        print "# sigma = 0.44"
        print "# columns: t id x y z vx vy vz wx wy wz"
        for (f = first; f <= last; f++)
            for (i = 0; i < ng; i++)
                printf "%.17g %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n",
                    0.25 * f, i,
                    -3.1 + 2.3 * i + 1.7 * f + 0.123456789 * i * f + 0.01 * sin(i + f),
                    7.3 - 1.9 * f + 0.71 * i + 0.01 * cos(3 * i - f),
                    0.22 + 0.05 * i + 0.1 * sin(f) ^ 2,
                    10 * sin(i + 0.7 * f), 10 * cos(2 * i - 0.3 * f), -3 * sin(f * i),
                    100 * cos(i * f), 50 * sin(i - f), 25 * cos(i + 2 * f)
    }'
}
mktraj 0 $((NF - 1)) >t.txt
mktraj 0 3 >first.txt
mktraj 4 $((NF - 1)) >second.txt

# u64le FILE OFFSET: a little-endian u64
u64le() { od -An -tu1 -j "$2" -N8 "$1" | awk '{ v = 0; for (i = NF; i >= 1; i--) v = v * 256 + $i; print v }'; }
# frame_ends FILE: the byte offset just past each frame record, one a line
frame_ends() {
    local f=$1 off=16 size type len
    size=$(wc -c <"$f")
    while [ $((off + 24)) -le "$size" ]; do
        type=$(dd if="$f" bs=1 skip="$off" count=4 2>/dev/null)
        len=$(u64le "$f" $((off + 8)))
        off=$((off + 24 + len))
        [ "$type" = FRAM ] && echo "$off"
        [ "$type" = "END " ] && break
    done
}

# ---- text round trips --------------------------------------------------
"$G" pack --encoding f64 -o f64.gfr t.txt 2>pack.err &&
    "$G" dump f64.gfr >f64.txt 2>dump.err &&
    diff <(numbers t.txt) <(numbers f64.txt) >diff.out
s=$?
ok $s "pack --encoding f64 then dump gives back the text's numbers exactly"
[ $s -ne 0 ] && diag pack.err && diag dump.err && head -5 diff.out | diag /dev/stdin

# Quant stores integer multiples of 1e-8 cm: |error| <= 0.5e-8 cm, plus the
# rounding of x itself (|x| < 20, so below 1e-14).
"$G" pack -o quant.gfr t.txt 2>pack.err &&
    "$G" dump --fields pos quant.gfr >quant.txt 2>dump.err &&
    numbers quant.txt >quant.num && numbers t.txt >t.num &&
    awk -v tol=5.00001e-9 'NR == FNR { t[FNR] = $1; id[FNR] = $2; x[FNR] = $3; y[FNR] = $4; z[FNR] = $5; nt = FNR; next }
        { k = FNR; nq = FNR
          if (NF != 5 || $1 != t[k] || $2 != id[k]) { bad = 1; print "# line " k ": " $0 }
          dx = $3 - x[k]; dy = $4 - y[k]; dz = $5 - z[k]
          if (dx < 0) dx = -dx; if (dy < 0) dy = -dy; if (dz < 0) dz = -dz
          if (dx > tol || dy > tol || dz > tol) { bad = 1; print "# line " k ": off by " dx, dy, dz }
        }
        END { if (nq != nt) { print "# " nq " lines, expected " nt; bad = 1 }
              exit bad }' t.num quant.num
ok $? "pack with the default quant encoding gives positions back within 0.5e-8 cm"

"$G" info f64.gfr >info.out 2>info.err &&
    grep -qx "particles: $NG" info.out && grep -q "^frames: $NF (t = 0 .. 1.75 s" info.out
s=$?
ok $s "info reports $NG particles and $NF frames from 0 to 1.75 s"
[ $s -ne 0 ] && diag info.out && diag info.err

# ---- damage --------------------------------------------------------------
"$G" verify f64.gfr >verify.out 2>&1
ok $? "verify exits 0 on a good stream"

size=$(wc -c <f64.gfr)
head -c $((size - 20)) f64.gfr >cut.gfr
"$G" verify cut.gfr >/dev/null 2>verify.err
s=$?
[ $s -eq 1 ] && grep -q '^gframe verify: cut.gfr: .*truncated' verify.err
ok $? "verify exits 1 on a stream truncated with head -c (status $s)"

ends=($(frame_ends f64.gfr))
# flip every bit of one byte inside the fifth frame's payload
cp f64.gfr flip.gfr
at=$((ends[3] + 24 + 30))
b=$(od -An -tu1 -j "$at" -N1 flip.gfr | tr -d ' ')
printf "\\$(printf %03o $((b ^ 255)))" | dd of=flip.gfr bs=1 seek="$at" conv=notrunc 2>/dev/null
"$G" verify flip.gfr >/dev/null 2>verify.err
s=$?
[ $s -eq 1 ] && ! cmp -s f64.gfr flip.gfr && grep -q 'CRC' verify.err
ok $? "verify exits 1 on a stream with one byte flipped (status $s)"

# Cut 10 bytes into the fourth frame record: exactly 3 frames are complete.
if [ ${#ends[@]} -eq $NF ]; then
    head -c $((ends[2] + 10)) f64.gfr >cut3.gfr
    "$G" recover -o rec3.gfr cut3.gfr 2>recover.err && "$G" verify -q rec3.gfr &&
        "$G" info rec3.gfr 2>/dev/null | grep -q '^frames: 3 ' &&
        diff <(head -n $((3 * NG)) <(numbers t.txt)) <("$G" dump rec3.gfr | numbers /dev/stdin) >/dev/null
    s=$?
else
    echo "# walking f64.gfr found ${#ends[@]} frame records, not $NF"
    s=1
fi
ok $s "recover of a stream cut inside frame 4 writes a stream that verifies with the 3 complete frames"
[ $s -ne 0 ] && diag recover.err

"$G" recover -o rec8.gfr cut.gfr 2>recover.err && "$G" verify -q rec8.gfr &&
    "$G" info rec8.gfr 2>/dev/null | grep -q "^frames: $NF "
ok $? "recover of a stream cut inside its end record keeps all $NF frames"

# ---- cat -------------------------------------------------------------------
"$G" pack --encoding f64 -o first.gfr first.txt && "$G" pack --encoding f64 -o second.gfr second.txt &&
    "$G" cat --encoding f64 -o joined.gfr first.gfr second.gfr 2>cat.err &&
    diff <("$G" dump joined.gfr | numbers /dev/stdin) <(numbers f64.txt) >/dev/null
s=$?
ok $s "cat of two consecutive halves dumps the same as the whole"
[ $s -ne 0 ] && diag cat.err

"$G" cat -o wrong.gfr second.gfr first.gfr 2>cat.err
s=$?
[ $s -eq 1 ] && grep -q '^gframe cat: first.gfr: ' cat.err && ! ls wrong.gfr* >/dev/null 2>&1
ok $? "cat of the halves in the wrong order exits 1 naming the second file, leaving no output (status $s)"
[ $s -ne 1 ] && diag cat.err

times() { "$G" dump --fields pos "$@" | numbers /dev/stdin | awk '{ print $1 }' | uniq | tr '\n' ' '; }
got=$("$G" cat --from 0.5 --to 1.5 --every 2 f64.gfr | times)
[ "$got" = "0.5 1 1.5 " ]
ok $? "cat --from 0.5 --to 1.5 --every 2 keeps the frames at 0.5, 1 and 1.5 s (got: $got)"

got=$(cat f64.gfr | "$G" cat --from 0.3 --to 1.3 --every 3 | times)
[ "$got" = "0.5 1.25 " ]
ok $? "the same window read from a pipe: --from 0.3 --to 1.3 --every 3 keeps 0.5 and 1.25 s (got: $got)"

"$G" cat --fields pos -o pos.gfr f64.gfr && "$G" info pos.gfr >info.out 2>&1
fields=$(awk '/^fields:/ { on = 1; next } on && /^  / { print $1 } on && !/^  / { on = 0 }' info.out | tr '\n' ' ')
[ "$fields" = "pos " ]
ok $? "cat --fields pos drops velocities and angular velocities (info fields: $fields)"

"$G" dump pos.gfr >pos.txt 2>dump.err && grep -qx '# columns: t id x y z' pos.txt &&
    awk 'NF != 5 { bad = 1 } END { exit bad || NR != '$((NF * NG))' }' <(numbers pos.txt)
ok $? "dump of a positions-only stream prints what it holds: columns t id x y z"
grep -qx '# units: t s, id none (grain number), x y z cm' pos.txt &&
    "$G" dump f64.gfr | grep -qx '# units: t s, id none (grain number), x y z cm, vx vy vz cm/s, wx wy wz rad/s'
ok $? "dump's units line names each column's unit"

"$G" pack --encoding f64 <t.txt | "$G" cat --encoding f64 | "$G" dump >pipe.txt 2>pipe.err
st=("${PIPESTATUS[@]}")
[ "${st[*]}" = "0 0 0" ] && diff <(numbers t.txt) <(numbers pipe.txt) >/dev/null
ok $? "pack < text | cat | dump works through pipes (statuses ${st[*]})"

# ---- messages and exit codes ---------------------------------------------
"$G" dump no-such-file.gfr >/dev/null 2>err.out
s=$?
[ $s -eq 1 ] && grep -q '^gframe dump: no-such-file.gfr: ' err.out
ok $? "dump of a missing file exits 1 with a message starting 'gframe dump:' (status $s)"

"$G" dump --no-such-option f64.gfr >/dev/null 2>err.out
ok $(($? != 2)) "an unknown option exits 2"

"$G" no-such-command >/dev/null 2>err.out
ok $(($? != 2)) "an unknown command exits 2"

"$G" cat --every 1x -o x.gfr f64.gfr 2>err.out
s=$?
[ $s -eq 2 ] && grep -q "every" err.out && [ ! -e x.gfr ]
ok $? "--every 1x (trailing junk) exits 2 (status $s)"

"$G" dump --every 0 f64.gfr >/dev/null 2>err.out
s=$?
[ $s -eq 2 ] && grep -q "every" err.out
ok $? "--every 0 (out of range) exits 2 (status $s)"

for cmd in "" info verify cat dump pack xyz recover; do
    "$G" $cmd --help >help.out 2>&1
    s=$?
    [ $s -eq 0 ] && grep -q "^Usage: gframe $cmd" help.out
    ok $? "gframe${cmd:+ $cmd} --help exits 0 (status $s)"
    "$G" $cmd --version >version.out 2>&1
    s=$?
    [ $s -eq 0 ] && grep -q "(granular)" version.out
    ok $? "gframe${cmd:+ $cmd} --version exits 0 (status $s)"
done

if command -v script >/dev/null 2>&1 && script -qec true /dev/null </dev/null >/dev/null 2>&1; then
    script -qec "$G pack $tmp/t.txt" /dev/null </dev/null >tty.out 2>&1
    s=$?
    [ $s -eq 2 ] && grep -q 'refusing to write a binary stream to a terminal' tty.out
    ok $? "binary output to a terminal is refused with exit 2 (status $s)"
else
    skip "script(1) from util-linux is not available to make a terminal"
fi

# ---- pack errors -------------------------------------------------------------
printf '# columns: t id x y z\n0 0 1 2 3\n0 1 1 2\n' >e1.txt
"$G" pack -o e1.gfr e1.txt 2>err.out
s=$?
[ $s -eq 1 ] && grep -q '^gframe pack: e1.txt:3: expected 5 columns, found 4' err.out
ok $? "pack of a line with the wrong column count exits 1 naming line 3 (status $s)"

printf '# columns: t id x y z\n0 0 1 2 3\n0 2 1 2 3\n' >e2.txt
"$G" pack -o e2.gfr e2.txt 2>err.out
s=$?
[ $s -eq 1 ] && grep -q '^gframe pack: e2.txt:3: grain id 2 where 1 was expected' err.out
ok $? "pack of grain ids out of order exits 1 naming line 3 (status $s)"

printf '# columns: t id x y z\n1 0 1 2 3\n1 1 1 2 3\n0.5 0 1 2 3\n0.5 1 1 2 3\n' >e3.txt
"$G" pack -o e3.gfr e3.txt 2>err.out
s=$?
[ $s -eq 1 ] && grep -q '^gframe pack: e3.txt:4: .*time goes back' err.out
ok $? "pack of a time going back exits 1 naming line 4, where that frame starts (status $s)"

! ls e1.gfr* e2.gfr* e3.gfr* >/dev/null 2>&1
ok $? "failed packs leave neither an output nor a temporary file"

# ---- xyz and the substrate -----------------------------------------------------
"$G" xyz -o t.xyz f64.gfr 2>xyz.err &&
    awk -v ng=$NG -v nf=$NF '
        (NR - 1) % (ng + 2) == 0 { if ($0 != ng) bad = 1; frames++; next }
        (NR - 1) % (ng + 2) == 1 { if ($0 !~ /^Lattice="5 0 0 0 5 0 0 0 1" /) bad = 1; next }
        { if ($1 != "G" || NF != 8) bad = 1 }
        END { exit bad || frames != nf || NR != nf * (ng + 2) }' t.xyz
s=$?
ok $s "xyz prints N+2 lines per frame: count, lattice line, one G line per grain"
[ $s -ne 0 ] && diag xyz.err

# wrapped into [0, L) and equal to the unwrapped position modulo L (xyz
# prints 9 significant digits: |x| < 5 so 1e-7 is ample)
awk -v L=$L 'NR == FNR { x[FNR] = $3; y[FNR] = $4; next }
    $1 == "G" { k++
        if ($2 < 0 || $2 >= L || $3 < 0 || $3 >= L) { bad = 1; print "# outside: " $0 }
        ex = x[k] - L * int(x[k] / L); if (ex < 0) ex += L
        ey = y[k] - L * int(y[k] / L); if (ey < 0) ey += L
        d = $2 - ex; if (d < 0) d = -d; if (d > 1e-7) bad = 1
        d = $3 - ey; if (d < 0) d = -d; if (d > 1e-7) bad = 1
        if (x[k] < 0 || x[k] >= L) out++ }
    END { exit bad || out == 0 }' t.num t.xyz
ok $? "xyz wraps x and y into [0, L) (positions left the box, and come back modulo L)"

awk 'BEGIN { for (k = 0; k < 5; k++) printf "%.17g %.17g\n", 5 * (0.5 + 0.5 * sin(3 * k + 1)), 5 * (0.5 + 0.5 * cos(7 * k)) }' >sub.txt
"$G" pack --substrate sub.txt -o sub.gfr t.txt 2>pack.err &&
    "$G" dump --substrate sub.gfr >subdump.txt 2>dump.err &&
    diff <(awk '{ print NR - 1, $0 }' sub.txt) <(numbers subdump.txt) >/dev/null
ok $? "dump --substrate of a stream packed with --substrate FILE prints the same centres"

# cat keeps the input's encoding unless told otherwise: f64 in, f64 out, exactly
"$G" pack --encoding f64 -o keep64.gfr t.txt 2>/dev/null &&
    "$G" cat keep64.gfr 2>/dev/null | "$G" info > keep.info 2>&1 &&
    grep -q 'pos *f64' keep.info &&
    diff <("$G" dump keep64.gfr | numbers /dev/stdin) <("$G" cat keep64.gfr | "$G" dump | numbers /dev/stdin) >/dev/null
ok $? "cat keeps the input's encoding by default (f64 stays f64, values exact)"
"$G" cat --encoding quant keep64.gfr 2>/dev/null | "$G" info 2>/dev/null | grep -q 'pos *quant'
ok $? "cat --encoding quant re-encodes"

# pack insists on whole triples in dump's order
sed 's/^# columns: .*/# columns: t id vx vy vz x y z/' t.txt > badcols.txt
"$G" pack -o badcols.gfr badcols.txt 2>badcols.err
s=$?
[ $s -eq 1 ] && grep -q 'badcols.txt:[0-9]*: expected columns' badcols.err && [ ! -e badcols.gfr ]
ok $? "pack refuses columns out of order, naming the line"
sed 's/^# columns: .*/# columns: t id x/' t.txt > badcols2.txt
"$G" pack -o badcols2.gfr badcols2.txt 2>/dev/null
[ $? -eq 1 ]
ok $? "pack refuses an incomplete triple"

# a device as output is written in place, never replaced by a renamed file
"$G" cat -o /dev/null f64.gfr 2>/dev/null && "$G" dump -o /dev/null f64.gfr 2>/dev/null && [ -c /dev/null ] &&
    [ -z "$(ls /dev | grep -F null.tmp)" ]
ok $? "-o /dev/null writes to the device and leaves it a device"

sh "$TOP/mk/checkman.sh" "$BIN" gframe >checkman.out 2>&1
s=$?
ok $s "checkman: the man page documents every option of every gframe command"
[ $s -ne 0 ] && diag checkman.out

finish
