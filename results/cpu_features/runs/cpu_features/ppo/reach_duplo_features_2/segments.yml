segments:
- started_at: '2026-12-15T17:11:46+00:00'
  from_step: 0
  host: vm
  pid: 28538
