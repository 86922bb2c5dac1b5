segments:
- started_at: '2026-12-24T02:21:27+00:00'
  from_step: 0
  commit: d2282edc49e1a89736f9d62166e04e882e8a1230
  host: vm
  pid: 27430
- started_at: '2026-12-24T03:24:47+00:00'
  from_step: 450560
  commit: d2282edc49e1a89736f9d62166e04e882e8a1230
  host: vm
  pid: 13158
