#!/bin/sh
# Check that the headers granular builds against are present: GSL and zlib.
# On Debian or Ubuntu as root, install what is missing; otherwise stop and
# print the exact command to run.
#
# numpy is optional: the Python reader (python/granular) needs it, and its
# test skips without it.  When Debian's python3 lacks it, it is installed
# with the rest as root (a failure there is a note, not a stop); otherwise
# a note says the command.
cc=${1:-cc}
missing=""
have() { printf '#include <%s>\n' "$1" | "$cc" -E -x c - >/dev/null 2>&1; }
have zlib.h || missing="$missing zlib1g-dev"
have gsl/gsl_fft_complex.h || missing="$missing libgsl-dev"
optional=""
if [ -x /usr/bin/python3 ] && ! /usr/bin/python3 -c 'import numpy' >/dev/null 2>&1; then
    optional=" python3-numpy"
fi
[ -z "$missing$optional" ] && exit 0
apt_install() { apt-get install -y "$@" || { apt-get update && apt-get install -y "$@"; }; }
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    if [ -n "$missing" ]; then
        echo "make: installing missing build dependencies:$missing" >&2
        # shellcheck disable=SC2086
        apt_install $missing >&2 || {
            echo "make: could not install$missing; run: apt-get install -y$missing" >&2
            exit 1
        }
    fi
    if [ -n "$optional" ]; then
        echo "make: installing$optional for the Python reader (optional)" >&2
        # shellcheck disable=SC2086
        apt_install $optional >&2 ||
            echo "make: could not install$optional: the Python reader's test will skip" >&2
    fi
    exit 0
fi
[ -n "$optional" ] &&
    echo "make: note: no numpy for /usr/bin/python3: the Python reader's test will skip (sudo apt-get install -y$optional)" >&2
if [ -n "$missing" ]; then
    echo "make: missing headers for$missing; run: sudo apt-get install -y$missing" >&2
    exit 1
fi
exit 0
