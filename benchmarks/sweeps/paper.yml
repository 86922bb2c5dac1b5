# RMBench's table under the paper's protocol: 7 algorithms x 9 pixel tasks x 5 seeds, each run at
# its protocol entry's budget (400k agent steps; DrQ-v2 at action repeat 2: 200k agent steps,
# the same 400k control steps). A GPU job; see the README's "Sweeps" for the Slurm command.
name: paper
description: the paper's grid, paper protocol, seeds 0-4
protocol: paper
algos: [vpg, trpo, ppo, ddpg, td3, sac, drqv2]
tasks: [place_brick, place_cradle, reach_duplo, reach_site, lift_large_box, lift_brick, stack_2_bricks,
        stack_2_bricks_moveable_base, reassemble_5_bricks_random_order]
seeds: [0, 1, 2, 3, 4]
n_timesteps: protocol
eval: {freq: 20000, episodes: 10, n_envs: 1}
checkpoint_freq: 20000
