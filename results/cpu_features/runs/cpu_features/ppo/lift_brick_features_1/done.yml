run: ppo/lift_brick_features/0
num_timesteps: 100352
wall_time_s: 332.6
segments: 1
finished_at: '2026-12-15T20:34:55+00:00'
commit: 7890689fdca3a5ff0bb6a62cc6c00741baa2fafd
host: vm
