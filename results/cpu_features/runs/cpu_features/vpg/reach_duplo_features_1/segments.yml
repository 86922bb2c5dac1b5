segments:
- started_at: '2026-12-15T11:50:02+00:00'
  from_step: 0
  host: vm
  pid: 16581
- started_at: '2026-12-15T13:16:45+00:00'
  from_step: 20000
  host: vm
  pid: 2936
