run: sac/lift_brick_features/0
num_timesteps: 100000
wall_time_s: 1682.8
segments: 2
finished_at: '2026-12-15T21:35:16+00:00'
commit: 7890689fdca3a5ff0bb6a62cc6c00741baa2fafd
host: vm
