segments:
- started_at: '2026-12-22T08:24:15+00:00'
  from_step: 0
  commit: 38f739af7e19a56b8789494ae71e04e977f95e63
  host: vm
  pid: 7296
- started_at: '2026-12-22T09:09:21+00:00'
  from_step: 0
  commit: 38f739af7e19a56b8789494ae71e04e977f95e63
  host: vm
  pid: 2829
- started_at: '2026-12-22T10:32:42+00:00'
  from_step: 0
  commit: 38f739af7e19a56b8789494ae71e04e977f95e63
  host: vm
  pid: 2550
