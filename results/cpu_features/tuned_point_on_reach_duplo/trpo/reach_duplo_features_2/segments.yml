segments:
- started_at: '2026-12-22T06:26:55+00:00'
  from_step: 0
  commit: 7cc6f28eeb93c3c7864167b3017788a26c694a60
  host: vm
  pid: 4225
