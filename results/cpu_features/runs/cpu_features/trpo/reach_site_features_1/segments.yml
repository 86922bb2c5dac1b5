segments:
- started_at: '2026-12-15T10:45:52+00:00'
  from_step: 0
  host: vm
  pid: 3746
