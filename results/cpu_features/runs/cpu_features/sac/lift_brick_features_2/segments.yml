segments:
- started_at: '2026-12-15T21:50:20+00:00'
  from_step: 0
  host: vm
  pid: 16469
