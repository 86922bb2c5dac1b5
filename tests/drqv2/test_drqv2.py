"""DrQ-v2: update invariants, augmentation, schedules, exploration, determinism, save/load, learning, CLI.

Tiny images (3x16x16 or 3x32x32 frames, 3 stacked) and tiny networks keep each test to seconds
on CPU. Torch runs on one thread here: on a shared 2-core machine two threads are much slower.
"""

from __future__ import annotations

import hashlib
import io
import json
import zipfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
import torch as th
import yaml
from gymnasium import spaces
from scipy import stats
from stable_baselines3 import DDPG, SAC, TD3
from stable_baselines3.common.buffers import NStepReplayBuffer
from stable_baselines3.common.evaluation import evaluate_policy
from stable_baselines3.common.monitor import Monitor
from stable_baselines3.common.type_aliases import ReplayBufferSamples

from drqv2 import DrQV2
from drqv2.augmentation import RandomShiftsAug
from drqv2.buffers import FrameStackReplayBuffer
from drqv2.errors import DrQV2ConfigError
from drqv2.policies import DrQV2Encoder, DrQV2Policy, FeaturesLinear, sample_action
from drqv2.prefetch import BatchPrefetcher
from drqv2.schedules import ConstantSchedule, LinearSchedule, parse_schedule
from harness import evaluate, push_to_hub
from harness.algorithms import registry
from harness.config.entries import resolve_hyperparams
from harness.train import main
from tests.hub_cache import fill_hub_cache
from wrappers import PAPER_TASKS, resolve_task
from wrappers.transforms import FrameStack

TINY_POLICY: dict[str, Any] = {
    "feature_dim": 8,
    "net_arch": [16],
    "features_extractor_kwargs": {"n_filters": 4, "n_layers": 2},
}


@pytest.fixture(autouse=True)
def one_torch_thread() -> Iterator[None]:
    threads = th.get_num_threads()
    th.set_num_threads(1)
    yield
    th.set_num_threads(threads)


class ColourEnv(gym.Env[np.ndarray, np.ndarray]):
    """A synthetic pixel task: the frame's colour encodes a target, the reward the distance to it.

    Each step draws a new target in [-1, 1]^action_dim; channel c of every pixel is the target's
    coordinate c scaled to 0-255 (shift-invariant, so random shifts keep the information). The
    reward is ``1 - mean|action - target|``: about 1/3 for random actions, 1 for the best policy.
    Episodes end by a time limit after ``length`` steps.

    :param size: frame height and width.
    :param length: steps per episode.
    :param action_dim: 1 to 3.
    """

    def __init__(self, size: int = 16, length: int = 20, action_dim: int = 2) -> None:
        self.size, self.length, self.action_dim = size, length, action_dim
        self.observation_space = spaces.Box(0, 255, (size, size, 3), np.uint8)
        self.action_space = spaces.Box(-1, 1, (action_dim,), np.float32)
        self.target = np.zeros(action_dim)
        self.t = 0

    def _obs(self) -> np.ndarray:
        img = np.zeros((self.size, self.size, 3), np.uint8)
        img[..., : self.action_dim] = np.round((self.target + 1) / 2 * 255).astype(np.uint8)
        return img

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self.t = 0
        self.target = self.np_random.uniform(-1, 1, self.action_dim)
        return self._obs(), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        reward = 1.0 - float(np.mean(np.abs(np.asarray(action) - self.target)))
        self.t += 1
        self.target = self.np_random.uniform(-1, 1, self.action_dim)
        return self._obs(), reward, False, self.t >= self.length, {}


def colour_env(**kwargs: Any) -> gym.Env[Any, Any]:
    return FrameStack(ColourEnv(**kwargs), 3)


def tiny_model(env: gym.Env[Any, Any] | None = None, **kwargs: Any) -> DrQV2:
    settings: dict[str, Any] = {
        "learning_starts": 50,
        "batch_size": 16,
        "buffer_size": 2000,
        "seed": 0,
        "device": "cpu",
        "policy_kwargs": TINY_POLICY,
        "replay_buffer_kwargs": {"frame_stack": 3},
    }
    settings.update(kwargs)
    return DrQV2("CnnPolicy", env if env is not None else colour_env(), **settings)


def snapshot(module: th.nn.Module) -> dict[str, th.Tensor]:
    return {name: value.detach().clone() for name, value in module.state_dict().items()}


def changed(before: dict[str, th.Tensor], module: th.nn.Module) -> bool:
    after = module.state_dict()
    return any(not th.equal(before[name], after[name]) for name in before)


def augmented_batch(model: DrQV2) -> tuple[th.Tensor, ReplayBufferSamples, th.Tensor]:
    assert model.replay_buffer is not None
    data = model.replay_buffer.sample(16)
    return model.augmentation(data.observations), data, model.augmentation(data.next_observations)


def reset_obs(model: DrQV2) -> np.ndarray:
    env = model.get_env()
    assert env is not None
    obs = env.reset()
    assert isinstance(obs, np.ndarray)
    return obs


