segments:
- started_at: '2026-12-15T10:54:05+00:00'
  from_step: 0
  host: vm
  pid: 6810
- started_at: '2026-12-15T11:34:12+00:00'
  from_step: 75383
  host: vm
  pid: 13053
