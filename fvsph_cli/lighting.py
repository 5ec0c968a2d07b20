"""Lighting times by the shortest detonation path (Huygens' construction), from any detonators.

The burn front runs through each explosive at its own speed D and does not cross inert bodies or
voids: a particle's lighting time is the least time over all paths from a detonator that stay in
explosive, t = t_det + sum(length_k / D_k) (Fermat's principle for the detonation front, as the
programmed burns of LS-DYNA and OpenRadioss compute it on their meshes). The solve has two parts:

1. Line of sight. Every explosive particle that sees a detonator through its own material gets
   the straight-line time t_det + |x - foot| / D exactly, `foot` being the detonator's point
   nearest the particle (the point itself; the foot of the perpendicular on a plane; the nearest
   point of a line segment or of a ring). With one explosive and no obstacle this is every
   particle, and the times are those of the straight-line rule bit for bit.
2. Paths around. A Dijkstra sweep over the particle graph (edges up to EDGE_SPACINGS spacings)
   carries the rest. Each particle keeps the source its time was measured from; a neighbour
   takes that source if it sees it through the same material (the straight segment, as in
   "any-angle" Theta* path planning), otherwise the particle itself becomes a corner source.
   Crossing from one explosive into another the edge is timed half at each speed, and the
   midpoint becomes the new source: a front from PETN into TNT goes on at D_TNT from the
   interface.

"Sees through material M" is decided on a raster: every explosive particle marks the cells within
COVER_SPACINGS of its spacing with its material's bit; a segment is clear when every sample
along it lies in a cell of that material, runs of up to GAP_SPACINGS excepted (the sawtooth of a
cut surface). Inert layers and gaps thinner than about three spacings therefore do not shadow
(the model cannot resolve them anyway). With mirror planes the
detonators' images light the modelled part as well.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numba import njit

DET_POINT = 0
DET_PLANE = 1
DET_LINE = 2
DET_RING = 3
KINDS = {"point": DET_POINT, "plane": DET_PLANE, "line": DET_LINE, "ring": DET_RING}

EDGE_SPACINGS = 1.8  # graph edges: nearest and diagonal lattice neighbours (sqrt(3) = 1.73)
COVER_SPACINGS = 0.9  # raster cover radius: covers a cubic (0.87 s) and an hcp cell
SURFACE_SPACINGS = 2.0  # a detonator this close to explosive lights it (case.plausible accepts it)
GAP_SPACINGS = 1.0  # a segment may leave the raster for this long: the sawtooth of cut surfaces
IMPROVE = 1e-12  # relative gain a path must make to replace a time (round-off is not a gain)
NO_MIRRORS = np.zeros(0, np.int64)
MAX_CELLS = 60_000_000  # raster cap; a coarser raster beyond (int64 cells: 480 MB)


@dataclass(frozen=True)
class LightingReport:
    """How the lighting times came about: particles lit in line of sight of a detonator, by a
    path around something, and never reached."""

    line_of_sight: int
    around: int
    unreached: int
    # per particle: the firing time of the detonator its path starts from (0 where unlit), so
    # that t_light - fire_time is the path's own length over D (a rate-law burn's booster)
    fire_time: np.ndarray | None = field(default=None, compare=False, repr=False)


@njit(cache=True)
def detonator_foot(kind, pos, vec, radius, x, foot):
    """The point of a detonator nearest x, into foot (3,): the point itself, the perpendicular
    foot on a plane (vec = unit normal), on a segment pos..vec, or on a ring (centre pos, unit
    axis vec, radius)."""
    if kind == DET_POINT:
        for a in range(3):
            foot[a] = pos[a]
    elif kind == DET_PLANE:
        s = 0.0
        for a in range(3):
            s += (x[a] - pos[a]) * vec[a]
        for a in range(3):
            foot[a] = x[a] - s * vec[a]
    elif kind == DET_LINE:
        num = 0.0
        den = 0.0
        for a in range(3):
            num += (x[a] - pos[a]) * (vec[a] - pos[a])
            den += (vec[a] - pos[a]) ** 2
        f = min(max(num / den, 0.0), 1.0) if den > 0.0 else 0.0
        for a in range(3):
            foot[a] = pos[a] + f * (vec[a] - pos[a])
    else:
        s = 0.0
        for a in range(3):
            s += (x[a] - pos[a]) * vec[a]
        r2 = 0.0
        for a in range(3):
            foot[a] = x[a] - pos[a] - s * vec[a]  # in-plane offset from the centre
            r2 += foot[a] * foot[a]
        if r2 == 0.0:  # on the axis every ring point is nearest: take one
            k = 0 if abs(vec[0]) < 0.9 else 1
            for a in range(3):
                foot[a] = (1.0 if a == k else 0.0) - vec[k] * vec[a]
                r2 += foot[a] * foot[a]
        scale = radius / np.sqrt(r2)
        for a in range(3):
            foot[a] = pos[a] + scale * foot[a]


@njit(cache=True)
def detonator_distance(kind, pos, vec, x, foot):
    """Distance from x to a detonator (its foot given). Points and planes use the straight-line
    rule's own arithmetic, so that line-of-sight times equal it bit for bit."""
    if kind == DET_POINT:
        d2 = 0.0
        for a in range(3):
            d = x[a] - pos[a]
            d2 += d * d
        return np.sqrt(d2)
    if kind == DET_PLANE:
        s = 0.0
        for a in range(3):
            s += (x[a] - pos[a]) * vec[a]
        return abs(s)
    d2 = 0.0
    for a in range(3):
        d2 += (x[a] - foot[a]) ** 2
    return np.sqrt(d2)


