"""The multi-seed learning results: IQM with stratified-bootstrap intervals over runs (rliable)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import trim_mean

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "scripts"))
from multiseed import iqm_interval  # noqa: E402


def _command(tmp_path: Path) -> list[str]:
    """The script on the ground-effect task with a tiny config (a few seconds a run)."""
    config = tmp_path / "tiny.yml"
    config.write_text(
        "WiSE-GroundEffect-v0:\n  n_envs: 16\n  n_timesteps: 2048\n  policy: MlpPolicy\n"
        "  normalize: true\n  n_steps: 64\n  batch_size: 256\n  n_epochs: 1\n  eval_every: 2048\n"
    )
    return [
        sys.executable,
        str(ROOT / "scripts/multiseed.py"),
        "--task",
        "WiSE-GroundEffect-v0",
        "--config",
        str(config),
    ]


def test_iqm_is_the_interquartile_mean_with_an_interval_around_it() -> None:
    values = np.array([0.1, 0.9, 0.3, 0.5, 0.4, 0.2, 0.8, 0.6])
    point, lo, hi = iqm_interval(values)
    # Independent reference: scipy's 25 %-trimmed mean is the IQM.
    assert point == pytest.approx(trim_mean(values, 0.25), rel=1e-12)
    assert lo <= point <= hi and lo >= values.min() and hi <= values.max() and hi - lo > 0.05
    # A spread-free sample has a degenerate interval.
    assert iqm_interval(np.full(5, 0.7))[1:] == pytest.approx((0.7, 0.7))


def test_the_script_trains_scores_and_reports_each_seed(tmp_path: Path) -> None:
    out = tmp_path / "results.json"
    cmd = _command(tmp_path) + ["--seeds", "0", "1", "--runs", str(tmp_path / "runs")]
    cmd += ["--episodes", "8", "--json", str(out), "--markdown", str(tmp_path / "table.md")]
    result = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-3000:]
    data = json.loads(out.read_text())
    assert [r["controller"] for r in data["runs"]] == ["seed 0", "seed 1"]
    assert set(data["baselines"]) == {"pid", "lqr"}
    table = (tmp_path / "table.md").read_text()
    assert "PPO, 2 seeds (IQM [95 % CI])" in table and "| lqr |" in table
    # Each run's wall time, read from its training.json, is reported.
    assert len(data["wall_time_s"]) == 2 and all(w > 0 for w in data["wall_time_s"])
    assert "Training wall time per run" in table
    # The two seeds are different runs (different policies): not a copy of one run.
    assert data["runs"][0] != data["runs"][1]


def test_a_population_keeps_the_best_run_of_each_trial_on_validation(tmp_path: Path) -> None:
    out = tmp_path / "results.json"
    cmd = _command(tmp_path) + ["--seeds", "3", "--population", "2", "--runs", str(tmp_path / "runs")]
    cmd += ["--episodes", "8", "--validation-episodes", "8", "--json", str(out)]
    cmd += ["--markdown", str(tmp_path / "table.md")]
    result = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True)
    assert result.returncode == 0, result.stderr[-3000:]
    data = json.loads(out.read_text())
    (trial,) = data["trials"]
    assert trial["seeds"] == [3, 4]  # trial s of n trials: seeds s, s + n
    assert sorted(p.name for p in (tmp_path / "runs/WiSE-GroundEffect-v0").iterdir()) == ["seed3", "seed4"]
    # Every run is scored on the suite; the kept one is the better on validation (success, then
    # return), and the trial's result is its suite score.
    assert [r["controller"] for r in data["every_run"]] == ["seed 3", "seed 4"]
    scores = list(zip(trial["validation_success"], trial["validation_return"], strict=True))
    best = scores.index(max(scores))
    assert trial["chosen"] == trial["seeds"][best]
    (kept,) = data["runs"]
    assert kept["controller"] == f"trial 0 (seed {trial['chosen']})"
    assert kept["success_rate"] == data["every_run"][best]["success_rate"] == trial["suite_success"][best]
    assert kept["mean_return"] == data["every_run"][best]["mean_return"]
    table = (tmp_path / "table.md").read_text()
    assert "PPO, 2 seeds (IQM" in table and "PPO, 1 trials, best of 2 on validation (IQM" in table
    assert "| 0 | 3, 4 |" in table
    bad = subprocess.run([*cmd[:-2], "--population", "0"], cwd=ROOT, capture_output=True, text=True)
    assert bad.returncode == 2 and "--population" in bad.stderr
