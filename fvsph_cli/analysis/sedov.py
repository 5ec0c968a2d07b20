"""The Sedov-Taylor point blast: exact self-similar solution and metrics of a run against it.

Exact solution (ideal gas, uniform ambient density rho0, zero ambient pressure, energy E
released at a point at t = 0), in planar (dim = 1), cylindrical (2) or spherical (3) symmetry.
The shock is at R(t) = xi0 (E t^2 / rho0)^(1 / (dim + 2)). With lam = r / R, the shock speed
U = dR/dt = delta R / t (delta = 2 / (dim + 2)) and

    velocity = U f(lam),   density = rho0 g(lam),   pressure = rho0 U^2 h(lam),

the Euler equations reduce to three ODEs in lam (continuity, momentum, entropy):

    (f - lam) g' + g f' + (dim - 1) g f / lam = 0
    (f - lam) f' + h' / g + (1 - 1/delta) f = 0
    (f - lam) (h'/h - gamma g'/g) + 2 (1 - 1/delta) = 0

integrated here with `solve_ivp` (in s = ln lam, for f, ln g, ln h) from the strong-shock
(Rankine-Hugoniot) state at lam = 1, f = h = 2 / (gamma + 1), g = (gamma + 1) / (gamma - 1),
inward to lam = 1e-2; nearer the centre the asymptotic power laws f ~ lam, g ~ lam^(dim /
(gamma - 1)), h ~ const take over (inward integration is unstable there: a perturbation of f
grows like lam^-(dim - 1), so the ODEs are not pushed into the singular point). The energy
integral

    E = A_d rho0 U^2 R^dim int_0^1 (g f^2 / 2 + h / (gamma - 1)) lam^(dim - 1) dlam

(A_d = 2, 2 pi, 4 pi: E is the total energy, both sides of the plane in 1D, per unit length
in 2D) fixes xi0 = (A_d delta^2 I)^(-1 / (dim + 2)); for gamma = 5/3 in 3D, xi0 = 1.15167
(Sedov 1959; Kamm & Timmes 2007, LA-UR-07-2849). Valid for the standard (non-vacuum) family,
1 < gamma < 7 in 3D (the density vanishes only at the centre).

Metrics of a run (`sedov_metrics`): particles are binned in shells (half a spacing wide)
about the blast centre and the mean SPH density of each shell is compared with the exact
solution. The shock radius is the radius of the peak of the binned density, refined by a
parabola through the peak shell and its two neighbours. It needs neither the exact peak value
(4 rho0, which SPH at ~15 particles per radius never reaches) nor a threshold in absolute
units, and it ignores the precursor that artificial viscosity spreads ahead of the shock. Its
bias is known: a kernel of support 2h smooths the thin shocked shell (half its mass lies within
~0.06 R of the shock) into a bump whose top sits behind the shock, by ~3 % of R at 15
particles per radius; it vanishes as h -> 0. For scale the metrics also give the outer
half-height radius (where the binned density, outward of the peak, falls through
(rho_peak + rho0) / 2), biased outward by the same smoothing and by the viscous precursor, and
both estimators applied to the exact profile smoothed with the cubic-spline kernel at the
particles' h (`smoothed_density`): the difference between run and smoothed exact is the
scheme's own error beyond the kernel's resolution.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.integrate import quad, solve_ivp

from fvsph_cli.analysis.runs import initial_particles
from fvsph_cli.eos import eos_module

LAM_MIN = 1e-2  # inner end of the ODE integration; the centre's power laws beyond
_AREA = {1: 2.0, 2: 2.0 * math.pi, 3: 4.0 * math.pi}  # d(volume) = A_d r^(d-1) dr
_VOLUME = {1: 2.0, 2: math.pi, 3: 4.0 * math.pi / 3.0}  # volume of the ball = V_d R^d


class SedovSolution:
    """Exact Sedov-Taylor blast wave: `shock_radius(t)`, `profile(r, t)`."""

    def __init__(self, gamma: float, dim: int = 3, rho0: float = 1.0, E: float = 1.0):
        if dim not in (1, 2, 3):
            raise ValueError(f"dim must be 1, 2 or 3, got {dim}")
        if not 1.0 < gamma < 7.0:
            raise ValueError(f"gamma must be in (1, 7) (non-vacuum Sedov family), got {gamma}")
        if rho0 <= 0.0 or E <= 0.0:
            raise ValueError("rho0 and E must be positive")
        self.gamma, self.dim, self.rho0, self.E = float(gamma), int(dim), float(rho0), float(E)
        self.delta = 2.0 / (dim + 2.0)
        self._solve()
        self.energy_integral = self._integral(
            lambda lam: (
                (self._g(lam) * self._f(lam) ** 2 / 2.0 + self._h(lam) / (self.gamma - 1.0))
                * lam ** (self.dim - 1)
            )
        )
        self.xi0 = (_AREA[dim] * self.delta**2 * self.energy_integral) ** (-1.0 / (dim + 2.0))

    # ---- the similarity ODEs

    def _rhs(self, s: float, y: np.ndarray) -> list[float]:
        gamma, d, delta = self.gamma, self.dim, self.delta
        lam = math.exp(s)
        f, g, h = y[0], math.exp(y[1]), math.exp(y[2])
        w = f - lam
        c2 = gamma * h / g
        a = (delta - 1.0) / delta
        df = (c2 * (d - 1) * f / lam + 2.0 * a * c2 / gamma - a * f * w) / (w * w - c2)
        dlng = -(df + (d - 1) * f / lam) / w
        dlnh = gamma * dlng - 2.0 * a / w
        return [lam * df, lam * dlng, lam * dlnh]

    def _solve(self) -> None:
        gamma = self.gamma
        y0 = [
            2.0 / (gamma + 1.0),
            math.log((gamma + 1.0) / (gamma - 1.0)),
            math.log(2.0 / (gamma + 1.0)),
        ]
        sol = solve_ivp(
            self._rhs,
            (0.0, math.log(LAM_MIN)),
            y0,
            method="DOP853",
            rtol=1e-12,
            atol=1e-13,
            dense_output=True,
        )
        if not sol.success:  # pragma: no cover - the standard family integrates cleanly
            raise RuntimeError(f"Sedov ODE integration failed: {sol.message}")
        self._sol = sol.sol
        # centre power laws (f = lam / gamma, g ~ lam^(dim / (gamma - 1)), h constant),
        # matched to the integrated values at LAM_MIN
        s_end = math.log(LAM_MIN)
        self._end = (s_end, sol.sol(s_end), self.dim / (gamma - 1.0))

    def _state(self, lam: np.ndarray) -> np.ndarray:
        """(3, n): f, ln g, ln h at lam in (0, 1]."""
        lam = np.atleast_1d(np.asarray(lam, dtype=float))
        s = np.log(np.clip(lam, 1e-300, 1.0))
        s_end, y_end, g_exponent = self._end
        out = np.empty((3, lam.size))
        inner = s < s_end
        if (~inner).any():
            out[:, ~inner] = self._sol(s[~inner])
        if inner.any():
            ds = s[inner] - s_end
            out[0, inner] = y_end[0] * np.exp(ds)  # f proportional to lam
            out[1, inner] = y_end[1] + g_exponent * ds
            out[2, inner] = y_end[2]
        return out

    def _f(self, lam):
        return self._state(lam)[0]

    def _g(self, lam):
        return np.exp(self._state(lam)[1])

    def _h(self, lam):
        return np.exp(self._state(lam)[2])

    @staticmethod
    def _integral(fn) -> float:
        # the integrands vanish at the centre; split where the profiles are steepest
        total = 0.0
        for a, b in ((0.0, 0.5), (0.5, 0.9), (0.9, 0.99), (0.99, 1.0)):
            val, _ = quad(lambda x: float(fn(x)[0]), a, b, limit=200, epsabs=1e-13, epsrel=1e-11)
            total += val
        return total

    # ---- public

    @property
    def shock_density(self) -> float:
        """Density just behind the shock, (gamma + 1) / (gamma - 1) rho0."""
        return self.rho0 * (self.gamma + 1.0) / (self.gamma - 1.0)

    def shock_radius(self, t):
        """R(t) = xi0 (E t^2 / rho0)^(1 / (dim + 2)), m."""
        return self.xi0 * (self.E * np.asarray(t, dtype=float) ** 2 / self.rho0) ** (
            1.0 / (self.dim + 2.0)
        )

    def shock_speed(self, t):
        return self.delta * self.shock_radius(t) / np.asarray(t, dtype=float)

    def profile(self, r, t: float) -> dict:
        """Exact fields at radii r (m) and time t > 0 (s): rho (kg/m^3), u (radial velocity,
        m/s; the name exact solutions use in `analysis`), p (Pa) and e (specific internal
        energy, J/kg; inf at the centre, 0 outside). Ambient (rho0, 0, 0) beyond the shock."""
        r = np.abs(np.atleast_1d(np.asarray(r, dtype=float)))
        if t <= 0.0:
            raise ValueError("profile needs t > 0")
        big_r = float(self.shock_radius(t))
        speed = self.delta * big_r / t
        rho = np.full(r.shape, self.rho0)
        vel = np.zeros(r.shape)
        p = np.zeros(r.shape)
        inside = r < big_r
        if inside.any():
            f, lng, lnh = self._state(r[inside] / big_r)
            rho[inside] = self.rho0 * np.exp(lng)
            vel[inside] = speed * f
            p[inside] = self.rho0 * speed**2 * np.exp(lnh)
        with np.errstate(divide="ignore", invalid="ignore"):
            e = np.where(rho > 0.0, p / ((self.gamma - 1.0) * rho), np.inf)
        return {"rho": rho, "u": vel, "p": p, "e": e}

    def lagrangian_radius(self, r0, t: float, samples: int = 20001) -> np.ndarray:
        """Where the exact flow has carried the gas that sat at radius r0 at t = 0 (m): the
        radius r at which the mass inside equals the ambient mass inside r0, rho0 V(r0)
        (mass coordinate; r0 itself beyond the shock). The density profile integrated on a
        grid in lam and normalised to its exact total (rho0 V(R) inside the shock)."""
        r0 = np.atleast_1d(np.asarray(r0, dtype=float))
        big_r = float(self.shock_radius(t))
        lam = np.linspace(0.0, 1.0, samples)
        g = np.zeros(samples)
        g[1:] = np.exp(self._state(lam[1:])[1])
        density = g * lam ** (self.dim - 1)
        mass = np.concatenate([[0.0], np.cumsum(0.5 * (density[1:] + density[:-1]))])
        mass /= mass[-1]  # (lam0)^dim of the gas now at lam
        inside = r0 < big_r
        out = r0.copy()
        out[inside] = big_r * np.interp((r0[inside] / big_r) ** self.dim, mass, lam)
        return out

    def shell_mean_density(self, edges: np.ndarray, t: float, samples: int = 64) -> np.ndarray:
        """Volume-weighted mean of the exact density over each shell [edges[k], edges[k+1])."""
        edges = np.asarray(edges, dtype=float)
        out = np.empty(edges.size - 1)
        for k in range(edges.size - 1):
            lo, hi = edges[k], edges[k + 1]
            r = lo + (np.arange(samples) + 0.5) * (hi - lo) / samples
            w = r ** (self.dim - 1)
            out[k] = (self.profile(r, t)["rho"] * w).sum() / w.sum()
        return out


# --------------------------------------------------------------------------- run metrics


@dataclass(frozen=True)
class SedovSetup:
    solution: SedovSolution
    centre: np.ndarray  # (3,) m
    energy_total: float  # J, of the whole (unfolded) problem
    spacing: float  # m, initial particle spacing
    symmetry: tuple[str, ...]
    dimension: int = 3  # of the case's coordinates (the blast's own is solution.dim)


# the blast's symmetry in each curvilinear geometry: a blast on the axis of r-z is spherical
BLAST_DIMENSION = {"axisymmetric": 3, "spherical": 3, "cylindrical": 2}
AXIS_KERNELS = 2.0  # "near the axis": within two kernel supports (4 h) of it, in r-z
AXIS_BAND = (0.5, 0.85)  # the shells (in units of R) where the axis is compared
AXIS_BIN = 2.0  # their width, in initial spacings
# the gas the shock swept last (initial radius 0.8-0.98 R): the dense shell, 0.94-0.995 R now
SHELL_BAND = (0.8, 0.98)
SECTOR_DEGREES = 15.0  # r-z: the shell's position by sectors of this angle from the axis


def sedov_setup(case: dict) -> SedovSetup:
    """The blast a case poses: one ideal-gas body (uniform density), one deposit.

    With k symmetry planes the deposit must sit on every one of them (they all pass through
    the origin); the whole blast then holds 2^k times the deposited energy (see sources.py).
    """
    deposits = case.get("deposits", [])
    if len(deposits) != 1:
        raise ValueError("Sedov analysis needs exactly one [[deposits]] entry")
    materials = {case["bodies"][k]["material"] for k in range(len(case["bodies"]))}
    rhos = {float(b["rho"]) for b in case["bodies"]}
    if len(materials) != 1 or len(rhos) != 1:
        raise ValueError("Sedov analysis needs one ideal-gas material at one density")
    mat = case["materials"][materials.pop()]
    form = eos_module(mat["eos"]).stiffened_form(mat)  # an ideal gas: (gamma, p_inf = 0)
    if form is None or form[1] != 0.0:
        raise ValueError("Sedov analysis needs an ideal-gas material")
    dim = int(case["domain"]["dimension"])
    geometry = case["domain"].get("geometry", "cartesian")
    symmetry = tuple(case["domain"]["symmetry"])
    centre = np.zeros(3)
    centre[:dim] = deposits[0]["position"]
    if geometry != "cartesian" and centre[0] != 0.0:
        raise ValueError(f"in {geometry} geometry the deposit must lie on the axis (r = 0)")
    for axis in symmetry:
        if centre["xyz".index(axis)] != 0.0:
            raise ValueError(f"the deposit must lie on the symmetry plane {axis} = 0")
    energy = float(deposits[0]["energy"]) * 2 ** len(symmetry)
    spacing = float(min(b["spacing"] for b in case["bodies"]))
    return SedovSetup(
        SedovSolution(float(mat["gamma"]), BLAST_DIMENSION.get(geometry, dim), rhos.pop(), energy),
        centre,
        energy,
        spacing,
        symmetry,
        dim,
    )


def shell_profile(
    r: np.ndarray, rho: np.ndarray, width: float, r_max: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(edges, mean density per shell, count per shell) of particles binned in radius."""
    n_bins = max(1, int(math.ceil(r_max / width)))
    edges = np.arange(n_bins + 1) * width
    k = np.floor(r / width).astype(np.int64)
    ok = k < n_bins
    count = np.bincount(k[ok], minlength=n_bins)
    total = np.bincount(k[ok], weights=rho[ok], minlength=n_bins)
    mean = np.full(n_bins, np.nan)
    mean[count > 0] = total[count > 0] / count[count > 0]
    return edges, mean, count


