run: ddpg/reach_site_features/0
num_timesteps: 100000
wall_time_s: 2071.2
segments: 1
finished_at: '2026-12-16T21:35:47+00:00'
commit: 2a4166697c6cfc89c879137fdc63ea50ec9fcbfa
host: vm
