run: ppo/reach_duplo_features/0
num_timesteps: 100352
wall_time_s: 575.1
segments: 2
finished_at: '2026-12-15T14:07:04+00:00'
commit: 7890689fdca3a5ff0bb6a62cc6c00741baa2fafd
host: vm