def filled_model(**kwargs: Any) -> DrQV2:
    model = tiny_model(**kwargs)
    model.learn(model.learning_starts)  # seed phase only: transitions, no update
    assert model._n_updates == 0
    return model


# --------------------------------------------------------------------------- networks and updates


@pytest.mark.parametrize(("shape", "features"), [((9, 84, 84), 32 * 35 * 35), ((9, 64, 48), 32 * 25 * 17)])
def test_encoder_output_size_is_computed_from_the_space(shape: tuple[int, ...], features: int) -> None:
    encoder = DrQV2Encoder(spaces.Box(0, 255, shape, np.uint8))
    assert encoder.features_dim == features
    assert encoder(th.zeros(2, *shape, dtype=th.uint8)).shape == (2, features)


@pytest.mark.parametrize("channels_last", [False, True])
def test_encoder_is_the_references_arithmetic_bit_for_bit(channels_last: bool) -> None:
    # The reference: obs / 255 - 0.5, then conv and a new ReLU tensor per layer; ours converts
    # into the conv's layout in one pass and runs the ReLUs in place: equal values and gradients.
    encoder = DrQV2Encoder(spaces.Box(0, 255, (9, 84, 84), np.uint8))
    encoder.channels_last = channels_last
    encoder.to(memory_format=th.channels_last if channels_last else th.contiguous_format)  # type: ignore[call-overload]
    obs = th.randint(0, 256, (8, 9, 84, 84), dtype=th.uint8, generator=th.Generator().manual_seed(0))

    def reference(images: th.Tensor) -> th.Tensor:
        x = images.float() / 255.0 - 0.5
        if channels_last:
            x = x.contiguous(memory_format=th.channels_last)
        for layer in encoder.convnet:
            x = layer(x) if isinstance(layer, th.nn.Conv2d) else th.relu(x)
        # channels_last hands the features over in (H, W, C) order (FeaturesLinear reads them so)
        return (x.permute(0, 2, 3, 1) if channels_last else x).flatten(1)

    ours = encoder(obs)
    th.autograd.backward(ours.square().sum())
    grads = [p.grad.clone() for p in encoder.parameters() if p.grad is not None]
    encoder.zero_grad(set_to_none=True)
    theirs = reference(obs)
    th.autograd.backward(theirs.square().sum())
    assert th.equal(ours, theirs)
    assert all(th.equal(g, p.grad) for g, p in zip(grads, encoder.parameters(), strict=True))
    assert obs.dtype == th.uint8, "the caller's batch is untouched"


def test_encoder_scales_pixels_itself() -> None:
    encoder = DrQV2Encoder(spaces.Box(0, 255, (3, 16, 16), np.uint8), n_layers=1)
    captured: list[th.Tensor] = []
    encoder.convnet[0].register_forward_hook(lambda m, args, out: captured.append(args[0]))
    encoder(th.full((1, 3, 16, 16), 255, dtype=th.uint8))
    assert th.allclose(captured[0], th.full_like(captured[0], 0.5))  # 255 / 255 - 0.5, scaled once
    with pytest.raises(DrQV2ConfigError, match="normalize_images must be False"):
        DrQV2Policy(
            spaces.Box(0, 255, (9, 16, 16), np.uint8), spaces.Box(-1, 1, (2,)), lambda _: 1e-4, normalize_images=True
        )
    with pytest.raises(DrQV2ConfigError, match="too small"):
        DrQV2Encoder(spaces.Box(0, 255, (9, 12, 12), np.uint8))


def test_target_critic_has_no_encoder_and_starts_equal() -> None:
    model = tiny_model()
    assert not any(isinstance(m, th.nn.Conv2d) for m in model.critic_target.modules())
    assert not any(p.requires_grad for p in model.critic_target.parameters())
    for (name, a), (_, b) in zip(
        model.critic.state_dict().items(), model.critic_target.state_dict().items(), strict=True
    ):
        assert th.equal(a, b), name
    layers = {type(m) for m in model.actor.trunk} | {type(m) for m in model.critic.trunk}
    # FeaturesLinear is a Linear whose weight keeps the reference's layout (it only reads it
    # permuted under channels_last): the state dict is the reference's.
    assert layers == {FeaturesLinear, th.nn.LayerNorm, th.nn.Tanh} and issubclass(FeaturesLinear, th.nn.Linear)
    assert model.actor.trunk is not model.critic.trunk


def test_critic_step_changes_encoder_and_critic_only() -> None:
    model = filled_model()
    encoder, actor, critic, target = (
        snapshot(m) for m in (model.encoder, model.actor, model.critic, model.critic_target)
    )
    obs, data, next_obs = augmented_batch(model)
    model._critic_step(obs, data, next_obs, std=0.5)
    assert changed(encoder, model.encoder) and changed(critic, model.critic)
    assert not changed(actor, model.actor), "the critic loss must not reach the actor"
    assert not changed(target, model.critic_target)
    assert all(p.grad is None for p in model.actor.parameters())


