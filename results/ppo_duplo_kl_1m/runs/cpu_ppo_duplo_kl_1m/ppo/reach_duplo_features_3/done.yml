run: ppo/reach_duplo_features/2
num_timesteps: 1001472
wall_time_s: 5707.3
segments: 3
finished_at: '2026-12-24T05:17:27+00:00'
commit: ac0e55917bf20be88f7bc2a906eddafb9163dd69
host: vm
