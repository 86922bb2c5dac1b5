run: trpo/reach_site_features/0
num_timesteps: 1001472
wall_time_s: 5855.8
segments: 1
finished_at: '2026-12-16T21:17:20+00:00'
commit: ede56e28a728b10c271bd4c62bdddce1af0d50fd
host: vm
