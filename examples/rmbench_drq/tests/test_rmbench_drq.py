"""rmbench_drq: the IMPALA encoder, DrQ-SAC's augmentation, training and saving, and its registry entry.

Fast and without dm_control: the envs are tiny fakes of the harness's pixel envs (uint8,
channel-first, frames stacked on the channel axis). Needs the plug-in installed
(``pip install --no-build-isolation --no-deps -e examples/rmbench_drq``) for the entry points.
"""

# The repository's ruff configuration exempts its own tests/ from docstrings on test functions
# and fake envs' methods (per-file-ignores "tests/*", which does not reach this folder).

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import optuna
import pytest
import torch as th
import yaml
from gymnasium import spaces
from rmbench_drq.drq_sac import DrQSAC
from rmbench_drq.impala import ImpalaCNN
from rmbench_drq.sampler import AUGMENTATION_PADS, sample_drq_sac
from stable_baselines3 import SAC
from stable_baselines3.common.buffers import DictReplayBuffer, ReplayBuffer
from stable_baselines3.common.type_aliases import ReplayBufferSamples

from drqv2.buffers import FrameStackReplayBuffer
from drqv2.errors import DrQV2ConfigError
from harness.algorithms import registry
from harness.algorithms.samplers import Space
from harness.cli.errors import ConfigError
from harness.config.entries import materialize, validate_hyperparams
from wrappers import resolve_task
from wrappers.registry import Modality

th.set_num_threads(1)

SIZE = 16
#: Each pixel of a "coordinates" frame holds its own position, row * 16 + col (0-255), so the
#: shift applied to a sample can be read off any pixel that was not clamped at the border.
COORDINATES = np.arange(SIZE * SIZE, dtype=np.uint8).reshape(SIZE, SIZE)


class ImageEnv(gym.Env[np.ndarray, np.ndarray]):
    """Frame-stacked uint8 images, channel-first, as the harness's pixel envs give them.

    :param frame_stack: frames per observation (3 channels each); a reset repeats the first.
    :param coordinates: every frame is :data:`COORDINATES` (in all channels) instead of noise.
    :param episode_length: steps before a time-limit truncation.
    """

    def __init__(self, frame_stack: int = 1, coordinates: bool = False, episode_length: int = 25) -> None:
        self.observation_space = spaces.Box(0, 255, (3 * frame_stack, SIZE, SIZE), np.uint8)
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        self.frame_stack = frame_stack
        self.coordinates = coordinates
        self.episode_length = episode_length
        self._frames: list[np.ndarray] = []
        self._t = 0

    def _frame(self) -> np.ndarray:
        if self.coordinates:
            return np.repeat(COORDINATES[None], 3, axis=0)
        return self.np_random.integers(0, 256, (3, SIZE, SIZE), dtype=np.uint8)

    def _obs(self) -> np.ndarray:
        return np.concatenate(self._frames, axis=0)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        self._frames = [self._frame()] * self.frame_stack
        self._t = 0
        return self._obs(), {}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        self._t += 1
        self._frames = [*self._frames[1:], self._frame()]
        # Something to learn: small actions pay.
        reward = -float(np.abs(action).sum())
        return self._obs(), reward, False, self._t >= self.episode_length, {}


class DictImageEnv(gym.Env[dict[str, Any], np.ndarray]):
    """A uint8 image (large enough for SB3's NatureCNN in MultiInputPolicy) beside a state vector."""

    def __init__(self) -> None:
        self.observation_space = spaces.Dict(
            {
                "image": spaces.Box(0, 255, (3, 36, 36), np.uint8),
                "state": spaces.Box(-1.0, 1.0, (4,), np.float32),
            }
        )
        self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, Any]]:
        super().reset(seed=seed)
        self.observation_space.seed(seed)
        return self.observation_space.sample(), {}

    def step(self, action: np.ndarray) -> tuple[dict[str, Any], float, bool, bool, dict[str, Any]]:
        return self.observation_space.sample(), 0.0, False, False, {}


