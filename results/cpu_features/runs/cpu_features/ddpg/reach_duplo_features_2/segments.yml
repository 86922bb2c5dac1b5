segments:
- started_at: '2026-12-15T17:18:51+00:00'
  from_step: 0
  host: vm
  pid: 30736
- started_at: '2026-12-15T17:45:48+00:00'
  from_step: 58123
  host: vm
  pid: 1497
