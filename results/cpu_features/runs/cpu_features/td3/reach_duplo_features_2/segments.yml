segments:
- started_at: '2026-12-15T17:22:44+00:00'
  from_step: 0
  host: vm
  pid: 31402
- started_at: '2026-12-15T17:45:48+00:00'
  from_step: 41397
  host: vm
  pid: 1502
