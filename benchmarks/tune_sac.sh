#!/usr/bin/env bash
# A small real tuning study and its check on fresh seeds (issue 6):
#   1. 20 TPE trials of SAC on reach_site_features, median pruner, each trial 2 seeds x BUDGET
#      agent steps, evaluated (10 deterministic episodes per seed) after 1/3, 2/3 and all of it;
#   2. the best trial's exported YAML against the default entry (and the default with
#      learning_starts 1000, since the default's 5000 exceeds the budget), on FRESH seeds never
#      used by the study (trial k used seeds 2k and 2k+1), BUDGET steps, 20 evaluation episodes;
#   3. benchmarks/summarize_tuning.py writes results/tuning/summary.md and copies the best YAML.
# One torch thread throughout (a 2-core machine shared with other work).
#   bash benchmarks/tune_sac.sh            # about 30 + 10 minutes on one core
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
OUT=${OUT:-logs/tune_sac}
TRIALS=${TRIALS:-20}
BUDGET=${BUDGET:-3000}
SEEDS=${SEEDS:-2}
FRESH=${FRESH:-"900001 900002 900003 900004 900005"}
RESULTS=${RESULTS:-results/tuning}
export OMP_NUM_THREADS=1
TASK=reach_site_features
STUDY=sac-$TASK

mkdir -p "$OUT"
{
  echo "commit: $(git rev-parse HEAD)"
  echo "dirty: $(if git diff --quiet HEAD -- harness wrappers drqv2 hyperparams; then echo false; else echo true; fi)"
  echo "started: $(date -u +%FT%TZ)"
  echo "machine: $(hostname), $(nproc --all) CPU cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
  echo "budget: $BUDGET agent steps x $SEEDS seeds per trial, $TRIALS trials; fresh seeds: $FRESH"
} > "$OUT/meta.txt"

study=("$PY" -m harness.train --algo sac --env "$TASK" -optimize -n "$BUDGET" --n-trials "$TRIALS"
  --n-seeds "$SEEDS" --n-evaluations 3 --eval-episodes 10 --sampler tpe --pruner median --n-startup-trials 5
  --seed 0 --num-threads 1 -f "$OUT" --study-name "$STUDY" --export-best "$OUT/best.yml")
echo "study: ${study[*]}" >> "$OUT/meta.txt"
"${study[@]}"
echo "study_finished: $(date -u +%FT%TZ)" >> "$OUT/meta.txt"

fresh=(--algo sac --env "$TASK" -n "$BUDGET" --eval-freq "$BUDGET" --eval-episodes 20 --verbose 0 --num-threads 1)
for seed in $FRESH; do
  "$PY" -m harness.train "${fresh[@]}" --seed "$seed" -f "$OUT/fresh/best" -conf "$OUT/best.yml"
  "$PY" -m harness.train "${fresh[@]}" --seed "$seed" -f "$OUT/fresh/default"
  "$PY" -m harness.train "${fresh[@]}" --seed "$seed" -f "$OUT/fresh/default_ls1000" -params learning_starts:1000
done
echo "fresh: python -m harness.train ${fresh[*]} --seed S -f $OUT/fresh/{best: -conf $OUT/best.yml, default, default_ls1000: -params learning_starts:1000}" >> "$OUT/meta.txt"
echo "finished: $(date -u +%FT%TZ)" >> "$OUT/meta.txt"

"$PY" benchmarks/summarize_tuning.py --study-dir "$OUT" --results "$RESULTS"
