"""Bodies to particles: lattice fill of a shape, minus the shapes it subtracts."""

import numpy as np

from fvsph_cli.geometry.shapes import CONTAINS, LATTICE


def fill_body(body: dict, dim: int) -> tuple[np.ndarray, float]:
    """Positions (N, 3) of a body's particles and the lattice spacing (m)."""
    shape = body["shape"]
    spacing = float(body["spacing"])
    pts = LATTICE[shape["kind"]](shape, spacing)
    if shape["kind"] == "segment":
        # the lattice fits the segment exactly: recover the spacing actually used
        spacing = (shape["x1"] - shape["x0"]) / pts.shape[0]
    keep = np.ones(pts.shape[0], dtype=bool)
    for hole in body.get("subtract", []):
        keep &= ~CONTAINS[hole["kind"]](hole, pts)
    return pts[keep], spacing
