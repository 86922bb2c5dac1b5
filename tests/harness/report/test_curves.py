"""The report's curves: the evaluation curve is the headline and ends at final.md's figure; units are named."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from harness.report.build import build_report
from harness.report.curves import common_action_repeat, eval_band, step_axis_label
from harness.report.runs import load_runs
from harness.report.stats import final_scores
from tests.harness.report.test_report import _set_record, make_run

TASK = "reach_site_features"
EVALS = {
    0: [(100, [1.0, 3.0]), (200, [4.0, 4.0]), (300, [9.0, 7.0]), (400, [50.0, 50.0])],
    1: [(100, [0.0, 0.0]), (200, [2.0, 2.0]), (300, [3.0, 5.0])],
}


def _runs(tmp_path: Path) -> Path:
    for seed, evals in EVALS.items():
        make_run(tmp_path / "logs", "sac", TASK, seed, [(1.0, 125)] * 4, evals=evals)
    return tmp_path / "logs"


@pytest.mark.parametrize("window", [1, 2])
def test_the_evaluation_curve_ends_at_final_mds_seed_mean(tmp_path: Path, window: int) -> None:
    runs = load_runs(_runs(tmp_path))[0]
    budget, scores = final_scores({TASK: {"sac": runs}}, window)[TASK]
    assert budget == 300  # seed 1 stops there; seed 0's 400 is past the matched budget
    x, mean, std, n = eval_band(runs, budget, window)
    assert n == 2 and x[-1] == 300 and mean[-1] == pytest.approx(np.mean(scores["sac"]))
    if window == 1:
        # seed 0: 2, 4, 8; seed 1: 0, 2, 4
        np.testing.assert_allclose(mean, [1.0, 3.0, 6.0])
        np.testing.assert_allclose(std, [1.0, 1.0, 2.0])
    else:
        # at 200: seed 0 (2 + 4) / 2 = 3, seed 1 (0 + 2) / 2 = 1; at 100 neither has two evaluations
        np.testing.assert_allclose(x, [200, 300])
        np.testing.assert_allclose(mean, [2.0, 4.5])
    # In control steps (action repeat 2 in these records), the same curve twice as long.
    np.testing.assert_allclose(eval_band(runs, budget, window, agent_steps=False)[0], x * 2)


def test_the_axes_count_agent_steps_unless_the_action_repeats_differ(tmp_path: Path) -> None:
    logs = _runs(tmp_path)
    runs = load_runs(logs)[0]
    assert common_action_repeat(runs) == 2 and step_axis_label(2) == "agent steps (x 2 = control steps)"
    _set_record(runs[0].folder, TASK, action_repeat=4)
    assert common_action_repeat(load_runs(logs)[0]) is None
    assert step_axis_label(None).startswith("control steps")


def test_the_report_draws_evaluation_and_training_curves(tmp_path: Path) -> None:
    path = build_report(_runs(tmp_path), tmp_path / "out", baseline_episodes=0)
    text = path.read_text()
    assert "](curves.png)" in text and "](training_curves.png)" in text
    assert text.index("evaluation curves") < text.index("training curves")
    for name in ("curves.png", "training_curves.png"):
        assert (tmp_path / "out" / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_the_report_names_runs_that_ended_before_they_learned(tmp_path: Path) -> None:
    import yaml

    from harness.report.build import short_run_notes

    logs = tmp_path / "logs"
    td3 = make_run(logs, "td3", TASK, 0, [(1.0, 125)] * 4, evals=[(500, [0.3])])  # 500 agent steps
    (td3 / TASK / "config.yml").write_text(yaml.safe_dump({"learning_starts": 5000, "train_freq": 1}))
    ppo = make_run(logs, "ppo", TASK, 0, [(1.0, 125)] * 4, evals=[(500, [0.3])])
    (ppo / TASK / "config.yml").write_text(yaml.safe_dump({"n_steps": 512, "n_envs": 4}))
    sac = make_run(logs, "sac", TASK, 0, [(1.0, 125)] * 4, evals=[(500, [0.3])])
    (sac / TASK / "config.yml").write_text(yaml.safe_dump({"learning_starts": 100}))
    notes = short_run_notes(load_runs(logs)[0])
    assert notes == [
        f"ppo/{TASK}_1: trained 500 agent steps, one rollout of 2048: one update only",
        f"td3/{TASK}_1: trained 500 agent steps, learning_starts 5000: no update ran",
    ]
    text = build_report(logs, tmp_path / "out", baseline_episodes=0).read_text()
    assert "learning_starts 5000: no update ran" in text
