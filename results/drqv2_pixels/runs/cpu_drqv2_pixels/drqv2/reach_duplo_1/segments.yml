segments:
- started_at: '2026-12-25T13:17:12+00:00'
  from_step: 0
  commit: 68f09d0f144e9a66a4538316944201178648c62b
  host: vm
  pid: 3679
