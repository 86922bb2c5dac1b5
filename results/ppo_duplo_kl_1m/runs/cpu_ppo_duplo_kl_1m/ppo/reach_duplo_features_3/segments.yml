segments:
- started_at: '2026-12-24T02:57:58+00:00'
  from_step: 0
  commit: d2282edc49e1a89736f9d62166e04e882e8a1230
  host: vm
  pid: 4292
- started_at: '2026-12-24T03:24:46+00:00'
  from_step: 0
  commit: d2282edc49e1a89736f9d62166e04e882e8a1230
  host: vm
  pid: 13160
- started_at: '2026-12-24T05:08:10+00:00'
  from_step: 901120
  commit: ac0e55917bf20be88f7bc2a906eddafb9163dd69
  host: vm
  pid: 5482
