segments:
- started_at: '2026-12-22T12:34:24+00:00'
  from_step: 0
  commit: 38f739af7e19a56b8789494ae71e04e977f95e63
  host: vm
  pid: 7597
