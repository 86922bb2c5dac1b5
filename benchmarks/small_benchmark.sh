#!/usr/bin/env bash
# The small real benchmark committed under results/small_benchmark/, with its exact commands.
#
#   bash benchmarks/small_benchmark.sh            # train everything missing, then report + export
#   STAGE=features bash benchmarks/small_benchmark.sh   # one stage: features | pixels | publish | report
#
# Budgets (agent steps, the same for every algorithm of a task, default protocol):
#   - 6 algorithms x {reach_site_features, reach_duplo_features} x seeds {0,1,2}: FEATURES_BUDGET
#     (DrQ-v2 is pixel-only: it has no features entry).
#   - 7 algorithms x reach_site (84x84 pixels, 3 stacked frames, `fast` render profile) x seed 0:
#     PIXEL_BUDGET.
# One run at a time, one torch thread each, so the other core stays free. A run that already
# finished (same algo, task, seed, budget) is skipped, so the script resumes after a break.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PY:-.venv/bin/python}
STAGE=${STAGE:-all}
LOGS=${LOGS:-logs/small_benchmark}
OUT=${OUT:-results/small_benchmark}
PUBLISH_LOGS=${PUBLISH_LOGS:-logs/small_benchmark_publish}
FEATURES_BUDGET=${FEATURES_BUDGET:-15000}
PIXEL_BUDGET=${PIXEL_BUDGET:-2500}
SEEDS=${SEEDS:-"0 1 2"}
FEATURE_TASKS=${FEATURE_TASKS:-"reach_site_features reach_duplo_features"}

finished() {  # finished ALGO TASK SEED BUDGET -> exit 0 when such a run is in $LOGS
  grep -lqs "^status: finished" "$LOGS/$1/$2"_*/"$2"/run.yml 2>/dev/null || return 1
  for record in "$LOGS/$1/$2"_*/"$2"/run.yml; do
    if grep -q "^status: finished" "$record" && grep -q "^seed: $3$" "$record" \
      && grep -q "^n_timesteps: $4$" "$record"; then
      return 0
    fi
  done
  return 1
}

train() {  # train ALGO TASK SEED BUDGET EVAL_FREQ EVAL_EPISODES [extra flags]
  local algo=$1 task=$2 seed=$3 budget=$4 eval_freq=$5 eval_episodes=$6
  shift 6
  if finished "$algo" "$task" "$seed" "$budget"; then
    echo "skip $algo $task seed $seed (finished)"
    return
  fi
  mkdir -p "$LOGS/console"
  echo "train $algo $task seed $seed budget $budget"
  "$PY" -m harness.train --algo "$algo" --env "$task" -n "$budget" --seed "$seed" --num-threads 1 \
    --eval-freq "$eval_freq" --eval-episodes "$eval_episodes" -f "$LOGS" --verbose 0 "$@" \
    > "$LOGS/console/$algo-$task-$seed.log" 2>&1
}

if [[ $STAGE == all || $STAGE == features ]]; then
  for seed in $SEEDS; do
    for task in $FEATURE_TASKS; do
      for algo in vpg trpo ppo ddpg td3 sac; do
        train "$algo" "$task" "$seed" "$FEATURES_BUDGET" 5000 10
      done
    done
  done
fi

if [[ $STAGE == all || $STAGE == pixels ]]; then
  for algo in vpg trpo ppo ddpg td3 sac drqv2; do
    train "$algo" reach_site 0 "$PIXEL_BUDGET" "$PIXEL_BUDGET" 5 --env-kwargs render_quality:fast
  done
fi

if [[ $STAGE == all || $STAGE == publish ]]; then
  # DrQ-v2's default nets make a zip of ~100 MB (two trunks on a 39200-wide encoder output, plus
  # three Adam states), too big to commit; the published DrQ-v2 is a small-network run.
  (
    LOGS=$PUBLISH_LOGS
    train drqv2 reach_site 0 "$PIXEL_BUDGET" "$PIXEL_BUDGET" 5 --env-kwargs render_quality:fast \
      -params "policy_kwargs:{feature_dim: 16, net_arch: [64, 64], features_extractor_kwargs: {n_filters: 4, n_layers: 4}}" \
      buffer_size:10000
  )
fi

if [[ $STAGE == all || $STAGE == report ]]; then
  # The across-task IQM over the two features tasks, where every algorithm but DrQ-v2 has 3 seeds
  # (with the 1-seed pixel task in the set, every algorithm would be cut to 1 run per task).
  "$PY" -m harness.report -f "$LOGS" -o "$OUT" --baseline-episodes 30 --iqm-tasks $FEATURE_TASKS
  # One small published checkpoint folder per algorithm (seed 0), in rl-zoo's hub layout.
  for algo in vpg trpo ppo ddpg td3 sac; do
    "$PY" -m harness.push_to_hub --algo "$algo" --env reach_site_features -f "$LOGS" --exp-id 1 \
      --repo-id "rmbench-sb3/$algo-reach_site_features" --output-dir "$OUT/hub/$algo-reach_site_features" \
      --offline --n-eval-episodes 10 --video-length 0 --num-threads 1
  done
  "$PY" -m harness.push_to_hub --algo drqv2 --env reach_site -f "$PUBLISH_LOGS" --exp-id 1 \
    --repo-id "rmbench-sb3/drqv2-reach_site" --output-dir "$OUT/hub/drqv2-reach_site" \
    --offline --n-eval-episodes 3 --video-length 125 --num-threads 1
fi
