segments:
- started_at: '2026-12-25T13:17:12+00:00'
  from_step: 0
  commit: 68f09d0f144e9a66a4538316944201178648c62b
  host: vm
  pid: 3679
- started_at: '2026-12-25T14:47:49+00:00'
  from_step: 5040
  commit: 95adb93735330063399a13aa5b72814f1edb88c0
  host: vm
  pid: 7112