@njit(cache=True)
def _cell_of(p, lo, cell, shape):
    """Flat raster index of point p, or -1 outside the raster."""
    flat = 0
    for a in range(3):
        k = int(np.floor((p[a] - lo[a]) / cell))
        if k < 0 or k >= shape[a]:
            return -1
        flat = flat * shape[a] + k
    return flat


@njit(cache=True)
def raster_materials(x, cover, bits, lo, cell, shape, grid):
    """OR each particle's material bit into the raster cells within cover[i] of it."""
    for i in range(x.shape[0]):
        k_lo = np.zeros(3, np.int64)
        k_hi = np.zeros(3, np.int64)
        for a in range(3):
            k_lo[a] = max(int(np.floor((x[i, a] - cover[i] - lo[a]) / cell)), 0)
            k_hi[a] = min(int(np.floor((x[i, a] + cover[i] - lo[a]) / cell)), shape[a] - 1)
        r2 = cover[i] * cover[i]
        for kx in range(k_lo[0], k_hi[0] + 1):
            dx = lo[0] + (kx + 0.5) * cell - x[i, 0] if shape[0] > 1 else 0.0
            for ky in range(k_lo[1], k_hi[1] + 1):
                dy = lo[1] + (ky + 0.5) * cell - x[i, 1] if shape[1] > 1 else 0.0
                for kz in range(k_lo[2], k_hi[2] + 1):
                    dz = lo[2] + (kz + 0.5) * cell - x[i, 2] if shape[2] > 1 else 0.0
                    if dx * dx + dy * dy + dz * dz <= r2 + 0.25 * cell * cell:
                        grid[(kx * shape[1] + ky) * shape[2] + kz] |= bits[i]


@njit(cache=True)
def clear_path(p, q, bit, lo, cell, shape, grid, skip, gap):
    """Whether the segment p..q lies in cells holding `bit` (samples every half cell): no run
    of samples outside them longer than `gap`, its first `skip` metres excepted (a detonator
    may sit on the explosive's surface)."""
    length2 = 0.0
    for a in range(3):
        length2 += (q[a] - p[a]) ** 2
    length = np.sqrt(length2)
    n = int(length / (0.5 * cell)) + 1
    s = np.empty(3)
    out_since = -1.0
    for k in range(n + 1):
        f = k / n
        if f * length < skip:
            continue
        for a in range(3):
            s[a] = p[a] + f * (q[a] - p[a])
        c = _cell_of(s, lo, cell, shape)
        if c >= 0 and (grid[c] & bit) != 0:
            out_since = -1.0
        elif out_since < 0.0:
            out_since = f * length
        elif f * length - out_since > gap:
            return False
    return out_since < 0.0 or length - out_since <= gap


