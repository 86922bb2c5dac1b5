segments:
- started_at: '2026-12-15T20:29:21+00:00'
  from_step: 0
  host: vm
  pid: 32640
