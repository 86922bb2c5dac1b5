segments:
- started_at: '2026-12-15T20:30:21+00:00'
  from_step: 0
  host: vm
  pid: 806