def _parabola_peak(c: np.ndarray, m: np.ndarray, k: int) -> float:
    """Abscissa of the vertex of the parabola through points k-1, k, k+1 (equal spacing)."""
    if k == 0 or k == len(m) - 1:
        return float(c[k])
    y0, y1, y2 = m[k - 1], m[k], m[k + 1]
    curv = y0 - 2.0 * y1 + y2
    if curv >= 0.0:
        return float(c[k])
    offset = 0.5 * (y0 - y2) / curv
    return float(c[k] + np.clip(offset, -0.5, 0.5) * (c[k + 1] - c[k]))


def shock_from_profile(centres: np.ndarray, mean: np.ndarray, rho0: float) -> dict:
    """Shock estimates from a binned radial density profile (see the module docstring):
    `peak` (radius of the maximum, parabola-refined), `outer` (outer half-height crossing,
    nan if the profile does not fall below it) and `peak_density`."""
    good = np.isfinite(mean)
    c, m = centres[good], mean[good]
    k_peak = int(np.argmax(m))
    peak = float(m[k_peak])
    half = 0.5 * (peak + rho0)
    outer = np.nonzero(m[k_peak:] < half)[0]
    radius = float("nan")
    if outer.size:
        k = k_peak + int(outer[0])  # first shell beyond the peak below half height
        r0, r1, m0, m1 = c[k - 1], c[k], m[k - 1], m[k]
        radius = float(r0 + (m0 - half) / (m0 - m1) * (r1 - r0))
    return {"peak": _parabola_peak(c, m, k_peak), "outer": radius, "peak_density": peak}