@njit(cache=True)
def _swap(heap, where, a, b):
    """Exchange heap slots a and b, keeping `where` (particle -> slot) in step."""
    heap[a], heap[b] = heap[b], heap[a]
    where[heap[a]] = a
    where[heap[b]] = b


@njit(cache=True)
def _sift_up(heap, where, key, k):
    while k > 0:
        parent = (k - 1) // 2
        if key[heap[parent]] <= key[heap[k]]:
            break
        _swap(heap, where, parent, k)
        k = parent


@njit(cache=True)
def _heap_update(heap, where, key, size, i):
    """Insert i, or move it up after its key fell (an indexed binary heap on key)."""
    if where[i] < 0:
        heap[size] = i
        where[i] = size
        size += 1
    _sift_up(heap, where, key, where[i])
    return size


@njit(cache=True)
def _heap_pop(heap, where, key, size):
    """Remove and return the particle of least key."""
    top = heap[0]
    where[top] = -1
    size -= 1
    if size > 0:
        heap[0] = heap[size]
        where[heap[0]] = 0
        k = 0
        while True:
            c = 2 * k + 1
            if c >= size:
                break
            if c + 1 < size and key[heap[c + 1]] < key[heap[c]]:
                c += 1
            if key[heap[k]] <= key[heap[c]]:
                break
            _swap(heap, where, c, k)
            k = c
    return top, size


@njit(cache=True)
def _cell_lists(x, lo, cell, shape):
    """Particles sorted by cell of side `cell`: (order, start) with start of length cells + 1.
    Particles outside the grid (inert bodies beyond the explosive's raster) are left out: their
    key -1 once wrote past `order` and corrupted the heap (a 3D target below a coarse charge)."""
    n = x.shape[0]
    key = np.empty(n, np.int64)
    n_cells = shape[0] * shape[1] * shape[2]
    start = np.zeros(n_cells + 1, np.int64)
    for i in range(n):
        key[i] = _cell_of(x[i], lo, cell, shape)
        if key[i] >= 0:
            start[key[i] + 1] += 1
    for c in range(n_cells):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(start[n_cells], np.int64)
    for i in range(n):
        if key[i] >= 0:
            order[fill[key[i]]] = i
            fill[key[i]] += 1
    return order, start


@njit(cache=True)
def line_of_sight_times(x, material, speed, spacing, det_kind, det_pos, det_vec, det_radius,
                        det_time, lo, cell, shape, grid,
                        t_light, src_det, src_pt, src_t):  # fmt: skip
    """Part 1: straight-line times from every detonator each particle sees (material >= 0:
    explosive). Fills t_light (+inf where none is seen) and each particle's source."""
    foot = np.empty(3)
    for i in range(x.shape[0]):
        t_light[i] = np.inf
        src_det[i] = -1
        if material[i] < 0:
            continue
        bit = np.int64(1) << material[i]
        for k in range(det_kind.shape[0]):
            detonator_foot(det_kind[k], det_pos[k], det_vec[k], det_radius[k], x[i], foot)
            dist = detonator_distance(det_kind[k], det_pos[k], det_vec[k], x[i], foot)
            t = det_time[k] + dist / speed[i]
            if t < t_light[i] and clear_path(foot, x[i], bit, lo, cell, shape, grid,
                                             SURFACE_SPACINGS * spacing[i],
                                             GAP_SPACINGS * spacing[i]):  # fmt: skip
                t_light[i] = t
                src_det[i] = k
                src_t[i] = det_time[k]
                for a in range(3):
                    src_pt[i, a] = foot[a]


