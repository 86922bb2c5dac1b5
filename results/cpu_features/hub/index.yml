command: python benchmarks/publish_best.py benchmarks/sweeps/cpu_features.yml -f results/cpu_features/runs
  --tasks reach_site_features reach_duplo_features --out results/cpu_features/hub
  --folders vpg-reach_site_features
commit: f08f3a334db2aa7a96582220febc6c726bcce5de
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
      - 3.696269972964594e-24
      - 9.994706763653083e-47
      - 8.847532785207126e-12
      - 2.9338347515198886
      - 0.0003114234710049207
      - 5.747468675585158e-05
      - 59.41060613266157
      - 6.203069120482838e-14
      - 4.113523083171723e-31
      - 0.004215866236294847
      - 1.7857645941895557e-09
      - 1.1383711576712078e-07
      - 0.01932050868220931
      - 0.044296839981076586
      - 8.167322371676712e-27
      - 1.2572990508929607e-24
      - 1.151984631622445e-17
      - 5.466907534963977e-06
      - 1.2265131677486558e-13
      - 8.809536332330346e-21
    zero:
      mean: 4.081391090087227
      ci_low: -1.2986623171813303
      ci_high: 9.461444497355783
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
      - 3.393646426624964e-41
      - 3.037967825141264e-51
      - 1.3698921926288472e-11
      - 1.0062690771152775e-12
      - 0.051069783313062014
      - 8.542579191522909e-06
      - 2.7690942456776654e-19
      - 5.322698124052506e-10
      - 1.2502816766981666e-28
      - 5.657020883337052e-06
      - 7.481390601440777e-55
      - 3.511488013490954e-14
      - 1.528096925071586e-10
      - 0.00016171075978871845
      - 5.228435155638945e-73
      - 1.2283476544460386e-22
      - 2.0700607770891193e-23
      - 2.5461869870829558e-08
      - 6.32495040032641e-19
      - 2.45406625050912e-21
  reach_duplo_features:
    random:
      mean: 6.619945670804661
      ci_low: 1.3132743935589746
      ci_high: 11.926616948050349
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
      - 16.85657394584128
      - 1.9340767361180768e-29
      - 9.66756237286114e-09
      - 3.8276004456296323e-10
      - 3.205062162116071e-05
      - 1.893055827361446e-10
      - 4.900808230530444e-09
      - 3.5185751373436637e-10
      - 78.99461249309392
      - 3.0356115630702063e-31
      - 4.676011857131395e-08
      - 3.4055482717753396
      - 7.957957880508557
      - 0.0005828821741843034
      - 2.234400655273243e-15
      - 2.845482381165197e-06
      - 29.766479563715446
      - 3.0604968101783206e-11
      - 5.5042322028557975e-06
      - 0.003545797149479485
    zero:
      mean: 2.4037160380476857e-05
      ci_low: -1.9433447381890447e-05
      ci_high: 6.750776814284416e-05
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
      - 6.988411415846896e-10
      - 3.347798589061309e-37
      - 1.112368477334838e-31
      - 2.94562867475947e-22
      - 4.385162124837664e-11
      - 2.5133662948263622e-17
      - 7.329919517385547e-16
      - 2.167721097334791e-18
      - 1.349762664183697e-09
      - 6.091176750369487e-28
      - 1.5017586196310016e-38
      - 2.9628156527356334e-11
      - 1.6465714592045722e-15
      - 1.5484576675582284e-11
      - 6.993682173654618e-53
      - 1.6366603454509283e-18
      - 7.482107033368017e-09
      - 1.0603775774611632e-25
      - 3.400738910008743e-16
      - 1.0024157263679356e-16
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
