segments:
- started_at: '2026-12-15T22:02:27+00:00'
  from_step: 0
  host: vm
  pid: 18245
