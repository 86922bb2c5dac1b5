segments:
- started_at: '2026-12-16T23:11:08+00:00'
  from_step: 0
  commit: e64779d3981c12478201b5fc1d68939689282fe9
  host: vm
  pid: 17166
