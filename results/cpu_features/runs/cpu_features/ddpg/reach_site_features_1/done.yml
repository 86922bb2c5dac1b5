run: ddpg/reach_site_features/0
num_timesteps: 100000
wall_time_s: 1771.9
segments: 2
finished_at: '2026-12-15T11:42:26+00:00'
commit: 7890689fdca3a5ff0bb6a62cc6c00741baa2fafd
host: vm
