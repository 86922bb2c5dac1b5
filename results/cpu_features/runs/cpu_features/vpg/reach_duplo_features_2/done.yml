run: vpg/reach_duplo_features/1
num_timesteps: 100000
wall_time_s: 1556.6
segments: 1
finished_at: '2026-12-22T11:42:55+00:00'
commit: 38f739af7e19a56b8789494ae71e04e977f95e63
host: vm
