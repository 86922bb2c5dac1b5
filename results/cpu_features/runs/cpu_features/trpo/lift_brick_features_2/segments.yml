segments:
- started_at: '2026-12-15T21:19:07+00:00'
  from_step: 0
  host: vm
  pid: 12318
