"""Rate evaluation of a state: burn, EOS, Morton sort, tree, neighbours and mirror images,
the method's rates, all in buffers reused from step to step.

The state keeps its particle order (ids, output and checkpoints are unaffected). Each
evaluation copies the particles into Morton order, which keeps neighbours close in memory,
computes there, and scatters the rates back. The copies are the fields the field table marks
for ghosts (`fvsph_cli.fields`), one block per rank; mirror ghosts follow the reals in them.
Results depend on the state alone: the neighbour lists come out sorted by extended index
whatever the thread count.
"""

from __future__ import annotations

import math
import os

import numba
import numpy as np
from numba import njit, prange

from fvsph_cli.burn import MODELS as BURN_MODELS
from fvsph_cli.case.params import case_params
from fvsph_cli.fields import Field, fields_for, ghost_fields
from fvsph_cli.geometry.domain import Geometry
from fvsph_cli.jit import threaded_jit
from fvsph_cli.methods import method_for
from fvsph_cli.methods.pairs import free_surface, summed_density_pass
from fvsph_cli.methods.rings import RING_F_MAX, curvilinear_terms, ring_areas
from fvsph_cli.neighbors import (
    LEAF_ROOM,
    RADIX_BUCKETS,
    build_tree,
    full_rows,
    gather_pairs,
    gather_pairs_line,
    ghost_indices,
    lower_counts,
    morton_keys,
    number_ghosts,
    pack_rows,
    radix_argsort,
    tree_leaves,
)
from fvsph_cli.solver.failures import Failure
from fvsph_cli.solver.ghosts import fill_ghosts
from fvsph_cli.solver.state import State
from fvsph_cli.solver.workspace import Workspace
from fvsph_cli.strength import has_strength
from fvsph_cli.strength.rings import ring_stress_pass
from fvsph_cli.strength.stress import (
    artificial_stress,
    balsara_factors,
    clip_to_yield,
    gradient_density_rate,
    radial_return,
    stress_pass,
)
from fvsph_cli.threads import one_thread

# work arrays of the shared pair terms (methods/pairs.py), in Morton order over reals and
# ghosts; a method adds its own (Method.work)
WORK_ARRAYS = ("d0", "divv", "f", "g_own", "drho", "du", "mu_max", "inverse_h",
               "inverse_h_power", "pressure_term", "heat_coefficient", "ring_power",
               ("partners", 16))  # fmt: skip
CORE_RATES = ("acc", "drho", "du", "dh")  # scattered by scatter_rates (dh from drho, eq. 14)
# solver.free_surface = "normalised": its divergence, Shepard sums and moment scratch
FREE_SURFACE_WORK = ("divv_norm", "shepard", ("moments", 18))
FIRST_CAP = 32  # initial room per particle in the neighbour scratch; grows to the largest list
MAX_BLOCKS = 8  # the search's transposition: at most this many blocks of n int64 counts
# the search fills the scratch for this many particles at a time and packs it into the CSR
# lists: the scratch holds a chunk's longest list for each, not all n particles' (2.8 of the
# 4.2 KiB per particle of the 3D quarter charge at its end, before); a multiple of 16, the
# search group
SEARCH_CHUNK = 4096
NEIGHBOUR_RUNAWAY = 50  # a list this many times the kernel's nominal count: h_runaway ...


def _memory_quarter() -> int:
    """A quarter of the machine's memory (4 GiB where it cannot be read)."""
    try:
        return os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") // 4
    except (ValueError, OSError, AttributeError):
        return 4 << 30


SCRATCH_BYTES = _memory_quarter()  # ... once the neighbour scratch (n x the longest list)
# passes this (gradh's first search at 0.5 mm on the planar charge takes 2 GB, and runs)
UNIT_BALL = {1: 2.0, 2: math.pi, 3: 4.0 * math.pi / 3.0}  # the nominal count: this (2 h/dx)^d


@threaded_jit
def gather_rows(perm, n, sources, block):
    """block[k, i, :] = sources[k][perm[i], :]: fields of one rank into Morton order (each
    source an (N, components) view). One parallel loop per field: with the fields inside the
    particle loop instead, Numba compiles 3 to 4 times longer (measured: 1.9 s against 5.7 to
    8.5 s for the two specialisations) for a copy about as fast."""
    for k in range(len(sources)):
        s = sources[k]
        dst = block[k]
        for i in prange(n):
            src = perm[i]
            for c in range(s.shape[1]):
                dst[i, c] = s[src, c]


