segments:
- started_at: '2026-12-23T22:52:08+00:00'
  from_step: 0
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 14316
- started_at: '2026-12-24T00:22:46+00:00'
  from_step: 651264
  commit: fd342f3fd671e5fc35402db84bd75db100154ee1
  host: vm
  pid: 2976
