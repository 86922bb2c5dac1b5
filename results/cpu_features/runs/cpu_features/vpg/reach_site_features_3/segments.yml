segments:
- started_at: '2026-12-22T15:17:26+00:00'
  from_step: 0
  commit: f08f3a334db2aa7a96582220febc6c726bcce5de
  host: vm
  pid: 23548
