#!/usr/bin/env bash
# Tuning study of one on-policy algorithm on reach_site_features, or on $TASK (issue 21):
#   TPE over the sampler's space (harness/algorithms/samplers.py: rl-zoo's normalize, n_envs, rollout size,
#   initial log-std, entropy bonus where the algorithm has one, batch size, learning rates,
#   discounts, GAE lambda, network), median pruner; each trial trains 2 seeds x BUDGET agent
#   steps, evaluated (10 deterministic episodes per seed) every BUDGET/6 steps; the objective is
#   the seed mean of the final evaluation. Trial k uses seeds 2k and 2k+1.
# The study lives in $OUT/<algo>/<algo>-<task>.db (SQLite): run the same command
# again to add trials until --max-total-trials; a worker stopped with SIGTERM marks its trial FAIL.
#   bash benchmarks/tune_onpolicy.sh ppo      # one core; about an hour per trial that is not pruned (2 studies side by side)
#   TASK=reach_duplo_features bash benchmarks/tune_onpolicy.sh ppo   # into logs/tune_onpolicy_reach_duplo_features
#   python benchmarks/summarize_tuning.py --algo ppo --recipe "bash benchmarks/tune_onpolicy.sh ppo" \
#       --study-dir logs/tune_onpolicy --results results/onpolicy_tuning/ppo --copy-study
set -euo pipefail
cd "$(dirname "$0")/.."
ALGO=${1:?usage: tune_onpolicy.sh vpg|trpo|ppo}
PY=${PY:-.venv/bin/python}
TASK=${TASK:-reach_site_features}
# Each task's study in its own folder: best.yml and meta.txt are per study.
if [ "$TASK" = reach_site_features ]; then OUT=${OUT:-logs/tune_onpolicy}; else OUT=${OUT:-logs/tune_onpolicy_$TASK}; fi
TRIALS=${TRIALS:-8}
BUDGET=${BUDGET:-300000}
export OMP_NUM_THREADS=1

mkdir -p "$OUT/$ALGO"
{
  echo "commit: $(git rev-parse HEAD)"
  echo "dirty: $(if git diff --quiet HEAD -- harness wrappers drqv2 vpg hyperparams; then echo false; else echo true; fi)"
  echo "started: $(date -u +%FT%TZ)"
  echo "machine: $(hostname), $(nproc --all) CPU cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
} >> "$OUT/$ALGO/meta.txt"
study=("$PY" -m harness.train --algo "$ALGO" --env "$TASK" -optimize -n "$BUDGET" --max-total-trials "$TRIALS"
  --n-seeds 2 --n-evaluations 6 --eval-episodes 10 --sampler tpe --pruner median --n-startup-trials 5
  --seed 0 --num-threads 1 -f "$OUT" --study-name "$ALGO-$TASK" --export-best "$OUT/$ALGO/best.yml")
echo "study: python ${study[*]:1}" >> "$OUT/$ALGO/meta.txt"  # the interpreter as python: no local path
"${study[@]}"
echo "stopped: $(date -u +%FT%TZ)" >> "$OUT/$ALGO/meta.txt"
