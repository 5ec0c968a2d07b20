"""Error norms of a 1D shock tube of an ideal or stiffened gas (two bodies meeting at a
diaphragm) against the exact Riemann solution, or of one ideal-gas body's free expansion into
vacuum (its right end,
against the exact rarefaction into vacuum; the window runs from half the body's length left of
its end up to where the exact fan's density is 13 % of the initial one, x1 + c0 t at
gamma = 1.4: the thin tip ahead, which no kernel resolves, is left out).

L1 norm (a volume-weighted mean absolute error over a window that the end rarefactions of a
finite tube have not reached): L1_q = sum_i |q_i - q_exact(x_i)| V_i / sum_i V_i, with V_i the
length of line a particle covers (half the distance between its neighbours in x). Geometric
volumes, not m_i/rho_i, so that a particle whose density has collapsed does not dominate.
"""

from dataclasses import dataclass

import numpy as np

from fvsph_cli.analysis.riemann import exact_riemann, exact_vacuum
from fvsph_cli.eos import eos_module


@dataclass(frozen=True)
class TubeSetup:
    left: tuple[float, float, float]  # rho, u, p
    right: tuple[float, float, float] | None  # None: vacuum
    gamma: float
    x0: float  # diaphragm (or the gas's free end), m
    window: tuple[float, float]  # where the norms are taken (vacuum: the right end grows)
    p_inf: float = 0.0  # stiffened gas: p = (gamma - 1) rho e - gamma p_inf

    def window_at(self, t: float) -> tuple[float, float]:
        if self.right is not None:
            return self.window
        rho, u, p = self.left
        return self.window[0], self.x0 + (u + (self.gamma * p / rho) ** 0.5) * t


def tube_setup(case: dict, window: tuple[float, float] | None = None) -> TubeSetup:
    """The Riemann problem posed by a 1D case of two bodies of one ideal or stiffened gas side
    by side, or by one ideal-gas body with vacuum on its right."""
    bodies = sorted(case["bodies"], key=lambda b: b["shape"]["x0"])
    if case["domain"]["dimension"] != 1 or len(bodies) not in (1, 2):
        raise ValueError("shock-tube analysis needs a 1D case of one or two bodies")
    mats = [case["materials"][b["material"]] for b in bodies]
    forms = {eos_module(m["eos"]).stiffened_form(m) for m in mats}
    if None in forms or len(forms) != 1:
        raise ValueError("shock-tube analysis needs bodies of one ideal or stiffened gas")
    gamma, p_inf = forms.pop()
    if len(bodies) == 1:
        if p_inf != 0.0:
            raise ValueError("expansion into vacuum needs an ideal gas")
        shape, body = bodies[0]["shape"], bodies[0]
        lo = shape["x1"] - 0.5 * (shape["x1"] - shape["x0"])
        left = (body["rho"], body["v"][0], body["p"])
        return TubeSetup(left, None, gamma, float(shape["x1"]), (lo, lo))
    left, right = ((b["rho"], b["v"][0], b["p"]) for b in bodies)
    x0 = bodies[0]["shape"]["x1"]
    if window is None:
        # half the shorter of the two chambers on each side of the diaphragm
        half = 0.5 * min(x0 - bodies[0]["shape"]["x0"], bodies[1]["shape"]["x1"] - x0)
        window = (x0 - half, x0 + half)
    return TubeSetup(tuple(left), tuple(right), gamma, float(x0), window, p_inf)


def exact_tube(setup: TubeSetup, x: np.ndarray, t: float) -> dict[str, np.ndarray]:
    """The exact solution of the setup's problem (Riemann or expansion into vacuum)."""
    if setup.right is None:
        return exact_vacuum(*setup.left, setup.gamma, x, t, setup.x0)
    return exact_riemann(*setup.left, *setup.right, setup.gamma, x, t, setup.x0, setup.p_inf)


def line_volumes(x: np.ndarray) -> np.ndarray:
    """Length of line each particle covers: half the gap to each neighbour in sorted order."""
    order = np.argsort(x)
    xs = x[order]
    gaps = np.diff(xs)
    covered = np.empty_like(xs)
    covered[1:-1] = 0.5 * (gaps[:-1] + gaps[1:])
    covered[0], covered[-1] = gaps[0], gaps[-1]
    out = np.empty_like(x)
    out[order] = covered
    return out


def tube_errors(snap: dict, setup: TubeSetup) -> dict:
    """L1 errors of density, velocity and pressure at the snapshot's time."""
    x, t = snap["position"][:, 0], snap["time"]
    lo, hi = setup.window_at(t)
    inside = (x >= lo) & (x <= hi)
    ex = exact_tube(setup, x[inside], t)
    vol = line_volumes(x)[inside]
    fields = {
        "density": (snap["density"][inside], ex["rho"]),
        "velocity": (snap["velocity"][inside, 0], ex["u"]),
        "pressure": (snap["pressure"][inside], ex["p"]),
    }
    out = {"time": snap["time"], "n_in_window": int(inside.sum())}
    for name, (q, qe) in fields.items():
        out[f"l1_{name}"] = float((np.abs(q - qe) * vol).sum() / vol.sum())
    return out
