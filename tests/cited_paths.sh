#!/usr/bin/env bash
# cited_paths.sh -- the repository contains every file it cites.  TAP.
#
# A clone has only what is tracked, so a comment, a man page or a report that
# sends the reader to "doc/model.md" or "lib/gs_law.h" must name a file
# the repository has.  Every tracked text file is searched for words that
# look like paths in this tree: a directory of the tree followed by a name
# with an extension (doc/model.md, tests/stress/README.md, man5/gframe.5),
# or a bare name ending in .md.  Each must be a tracked file,
# taken from the top of the tree, from the citing file's directory, or as
# the end of a tracked path (man5/gframe.5 is man/man5/gframe.5).  Generated
# places (out/, build/) and paths with shell or make variables are not
# citations.
. "$(dirname "$0")/tap.bash"
TOP=$(cd "$(dirname "$0")/.." && pwd)
cd "$TOP" || exit 1
if ! git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
    echo "1..0 # skip not a git checkout: the tracked files are unknown"
    exit 0
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
git ls-files >"$tmp/tracked"
dirs=$(sed -n 's|/.*||p' "$tmp/tracked" | sort -u | tr '\n' '|' | sed 's/|$//')
subdirs=$(sed -n 's|^[^/]*/\([^/]*\)/.*|\1|p' "$tmp/tracked" | sort -u | tr '\n' '|' | sed 's/|$//')
missing=0 checked=0
while IFS= read -r f; do
    case $f in tests/fuzz/* | tests/data/* | *.png | *.gfr) continue ;; esac
    grep -Iq . "$f" 2>/dev/null || continue
    grep -oE "(^|[^A-Za-z0-9_./\$-])((($dirs|$subdirs)/)[A-Za-z0-9_./-]*[A-Za-z0-9_-]\.[A-Za-z0-9]+|[A-Za-z0-9_-]+\.md)\b" "$f" |
        sed -E 's/^[^A-Za-z0-9_]//' | sort -u >"$tmp/cites"
    while IFS= read -r p; do
        case $p in out/* | build/* | build-san/* | */out/*) continue ;; esac
        checked=$((checked + 1))
        d=$(dirname "$f")
        if grep -qxF "$p" "$tmp/tracked" || grep -qxF "$d/$p" "$tmp/tracked" || grep -qE "(^|/)$(printf '%s' "$p" | sed 's/[.[\*^$]/\\&/g')\$" "$tmp/tracked"; then
            continue
        fi
        echo "# $f cites $p, which the repository does not have"
        missing=$((missing + 1))
    done <"$tmp/cites"
done <"$tmp/tracked"
[ $missing -eq 0 ] && [ $checked -gt 50 ]
ok $? "every path cited in a tracked file is in the repository ($checked citations checked, $missing missing)"
finish