@njit(cache=True)
def paths_around(x, material, speed, spacing, edge, det_kind, det_pos, det_vec, det_radius,
                 lo, cell, shape, grid, t_light, src_det, src_pt, src_t):  # fmt: skip
    """Part 2: Dijkstra from the line-of-sight times; lowers t_light along paths around
    obstacles and across explosives (see the module text). Returns the particles it lowered."""
    n = x.shape[0]
    g_lo = np.empty(3)
    g_shape = np.ones(3, np.int64)
    for a in range(3):
        g_lo[a] = lo[a]
        if shape[a] > 1:
            g_shape[a] = int(shape[a] * cell / edge) + 1
    order, start = _cell_lists(x, g_lo, edge, g_shape)
    heap = np.empty(n, np.int64)
    where = np.full(n, -1, np.int64)
    size = 0
    for i in range(n):
        if material[i] >= 0 and t_light[i] < np.inf:
            size = _heap_update(heap, where, t_light, size, i)
    done = np.zeros(n, np.bool_)
    cj = np.empty(3, np.int64)
    lowered = np.zeros(n, np.bool_)
    foot = np.empty(3)
    mid = np.empty(3)
    while size > 0:
        j, size = _heap_pop(heap, where, t_light, size)
        done[j] = True
        for a in range(3):
            cj[a] = int(np.floor((x[j, a] - g_lo[a]) / edge))
        for ox in range(-1, 2):
            for oy in range(-1, 2):
                for oz in range(-1, 2):
                    c = (cj[0] + ox, cj[1] + oy, cj[2] + oz)
                    if not (0 <= c[0] < g_shape[0] and 0 <= c[1] < g_shape[1]
                            and 0 <= c[2] < g_shape[2]):  # fmt: skip
                        continue
                    flat = (c[0] * g_shape[1] + c[1]) * g_shape[2] + c[2]
                    for s in range(start[flat], start[flat + 1]):
                        i = order[s]
                        if done[i] or material[i] < 0:
                            continue
                        d2 = 0.0
                        for a in range(3):
                            d2 += (x[i, a] - x[j, a]) ** 2
                        if d2 > edge * edge:
                            continue
                        d = np.sqrt(d2)
                        limit = t_light[i] * (1.0 - IMPROVE)
                        if material[i] == material[j]:
                            # the neighbour's own source, if i sees it through this explosive
                            k = src_det[j]
                            if k >= 0:
                                detonator_foot(det_kind[k], det_pos[k], det_vec[k],
                                               det_radius[k], x[i], foot)  # fmt: skip
                            else:
                                for a in range(3):
                                    foot[a] = src_pt[j, a]
                            r2 = 0.0
                            for a in range(3):
                                r2 += (x[i, a] - foot[a]) ** 2
                            t = src_t[j] + np.sqrt(r2) / speed[i]
                            bit = np.int64(1) << material[i]
                            skip = SURFACE_SPACINGS * spacing[i] if k >= 0 else 0.0
                            gap = GAP_SPACINGS * spacing[i]
                            if t < limit and clear_path(foot, x[i], bit, lo, cell, shape, grid,
                                                        skip, gap):  # fmt: skip
                                t_light[i] = t
                                src_det[i] = k
                                src_t[i] = src_t[j]
                                for a in range(3):
                                    src_pt[i, a] = foot[a]
                                lowered[i] = True
                                size = _heap_update(heap, where, t_light, size, i)
                                continue
                            t = t_light[j] + d / speed[i]  # j becomes a corner source
                            t_src = t_light[j]
                            for a in range(3):
                                mid[a] = x[j, a]
                        else:  # into another explosive: half the edge at each speed
                            t_src = t_light[j] + 0.5 * d / speed[j]
                            t = t_src + 0.5 * d / speed[i]
                            for a in range(3):
                                mid[a] = 0.5 * (x[i, a] + x[j, a])
                        if t < limit:
                            t_light[i] = t
                            src_det[i] = -1
                            src_t[i] = t_src
                            for a in range(3):
                                src_pt[i, a] = mid[a]
                            lowered[i] = True
                            size = _heap_update(heap, where, t_light, size, i)
    return lowered


