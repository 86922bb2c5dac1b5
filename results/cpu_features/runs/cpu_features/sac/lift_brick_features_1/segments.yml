segments:
- started_at: '2026-12-15T20:48:27+00:00'
  from_step: 0
  host: vm
  pid: 3708
- started_at: '2026-12-15T21:09:41+00:00'
  from_step: 11724
  host: vm
  pid: 10711
