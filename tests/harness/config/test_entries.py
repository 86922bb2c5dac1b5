"""Hyperparameter files: safe parsing, both protocols for every paper task, model construction."""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pytest
import yaml
from gymnasium import spaces

from drqv2.config import HYPERPARAM_CHECKS
from drqv2.errors import DrQV2ConfigError
from harness.algorithms import registry
from harness.algorithms.classes import get_algo
from harness.cli.errors import ConfigError, as_config_error, run_cli
from harness.config.entries import (
    _CHECKED_AFTER,
    HARNESS_KEYS,
    PROTOCOLS,
    REJECTED_KEYS,
    constructor_defaults,
    load_yaml,
    materialize,
    parse_value,
    resolve_hyperparams,
    validate_hyperparams,
)
from wrappers import PAPER_TASKS, resolve_task
from wrappers.errors import EnvConfigError, RenderingUnavailableError
from wrappers.factory import check_env_kwargs


@pytest.mark.parametrize(
    ("text", "value"),
    [
        ("1e-3", 1e-3),
        ("4e5", 4e5),
        ("256", 256),
        ("true", True),
        ("lin_3e-4", "lin_3e-4"),
        ("[1, episode]", [1, "episode"]),
        ("{net_arch: [64, 64]}", {"net_arch": [64, 64]}),
        ("dict(net_arch=[64, 64], activation_fn=nn.ReLU)", {"net_arch": [64, 64], "activation_fn": "ReLU"}),
        (
            "dict(net_arch=dict(pi=[8], vf=[8]), log_std_init=-0.5)",
            {"net_arch": {"pi": [8], "vf": [8]}, "log_std_init": -0.5},
        ),
    ],
)
def test_parse_value(text: str, value: Any) -> None:
    assert parse_value(text) == value


@pytest.mark.parametrize(
    "text", ["dict(x=open('f'))", "dict(x=__import__('os'))", "dict(x=[i for i in 'ab'])", "dict(1)"]
)
def test_parse_value_refuses_code(text: str) -> None:
    with pytest.raises(ConfigError, match=r"unsupported expression|cannot parse"):
        parse_value(text)


def test_materialize_resolves_whitelisted_names_only() -> None:
    import torch

    out = materialize(
        {"policy_kwargs": {"activation_fn": "ReLU", "optimizer_class": "AdamW"}, "train_freq": [2, "step"]}
    )
    assert out["policy_kwargs"]["activation_fn"] is torch.nn.ReLU
    assert out["policy_kwargs"]["optimizer_class"] is torch.optim.AdamW
    assert out["train_freq"] == (2, "step")


class SpacesEnv(gym.Env[Any, Any]):
    """An env with given spaces, for building models without dm_control."""

    def __init__(self, observation_space: spaces.Space[Any], action_space: spaces.Space[Any]) -> None:
        self.observation_space = observation_space
        self.action_space = action_space

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None) -> tuple[Any, dict[str, Any]]:
        super().reset(seed=seed)
        return self.observation_space.sample(), {}

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        return self.observation_space.sample(), 0.0, False, False, {}


def _spaces_for(task: str, env_kwargs: dict[str, Any]) -> spaces.Space[Any]:
    settings = check_env_kwargs(task, env_kwargs)
    if task.endswith("_features"):
        # Feature sizes differ per task; any flat vector checks the configuration.
        return spaces.Box(-np.inf, np.inf, (45,), np.float32)
    return spaces.Box(0, 255, (84, 84, 3 * settings.frame_stack), np.uint8)


#: The registered algorithms (built-ins, and plug-ins when installed); the paper's protocol
#: holds the paper's seven only.
ALGOS = registry.names()
CASES = [(p, a) for p in PROTOCOLS for a in ALGOS if p == "default" or registry.get(a).in_paper]
#: Algorithms without _features entries, and without pixel entries.
PIXEL_ONLY = {a for a in ALGOS if not registry.get(a).takes("features")}
FEATURES_ONLY = {a for a in ALGOS if not registry.get(a).takes("vision")}
HYPERPARAMS_DIR = registry.get("sac").hyperparams_dir()


