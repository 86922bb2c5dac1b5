"""The algorithm registry: built-in entries, plug-ins through entry points, and their errors.

Plug-ins are real distributions here: a ``*.dist-info`` folder with ``entry_points.txt`` on
``sys.path`` is what ``pip install`` leaves, and ``importlib.metadata`` finds it the same way.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap
from collections.abc import Iterator
from pathlib import Path

import pytest

from harness.algorithms import registry
from harness.cli.errors import ConfigError
from harness.config.entries import resolve_hyperparams
from wrappers import resolve_task

SPEC_MODULE = """
from harness.algorithms.registry import ACTOR_CRITIC, AlgoSpec

SPEC = AlgoSpec(
    name="{name}", algorithm="stable_baselines3:SAC", display="My SAC", family=ACTOR_CRITIC,
    stochastic=True, off_policy=True, observations=("features",), rules="harness.algorithms.rules:SAC",
    hyperparams="{package}.hp", sampler=None,
)
NOT_A_SPEC = 42
"""


def make_plugin(root: Path, dist: str, package: str, algorithms: dict[str, str], extractors: dict[str, str]) -> None:
    """Write an installed-looking distribution: its package, its hyperparameters and its dist-info."""
    (root / package / "hp" / "default").mkdir(parents=True)
    (root / package / "__init__.py").write_text("")
    (root / package / "hp" / "__init__.py").write_text("")
    for name in algorithms:
        (root / package / f"spec_{name}.py").write_text(SPEC_MODULE.format(name=name, package=package))
        (root / package / "hp" / "default" / f"{name}.yml").write_text(
            "default_features:\n  n_timesteps: 300\n  policy: MlpPolicy\n  learning_starts: 10\n"
            "  buffer_size: 1000\n  batch_size: 16\n  policy_kwargs: {net_arch: [8]}\n"
        )
    info = root / f"{dist.replace('-', '_')}-1.0.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {dist}\nVersion: 1.0\n")
    lines = ["[rmbench.algorithms]", *(f"{k} = {v}" for k, v in algorithms.items())]
    lines += ["[rmbench.features_extractors]", *(f"{k} = {v}" for k, v in extractors.items())]
    (info / "entry_points.txt").write_text("\n".join(lines) + "\n")


@pytest.fixture
def site(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Iterator[Path]:
    """A folder on sys.path for fake installed distributions; the registry is reloaded around it."""
    monkeypatch.syspath_prepend(str(tmp_path))
    registry.clear_cache()
    yield tmp_path
    monkeypatch.undo()
    registry.clear_cache()
    for name in [m for m in sys.modules if m.startswith("plug")]:
        del sys.modules[name]


def test_builtins_in_table_order_with_their_facts() -> None:
    assert registry.names()[:9] == ["vpg", "trpo", "ppo", "ddpg", "td3", "sac", "drqv2", "tqc", "crossq"]
    paper = [s.name for s in registry.BUILTINS if s.in_paper]
    assert paper == ["vpg", "trpo", "ppo", "ddpg", "td3", "sac", "drqv2"]
    assert {s.name for s in registry.BUILTINS if s.family == registry.POLICY_OPTIMIZATION} == {"vpg", "trpo", "ppo"}
    assert {s.name for s in registry.BUILTINS if s.stochastic} == {"vpg", "trpo", "ppo", "sac", "tqc", "crossq"}
    assert {s.name for s in registry.BUILTINS if s.off_policy} == {"ddpg", "td3", "sac", "drqv2", "tqc", "crossq"}
    for spec in registry.BUILTINS:
        cls = spec.load_class()
        from stable_baselines3.common.off_policy_algorithm import OffPolicyAlgorithm

        assert issubclass(cls, OffPolicyAlgorithm) == spec.off_policy, spec.name
        assert spec.load_sampler() is not None and spec.load_rules()
        assert (spec.hyperparams_dir() / "default" / f"{spec.name}.yml").is_file()
        assert (spec.hyperparams_dir() / "paper" / f"{spec.name}.yml").is_file() == spec.in_paper


def test_reading_the_registry_imports_no_torch() -> None:
    # harness.report reads display names and families; it must not pay for torch.
    code = "import sys, harness.algorithms.registry as r; r.algorithms(); r.names(); print('torch' in sys.modules)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout
    assert out.strip() == "False"


def test_a_plugin_algorithm_and_extractor_are_registered_with_their_distribution(site: Path) -> None:
    make_plugin(site, "my-plugin", "plugone", {"mysac": "plugone.spec_mysac:SPEC"}, {"TinyNet": "plugone.nets:TinyNet"})
    spec = registry.get("mysac")
    assert spec.source == "my-plugin 1.0" and spec.display == "My SAC"
    assert registry.names()[-1] == "mysac", "plug-ins after the built-ins"
    assert registry.features_extractors()["TinyNet"] == "plugone.nets:TinyNet"
    resolved = resolve_hyperparams("mysac", resolve_task("reach_site_features"))
    assert resolved.hyperparams["n_timesteps"] == 300 and resolved.source.endswith("plugone/hp/default/mysac.yml")
    with pytest.raises(ConfigError, match=r"mysac \(my-plugin 1.0\) has no Optuna sampler: it cannot be tuned"):
        spec.load_sampler()


def test_a_name_clash_with_a_builtin_names_both(site: Path) -> None:
    make_plugin(site, "clashing-plugin", "plugtwo", {"sac": "plugtwo.spec_sac:SPEC"}, {})
    with pytest.raises(registry.RegistryError) as err:
        registry.algorithms()
    assert str(err.value) == "algorithm 'sac' is registered twice: by rmbench-sb3 (built-in) and by clashing-plugin 1.0"


def test_a_name_clash_between_two_plugins_names_both(site: Path) -> None:
    make_plugin(site, "first-plugin", "plugthree", {"same": "plugthree.spec_same:SPEC"}, {"Net": "plugthree:Net"})
    make_plugin(site, "second-plugin", "plugfour", {"same": "plugfour.spec_same:SPEC"}, {"Net": "plugfour:Net"})
    with pytest.raises(
        registry.RegistryError, match=r"registered twice: by first-plugin 1\.0 and by second-plugin 1\.0"
    ):
        registry.algorithms()
    with pytest.raises(registry.RegistryError, match="features extractor 'Net' is registered twice"):
        registry.features_extractors()


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("plugfive.spec_bad:NOT_A_SPEC", "plugfive.spec_bad:NOT_A_SPEC is not a harness.algorithms.registry.AlgoSpec"),
        ("plugfive.missing:SPEC", "cannot load 'plugfive.missing:SPEC' (ModuleNotFoundError"),
        ("plugfive.spec_bad:SPEC", "registers an AlgoSpec named 'bad'"),
    ],
)
def test_a_broken_entry_point_is_a_one_line_cli_error(site: Path, value: str, message: str) -> None:
    make_plugin(site, "broken-plugin", "plugfive", {"bad": "plugfive.spec_bad:SPEC"}, {})
    info = next(site.glob("broken_plugin-*.dist-info"))
    name = "other" if value.endswith(":SPEC") and "spec_bad" in value else "bad"
    (info / "entry_points.txt").write_text(f"[rmbench.algorithms]\n{name} = {value}\n")
    # The broken entry breaks only the command that names it: --algo <its name> is one line.
    argv = ["--algo", name, "--env", "reach_site_features"]
    code = f"import sys; from harness.train import main; sys.exit(main({argv!r}))"
    proc = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env={**_env(), "PYTHONPATH": str(site)}
    )
    assert proc.returncode == 2, proc.stderr[-2000:]
    lines = proc.stderr.strip().splitlines()
    errors = [line for line in lines if line.startswith("error: ")]
    assert errors == [lines[-1]] and message in lines[-1], proc.stderr
    assert "Traceback" not in proc.stderr and "PluginWarning" in proc.stderr  # the warning, then the error


def test_a_broken_plugin_leaves_the_builtins_working_with_a_warning(site: Path) -> None:
    make_plugin(site, "broken-plugin", "plugfive", {"bad": "plugfive.spec_bad:SPEC"}, {})
    info = next(site.glob("broken_plugin-*.dist-info"))
    (info / "entry_points.txt").write_text("[rmbench.algorithms]\nbad = plugfive.missing:SPEC\n")
    with pytest.warns(
        registry.PluginWarning, match=r"entry point 'bad' of broken-plugin 1.0: cannot load .*; left out"
    ):
        names = registry.names()
    assert "bad" not in names and "sac" in names and registry.get("sac").name == "sac"
    assert registry.known("bad") is None  # a report reads a run of it as a plug-in not installed
    with pytest.raises(registry.RegistryError, match=r"entry point 'bad' of broken-plugin 1\.0: cannot load"):
        registry.get("bad")


def test_a_registered_extractor_of_the_wrong_type_is_refused_by_name(site: Path) -> None:
    make_plugin(site, "typo-plugin", "plugseven", {}, {"Net": "plugseven:Net"})
    (site / "plugseven" / "__init__.py").write_text("Net = 3\n")
    with pytest.raises(
        registry.RegistryError,
        match=r"features extractor 'Net': plugseven:Net is a int, not a subclass of .*BaseFeaturesExtractor",
    ):
        registry.load_features_extractor("Net")


def _env() -> dict[str, str]:
    import os

    return {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}


def test_an_unknown_name_is_a_one_line_error_with_a_suggestion(capsys: pytest.CaptureFixture[str]) -> None:
    from harness.train import main

    assert main(["--algo", "tcq", "--env", "reach_site_features"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--algo must be one of [" in err[0] and "Did you mean: 'tqc'?" in err[0]


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ({"policy": "stable_baselines3.sac.policies.SACPolicy"}, "hyperparameter policy for sac must be one of"),
        ({"policy_kwargs": {"features_extractor_class": "os.system"}}, "features_extractor_class must be one of"),
        ({"policy_kwargs": {"activation_fn": "builtins.eval"}}, "activation_fn must be one of"),
        ({"replay_buffer_class": "my.module.Buffer"}, "replay_buffer_class must be one of"),
    ],
)
def test_a_class_path_in_a_hyperparameter_file_is_refused(
    entry: dict[str, object], message: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import yaml

    from harness.train import main

    base = {"n_timesteps": 100, "policy": "MlpPolicy", "buffer_size": 100}
    conf = tmp_path / "evil.yml"
    conf.write_text(yaml.safe_dump({"reach_site_features": {**base, **entry}}))
    assert main(["--algo", "sac", "--env", "reach_site_features", "-conf", str(conf), "-f", str(tmp_path / "l")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and message in err[0], err
    assert not (tmp_path / "l").exists()


def test_malformed_specs_fail_when_made() -> None:
    good = dict(
        name="x", algorithm="a.b:C", display="X", family=registry.ACTOR_CRITIC, stochastic=True, off_policy=True,
        observations=("features",), rules="a:B", hyperparams="p",
    )  # fmt: skip
    registry.AlgoSpec(**good)
    for key, value, message in [
        ("name", "Bad-Name", "the name must match"),
        ("family", "value-based", "family must be one of"),
        ("observations", ("depth",), "observations must be a non-empty subset"),
        ("algorithm", "no_colon", "is not a 'package.module:attribute' reference"),
    ]:
        with pytest.raises(registry.RegistryError, match=message):
            registry.AlgoSpec(**{**good, key: value})


def test_the_plugin_docs_name_the_entry_point_groups() -> None:
    root = Path(__file__).resolve().parents[3]
    page = (root / "docs" / "plugins.md").read_text()
    for group in (registry.ALGORITHMS_GROUP, registry.FEATURES_EXTRACTORS_GROUP, registry.POLICIES_GROUP):
        assert group in page, group
    assert textwrap.dedent("Benchmark your own algorithm") in page
    assert "(docs/plugins.md)" in (root / "README.md").read_text()  # the front page links to it


def test_algo_names_are_matched_regardless_of_case() -> None:
    # Issue 41: --algo TD3 was "must be one of [...], got 'TD3'" with no suggestion.
    from harness import evaluate
    from harness.cli.flags import parse_args
    from harness.run.resolved import resolve
    from harness.train import parse_args as train_args

    assert [registry.canonical(n) for n in ("TD3", "DrQv2", "nope")] == ["td3", "drqv2", "nope"]
    assert registry.get("SAC").name == "sac" and registry.known("Ppo") is registry.get("ppo")
    run = resolve(train_args(["--algo", "TD3", "--env", "reach_site_features", "--seed", "0"]))
    # The run folder, args.yml and run.yml take the run's args: the registered spelling.
    assert run.args.algo == run.algo.name == run.resolved.algo == "td3"
    published = Path(__file__).resolve().parents[3] / "results/cpu_features/hub/td3-reach_site_features"
    for argv, algo in [
        (["--algo", "Zero", "--env", "reach_site_features"], "zero"),
        (["--algo", "TD3", "--model", str(published / "td3-reach_site_features.zip")], "td3"),
    ]:
        assert evaluate.source_from_args(parse_args(evaluate.Args, evaluate.build_parser(), argv)).algo == algo
