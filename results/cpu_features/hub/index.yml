command: python benchmarks/publish_best.py benchmarks/sweeps/cpu_features.yml -f results/cpu_features/runs
  --tasks reach_site_features reach_duplo_features --out results/cpu_features/hub
  --folders
commit: b8dcb438a08e18fcb69f3c145709ba025be0ede3
machine:
  hostname: vm
  cpu: AMD EPYC
  cpu_capability: AVX2
  cpus: 2
episodes: 50
baseline_episodes: 30
eval_seed: 2000000
rule: 'beats_<baseline>: the published evaluation''s 95% Student-t interval (its episodes:
  seeds eval_seed .. eval_seed + episodes - 1) lies above the baseline''s (the reports''
  estimate: seeds eval_seed .. eval_seed + baseline_episodes - 1, the evaluation''s
  first episodes)'
baselines:
  reach_site_features:
    random:
      mean: 3.895541409299294
      ci_low: 0.26471064739193073
      ci_high: 7.526372171206658
      returns:
      - 9.0071821169644e-14
      - 35.47429132510743
      - 8.475989445546979e-06
      - 7.166317726520632
      - 2.5227128325254096e-17
      - 3.1537872422522348e-09
      - 7.202262263578792e-15
      - 1.025337640601305e-05
      - 2.2292329145136232e-07
      - 1.1233806475474194e-07
      - 2.853157639291635e-06
      - 17.7854295127735
      - 1.5385021008348265e-11
      - 0.00023018096523715693
      - 38.258252070981484
      - 9.397619581767528e-14
      - 1.1268285800470918e-13
      - 0.7410615140348147
      - 0.001447161923494211
      - 5.253053218778981e-25
      - 0.7344394701481454
      - 1.6780236850488328e-17
      - 0.0001977235470273127
      - 5.276813262180125
      - 0.25253591957235183
      - 0.038862570015217375
      - 3.4361404711871656e-37
      - 2.7112170086455567
      - 1.1641527357925917e-09
      - 8.425124910445339
    zero:
      mean: 6.800610292817557
      ci_low: -2.2417028358245394
      ci_high: 15.842923421459652
      returns:
      - 5.7107843323906175e-18
      - 26.371108635599178
      - 8.015858299445542e-10
      - 5.257437090347398e-07
      - 1.5774584779826295e-20
      - 5.507403302687446e-14
      - 2.397277444570893e-26
      - 2.485491310480312e-05
      - 1.4765735006875825e-07
      - 1.9030254227339286e-08
      - 1.3441210262383846e-08
      - 3.23123937154262e-09
      - 1.369782094687478e-16
      - 0.000744301271832941
      - 0.00041388802970667983
      - 4.2250323093680225e-17
      - 2.0649978858785836e-12
      - 7.764425021726776e-08
      - 0.00011914109017101424
      - 1.2656791973002372e-32
      - 2.9027941323800952e-05
      - 5.190342647868393e-16
      - 0.00031019449632930385
      - 119.79638836122481
      - 4.7024537992731726e-07
      - 1.040444477842656e-11
      - 2.89198539764755e-42
      - 57.84916533234528
      - 1.7571892766092956e-13
      - 3.789807307741404e-06
  reach_duplo_features:
    random:
      mean: 6.467064741445187
      ci_low: -0.6502233246322557
      ci_high: 13.58435280752263
      returns:
      - 0.0007384875805833766
      - 4.5841394800453894e-11
      - 1.852933806648323e-08
      - 2.1943947346606376e-07
      - 1.7563205939578295e-17
      - 0.00039034939144095014
      - 4.278856251829198e-15
      - 1.0004481604554038e-43
      - 3.396709379090033e-17
      - 2.687464397705459
      - 3.931821582156031e-11
      - 4.565203655387569e-14
      - 7.700012241246915e-20
      - 4.1646054986935855e-11
      - 3.202588466771957e-33
      - 0.1410195798998115
      - 1.1103869057991605e-05
      - 3.6429602093727215e-17
      - 28.75862274796313
      - 0.0034749700174265034
      - 3.0948174957946427e-06
      - 1.7225872989131707e-06
      - 11.825909160955124
      - 44.392425539734404
      - 0.9684095028236833
      - 1.1753843728592008e-20
      - 0.0005132466588758313
      - 11.94914590636806
      - 93.2836892248713
      - 0.0001229700168059015
    zero:
      mean: 4.006161331152669e-05
      ci_low: -3.355538950328114e-05
      ci_high: 0.00011367861612633453
      returns:
      - 7.140849416447093e-21
      - 2.570427408428591e-32
      - 2.290474932444342e-48
      - 1.276059916734658e-18
      - 3.1549453236514464e-15
      - 0.0010770829203584275
      - 2.929432810796211e-19
      - 1.7847189601302795e-40
      - 4.698026262948409e-41
      - 4.296778215312732e-35
      - 6.234144563868443e-25
      - 1.8574148747806074e-45
      - 1.1994201122177113e-26
      - 3.5862301150774044e-20
      - 1.4534054842145146e-27
      - 0.00012334656713955722
      - 1.268032946369966e-08
      - 2.4698546229836527e-17
      - 9.420277189700233e-18
      - 8.352434340210521e-41
      - 2.636033852726646e-34
      - 3.614545867484634e-11
      - 1.282153918892896e-28
      - 8.344630817192614e-07
      - 6.547675947356106e-14
      - 1.3751432179322736e-29
      - 1.1285134625636807e-11
      - 2.7588322600653633e-14
      - 5.71720903789593e-07
      - 5.994323048322908e-15
