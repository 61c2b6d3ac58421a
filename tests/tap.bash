# tap.bash -- sourced by the shell tests (tests/*.sh, tests/long, tests/stress):
# where the programs are, a scratch directory, and the TAP helpers (the
# output prove reads).  POSIX sh, so that /bin/sh scripts can source it too.
#
#   tap_bin              BIN: GRANULAR_BIN (default build/bin), made absolute
#   tap_need FILE...     bail out unless every FILE is an executable
#   tap_tmp NAME         tmp: a new scratch directory, removed at exit; cd there
#   ok STATUS TEXT       one assertion, passed when STATUS is 0
#   skip TEXT            one assertion skipped, TEXT saying why
#   todo STATUS TEXT WHY an assertion about a known defect (prove counts it as
#                        passed either way, and reports it)
#   diag FILE            a file as TAP comments (after a failure)
#   note TEXT            a TAP comment
#   finish               the plan line, and exit 1 if an assertion failed

n=0
failed=0

tap_bin() {
    BIN=${GRANULAR_BIN:-build/bin}
    case $BIN in /*) ;; *) BIN=$PWD/$BIN ;; esac
}

tap_need() {
    for tap_p in "$@"; do
        if [ ! -x "$tap_p" ]; then
            echo "Bail out! no $tap_p: build it with make, or set GRANULAR_BIN"
            exit 1
        fi
    done
}

tap_tmp() {
    tmp=$(mktemp -d "${TMPDIR:-/tmp}/$1.XXXXXX") || exit 1
    trap 'rm -rf "$tmp"' EXIT
    cd "$tmp" || exit 1
}

ok() {
    n=$((n + 1))
    if [ "$1" -eq 0 ]; then
        echo "ok $n - $2"
    else
        echo "not ok $n - $2"
        failed=1
    fi
}

skip() {
    n=$((n + 1))
    echo "ok $n # skip $1"
}

todo() {
    n=$((n + 1))
    if [ "$1" -eq 0 ]; then echo "ok $n - $2 # TODO $3"; else echo "not ok $n - $2 # TODO $3"; fi
}

diag() { sed 's/^/# /' "$1" 2>/dev/null; }

note() { echo "# $*"; }

finish() {
    echo "1..$n"
    exit $failed
}
