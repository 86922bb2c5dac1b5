run: trpo/reach_site_features/0
num_timesteps: 1007616
wall_time_s: 5771.6
segments: 1
finished_at: '2026-12-22T18:42:39+00:00'
commit: 38c58acc901fd0b644dd0dad7d7886158dfc4eb9
host: vm
