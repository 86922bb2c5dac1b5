segments:
- started_at: '2026-12-24T12:16:27+00:00'
  from_step: 0
  commit: 51e2b339df4444debc4832f801204e619deb7539
  host: vm
  pid: 3399
