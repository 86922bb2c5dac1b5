segments:
- started_at: '2026-12-17T00:22:47+00:00'
  from_step: 0
  commit: f5df753790607694e388a7229096d1462b94e6ed
  host: vm
  pid: 6066
