segments:
- started_at: '2026-12-23T19:55:28+00:00'
  from_step: 0
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 8489
- started_at: '2026-12-23T21:10:52+00:00'
  from_step: 401408
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 26346
