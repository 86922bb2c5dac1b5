# Agent steps per second of one run, by device, protocol, observation kind (measured on
# reach_site) or task, and algorithm, used by `python -m harness.sweep plan`.
# Every row comes from real runs, described under `sources`.
machine: 'cpu: vm: 2 CPUs, Linux-6.18.44-fc-v5701-x86_64-with-glibc2.36, 2 runs side
  by side x 1 thread (6 rows); vm: 2 CPUs, Linux-6.18.44-fc-v1782-x86_64-with-glibc2.36,
  2 runs side by side x 1 thread (16 rows); vm: 2 CPUs, Linux-6.18.44-fc-v1782-x86_64-with-glibc2.36,
  1 runs side by side x 1 thread (1 rows); vm: 2 CPUs, Linux-6.18.44-fc-v2836-x86_64-with-glibc2.36,
  2 runs side by side x 1 thread (2 rows); vm: 2 CPUs, Linux-7.3.0-fc-v793-x86_64-with-glibc2.36,
  2 runs side by side x 1 thread (1 rows)'
slots: 2
speeds:
  cpu:
    default:
      features:
        vpg: 260.66
        trpo: 276.11
        ppo: 279.76
        ddpg: 99.68
        td3: 63.2
        sac: 61.1
        tqc: 30.2
        crossq: 29.57
      pixels:
        vpg: 11.69
        trpo: 6.6
        ppo: 9.66
        ddpg: 1.56
        td3: 1.93
        sac: 1.34
        drqv2: 1.64
      reach_duplo_features:
        vpg: 165.63
        trpo: 174.04
        ppo: 176.93
      reach_duplo:
        drqv2: 0.69
    paper:
      features: {}
      pixels:
        vpg: 9.25
        trpo: 5.92
        ppo: 9.76
        ddpg: 1.43
        td3: 1.31
        sac: 1.04
        drqv2: 0.68
  cuda:
    default:
      features: {}
      pixels: {}
    paper:
      features: {}
      pixels: {}
sources:
- command: python benchmarks/sweep_speeds.py --jobs 2
  commit: 8f313826eb6a544f4cf491a954ef9d77f2369599
  date: '2026-12-15T11:32:22+00:00'
  device: cpu
  rows:
  - default/features/vpg
  - default/features/trpo
  - default/features/ppo
  - default/features/ddpg
  - default/features/td3
  - default/features/sac
  - default/pixels/vpg
  - default/pixels/trpo
  - default/pixels/ppo
  - default/pixels/ddpg
  - default/pixels/td3
  - default/pixels/sac
  - default/pixels/drqv2
  - paper/pixels/vpg
  - paper/pixels/trpo
  - paper/pixels/ppo
  - paper/pixels/ddpg
  - paper/pixels/td3
  - paper/pixels/sac
  - paper/pixels/drqv2
  machine: 'vm: 2 CPUs, Linux-6.18.44-fc-v1782-x86_64-with-glibc2.36, 2 runs side
    by side x 1 thread'
- command: python benchmarks/sweep_speeds.py --jobs 1
  commit: afca836ef42d9cb92c6a1c3e703ec12acfb91eca
  date: '2026-12-15T17:17:49+00:00'
  device: cpu
  rows:
  - default/features/td3
  machine: 'vm: 2 CPUs, Linux-6.18.44-fc-v1782-x86_64-with-glibc2.36, 1 runs side
    by side x 1 thread'
- command: python benchmarks/sweep_speeds.py --jobs 1 --window 40.0
  commit: 35604969f2cf03841f907e7b2ed32898f78664aa
  date: '2026-12-18T10:02:02+00:00'
  device: cpu
  machine: 'vm: 2 CPUs, Linux-6.18.44-fc-v2836-x86_64-with-glibc2.36, 1 runs side
    by side x 1 thread'
  wall_time_s: 52
  rows:
  - default/features/vpg
- command: python benchmarks/sweep_speeds.py --jobs 2 --window 40.0
  commit: 8f95b966c412ee57e4ae1bd0dc66e99dd018b262
  date: '2026-12-18T13:02:21+00:00'
  device: cpu
  machine: 'vm: 2 CPUs, Linux-6.18.44-fc-v2836-x86_64-with-glibc2.36, 2 runs side
    by side x 1 thread'
  wall_time_s: 52
  rows:
  - default/features/tqc
  - default/features/crossq
- command: python benchmarks/sweep_speeds.py --jobs 2 --window 40.0
  commit: af1ca9e914999cd28f22eb538138e30bda6566b0
  date: '2026-12-24T05:24:33+00:00'
  device: cpu
  machine: 'vm: 2 CPUs, Linux-6.18.44-fc-v5701-x86_64-with-glibc2.36, 2 runs side
    by side x 1 thread'
  wall_time_s: 151
  rows:
  - default/features/vpg
  - default/features/trpo
  - default/features/ppo
  - default/reach_duplo_features/vpg
  - default/reach_duplo_features/trpo
  - default/reach_duplo_features/ppo
  entries:
    default/features/vpg:
      task: reach_site_features
      digest: 2371c2094faa
    default/features/trpo:
      task: reach_site_features
      digest: c1000766596a
    default/features/ppo:
      task: reach_site_features
      digest: a86312b9c400
    default/reach_duplo_features/vpg:
      task: reach_duplo_features
      digest: 0061836b3317
    default/reach_duplo_features/trpo:
      task: reach_duplo_features
      digest: e4c3f95a0e8a
    default/reach_duplo_features/ppo:
      task: reach_duplo_features
      digest: 7bb486b3cc63
- command: python benchmarks/sweep_speeds.py --jobs 1 --window 60.0
  commit: 51e2b339df4444debc4832f801204e619deb7539
  date: '2026-12-24T12:16:10+00:00'
  device: cpu
  machine: 'vm: 2 CPUs, Linux-7.3.0-fc-v793-x86_64-with-glibc2.36, 1 runs side by
    side x 1 thread'
  wall_time_s: 238
  rows:
  - default/reach_duplo/drqv2
  entries:
    default/reach_duplo/drqv2:
      task: reach_duplo
      digest: 49850f948ec4
- command: python benchmarks/sweep_speeds.py --jobs 2 --window 120.0
  commit: 8b1a6efec5a332ca14176dd9a47b5ca80f9a37dd
  date: '2026-12-24T23:03:34+00:00'
  device: cpu
  machine: 'vm: 2 CPUs, Linux-7.3.0-fc-v793-x86_64-with-glibc2.36, 2 runs side by
    side x 1 thread'
  wall_time_s: 298
  rows:
  - default/reach_duplo/drqv2
  - default/reach_duplo/drqv2
  entries:
    default/reach_duplo/drqv2:
      task: reach_duplo
      digest: 49850f948ec4