def cap_h(h: np.ndarray, h_initial: np.ndarray, ratio: float) -> int:
    """solver.h_max: h held at most `ratio` times its initial value, in place; returns how
    many particles were held."""
    cap = ratio * h_initial
    over = h > cap
    count = int(np.count_nonzero(over))
    if count:
        h[over] = cap[over]
    return count


@threaded_jit
def scatter_rates(perm, n, dim, density_s, h_s, acc_s, drho_s, du_s, mu_s, f_s, rho_rate_s, acc,
                  drho, du, dh, mu_max, f):  # fmt: skip
    """Rates back into state order; dh/dt from the continuity sums' rate drho_s over what
    they divide by (seed eq. 14: rho in Cartesian coordinates; 1 in curvilinear ones, where
    h follows the area in the meridian plane); the density's own rate is rho_rate_s (drho_s
    itself in Cartesian coordinates)."""
    for i in prange(n):
        dst = perm[i]
        for a in range(3):
            acc[dst, a] = acc_s[i, a]
        drho[dst] = rho_rate_s[i]
        du[dst] = du_s[i]
        dh[dst] = -h_s[i] * drho_s[i] / (dim * density_s[i])
        mu_max[dst] = mu_s[i]
        f[dst] = f_s[i]


@threaded_jit
def scatter_rows(perm, n, src, dst):
    """dst[perm[i], :] = src[i, :]: one Morton-ordered (N, components) array back."""
    for i in prange(n):
        for c in range(src.shape[1]):
            dst[perm[i], c] = src[i, c]


@threaded_jit
def gather_scalar(perm, n, src, dst):
    """dst[i] = src[perm[i]]: one state array into Morton order."""
    for i in prange(n):
        dst[i] = src[perm[i]]


@threaded_jit
def scatter_scalar(perm, n, src, dst):
    """dst[perm[i]] = src[i]: one Morton-ordered array back into state order."""
    for i in prange(n):
        dst[perm[i]] = src[i]


@threaded_jit
def ring_weights(n_all, area, rho, weight):
    """m / (A_k |r|^k) of each ring: its area times its density."""
    for i in prange(n_all):
        weight[i] = area[i] * rho[i]


@njit(cache=True)
def material_in_order(perm, n, ghost_src, material_state, out):
    """Each real's and ghost's material index in Morton order (a ghost: its source's); any
    per-particle value a mirror leaves as it is (the initial spacing) the same way."""
    for i in range(n):
        out[i] = material_state[perm[i]]
    for g in range(ghost_src.shape[0]):
        out[n + g] = out[ghost_src[g]]


# solver.density_bound_below acts only in a full neighbourhood: its kernel-weighted centroid
# within this many h of the particle (measured: 95 % of the r-z Sedov blast's rings below
# 0.05, those it resets 0.03 at the median; a free surface's outer row 0.28, the next 0.04
# on the square lattice and 0.07 on the hexagonal one, at h_factor 1.5)
FULL_NEIGHBOURHOOD_OFFSET = 0.05


@threaded_jit
def apply_density_bound(n, ratio, offset, bound, below, dim, rho, h):
    """solver.density_bound and density_bound_below: where the positions' density is more
    than `bound` times the integrated one, or less than `below` times it in a full
    neighbourhood (`offset`), the integrated density takes it (h with it, h rho^(1/d) kept);
    the count."""
    count = 0
    for i in prange(n):
        above = bound > 0.0 and ratio[i] > bound
        drifted = ratio[i] < below and offset[i] < FULL_NEIGHBOURHOOD_OFFSET
        if above or drifted:
            rho[i] *= ratio[i]
            h[i] *= ratio[i] ** (-1.0 / dim)
            count += 1
    return count


@threaded_jit
def _scale(n, src, factor, dst):
    for i in prange(n):
        dst[i] = factor * src[i]


