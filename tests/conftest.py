"""Shared fixtures: a headless GL context, golden-image comparison, and honest skipping.

A test whose tool (EGL, Xvfb, the shared test data) is missing skips and says why; with
CI=true the same situation fails instead, because CI installs everything.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

GOLDEN_DIR = Path(__file__).parent / "golden"
TESTDATA = Path(__file__).resolve().parents[1].parent / "shared" / "testdata"
ON_CI = os.environ.get("CI", "").lower() == "true"


def pytest_configure(config: pytest.Config) -> None:
    """Generated assets go to a cache of this run's own (shared with subprocesses), so tests
    neither read a user's stale entries nor fill their home folder."""
    import tempfile

    if "NATURA_CACHE_DIR" not in os.environ:
        os.environ["NATURA_CACHE_DIR"] = tempfile.mkdtemp(prefix="natura-test-cache-")
    # Hypothesis keeps its files (its constants cache, even with no example database) in a
    # folder of this run's, not .hypothesis/ in the checkout: tests leave no file behind.
    from hypothesis.configuration import set_hypothesis_home_dir

    set_hypothesis_home_dir(tempfile.mkdtemp(prefix="natura-test-hypothesis-"))
    # Every App (subprocesses too) draws at scale 1 unless a test sets QualitySettings: what
    # a frame holds must not hang on how fast this machine is today.
    os.environ["NATURA_RENDER_SCALE"] = "1"


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--regen-golden", action="store_true", help="rewrite golden PNGs from this run"
    )


def skip_or_fail(reason: str) -> None:
    """Skip locally when a tool is missing; fail on CI, where it must be present."""
    if ON_CI:
        pytest.fail(f"required on CI: {reason}")
    pytest.skip(reason)


def require_testdata() -> Path:
    if not TESTDATA.is_dir():
        pytest.skip(f"shared test data not found at {TESTDATA}")
    return TESTDATA


def require_gl() -> None:
    """Skip (or fail on CI) when no headless OpenGL 3.3 context can be created."""
    _session_context()


_CONTEXT: list = []


def _session_context():
    if not _CONTEXT:
        from engine.errors import ContextError
        from engine.render.context import create_headless_context

        try:
            _CONTEXT.append(create_headless_context())
        except ContextError as exc:
            _CONTEXT.append(exc)
    value = _CONTEXT[0]
    if isinstance(value, Exception):
        skip_or_fail(f"no headless OpenGL context: {value}")
    return value


@pytest.fixture(scope="session")
def gl_context():
    """One EGL context for the whole session; each test checks it leaves no GL error."""
    return _session_context()


@pytest.fixture
def ctx(gl_context):
    from engine.render.context import check_gl_error

    check_gl_error(gl_context, "before the test")
    yield gl_context
    check_gl_error(gl_context, "after the test")


@pytest.fixture
def golden(request: pytest.FixtureRequest, tmp_path: Path):
    """compare(name, pixels, tolerance): mean absolute difference per channel, 0-255 scale.

    Also fails when more than ``max_bad`` of pixels differ by over 48 (a moved object),
    so a small, sharp regression cannot hide inside a low mean. A missing golden fails:
    goldens are written only by ``make golden`` (pytest's ``--regen-golden``).
    """
    regen = request.config.getoption("--regen-golden")

    def compare(name: str, pixels: np.ndarray, tolerance: float = 2.0, max_bad: float = 0.01):
        path = GOLDEN_DIR / f"{name}.png"
        if regen:
            GOLDEN_DIR.mkdir(exist_ok=True)
            Image.fromarray(pixels).save(path)
            return
        if not path.exists():
            pytest.fail(f"golden image {path.name} is missing (make golden writes it)")
        expected = np.asarray(Image.open(path).convert("RGB"), dtype=np.int16)
        assert expected.shape == pixels.shape, f"{name}: size {pixels.shape} != {expected.shape}"
        diff = np.abs(expected - pixels.astype(np.int16))
        mean = float(diff.mean())
        bad = float((diff.max(axis=2) > 48).mean())
        if mean > tolerance or bad > max_bad:
            out = tmp_path / f"{name}.actual.png"
            Image.fromarray(pixels).save(out)
            pytest.fail(
                f"{name}: mean diff {mean:.2f} (max {tolerance}), {bad:.2%} pixels off; see {out}"
            )

    return compare


@pytest.fixture
def frames(ctx):
    """frames(world) -> a tests.gl_scene.Frames rendering ``world`` frame after frame."""
    from tests.gl_scene import Frames

    made = []

    def make(world):
        made.append(Frames(ctx, world))
        return made[-1]

    yield make
    for frame in made:
        frame.close()
