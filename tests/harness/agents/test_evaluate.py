"""harness.evaluate and harness.push_to_hub: every loading path, videos, JSON and bad input."""

from __future__ import annotations

import json
import shlex
import shutil
import zipfile
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest

from harness import evaluate, push_to_hub
from harness.agents import evaluation, hub
from harness.agents import loading as agents
from harness.agents.baselines import run_baseline
from harness.cli.errors import ConfigError
from harness.records import run_record
from harness.train import main as train_main
from tests.harness.run.test_train import tiny_args
from tests.hub_cache import fill_hub_cache

TASK = "reach_site_features"


@pytest.fixture(scope="module")
def logs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """One tiny TD3 run with checkpoints at 100 and 200 steps and a best model."""
    folder = tmp_path_factory.mktemp("logs")
    args = tiny_args("td3", TASK, folder, steps=250, seed=3, extra=["--save-freq", "100"])
    args[args.index("--eval-freq") + 1] = "125"
    assert train_main(args) == 0
    return folder


def run_dir(logs: Path) -> Path:
    return logs / "td3" / f"{TASK}_1"


def test_run_folder_paths_load_the_final_best_and_checkpoint_models(logs: Path) -> None:
    final = agents.from_run_folder("td3", TASK, logs)
    assert final.model_path == run_dir(logs) / f"{TASK}.zip"
    assert final.env_kwargs == {
        "observation": "features",
        "frame_stack": 1,
        "action_repeat": 2,
        "render_quality": "default",
    }
    assert agents.from_run_folder("td3", TASK, logs, load_best=True).model_path == run_dir(logs) / "best_model.zip"
    ckpt = agents.from_run_folder("td3", TASK, logs, 1, load_checkpoint=100)
    assert ckpt.model_path == run_dir(logs) / "rl_model_100_steps.zip"
    last = agents.from_run_folder("td3", TASK, logs, load_last_checkpoint=True)
    assert last.model_path == run_dir(logs) / "rl_model_200_steps.zip"  # 200 > 100, not sorted as text
    result = evaluation.evaluate(final, 2, seed=5)
    assert len(result.stats.returns) == 2
    assert result.stats.lengths == (125, 125)


def test_evaluation_is_deterministic_and_episode_seeds_are_seed_plus_i(logs: Path) -> None:
    source = agents.from_run_folder("td3", TASK, logs)
    two = evaluation.evaluate(source, 2, seed=10)
    again = evaluation.evaluate(source, 2, seed=10)
    second = evaluation.evaluate(source, 1, seed=11)
    assert two.stats == again.stats
    assert two.stats.returns[1] == second.stats.returns[0]


