#!/bin/sh
# Check that the headers granular builds against are present: GSL and zlib.
# On Debian or Ubuntu as root, install what is missing; otherwise stop and
# print the exact command to run.
cc=${1:-cc}
missing=""
have() { printf '#include <%s>\n' "$1" | "$cc" -E -x c - >/dev/null 2>&1; }
have zlib.h || missing="$missing zlib1g-dev"
have gsl/gsl_fft_complex.h || missing="$missing libgsl-dev"
[ -z "$missing" ] && exit 0
cmd="apt-get install -y$missing"
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "make: installing missing build dependencies:$missing" >&2
    (apt-get install -y$missing || { apt-get update && apt-get install -y$missing; }) >&2 && exit 0
    echo "make: could not install$missing; run: $cmd" >&2
    exit 1
fi
echo "make: missing headers for$missing; run: sudo $cmd" >&2
exit 1