def test_actor_step_changes_the_actor_and_leaves_the_encoder_untouched() -> None:
    model = filled_model()
    obs, data, next_obs = augmented_batch(model)
    features, _ = model._critic_step(obs, data, next_obs, std=0.5)
    model.policy.encoder_optimizer.zero_grad(set_to_none=True)
    model.policy.critic_optimizer.zero_grad(set_to_none=True)
    encoder, actor, critic = (snapshot(m) for m in (model.encoder, model.actor, model.critic))
    model._actor_step(features, std=0.5)
    assert changed(actor, model.actor)
    assert not changed(encoder, model.encoder) and not changed(critic, model.critic)
    assert all(p.grad is None for p in model.encoder.parameters()), "actor features must be detached"
    assert all(p.grad is None and p.requires_grad for p in model.critic.parameters())


@pytest.mark.parametrize("tau", [0.0, 0.01])
def test_target_moves_by_tau(tau: float) -> None:
    model = filled_model(tau=tau)
    target = snapshot(model.critic_target)
    model.train(gradient_steps=1, batch_size=16)
    critic = model.critic.state_dict()
    for name, value in model.critic_target.state_dict().items():
        np.testing.assert_allclose(value.numpy(), ((1 - tau) * target[name] + tau * critic[name]).numpy(), atol=1e-6)
    assert changed(target, model.critic_target) == (tau > 0)


def test_td_target_uses_n_step_return_discount_and_termination() -> None:
    model = tiny_model()
    for head in (model.critic_target.q1, model.critic_target.q2):
        last = head[-1]
        assert isinstance(last, th.nn.Linear)
        last.weight.data.zero_()
        last.bias.data.fill_(7.0)  # Q' = 7 everywhere
    data = ReplayBufferSamples(
        observations=th.zeros(3, 9, 16, 16),
        actions=th.zeros(3, 2),
        next_observations=th.zeros(3, 9, 16, 16),
        dones=th.tensor([[0.0], [1.0], [0.0]]),
        rewards=th.tensor([[1.0], [2.0], [3.0]]),
        discounts=th.full((3, 1), 0.5),
    )
    target = model._target_q(data, data.next_observations, std=0.2)
    np.testing.assert_allclose(target[:, 0].numpy(), [1 + 0.5 * 7, 2.0, 3 + 0.5 * 7], rtol=1e-6)
    one_step = data._replace(discounts=None)
    np.testing.assert_allclose(model._target_q(one_step, data.next_observations, 0.2)[0, 0].item(), 1 + 0.99 * 7)


def test_clipped_noise_and_straight_through_clamp() -> None:
    th.manual_seed(0)
    mu = th.full((10_000, 2), 0.9, requires_grad=True)
    a = sample_action(mu, std=1.0, clip=0.3)
    assert (a - 0.9).abs().max().item() <= 0.3 + 1e-6 and a.max().item() < 1.0
    assert (a > 1 - 1e-5).float().mean().item() > 0.1, "some actions are clamped"
    th.autograd.backward(a.sum())
    assert mu.grad is not None and th.equal(mu.grad, th.ones_like(mu)), "the clamp passes gradients straight through"
    edge = sample_action(th.full((1000, 1), 0.99), std=1.0)
    assert edge.max().item() <= 1 - 1e-6 + 1e-9 and edge.min().item() < 0.5  # unclipped noise, clamped action


# --------------------------------------------------------------------------- augmentation


@pytest.mark.parametrize("mode", ["grid_sample", "crop"])
def test_augmentation_keeps_shape_and_dtype_and_shifts_by_whole_pixels_up_to_pad(mode: str) -> None:
    th.manual_seed(0)
    x = th.rand(64, 3, 12, 10) * 255
    pad = 2
    out = RandomShiftsAug(pad, mode)(x)
    assert out.shape == x.shape and out.dtype == x.dtype
    padded = th.nn.functional.pad(x, (pad,) * 4, mode="replicate")
    shifts = set()
    for i in range(len(x)):
        matches = [
            (dy, dx)
            for dy in range(2 * pad + 1)
            for dx in range(2 * pad + 1)
            if th.allclose(out[i], padded[i, :, dy : dy + 12, dx : dx + 10], atol=1e-3)
        ]
        assert len(matches) == 1, f"sample {i} is not one whole-pixel shift of at most {pad}"
        shifts.add(matches[0])
    assert len(shifts) > 10, "shifts are drawn per sample"


@pytest.mark.parametrize("mode", ["grid_sample", "crop"])
def test_augmentation_with_pad_0_is_the_identity(mode: str) -> None:
    x = th.rand(8, 9, 16, 16) * 255
    th.testing.assert_close(RandomShiftsAug(0, mode)(x), x, atol=1e-3, rtol=0)


def test_crop_mode_is_grid_sample_exactly_on_uint8() -> None:
    x = th.randint(0, 256, (128, 9, 20, 20), dtype=th.uint8)
    th.manual_seed(1)
    grid = RandomShiftsAug(4, "grid_sample")(x)
    th.manual_seed(1)
    crop = RandomShiftsAug(4, "crop")(x)
    assert crop.dtype == th.uint8 and grid.dtype == th.float32, "crop keeps uint8 until the encoder"
    assert (grid - crop.float()).abs().max().item() < 0.01  # the same shifts; grid_sample only rounds
    with pytest.raises(DrQV2ConfigError, match="augmentation_mode must be one of"):
        RandomShiftsAug(4, "bilinear")


