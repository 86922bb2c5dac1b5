segments:
- started_at: '2026-12-15T15:07:03+00:00'
  from_step: 0
  host: vm
  pid: 2782
