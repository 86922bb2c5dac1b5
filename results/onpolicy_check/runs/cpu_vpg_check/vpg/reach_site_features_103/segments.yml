segments:
- started_at: '2026-12-22T14:22:00+00:00'
  from_step: 0
  commit: 7472bf15fc7070706b1439f89410594b41ec1f77
  host: vm
  pid: 5173
