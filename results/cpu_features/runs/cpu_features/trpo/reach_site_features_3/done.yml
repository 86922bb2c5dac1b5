run: trpo/reach_site_features/2
num_timesteps: 106496
wall_time_s: 370.3
segments: 2
finished_at: '2026-12-22T08:17:25+00:00'
commit: 38f739af7e19a56b8789494ae71e04e977f95e63
host: vm
