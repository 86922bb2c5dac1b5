segments:
- started_at: '2026-12-24T12:16:27+00:00'
  from_step: 0
  commit: 51e2b339df4444debc4832f801204e619deb7539
  host: vm
  pid: 3399
- started_at: '2026-12-24T14:47:47+00:00'
  from_step: 8746
  commit: 5d55493ab57300c6319ba68996d9b72b62d722a6
  host: vm
  pid: 8344
- started_at: '2026-12-24T15:26:26+00:00'
  from_step: 9488
  commit: 20fc94fbb75c5d4be97c633999e597b3e94f96d8
  host: vm
  pid: 18370
- started_at: '2026-12-24T17:58:53+00:00'
  from_step: 13682
  commit: null
  host: vm
  pid: 10874
- started_at: '2026-12-24T18:36:52+00:00'
  from_step: 13682
  commit: null
  host: vm
  pid: 19139
- started_at: '2026-12-24T18:47:06+00:00'
  from_step: 14100
  commit: b8dcb438a08e18fcb69f3c145709ba025be0ede3
  host: vm
  pid: 22650
- started_at: '2026-12-24T21:55:53+00:00'
  from_step: 20078
  commit: 2a049e9fa94f752af1f3de2de0c90ec5e82d21f7
  host: vm
  pid: 18040
- started_at: '2026-12-25T00:27:17+00:00'
  from_step: 27332
  commit: f1a330d92ed95abb337ff1e975fc07c5e754aac4
  host: vm
  pid: 28726
- started_at: '2026-12-25T01:16:16+00:00'
  from_step: 28324
  commit: d884c7ea5295d88155b70ef02f0cb07a36754fb5
  host: vm
  pid: 5082
- started_at: '2026-12-25T03:45:35+00:00'
  from_step: 36700
  commit: 3bf291476121dd91e1b1f16c6f7491dfa1d04afb
  host: vm
  pid: 11597
- started_at: '2026-12-25T04:34:35+00:00'
  from_step: 37730
  commit: d721ead43376120b28c1a77237823a9e8e834eca
  host: vm
  pid: 20971
- started_at: '2026-12-25T07:01:29+00:00'
  from_step: 48044
  commit: 548ceda996c0b8dead00b0ed60075cf97ab11ca6
  host: vm
  pid: 22134
- started_at: '2026-12-25T07:48:39+00:00'
  from_step: 49354
  commit: f9b526431b2349eabf29470b2b53afffaab93696
  host: vm
  pid: 31505
