segments:
- started_at: '2026-12-15T15:26:01+00:00'
  from_step: 0
  host: vm
  pid: 7277
- started_at: '2026-12-15T16:19:36+00:00'
  from_step: 90815
  host: vm
  pid: 15170
