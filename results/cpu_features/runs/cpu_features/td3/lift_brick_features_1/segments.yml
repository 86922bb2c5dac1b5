segments:
- started_at: '2026-12-15T20:34:58+00:00'
  from_step: 0
  host: vm
  pid: 2057
- started_at: '2026-12-15T21:09:41+00:00'
  from_step: 81916
  host: vm
  pid: 10710