@pytest.mark.slow
@pytest.mark.parametrize(("protocol", "algo"), CASES)
def test_protocol_files_load_for_every_paper_task_and_build_models(protocol: str, algo: str) -> None:
    from rl_zoo3.exp_manager import ExperimentManager  # noqa: F401  (rl-zoo import side effects)
    from stable_baselines3.common.noise import NormalActionNoise

    built: dict[str, Any] = {}
    for base in PAPER_TASKS:
        for task in (base, f"{base}_features"):
            if algo in PIXEL_ONLY and task.endswith("_features"):
                with pytest.raises(ConfigError, match="learns from pixels only"):
                    resolve_hyperparams(algo, resolve_task(task), protocol)
                continue
            if algo in FEATURES_ONLY and not task.endswith("_features"):
                with pytest.raises(ConfigError, match=r"learns from state vectors \(_features tasks\) only"):
                    resolve_hyperparams(algo, resolve_task(task), protocol)
                continue
            resolved = resolve_hyperparams(algo, resolve_task(task), protocol)
            assert resolved.hyperparams["n_timesteps"] > 0
            key = f"{resolved.entry}"
            if key in built:
                assert built[key] == resolved.hyperparams, "same entry, same settings"
                continue
            built[key] = resolved.hyperparams
            kwargs = materialize(resolved.hyperparams)
            # The keys the harness consumes itself (the policy and its kwargs go to the algorithm).
            for harness_key in HARNESS_KEYS - {"policy", "policy_kwargs"}:
                kwargs.pop(harness_key, None)
            if "noise_type" in resolved.hyperparams:
                kwargs["action_noise"] = NormalActionNoise(np.zeros(9), resolved.hyperparams["noise_std"] * np.ones(9))
            if "buffer_size" in kwargs:
                kwargs["buffer_size"] = 1000  # the real sizes are GBs; allocation is not the point here
            env = SpacesEnv(_spaces_for(task, resolved.env_kwargs), spaces.Box(-1, 1, (9,), np.float32))
            model = get_algo(algo)(env=env, device="cpu", **kwargs)
            assert model.policy is not None
            if protocol == "paper" and not task.endswith("_features") and algo not in PIXEL_ONLY:
                widths = [
                    m.out_features for m in model.policy.modules() if isinstance(m, __import__("torch").nn.Linear)
                ]
                assert widths[:3] == [512, 256, 128], "the paper's MLP on the flattened frame"
    # Entries are the two defaults or a task's own (pixel or _features), nothing else.
    assert set(built) <= {"default", "default_features", *PAPER_TASKS, *(f"{t}_features" for t in PAPER_TASKS)}


def test_paper_protocol_settings() -> None:
    # The paper's settings (hyperparams/paper/); a change to the YAML that breaks one must fail here.
    sac = resolve_hyperparams("sac", resolve_task("reach_site"), "paper").hyperparams
    assert sac["learning_rate"] == 1e-3 and sac["ent_coef"] == 0.2 and sac["batch_size"] == 100
    assert (sac["learning_starts"], sac["train_freq"], sac["gradient_steps"], sac["tau"]) == (
        10000,
        50,
        50,
        0.005,
    )
    assert sac["env_kwargs"] == {"frame_stack": 1, "action_repeat": 1} and sac["n_timesteps"] == 400000
    td3 = resolve_hyperparams("td3", resolve_task("lift_brick"), "paper").hyperparams
    assert (td3["policy_delay"], td3["target_policy_noise"], td3["target_noise_clip"], td3["noise_std"]) == (
        2,
        0.2,
        0.5,
        0.1,
    )
    ppo = resolve_hyperparams("ppo", resolve_task("place_brick"), "paper").hyperparams
    assert (ppo["n_steps"], ppo["batch_size"], ppo["n_epochs"], ppo["target_kl"], ppo["clip_range"]) == (
        2000,
        2000,
        80,
        0.01,
        0.2,
    )
    trpo = resolve_hyperparams("trpo", resolve_task("place_brick"), "paper").hyperparams
    assert (trpo["target_kl"], trpo["cg_damping"], trpo["cg_max_steps"], trpo["line_search_max_iter"]) == (
        0.01,
        0.1,
        10,
        10,
    )
    vpg = resolve_hyperparams("vpg", resolve_task("reach_duplo"), "paper").hyperparams
    assert vpg["n_steps"] == 2000 and vpg["gae_lambda"] == 0.95 and vpg["learning_rate"] == 3e-4
    assert (vpg["n_vf_steps"], vpg["vf_learning_rate"], vpg["vf_lambda"]) == (80, 1e-3, 1.0)
    assert vpg["policy_kwargs"]["activation_fn"] == "Tanh" and vpg["policy_kwargs"]["log_std_init"] == -0.5


