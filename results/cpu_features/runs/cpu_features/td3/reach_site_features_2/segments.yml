segments:
- started_at: '2026-12-15T15:41:11+00:00'
  from_step: 0
  host: vm
  pid: 9391
- started_at: '2026-12-15T16:19:36+00:00'
  from_step: 50000
  host: vm
  pid: 15171
