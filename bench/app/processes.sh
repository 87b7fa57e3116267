#!/usr/bin/env bash
# Strong scaling of a scene over processes (issue 18, first stage: only the velocity block is
# distributed, core/Parallel.hpp): the same run with the default solver on 1 and 2 OpenMP
# threads and with fluid.velocity_solver = "petsc" on 1 and 2 processes (one thread each),
# interleaved A B C D A B C D (the machine is shared: compare ratios and medians). Prints a
# markdown table of the median wall time per step, the Stokes sub-step's share, and the ratio
# to the default one-thread run.
#   bash bench/app/processes.sh [SCENE] [T_END] [REPEATS]
# Default: configs/dkt_case_a.json to t = 0.3 s (30 steps), 2 repeats.
set -euo pipefail
cd "$(dirname "$0")/../.."
scene=${1:-configs/dkt_case_a.json}
t_end=${2:-0.3}
repeats=${3:-2}
bin=build/dlmfd
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1

labels=("default, 1 thread" "default, 2 threads" "petsc, 1 process" "petsc, 2 processes")
run_case() {  # index, output folder
  local common=(run "$scene" --quiet --force --out "$2" --set "time.end=$t_end" --set output.every=1000000)
  case $1 in
    0) OMP_NUM_THREADS=1 "$bin" "${common[@]}" ;;
    1) OMP_NUM_THREADS=2 "$bin" "${common[@]}" ;;
    2) OMP_NUM_THREADS=1 "$bin" "${common[@]}" --set fluid.velocity_solver=petsc ;;
    3) OMP_NUM_THREADS=1 mpirun -n 2 --oversubscribe "$bin" "${common[@]}" --set fluid.velocity_solver=petsc ;;
  esac
}
for r in $(seq 1 "$repeats"); do
  for c in 0 1 2 3; do
    run_case "$c" "$work/c${c}_r$r"
  done
done
/usr/bin/python3 - "$work" "$repeats" "${labels[@]}" <<'PY'
import json, statistics, sys
work, repeats, labels = sys.argv[1], int(sys.argv[2]), sys.argv[3:]
rows = []
for c, label in enumerate(labels):
    step, stokes = [], []
    for r in range(1, repeats + 1):
        j = json.load(open(f"{work}/c{c}_r{r}/run.json"))
        sub = j["seconds_per_substep"]
        step.append(sum(sub.values()))
        stokes.append(sub.get("stokes_step", 0.0))
    rows.append((label, statistics.median(step), statistics.median(stokes)))
base = rows[0][1]
print("| run | wall per step (ms) | Stokes sub-step (ms) | / default, 1 thread |")
print("|---|---|---|---|")
for label, s, k in rows:
    print(f"| {label} | {1e3 * s:.1f} | {1e3 * k:.1f} | {s / base:.2f} |")
PY
