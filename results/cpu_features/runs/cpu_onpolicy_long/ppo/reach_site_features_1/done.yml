run: ppo/reach_site_features/0
num_timesteps: 1001472
wall_time_s: 4583.2
segments: 1
finished_at: '2026-12-16T22:19:56+00:00'
commit: ede56e28a728b10c271bd4c62bdddce1af0d50fd
host: vm