def _spline_shell_integral(s: np.ndarray, h: float) -> np.ndarray:
    """G(s) = int_0^s W(sigma, h) sigma d(sigma) for the 3D cubic spline."""
    q = np.minimum(np.asarray(s, dtype=float) / h, 2.0)
    inner = q * q / 2.0 - 0.375 * q**4 + 0.15 * q**5
    outer = 0.25 * (4.0 * q**2 - 4.0 * q**3 + 1.5 * q**4 - 0.2 * q**5) - 0.05
    return np.where(q < 1.0, inner, outer) / (math.pi * h)


def smoothed_density(
    sol: SedovSolution, r: np.ndarray, t: float, h: float, samples: int = 4000
) -> np.ndarray:
    """The exact density convolved with the 3D cubic-spline kernel W(., h) (3D only): what an
    SPH density estimate of the exact flow at smoothing length h would give, at radii r > 0.

    rho_s(r) = int rho(r') (2 pi r' / r) [G(r + r') - G(|r - r'|)] dr', the kernel averaged
    over the sphere of radius r' (G as in `_spline_shell_integral`)."""
    if sol.dim != 3:
        raise ValueError("smoothed_density is for the spherical (3D) blast")
    r = np.atleast_1d(np.asarray(r, dtype=float))
    big_r = float(sol.shock_radius(t))
    top = r.max() + 2.0 * h
    # fine midpoint grid, with a node exactly at the shock so the jump is not smeared
    n_in = int(samples * min(big_r, top) / top) + 1
    grids = [(np.arange(n_in) + 0.5) * min(big_r, top) / n_in]
    if top > big_r:
        n_out = max(samples - n_in, 1)
        grids.append(big_r + (np.arange(n_out) + 0.5) * (top - big_r) / n_out)
    rp = np.concatenate(grids)
    dr = np.diff(np.concatenate([[0.0], 0.5 * (rp[1:] + rp[:-1]), [top]]))
    rho = sol.profile(rp, t)["rho"]
    diff = _spline_shell_integral(r[:, None] + rp[None, :], h) - _spline_shell_integral(
        np.abs(r[:, None] - rp[None, :]), h
    )
    out = (rho * dr * 2.0 * math.pi * rp)[None, :] * diff / r[:, None]
    return out.sum(axis=1)