def test_default_protocol_pixel_settings() -> None:
    for algo in set(ALGOS) - FEATURES_ONLY:
        hp = resolve_hyperparams(algo, resolve_task("reach_site"), "default").hyperparams
        assert hp["policy"] == "CnnPolicy"
        assert hp["env_kwargs"] == {"frame_stack": 3, "action_repeat": 2}
        if algo in PIXEL_ONLY:
            continue
        assert (
            resolve_hyperparams(algo, resolve_task("reach_site_features"), "default").hyperparams["policy"]
            == "MlpPolicy"
        )


def test_overrides_merge_env_kwargs_key_by_key() -> None:
    resolved = resolve_hyperparams("sac", resolve_task("reach_site"), env_kwargs={"render_quality": "fast"})
    assert resolved.env_kwargs == {"frame_stack": 3, "action_repeat": 2, "render_quality": "fast"}


# --------------------------------------------------------------------------- the rule tables


def test_every_algorithm_has_a_rule_table_that_matches_its_constructor() -> None:
    for algo in ALGOS:
        defaults = constructor_defaults(get_algo(algo))
        rules = registry.get(algo).load_rules()
        assert set(rules) <= set(defaults) | HARNESS_KEYS, f"{algo}: rules for keys it does not take"
        # A None default gives no type to check a value against, so such keys need a rule.
        untyped = {k for k, v in defaults.items() if v is None} - set(rules) - _CHECKED_AFTER - set(REJECTED_KEYS)
        assert not untyped, f"{algo}: no rule for {sorted(untyped)}"
        assert set(rules) | _CHECKED_AFTER >= HARNESS_KEYS, f"{algo}: harness keys without a rule"


def _shipped_entries() -> list[tuple[str, str, str]]:
    # Each registered algorithm's files, from its own package (a plug-in ships its own).
    out = []
    for algo in ALGOS:
        for path in sorted(registry.get(algo).hyperparams_dir().glob(f"*/{algo}.yml")):
            out += [(path.parent.name, algo, key) for key in load_yaml(path)]
    return out


def test_shipped_files_are_all_found() -> None:
    entries = _shipped_entries()
    assert {(p, a) for p, a, _ in entries} == set(CASES)
    assert ("paper", "drqv2", "reach_site") in entries
    strays = [p for p in HYPERPARAMS_DIR.glob("*/*.yml") if p.stem not in ALGOS or p.parent.name not in PROTOCOLS]
    assert not strays, "every bundled file belongs to a registered algorithm and protocol"


@pytest.mark.parametrize(("protocol", "algo", "key"), _shipped_entries())
def test_every_entry_of_every_shipped_file_validates(protocol: str, algo: str, key: str) -> None:
    # Each entry on its own, including those no paper task resolves to (the default of a file
    # whose tasks all have entries).
    entry = load_yaml(registry.get(algo).hyperparams_dir() / protocol / f"{algo}.yml")[key]
    task = resolve_task({"default": "reach_site", "default_features": "reach_site_features"}.get(key, key))
    out = validate_hyperparams(algo, task, entry)
    assert set(out) == set(entry)
    materialize(out)


@pytest.mark.parametrize("algo", ["ppo", "vpg"])
@pytest.mark.parametrize("value", ["auto", "auto_0.1"])
def test_ent_coef_must_be_a_number_for_ppo_and_vpg(algo: str, value: str) -> None:
    # PPO and VPG take a float; "auto" is SAC's learned coefficient and would fail in training.
    with pytest.raises(ConfigError) as info:
        resolve_hyperparams(algo, resolve_task("reach_site_features"), overrides={"ent_coef": value})
    assert str(info.value) == f"hyperparameter ent_coef must be a number, got {value!r} (str)"


