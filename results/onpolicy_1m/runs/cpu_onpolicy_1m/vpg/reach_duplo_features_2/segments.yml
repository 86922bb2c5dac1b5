segments:
- started_at: '2026-12-23T16:46:01+00:00'
  from_step: 0
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 28345
- started_at: '2026-12-23T18:11:45+00:00'
  from_step: 550000
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 20139
