#!/usr/bin/env bash
# jump_statistics.sh -- the long form of tests/gransim_jump.sh (make
# check-long): 16 seeds of 8 s each, so that a difference between the jump
# and plain integrators of a quarter of the short form's standard error
# would show.
here=$(cd "$(dirname "$0")/.." && pwd)
GRANSIM_JUMP_SEEDS=16 GRANSIM_JUMP_TIME=8 exec bash "$here/gransim_jump.sh"