def test_sac_ent_coef_takes_auto_or_a_number() -> None:
    task = resolve_task("reach_site_features")
    for good in ("auto", "auto_0.1", 0.2):
        assert resolve_hyperparams("sac", task, overrides={"ent_coef": good}).hyperparams["ent_coef"] == good
    for bad, message in [
        ("automatic", "must be a number, 'auto' or 'auto_<number>', got 'automatic'"),
        ("auto_0", "must be in (0.0, inf], got 0.0"),
        ("auto_1e", "must be 'auto_<number>', got 'auto_1e'"),
        (-0.1, "must be in [0.0, inf], got -0.1"),
    ]:
        with pytest.raises(ConfigError, match=re.escape(f"hyperparameter ent_coef {message}")):
            resolve_hyperparams("sac", task, overrides={"ent_coef": bad})


NONE_DEFAULT_CASES = [
    ("ppo", "rollout_buffer_kwargs: [1, 2]", "hyperparameter rollout_buffer_kwargs must be a mapping, got [1, 2]"),
    (
        "vpg",
        "rollout_buffer_class: RollBuffer",
        "hyperparameter rollout_buffer_class must be one of ['RolloutBuffer', 'DictRolloutBuffer'], got 'RollBuffer'."
        " Did you mean: 'RolloutBuffer', 'DictRolloutBuffer'?",
    ),
    ("trpo", "rollout_buffer_kwargs: big", "hyperparameter rollout_buffer_kwargs must be a mapping, got 'big'"),
    ("ppo", "target_kl: small", "hyperparameter target_kl must be a number, got 'small' (str)"),
    ("ppo", "clip_range_vf: wide", "hyperparameter clip_range_vf must be a number or 'lin_<number>', got 'wide'"),
    ("sac", "replay_buffer_kwargs: 3", "hyperparameter replay_buffer_kwargs must be a mapping, got 3"),
    (
        "drqv2",
        "replay_buffer_kwargs: {frame_stak: 3}",
        "unknown replay_buffer_kwargs key 'frame_stak' for FrameStackReplayBuffer. Did you mean: 'frame_stack'?",
    ),
    ("drqv2", "replay_buffer_kwargs: {frame_stack: 0}", "replay_buffer_kwargs frame_stack must be an integer >= 1"),
]


@pytest.mark.parametrize(("algo", "line", "message"), NONE_DEFAULT_CASES)
def test_keys_whose_default_is_none_are_type_checked_at_load(
    algo: str, line: str, message: str, tmp_path: Path
) -> None:
    task = "reach_site" if algo == "drqv2" else "reach_site_features"
    policy = "CnnPolicy" if algo == "drqv2" else "MlpPolicy"
    conf = tmp_path / "conf.yml"
    conf.write_text(f"{task}:\n  policy: {policy}\n  n_timesteps: 1000\n  {line}\n")
    with pytest.raises(ConfigError) as info:
        resolve_hyperparams(algo, resolve_task(task), conf_file=str(conf))
    assert "\n" not in str(info.value) and message in str(info.value)


def test_rollout_buffer_class_is_resolved_from_a_whitelist() -> None:
    from stable_baselines3.common.buffers import RolloutBuffer

    hp = resolve_hyperparams(
        "ppo", resolve_task("reach_site_features"), overrides={"rollout_buffer_class": "RolloutBuffer"}
    ).hyperparams
    assert materialize(hp)["rollout_buffer_class"] is RolloutBuffer


def test_drqv2_checks_are_its_own_and_reach_the_harness_unchanged() -> None:
    task = resolve_task("reach_site")
    with pytest.raises(ConfigError) as info:
        resolve_hyperparams("drqv2", task, overrides={"augmentation_mode": "crops"})
    assert (
        str(info.value)
        == "augmentation_mode must be one of ['grid_sample', 'crop'], got 'crops'. Did you mean: 'crop'?"
    )
    with pytest.raises(DrQV2ConfigError, match="got 'crops'"):
        HYPERPARAM_CHECKS["augmentation_mode"]("crops")  # the table DrQV2 checks its own settings with


# --------------------------------------------------------------------------- errors of the lower packages


def _raise(error: Exception) -> None:
    raise error


