segments:
- started_at: '2026-12-22T07:44:22+00:00'
  from_step: 0
  commit: 1dbf146a15f61531c6c3bf68cc104eee8a614d8a
  host: vm
  pid: 9969
- started_at: '2026-12-22T08:11:11+00:00'
  from_step: 0
  commit: 38f739af7e19a56b8789494ae71e04e977f95e63
  host: vm
  pid: 3148
