segments:
- started_at: '2026-12-15T11:42:32+00:00'
  from_step: 0
  host: vm
  pid: 14881
- started_at: '2026-12-15T13:16:45+00:00'
  from_step: 23426
  host: vm
  pid: 2934
- started_at: '2026-12-15T13:58:36+00:00'
  from_step: 60000
  host: vm
  pid: 13125
