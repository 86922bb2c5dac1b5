segments:
- started_at: '2026-12-22T17:06:22+00:00'
  from_step: 0
  commit: 38c58acc901fd0b644dd0dad7d7886158dfc4eb9
  host: vm
  pid: 8499