def _with_images(x, material, cover, symmetry_axes):
    """The particles and their mirror images within `cover` of each symmetry plane (the
    explosive goes on across a mirror plane)."""
    for axis in symmetry_axes:
        near = np.abs(x[:, axis]) < cover
        image = x[near].copy()
        image[:, axis] *= -1.0
        x = np.concatenate([x, image])
        material = np.concatenate([material, material[near]])
        cover = np.concatenate([cover, cover[near]])
    return x, material, cover


def _raster(x, material, spacing, dimension: int, symmetry_axes):
    """The material raster of the explosive particles and their mirror images near the
    symmetry planes: (lo, cell, shape, grid)."""
    lit = material >= 0
    x, material, cover = _with_images(x[lit], material[lit], COVER_SPACINGS * spacing[lit],
                                      symmetry_axes)  # fmt: skip
    cell = 0.5 * float(spacing[lit].min())
    margin = float(cover.max()) + cell
    lo = np.zeros(3)
    hi = np.zeros(3)
    lo[:dimension] = x[:, :dimension].min(axis=0) - margin
    hi[:dimension] = x[:, :dimension].max(axis=0) + margin
    lo[dimension:] = -0.5 * cell
    while True:
        shape = np.ones(3, np.int64)
        shape[:dimension] = np.ceil((hi[:dimension] - lo[:dimension]) / cell).astype(np.int64)
        if int(shape.prod()) <= MAX_CELLS:
            break
        cell *= 1.25
        lo[dimension:] = -0.5 * cell
    grid = np.zeros(int(shape.prod()), np.int64)
    bits = np.left_shift(np.int64(1), material.astype(np.int64))
    raster_materials(x, cover, bits, lo, cell, shape, grid)
    return lo, cell, shape, grid


def detonator_arrays(detonators, symmetry_axes: np.ndarray) -> tuple[np.ndarray, ...]:
    """(kind, pos, vec, radius, time) rows for the detonators of a typed case and their mirror
    images across the symmetry planes (vec: plane normal, line end or ring axis)."""
    rows = []
    for d in detonators:
        pos = np.zeros(3)
        pos[: len(d.position)] = d.position
        vec = np.zeros(3)
        radius = 0.0
        if d.kind == "plane":
            vec[: len(d.normal)] = d.normal
        elif d.kind == "line":
            vec[: len(d.end)] = d.end
        elif d.kind == "ring":
            vec[:] = (0.0, 0.0, 1.0)  # a 2D ring lies in the domain's plane
            if d.normal is not None:
                vec[: len(d.normal)] = d.normal
            radius = float(d.radius)
        rows.append((KINDS[d.kind], pos, vec, radius, float(d.time)))
    for axis in symmetry_axes:
        images = []
        for kind, pos, vec, radius, time in rows:
            p, v = pos.copy(), vec.copy()
            p[axis] = -p[axis]
            v[axis] = -v[axis]
            same_vec = np.array_equal(v, vec) or (kind != DET_LINE and np.array_equal(-v, vec))
            if not (np.array_equal(p, pos) and same_vec):  # a detonator on the plane is its own
                images.append((kind, p, v, radius, time))
        rows += images
    kind = np.array([r[0] for r in rows], np.int64)
    pos = np.array([r[1] for r in rows]).reshape(-1, 3)
    vec = np.array([r[2] for r in rows]).reshape(-1, 3)
    radius = np.array([r[3] for r in rows], np.float64)
    time = np.array([r[4] for r in rows], np.float64)
    return kind, pos, vec, radius, time


def _line_of_sight_is_shortest(material: np.ndarray, seen: np.ndarray, detonators: int) -> bool:
    """One explosive, one detonator and every explosive particle in its sight: no path is
    shorter than the straight one (triangle inequality), so the sweep around would lower
    nothing; skipping it spares its compilation on the plain slab (issue 12)."""
    explosive = material >= 0
    one_material = bool((material[explosive] == material[explosive][0]).all())
    return detonators == 1 and one_material and bool(seen[explosive].all())


