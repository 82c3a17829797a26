"""``python -m game --record DIR --frames N``: numbered PNG frames, written headless."""

import itertools
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.gl
def test_record_writes_numbered_frames_that_move(tmp_path, gl_context):
    out = tmp_path / "frames"
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [sys.executable, "-m", "game", "--record", str(out), "--frames", "3", "--size", "96x64"]
    result = subprocess.run(cmd, capture_output=True, text=True, timeout=120, cwd=tmp_path, env=env)
    assert result.returncode == 0, result.stderr
    names = sorted(p.name for p in out.iterdir())
    assert names == ["frame-0001.png", "frame-0002.png", "frame-0003.png"]
    frames = [np.asarray(Image.open(out / name).convert("RGB"), np.int16) for name in names]
    assert all(f.shape == (64, 96, 3) for f in frames)
    assert len(np.unique(frames[0].reshape(-1, 3), axis=0)) > 10  # a scene, not a blank
    assert any(np.abs(a - b).max() > 0 for a, b in itertools.pairwise(frames))  # it runs on
    assert not (tmp_path / "out").exists()  # no default screenshot or stats beside them
    assert "frame-0001.png" in result.stdout


def test_the_readme_screenshots_are_rendered_headless(tmp_path, gl_context):
    from game.screenshots import HOURS, main

    assert main([str(tmp_path), "--size", "96x54", "--frames", "1"]) == 0
    shots = sorted(tmp_path.glob("demo-*.png"))
    assert [p.name for p in shots] == sorted(f"demo-{int(h):02d}.png" for h in HOURS)
    noon = np.asarray(Image.open(tmp_path / "demo-12.png").convert("L"), dtype=float)
    night = np.asarray(Image.open(tmp_path / "demo-00.png").convert("L"), dtype=float)
    assert night.mean() < noon.mean()
