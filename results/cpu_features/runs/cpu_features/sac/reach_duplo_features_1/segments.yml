segments:
- started_at: '2026-12-15T14:44:46+00:00'
  from_step: 0
  host: vm
  pid: 29720
