#!/usr/bin/env bash
# One real run per algorithm on reach_site_features (default protocol), then a summary table
# with the random and zero-action baselines. Exact commands; nothing else is run.
#   BUDGET=20000 SEED=0 bash benchmarks/features_runs.sh
# Each run uses one torch thread (small MLPs gain nothing from more) and two runs go side by
# side, one per core of this project's 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
BUDGET=${BUDGET:-30000}
SEED=${SEED:-0}
TASK=${TASK:-reach_site_features}
LOGS=${LOGS:-logs/features_runs}
OUT=${OUT:-results/features_runs}

run() {
  "$PY" -m harness.train --algo "$1" --env "$TASK" -n "$BUDGET" --seed "$SEED" --num-threads 1 \
    --eval-freq "$BUDGET" --eval-episodes 20 -f "$LOGS" --verbose 0 > "$LOGS/$1.log" 2>&1
}
mkdir -p "$LOGS"
for pair in "sac vpg" "td3 trpo" "ddpg ppo"; do
  set -- $pair
  run "$1" & run "$2" & wait
done
# The table, baselines and figures (results/features_runs/summary.md came from this recipe's
# earlier summary script, at commit 763de05).
"$PY" -m harness.report -f "$LOGS" -o "$OUT" --baseline-episodes 100
