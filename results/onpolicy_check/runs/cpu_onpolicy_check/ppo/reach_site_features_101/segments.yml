segments:
- started_at: '2026-12-18T17:00:45+00:00'
  from_step: 0
  commit: c558c9137b6d4f6dd1f83e47fad909cc884f92d6
  host: vm
  pid: 28901
