segments:
- started_at: '2026-12-24T00:56:08+00:00'
  from_step: 0
  commit: 43bbd50e3adf871d3a8f05beda7cd0062f0d4523
  host: vm
  pid: 7492