def test_cli_prints_returns_and_writes_json(logs: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "result.json"
    argv = ["--algo", "td3", "--env", TASK, "-f", str(logs), "-n", "3", "--seed", "7", "--json", str(out)]
    assert evaluate.main(argv) == 0
    printed = capsys.readouterr().out
    data = json.loads(out.read_text())
    assert data["n_episodes"] == 3 and len(data["returns"]) == 3
    assert data["mean_return"] == pytest.approx(np.mean(data["returns"]))
    assert data["std_return"] == pytest.approx(np.std(data["returns"]))
    assert data["seed"] == 7 and data["deterministic"] is True and data["algo"] == "td3"
    assert f"mean {data['mean_return']:.3f}" in printed


def test_model_file_path_reads_the_run_settings_beside_it(logs: Path) -> None:
    source = agents.from_model_file(run_dir(logs) / "best_model.zip")
    assert (source.algo, source.task) == ("td3", TASK)
    assert source.env_kwargs["action_repeat"] == 2


def test_bare_model_file_needs_algo_and_env(logs: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bare = tmp_path / "model.zip"
    shutil.copy(run_dir(logs) / f"{TASK}.zip", bare)
    assert evaluate.main(["--model", str(bare)]) == 2
    assert "pass --algo and --env" in capsys.readouterr().err
    # Without the run's settings nothing is guessed: the action repeat (invisible in the
    # model's spaces) must be stated; a TD3 trained at 2 would otherwise run at 1.
    argv = ["--model", str(bare), "--algo", "td3", "--env", TASK, "-n", "1"]
    assert evaluate.main(argv) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no run.yml, no rl-zoo env_kwargs.yml or config.yml beside it" in err[0]
    assert "state them with --env-kwargs" in err[0]
    argv += ["--env-kwargs", "action_repeat:2"]
    assert evaluate.main(argv) == 0
    assert "(mean length 125 agent steps = 250 control steps)" in capsys.readouterr().out


def test_video_has_one_frame_per_step_plus_the_reset_at_the_requested_size(logs: Path, tmp_path: Path) -> None:
    source = agents.from_run_folder("td3", TASK, logs)
    fast = {"render_quality": "fast"}  # rendering is the cost here; quality does not change the spaces
    mp4 = evaluation.evaluate(source, 2, env_overrides=fast, video=tmp_path / "a.mp4", video_episodes=1, video_size=64)
    frames = iio.imread(tmp_path / "a.mp4")
    assert mp4.video_frames == 126 == len(frames)  # 125 steps + the first frame
    assert frames.shape[1:] == (64, 64, 3)
    gif = evaluation.evaluate(
        source, 2, env_overrides=fast, video=tmp_path / "b.gif", video_episodes=2, video_size=32, video_max_frames=140
    )
    frames = iio.imread(tmp_path / "b.gif")
    assert gif.video_frames == 140 == len(frames)  # into the second episode, cut at 140
    assert frames.shape[1:3] == (32, 32)


def test_baselines_run_through_the_same_path(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    out = tmp_path / "zero.json"
    assert evaluate.main(["--algo", "zero", "--env", TASK, "-n", "2", "--seed", "3", "--json", str(out)]) == 0
    data = json.loads(out.read_text())
    expected = run_baseline("zero", TASK, 2, 3, {"observation": "features", "frame_stack": 1, "action_repeat": 2})
    assert data["returns"] == pytest.approx(list(expected.returns))
    assert data["env_kwargs"]["action_repeat"] == 2  # the default protocol's setting
    assert evaluate.main(["--algo", "random", "--env", TASK, "-n", "1"]) == 0


def test_push_to_hub_writes_the_folder_and_evaluate_loads_it_offline(
    logs: Path, tmp_path: Path, offline_hub: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    folder = tmp_path / "hub"
    argv = ["--algo", "td3", "--env", TASK, "-f", str(logs), "--repo-id", "me/td3-test", "--output-dir", str(folder)]
    assert push_to_hub.main([*argv, "--n-eval-episodes", "2", "--video-length", "30"]) == 0
    assert "offline: not uploaded" in capsys.readouterr().out  # HF_HUB_OFFLINE=1: folder only
    names = {p.name for p in folder.iterdir()}
    assert names >= {f"td3-{TASK}.zip", "config.yml", "args.yml", "env_kwargs.yml", "run.yml", "results.json",
                     "train_eval_metrics.zip", "replay.mp4", "README.md"}  # fmt: skip
    assert len(iio.imread(folder / "replay.mp4")) == 30
    with zipfile.ZipFile(folder / "train_eval_metrics.zip") as metrics:
        assert set(metrics.namelist()) == {"0.monitor.csv", "evaluations.npz"}
    results = json.loads((folder / "results.json").read_text())
    assert results["eval_machine"]["cpu"] == run_record.cpu_model()  # where a replay matches bitwise
    card = (folder / "README.md").read_text()
    assert card.startswith("---\nlibrary_name: stable-baselines3")
    assert f"{results['mean_return']:.2f} +/- {results['std_return']:.2f}" in card
    # Loaded from the cache, as a download would leave it, with the network off.
    fill_hub_cache(offline_hub, "me/td3-test", folder)
    assert evaluate.main(["--repo-id", "me/td3-test", "-n", "2"]) == 2
    assert "pass --trust-pickles" in capsys.readouterr().err  # never unpickled without consent
    out = tmp_path / "hub.json"
    assert evaluate.main(["--repo-id", "me/td3-test", "-n", "2", "--trust-pickles", "--json", str(out)]) == 0
    again = json.loads(out.read_text())
    assert again["origin"] == "hub:me/td3-test"
    assert again["returns"] == pytest.approx(results["returns"])  # same model, same seeds
    # The card's "Use" command for the folder as shipped works offline, run inside the folder.
    use = next(line for line in card.splitlines() if line.startswith("python -m harness.evaluate --model "))
    monkeypatch.chdir(folder)
    capsys.readouterr()
    assert evaluate.main(shlex.split(use)[3:]) == 0
    printed = capsys.readouterr().out
    assert "results.json: these 2 episodes match the recorded ones" in printed


def test_evaluate_says_when_the_recorded_episodes_differ(logs: Path, tmp_path: Path) -> None:
    source = agents.from_run_folder("td3", TASK, logs)
    folder = hub.write_hub_folder(source, "me/x", tmp_path / "hub", n_eval_episodes=2, video_length=0)
    recorded = json.loads((folder / "results.json").read_text())
    recorded["returns"] = [r + 1.0 for r in recorded["returns"]]
    recorded["eval_machine"] = {"cpu": "Some Other CPU", "cpu_capability": "AVX512"}
    (folder / "results.json").write_text(json.dumps(recorded))
    result = evaluation.evaluate(agents.from_model_file(folder / f"td3-{TASK}.zip"), 2)
    note = evaluation.recorded_note(result)
    assert note is not None and "differ from the recorded ones" in note
    assert "Some Other CPU (AVX512), this machine is" in note and "distribution of returns" in note
    other_seed = evaluation.evaluate(agents.from_model_file(folder / f"td3-{TASK}.zip"), 1, seed=5)
    assert "other episodes" in str(evaluation.recorded_note(other_seed))
    # Equal returns are not enough (they are often 0 here): lengths and settings are compared first.
    recorded["returns"] = list(result.stats.returns)
    recorded["lengths"] = [length // 2 for length in result.stats.lengths]
    (folder / "results.json").write_text(json.dumps(recorded))
    assert "last [125] agent steps here and [62] there" in str(evaluation.recorded_note(result))
    recorded["env_kwargs"] = {**recorded["env_kwargs"], "action_repeat": 4}
    (folder / "results.json").write_text(json.dumps(recorded))
    assert "other env settings (action_repeat 4 there, 2 here)" in str(evaluation.recorded_note(result))


def test_load_best_of_a_run_that_never_evaluated_says_why(tmp_path: Path) -> None:
    args = tiny_args("td3", TASK, tmp_path, steps=100, seed=2)
    args[args.index("--eval-freq") + 1] = "-1"
    assert train_main(args) == 0
    with pytest.raises(ConfigError, match=r"finished without a best_model\.zip.*every --eval-freq steps"):
        agents.from_run_folder("td3", TASK, tmp_path, load_best=True)


def test_missing_hub_repo_offline_is_one_line(offline_hub: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert evaluate.main(["--repo-id", "me/nothing-here", "--trust-pickles"]) == 2
    err = capsys.readouterr().err
    assert "not in the local hub cache" in err and err.count("\n") == 1


def test_upload_failure_is_one_line_and_keeps_the_folder(
    logs: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setenv("HF_HUB_OFFLINE", "0")

    def refuse(*_: object, **__: object) -> None:
        raise OSError("no network")

    monkeypatch.setattr("huggingface_hub.HfApi.create_repo", refuse)
    argv = ["--algo", "td3", "--env", TASK, "-f", str(logs), "--repo-id", "me/x", "--output-dir", str(tmp_path / "h")]
    assert push_to_hub.main([*argv, "--n-eval-episodes", "1", "--video-length", "0"]) == 2
    err = capsys.readouterr().err
    assert "upload to 'me/x' failed: no network" in err and err.count("\n") == 1
    assert (tmp_path / "h" / f"td3-{TASK}.zip").is_file()
    assert not (tmp_path / "h" / "replay.mp4").exists()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["--algo", "td3", "--env", TASK, "-f", "{logs}", "--exp-id", "9"], "no run folder"),
        (["--algo", "td3", "--env", TASK, "-f", "{logs}", "--load-checkpoint", "150"], "no checkpoint at 150 steps"),
        (["--algo", "sac", "--env", TASK, "-f", "{logs}"], "runs of sac on reach_site_features there: none"),
        (["--algo", "td4", "--env", TASK, "-f", "{logs}"], "Did you mean: 'td3'"),
        (["--algo", "td3", "--env", "reach_sit", "-f", "{logs}"], "unknown task 'reach_sit'"),
        (["--model", "{tmp}/missing.zip"], "missing.zip' does not exist"),
        (["--model", "{tmp}/corrupt.zip"], "corrupt.zip' is not a zip"),
        (["--model", "{tmp}/truncated/model.zip"], "cannot load model"),
        # A hub folder's train_eval_metrics.zip: a zip, not a model.
        (["--model", "{tmp}/metrics/train_eval_metrics.zip"], "is a zip but not a Stable-Baselines3 model"),
        (["--model", "{run}/best_model.zip", "--env-kwargs", "frame_stack:2"], "was trained on observation space"),
        (["--model", "{run}/best_model.zip", "--algo", "sac"], "which 'td3' trained"),
        (["--model", "{run}/best_model.zip", "--repo-id", "a/b"], "give exactly one of"),
        (["--model", "{run}/best_model.zip", "--load-best"], "need -f"),
        (["--repo-id", "not a repo"], "must look like ORG/NAME"),
        (["--algo", "random", "--env", TASK, "-f", "{logs}"], "takes --env TASK and none of"),
        (["--algo", "zero", "--env", TASK, "-n", "0"], "-n/--n-episodes must be an integer >= 1, got 0"),
        (["--model", "{run}/best_model.zip", "--video", "{tmp}/v.avi"], "must be one of ['.mp4', '.gif'], got '.avi'"),
        (["--model", "{run}/best_model.zip", "--device", "cuda:99"], "--device cuda:99: "),
    ],
)
def test_bad_input_is_one_line_naming_the_problem(
    argv: list[str], message: str, logs: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "corrupt.zip").write_bytes(b"this is not a zip file")
    (tmp_path / "truncated").mkdir()
    with zipfile.ZipFile(tmp_path / "truncated" / "model.zip", "w") as broken:
        broken.writestr("data", "{not json")
    shutil.copy(run_dir(logs) / TASK / "run.yml", tmp_path / "truncated" / "run.yml")
    (tmp_path / "metrics").mkdir()
    with zipfile.ZipFile(tmp_path / "metrics" / "train_eval_metrics.zip", "w") as metrics:
        metrics.write(run_dir(logs) / "evaluations.npz", "evaluations.npz")
    filled = [a.format(logs=logs, tmp=tmp_path, run=run_dir(logs)) for a in argv]
    assert evaluate.main(filled) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1
    assert message in err


def test_json_dash_prints_json_on_stdout_and_the_summary_on_stderr(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    assert evaluate.main(["--algo", "zero", "--env", TASK, "-n", "2", "--seed", "3", "--json", "-"]) == 0
    captured = capsys.readouterr()
    data = json.loads(captured.out)
    assert data["n_episodes"] == 2
    assert "mean " in captured.err
    assert not (tmp_path / "-").exists()


def test_rl_zoo_config_beside_a_bare_model_gives_its_env_settings(logs: Path, tmp_path: Path) -> None:
    folder = tmp_path / "zoo" / f"{TASK}_1"
    (folder / TASK).mkdir(parents=True)
    shutil.copy(run_dir(logs) / f"{TASK}.zip", folder / f"{TASK}.zip")
    # rl-zoo's config.yml: an OrderedDict written with Python tags.
    (folder / TASK / "config.yml").write_text(
        "!!python/object/apply:collections.OrderedDict\n- - - env_kwargs\n    - action_repeat: 2\n"
        "  - - n_timesteps\n    - 1000\n"
    )
    out = tmp_path / "r.json"
    argv = ["--model", str(folder / f"{TASK}.zip"), "--algo", "td3", "--env", TASK, "-n", "1", "--json", str(out)]
    assert evaluate.main(argv) == 0
    data = json.loads(out.read_text())
    assert data["env_settings_from"] == "config.yml" and data["env_kwargs"] == {"action_repeat": 2}
    assert data["lengths"] == [125]


def test_a_collected_finished_run_without_models_says_so(tmp_path: Path) -> None:
    from harness.agents.loading import from_run_folder

    runs = Path(__file__).resolve().parents[3] / "results" / "ppo_duplo_500k" / "runs" / "cpu_ppo_duplo_500k"
    with pytest.raises(ConfigError, match=r"the run finished, but its models were not kept here"):
        from_run_folder("ppo", "reach_duplo_features", runs, 5)
    # A run still training says that instead.
    folder = tmp_path / "ppo" / "reach_duplo_features_1"
    (folder / "reach_duplo_features").mkdir(parents=True)
    (folder / "reach_duplo_features" / "run.yml").write_text("status: running\n")
    with pytest.raises(ConfigError, match=r"the run is running: it writes reach_duplo_features.zip when it finishes"):
        from_run_folder("ppo", "reach_duplo_features", tmp_path, 1)


def test_a_hub_record_naming_another_algorithm_than_its_zip_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    # Issue 42.3: an edited run.yml (td3 -> sac) made SB3 fail deep inside SAC with a traceback.
    hub = Path(__file__).resolve().parents[3] / "results" / "cpu_features" / "hub" / "td3-reach_site_features"
    folder = tmp_path / "hub"
    shutil.copytree(hub, folder)
    record = folder / "run.yml"
    record.write_text(record.read_text().replace("algo: td3", "algo: sac", 1))
    assert evaluate.main(["--model", str(folder / "td3-reach_site_features.zip"), "-n", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    expected = "holds a stable_baselines3.td3.policies policy, but the record beside it says sac"
    assert len(err) == 1 and expected in err[0]
    # A bare zip: it is --algo that says so, and the fix is another --algo.
    bare = tmp_path / "bare.zip"
    shutil.copy(folder / "td3-reach_site_features.zip", bare)
    argv = ["--model", str(bare), "--algo", "sac", "--env", "reach_site_features", "--env-kwargs", "action_repeat:2"]
    assert evaluate.main([*argv, "frame_stack:1", "-n", "1"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "policy, but --algo says sac" in err[0] and "pass the --algo that trained it" in err[0]


def test_render_settings_on_a_state_task_change_only_the_video(capsys: pytest.CaptureFixture[str]) -> None:
    # Issue 41.8: "overridden by --env-kwargs" for render_quality on a _features task suggested
    # other episodes; they are the same, and the recorded ones still match.
    hub = Path(__file__).resolve().parents[3] / "results" / "cpu_features" / "hub" / "td3-reach_site_features"
    argv = ["--model", str(hub / "td3-reach_site_features.zip"), "-n", "1", "--env-kwargs", "render_quality:fast"]
    assert evaluate.main(argv) == 0
    out = capsys.readouterr().out
    assert "--env-kwargs render_quality: the video's rendering only; the episodes are the same" in out
    assert "other env settings" not in out and "results.json:" in out