folders:
- folder: vpg-reach_site_features
  algo: vpg
  task: reach_site_features
  seed: 1
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 0.022
    1: 0.17
    2: 0.021
  published_eval:
    mean: 4.8440209654964725
    ci_low: -1.6787796858498147
    ci_high: 11.36682161684276
  published_at_commit: f08f3a334db2aa7a96582220febc6c726bcce5de
  beats_random: false
  beats_zero: false
- folder: trpo-reach_site_features
  algo: trpo
  task: reach_site_features
  seed: 0
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 10.408
    1: 0.206
    2: 0.058
  published_eval:
    mean: 2.4355488260417695
    ci_low: -0.3291042468881247
    ci_high: 5.200201898971663
  published_at_commit: 05c192a3f4c14ccb95d6610ba28b19bbba312827
  beats_random: false
  beats_zero: false
- folder: ppo-reach_site_features
  algo: ppo
  task: reach_site_features
  seed: 1
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 0.134
    1: 4.067
    2: 0.004
  published_eval:
    mean: 8.181948853685602
    ci_low: -3.345444017280178
    ci_high: 19.70934172465138
  published_at_commit: 05c192a3f4c14ccb95d6610ba28b19bbba312827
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
  published_at_commit: e9e55d2145faf41592f8ef9ad86a083fe31a7a08
  beats_random: true
  beats_zero: false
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
  published_at_commit: e9e55d2145faf41592f8ef9ad86a083fe31a7a08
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
  published_at_commit: e9e55d2145faf41592f8ef9ad86a083fe31a7a08
  beats_random: true
  beats_zero: true
- folder: vpg-reach_duplo_features
  algo: vpg
  task: reach_duplo_features
  seed: 0
  chosen_by: highest final evaluation return of seeds [0, 1, 2]
  final_eval_return_by_seed:
    0: 96.259
    1: 48.22
    2: 22.046
  published_eval:
    mean: 46.667136797752654
    ci_low: 28.093193129544098
    ci_high: 65.2410804659612
  published_at_commit: c6a20eb70583a5ef415ea000b064b24e3d547306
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
  published_at_commit: e9e55d2145faf41592f8ef9ad86a083fe31a7a08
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
  published_at_commit: e9e55d2145faf41592f8ef9ad86a083fe31a7a08
  beats_random: false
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
  published_at_commit: e9e55d2145faf41592f8ef9ad86a083fe31a7a08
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
  published_at_commit: e9e55d2145faf41592f8ef9ad86a083fe31a7a08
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
  published_at_commit: e9e55d2145faf41592f8ef9ad86a083fe31a7a08
  beats_random: true
  beats_zero: true