def test_train_augments_obs_and_next_obs_separately_on_the_pixel_scale(monkeypatch: pytest.MonkeyPatch) -> None:
    model = filled_model()
    assert model.replay_buffer is not None
    seen: list[th.Tensor] = []
    augment = model.augmentation

    def spy(x: th.Tensor) -> th.Tensor:
        seen.append(x)
        out: th.Tensor = augment(x)
        return out

    sampled: list[ReplayBufferSamples] = []
    sample = model.replay_buffer.sample

    def spy_sample(*args: Any, **kwargs: Any) -> ReplayBufferSamples:
        sampled.append(sample(*args, **kwargs))
        return sampled[-1]

    monkeypatch.setattr(model, "augmentation", spy)
    monkeypatch.setattr(model.replay_buffer, "sample", spy_sample)
    model.train(gradient_steps=1, batch_size=16)
    assert len(seen) == 2
    assert th.equal(seen[0], sampled[0].observations)
    assert th.equal(seen[1], sampled[0].next_observations)
    assert sampled[0].observations.dtype == th.uint8, "uint8 until the augmentation"
    x = th.rand(256, 9, 16, 16) * 255
    assert not th.allclose(augment(x), augment(x)), "each call draws its own shifts"


# --------------------------------------------------------------------------- schedules and exploration


def test_schedule_endpoints_and_parsing() -> None:
    schedule = parse_schedule("linear(1.0,0.1,100000)")
    assert isinstance(schedule, LinearSchedule)
    assert schedule(0) == 1.0 and schedule(100_000) == pytest.approx(0.1) and schedule(10**7) == pytest.approx(0.1)
    assert schedule(50_000) == pytest.approx(0.55)
    assert repr(schedule) == "linear(1.0,0.1,100000)"
    assert parse_schedule(0.2) == ConstantSchedule(0.2) == parse_schedule(" 0.2 ")
    assert parse_schedule("0.2")(10**9) == 0.2
    for bad in ("linear(1,0.1)", "exp(1,2,3)", "linear(1,0.1,0)", "-0.5", True):
        with pytest.raises(DrQV2ConfigError, match="stddev_schedule"):
            parse_schedule(bad)


def test_seed_phase_is_uniform_random_and_skips_the_policy(monkeypatch: pytest.MonkeyPatch) -> None:
    model = tiny_model(learning_starts=5000, env=colour_env(action_dim=3))
    model._last_obs = reset_obs(model)

    def no_policy(*args: Any, **kwargs: Any) -> Any:
        raise AssertionError("the policy must not act in the seed phase")

    monkeypatch.setattr(model.policy, "_predict", no_policy)
    actions = np.concatenate([model._sample_action(5000, None, 1)[1] for _ in range(3000)])
    assert actions.shape == (3000, 3)
    for column in actions.T:
        assert stats.kstest(column, stats.uniform(loc=-1, scale=2).cdf).pvalue > 1e-3


def test_exploration_uses_the_scheduled_std_at_the_agent_step() -> None:
    model = tiny_model(learning_starts=10, stddev_schedule="linear(0.5,0.1,1000)")
    model._last_obs = reset_obs(model)
    model.num_timesteps = 500
    mean, _ = model.predict(model._last_obs, deterministic=True)
    noisy = np.concatenate([model._sample_action(10, None, 1)[1] for _ in range(2000)])
    assert model.policy.exploration_std == pytest.approx(0.3)
    inside = np.abs(noisy) < 0.999  # away from the clamp the noise is N(0, 0.3)
    assert np.std((noisy - mean)[inside]) == pytest.approx(0.3, rel=0.1)
    # Evaluation calls do not advance the schedule.
    model.predict(model._last_obs, deterministic=False)
    assert model.policy.exploration_std == pytest.approx(0.3)


# --------------------------------------------------------------------------- runs


def param_hash(model: DrQV2) -> str:
    digest = hashlib.sha256()
    for name, value in model.policy.state_dict().items():
        digest.update(name.encode())
        digest.update(value.detach().cpu().numpy().tobytes())
    return digest.hexdigest()


def test_same_seed_same_parameters_different_seed_different() -> None:
    hashes = []
    for seed in (3, 3, 4):
        model = tiny_model(seed=seed, learning_starts=100)
        model.learn(300)
        assert model._n_updates == 100
        hashes.append(param_hash(model))
    assert hashes[0] == hashes[1]
    assert hashes[0] != hashes[2]


def test_learn_resets_end_the_replay_segment() -> None:
    model = tiny_model(learning_starts=100)
    model.learn(30)
    model.learn(30)  # resets the env: no n-step window may run across
    buffer = model.replay_buffer
    assert isinstance(buffer, FrameStackReplayBuffer)
    assert buffer.segment_ends[29, 0] and not buffer.segment_ends[28, 0]