def sedov_metrics(snapshot: dict, case: dict, bin_width: float | None = None) -> dict:
    """Shock radius (peak of the binned density) and its error against the exact R(t), the
    outer half-height radius, the same estimators on the kernel-smoothed exact profile (3D),
    and L1 errors of the binned density.

    bin_width defaults to half the initial spacing. L1 = sum_k |rho_k - rho_ref,k| V_k /
    sum_k V_k over the shells out to 1.25 R(t), V_k the shell volume, rho_ref the exact shell
    mean (`l1_density`) or the smoothed exact profile (`l1_density_smoothed`).
    """
    setup = sedov_setup(case)
    sol = setup.solution
    t = float(snapshot["time"])
    if t <= 0.0:
        raise ValueError("Sedov metrics need a snapshot at t > 0")
    dim = sol.dim
    x = snapshot["position"][:, : setup.dimension] - setup.centre[: setup.dimension]
    r = np.sqrt((x**2).sum(axis=1))  # the blast's radius (r-z: from the axis point)
    width = bin_width or 0.5 * setup.spacing
    r_exact = float(sol.shock_radius(t))
    edges, mean, count = shell_profile(r, snapshot["density"], width, 1.25 * r_exact)
    centres = 0.5 * (edges[:-1] + edges[1:])
    est = shock_from_profile(centres, mean, sol.rho0)
    good = np.isfinite(mean)
    vol = edges[1:] ** dim - edges[:-1] ** dim

    def l1(ref: np.ndarray) -> float:
        return float((np.abs(mean - ref)[good] * vol[good]).sum() / vol[good].sum())

    out = {
        "time": t,
        "energy_total": setup.energy_total,
        "gamma": sol.gamma,
        "xi0": sol.xi0,
        "spacing": setup.spacing,
        "shock_radius_exact": r_exact,
        "shock_radius": est["peak"],
        "shock_radius_error": (est["peak"] - r_exact) / r_exact,
        "shock_radius_error_spacings": (est["peak"] - r_exact) / setup.spacing,
        "shock_radius_outer": est["outer"],
        "shock_radius_outer_error": (est["outer"] - r_exact) / r_exact,
        "peak_density": est["peak_density"],
        "peak_density_exact": sol.shock_density,
        "l1_density": l1(sol.shell_mean_density(edges, t)),
        "bin_width": width,
        "n_particles": int(r.shape[0]),
        "n_in_profile": int(count.sum()),
    }
    if "id" in snapshot:
        out.update(_positions(snapshot, case, setup, r, t))
    if setup.dimension == 2 and dim == 3:  # r-z: the particles within 4 h of the axis
        out.update(_axis_profile(snapshot, setup, r, r_exact))
    if dim == 3 and setup.dimension == 3:
        shell = np.abs(r - est["peak"]) < 2.0 * width
        h = float(np.median(snapshot["smoothing_length"][shell]))
        smooth = smoothed_density(sol, centres, t, h)
        est_s = shock_from_profile(centres, smooth, sol.rho0)
        out.update(
            h_at_shock=h,
            shock_radius_smoothed_exact=est_s["peak"],
            shock_radius_outer_smoothed_exact=est_s["outer"],
            peak_density_smoothed_exact=est_s["peak_density"],
            l1_density_smoothed=l1(smooth),
        )
    out["l1_density_relative"] = out["l1_density"] / sol.rho0
    return out


