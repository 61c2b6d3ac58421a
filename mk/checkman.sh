#!/bin/sh
# checkman.sh -- does each tool's man page mention every long option its
# --help shows?  The parameter tables make --help the truth about what a tool
# accepts; this keeps the pages from drifting behind it.
#
#   sh mk/checkman.sh BIN_DIR TOOL...
#
# For each tool with a page man/man1/<tool>.1, every --name in `<tool> --help`
# (and, for a tool whose --help lists "Commands:", in `TOOL CMD --help` of
# each command) must appear in the page as \-\-name or --name.  Prints one
# line per missing option and exits 1 if any is missing; else prints
# `checkman: N options documented` and exits 0.  POSIX sh, grep, sed, awk.

if [ $# -lt 1 ]; then
    echo "usage: sh mk/checkman.sh BIN_DIR TOOL..." >&2
    exit 2
fi
bin=$1
shift
top=$(cd "$(dirname "$0")/.." && pwd) || exit 2
mandir=$top/man/man1
tmp=$(mktemp -d "${TMPDIR:-/tmp}/checkman.XXXXXX") || exit 2
trap 'rm -rf "$tmp"' EXIT
trap 'exit 2' HUP INT TERM

# Every --name token of a help text (stdin), one per line.
long_options() {
    awk '{
        s = $0
        while (match(s, /--[A-Za-z0-9][A-Za-z0-9_-]*/)) {
            print substr(s, RSTART, RLENGTH)
            s = substr(s, RSTART + RLENGTH)
        }
    }'
}

# The command names listed under "Commands:" in a help text (stdin).
commands() {
    awk '/^Commands:/ { on = 1; next }
         on && /^[ \t]*$/ { on = 0 }
         on && /^[ \t]+[A-Za-z0-9]/ { print $1 }'
}

status=0
count=0
for tool in "$@"; do
    page=$mandir/$tool.1
    if [ ! -f "$page" ]; then
        echo "checkman: $tool: no man page $page, skipped" >&2
        continue
    fi
    if ! "$bin/$tool" --help >"$tmp/help" 2>&1; then
        echo "checkman: $tool --help failed" >&2
        status=1
        continue
    fi
    # which help each option comes from, "option<TAB>where", first seen wins
    long_options <"$tmp/help" | sed "s/\$/	$tool --help/" >"$tmp/opts"
    for cmd in $(commands <"$tmp/help"); do
        if ! "$bin/$tool" "$cmd" --help >"$tmp/help.$cmd" 2>&1; then
            echo "checkman: $tool $cmd --help failed" >&2
            status=1
            continue
        fi
        long_options <"$tmp/help.$cmd" | sed "s/\$/	$tool $cmd --help/" >>"$tmp/opts"
    done
    # The page as plain text for matching: \- and \(hy are hyphens, \& and
    # \% are nothing.
    sed -e 's/\\-/-/g' -e 's/\\(hy/-/g' -e 's/\\&//g' -e 's/\\%//g' "$page" >"$tmp/page"
    awk -F '	' '!seen[$1]++' "$tmp/opts" >"$tmp/uniq"
    while IFS='	' read -r opt where; do
        count=$((count + 1))
        # the name must not continue: --quantum does not document --quantum-pos
        if ! grep -e "$opt\$" -e "$opt[^A-Za-z0-9_-]" "$tmp/page" >/dev/null; then
            echo "checkman: $tool.1: $opt is not documented (from $where)"
            status=1
        fi
    done <"$tmp/uniq"
done
if [ "$status" = 0 ]; then
    echo "checkman: $count options documented"
fi
exit "$status"
