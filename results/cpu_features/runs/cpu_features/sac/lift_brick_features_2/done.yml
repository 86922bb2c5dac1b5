run: sac/lift_brick_features/1
num_timesteps: 100000
wall_time_s: 1636.6
segments: 1
finished_at: '2026-12-15T22:17:39+00:00'
commit: 7890689fdca3a5ff0bb6a62cc6c00741baa2fafd
host: vm
