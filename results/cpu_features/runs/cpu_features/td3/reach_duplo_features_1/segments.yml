segments:
- started_at: '2026-12-15T14:22:05+00:00'
  from_step: 0
  host: vm
  pid: 23236