def test_save_load_continue(tmp_path: Path) -> None:
    model = tiny_model(learning_starts=60, stddev_schedule="linear(1.0,0.1,500)")
    model.learn(200)
    model.save(tmp_path / "model.zip")
    model.save_replay_buffer(tmp_path / "replay.pkl")
    loaded = DrQV2.load(tmp_path / "model.zip", env=colour_env(), device="cpu")
    loaded.load_replay_buffer(tmp_path / "replay.pkl")
    for (name, a), (_, b) in zip(model.policy.state_dict().items(), loaded.policy.state_dict().items(), strict=True):
        assert th.equal(a, b), name
    for name in ("encoder_optimizer", "actor_optimizer", "critic_optimizer"):
        saved, restored = getattr(model.policy, name).state_dict(), getattr(loaded.policy, name).state_dict()
        assert saved["param_groups"] == restored["param_groups"]
        for key, state in saved["state"].items():
            for field_name, value in state.items():
                assert th.equal(value, restored["state"][key][field_name]), (name, key, field_name)
    assert loaded.num_timesteps == 200 and loaded._n_updates == model._n_updates == 70
    assert loaded.stddev_schedule == model.stddev_schedule == LinearSchedule(1.0, 0.1, 500)
    assert (loaded.tau, loaded.stddev_clip, loaded.n_steps, loaded.compute_dtype) == (0.01, 0.3, 3, "float32")
    obs = np.stack([colour_env().reset(seed=s)[0] for s in range(5)])
    np.testing.assert_array_equal(model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
    assert model.replay_buffer is not None and loaded.replay_buffer is not None
    assert loaded.replay_buffer.size() == model.replay_buffer.size() == 200
    step_before = loaded.policy.critic_optimizer.state_dict()["state"][0]["step"].item()
    weights = snapshot(loaded.policy)
    loaded.learn(100, reset_num_timesteps=False)
    assert loaded.num_timesteps == 300 and loaded.replay_buffer.size() == 300
    assert loaded.policy.critic_optimizer.state_dict()["state"][0]["step"].item() == step_before + 50
    assert changed(weights, loaded.policy)


# --------------------------------------------------------------------------- prefetching


def test_prefetch_within_one_train_call_gives_the_batches_of_sampling_in_turn() -> None:
    # Same seed, same filled buffer: 6 updates in one call change nothing but the timing.
    hashes = []
    for prefetch in (False, True):
        model = filled_model(prefetch=prefetch)
        model.train(gradient_steps=6, batch_size=16)
        hashes.append(param_hash(model))
        if prefetch:
            assert model._prefetcher is not None and model._prefetcher._future is None, "nothing reads during adds"
            assert model._prefetched_indices is not None and len(model._prefetched_indices) == 16
    assert hashes[0] == hashes[1]


def test_first_batch_of_a_train_call_was_drawn_before_the_rollout(monkeypatch: pytest.MonkeyPatch) -> None:
    model = filled_model(prefetch=True)
    model.train(gradient_steps=1, batch_size=16)
    buffer = model.replay_buffer
    assert isinstance(buffer, FrameStackReplayBuffer) and model._prefetched_indices is not None
    waiting = model._prefetched_indices.copy()
    expected = buffer._get_samples(waiting)
    size_before = buffer.size()
    used: list[ReplayBufferSamples] = []
    next_batch = model._next_batch

    def spy(batch_size: int) -> ReplayBufferSamples:
        used.append(next_batch(batch_size))
        return used[-1]

    monkeypatch.setattr(model, "_next_batch", spy)
    model.learn(2, reset_num_timesteps=False)  # two env steps (train_freq 2), then one update
    assert buffer.size() == size_before + 2 and len(used) == 1
    for field in ("observations", "actions", "next_observations", "rewards", "dones"):
        assert th.equal(getattr(used[0], field), getattr(expected, field)), field
    assert waiting.max() < size_before, "drawn before the two new transitions were added"


def test_prefetch_needs_the_frame_buffer() -> None:
    with pytest.raises(DrQV2ConfigError, match="prefetch needs replay_buffer_class FrameStackReplayBuffer"):
        tiny_model(prefetch=True, replay_buffer_class=NStepReplayBuffer, replay_buffer_kwargs={})
    with pytest.raises(DrQV2ConfigError, match="prefetch must be true or false, got 'yes'"):
        tiny_model(prefetch="yes")
    # load_replay_buffer can put another class's buffer in place of the one _setup_model checked.
    model = tiny_model(prefetch=True)
    model.replay_buffer = NStepReplayBuffer(2000, model.observation_space, model.action_space, device="cpu")
    with pytest.raises(DrQV2ConfigError, match="prefetch needs a FrameStackReplayBuffer, the replay buffer is NStep"):
        model._next_batch(16)  # train's first batch


def test_saved_model_keeps_the_waiting_batch(tmp_path: Path) -> None:
    # A checkpoint saves model and buffer at the same instant: the loaded model's first batch is
    # the one the saved model would have used next.
    model = tiny_model(prefetch=True, learning_starts=60)
    model.learn(100)
    assert model._prefetcher is not None and model._prefetched_indices is not None
    buffer = model.replay_buffer
    assert isinstance(buffer, FrameStackReplayBuffer)
    expected = buffer._get_samples(model._prefetched_indices)
    model.save(tmp_path / "model.zip")
    model.save_replay_buffer(tmp_path / "replay.pkl")
    loaded = DrQV2.load(tmp_path / "model.zip", env=colour_env(), device="cpu")
    loaded.load_replay_buffer(tmp_path / "replay.pkl")
    assert loaded.prefetch and loaded._prefetched_indices is not None
    np.testing.assert_array_equal(loaded._prefetched_indices, model._prefetched_indices)
    first = loaded._next_batch(model.batch_size)
    for field in ("observations", "actions", "next_observations", "rewards", "dones"):
        assert th.equal(getattr(first, field), getattr(expected, field)), field
    # Indices that are not transitions of this buffer (another run's): a new draw, not garbage.
    prefetcher = BatchPrefetcher(buffer)
    np.random.seed(5)
    batch = prefetcher.take(16, saved=np.full(16, buffer.buffer_size - 1))
    np.random.seed(5)
    assert th.equal(batch.observations, buffer.sample(16).observations)
    prefetcher.close()


def test_bfloat16_channels_last_match_fp32_numerically() -> None:
    model = tiny_model()
    policy = model.policy
    x = th.randint(0, 256, (32, 9, 16, 16), dtype=th.uint8)
    actions = th.rand(32, model.action_space.shape[0]) * 2 - 1

    def outputs() -> tuple[th.Tensor, th.Tensor, th.Tensor]:
        features = policy.encoder(x)
        return features, policy.actor(features), policy.critic(features, actions)[0]

    encoded, mean, q = outputs()
    policy.set_compute("float32", channels_last=True)
    encoded_hwc, mean_hwc, q_hwc = outputs()
    # channels_last: the same features in (H, W, C) order, read so by the trunks: actor and
    # critic agree with the reference's order up to float32 summation order.
    c, h, w = policy.encoder.output_chw
    th.testing.assert_close(encoded_hwc, encoded.view(-1, c, h, w).permute(0, 2, 3, 1).flatten(1), atol=1e-5, rtol=1e-5)
    th.testing.assert_close(mean_hwc, mean, atol=1e-5, rtol=1e-5)
    th.testing.assert_close(q_hwc, q, atol=1e-5, rtol=1e-5)
    assert not th.equal(encoded_hwc, encoded), "the order did change (else this test compares nothing)"
    policy.set_compute("float32", channels_last=False)
    assert th.equal(outputs()[2], q), "back in (C, H, W) order: the reference's arithmetic again"
    policy.set_compute("bfloat16", channels_last=True)
    fast, _, q_fast = outputs()
    assert fast.dtype == th.float32
    assert (q_fast - q).abs().max().item() < 0.05 * q.abs().max().item()
    with pytest.raises(DrQV2ConfigError, match="compute_dtype must be one of"):
        tiny_model(compute_dtype="float16")
    bf16 = filled_model(compute_dtype="bfloat16", channels_last=True)
    bf16.train(gradient_steps=2, batch_size=16)
    assert all(th.isfinite(p).all() for p in bf16.policy.parameters())


@pytest.mark.slow
@pytest.mark.learning
def test_learns_a_synthetic_pixel_task() -> None:
    # Random actions score about 0.33 per step, the best policy 1.0.
    model = tiny_model(
        env=colour_env(),
        learning_starts=200,
        batch_size=64,
        buffer_size=5000,
        learning_rate=1e-3,
        train_freq=1,
        stddev_schedule="linear(1.0,0.1,2000)",
        policy_kwargs={
            "feature_dim": 16,
            "net_arch": [64, 64],
            "features_extractor_kwargs": {"n_filters": 8, "n_layers": 2},
        },
    )
    model.learn(3000)
    mean, _ = evaluate_policy(model, Monitor(colour_env()), n_eval_episodes=10, deterministic=True)
    assert isinstance(mean, float) and mean / 20 > 0.7


# --------------------------------------------------------------------------- harness integration

CLI_TINY = [
    "learning_starts:50",
    "buffer_size:1000",
    "batch_size:8",
    "policy_kwargs:{feature_dim: 8, net_arch: [16], features_extractor_kwargs: {n_filters: 4, n_layers: 2}}",
]


def cli_args(
    folder: Path, algo: str = "drqv2", params: list[str] | None = None, extra: list[str] | None = None
) -> list[str]:
    return [
        *["--algo", algo, "--env", "reach_site", "-n", "100", "-f", str(folder), "--seed", "1"],
        *["--eval-freq", "100", "--eval-episodes", "1", "--verbose", "0"],
        *["-params", *(CLI_TINY if params is None else params)],
        *["--env-kwargs", "render_quality:fast", "action_repeat:4"],
        *(extra or []),
    ]


def test_cli_trains_saves_and_resumes_drqv2(tmp_path: Path) -> None:
    assert main(cli_args(tmp_path, extra=["--save-replay-buffer"])) == 0
    run = tmp_path / "drqv2" / "reach_site_1"
    for name in ("reach_site.zip", "best_model.zip", "evaluations.npz", "replay_buffer.pkl"):
        assert (run / name).is_file(), name
    config = yaml.safe_load((run / "reach_site" / "config.yml").read_text())
    assert config["compute_dtype"] == "auto" and config["channels_last"] is True
    assert config["stddev_schedule"] == "linear(1.0,0.1,500000)" and config["n_steps"] == 3
    assert config["replay_buffer_class"] == "FrameStackReplayBuffer"
    assert yaml.safe_load((run / "reach_site" / "run.yml").read_text())["status"] == "finished"
    resume = cli_args(tmp_path, extra=["--save-replay-buffer", "-i", str(run / "reach_site.zip")])
    assert main(resume) == 0
    model = DrQV2.load(tmp_path / "drqv2" / "reach_site_2" / "reach_site.zip", device="cpu")
    assert model.num_timesteps == 200 and model.compute_dtype == "auto"
    record = yaml.safe_load((tmp_path / "drqv2" / "reach_site_2" / "reach_site" / "run.yml").read_text())
    assert record["compute_dtype_in_use"] == model.compute_dtype_in_use in ("float32", "bfloat16")
    model.load_replay_buffer(tmp_path / "drqv2" / "reach_site_2" / "replay_buffer.pkl")
    assert isinstance(model.replay_buffer, FrameStackReplayBuffer) and model.replay_buffer.size() == 200


def test_drqv2_hub_folder_loads_offline_and_replays_its_evaluation(tmp_path: Path, offline_hub: Path) -> None:
    # The pixel path of push_to_hub -> hub cache -> evaluate --repo-id: frame stack, action repeat
    # and render quality travel with the folder; the replay matches the recorded episode. The zip
    # is shipped without the optimizers' state (a pixel agent's would be 105 MB, 46 without):
    # results.json was played by the run's own zip, the replay below by the shipped one.
    assert main(cli_args(tmp_path)) == 0
    folder = tmp_path / "hub"
    argv = ["--algo", "drqv2", "--env", "reach_site", "-f", str(tmp_path), "--repo-id", "me/drqv2-reach_site"]
    argv += ["--output-dir", str(folder), "--n-eval-episodes", "1", "--num-threads", "1", "--without-optimizer-state"]
    assert push_to_hub.main(argv) == 0
    recorded = json.loads((folder / "results.json").read_text())
    assert recorded["env_kwargs"]["action_repeat"] == 4 and recorded["env_kwargs"]["render_quality"] == "fast"
    assert recorded["optimizer_state"] is False
    assert "without the optimizers' state" in (folder / "README.md").read_text()
    shipped, trained = folder / "drqv2-reach_site.zip", tmp_path / "drqv2" / "reach_site_1" / "reach_site.zip"
    assert shipped.stat().st_size < 0.7 * trained.stat().st_size
    with zipfile.ZipFile(shipped) as small, zipfile.ZipFile(trained) as full:
        assert small.namelist() == full.namelist() and small.read("policy.pth") == full.read("policy.pth")
        optimizers = [name for name in small.namelist() if "optimizer" in name]
        assert len(optimizers) == 3
        for name in optimizers:
            kept = th.load(io.BytesIO(small.read(name)), weights_only=True)
            assert kept["state"] == {} and kept["param_groups"] == th.load(io.BytesIO(full.read(name)))["param_groups"]
    fill_hub_cache(offline_hub, "me/drqv2-reach_site", folder)
    out = tmp_path / "again.json"
    argv = ["--repo-id", "me/drqv2-reach_site", "--trust-pickles", "-n", "1", "--seed", str(recorded["seed"])]
    assert evaluate.main([*argv, "--json", str(out), "--num-threads", "1"]) == 0
    again = json.loads(out.read_text())
    assert (again["algo"], again["env_kwargs"]) == ("drqv2", recorded["env_kwargs"])
    assert again["returns"] == pytest.approx(recorded["returns"], rel=1e-5, abs=1e-6)


def test_frame_buffer_serves_sac_through_the_cli(tmp_path: Path) -> None:
    params = [
        *[
            "learning_starts:50",
            "buffer_size:1000",
            "batch_size:16",
            "policy:MlpPolicy",
            "policy_kwargs:{net_arch: [8]}",
        ],
        *[
            "replay_buffer_class:FrameStackReplayBuffer",
            "replay_buffer_kwargs:{frame_stack: 3, n_steps: 3, gamma: 0.99}",
        ],
    ]
    assert main(cli_args(tmp_path, algo="sac", params=params, extra=["--save-replay-buffer"])) == 0
    run = tmp_path / "sac" / "reach_site_1"
    model = SAC.load(run / "reach_site.zip", device="cpu")
    model.load_replay_buffer(run / "replay_buffer.pkl")
    buffer = model.replay_buffer
    assert isinstance(buffer, FrameStackReplayBuffer) and buffer.size() == 100 and buffer.n_steps == 3
    assert buffer.frames_written <= 100 + 2 * 3  # one frame per step, plus each episode's first
    assert buffer.sample(4).observations.shape == (4, 9, 84, 84)


@pytest.mark.parametrize("algo", [SAC, TD3, DDPG])
def test_frame_buffer_serves_sb3_off_policy_algorithms(algo: type[SAC | TD3]) -> None:
    model = algo(
        "MlpPolicy",
        colour_env(),
        learning_starts=40,
        batch_size=8,
        buffer_size=500,
        policy_kwargs={"net_arch": [8]},
        replay_buffer_class=FrameStackReplayBuffer,
        replay_buffer_kwargs={"frame_stack": 3, "n_steps": 3, "gamma": 0.99},
        seed=0,
        device="cpu",
    )
    model.learn(80)
    buffer = model.replay_buffer
    assert isinstance(buffer, FrameStackReplayBuffer) and buffer.size() == 80 and model._n_updates > 0
    assert buffer.frames_written == 80 + 4  # one frame per step plus each of the 4 episodes' first


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["--env", "reach_site_features"],
            "drqv2 learns from pixels only, and 'reach_site_features' is not one: try 'reach_site'",
        ),
        (
            ["-params", "stddev_schedule:linear(1.0,0.1)"],
            "stddev_schedule must be a number or 'linear(init,final,duration)'",
        ),
        (
            ["-params", "compute_dtype:bfloat"],
            "compute_dtype must be one of ['float32', 'bfloat16', 'auto'], got 'bfloat'",
        ),
        (["-params", "stddev_clip:-1"], "stddev_clip must be a finite number >= 0, got -1"),
        (["-params", "augmentation_mode:bilinear"], "augmentation_mode must be one of ['grid_sample', 'crop']"),
        (["-params", "replay_buffer_class:FrameReplay"], "Did you mean: 'FrameStackReplayBuffer'"),
    ],
)
def test_bad_drqv2_input_fails_before_training(argv: list[str], message: str, tmp_path: Path, capsys: Any) -> None:
    args = ["--algo", "drqv2", "--env", "reach_site", "-f", str(tmp_path / "logs"), *argv]
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0]
    assert not (tmp_path / "logs").exists()


