"""Lattices that fill a bounding box with particles (2D and 3D; the 1D segment fits exactly).

Both lattices have one point per spacing^dim of volume, so that `spacing` means the same
resolution whichever lattice is chosen, and both are fixed in space (independent of the box),
so that a body cut by the origin planes gets exactly the points of the whole body there.

- ``cubic``: points at ((i + 1/2) s, (j + 1/2) s, (k + 1/2) s): cell-centred about the origin,
  so a body that is mirror-symmetric about a coordinate plane through the origin gets
  mirror-symmetric particles, none on the plane, and mirror ghosts continue the lattice.
- ``hcp``: hexagonal close packed (2D: hexagonal), nearest-neighbour distance
  d = 2^(1/6) s in 3D, (4/3)^(1/4) s in 2D. Rows run along x, layers (ABAB) stack along z.
  Offsets keep every point at least d/4 off the origin planes. A hexagonal lattice has no
  mirror plane free of points, so this one is not mirror-symmetric: mirror ghosts meet the
  particles with a seam (point-image distances d/2 .. 3d/2).
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import numpy as np

CHUNK = 1 << 20  # points generated at a time


def _range(lo: float, hi: float, offset: float, step: float) -> np.ndarray:
    """Indices k with lo - step <= offset + k step <= hi + step."""
    k0 = math.floor((lo - offset) / step) - 1
    k1 = math.ceil((hi - offset) / step) + 1
    return np.arange(k0, k1 + 1)


def _chunks(layers: list[np.ndarray]) -> Iterator[np.ndarray]:
    """Concatenate per-layer point arrays into chunks of about CHUNK points."""
    batch, size = [], 0
    for layer in layers:
        batch.append(layer)
        size += layer.shape[0]
        if size >= CHUNK:
            yield np.concatenate(batch)
            batch, size = [], 0
    if batch:
        yield np.concatenate(batch)


def cubic(lo: np.ndarray, hi: np.ndarray, spacing: float) -> Iterator[np.ndarray]:
    """Cell-centred cubic points (M, 3) covering the box [lo, hi] (2 or 3 components)."""
    dim = lo.size
    axes = [
        (
            np.arange(math.ceil(lo[i] / spacing - 0.5) - 1, math.floor(hi[i] / spacing - 0.5) + 2)
            + 0.5
        )
        * spacing
        for i in range(dim)
    ]
    axes += [np.zeros(1)] * (3 - dim)
    gx, gy = np.meshgrid(axes[0], axes[1], indexing="ij")
    plane = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=1)

    def layers() -> Iterator[np.ndarray]:
        for z in axes[2]:
            layer = plane.copy()
            layer[:, 2] = z
            yield layer

    yield from _chunks(layers())


def _hex_layer(lo, hi, d: float, x0: float, y0: float) -> np.ndarray:
    """A hexagonal layer (M, 2): rows along x spaced d sqrt(3)/2 in y, alternate rows offset
    d/2; row 0 at y = y0 with a point at x = x0."""
    ry = d * math.sqrt(3.0) / 2.0
    rows = []
    for j in _range(lo[1], hi[1], y0, ry):
        shift = x0 + 0.5 * d * (j % 2)
        x = shift + _range(lo[0], hi[0], shift, d) * d
        rows.append(np.stack([x, np.full(x.size, y0 + j * ry)], axis=1))
    return np.concatenate(rows)


def hcp(lo: np.ndarray, hi: np.ndarray, spacing: float) -> Iterator[np.ndarray]:
    """Hexagonal (2D) or hexagonal close-packed (3D) points (M, 3) covering the box [lo, hi]."""
    dim = lo.size
    if dim == 2:
        d = spacing * (4.0 / 3.0) ** 0.25
        layer = _hex_layer(lo, hi, d, 0.25 * d, 0.25 * math.sqrt(3.0) * d)
        yield np.concatenate([layer, np.zeros((layer.shape[0], 1))], axis=1)
        return
    d = spacing * 2.0 ** (1.0 / 6.0)
    ry, c = d * math.sqrt(3.0) / 2.0, d * math.sqrt(2.0 / 3.0)
    a_layer = _hex_layer(lo, hi, d, 0.25 * d, ry / 3.0)
    b_layer = _hex_layer(lo, hi, d, 0.75 * d, 2.0 * ry / 3.0)

    def layers() -> Iterator[np.ndarray]:
        for k in _range(lo[2], hi[2], 0.5 * c, c):
            layer = b_layer if k % 2 else a_layer
            yield np.concatenate([layer, np.full((layer.shape[0], 1), 0.5 * c + k * c)], axis=1)

    yield from _chunks(layers())


GENERATORS = {"cubic": cubic, "hcp": hcp}


def points(kind: str, lo: np.ndarray, hi: np.ndarray, spacing: float) -> Iterator[np.ndarray]:
    """Chunks (M, 3) of the lattice `kind` covering the box [lo, hi] (and a little more)."""
    return GENERATORS[kind](np.asarray(lo, float), np.asarray(hi, float), spacing)
