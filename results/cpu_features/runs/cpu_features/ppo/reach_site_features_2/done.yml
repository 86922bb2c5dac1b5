run: ppo/reach_site_features/1
num_timesteps: 106496
wall_time_s: 340.4
segments: 1
finished_at: '2026-12-22T12:40:08+00:00'
commit: 38f739af7e19a56b8789494ae71e04e977f95e63
host: vm
