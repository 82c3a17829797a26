"""``python -m engine.bench compare A.png B.png``: how alike two frames are, as SSIM of their
luminance (Wang et al. 2004: 11-tap Gaussian window, sigma 1.5, K1 0.01, K2 0.03), so a
frame drawn at a lower render scale can be held against the same frame at scale 1."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from PIL import Image

WINDOW_TAPS = 11
WINDOW_SIGMA = 1.5
_C1, _C2 = (0.01 * 255) ** 2, (0.03 * 255) ** 2


def luminance(pixels: np.ndarray) -> np.ndarray:
    """Rec. 601 luma of an (H, W, 3) image, as float64 in 0..255."""
    rgb = np.asarray(pixels, dtype=np.float64)[..., :3]
    return rgb @ np.array([0.299, 0.587, 0.114])


def _blur(image: np.ndarray) -> np.ndarray:
    """The Gaussian window's weighted mean around each pixel that it fits inside."""
    x = np.arange(WINDOW_TAPS) - WINDOW_TAPS // 2
    kernel = np.exp(-(x**2) / (2 * WINDOW_SIGMA**2))
    kernel /= kernel.sum()
    rows = sum(w * image[:, i : image.shape[1] - WINDOW_TAPS + 1 + i] for i, w in enumerate(kernel))
    return sum(w * rows[i : rows.shape[0] - WINDOW_TAPS + 1 + i] for i, w in enumerate(kernel))


def ssim(a: np.ndarray, b: np.ndarray) -> float:
    """Mean SSIM of two same-sized images' luminance (1.0: identical)."""
    if a.shape != b.shape:
        raise ValueError(f"the frames differ in size: {a.shape} and {b.shape}")
    x, y = luminance(a), luminance(b)
    if min(x.shape) < WINDOW_TAPS:
        raise ValueError(f"frames under {WINDOW_TAPS} pixels a side have no SSIM window")
    mx, my = _blur(x), _blur(y)
    vx, vy, cov = _blur(x * x) - mx * mx, _blur(y * y) - my * my, _blur(x * y) - mx * my
    num = (2 * mx * my + _C1) * (2 * cov + _C2)
    den = (mx * mx + my * my + _C1) * (vx + vy + _C2)
    return float(np.mean(num / den))


def compare_files(first: Path, second: Path) -> dict:
    """SSIM of two PNG files, and the share of their pixels that differ at all."""
    a = np.asarray(Image.open(first).convert("RGB"))
    b = np.asarray(Image.open(second).convert("RGB"))
    value = ssim(a, b)
    changed = float(np.mean(np.any(a != b, axis=-1)))
    return {"first": str(first), "second": str(second), "ssim": value, "changed": changed}


def compare_rows(result: dict) -> list[tuple[str, str]]:
    return [
        ("SSIM (luminance)", f"{result['ssim']:.4f}"),
        ("pixels changed", f"{100 * result['changed']:.1f}%"),
    ]
