#!/bin/sh
# run.sh -- one realisation of the paper's scene in LAMMPS, converted to our
# text trajectory format.
#
#   run.sh [-o OUT] [-w WORKDIR] [-s SEED] [-n] [NAME=VALUE ...]
#
#   -o OUT      write the trajectory to OUT (default: stdout)
#   -w WORKDIR  keep LAMMPS's files there (default: a new /tmp/lammps-work/run.XXXXXX)
#   -s SEED     seed of the substrate and of the grains' placement (default 1)
#   -n          no conversion: only run LAMMPS (for timing), no trajectory
#   NAME=VALUE  passed to paper.in as -var NAME VALUE, e.g. phi=0.25 A=0.05
#               en=1.0 ttrans=1 trec=3 tdump=0.01 muce=0 treg=1 nbevery=10;
#               sub=FILE uses an existing substrate instead of generating one
#
# Steps: mksub.py makes a random substrate (4100 scatterers, 16 x 16, minimum
# distance 0.2, periodic); lmp runs paper.in (transient, then the recorded
# run with a dump every tdump); lmp2txt.py converts the dump (lab-frame z, vz)
# and checks it.  Timing goes to stderr: LAMMPS's own loop time per simulated
# second and per step, separately for the transient (no output) and the
# recorded run (with the dump), from LAMMPS's "Loop time" lines.
set -eu
here=$(cd "$(dirname "$0")" && pwd)
out=-
work=
seed=1
convert=1
kvs=
usage() { sed -n '2,21p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do          # options and NAME=VALUE in any order
  case $1 in
    -o) out=$2; shift 2 ;;
    -w) work=$2; shift 2 ;;
    -s) seed=$2; shift 2 ;;
    -n) convert=0; shift ;;
    -h|--help) usage; exit 0 ;;
    *=*) kvs="$kvs $1"; shift ;;
    *) echo "run.sh: unexpected argument '$1'" >&2; usage >&2; exit 2 ;;
  esac
done

if [ -z "$work" ]; then
  mkdir -p /tmp/lammps-work
  work=$(mktemp -d /tmp/lammps-work/run.XXXXXX)
fi
mkdir -p "$work"
PY=/usr/bin/python3
LMP=${LMP:-lmp}
# this Open MPI build probes interconnect plugins it does not have; keep quiet
export OMPI_MCA_mtl='^ofi,psm' OMPI_MCA_btl='^ofi'
export OMP_NUM_THREADS=1

sub=
vars=
for kv in $kvs; do
  case $kv in
    sub=*) sub=${kv#sub=} ;;
    *) vars="$vars -var ${kv%%=*} ${kv#*=}" ;;
  esac
done
if [ -z "$sub" ]; then
  sub=$work/sub.data
  $PY "$here/mksub.py" -s "$seed" -o "$sub"
fi

echo "run.sh: LAMMPS in $work (seed $seed)" >&2
t0=$(date +%s.%N)
# shellcheck disable=SC2086
(cd "$work" && $LMP -in "$here/paper.in" -log log.lammps -screen none \
    -var sub "$sub" -var seed "$seed" -var dump traj.dump -var params params.txt $vars) || {
  echo "run.sh: lmp failed; tail of $work/log.lammps:" >&2
  tail -20 "$work/log.lammps" >&2
  exit 1
}
t1=$(date +%s.%N)

# LAMMPS timing: the last two "Loop time" lines are the transient and the
# recorded run (the first one is the placement minimisation)
dt=$(sed -n 's/^dt = //p' "$work/params.txt")
awk -v dt="$dt" -v wall="$(echo "$t1 - $t0" | bc)" '
  /^Loop time of/ { n++; T[n] = $4; S[n] = $9 }
  /^Dangerous builds/ { dang = $4 }
  END {
    if (n < 3) { print "run.sh: could not find the run timings" > "/dev/stderr"; exit 1 }
    split("transient (no dump)|recorded (with dump)", name, "|")
    tt = 0; ss = 0
    for (k = n - 1; k <= n; k++) {
      i = k - n + 2
      if (S[k] > 0)
        printf "run.sh: %-21s %9d steps %9.2f s wall  %8.2f wall s per simulated s  %7.2f us/step\n",
          name[i], S[k], T[k], T[k] / (S[k] * dt), T[k] / S[k] * 1e6 > "/dev/stderr"
      tt += T[k]; ss += S[k]
    }
    printf "run.sh: %-21s %9d steps %9.2f s wall  %8.2f wall s per simulated s  %7.2f us/step\n",
      "both", ss, tt, tt / (ss * dt), tt / ss * 1e6 > "/dev/stderr"
    printf "run.sh: lmp process wall time %.2f s; dangerous neighbour builds: %s\n", wall, dang > "/dev/stderr"
  }' "$work/log.lammps"

if [ "$convert" = 1 ]; then
  if [ "$out" = - ]; then
    $PY "$here/lmp2txt.py" --check "$work/params.txt" "$work/traj.dump"
  else
    $PY "$here/lmp2txt.py" --check -o "$out" "$work/params.txt" "$work/traj.dump"
  fi
fi
