"""Shapes that bodies are made of. 1D: segment. (2D/3D shapes arrive with the 3D work.)"""

import numpy as np


def segment_contains(shape: dict, x: np.ndarray) -> np.ndarray:
    """Points (N, 3) inside the segment x0 <= x < x1."""
    return (x[:, 0] >= shape["x0"]) & (x[:, 0] < shape["x1"])


def segment_lattice(shape: dict, spacing: float) -> np.ndarray:
    """Cell-centred points covering the segment at the given spacing, as (N, 3)."""
    length = shape["x1"] - shape["x0"]
    n = max(1, int(round(length / spacing)))
    dx = length / n
    pts = np.zeros((n, 3))
    pts[:, 0] = shape["x0"] + (np.arange(n) + 0.5) * dx
    return pts


CONTAINS = {"segment": segment_contains}
LATTICE = {"segment": segment_lattice}
