segments:
- started_at: '2026-12-15T21:24:58+00:00'
  from_step: 0
  host: vm
  pid: 13466
