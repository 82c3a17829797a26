"""``python -m engine.bench startup``: how long the demo takes from launch to its first frame,
next to Ursina's first frame of a 128 x 128 terrain and 100 trees, timed in the same run.

Each side is a fresh process, timed wall to wall (``time.perf_counter`` around
``subprocess.run``): one warm-up run (it fills the asset cache and writes the bytecode), then
the median of ``runs``. Ursina is never a project
dependency: it is installed into a throwaway venv (``python3 -m venv`` + ``pip install
ursina``), a temporary one unless ``--ursina-venv DIR`` names one to keep and reuse.
"""

from __future__ import annotations

import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

TERRAIN_SIDE = 128  # vertices along a side
TREES = 100
INSTALL_TIMEOUT_S = 600
RUN_TIMEOUT_S = 300

URSINA_SCENE = (
    f"{TERRAIN_SIDE} x {TERRAIN_SIDE} Terrain(height_values=...) mesh, {TREES} trees "
    "(cube trunk + sphere crown entities), DirectionalLight + AmbientLight, camera, "
    "1280x720 offscreen buffer (Panda3D p3headlessgl, EGL), one app.step(), screenshot"
)

# Run inside the Ursina venv: build the scene, render one frame offscreen, save it, exit.
URSINA_SCRIPT = f'''\
import math, os, random, sys

from panda3d.core import loadPrcFileData

loadPrcFileData("", """
window-type offscreen
load-display p3headlessgl
audio-library-name null
sync-video false
""")

from ursina import AmbientLight, DirectionalLight, Entity, Terrain, Ursina, Vec3, camera, color

N, TREES, SIZE, HEIGHT = {TERRAIN_SIDE}, {TREES}, 128.0, 8.0
app = Ursina(window_type="offscreen", size=(1280, 720), development_mode=False)


def height(u, v):  # 0..255 like a heightmap's pixels, u and v in 0..1
    return 127.5 + 127.5 * math.sin(u * 7.0) * math.cos(v * 5.0)


values = [[height(x / (N - 1), z / (N - 1)) for z in range(N)] for x in range(N)]
Entity(model=Terrain(height_values=values), scale=(SIZE, HEIGHT, SIZE), color=color.green)
rng = random.Random(0)
for _ in range(TREES):
    u, v = rng.uniform(0.05, 0.95), rng.uniform(0.05, 0.95)
    x, z = (u - 0.5) * SIZE, (v - 0.5) * SIZE
    y = height(u, v) / 255 * HEIGHT
    Entity(model="cube", color=color.brown, position=(x, y + 1, z), scale=(0.4, 2, 0.4))
    Entity(model="sphere", color=color.lime, position=(x, y + 3, z), scale=2)
DirectionalLight().look_at(Vec3(1, -1, -1))
AmbientLight(color=color.rgba(0.3, 0.3, 0.3, 1))
camera.position = (0, 60, -110)
camera.look_at(Vec3(0, 0, 0))
app.step()  # one frame
ok = app.win.saveScreenshot(sys.argv[1])
sys.stdout.flush()
os._exit(0 if ok else 3)
'''


def time_command(
    cmd: list[str], runs: int, *, cwd: Path, env: dict[str, str], what: str, check: Path
) -> list[float]:
    """Seconds for each of ``runs`` runs of ``cmd``, after one untimed warm-up; each must exit
    0 and leave ``check`` (its screenshot) behind, or this raises ValueError."""
    times = []
    for i in range(runs + 1):
        check.unlink(missing_ok=True)
        start = time.perf_counter()
        done = subprocess.run(
            cmd, cwd=cwd, env=env, capture_output=True, text=True, timeout=RUN_TIMEOUT_S
        )
        elapsed = time.perf_counter() - start
        if done.returncode != 0 or not check.is_file():
            lines = (done.stderr or done.stdout).strip().splitlines()
            last = lines[-1] if lines else "no output"
            raise ValueError(f"{what} failed (exit {done.returncode}, no frame): {last}")
        if i:  # the first run only warms the caches
            times.append(elapsed)
    return times


def ours_command(tmp: Path) -> list[str]:
    return [
        sys.executable, "-m", "game", "--headless", "--frames", "1",
        "--screenshot", str(tmp / "ours.png"), "--stats", str(tmp / "ours.json"),
    ]  # fmt: skip


