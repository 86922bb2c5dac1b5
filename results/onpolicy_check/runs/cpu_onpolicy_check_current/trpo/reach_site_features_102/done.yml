run: trpo/reach_site_features/101
num_timesteps: 301056
wall_time_s: 1541.3
segments: 2
finished_at: '2026-12-22T03:22:00+00:00'
commit: c558c9137b6d4f6dd1f83e47fad909cc884f92d6
host: vm
