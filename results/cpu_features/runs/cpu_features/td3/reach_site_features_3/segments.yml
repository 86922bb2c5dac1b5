segments:
- started_at: '2026-12-15T18:19:26+00:00'
  from_step: 0
  host: vm
  pid: 7380
