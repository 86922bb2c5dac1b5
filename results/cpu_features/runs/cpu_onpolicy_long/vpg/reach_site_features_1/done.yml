run: vpg/reach_site_features/0
num_timesteps: 1000000
wall_time_s: 5018.1
segments: 1
finished_at: '2026-12-16T21:03:22+00:00'
commit: ede56e28a728b10c271bd4c62bdddce1af0d50fd
host: vm
