segments:
- started_at: '2026-12-15T13:26:20+00:00'
  from_step: 0
  host: vm
  pid: 5233
- started_at: '2026-12-15T13:58:36+00:00'
  from_step: 20480
  host: vm
  pid: 13126
