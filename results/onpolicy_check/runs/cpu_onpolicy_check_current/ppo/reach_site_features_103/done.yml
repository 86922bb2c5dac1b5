run: ppo/reach_site_features/102
num_timesteps: 301056
wall_time_s: 1609.4
segments: 1
finished_at: '2026-12-22T03:48:56+00:00'
commit: c558c9137b6d4f6dd1f83e47fad909cc884f92d6
host: vm
