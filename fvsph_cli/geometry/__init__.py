"""Bodies to particles: lattice fill of a shape, minus the shapes it subtracts.

A body's particles are the points of a lattice (``body["lattice"]``, see `lattice.py`) at
``body["spacing"]`` that lie inside its shape and outside every `subtract` shape, and, for
each axis named in the case's ``domain.symmetry``, on the side x_axis >= 0 (the part of the
body a mirror model keeps). The 1D segment is filled exactly instead: round(length / spacing)
cell-centred points. Every particle gets the same share of the body's net geometric volume
(`net_volume`), so the masses sum to rho times that volume.
"""

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from fvsph_cli.geometry import lattice
from fvsph_cli.geometry.net import AXES, net_volume
from fvsph_cli.geometry.shapes import SHAPES, bounds, contains, measure, segment_lattice, volume

__all__ = [
    "SHAPES",
    "Filled",
    "bounds",
    "contains",
    "fill_body",
    "lattice",
    "measure",
    "net_volume",
    "volume",
]


@dataclass(frozen=True)
class Filled:
    points: np.ndarray  # (N, 3) m, zero beyond the dimension
    spacing: float  # m, the lattice spacing used
    particle_volume: float  # m^dim, net geometric volume / N: masses sum to rho * volume


def _keep(body: dict, pts: np.ndarray, axes: list[int]) -> np.ndarray:
    keep = contains(body["shape"], pts)
    for hole in body.get("subtract", []):
        keep &= ~contains(hole, pts)
    for a in axes:
        keep &= pts[:, a] >= 0.0
    return pts[keep]


def fill_body(body: dict, dim: int, symmetry: Sequence[str] = ()) -> Filled:
    """The particles of one resolved body; `symmetry` is the case's ``domain.symmetry``."""
    shape = body["shape"]
    spacing = float(body["spacing"])
    axes = [AXES[s] for s in symmetry]
    if shape["kind"] == "segment":
        pts = segment_lattice(shape, spacing)
        # the lattice fits the segment exactly: recover the spacing actually used
        spacing = (shape["x1"] - shape["x0"]) / pts.shape[0]
        pts = _keep(body, pts, axes)
    else:
        lo, hi = bounds(shape, dim)
        kind = body.get("lattice", "cubic")
        chunks = [_keep(body, c, axes) for c in lattice.points(kind, lo, hi, spacing)]
        pts = np.concatenate(chunks) if chunks else np.zeros((0, 3))
    n = pts.shape[0]
    particle_volume = net_volume(body, dim, symmetry) / n if n else 0.0
    return Filled(pts, spacing, particle_volume)
