segments:
- started_at: '2026-12-23T14:17:55+00:00'
  from_step: 0
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 9112
- started_at: '2026-12-23T14:57:38+00:00'
  from_step: 253952
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 23601
