segments:
- started_at: '2026-12-15T22:08:13+00:00'
  from_step: 0
  host: vm
  pid: 19356
