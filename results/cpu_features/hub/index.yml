command: python benchmarks/publish_best.py benchmarks/sweeps/cpu_features.yml -f results/cpu_features/runs
  --tasks reach_site_features reach_duplo_features --out results/cpu_features/hub
commit: 54ccfa3b8bf33d1099bacf204b7eda961031de15
machine: vm
episodes: 50
eval_seed: 2000000
rule: 'beats_<baseline>: the published evaluation''s 95% Student-t interval lies above
  the baseline''s, both over the same episodes (seeds eval_seed .. eval_seed + episodes
  - 1)'
baselines:
  reach_site_features:
    random:
      mean: 3.5855778171751562
      ci_low: 0.4165909916714621
      ci_high: 6.754564642678851
    zero:
      mean: 4.081391090087255
      ci_low: -1.2986623171813214
      ci_high: 9.461444497355831
  reach_duplo_features:
    random:
      mean: 6.619945673453171
      ci_low: 1.3132743932108397
      ci_high: 11.926616953695502
    zero:
      mean: 2.403716038051115e-05
      ci_low: -1.9433447381857843e-05
      ci_high: 6.750776814288014e-05
folders:
- folder: vpg-reach_site_features
  algo: vpg
  task: reach_site_features
  seed: 1
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 0.579
    1: 7.148
    2: 1.312
  published_eval:
    mean: 6.5969355686255415
    ci_low: 0.5977581173107414
    ci_high: 12.596113019940342
  beats_random: false
  beats_zero: false
- folder: trpo-reach_site_features
  algo: trpo
  task: reach_site_features
  seed: 1
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 5.232
    1: 6.029
    2: 1.111
  published_eval:
    mean: 2.618624220811083
    ci_low: 0.009570883583219114
    ci_high: 5.2276775580389465
  beats_random: false
  beats_zero: false
- folder: ppo-reach_site_features
  algo: ppo
  task: reach_site_features
  seed: 0
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 1.108
    1: 0.344
    2: 1.105
  published_eval:
    mean: 3.6123193376601175
    ci_low: 0.6121002607317032
    ci_high: 6.612538414588531
  beats_random: false
  beats_zero: false
- folder: ddpg-reach_site_features
  algo: ddpg
  task: reach_site_features
  seed: 0
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 22.069
    1: 10.355
    2: 6.966
  published_eval:
    mean: 28.640732750425297
    ci_low: 13.400091842509184
    ci_high: 43.88137365834141
  beats_random: true
  beats_zero: true
- folder: td3-reach_site_features
  algo: td3
  task: reach_site_features
  seed: 1
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 96.383
    1: 125.431
    2: 87.672
  published_eval:
    mean: 65.59004065472895
    ci_low: 43.93124357934931
    ci_high: 87.24883773010859
  beats_random: true
  beats_zero: true
- folder: sac-reach_site_features
  algo: sac
  task: reach_site_features
  seed: 1
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 67.873
    1: 70.501
    2: 6.327
  published_eval:
    mean: 67.2976908414601
    ci_low: 45.1203048392108
    ci_high: 89.47507684370939
  beats_random: true
  beats_zero: true
- folder: vpg-reach_duplo_features
  algo: vpg
  task: reach_duplo_features
  seed: 1
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 30.226
    1: 42.726
    2: 29.955
  published_eval:
    mean: 29.24591660924129
    ci_low: 16.398548768110714
    ci_high: 42.09328445037187
  beats_random: true
  beats_zero: true
- folder: trpo-reach_duplo_features
  algo: trpo
  task: reach_duplo_features
  seed: 0
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 58.706
    1: 16.67
    2: 30.631
  published_eval:
    mean: 20.285266254320792
    ci_low: 7.516194453114263
    ci_high: 33.054338055527325
  beats_random: false
  beats_zero: true
- folder: ppo-reach_duplo_features
  algo: ppo
  task: reach_duplo_features
  seed: 0
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 34.719
    1: 30.498
    2: 20.209
  published_eval:
    mean: 22.606404595881386
    ci_low: 13.281446954092354
    ci_high: 31.93136223767042
  beats_random: true
  beats_zero: true
- folder: ddpg-reach_duplo_features
  algo: ddpg
  task: reach_duplo_features
  seed: 1
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 26.485
    1: 81.366
    2: 8.436
  published_eval:
    mean: 102.18519164063086
    ci_low: 77.3924914540761
    ci_high: 126.97789182718563
  beats_random: true
  beats_zero: true
- folder: td3-reach_duplo_features
  algo: td3
  task: reach_duplo_features
  seed: 2
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 135.286
    1: 142.243
    2: 162.299
  published_eval:
    mean: 168.01708582340103
    ci_low: 146.68681106845497
    ci_high: 189.3473605783471
  beats_random: true
  beats_zero: true
- folder: sac-reach_duplo_features
  algo: sac
  task: reach_duplo_features
  seed: 0
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 215.102
    1: 211.16
    2: 171.099
  published_eval:
    mean: 219.6115561105957
    ci_low: 213.84459362252935
    ci_high: 225.37851859866205
  beats_random: true
  beats_zero: true
