"""benchmarks/summarize_tuning.py on a study whose first trial is still running."""

from __future__ import annotations

from pathlib import Path

import optuna

from tests.benchmarks.test_device_tools import benchmark

SETUP = {"n_seeds": 2, "n_timesteps": 300000, "n_evaluations": 6, "eval_episodes": 10}


def test_a_study_without_a_completed_trial_is_summarized_and_copied(tmp_path: Path) -> None:
    summarize = benchmark("summarize_tuning")
    folder = tmp_path / "studies" / "vpg"
    folder.mkdir(parents=True)
    (folder / "meta.txt").write_text("commit: abc\n")
    study = optuna.create_study(
        study_name="vpg-reach_site_features", storage=f"sqlite:///{folder}/vpg-reach_site_features.db"
    )
    study.set_user_attr("setup", SETUP)
    trial = study.ask()
    trial.set_user_attr("evaluations", [{"step": 50_000, "mean": 1.5}])
    results = tmp_path / "results"
    text = summarize.summarize(tmp_path / "studies", results, "vpg", "bash benchmarks/tune_onpolicy.sh vpg")
    assert "- Trials: 1 (0 complete, 0 pruned, 1 running); no trial has finished yet." in text
    assert "- trial 0 (running): 50k: 1.5" in text
    assert text.endswith("No best trial to compare with the default entry: no trial has completed yet.\n")
    assert not (results / "vpg_reach_site_features_best.yml").exists()
    copied = summarize.copy_study(tmp_path / "studies", results, "vpg")
    assert len(optuna.load_study(study_name="vpg-reach_site_features", storage=f"sqlite:///{copied}").trials) == 1


def test_a_study_of_another_task_is_read_by_its_own_name(tmp_path: Path) -> None:
    summarize = benchmark("summarize_tuning")
    folder = tmp_path / "studies" / "ppo"
    folder.mkdir(parents=True)
    (folder / "meta.txt").write_text("commit: abc\n")
    name = "ppo-reach_duplo_features"
    optuna.create_study(study_name=name, storage=f"sqlite:///{folder}/{name}.db").set_user_attr("setup", SETUP)
    results = tmp_path / "results"
    text = summarize.summarize(tmp_path / "studies", results, "ppo", "recipe", task="reach_duplo_features")
    assert text.startswith("# Tuning PPO on reach_duplo_features: a 0-trial Optuna study")
    assert "reach_site pays" not in text  # the reach_site note belongs to reach_site studies only
    copied = summarize.copy_study(tmp_path / "studies", results, "ppo", task="reach_duplo_features")
    assert copied.name == f"{name}.db"
