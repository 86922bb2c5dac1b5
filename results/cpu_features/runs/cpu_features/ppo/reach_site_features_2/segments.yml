segments:
- started_at: '2026-12-22T07:34:33+00:00'
  from_step: 0
  commit: 1dbf146a15f61531c6c3bf68cc104eee8a614d8a
  host: vm
  pid: 6964
