"""VPG (``vpg/``): its two losses against a hand computation, its update counts, save/load, learning."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import torch as th
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.evaluation import evaluate_policy

from harness.algorithms.classes import get_algo
from vpg import VPG, lambda_returns


def _model(n_steps: int = 40, **kwargs: object) -> VPG:
    env = make_vec_env("Pendulum-v1", n_envs=2, seed=0)
    params = {"policy_kwargs": {"net_arch": [16]}, "seed": 0, "n_steps": n_steps, **kwargs}
    return VPG("MlpPolicy", env, **params)


def _collect(model: VPG) -> None:
    # One rollout, exactly as learn() collects it.
    from stable_baselines3.common.callbacks import CallbackList

    model._setup_learn(model.n_steps * model.n_envs, callback=None)
    callback = CallbackList([])
    callback.init_callback(model)
    assert model.env is not None
    model.collect_rollouts(model.env, callback, model.rollout_buffer, n_rollout_steps=model.n_steps)


def _gaussian_log_prob(actions: np.ndarray, mean: np.ndarray, log_std: np.ndarray) -> np.ndarray:
    std = np.exp(log_std)
    per_dim = -0.5 * ((actions - mean) / std) ** 2 - log_std - 0.5 * math.log(2 * math.pi)
    return np.asarray(per_dim.sum(axis=-1))


def test_vpg_is_registered_with_its_own_class() -> None:
    assert get_algo("vpg") is VPG


def test_policy_loss_matches_a_hand_computation() -> None:
    model = _model()
    rng = np.random.default_rng(0)
    obs = th.as_tensor(rng.normal(size=(12, 3)), dtype=th.float32)
    actions = th.as_tensor(rng.normal(size=(12, 1)), dtype=th.float32)
    advantages = rng.normal(size=12) * 3 + 1
    loss, entropy = model.policy_loss(obs, actions, th.as_tensor(advantages, dtype=th.float32))

    with th.no_grad():
        pi_features, _ = model.policy.extract_features(obs)  # one extractor per network
        latent = model.policy.mlp_extractor.forward_actor(pi_features)
        mean = model.policy.action_net(latent).numpy()
    log_std = model.policy.log_std.detach().numpy()
    log_prob = _gaussian_log_prob(actions.numpy(), mean, log_std)
    normalised = (advantages - advantages.mean()) / (advantages.std() + 1e-8)  # population std
    assert loss.item() == pytest.approx(-(log_prob * normalised).mean(), rel=1e-5)
    # The Gaussian's entropy: sum over dims of 0.5 * log(2 pi e sigma^2).
    assert entropy.item() == pytest.approx(float((0.5 * np.log(2 * np.pi * np.e) + log_std).sum()), rel=1e-5)


def test_entropy_bonus_lowers_the_loss_by_ent_coef_times_the_entropy() -> None:
    obs, actions, adv = th.zeros(4, 3), th.zeros(4, 1), th.tensor([1.0, -1.0, 2.0, 0.0])
    plain, entropy = _model().policy_loss(obs, actions, adv)
    bonus, _ = _model(ent_coef=0.1).policy_loss(obs, actions, adv)
    assert bonus.item() == pytest.approx(plain.item() - 0.1 * entropy.item(), rel=1e-6)


def test_value_loss_is_the_mean_squared_error() -> None:
    model = _model()
    obs = th.as_tensor(np.random.default_rng(1).normal(size=(9, 3)), dtype=th.float32)
    returns = th.linspace(-2, 5, 9)
    with th.no_grad():
        values = model.policy.predict_values(obs).flatten().numpy()
    expected = float(np.mean((values - returns.numpy()) ** 2))
    assert model.value_loss(obs, returns).item() == pytest.approx(expected, rel=1e-6)


def test_lambda_one_returns_are_the_discounted_reward_to_go() -> None:
    # One env, 5 steps; a new episode starts at step 3; the rollout ends mid-episode (bootstrap).
    rewards = np.array([[1.0], [2.0], [3.0], [4.0], [5.0]], dtype=np.float32)
    values = np.array([[0.5], [0.1], [9.0], [0.3], [0.2]], dtype=np.float32)
    starts = np.array([[1.0], [0.0], [0.0], [1.0], [0.0]], dtype=np.float32)
    last_value, gamma = np.array([10.0], dtype=np.float32), 0.9
    got = lambda_returns(rewards, values, starts, last_value, np.array([False]), gamma, 1.0)
    # Episode 1 (steps 0-2) ends before step 3: no bootstrap across the boundary.
    r2 = 3.0
    r1 = 2.0 + gamma * r2
    r0 = 1.0 + gamma * r1
    # Episode 2 (steps 3-4) is cut by the rollout: bootstrapped with V(s_5) = 10.
    r4 = 5.0 + gamma * 10.0
    r3 = 4.0 + gamma * r4
    np.testing.assert_allclose(got[:, 0], [r0, r1, r2, r3, r4], rtol=1e-6)
    # lambda 0: one-step targets r + gamma V(s').
    one_step = lambda_returns(rewards, values, starts, last_value, np.array([False]), gamma, 0.0)
    np.testing.assert_allclose(one_step[:, 0], [1 + gamma * 0.1, 2 + gamma * 9.0, 3.0, 4 + gamma * 0.2, r4], rtol=1e-6)


def test_lambda_returns_with_gae_lambda_are_sb3s_returns() -> None:
    model = _model(n_steps=30)
    _collect(model)
    buffer = model.rollout_buffer
    with th.no_grad():
        last = model.policy.predict_values(th.as_tensor(model._last_obs)).numpy().flatten()
    ours = lambda_returns(
        buffer.rewards,
        buffer.values,
        buffer.episode_starts,
        last,
        np.asarray(model._last_episode_starts),
        model.gamma,
        model.gae_lambda,
    )
    np.testing.assert_allclose(ours, buffer.returns, rtol=1e-5, atol=1e-5)


def _adam_steps(optimizer: th.optim.Optimizer) -> set[int]:
    return {int(state["step"]) for state in optimizer.state.values()}


def test_one_update_is_one_policy_step_and_n_vf_steps_value_steps() -> None:
    model = _model(n_steps=40, n_vf_steps=7, learning_rate=1e-2, vf_learning_rate=5e-3)
    policy_params, value_params = model.policy.parameter_groups()
    all_ids = {id(p) for p in model.policy.parameters()}
    assert {id(p) for p in policy_params}.isdisjoint(id(p) for p in value_params)
    assert {id(p) for p in policy_params} | {id(p) for p in value_params} == all_ids
    assert model.policy.log_std in policy_params
    _collect(model)
    before = {name: p.detach().clone() for name, p in model.policy.named_parameters()}
    model.train()
    assert _adam_steps(model.policy.optimizer) == {1}
    assert _adam_steps(model.policy.value_optimizer) == {7}
    assert model.policy.optimizer.param_groups[0]["lr"] == pytest.approx(1e-2)
    assert model.policy.value_optimizer.param_groups[0]["lr"] == pytest.approx(5e-3)
    changed = {name for name, p in model.policy.named_parameters() if not th.equal(p, before[name])}
    assert "log_std" in changed and any(n.startswith("value_net") for n in changed)


def test_the_policy_step_is_one_adam_step_of_the_policy_loss() -> None:
    # Rebuild the step by hand on a copy: the same loss on the same (whole) rollout, one Adam step.
    model = _model(n_steps=20, n_vf_steps=1)
    _collect(model)
    buffer = model.rollout_buffer
    obs = th.as_tensor(buffer.observations.swapaxes(0, 1).reshape(-1, 3))
    actions = th.as_tensor(buffer.actions.swapaxes(0, 1).reshape(-1, 1))
    advantages = th.as_tensor(buffer.advantages.swapaxes(0, 1).reshape(-1))
    clone = _model(n_steps=20, n_vf_steps=1)
    clone.policy.load_state_dict(model.policy.state_dict())
    loss, _ = clone.policy_loss(obs, actions, advantages)
    clone.policy.optimizer.zero_grad()
    loss.backward()  # type: ignore[no-untyped-call]
    clone.policy.optimizer.step()
    model.train()
    # The full-batch loss does not depend on the order get() shuffles the rollout into.
    th.testing.assert_close(model.policy.log_std, clone.policy.log_std, rtol=1e-5, atol=1e-6)
    th.testing.assert_close(model.policy.action_net.weight, clone.policy.action_net.weight, rtol=1e-5, atol=1e-6)


def test_minibatched_value_steps_count_every_minibatch() -> None:
    model = _model(n_steps=40, n_vf_steps=3, vf_batch_size=20)  # 80 samples: 4 minibatches per step
    _collect(model)
    model.train()
    assert _adam_steps(model.policy.value_optimizer) == {12}


def test_save_and_load_keep_both_optimizers(tmp_path: Path) -> None:
    model = _model(n_steps=20, n_vf_steps=2)
    model.learn(80)  # two updates of 2 envs x 20 steps
    model.save(tmp_path / "vpg.zip")
    loaded = VPG.load(tmp_path / "vpg.zip")
    assert _adam_steps(loaded.policy.value_optimizer) == _adam_steps(model.policy.value_optimizer) == {4}
    for a, b in zip(
        model.policy.value_optimizer.state.values(), loaded.policy.value_optimizer.state.values(), strict=True
    ):
        th.testing.assert_close(a["exp_avg"], b["exp_avg"])
    assert loaded.n_vf_steps == 2 and loaded.vf_learning_rate == model.vf_learning_rate


def test_a_shared_cnn_features_extractor_is_refused() -> None:
    from gymnasium import spaces

    from vpg import CnnPolicy

    image = spaces.Box(0, 255, (3, 36, 36), dtype=np.uint8)  # channel-first, as SB3 transposes
    action = spaces.Box(-1, 1, (2,), dtype=np.float32)
    CnnPolicy(image, action, lambda _: 1e-3)  # not shared by default: fine
    with pytest.raises(ValueError, match="share_features_extractor"):
        CnnPolicy(image, action, lambda _: 1e-3, share_features_extractor=True)


@pytest.mark.slow
@pytest.mark.learning
def test_vpg_learns_cartpole() -> None:
    # The reach tasks are where VPG's learning is the open question (results/), so the
    # algorithm itself is checked on a task it is known to solve: CartPole-v1, random policy ~22,
    # VPG here ~490 after 60k steps (about half a minute on one core).
    th.set_num_threads(1)
    env = make_vec_env("CartPole-v1", n_envs=4, seed=0)
    model = VPG("MlpPolicy", env, n_steps=500, learning_rate=3e-3, seed=0, policy_kwargs={"net_arch": [64, 64]})
    model.learn(60_000)
    mean, _ = evaluate_policy(model, make_vec_env("CartPole-v1", n_envs=1, seed=100), n_eval_episodes=10)
    assert isinstance(mean, float) and mean >= 200, mean


def test_models_of_the_earlier_a2c_based_vpg_still_load() -> None:
    # Until commit 6785fcb ``vpg`` was SB3's A2C (its policies: SB3's ActorCriticPolicy); the
    # zip's recorded policy module tells the two apart, so published agents keep loading.
    from stable_baselines3 import A2C

    from harness.algorithms.classes import class_for_model

    assert class_for_model("vpg", "stable_baselines3.common.policies") is A2C
    assert class_for_model("vpg", "vpg.policies") is VPG
    assert class_for_model("ppo", "stable_baselines3.common.policies") is get_algo("ppo")