class Evaluator:
    """Evaluates the rates of a state: burn, EOS, neighbours with ghosts, method rates."""

    def __init__(self, case: dict, fields: tuple[Field, ...] | None = None):
        params = case_params(case)
        if fields is None:  # the case's own table: with the solid fields if it has a solid
            fields = fields_for(any(has_strength(m) for m in params.materials.values()))
        self.method = method_for(params.solver)
        self.geometry = Geometry.from_params(params)
        self.dim = self.geometry.kernel_dimension  # the kernels' and the rates' dimension
        self.normals, self.offsets = self.geometry.planes
        self.rot, self.shift, self.image_ok = self.geometry.images()
        self.images = int(self.image_ok.sum())  # the identity and every image that exists
        self.burn = BURN_MODELS[params.burn.model]
        self.burn_params = params.burn
        self.dt = 0.0  # the step that led to the state being evaluated
        self.free_surface = params.solver.free_surface == "normalised"
        self.curvature = self.geometry.curvature
        self.revolution = self.geometry.revolution
        # the sums in the area (volume) form of methods/rings.py (always in curvilinear
        # geometry; curvature 0 in Cartesian coordinates)
        self.area_form = bool(self.curvature) or params.solver.continuity == "volume"
        # (a method that sums rho, gradh and gsph, has nothing to bound: its density is the
        # positions')
        summed = "rho" in self.method.summed
        self.density_bound = 0.0 if summed else params.solver.density_bound
        self.density_bound_below = 0.0 if summed else params.solver.density_bound_below
        self.bounding = bool(self.density_bound or self.density_bound_below)
        self.bounded = 0  # particles whose density the bound reset, over the run
        # solver.h_max (case/load.py lets it through with standard only)
        self.h_max = params.solver.h_max
        self.h_capped = 0  # particle-steps held at the cap, over the run
        # solids (a material with strength): the stress terms (strength/stress.py)
        self.solid = "S" in {f.name for f in fields}
        stress = params.solver.artificial_stress
        self.artificial = (stress.epsilon, stress.exponent if stress.epsilon > 0.0 else 0.0)
        self.corrected_gradient = params.solver.solid_gradient == "corrected"
        self.gradient_density = params.solver.solid_density == "gradient"
        self.switched = self.solid and params.solver.viscosity.switch == "balsara"
        # solver.kernel_gradient (standard, Cartesian mass form: case/load.py refuses the rest)
        self.flat_gradient = params.solver.kernel_gradient == "thomas_couchman"
        self.last_perm = None  # the last evaluation's Morton permutation (the switch)
        self.yielded = 0  # particle-steps on the yield surface, over the run
        # bodies.fixed: their particles keep their velocity (no acceleration)
        self.fixed_bodies = np.array([bool(b.fixed) for b in params.bodies], dtype=bool)
        # the ghosted fields by rank: one Morton-ordered block each (reals, then ghosts)
        self.blocks = {r: ghost_fields(fields, r) for r in (0, 1, 2)}
        self.blocks = {r: fs for r, fs in self.blocks.items() if fs}
        # per field of each block: 1 where the ghost gets R x + d (a point), not R x
        self.affine = {
            r: np.array([f.mirror == "point" for f in fs], dtype=np.int64)
            for r, fs in self.blocks.items()
        }
        # rates beyond the core ones (e.g. a stress rate): a zeroed Morton-ordered buffer each,
        # which the method may fill, scattered back after the rates (unset: zero)
        self.extra_rates = tuple(f for f in fields if f.kind == "rate" and f.name not in CORE_RATES)
        self.ws = Workspace()
        # fvsph's f where its sums are too sparse for it (solver.fvsph.sparse_f): "one" bounds
        # it in the mass form too, and takes 1 past the bound in both forms
        self.sparse_one = params.solver.fvsph.sparse_f == "one"
        self.f_sparse = 1.0 if self.sparse_one else RING_F_MAX
        self.cap = FIRST_CAP  # the longest whole list's room (the runaway rule's)
        self.half_cap = FIRST_CAP  # the scratch's room for the upper lists
        # a list 50 times the kernel's nominal count, and the n x cap scratch past a quarter
        # of the memory: a runaway h (a particle alone at a vacuum corner), which would take
        # all of it
        self.nominal_neighbours = UNIT_BALL[self.dim] * (2.0 * params.solver.h_factor) ** self.dim
        self.neighbour_limit = max(64, int(NEIGHBOUR_RUNAWAY * self.nominal_neighbours))

    def _sort(self, state: State) -> np.ndarray:
        n, ws = state.n, self.ws
        keys = ws.get("keys", n, np.int64)
        perm = ws.get("perm", n, np.int64)
        morton_keys(state.x, n, state.dim, keys)
        radix_argsort(
            keys,
            n,
            perm,
            ws.get("sort_tmp", n, np.int64),
            ws.get("radix", RADIX_BUCKETS + 1, np.int64),
        )
        return perm

    def _pairs(self, xs, hs, n: int, perm: np.ndarray, state: State):
        """Tree, neighbour codes and ghosts. The search finds each pair of reals once (j > i:
        `gather_pairs` with `upper`, by chunks into the half lists) and `full_rows` makes the
        whole lists, pair for pair those of the search without `upper` (half the candidate
        tests: the quarter charge's search at 21.6 us 39 -> 23 ms in isolation). Raises
        Failure("h_runaway") when a list passes `neighbour_limit`."""
        ws = self.ws
        if self._on_a_line(state):
            return self._line_pairs(xs, hs, n, perm, state)
        leaves = tree_leaves(n)
        lo = ws.get("node_lo", 2 * leaves, width=3)
        hi = ws.get("node_hi", 2 * leaves, width=3)
        hmax = ws.get("node_hmax", 2 * leaves)
        build_tree(xs, hs, n, leaves, lo, hi, hmax)
        self.cap_at_start = self.cap
        tree = (xs, hs, n, leaves, lo, hi, hmax)
        counts = ws.get("nb_counts", n, np.int64)
        half_start = ws.get("nb_half_start", n + 1, np.int64)
        half_idx = self._search_lists(tree, counts, half_start, "nb_half_idx", perm, state, True)
        lower = ws.get("nb_lower", n, np.int64)
        n_blocks = 1 if one_thread() else min(numba.get_num_threads(), MAX_BLOCKS)
        blocks = ws.get("nb_blocks", n_blocks * n, np.int64).reshape(n_blocks, n)
        lower_counts(n, half_start, half_idx, blocks, lower)
        whole = ws.get("nb_whole_counts", n, np.int64)
        np.add(lower, counts, out=whole)
        self._check_lists(tree, whole, perm, state)
        # the ghosts, numbered on the half lists: they hold every image (the images' search
        # has no j > i rule) and half the entries of the whole ones, which copy their codes
        n_images = self.image_ok.shape[0]
        n_codes = (n_images - 1) * n
        ghost_id = ws.get("ghost_id", n_codes, np.int64)
        ghost_src = ws.get("ghost_src", n_codes, np.int64)
        ghost_refl = ws.get("ghost_refl", n_codes, np.int64)
        n_ghost = 0
        if n_images > 1:  # (not compiled at all by a case without mirrors)
            n_ghost = number_ghosts(n, n_images, half_start, half_idx, ghost_id, ghost_src,
                                    ghost_refl)  # fmt: skip
        if n_ghost:
            ghost_indices(n, half_start, half_idx, ghost_id)
        start = ws.get("nb_start", n + 1, np.int64)
        idx = ws.get("nb_idx", int(whole.sum()), np.int32)
        full_rows(n, half_start, half_idx, lower, whole, blocks, start, idx)
        return (start, idx), ghost_src[:n_ghost], ghost_refl[:n_ghost]

    def _line_pairs(self, xs, hs, n: int, perm: np.ndarray, state: State):
        """`_pairs` on a line (1D without mirrors): the sweep (`gather_pairs_line`, tree =
        (xs, hs, n)) finds the whole lists at once, the same as the halves made whole, with
        nothing to transpose (and no ghosts)."""
        ws = self.ws
        self.cap_at_start = self.cap
        tree = (xs, hs, n)
        counts = ws.get("nb_line_counts", n, np.int64)
        start = ws.get("nb_start", n + 1, np.int64)
        idx = self._search_lists(tree, counts, start, "nb_idx", perm, state, False)
        self._check_lists(tree, counts, perm, state)
        no_ghosts = ws.get("ghost_src", 0, np.int64)
        return (start, idx), no_ghosts, no_ghosts

    def _search_lists(self, tree, counts, start, idx_name: str, perm, state, upper: bool):
        """The lists (upper or whole) of every chunk, searched and packed into the CSR arrays
        start and the buffer idx_name, grown as the chunks come; returns the idx array."""
        ws = self.ws
        start[0] = 0
        idx = ws.get(idx_name, 0, np.int32)
        for first in range(0, tree[2], SEARCH_CHUNK):
            last = min(first + SEARCH_CHUNK, tree[2])
            scratch = self._search_chunk(tree, counts, first, last, perm, state, upper)
            total = int(start[first] + counts[first:last].sum())
            idx = ws.grow(idx_name, total, int(start[first]), np.int32)
            pack_rows(first, last, scratch, counts, start, idx)
        return idx

    def _limit(self, n: int) -> int:
        return max(self.neighbour_limit, SCRATCH_BYTES // (4 * n))

    def _search_chunk(self, tree, counts, first, last, perm, state, upper: bool = True):
        """The scratch rows of the upper lists of [first, last) (the reals j > i, then the
        images; with upper False the whole lists), grown until the longest fits. A half list
        past the limit (below) makes its whole list pass it: `_runaway` then, before the
        scratch grows."""
        n = tree[2]
        while True:
            scratch = self.ws.get("nb_scratch", last - first, np.int32, width=self.half_cap)
            worst = self._gather(tree, self.half_cap, scratch, counts, first, last, upper)
            if worst > self._limit(n) and worst > self.cap_at_start:
                raise self._runaway_counted(tree, perm, state)
            if worst <= self.half_cap:
                return scratch
            self.half_cap = int(1.2 * worst) + 8

    def _check_lists(self, tree, whole, perm, state) -> None:
        """The whole lists' rule of the search before it found each pair once, chunk by
        chunk (so that the same runs fail, naming the same particle, and `cap` grows as it
        did): Failure("h_runaway") when a chunk's longest list is longer than the room the
        evaluation started with and than `neighbour_limit` and the n x longest list scratch
        a quarter of the memory would allow."""
        n = tree[2]
        for first in range(0, n, SEARCH_CHUNK):
            worst = int(whole[first : min(first + SEARCH_CHUNK, n)].max())
            if worst > self._limit(n) and worst > self.cap_at_start:
                raise self._runaway(int(whole.max()), whole, tree[1], perm, state)
            if worst > self.cap:
                self.cap = int(1.2 * worst) + 8

    def _runaway_counted(self, tree, perm, state) -> Failure:
        """`_runaway` with every whole list counted (the search without `upper`, counting
        on past a small scratch)."""
        n = tree[2]
        counts = self.ws.get("nb_whole_counts", n, np.int64)
        scratch = self.ws.get("nb_scratch", min(SEARCH_CHUNK, n), np.int32, width=1)
        for first in range(0, n, SEARCH_CHUNK):
            self._gather(tree, 1, scratch, counts, first, min(first + SEARCH_CHUNK, n), False)
        return self._runaway(int(counts.max()), counts, tree[1], perm, state)

    def _on_a_line(self, state: State) -> bool:
        """1D without mirror images: the sweep of `gather_pairs_line` instead of the tree."""
        return state.dim == 1 and self.image_ok.shape[0] == 1

    def _gather(self, tree, cap, scratch, counts, first: int, last: int, upper: bool) -> int:
        """The search of [first, last): on a line the sweep (tree = (xs, hs, n)), else the
        tree's walk."""
        if len(tree) == 3:
            return gather_pairs_line(*tree, cap, scratch, counts, first, last, upper)
        return gather_pairs(*tree, self._search_normals(), self.offsets, self.rot, self.shift,
                            self.image_ok, cap, scratch, counts, LEAF_ROOM, first, last,
                            upper)  # fmt: skip

    def _search_normals(self) -> np.ndarray | None:
        """The mirror planes' normals for `gather_pairs`; None without mirrors (its reals-only
        specialisation)."""
        return self.normals if self.image_ok.shape[0] > 1 else None

    def _runaway(self, worst: int, counts, hs, perm, state: State) -> Failure:
        k = int(np.argmax(counts))
        i = int(perm[k])
        growth = hs[k] / state.h_initial[i]
        nominal = self.nominal_neighbours
        times = worst / nominal
        return Failure("h_runaway", f"a particle's kernel holds {worst} neighbours ({times:.0f} "
                       f"times the {nominal:.0f} of solver.h_factor, and more than "
                       f"{SCRATCH_BYTES / 2**30:.3g} GiB of lists, a quarter of the memory): its "
                       f"h ran away to {growth:.3g} "
                       "times its initial value", [state.ids[i]])  # fmt: skip

    def _block(self, rank: int, room: int) -> np.ndarray:
        fs = self.blocks[rank]
        width = fs[0].components
        return self.ws.get(f"block{rank}", len(fs) * room * width).reshape(len(fs), room, width)

    def _gather_blocks(self, state: State, perm: np.ndarray, room: int, ranks=None) -> dict:
        """The ghosted fields of the state in Morton order: rank -> block (fields, room, comps)."""
        blocks = {}
        for rank, fs in self.blocks.items():
            if ranks is not None and rank not in ranks:
                continue
            block = self._block(rank, room)
            gather_rows(perm, state.n, tuple(state.rows(f.name) for f in fs), block)
            blocks[rank] = block
        return blocks

    def _fill_ghosts(self, n: int, ghost_src, ghost_refl, blocks: dict) -> None:
        if not ghost_src.shape[0]:  # (not compiled at all by a case without mirrors)
            return
        for rank, block in blocks.items():
            fill_ghosts(n, ghost_src.shape[0], ghost_src, ghost_refl, self.rot, self.shift,
                        block, rank, self.affine[rank])  # fmt: skip

    def extended(self, state: State, search: float = 1.0) -> tuple[dict, tuple, np.ndarray]:
        """The particles in Morton order followed by the ghosts their lists need:
        (arrays, (start, idx) neighbour lists, perm with row i = state particle perm[i]).
        The lists hold the pairs within 2 max(h_i, h_j) with h scaled by `search`."""
        n, ws = state.n, self.ws
        room = n * self.images  # every image of every particle, at most
        perm = self._sort(state)
        blocks = self._gather_blocks(state, perm, room)
        arrays = self._views(blocks, room)
        h_search = arrays["h"]
        if search != 1.0:
            h_search = ws.get("h_search", n)
            _scale(n, arrays["h"], search, h_search)
        nbr, ghost_src, ghost_refl = self._pairs(arrays["x"], h_search, n, perm, state)
        n_ghost = ghost_src.shape[0]
        self._fill_ghosts(n, ghost_src, ghost_refl, blocks)
        n_all = n + n_ghost
        arrays = {name: arr[:n_all] for name, arr in arrays.items()}
        arrays.update(ghost_src=ghost_src, ghost_refl=ghost_refl, h_search=h_search,
                      image_rot=self.rot, image_shift=self.shift)  # fmt: skip
        free_surface = FREE_SURFACE_WORK if self.free_surface else ()
        for name in WORK_ARRAYS + self.method.work + free_surface:
            name, width = name if isinstance(name, tuple) else (name, 0)
            arrays[name] = ws.get(name, n_all, width=width)  # (the ghosts are known now)
        # each pair's kernel derivatives, from the continuity pass to the area form's force
        # pass (methods/rings.py; the Cartesian one computes them again: none kept)
        n_pairs = nbr[1].shape[0] if self.area_form else 1
        arrays["pair_kernel"] = ws.get("pair_kernel", n_pairs)
        arrays["own_kernel"] = ws.get("own_kernel", n_pairs)
        arrays["acc"] = ws.get("acc", n, width=3)
        for f in self.extra_rates:
            rows = ws.get(f"rate_{f.name}", n * f.components).reshape(n, f.components)
            rows[:] = 0.0
            arrays[f.name] = rows.reshape(f.shape(n))
        return arrays, nbr, perm

    def _views(self, blocks: dict, room: int) -> dict:
        """Each ghosted field's rows of its block: (room,) scalars, (room, 3) vectors, ..."""
        views = {}
        for rank, block in blocks.items():
            for k, f in enumerate(self.blocks[rank]):
                views[f.name] = block[k].reshape((room,) + (3,) * rank)
        return views

    def refresh_scalars(self, state: State, arrays: dict, perm: np.ndarray) -> None:
        """Gather the ghosted scalars (and tensors: the solids' stress, clipped to the yield
        surface by burn_and_eos) again after a method changed them in the state, and refill
        the ghosts' copies; positions and velocities stay as they are."""
        n_all = arrays["x"].shape[0]
        room = state.n * self.images
        blocks = self._gather_blocks(state, perm, room, ranks=(0, 2))
        self._fill_ghosts(state.n, arrays["ghost_src"], arrays["ghost_refl"], blocks)
        for name, view in self._views(blocks, room).items():
            arrays[name] = view[:n_all]

    def gather(self, perm: np.ndarray, src: np.ndarray, dst: np.ndarray) -> None:
        gather_scalar(perm, perm.shape[0], src, dst)

    def scatter(self, perm: np.ndarray, src: np.ndarray, dst: np.ndarray) -> None:
        scatter_scalar(perm, perm.shape[0], src, dst)

    def _continuity_weights(self, arrays: dict) -> None:
        """What the continuity sums divide by and weight with (methods/pairs.py): the density
        and the masses in the mass form; 1 and each particle's area in the meridian plane in
        the area form (methods/rings.py: curvilinear geometry, and with curvature 0 the
        Cartesian solver.continuity = "volume", where the area is the volume m / rho)."""
        arrays["curvature"], arrays["area_form"] = self.curvature, self.area_form
        if not self.area_form:
            arrays["density"], arrays["masses"] = arrays["rho"], arrays["m"]
            if self.sparse_one:
                arrays["f_max"], arrays["f_sparse"] = RING_F_MAX, self.f_sparse
            return
        n_all = arrays["rho"].shape[0]
        area, unit = self.ws.get("area", n_all), self.ws.get("unit", n_all)
        ring_areas(n_all, self.curvature, self.revolution, arrays["x"], arrays["rho"], arrays["m"],
                   area, unit)  # fmt: skip
        arrays.update(density=unit, masses=area, area=area, f_max=RING_F_MAX,
                      f_sparse=self.f_sparse)  # fmt: skip

    def _summed_ratio(self, n: int, arrays: dict, nbr, perm: np.ndarray, materials) -> None:
        """The positions' density over the integrated one, in state order (density_bound)."""
        n_all = arrays["rho"].shape[0]
        weight = arrays["m"]
        if self.curvature:  # (in the Cartesian volume form area * rho is m itself)
            weight = self.ws.get("ring_weight", n_all)
            ring_weights(n_all, arrays["area"], arrays["rho"], weight)
        material = arrays["material"]
        ratio, offset = self.ws.get("summed_ratio", n), self.ws.get("summed_offset", n)
        summed_density_pass(self.dim, n, arrays["x"], arrays["h"], arrays["rho"], weight,
                            material, nbr[0], nbr[1], ratio, offset)  # fmt: skip
        scatter_scalar(perm, n, ratio, self.ws.get("summed_ratio_state", n))
        scatter_scalar(perm, n, offset, self.ws.get("summed_offset_state", n))

    def after_step(self, state: State) -> None:
        """After the step's last kick: the radial return of the solids' stress, and the
        density bounds, from the step's evaluation."""
        if self.solid:
            self.yielded += radial_return(state.n, state.material, state.strength,
                                          state.rows("S"), state.eps_p, state.strain_rate,
                                          state.temperature, state.damage)  # fmt: skip
        if self.switched:  # Balsara's factors from this step's velocity gradient
            balsara_factors(state.n, self.last_perm, state.material, state.strength,
                            self.ws.get("velocity_gradient", state.n, width=18), state.cs,
                            state.h, state.viscosity_switch)  # fmt: skip
        if self.bounding:
            ratio = self.ws.get("summed_ratio_state", state.n)
            offset = self.ws.get("summed_offset_state", state.n)
            self.bounded += apply_density_bound(state.n, ratio, offset, self.density_bound,
                                                self.density_bound_below, self.dim, state.rho,
                                                state.h)  # fmt: skip
        if self.h_max:  # last: the density bound moves h too
            self.h_capped += cap_h(state.h, state.h_initial, self.h_max)

    def burn_and_eos(self, state: State) -> None:
        self.burn(state, self.burn_params, self.dt)
        state.update_eos()
        if self.solid:  # the predicted stress onto the yield surface (no strain booked)
            clip_to_yield(state.n, state.material, state.strength, state.rows("S"),
                          state.eps_p, state.strain_rate, state.temperature,
                          state.damage)  # fmt: skip

    def _stress(self, state: State, arrays: dict, nbr, perm: np.ndarray) -> None:
        """The solids' stress terms into acc and du, and their stress and strain rates."""
        n, n_all, ws = state.n, arrays["rho"].shape[0], self.ws
        material = arrays["material"]
        spacing = ws.get("spacing_sorted", n_all)
        material_in_order(perm, n, arrays["ghost_src"], state.spacing, spacing)
        stress = arrays["S"].reshape(n_all, 9)
        art = ws.get("artificial_stress", n_all, width=9)
        epsilon, exponent = self.artificial
        artificial_stress(n_all, material, state.strength, arrays["rho"], arrays["p"], stress,
                          epsilon, art, ws.get("eigen_scratch", n_all, width=18))  # fmt: skip
        grad = ws.get("velocity_gradient", n, width=18)
        if self.curvature:  # the area form with its hoop terms (strength/rings.py)
            ring_stress_pass(self.curvature, self.dim, n, arrays["x"], arrays["v"],
                             arrays["rho"], arrays["h"], arrays["area"], stress, art, spacing,
                             material, state.strength, nbr[0], nbr[1], exponent,
                             self.corrected_gradient, arrays["acc"], arrays["du"],
                             arrays["dS"].reshape(n, 9), arrays["strain_rate"], grad)  # fmt: skip
            return
        stress_pass(self.dim, n, arrays["x"], arrays["v"], arrays["rho"], arrays["h"],
                    arrays["m"], stress, art, spacing, material, state.strength, nbr[0],
                    nbr[1], exponent, self.area_form, self.corrected_gradient, arrays["acc"],
                    arrays["du"], arrays["dS"].reshape(n, 9), arrays["strain_rate"],
                    grad, self.flat_gradient)  # fmt: skip

    def __call__(self, state: State, dt: float = 0.0) -> dict:
        """The rates at the state; dt: the step that led to it (0 at the start), which a
        rate-law burn integrates over."""
        n = state.n
        self.dt = dt
        arrays, nbr, perm, prepared = self.method.prepare(self, state)
        self._continuity_weights(arrays)
        # each real's and ghost's material (the artificial heat stays within one; the solids)
        material = self.ws.get("material_sorted", arrays["rho"].shape[0], np.int64)
        material_in_order(perm, n, arrays["ghost_src"], state.material, material)
        arrays["material"] = material
        arrays["switched"] = self.switched
        arrays["flat_gradient"] = self.flat_gradient
        self.last_perm = perm
        info = self.method.rates(self.dim, n, arrays, nbr)
        if self.free_surface:
            free_surface(self.dim, n, arrays, nbr)
        if self.solid:
            self._stress(state, arrays, nbr, perm)
        if prepared is not None:
            info = prepared
        rho_rate = arrays["drho"]
        if self.area_form:
            rho_rate = self.ws.get("drho_physical", n)
            curvilinear_terms(n, self.curvature, arrays["x"], arrays["v"], arrays["rho"],
                              arrays["p"], arrays["acc"], arrays["drho"], arrays["du"],
                              rho_rate)  # fmt: skip
        if self.solid and self.gradient_density:
            gradient_density_rate(
                n,
                arrays["material"],
                state.strength,
                arrays["rho"],
                self.ws.get("velocity_gradient", n, width=18),
                rho_rate,
            )
        scatter_rates(perm, n, self.dim, arrays["density"], arrays["h"], arrays["acc"],
                      arrays["drho"],
                      arrays["du"], arrays["mu_max"], arrays["f"], rho_rate, state.acc,
                      state.drho, state.du, state.dh, state.mu_max, state.f)  # fmt: skip
        if self.fixed_bodies.any():
            state.acc[self.fixed_bodies[state.body]] = 0.0
        if self.bounding:
            self._summed_ratio(n, arrays, nbr, perm, state.material)
        for f in self.extra_rates:
            scatter_rows(perm, n, arrays[f.name].reshape(n, f.components), state.rows(f.name))
        info["mean_neighbours"] = nbr[1].shape[0] / max(n, 1)
        info["worst"] = int(perm[info["worst"]])  # back to state order
        return info