def test_protocol_files() -> None:
    assert registry.get("drqv2").observations == ("vision",)
    for task in PAPER_TASKS:
        hp = resolve_hyperparams("drqv2", resolve_task(task), "paper").hyperparams
        assert hp["n_timesteps"] * hp["env_kwargs"]["action_repeat"] == 400_000, "frames matched to the others"
        assert hp["env_kwargs"] == {"frame_stack": 3, "action_repeat": 2}
        assert hp["replay_buffer_kwargs"] == {"frame_stack": 3}
        slow = task in ("place_brick", "place_cradle", "stack_2_bricks_moveable_base")
        fast = task in ("lift_brick", "lift_large_box", "reach_site", "stack_2_bricks")
        assert hp["learning_rate"] == (8e-5 if slow else 1e-4), task
        assert hp["stddev_schedule"] == f"linear(1.0,0.1,{100000 if fast else 500000})", task
        assert (hp["batch_size"], hp["n_steps"], hp["gamma"], hp["tau"], hp["stddev_clip"]) == (256, 3, 0.99, 0.01, 0.3)
        assert (hp["learning_starts"], hp["train_freq"], hp["gradient_steps"]) == (2000, 2, 1)
    default = resolve_hyperparams("drqv2", resolve_task("reach_duplo"), "default").hyperparams
    assert default["compute_dtype"] == "auto" and default["buffer_size"] == 800_000
    assert default["augmentation_mode"] == "crop" and hp["augmentation_mode"] == "grid_sample"
    # 800k transitions in the frame buffer fit a 24 GB machine with room for the rest.
    space = spaces.Box(0, 255, (9, 84, 84), np.uint8)
    small = FrameStackReplayBuffer(8000, space, spaces.Box(-1, 1, (9,)), device="cpu", n_steps=3, gamma=0.99)
    assert small.nbytes / 8000 * 800_000 < 18e9


@pytest.mark.parametrize(
    ("amx", "avx512_bf16", "expected"),
    [(True, False, "bfloat16"), (False, True, "bfloat16"), (False, False, "float32")],
)
def test_auto_compute_dtype_is_bfloat16_only_where_the_cpu_has_it(
    amx: bool, avx512_bf16: bool, expected: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    from drqv2.policies import resolve_compute_dtype

    monkeypatch.setattr(th.cpu, "_is_amx_tile_supported", lambda: amx)
    monkeypatch.setattr(th.cpu, "_is_avx512_bf16_supported", lambda: avx512_bf16)
    assert resolve_compute_dtype("auto", th.device("cpu")) == expected
    assert resolve_compute_dtype("float32", th.device("cpu")) == "float32"
    assert resolve_compute_dtype("bfloat16", th.device("cpu")) == "bfloat16"  # asked for: kept
    model = tiny_model(compute_dtype="auto")
    assert model.compute_dtype == "auto" and model.compute_dtype_in_use == expected
