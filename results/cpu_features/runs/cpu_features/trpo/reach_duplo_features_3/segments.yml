segments:
- started_at: '2026-12-15T18:43:01+00:00'
  from_step: 0
  host: vm
  pid: 10213
