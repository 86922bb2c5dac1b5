segments:
- started_at: '2026-12-15T20:24:28+00:00'
  from_step: 0
  host: vm
  pid: 29819
