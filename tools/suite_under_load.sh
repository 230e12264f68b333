#!/usr/bin/env bash
# The suite (the README's test command) N times in a row beside CPU hogs: issue 25's
# "robust under load" check.  From the repository, with the venv made:
#
#     tools/suite_under_load.sh [RUNS] [HOGS]      # default 10 runs, 1 hog
#
# Each hog is `python3 -c 'while True: pass'`.  One line per run (exit code, wall seconds,
# pytest's summary) on stdout; each run's output in $TMPDIR/suite-under-load/runN.txt.
# Exits 1 when any run failed.
set -u
runs=${1:-10}
hogs=${2:-1}
out="${TMPDIR:-/tmp}/suite-under-load"
mkdir -p "$out"
pids=()
for _ in $(seq 1 "$hogs"); do python3 -c 'while True: pass' & pids+=($!); done
trap 'kill "${pids[@]}" 2>/dev/null' EXIT
echo "commit $(git rev-parse --short HEAD), $hogs CPU hog(s) beside the suite"
failed=0
for i in $(seq 1 "$runs"); do
  start=$(date +%s)
  .venv/bin/python -m pytest -q > "$out/run$i.txt" 2>&1
  rc=$?
  [ "$rc" -eq 0 ] || failed=1
  echo "run $i: exit $rc, $(( $(date +%s) - start )) s: $(tail -1 "$out/run$i.txt")"
done
exit "$failed"
