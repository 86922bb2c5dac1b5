segments:
- started_at: '2026-12-23T22:11:27+00:00'
  from_step: 0
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 6064
