segments:
- started_at: '2026-12-15T15:16:20+00:00'
  from_step: 0
  host: vm
  pid: 4775
