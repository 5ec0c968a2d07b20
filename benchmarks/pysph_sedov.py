"""PySPH side of `make bench PYSPH=1`: its grad-h gas-dynamics scheme (tsph) on a 3D Sedov blast.

    .venv-pysph/bin/python benchmarks/pysph_sedov.py [--n 75000] [--s1 10] [--s2 40]

Runs in .venv-pysph (pip install pysph==1.0b2), not in the fvsph environment. The problem
matches cases/sedov_3d.toml on the whole cube: a cubic lattice of round(n^(1/3))^3 particles
in the unit cube, rho = 1, p = 1e-6, gamma = 5/3, E = 1 spread evenly (by mass) over the
particles within one kernel support (2 h0) of the centre, no periodic boundaries. The scheme
is TSPHScheme (pysph.sph.gas_dynamics.tsph, Hopkins' grad-h density-energy SPH) as set up in
PySPH's examples/gas_dynamics/sedov.py, but with the cubic spline kernel (support 2 h) and
hfact = 1.2 so that there are about 57 neighbours, as in fvsph (its default kernel is a
Gaussian of support 3 h), and a fixed time step (0.3 h0 / c of the hot centre).

Runs with --openmp and OMP_NUM_THREADS=2. The seconds per step are marginal: the wall time
between the end of step S1 and the end of step S2 of one run, divided by S2 - S1, which is
the time of a run of S2 steps minus that of a run of S1 steps without running twice; the
set-up, the code generation and compilation, and the initial acceleration are left out.
Prints one JSON line (the last line of stdout).
"""

import os

os.environ["OMP_NUM_THREADS"] = "2"  # before PySPH's OpenMP extension modules load

import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402
from cyarray.api import UIntArray  # noqa: E402
from pysph.base.kernels import CubicSpline  # noqa: E402
from pysph.base.linked_list_nnps import LinkedListNNPS  # noqa: E402
from pysph.base.utils import get_particle_array as gpa  # noqa: E402
from pysph.solver.application import Application  # noqa: E402
from pysph.sph.gas_dynamics.tsph import TSPHScheme  # noqa: E402

DIM = 3
GAMMA = 5.0 / 3.0
HFACT = 1.2
CFL = 0.3
P0 = 1e-6
E_BLAST = 1.0


class Sedov3D(Application):
    def __init__(self, n, steps, **kw):
        self.n_target = n
        self.steps = steps
        self.step_end = []  # perf_counter() at the end of each step
        super().__init__(**kw)

    def create_particles(self):
        nside = max(2, round(self.n_target ** (1.0 / 3.0)))
        dx = 1.0 / nside
        c = (np.arange(nside) + 0.5) * dx - 0.5  # the unit cube [-0.5, 0.5]^3
        x, y, z = (a.ravel() for a in np.meshgrid(c, c, c, indexing="ij"))
        n = x.size
        rho = np.ones(n)
        m = rho * dx**DIM
        h = HFACT * dx * np.ones(n)
        e = P0 / ((GAMMA - 1.0) * rho)
        r = np.sqrt(x * x + y * y + z * z)
        hot = r < 2.0 * h
        e[hot] += E_BLAST / m[hot].sum()
        p = (GAMMA - 1.0) * rho * e

        fluid = gpa(name="fluid", x=x, y=y, z=z, rho=rho, p=p, e=e, h=h, m=m)
        self.scheme.setup_properties([fluid])
        fluid.h0[:] = h  # the h-iteration tolerance is relative to h0
        cs_hot = np.sqrt(GAMMA * (GAMMA - 1.0) * e.max())
        self.dt_fixed = CFL * h.min() / cs_hot
        self.dx = dx
        return [fluid]

    def create_scheme(self):
        return TSPHScheme(fluids=["fluid"], solids=[], dim=DIM, gamma=GAMMA, hfact=HFACT)

    def configure_scheme(self):
        # dt is set in post-setup (it needs the particles); a placeholder here
        self.scheme.configure_solver(
            kernel=CubicSpline(dim=DIM), dt=1e-5, tf=1e30, adaptive_timestep=False, pfreq=10**9
        )

    def post_step(self, solver):
        self.step_end.append(time.perf_counter())


def mean_neighbours(pa) -> float:
    """Mean neighbours (self included) within 2 max(h_i, h_j), PySPH's own neighbour search."""
    nnps = LinkedListNNPS(dim=DIM, particles=[pa], radius_scale=2.0)
    nbrs = UIntArray()
    n = pa.get_number_of_particles()
    total = 0
    for i in range(n):
        nnps.get_nearest_particles(0, 0, i, nbrs)
        total += nbrs.length
    return total / n


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=75000, help="about this many particles")
    ap.add_argument("--s1", type=int, default=10, help="steps left out of the timing")
    ap.add_argument("--s2", type=int, default=40, help="steps in all")
    args = ap.parse_args()
    if not 0 < args.s1 < args.s2:
        sys.exit("need 0 < s1 < s2")

    with tempfile.TemporaryDirectory(prefix="pysph_sedov_") as out:
        app = Sedov3D(args.n, args.s2, fname="pysph_sedov", output_dir=out)
        argv = ["--openmp", "--disable-output", "-q", "--max-steps", str(args.s2)]
        t0 = time.perf_counter()
        # PySPH prints progress to stdout: send it to stderr so the JSON line is alone on stdout
        real_stdout = sys.stdout
        sys.stdout = sys.stderr
        try:
            app.setup(argv)
            app.solver.set_time_step(app.dt_fixed)
            app.solve()
        finally:
            sys.stdout = real_stdout
        wall = time.perf_counter() - t0
        pa = app.particles[0]
        n = pa.get_number_of_particles()
        steps = len(app.step_end)
        if steps < args.s2:
            sys.exit(f"PySPH ran {steps} steps, not {args.s2}")
        sps = (app.step_end[args.s2 - 1] - app.step_end[args.s1 - 1]) / (args.s2 - args.s1)
        finite = bool(np.all(np.isfinite(pa.rho)) and np.all(np.isfinite(pa.e)))
        try:
            nb = round(mean_neighbours(pa), 2) if finite else None
        except Exception as exc:  # only a diagnostic: keep the timing
            print(f"mean neighbours failed: {exc!r}", file=sys.stderr)
            nb = None

    print(
        json.dumps(
            {
                "code": "pysph",
                "scheme": "tsph",
                "n_particles": n,
                "steps": args.s2,
                "timed_steps": args.s2 - args.s1,
                "dt": app.dt_fixed,
                "seconds_per_step": sps,
                "particle_steps_per_s": n / sps,
                "mean_neighbours": nb,
                "threads": int(os.environ["OMP_NUM_THREADS"]),
                "wall_s": round(wall, 1),
                "finite": finite,
            }
        )
    )


if __name__ == "__main__":
    main()
