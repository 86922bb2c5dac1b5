"""benchmarks/summarize_tuning.py on a study whose first trial is still running."""

from __future__ import annotations

from pathlib import Path

import optuna

from tests.test_device_tools import benchmark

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
