run: ppo/reach_site_features/101
num_timesteps: 303104
wall_time_s: 896.8
segments: 1
finished_at: '2026-12-22T00:07:40+00:00'
commit: c558c9137b6d4f6dd1f83e47fad909cc884f92d6
host: vm