def _angle_from_axis(x: np.ndarray, setup: SedovSetup) -> np.ndarray:
    """r-z: each ring's angle from the axis seen from the blast's centre, degrees (0 on the
    axis, 90 on the plane z = centre)."""
    return np.degrees(np.arctan2(x[:, 0], np.abs(x[:, 1] - setup.centre[1])))


def _positions(snapshot: dict, case: dict, setup: SedovSetup, r: np.ndarray, t: float) -> dict:
    """Where the particles are against where the exact flow carries the gas they started in
    (`SedovSolution.lagrangian_radius`), free of the density estimate and of the binning:
    the mass-weighted mean of r / r_exact - 1 over the gas the shock swept last (initial
    radius in SHELL_BAND R: the dense shell), and in r-z by sectors from the axis (the worst
    one) and for the particles within 4 h of the axis now between AXIS_BAND R (against those
    at 20-70 degrees)."""
    sol = setup.solution
    big_r = float(sol.shock_radius(t))
    x0 = initial_particles(case)[0][snapshot["id"]][:, : setup.dimension]
    r0 = np.sqrt(((x0 - setup.centre[: setup.dimension]) ** 2).sum(axis=1))
    moved = r / np.maximum(sol.lagrangian_radius(r0, t), 1e-300) - 1.0
    m = snapshot["mass"]

    def mean(sel: np.ndarray) -> float:
        return float((m[sel] * moved[sel]).sum() / m[sel].sum()) if sel.any() else float("nan")

    shell = (r0 >= SHELL_BAND[0] * big_r) & (r0 < SHELL_BAND[1] * big_r)
    out = {"shell_position_error": mean(shell)}
    if not (setup.dimension == 2 and sol.dim == 3):
        return out
    x = snapshot["position"]
    angle = _angle_from_axis(x, setup)
    starts = np.arange(0.0, 90.0, SECTOR_DEGREES)
    top = np.append(starts[1:], np.inf)  # the last sector holds the plane z = 0 (90 degrees)
    sectors = np.array([mean(shell & (angle >= a) & (angle < b))
                        for a, b in zip(starts, top, strict=True)])  # fmt: skip
    known = np.isfinite(sectors)  # (none where the run ended before the shock swept a shell)
    worst = int(np.argmax(np.where(known, np.abs(sectors), -1.0)))
    band = (r > AXIS_BAND[0] * big_r) & (r < AXIS_BAND[1] * big_r)
    near = band & (x[:, 0] < AXIS_KERNELS * 2.0 * snapshot["smoothing_length"])
    off = band & (angle > 20.0) & (angle < 70.0)
    return out | {
        "shell_position_error_worst_sector": float(sectors[worst]) if known.any() else np.nan,
        "shell_position_error_sector_deg": float(starts[worst]) if known.any() else np.nan,
        "axis_position_error": mean(near),
        "off_axis_position_error": mean(off),
    }


