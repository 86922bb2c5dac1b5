segments:
- started_at: '2026-12-24T01:43:58+00:00'
  from_step: 0
  commit: d2282edc49e1a89736f9d62166e04e882e8a1230
  host: vm
  pid: 18246
