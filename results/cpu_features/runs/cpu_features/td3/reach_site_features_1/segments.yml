segments:
- started_at: '2026-12-15T11:01:54+00:00'
  from_step: 0
  host: vm
  pid: 9653
- started_at: '2026-12-15T11:34:13+00:00'
  from_step: 53165
  host: vm
  pid: 13055
