segments:
- started_at: '2026-12-15T22:20:59+00:00'
  from_step: 0
  host: vm
  pid: 21217