def _straight_line_1d(x, material, speed, spacing, kind, pos, vec, time):
    """The times of `line_of_sight_times` without its raster, where they are sure to be the
    straight-line rule's: a 1D run of one explosive, no gap between neighbours over 1.2 of the
    smallest spacing, one point or plane detonator within a spacing of it (the plain slab).
    Every sample of every segment then lies within 0.6 spacings of a particle, so its raster
    cell's centre within 0.85 < sqrt(0.9^2 + 0.25^2) spacings (`raster_materials` marks it),
    and every path is clear. The same arithmetic as `detonator_distance`: the same bits (a
    test forces the raster). None where any condition fails. Spares the first run of the slab
    compiling the raster and the line-of-sight pass."""
    explosive = material >= 0
    if kind.shape[0] != 1 or kind[0] not in (DET_POINT, DET_PLANE):
        return None
    if (material[explosive] != material[explosive][0]).any() or (x[:, 1:] != 0.0).any():
        return None
    along = np.sort(x[explosive, 0])
    smallest = float(spacing[explosive].min())
    if (np.diff(along) > 1.2 * smallest).any():
        return None
    if not along[0] - smallest <= pos[0, 0] <= along[-1] + smallest:
        return None
    if kind[0] == DET_POINT:
        d2 = np.zeros(x.shape[0])
        for a in range(3):
            d = x[:, a] - pos[0, a]
            d2 += d * d
        distance = np.sqrt(d2)
    else:
        s = np.zeros(x.shape[0])
        for a in range(3):
            s += (x[:, a] - pos[0, a]) * vec[0, a]
        distance = np.abs(s)
    t_light = np.where(explosive, time[0] + distance / speed, np.inf)
    fire_time = np.where(explosive, time[0], 0.0)
    return t_light, LightingReport(int(explosive.sum()), 0, 0, fire_time)


def shortest_path_times(
    x: np.ndarray,
    explosive_material: np.ndarray,
    speed: np.ndarray,
    spacing: np.ndarray,
    detonators,
    dimension: int,
    symmetry_axes: np.ndarray = NO_MIRRORS,
) -> tuple[np.ndarray, LightingReport]:
    """Lighting time (s) of every particle: +inf for inert ones (explosive_material < 0, else
    the index of its explosive, < 63) and for explosive that no path reaches."""
    n = x.shape[0]
    t_light = np.full(n, np.inf)
    material = np.ascontiguousarray(explosive_material, np.int64)
    if n == 0 or not (material >= 0).any() or not detonators:
        return t_light, LightingReport(0, 0, int((material >= 0).sum()), np.zeros(n))
    x = np.ascontiguousarray(x, np.float64)
    speed = np.where(material >= 0, speed, 1.0).astype(np.float64)
    spacing = np.ascontiguousarray(spacing, np.float64)
    kind, pos, vec, radius, time = detonator_arrays(detonators, symmetry_axes)
    if dimension == 1 and len(symmetry_axes) == 0:
        straight = _straight_line_1d(x, material, speed, spacing, kind, pos, vec, time)
        if straight is not None:
            return straight
    lo, cell, shape, grid = _raster(x, material, spacing, dimension, symmetry_axes)
    src_det = np.full(n, -1, np.int64)
    src_pt = np.zeros((n, 3))
    src_t = np.zeros(n)
    line_of_sight_times(x, material, speed, spacing, kind, pos, vec, radius, time,
                        lo, cell, shape, grid, t_light, src_det, src_pt, src_t)  # fmt: skip
    seen = np.isfinite(t_light)
    seen_first = int(seen.sum())
    if _line_of_sight_is_shortest(material, seen, kind.shape[0]):
        return t_light, LightingReport(seen_first, 0, 0, src_t)
    edge = EDGE_SPACINGS * float(spacing[material >= 0].max())
    lowered = paths_around(x, material, speed, spacing, edge, kind, pos, vec, radius,
                           lo, cell, shape, grid, t_light, src_det, src_pt, src_t)  # fmt: skip
    unreached = int(((material >= 0) & ~np.isfinite(t_light)).sum())
    around = int(lowered.sum())
    report = LightingReport(seen_first - int((lowered & seen).sum()), around, unreached, src_t)
    return t_light, report
