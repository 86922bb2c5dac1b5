run: trpo/reach_site_features/0
num_timesteps: 106496
wall_time_s: 334.3
segments: 1
finished_at: '2026-12-22T12:40:02+00:00'
commit: 38f739af7e19a56b8789494ae71e04e977f95e63
host: vm
