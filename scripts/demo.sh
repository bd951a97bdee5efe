#!/usr/bin/env bash
# The demo: install dependencies, build the runners, simulate a scene, run the LiDAR-inertial
# estimator on it, evaluate against the simulator's ground truth and write the plots.
#   scripts/demo.sh                  # scene a, seed 1, output in out/demo
#   SCENE=c SEED=7 OUT=/tmp/x scripts/demo.sh
set -euo pipefail
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$ROOT"
SCENE=${SCENE:-a}
SEED=${SEED:-1}
OUT=${OUT:-out/demo}
CONFIG=${CONFIG:-configs/lio.yaml}
JOBS=${JOBS:-$(nproc)}

bash scripts/setup-deps.sh
cmake -S . -B build/release -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS_RELEASE="-O2" >/dev/null
cmake --build build/release -j "$JOBS" --target lpvimo_sim lpvimo_run lpvimo_eval
BIN=build/release/examples

start=$(date +%s)
rm -rf "$OUT"
mkdir -p "$OUT"
echo "== simulating scene $SCENE (seed $SEED) =="
"$BIN/lpvimo_sim/lpvimo_sim" --scene "$SCENE" --seed "$SEED" --no-camera --out "$OUT/dataset"
echo "== running the estimator ($CONFIG) =="
"$BIN/lpvimo_run/lpvimo_run" --dataset "$OUT/dataset" --config "$CONFIG" --out "$OUT/run"
echo "== evaluating (first-pose aligned, as in the paper's Table 1) =="
"$BIN/lpvimo_eval/lpvimo_eval" --ref "$OUT/dataset/state_groundtruth_estimate0/data.csv" \
  --est "$OUT/run/trajectory.tum" --est-name "lpvimo LIO" --align origin --out "$OUT/eval"
echo "== demo done in $(( $(date +%s) - start )) s: plots in $OUT/eval, trajectory in $OUT/run =="
