segments:
- started_at: '2026-12-23T13:29:12+00:00'
  from_step: 0
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 23949
- started_at: '2026-12-23T20:40:15+00:00'
  from_step: 0
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 17080
- started_at: '2026-12-23T21:11:17+00:00'
  from_step: 0
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 26398
