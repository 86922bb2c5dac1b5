run: trpo/reach_duplo_features/0
num_timesteps: 106496
wall_time_s: 554.5
segments: 1
finished_at: '2026-12-22T05:22:05+00:00'
commit: 7cc6f28eeb93c3c7864167b3017788a26c694a60
host: vm