@pytest.mark.parametrize(
    "error",
    [
        ConfigError("bad flag"),
        EnvConfigError("bad env kwarg"),
        DrQV2ConfigError("bad drqv2 setting"),
        RenderingUnavailableError("no GL"),
    ],
)
def test_run_cli_reports_every_packages_errors_in_one_line(error: Exception, capsys: Any) -> None:
    assert run_cli(lambda: _raise(error)) == 2
    assert capsys.readouterr().err == f"error: {error}\n"


def test_run_cli_lets_bugs_through() -> None:
    with pytest.raises(ValueError, match="a bug"):
        run_cli(lambda: _raise(ValueError("a bug")))


def test_as_config_error_keeps_the_message_and_only_converts_bad_values() -> None:
    with pytest.raises(ConfigError) as info, as_config_error():
        raise EnvConfigError("frame_stack must be an integer >= 1, got 0")
    assert str(info.value) == "frame_stack must be an integer >= 1, got 0"
    with pytest.raises(RenderingUnavailableError), as_config_error():
        raise RenderingUnavailableError("no GL")


def test_device_cuda_without_cuda_is_refused_not_silently_cpu(monkeypatch: pytest.MonkeyPatch) -> None:
    import torch

    from harness.cli.devices import check_device

    monkeypatch.setattr(torch.cuda, "is_available", lambda: False)
    with pytest.raises(ConfigError, match=r"^--device cuda: CUDA is not available here \(.*\); use --device cpu"):
        check_device("--device", "cuda")
    assert check_device("--device", "cpu") == "cpu"
    assert check_device("--device", "auto") == "auto"


def test_device_index_beyond_the_cards_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    import torch

    from harness.cli.devices import check_device

    monkeypatch.setattr(torch.cuda, "is_available", lambda: True)
    monkeypatch.setattr(torch.cuda, "device_count", lambda: 2)
    assert check_device("--device", "cuda:1") == "cuda:1"
    with pytest.raises(ConfigError, match=r"^--device cuda:2: this machine has 2 CUDA device\(s\), cuda:0 to cuda:1$"):
        check_device("--device", "cuda:2")


@pytest.mark.parametrize("algo", ["sac", "td3", "ddpg", "drqv2"])
def test_default_pixel_off_policy_entries_store_frames_once(algo: str) -> None:
    from wrappers import resolve_task

    entry = resolve_hyperparams(algo, resolve_task("reach_site"), "default").hyperparams
    assert entry["replay_buffer_class"] == "FrameStackReplayBuffer"
    assert entry["replay_buffer_kwargs"]["frame_stack"] == entry["env_kwargs"]["frame_stack"] == 3
    assert entry["buffer_size"] == 800_000


def test_rl_zoos_own_hyperparameter_file_loads_through_conf(tmp_path: Path) -> None:
    # rl-zoo ships its tuned entries with policy_kwargs as a Python string ("dict(...)"); its PPO
    # HalfCheetah-v4 entry (normalize, ReLU, log-std -2, separate 256x256 nets) loads as our
    # task's entry, parsed without eval.
    import rl_zoo3

    from harness.config.values import load_yaml

    zoo = load_yaml(Path(rl_zoo3.__file__).parent / "hyperparams" / "ppo.yml")
    entry = dict(zoo["HalfCheetah-v4"])
    assert isinstance(entry["policy_kwargs"], str) and entry["policy_kwargs"].strip().startswith("dict(")
    conf = tmp_path / "zoo_ppo.yml"
    conf.write_text(yaml.safe_dump({"reach_site_features": entry}))
    resolved = resolve_hyperparams("ppo", resolve_task("reach_site_features"), conf_file=str(conf))
    hp = resolved.hyperparams
    assert hp["policy_kwargs"] == {
        "log_std_init": -2,
        "ortho_init": False,
        "activation_fn": "ReLU",
        "net_arch": {"pi": [256, 256], "vf": [256, 256]},
    }
    assert hp["normalize"] is True and hp["n_timesteps"] == 1_000_000 and hp["gae_lambda"] == 0.92
    bad = {**entry, "policy_kwargs": "dict(net_arch=__import__('os').getcwd())"}
    conf.write_text(yaml.safe_dump({"reach_site_features": bad}))
    with pytest.raises(ConfigError, match="unsupported expression"):
        resolve_hyperparams("ppo", resolve_task("reach_site_features"), conf_file=str(conf))
