run: ppo/reach_site_features/1
num_timesteps: 106496
wall_time_s: 574.0
segments: 1
finished_at: '2026-12-22T07:44:14+00:00'
commit: 1dbf146a15f61531c6c3bf68cc104eee8a614d8a
host: vm