def tiny_policy(features_dim: int = 16) -> dict[str, Any]:
    """policy_kwargs for fast tests: a two-stage ImpalaCNN and one hidden layer."""
    return {
        "net_arch": [16],
        "features_extractor_class": ImpalaCNN,
        "features_extractor_kwargs": {"features_dim": features_dim, "channels": (4, 8)},
    }


def make_model(env: gym.Env[Any, Any], pad: int = 4, frame_stack: int | None = None, **kwargs: Any) -> DrQSAC:
    """A tiny DrQSAC; with ``frame_stack``, on the harness's FrameStackReplayBuffer."""
    if frame_stack is not None:
        kwargs.setdefault("replay_buffer_class", FrameStackReplayBuffer)
        kwargs.setdefault("replay_buffer_kwargs", {"frame_stack": frame_stack})
    kwargs.setdefault("policy_kwargs", tiny_policy())
    defaults: dict[str, Any] = {"buffer_size": 1000, "learning_starts": 50, "batch_size": 16, "seed": 0}
    return DrQSAC("CnnPolicy", env, augmentation_pad=pad, device="cpu", **{**defaults, **kwargs})


def filled(model: DrQSAC, steps: int = 60) -> DrQSAC:
    """Collect ``steps`` transitions through SB3's own loop, without updates."""
    model.learning_starts = 10 * steps
    model.learn(steps)
    return model


def batches_train_sees(
    model: DrQSAC, monkeypatch: pytest.MonkeyPatch, batch_size: int = 64, seed: int = 0
) -> tuple[ReplayBufferSamples, ReplayBufferSamples]:
    """The batch ``SAC.train`` samples inside ``DrQSAC.train``, and the raw sample of the same indices.

    ``SAC.train`` is replaced by what it does to get a batch, ``self.replay_buffer.sample(batch_size,
    env=self._vec_normalize_env)``; the same numpy seed draws the same replay indices for both.
    """
    seen: list[ReplayBufferSamples] = []

    def sample_like_sac(self: SAC, gradient_steps: int, batch_size: int = 64) -> None:
        assert self.replay_buffer is not None
        seen.append(self.replay_buffer.sample(batch_size, env=self._vec_normalize_env))

    monkeypatch.setattr(SAC, "train", sample_like_sac)
    np.random.seed(seed)
    model.train(1, batch_size)
    assert model.replay_buffer is not None
    np.random.seed(seed)
    raw = model.replay_buffer.sample(batch_size)
    return seen[0], raw


