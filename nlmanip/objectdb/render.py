"""Render a labelled cloud to PNG (numpy + zlib only): three orthographic views side by side.

For reviewing segments without a display: front (x–z, seen from −y), side (y–z, seen from +x)
and top (x–y) views, points splatted with a depth test, coloured by label (the paper's Fig. 7:
A blue, E purple, F grey) or by segment, with segment ids written at their centroids.
"""

from __future__ import annotations

import struct
import zlib
from pathlib import Path

import numpy as np
from numpy.typing import NDArray

from nlmanip.atomic import write_atomic

LABEL_RGB = {0: (150, 150, 150), 1: (40, 90, 230), 2: (150, 50, 190)}  # F grey, A blue, E purple
_VIEWS = ((0, 2, 1, -1.0), (1, 2, 0, 1.0), (0, 1, 2, 1.0))  # (horizontal, vertical, depth, sign)
# 3×5 pixel digits for segment ids
_DIGITS = {
    "0": "111101101101111", "1": "010110010010111", "2": "111001111100111",
    "3": "111001111001111", "4": "101101111001001", "5": "111100111001111",
    "6": "111100111101111", "7": "111001001001001", "8": "111101111101111",
    "9": "111101111001111",
}  # fmt: skip


def _png(image: NDArray[np.uint8]) -> bytes:
    h, w, _ = image.shape
    raw = b"".join(b"\x00" + image[row].tobytes() for row in range(h))

    def chunk(kind: bytes, data: bytes) -> bytes:
        body = kind + data
        return struct.pack(">I", len(data)) + body + struct.pack(">I", zlib.crc32(body))

    header = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", header)
        + chunk(b"IDAT", zlib.compress(raw, 6))
        + chunk(b"IEND", b"")
    )


def _segment_colours(n: int) -> NDArray[np.uint8]:
    rng = np.random.default_rng(3)
    return rng.integers(40, 230, size=(n, 3)).astype(np.uint8)


def render_cloud(
    points: NDArray[np.float64],
    labels: NDArray[np.uint8],
    segments: NDArray[np.int64] | None = None,
    size: int = 360,
) -> NDArray[np.uint8]:
    """An image (H, 3·W, 3): by label on top, by segment (if given) below."""
    rows = [_views(points, np.array([LABEL_RGB[int(v)] for v in labels], np.uint8), size)]
    if segments is not None:
        colours = _segment_colours(int(segments.max()) + 1)[segments]
        panel = _views(points, colours, size)
        for sid in np.unique(segments):
            _label_ids(panel, points, segments, int(sid), size)
        rows.append(panel)
    return np.concatenate(rows, axis=0)


def _project(
    points: NDArray[np.float64], view: tuple[int, int, int, float], size: int
) -> tuple[NDArray[np.int64], NDArray[np.int64], NDArray[np.float64]]:
    h_axis, v_axis, d_axis, sign = view
    lo, hi = points.min(axis=0), points.max(axis=0)
    scale = 0.9 * size / max(float((hi - lo).max()), 1e-6)
    centre = (lo + hi) / 2
    px = ((points[:, h_axis] - centre[h_axis]) * scale + size / 2).astype(int)
    py = (size / 2 - (points[:, v_axis] - centre[v_axis]) * scale).astype(int)
    depth = sign * points[:, d_axis]
    return px, py, depth


def _views(points: NDArray[np.float64], colours: NDArray[np.uint8], size: int) -> NDArray[np.uint8]:
    panels = []
    for view in _VIEWS:
        image = np.full((size, size, 3), 255, np.uint8)
        zbuf = np.full((size, size), np.inf)
        px, py, depth = _project(points, view, size)
        order = np.argsort(-depth)  # far first, near overwrites
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                x, y = np.clip(px[order] + dx, 0, size - 1), np.clip(py[order] + dy, 0, size - 1)
                nearer = -depth[order] <= zbuf[y, x]
                zbuf[y[nearer], x[nearer]] = -depth[order][nearer]
                image[y[nearer], x[nearer]] = colours[order][nearer]
        panels.append(image)
    return np.concatenate(panels, axis=1)


def _label_ids(panel: NDArray[np.uint8], points, segments, sid: int, size: int) -> None:  # type: ignore[no-untyped-def]
    centroid = points[segments == sid].mean(axis=0, keepdims=True)
    for k, view in enumerate(_VIEWS):
        px, py, _ = _project(np.concatenate([points, centroid]), view, size)
        x0, y0 = int(px[-1]) + k * size, int(py[-1])
        for i, ch in enumerate(str(sid)):
            glyph = np.array([int(b) for b in _DIGITS[ch]]).reshape(5, 3)
            for gy, gx in zip(*np.nonzero(glyph), strict=True):
                for s in range(2):
                    for t in range(2):
                        yy, xx = y0 + 2 * gy + s, x0 + 8 * i + 2 * gx + t
                        if 0 <= yy < panel.shape[0] and 0 <= xx < panel.shape[1]:
                            panel[yy, xx] = (0, 0, 0)


def write_png(path: Path, image: NDArray[np.uint8]) -> None:
    write_atomic(path, _png(image))
