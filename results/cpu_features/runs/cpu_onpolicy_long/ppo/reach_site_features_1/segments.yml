segments:
- started_at: '2026-12-16T21:03:28+00:00'
  from_step: 0
  commit: ede56e28a728b10c271bd4c62bdddce1af0d50fd
  host: vm
  pid: 21117
