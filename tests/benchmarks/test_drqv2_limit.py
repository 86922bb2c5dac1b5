"""benchmarks/drqv2_profile.py --limit: the loop-vs-limit arithmetic on figures known by hand."""

from __future__ import annotations

from typing import Any

from tests.benchmarks.test_device_tools import benchmark


def _rows(tool: Any, **seconds: float) -> dict[str, float]:
    rows = {key: 0.0 for _, key in tool.ROWS}
    rows.update(seconds)
    return rows


def test_limit_is_the_floor_plus_the_cycles_agent_steps_at_seed_phase_speed() -> None:
    tool = benchmark("drqv2_profile")
    # Seed phase: 100 agent steps in 10 s (0.1 s each: 0.08 rendering, 0.02 physics).
    seed = {"algo": "drqv2", "phase": "seed phase", "agent_steps": 100, "wall_s": 10.0, "updates": 0}
    seed["rows"] = _rows(tool, render=8.0, physics=2.0)
    # Training: 40 agent steps = 20 cycles of 2 in 40 s (2 s per cycle): per cycle 1.7 s update,
    # 0.2 s rendering, 0.1 s physics.
    train = {"algo": "drqv2", "phase": "training", "agent_steps": 40, "wall_s": 40.0, "updates": 20}
    train["rows"] = _rows(tool, update=34.0, render=4.0, physics=2.0)
    limit = {"floor_s": 1.0, "seed_step_s": 0.1, "train_freq": 2.0, "gradient_steps": 1.0, "action_repeat": 2.0}
    train["limit"] = limit
    lines = tool.limit_report(train, seed)
    text = "\n".join(lines)
    # limit: 1.0 + 2 x 0.1 = 1.2 s per 4 frames = 3.33 frames/s; training 2 s = 2.00 frames/s
    assert "1200.0 ms = 3.33 frames/s" in text
    assert "2000.0 ms = 2.00 frames/s" in text
    assert "training / limit                                  0.60x" in text
    # update: 1700 ms spent against the 1000 ms floor; rendering 200 ms against 2 x 80 ms
    update = next(line for line in lines if line.strip().startswith("update math"))
    assert update.split()[-3:] == ["1700.0", "1000.0", "+700.0"]
    render = next(line for line in lines if line.strip().startswith("rendering"))
    assert render.split()[-3:] == ["200.0", "160.0", "+40.0"]
    # the report places the limit section after the training table of the same entry
    report = tool.report([seed, train], ["# header"])
    assert report.index("## drqv2, training") < report.index("against this machine's limit")
