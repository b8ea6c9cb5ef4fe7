#!/bin/sh
# Host benchmark (issue 3): the disc galaxy of bench/data/host_bench_ic.hdf5 with bench/host_bench.yml, on
# 1 rank and on 2 ranks (OMP_NUM_THREADS=1 each), H2GAL_BENCH_PAIRS times alternately (default 1).  Prints wall
# time, steps, particle updates (sum of the active particles over the steps), updates per second per core, the
# 2-rank speed-up of each pair and their median, and h2gal's time split and load imbalance.
#
# usage: run_host_bench.sh H2GAL IC_FILE PARAM_FILE WORK_DIR [MPIEXEC]
# (the target bench_host of bench/host.cmake runs it; MPIEXEC defaults to mpirun)
set -u
h2gal=$1
ic=$2
params=$3
work=$4
mpiexec=${5:-mpirun}

if [ ! -f "$ic" ]; then
  echo "run_host_bench.sh: initial conditions $ic not found" >&2
  exit 1
fi
mkdir -p "$work" || exit 1
case $ic in /*) ;; *) ic="$(pwd)/$ic" ;; esac
# the parameter file with the ICs' absolute path
sed "s#^\( *file: *\).*host_bench_ic.hdf5.*#\1\"$ic\"#" "$params" > "$work/host_bench.yml"

export OMP_NUM_THREADS=1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

# compute LOG: the ranks' mean compute time (tree + gravity + density + force) from h2gal's time split
compute() {
  grep "time split" "$1" | awk '{ c += $7 + $9 + $11 + $13; n++ } END { if (n) printf "%.2f", c / n }'
}

# report NAME LOG N_RANKS: the figures of one run (from h2gal's last two lines)
report() {
  done_line=$(grep "h2gal: done:" "$2" | tail -n 1)
  if [ -z "$done_line" ]; then
    echo "$1: FAILED (see $2):"
    tail -n 5 "$2" | sed 's/^/    /'
    return 1
  fi
  echo "$done_line" | awk -v name="$1" -v ranks="$3" '{
    steps = $3; updates = $5; wall = $9;
    printf "%s: wall %.1f s, %d steps, %d particle updates, %.4g updates/s per core (%d core(s))\n",
           name, wall, steps, updates, updates / wall / ranks, ranks }'
  grep -E "time split|load imbalance" "$2" | sed "s/^h2gal: /    /"
  return 0
}

pairs=${H2GAL_BENCH_PAIRS:-1}
echo "host benchmark: $(grep -c . "$work/host_bench.yml") parameter lines in $work/host_bench.yml, ICs $ic;" \
  "$pairs pair(s) of runs (H2GAL_BENCH_PAIRS)"
# alternating 1-rank and 2-rank runs: on a shared machine the speed drifts, so each pair is compared and
# the median of the pairs' speed-ups is printed
ratios=""
walls1=""
walls2=""
k=1
while [ "$k" -le "$pairs" ]; do
  (cd "$work" && rm -rf np1 && mkdir np1 && cd np1 && "$h2gal" ../host_bench.yml > run.log 2>&1)
  report "1 rank " "$work/np1/run.log" 1
  ok1=$?
  (cd "$work" && rm -rf np2 && mkdir np2 && cd np2 &&
    "$mpiexec" --oversubscribe -np 2 "$h2gal" ../host_bench.yml > run.log 2>&1)
  report "2 ranks" "$work/np2/run.log" 2
  ok2=$?
  if [ $ok1 -eq 0 ] && [ $ok2 -eq 0 ]; then
    w1=$(grep "h2gal: done:" "$work/np1/run.log" | tail -n 1 | awk '{print $9}')
    w2=$(grep "h2gal: done:" "$work/np2/run.log" | tail -n 1 | awk '{print $9}')
    r=$(awk -v a="$w1" -v b="$w2" 'BEGIN { printf "%.3f", a / b }')
    ratios="$ratios $r"
    walls1="$walls1 $w1"
    walls2="$walls2 $w2"
    echo "pair $k: 2-rank speed-up (wall 1 rank / wall 2 ranks): $r"
    # the 2 ranks share the 1-rank compute without loss (hydro/README.md, Benchmark): much more than half of
    # it per rank means the two cores were not independent during the run (a shared host), not a parallel cost
    c1=$(compute "$work/np1/run.log")
    c2=$(compute "$work/np2/run.log")
    awk -v a="$c1" -v b="$c2" -v k="$k" 'BEGIN { if (a > 0 && 2 * b > 1.1 * a)
      printf "pair %d: warning: the 2 ranks computed %.1f s each (mean), %.2f x half the 1-rank %.1f s: the cores were shared " \
             "during the 2-rank run (machine contention), so this speed-up is not the code'"'"'s\n", k, b, 2 * b / a, a }'
  fi
  k=$((k + 1))
done
if [ -n "$ratios" ]; then
  echo "$ratios" | tr ' ' '\n' | grep . | sort -n | awk '{ v[NR] = $1 } END {
    med = NR % 2 ? v[(NR + 1) / 2] : 0.5 * (v[NR / 2] + v[NR / 2 + 1]);
    printf "2-rank speed-up: median %.2f of %d pair(s) (range %.2f-%.2f)\n", med, NR, v[1], v[NR] }'
  # noise on a shared machine only adds time: the fastest run of each kind is the least disturbed one
  best1=$(echo "$walls1" | tr ' ' '\n' | grep . | sort -n | head -n 1)
  best2=$(echo "$walls2" | tr ' ' '\n' | grep . | sort -n | head -n 1)
  awk -v a="$best1" -v b="$best2" 'BEGIN { printf "2-rank speed-up, fastest against fastest: %.1f s / %.1f s = %.2f\n", a, b, a / b }'
fi
echo "reference (issue 3): fastest public peer ~5.2e4 updates/s on one core, 1.4x that on 2 ranks;"
echo "target >= 5.2e4 updates/s per core and >= 1.8x on 2 ranks"
exit 0
