segments:
- started_at: '2026-12-16T21:01:11+00:00'
  from_step: 0
  commit: 2a4166697c6cfc89c879137fdc63ea50ec9fcbfa
  host: vm
  pid: 20642
