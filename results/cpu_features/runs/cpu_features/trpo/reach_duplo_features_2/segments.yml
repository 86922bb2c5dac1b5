segments:
- started_at: '2026-12-15T16:37:45+00:00'
  from_step: 0
  host: vm
  pid: 18778
- started_at: '2026-12-15T17:07:04+00:00'
  from_step: 20480
  host: vm
  pid: 26511
