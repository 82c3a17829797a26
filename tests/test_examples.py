"""The README's script runs as written and renders a scene."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from tests.conftest import require_gl

ROOT = Path(__file__).resolve().parents[1]


@pytest.mark.gl
def test_hello_script_renders(tmp_path):
    require_gl()
    script = ROOT / "examples" / "hello.py"
    assert script.read_text().strip() in (ROOT / "README.md").read_text(), "README shows hello.py"
    result = subprocess.run(
        [sys.executable, str(script), "--headless"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    pixels = np.asarray(Image.open(tmp_path / "hello.png").convert("RGB"), dtype=float)
    assert pixels.reshape(-1, 3).std(axis=0).mean() > 10
