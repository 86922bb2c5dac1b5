"""A plug-in algorithm beside the built-ins, and the two built-ins beyond the paper (TQC, CrossQ).

The example plug-in (``examples/rmbench_drq``: DrQ-style SAC with random shifts and an IMPALA
CNN) is built and installed by pip, as a user installs it, into a folder that the CLIs of this
test see on their ``PYTHONPATH`` (a target folder, not the shared venv: installing into the venv
while other test workers collect would change what they collect). It then goes through every
command a built-in goes through: train, a 2-trial study, a sweep file, evaluate, a hub folder
and a report beside a committed baseline folder. Tiny budgets; pixel runs at
``render_quality: fast`` and action repeat 4.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from tests.cli_run import module_output
from tests.sweep_helpers import ROOT

PLUGIN = ROOT / "examples" / "rmbench_drq"
COMMITTED = ROOT / "results" / "cpu_features" / "runs" / "cpu_features"
TINY_DRQ = [
    "learning_starts:40",
    "buffer_size:1000",
    "batch_size:8",
    "policy_kwargs:{net_arch: [16], features_extractor_class: ImpalaCNN, "
    "features_extractor_kwargs: {features_dim: 16, channels: [4, 4]}}",
]
PIXELS = ["--env-kwargs", "render_quality:fast", "action_repeat:4"]


@pytest.fixture(scope="module")
def plugin_env(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    """The environment of a shell where the example plug-in is pip-installed."""
    site = tmp_path_factory.mktemp("site")
    build = tmp_path_factory.mktemp("build")
    subprocess.run(
        [sys.executable, "-m", "pip", "install", "--quiet", "--no-deps", "--no-build-isolation",
         "--target", str(site), str(PLUGIN)],
        check=True, capture_output=True, text=True, cwd=build,
    )  # fmt: skip
    return {**os.environ, "PYTHONPATH": str(site), "OMP_NUM_THREADS": "1"}


def cli(env: dict[str, str], module: str, *args: str, timeout: float = 900) -> str:
    """Run ``python -m module args`` from the project root where the plug-in is installed; its stdout."""
    return module_output(module, *args, env=env, timeout=timeout)


@pytest.mark.slow
def test_the_example_plugin_works_everywhere_a_builtin_does(plugin_env: dict[str, str], tmp_path: Path) -> None:
    env = plugin_env
    probe = (
        "import harness.algorithms.registry as r; s = r.get('drq_sac'); "
        "print(s.source, s.display, r.features_extractors()['ImpalaCNN'])"
    )
    out = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, check=True).stdout
    assert out.split()[:3] == ["rmbench-drq-example", "0.1.0", "DrQ-SAC"], out

    # train: the plug-in's own hyperparameter file, our CLI flags
    logs = tmp_path / "logs"
    cli(env, "harness.train", "--algo", "drq_sac", "--env", "reach_site", "-n", "80", "-f", str(logs),
        "--eval-freq", "80", "--eval-episodes", "1", "--num-threads", "1", *PIXELS, "-params", *TINY_DRQ)  # fmt: skip
    run = logs / "drq_sac" / "reach_site_1"
    record = yaml.safe_load((run / "reach_site" / "run.yml").read_text())
    assert record["status"] == "finished" and record["algo"] == "drq_sac"
    assert record["hyperparams_file"] == "rmbench_drq/hyperparams/default/drq_sac.yml", "named by its package"

    # tune: the plug-in's sampler, two trials
    cli(env, "harness.train", "--algo", "drq_sac", "--env", "reach_site", "-optimize", "-n", "60", "--n-trials", "2",
        "--n-evaluations", "1", "--eval-episodes", "1", "--pruner", "none", "--seed", "0", "-f", str(tmp_path / "tune"),
        "--num-threads", "1", *PIXELS, "-params", *TINY_DRQ)  # fmt: skip
    import optuna

    study = optuna.load_study(
        study_name="drq_sac-reach_site", storage=f"sqlite:///{tmp_path / 'tune' / 'drq_sac' / 'drq_sac-reach_site.db'}"
    )
    assert [t.state.name for t in study.trials] == ["COMPLETE", "COMPLETE"]
    assert all("augmentation_pad" in t.params for t in study.trials), "its own sampler searched its own key"

    # a sweep file naming it
    params = dict(item.split(":", 1) for item in TINY_DRQ)
    sweep = tmp_path / "plug.yml"
    sweep.write_text(yaml.safe_dump({
        "name": "plug", "algos": ["drq_sac"], "tasks": ["reach_site"], "seeds": [0], "n_timesteps": 80,
        "env_kwargs": {"render_quality": "fast", "action_repeat": 4},
        "algo_params": {"drq_sac": {k: yaml.safe_load(v) for k, v in params.items()}},
        "eval": {"freq": 80, "episodes": 1, "n_envs": 1}, "checkpoint_freq": 40,
    }))  # fmt: skip
    cli(env, "harness.sweep", "run", str(sweep), "-f", str(tmp_path / "sweeps"), "--workers", "1")
    swept = tmp_path / "sweeps" / "plug" / "drq_sac" / "reach_site_1"
    assert yaml.safe_load((swept / "reach_site" / "run.yml").read_text())["status"] == "finished"

    # evaluate and a hub folder that loads back
    result = tmp_path / "eval.json"
    cli(env, "harness.evaluate", "--algo", "drq_sac", "--env", "reach_site", "-f", str(logs), "-n", "1",
        "--num-threads", "1", "--json", str(result))  # fmt: skip
    assert json.loads(result.read_text())["n_episodes"] == 1
    hub = tmp_path / "hub"
    cli(env, "harness.push_to_hub", "--algo", "drq_sac", "--env", "reach_site", "-f", str(logs), "--repo-id",
        "someone/drq_sac-reach_site", "--offline", "--output-dir", str(hub), "--n-eval-episodes", "1",
        "--video-length", "0", "--num-threads", "1")  # fmt: skip
    cli(env, "harness.evaluate", "--model", str(hub / "drq_sac-reach_site.zip"), "-n", "1", "--num-threads", "1")

    # the report: its rows beside the committed baselines', its display name and family
    report = tmp_path / "report"
    cli(env, "harness.report", "-f", str(tmp_path / "sweeps" / "plug"), "-f", str(COMMITTED), "-o", str(report),
        "--baseline-episodes", "0")  # fmt: skip
    mer = (report / "mer.md").read_text()
    assert "drq_sac" in mer and "td3" in mer and "reach_site_features" in mer
    assert (report / "algo_bars.png").is_file()


@pytest.mark.slow
def test_the_example_plugins_own_tests_pass_where_it_is_installed(plugin_env: dict[str, str]) -> None:
    # Its unit tests (tiny fake envs) import it as an installed package, as its users do.
    module_output("pytest", "-q", "-p", "no:cacheprovider", str(PLUGIN / "tests"), env=plugin_env, timeout=900)


@pytest.mark.slow
def test_tqc_and_crossq_sweep_evaluate_and_report(tmp_path: Path) -> None:
    from harness import evaluate, report
    from tests.sweep_helpers import run_sweep, write_sweep

    tiny = {"learning_starts": 50, "batch_size": 16, "buffer_size": 1000, "policy_kwargs": {"net_arch": [8]}}
    sweep = write_sweep(tmp_path, name="beyond", algos=["tqc", "crossq"], seeds=[0],
                        algo_params={"tqc": tiny, "crossq": tiny})  # fmt: skip
    run_sweep("run", str(sweep), "-f", str(tmp_path / "logs"), "--workers", "1")
    for algo in ("tqc", "crossq"):
        args = ["--algo", algo, "--env", "reach_site_features", "-f", str(tmp_path / "logs" / "beyond"), "-n", "1"]
        assert evaluate.main([*args, "--json", str(tmp_path / f"{algo}.json"), "--num-threads", "1"]) == 0
        assert json.loads((tmp_path / f"{algo}.json").read_text())["n_episodes"] == 1
    out = tmp_path / "report"
    assert report.main(["-f", str(tmp_path / "logs" / "beyond"), "-o", str(out), "--baseline-episodes", "0"]) == 0
    mer = (out / "mer.md").read_text()
    assert "tqc" in mer and "crossq" in mer
