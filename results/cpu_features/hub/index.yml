command: python benchmarks/publish_best.py benchmarks/sweeps/cpu_features.yml -f results/cpu_features/runs
  --tasks reach_site_features reach_duplo_features --out results/cpu_features/hub
commit: e9e55d2145faf41592f8ef9ad86a083fe31a7a08
machine:
  hostname: vm
  cpu: AMD EPYC
  cpu_capability: AVX2
  cpus: 2
episodes: 50
eval_seed: 2000000
rule: 'beats_<baseline>: the published evaluation''s 95% Student-t interval lies above
  the baseline''s, both over the same episodes (seeds eval_seed .. eval_seed + episodes
  - 1)'
baselines:
  reach_site_features:
    random:
      mean: 3.585577817175141
      ci_low: 0.4165909916716859
      ci_high: 6.754564642678597
    zero:
      mean: 4.081391090087227
      ci_low: -1.2986623171813303
      ci_high: 9.461444497355783
  reach_duplo_features:
    random:
      mean: 6.619945670804661
      ci_low: 1.3132743935589746
      ci_high: 11.926616948050349
    zero:
      mean: 2.4037160380476857e-05
      ci_low: -1.9433447381890447e-05
      ci_high: 6.750776814284416e-05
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
    mean: 6.596934502212323
    ci_low: 0.5977584419466524
    ci_high: 12.596110562477994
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
    mean: 2.618624380516897
    ci_low: 0.00957093808944176
    ci_high: 5.227677822944353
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
    mean: 3.6123194612233624
    ci_low: 0.6121007089105204
    ci_high: 6.6125382135362045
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
    mean: 29.929964251285565
    ci_low: 14.576340561029735
    ci_high: 45.2835879415414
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
    mean: 65.42092064180551
    ci_low: 43.88743963582817
    ci_high: 86.95440164778284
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
    mean: 67.2957564458466
    ci_low: 45.11845818220871
    ci_high: 89.4730547094845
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
    mean: 29.00770826030019
    ci_low: 16.24603756078907
    ci_high: 41.76937895981131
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
    mean: 19.693949870583836
    ci_low: 7.322574934578929
    ci_high: 32.06532480658874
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
    mean: 20.77721694476845
    ci_low: 12.37057748711569
    ci_high: 29.183856402421213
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
    mean: 101.45648058639034
    ci_low: 76.396911068212
    ci_high: 126.51605010456868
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
    mean: 167.57370590833952
    ci_low: 147.0498036513412
    ci_high: 188.09760816533785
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
    mean: 217.55435422968785
    ci_low: 209.78651892023728
    ci_high: 225.3221895391384
  beats_random: true
  beats_zero: true
