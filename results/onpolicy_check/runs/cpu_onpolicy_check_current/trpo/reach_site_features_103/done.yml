run: trpo/reach_site_features/102
num_timesteps: 301056
wall_time_s: 1624.9
segments: 1
finished_at: '2026-12-22T04:16:10+00:00'
commit: c558c9137b6d4f6dd1f83e47fad909cc884f92d6
host: vm