def _axis_profile(snapshot: dict, setup: SedovSetup, r: np.ndarray, r_exact: float) -> dict:
    """A blast in r-z against its axis. The particles within AXIS_KERNELS supports (2 h
    each) of the axis, binned by the blast's radius r, against those seen from the centre at
    20-70 degrees from the axis (`off_axis`: the same scheme away from the axis and from the
    plane z = 0, both of which are lattice rows) and against the exact shell mean, over the
    shells (AXIS_BIN spacings wide) between AXIS_BAND[0] R and AXIS_BAND[1] R (behind the
    shock, where the profile is resolved and not vanishing): the mass-weighted mean relative
    deviation of each, sum |a - b| V / sum b V (a spike or hole on the axis shows in both;
    against the exact profile it holds the kernel's smoothing too), and the largest of axis
    against off-axis."""
    sol = setup.solution
    x, rho = snapshot["position"], snapshot["density"]
    near = x[:, 0] < AXIS_KERNELS * 2.0 * snapshot["smoothing_length"]
    angle = _angle_from_axis(x, setup)
    off = (angle > 20.0) & (angle < 70.0)
    width = AXIS_BIN * setup.spacing  # a few axis particles per shell at least
    edges, axis_mean, _ = shell_profile(r[near], rho[near], width, 1.25 * r_exact)
    _, off_mean, _ = shell_profile(r[off], rho[off], width, 1.25 * r_exact)
    centres = 0.5 * (edges[:-1] + edges[1:])
    exact = sol.shell_mean_density(edges, float(snapshot["time"]))
    band = (centres > AXIS_BAND[0] * r_exact) & (centres < AXIS_BAND[1] * r_exact)
    band &= np.isfinite(axis_mean) & np.isfinite(off_mean)
    if not band.any():
        return {}
    volume = (edges[1:] ** 3 - edges[:-1] ** 3)[band]

    def l1(a: np.ndarray, b: np.ndarray) -> float:  # sum |a - b| V / sum b V over the band
        return float((np.abs(a[band] - b[band]) * volume).sum() / (b[band] * volume).sum())

    return {
        "axis_particles": int(near.sum()),
        "axis_vs_off_axis": l1(axis_mean, off_mean),
        "axis_vs_off_axis_max": float(np.max(np.abs(axis_mean[band] / off_mean[band] - 1.0))),
        "axis_vs_exact": l1(axis_mean, exact),
        "off_axis_vs_exact": l1(off_mean, exact),
    }
