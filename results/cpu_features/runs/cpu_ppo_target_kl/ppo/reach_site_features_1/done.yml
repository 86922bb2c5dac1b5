run: ppo/reach_site_features/0
num_timesteps: 1001472
wall_time_s: 4015.4
segments: 1
finished_at: '2026-12-17T00:18:06+00:00'
commit: e64779d3981c12478201b5fc1d68939689282fe9
host: vm
