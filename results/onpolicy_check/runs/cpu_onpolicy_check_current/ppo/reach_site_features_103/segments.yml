segments:
- started_at: '2026-12-22T03:22:03+00:00'
  from_step: 0
  commit: c558c9137b6d4f6dd1f83e47fad909cc884f92d6
  host: vm
  pid: 26422
