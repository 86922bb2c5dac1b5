run: ddpg/reach_site_features/1
num_timesteps: 100000
wall_time_s: 1963.8
segments: 1
finished_at: '2026-12-17T00:55:35+00:00'
commit: f5df753790607694e388a7229096d1462b94e6ed
host: vm
