segments:
- started_at: '2026-12-15T16:22:04+00:00'
  from_step: 0
  host: vm
  pid: 15516
- started_at: '2026-12-15T17:07:04+00:00'
  from_step: 50000
  host: vm
  pid: 26510