def shifts(batch: th.Tensor) -> np.ndarray:
    """Per sample and channel, the (dy, dx) shift of a batch of shifted :data:`COORDINATES` frames.

    The centre pixel (8, 8) is not clamped at the border for pads up to 7, so it names its source.
    """
    centre = batch[:, :, SIZE // 2, SIZE // 2].numpy().astype(np.int64)
    return np.stack([centre // SIZE - SIZE // 2, centre % SIZE - SIZE // 2], axis=-1)  # (N, C, 2)


# ---------------------------------------------------------------------- ImpalaCNN


@pytest.mark.parametrize(("shape", "channels"), [((3, 16, 16), (16, 32, 32)), ((9, 32, 32), (4, 8))])
def test_impala_output_shape_and_every_parameter_gets_a_gradient(
    shape: tuple[int, int, int], channels: tuple[int, ...]
) -> None:
    # Seeded: with an unlucky initialisation every output unit of a narrow ReLU layer can be dead.
    th.manual_seed(0)
    space = spaces.Box(0, 255, shape, np.uint8)
    net = ImpalaCNN(space, features_dim=8, channels=list(channels))  # a YAML list
    assert net.features_dim == 8 and net.channels == channels
    out = net(th.rand(5, *shape))
    assert out.shape == (5, 8) and (out >= 0).all(), "relu after the linear layer"
    out.square().sum().backward()
    for name, p in net.named_parameters():
        assert p.grad is not None and p.grad.abs().sum() > 0, name


def test_impala_layout_on_the_harness_frames() -> None:
    # 9x84x84 (3 stacked RGB frames): three halvings 84 -> 42 -> 21 -> 11, 32 channels, then 256.
    net = ImpalaCNN(spaces.Box(0, 255, (9, 84, 84), np.uint8))
    linear = net.linear[0]
    assert isinstance(linear, th.nn.Linear)
    assert (linear.in_features, linear.out_features) == (32 * 11 * 11, 256)
    stages = [m for m in net.cnn if isinstance(m, th.nn.Sequential)]
    assert len(stages) == 3
    convs = [m for m in net.modules() if isinstance(m, th.nn.Conv2d)]
    assert len(convs) == 3 * 5 and all(c.kernel_size == (3, 3) for c in convs), "per stage: 1 + 2 blocks x 2"


def test_impala_does_not_scale_its_input() -> None:
    # The policy scales uint8 to [0, 1] (normalize_images); x255 inputs must give other features.
    # Seeded and 64 wide: an unseeded 4-wide ReLU output was once all zero for both inputs (CI).
    th.manual_seed(0)
    net = ImpalaCNN(spaces.Box(0, 255, (3, 16, 16), np.uint8), features_dim=64)
    x = th.rand(2, 3, 16, 16)
    out = net(x)
    assert (out > 0).any(), "a test of scaling needs live output units"
    assert not th.allclose(out, net(255 * x))


@pytest.mark.parametrize(
    ("space", "channels"),
    [
        (spaces.Box(-1, 1, (8,), np.float32), (16,)),
        (spaces.Box(0, 255, (3, 16, 16), np.uint8), ()),
        (spaces.Box(0, 255, (3, 16, 16), np.uint8), (16, 0)),
    ],
)
def test_impala_refuses_what_it_cannot_encode(space: spaces.Box, channels: tuple[int, ...]) -> None:
    with pytest.raises(ValueError, match="ImpalaCNN"):
        ImpalaCNN(space, channels=channels)


# ---------------------------------------------------------------------- augmentation


@pytest.mark.parametrize("frame_stack", [None, 3], ids=["ReplayBuffer", "FrameStackReplayBuffer"])
def test_train_samples_shifted_images_and_nothing_else_changes(
    frame_stack: int | None, monkeypatch: pytest.MonkeyPatch
) -> None:
    env = ImageEnv(frame_stack=frame_stack or 1)
    model = filled(make_model(env, pad=4, frame_stack=frame_stack))
    assert isinstance(model.replay_buffer, FrameStackReplayBuffer if frame_stack else ReplayBuffer)
    seen, raw = batches_train_sees(model, monkeypatch)
    for name in ("observations", "next_observations"):
        a, r = getattr(seen, name), getattr(raw, name)
        assert a.shape == r.shape and a.dtype == r.dtype == th.uint8, name
        assert not th.equal(a, r), f"{name} are not augmented"
        # Shifted by at most 4 pixels, so most of each image survives, displaced.
        assert (a == r).float().mean() < 0.5, name
    for name in ("actions", "rewards", "dones"):
        assert th.equal(getattr(seen, name), getattr(raw, name)), name
    assert seen.discounts is None and raw.discounts is None
    assert model.replay_buffer is not None and type(model.replay_buffer).__name__.endswith("ReplayBuffer")


@pytest.mark.parametrize("frame_stack", [None, 3], ids=["ReplayBuffer", "FrameStackReplayBuffer"])
def test_pad_zero_gives_the_raw_sample(frame_stack: int | None, monkeypatch: pytest.MonkeyPatch) -> None:
    model = filled(make_model(ImageEnv(frame_stack=frame_stack or 1), pad=0, frame_stack=frame_stack))
    seen, raw = batches_train_sees(model, monkeypatch)
    for a, r in zip(seen, raw, strict=True):
        if a is None or r is None:
            assert a is r  # discounts: None for one-step returns
        else:
            assert th.equal(a, r)


@pytest.mark.parametrize("pad", [1, 4, 7])
def test_shifts_are_drq_crops_independent_per_sample_and_between_obs_and_next_obs(
    pad: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    model = filled(make_model(ImageEnv(frame_stack=3, coordinates=True), pad=pad, frame_stack=3))
    seen, raw = batches_train_sees(model, monkeypatch, batch_size=128)
    by_part = {}
    for name in ("observations", "next_observations"):
        batch, source = getattr(seen, name), getattr(raw, name).numpy()
        s = shifts(batch)
        assert (s == s[:, :1]).all(), "all frames of a stack shift together"
        assert np.abs(s).max() <= pad and np.abs(s).max() == pad, "shifts span [-pad, pad]"
        # Exactly DrQ's augmentation: the crop of the edge-padded image at offset (pad + dy, pad + dx).
        padded = np.pad(source, ((0, 0), (0, 0), (pad, pad), (pad, pad)), mode="edge")
        for i, (dy, dx) in enumerate(s[:, 0]):
            crop = padded[i, :, pad + dy : pad + dy + SIZE, pad + dx : pad + dx + SIZE]
            assert np.array_equal(batch[i].numpy(), crop), (name, i)
        by_part[name] = s[:, 0]
        assert len({tuple(x) for x in by_part[name]}) > 1, "one shift per sample, not per batch"
    same = (by_part["observations"] == by_part["next_observations"]).all(axis=1)
    assert same.mean() < 0.5, "obs and next_obs must be shifted independently"


def test_dict_observations_shift_their_images_only(monkeypatch: pytest.MonkeyPatch) -> None:
    model = DrQSAC(
        "MultiInputPolicy",
        DictImageEnv(),
        buffer_size=200,
        learning_starts=10,
        batch_size=8,
        policy_kwargs={"net_arch": [8]},
        seed=0,
        device="cpu",
    )
    filled(model, 30)
    assert isinstance(model.replay_buffer, DictReplayBuffer)
    seen, raw = batches_train_sees(model, monkeypatch, batch_size=32)
    for name in ("observations", "next_observations"):
        a, r = getattr(seen, name), getattr(raw, name)
        assert th.equal(a["state"], r["state"]), name
        assert not th.equal(a["image"], r["image"]), name


def test_the_stored_transitions_are_never_changed() -> None:
    model = filled(make_model(ImageEnv(frame_stack=3), frame_stack=3))
    assert isinstance(model.replay_buffer, FrameStackReplayBuffer)
    before = model.replay_buffer.frames.copy()
    model.train(5, 32)
    assert np.array_equal(model.replay_buffer.frames, before)


def test_the_stand_in_buffer_is_gone_after_train_even_when_it_fails(monkeypatch: pytest.MonkeyPatch) -> None:
    model = filled(make_model(ImageEnv()))
    buffer = model.replay_buffer

    def failing(self: SAC, gradient_steps: int, batch_size: int = 64) -> None:
        assert self.replay_buffer is not buffer
        assert self.replay_buffer.size() == buffer.size(), "other attributes are the buffer's"  # type: ignore[union-attr]
        raise RuntimeError("boom")

    monkeypatch.setattr(SAC, "train", failing)
    with pytest.raises(RuntimeError, match="boom"):
        model.train(1, 8)
    assert model.replay_buffer is buffer


def test_augmenting_needs_images() -> None:
    features = ImageEnv()
    features.observation_space = spaces.Box(-1.0, 1.0, (6,), np.float32)
    with pytest.raises(ValueError, match="shifts channel-first uint8 images"):
        DrQSAC("MlpPolicy", features, augmentation_pad=4, device="cpu")
    assert DrQSAC("MlpPolicy", features, augmentation_pad=0, device="cpu").augmentation_pad == 0
    with pytest.raises(DrQV2ConfigError, match="augmentation_pad"):
        DrQSAC("CnnPolicy", ImageEnv(), augmentation_pad=-1, device="cpu")


# ---------------------------------------------------------------------- training and saving


@pytest.mark.parametrize("frame_stack", [None, 3], ids=["ReplayBuffer", "FrameStackReplayBuffer"])
def test_trains_a_few_hundred_steps(frame_stack: int | None) -> None:
    env = ImageEnv(frame_stack=frame_stack or 1)
    model = make_model(env, pad=4, frame_stack=frame_stack)
    assert isinstance(model.actor.features_extractor, ImpalaCNN)
    assert isinstance(model.critic.features_extractor, ImpalaCNN)
    before = {k: v.clone() for k, v in model.policy.state_dict().items()}
    model.learn(200)
    assert model.num_timesteps == 200 and model._n_updates == 200 - 50
    after = model.policy.state_dict()
    changed = [k for k in before if not th.equal(before[k], after[k])]
    assert any(k.startswith("actor.features_extractor") for k in changed)
    assert any(k.startswith("critic.features_extractor") for k in changed)
    assert any(k.startswith("critic_target.") for k in changed), "Polyak updates"
    assert all(th.isfinite(v).all() for v in after.values() if v.is_floating_point())
    assert isinstance(model.replay_buffer, FrameStackReplayBuffer if frame_stack else ReplayBuffer)


def test_pad_zero_is_sac_exactly() -> None:
    # Same seed, env and settings: no augmentation must mean no difference at all. Each model is
    # built and trained before the next is built, as seeding sets the global random streams.
    def drq_sac() -> DrQSAC:
        return make_model(ImageEnv(), pad=0, learning_starts=20)

    def sac() -> SAC:
        kwargs: dict[str, Any] = {"buffer_size": 1000, "learning_starts": 20, "batch_size": 16, "seed": 0}
        return SAC("CnnPolicy", ImageEnv(), device="cpu", policy_kwargs=tiny_policy(), **kwargs)

    weights = []
    for build in (drq_sac, sac):
        model = build().learn(80)
        assert model._n_updates == 60
        weights.append(model.policy.state_dict())
    drq, plain = weights
    assert drq.keys() == plain.keys() and all(th.equal(drq[k], plain[k]) for k in drq)


def test_save_load_round_trips_the_pad_and_the_weights(tmp_path: Path) -> None:
    env = ImageEnv(frame_stack=3)
    model = make_model(env, pad=2, frame_stack=3)
    model.learn(80)
    model.save(tmp_path / "drq_sac.zip")
    loaded = DrQSAC.load(tmp_path / "drq_sac.zip", env=ImageEnv(frame_stack=3), device="cpu")
    assert loaded.augmentation_pad == 2 and loaded.augmentation.pad == 2
    assert isinstance(loaded.actor.features_extractor, ImpalaCNN)
    original, restored = model.policy.state_dict(), loaded.policy.state_dict()
    assert original.keys() == restored.keys() and all(th.equal(original[k], restored[k]) for k in original)
    obs = np.stack([env.observation_space.sample() for _ in range(4)])
    assert np.array_equal(model.predict(obs, deterministic=True)[0], loaded.predict(obs, deterministic=True)[0])
    # It trains on; its empty replay fills again (the buffer is saved separately in SB3).
    loaded.learning_starts = 20
    loaded.learn(40, reset_num_timesteps=False)
    assert loaded.num_timesteps == 120


# ---------------------------------------------------------------------- the registry entry


def test_the_entry_points_resolve_to_this_distribution() -> None:
    spec = registry.algorithms()["drq_sac"]
    assert spec.source.startswith("rmbench-drq-example "), spec.source
    assert spec.name == "drq_sac" and spec.display == "DrQ-SAC" and spec.family == registry.ACTOR_CRITIC
    assert (spec.stochastic, spec.off_policy, spec.in_paper, spec.observations) == (True, True, False, ("vision",))
    assert spec.load_class() is DrQSAC and spec.load_sampler() is sample_drq_sac
    assert "augmentation_pad" in spec.load_rules()
    assert (spec.hyperparams_dir() / "default" / "drq_sac.yml").is_file()
    assert registry.features_extractors()["ImpalaCNN"] == "rmbench_drq.impala:ImpalaCNN"
    assert registry.load_features_extractor("ImpalaCNN") is ImpalaCNN


def test_reading_the_registry_still_imports_no_torch() -> None:
    code = "import sys, harness.algorithms.registry as r; r.get('drq_sac'); print('torch' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def shipped_entry() -> dict[str, Any]:
    """The ``default`` entry of the packaged ``default/drq_sac.yml``."""
    path = registry.get("drq_sac").hyperparams_dir() / "default" / "drq_sac.yml"
    entry: dict[str, Any] = yaml.safe_load(path.read_text())["default"]
    return entry


def test_the_shipped_entry_validates_and_builds_on_harness_frames() -> None:
    hp = validate_hyperparams("drq_sac", resolve_task("reach_site"), shipped_entry())
    assert hp["augmentation_pad"] == 4 and hp["policy"] == "CnnPolicy"
    assert hp["policy_kwargs"]["features_extractor_class"] == "ImpalaCNN"
    assert hp["env_kwargs"] == {"frame_stack": 3, "action_repeat": 2}
    assert hp["replay_buffer_kwargs"]["frame_stack"] == hp["env_kwargs"]["frame_stack"]
    kwargs = materialize(hp)
    for key in ("n_timesteps", "env_kwargs"):
        kwargs.pop(key)
    kwargs["buffer_size"] = 1000  # the real size is 17.5 GB; building the networks is the point
    # The harness's pixel observations: 84x84, 3 stacked RGB frames, channel-last (SB3 transposes).
    env = ImageEnv()
    env.observation_space = spaces.Box(0, 255, (84, 84, 9), np.uint8)
    model = DrQSAC(env=env, device="cpu", **kwargs)
    assert isinstance(model.replay_buffer, FrameStackReplayBuffer) and model.augmentation_pad == 4
    assert isinstance(model.actor.features_extractor, ImpalaCNN)
    assert model.observation_space.shape == (9, 84, 84)


@pytest.mark.parametrize(
    ("key", "value"), [("augmentation_pad", -1), ("augmentation_pad", "4"), ("augmentation_pd", 4)]
)
def test_bad_augmentation_settings_are_refused(key: str, value: Any) -> None:
    with pytest.raises(ConfigError, match=key if key != "augmentation_pd" else "(?i)did you mean"):
        validate_hyperparams("drq_sac", resolve_task("reach_site"), {**shipped_entry(), key: value})


def test_features_tasks_are_refused() -> None:
    from harness.config.entries import resolve_hyperparams

    with pytest.raises(ConfigError, match="learns from pixels only"):
        resolve_hyperparams("drq_sac", resolve_task("reach_site_features"))


def test_the_sampler_searches_sac_and_the_pad() -> None:
    base = validate_hyperparams("drq_sac", resolve_task("reach_site"), shipped_entry())
    study = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=0))
    for _ in range(5):
        space = Space(study.ask(), base, {}, 100_000, Modality.VISION)
        sample_drq_sac(space)
        assert space.values["augmentation_pad"] in AUGMENTATION_PADS
        assert {"gamma", "learning_rate", "batch_size", "ent_coef", "policy_kwargs"} <= set(space.values)
        # The trial's net_arch sits beside the entry's encoder, which stays.
        assert space.values["policy_kwargs"]["features_extractor_class"] == "ImpalaCNN"
        validate_hyperparams("drq_sac", resolve_task("reach_site"), {**base, **space.values})
    pinned = Space(study.ask(), base, {"augmentation_pad": 2}, 100_000, Modality.VISION)
    sample_drq_sac(pinned)
    assert "augmentation_pad" not in pinned.values
