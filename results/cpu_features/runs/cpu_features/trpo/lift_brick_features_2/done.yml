run: trpo/lift_brick_features/1
num_timesteps: 100352
wall_time_s: 345.6
segments: 1
finished_at: '2026-12-15T21:24:54+00:00'
commit: 7890689fdca3a5ff0bb6a62cc6c00741baa2fafd
host: vm
