segments:
- started_at: '2026-12-23T14:26:46+00:00'
  from_step: 0
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 12307
- started_at: '2026-12-23T14:57:57+00:00'
  from_step: 57344
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 23679
