segments:
- started_at: '2026-12-15T17:54:01+00:00'
  from_step: 0
  host: vm
  pid: 2798
