run: vpg/lift_brick_features/2
num_timesteps: 100000
wall_time_s: 782.5
segments: 1
finished_at: '2026-12-22T12:24:33+00:00'
commit: 38f739af7e19a56b8789494ae71e04e977f95e63
host: vm
