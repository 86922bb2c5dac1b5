#!/usr/bin/env bash
# One real run per algorithm on reach_site_features (default protocol), then a summary table
# with the random and zero-action baselines. Exact commands; nothing else is run.
#   BUDGET=20000 SEED=0 bash benchmarks/features_runs.sh
# On this project's 2-core CPU machine the six runs take about 20-30 minutes at BUDGET=20000.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
BUDGET=${BUDGET:-20000}
SEED=${SEED:-0}
TASK=${TASK:-reach_site_features}
LOGS=${LOGS:-logs/features_runs}
OUT=${OUT:-results/features_runs}

for algo in vpg trpo ppo ddpg td3 sac; do
  "$PY" -m harness.train --algo "$algo" --env "$TASK" -n "$BUDGET" --seed "$SEED" \
    --eval-freq "$BUDGET" --eval-episodes 10 -f "$LOGS" --verbose 0
done
mkdir -p "$OUT"
"$PY" benchmarks/summarize_runs.py "$LOGS" --baseline-episodes 10 | tee "$OUT/summary.md"
