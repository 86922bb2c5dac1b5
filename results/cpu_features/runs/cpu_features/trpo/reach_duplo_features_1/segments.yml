segments:
- started_at: '2026-12-15T13:20:36+00:00'
  from_step: 0
  host: vm
  pid: 3922
