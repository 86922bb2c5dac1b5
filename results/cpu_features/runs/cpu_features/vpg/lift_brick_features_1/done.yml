run: vpg/lift_brick_features/0
num_timesteps: 100000
wall_time_s: 811.7
segments: 1
finished_at: '2026-12-22T11:07:37+00:00'
commit: 38f739af7e19a56b8789494ae71e04e977f95e63
host: vm
