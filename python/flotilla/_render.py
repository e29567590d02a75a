"""Draws a tow scene (``Env.scene()``) as an RGB array with numpy alone: the tank's water, the
reference point, the load and the hulls as filled outlines (boxes and capsules as rectangles,
discs as squares' inscribed discs), the cables as polylines. World frame: x east to the right,
y north up."""

from __future__ import annotations

from typing import Any, Dict, Sequence

import numpy as np
import numpy.typing as npt

WATER = (28, 86, 140)
WALL = (230, 230, 230)
LOAD = (235, 150, 40)
HULL = (245, 245, 245)
CABLE = (20, 20, 20)
REFERENCE = (220, 40, 40)


def _fill_box(
    img: npt.NDArray[np.uint8],
    to_px: Any,
    pose: Sequence[float],
    size: Sequence[float],
    color: Sequence[int],
) -> None:
    """A filled rectangle of `size` (length, width) at `pose` (x, y, heading)."""
    x, y, h = pose
    half = np.array(size) / 2.0
    c, s = np.cos(h), np.sin(h)
    corners = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]]) * half
    world = np.stack(
        [x + c * corners[:, 0] - s * corners[:, 1], y + s * corners[:, 0] + c * corners[:, 1]], 1
    )
    px = to_px(world)
    lo = np.clip(np.floor(px.min(0)).astype(int), 0, [img.shape[1] - 1, img.shape[0] - 1])
    hi = np.clip(np.ceil(px.max(0)).astype(int), 0, [img.shape[1] - 1, img.shape[0] - 1])
    if (hi < lo).any():
        return
    cols, rows = np.meshgrid(np.arange(lo[0], hi[0] + 1), np.arange(lo[1], hi[1] + 1))
    pts = np.stack([cols + 0.5, rows + 0.5], -1)
    inside = np.ones(cols.shape, dtype=bool)
    # a convex polygon: inside every edge's half plane (the corners run counter-clockwise in the
    # world; the pixel frame flips y, so there the inside is on each edge's negative side)
    for k in range(4):
        a, b = px[k], px[(k + 1) % 4]
        cross = (b[0] - a[0]) * (pts[..., 1] - a[1]) - (b[1] - a[1]) * (pts[..., 0] - a[0])
        inside &= cross <= 0
    img[rows[inside], cols[inside]] = color


def _line(
    img: npt.NDArray[np.uint8], to_px: Any, points: Sequence[Sequence[float]], color: Sequence[int]
) -> None:
    """A polyline through `points` (world), one pixel wide."""
    px = to_px(np.asarray(points, dtype=float))
    for a, b in zip(px[:-1], px[1:]):
        n = int(np.ceil(np.abs(b - a).max())) + 1
        t = np.linspace(0.0, 1.0, n)[:, None]
        p = np.floor(a + (b - a) * t).astype(int)
        ok = (p[:, 0] >= 0) & (p[:, 0] < img.shape[1]) & (p[:, 1] >= 0) & (p[:, 1] < img.shape[0])
        img[p[ok, 1], p[ok, 0]] = color


def draw(scene: Dict[str, Any], width: int = 480) -> npt.NDArray[np.uint8]:
    """The scene as an (H, W, 3) uint8 image, W = `width`, H by the tank's aspect."""
    sx, sy = scene["tank"]
    height = max(int(round(width * sy / sx)), 1)
    scale = width / sx

    def to_px(p: Any) -> Any:
        p = np.atleast_2d(p)
        return np.stack([(p[:, 0] + sx / 2) * scale, (sy / 2 - p[:, 1]) * scale], 1)

    img = np.empty((height, width, 3), dtype=np.uint8)
    img[:] = WATER
    img[0, :] = img[-1, :] = img[:, 0] = img[:, -1] = WALL
    for line in scene["cables"]:
        if len(line) >= 2:
            _line(img, to_px, line, CABLE)
    _fill_box(img, to_px, scene["load"], scene["load_size"], LOAD)
    for pose, size in zip(scene["vehicles"], scene["vehicle_sizes"]):
        _fill_box(img, to_px, pose, size, HULL)
    rx, ry, _ = scene["reference"]
    r = 5.0 / scale  # a 10-pixel cross
    _line(img, to_px, [[rx - r, ry], [rx + r, ry]], REFERENCE)
    _line(img, to_px, [[rx, ry - r], [rx, ry + r]], REFERENCE)
    return img