def ours_env(tmp: Path) -> dict[str, str]:
    """The demo's environment: the project on the path, and its bytecode compiled by the
    warm-up into ``tmp`` (PYTHONPYCACHEPREFIX), as an install compiles it (the Ursina side
    runs from pip's compiled packages). Where a shell sets PYTHONDONTWRITEBYTECODE, every
    timed run would otherwise compile the sources again (~0.2 s); nothing is written into
    the checkout either way."""
    env = {
        **os.environ,
        "PYTHONPATH": os.pathsep.join(filter(None, [str(ROOT), os.environ.get("PYTHONPATH")])),
        "PYTHONPYCACHEPREFIX": str(tmp / "pycache"),
    }
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def run_ours(runs: int, tmp: Path) -> dict:
    env = ours_env(tmp)
    cmd = ours_command(tmp)
    times = time_command(
        cmd, runs, cwd=ROOT, env=env, what="python -m game", check=tmp / "ours.png"
    )
    return _side(cmd, times)


def _side(cmd: list[str], times: list[float]) -> dict:
    return {"command": " ".join(cmd), "runs_s": times, "median_s": statistics.median(times)}


def ursina_python(venv: Path) -> Path:
    """The venv's python with Ursina importable: reused when it already is, else the venv is
    made and Ursina installed. A failure is one ValueError line."""
    python = venv / "bin" / "python"
    if python.is_file() and _run([str(python), "-c", "import ursina"], timeout=120)[0]:
        return python
    if shutil.which("python3") is None:
        raise ValueError("cannot make the Ursina venv: python3 not found")
    ok, last = _run(["python3", "-m", "venv", str(venv)], timeout=INSTALL_TIMEOUT_S)
    if not ok:
        raise ValueError(f"cannot make the Ursina venv at {venv}: {last}")
    pip = [str(python), "-m", "pip", "install", "--quiet", "ursina"]
    ok, last = _run(pip, timeout=INSTALL_TIMEOUT_S)
    if not ok:
        raise ValueError(f"cannot install ursina into {venv}: {last}")
    return python


def _run(cmd: list[str], timeout: float) -> tuple[bool, str]:
    try:
        done = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return False, str(exc)
    lines = [line for line in (done.stderr + done.stdout).splitlines() if line.strip()]
    errors = [line for line in lines if "error" in line.lower()]
    return done.returncode == 0, (errors or lines or ["no output"])[-1].strip()


def run_ursina(runs: int, tmp: Path, venv: Path) -> dict:
    python = ursina_python(venv)
    script = tmp / "ursina_first_frame.py"
    script.write_text(URSINA_SCRIPT)
    shot = tmp / "ursina.png"
    cmd = [str(python), str(script), str(shot)]
    env = {**os.environ, "EGL_PLATFORM": os.environ.get("EGL_PLATFORM", "surfaceless")}
    env.pop("PYTHONPATH", None)
    times = time_command(cmd, runs, cwd=tmp, env=env, what="the Ursina scene", check=shot)
    return {**_side(cmd, times), "scene": URSINA_SCENE}


def run_startup(runs: int, ursina_venv: Path | None, with_ursina: bool = True) -> dict:
    """Both sides' wall times and medians, and ours / Ursina's (None without Ursina)."""
    with tempfile.TemporaryDirectory(prefix="natura-startup-") as name:
        tmp = Path(name)
        ours = run_ours(runs, tmp)
        ursina = None
        if with_ursina:
            venv = ursina_venv if ursina_venv is not None else tmp / "ursina-venv"
            ursina = run_ursina(runs, tmp, venv)
    ratio = ours["median_s"] / ursina["median_s"] if ursina else None
    return {"runs": runs, "ours": ours, "ursina": ursina, "ratio": ratio}


def startup_rows(result: dict) -> list[tuple[str, str]]:
    rows = [("ours (python -m game --headless --frames 1)", f"{result['ours']['median_s']:.3f}")]
    if result["ursina"]:
        rows.append((f"ursina ({TERRAIN_SIDE}x{TERRAIN_SIDE} terrain, {TREES} trees)",
                     f"{result['ursina']['median_s']:.3f}"))  # fmt: skip
        rows.append(("ratio (ours / ursina)", f"{result['ratio']:.2f}"))
    return rows
