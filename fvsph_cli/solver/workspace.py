"""Buffers reused from step to step, so that the time loop allocates nothing once warm."""

import numpy as np

GROWTH = 1.25  # a buffer that must grow gets this much headroom


class Workspace:
    """Named arrays that grow on demand and are otherwise reused as they are."""

    def __init__(self) -> None:
        self._buffers: dict[str, np.ndarray] = {}
        self.allocations = 0  # how many times a buffer was (re)allocated

    def get(self, name: str, rows: int, dtype=np.float64, width: int = 0) -> np.ndarray:
        """The first `rows` rows of buffer `name` (1D, or 2D with `width` columns)."""
        buf = self._buffers.get(name)
        if buf is None or buf.shape[0] < rows or buf.dtype != dtype or _width(buf) != width:
            cap = max(rows, int(GROWTH * rows) + 16 if buf is not None else rows)
            buf = np.empty((cap, width) if width else cap, dtype)
            self._buffers[name] = buf
            self.allocations += 1
        return buf[:rows]

    def grow(self, name: str, rows: int, keep: int, dtype=np.float64) -> np.ndarray:
        """Buffer `name` (1D) with room for `rows`, its first `keep` entries kept."""
        buf = self._buffers.get(name)
        if buf is not None and buf.shape[0] >= rows and buf.dtype == dtype and buf.ndim == 1:
            return buf[:rows]
        new = np.empty(max(rows, int(GROWTH * rows) + 16), dtype)
        if buf is not None and keep:
            new[:keep] = buf[:keep]
        self._buffers[name] = new
        self.allocations += 1
        return new[:rows]

    @property
    def nbytes(self) -> int:
        return sum(b.nbytes for b in self._buffers.values())


def _width(buf: np.ndarray) -> int:
    return buf.shape[1] if buf.ndim == 2 else 0
