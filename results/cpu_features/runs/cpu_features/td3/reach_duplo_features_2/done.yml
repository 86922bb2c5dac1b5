run: td3/reach_duplo_features/1
num_timesteps: 100000
wall_time_s: 1199.9
segments: 2
finished_at: '2026-12-15T17:57:08+00:00'
commit: 7890689fdca3a5ff0bb6a62cc6c00741baa2fafd
host: vm
