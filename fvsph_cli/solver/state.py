"""The particle state: a struct of flat arrays, built from a resolved case."""

from dataclasses import dataclass, field

import numpy as np

from fvsph_cli.burn import DET_PLANE, DET_POINT, lighting_times
from fvsph_cli.eos import COL_D, EOS_JWL, material_row, update_eos
from fvsph_cli.geometry import fill_body
from fvsph_cli.sources import apply_deposits


@dataclass
class State:
    dim: int
    x: np.ndarray  # (N, 3) m, zero-padded beyond dim
    v: np.ndarray  # (N, 3) m/s
    rho: np.ndarray  # kg/m^3
    u: np.ndarray  # J/kg, specific internal energy
    h: np.ndarray  # m
    m: np.ndarray  # kg
    lam: np.ndarray  # burn fraction
    t_light: np.ndarray  # s, +inf for inert material
    ramp_time: np.ndarray  # s, burn-fraction ramp duration
    material: np.ndarray  # int64 row of the material table
    ids: np.ndarray  # int64, stable particle ids
    body: np.ndarray  # int64, index of the [[bodies]] entry each particle came from
    spacing: np.ndarray  # m, initial lattice spacing of each particle
    material_table: np.ndarray  # (n_materials, N_COLS)
    material_names: list[str]
    rho0: np.ndarray = field(default=None)  # kg/m^3, initial density
    rho_cj: np.ndarray = field(default=None)  # kg/m^3, JWL CJ density of the material (0 inert)
    h_initial: np.ndarray = field(default=None)  # m, for detecting a collapsing h
    p: np.ndarray = field(default=None)
    cs: np.ndarray = field(default=None)
    f: np.ndarray = field(default=None)  # fvsph correction factor (1 for standard)
    acc: np.ndarray = field(default=None)
    drho: np.ndarray = field(default=None)
    du: np.ndarray = field(default=None)
    dh: np.ndarray = field(default=None)
    mu_max: np.ndarray = field(default=None)
    t: float = 0.0
    step: int = 0

    @property
    def n(self) -> int:
        return self.rho.shape[0]

    def update_eos(self) -> None:
        update_eos(self.material_table, self.material, self.rho, self.u, self.lam, self.p, self.cs)

    def total_mass(self) -> float:
        return float(self.m.sum())

    def kinetic_energy(self) -> float:
        return float(0.5 * (self.m * (self.v**2).sum(axis=1)).sum())

    def internal_energy(self) -> float:
        return float((self.m * self.u).sum())

    def momentum(self) -> np.ndarray:
        return (self.m[:, None] * self.v).sum(axis=0)


def _detonator_arrays(case: dict) -> tuple[np.ndarray, ...]:
    dets = case.get("detonators", [])
    kind = np.array([DET_POINT if d["kind"] == "point" else DET_PLANE for d in dets], np.int64)
    pos = np.zeros((len(dets), 3))
    normal = np.zeros((len(dets), 3))
    time = np.zeros(len(dets))
    for k, d in enumerate(dets):
        pos[k, : len(d["position"])] = d["position"]
        if d["kind"] == "plane":
            normal[k, : len(d["normal"])] = d["normal"]
        time[k] = d["time"]
    return kind, pos, normal, time


def _cj_density(mat: dict) -> float:
    if mat["eos"] != "jwl":
        return 0.0
    from fvsph_cli.analysis.cj import JWL, cj_jwl

    return cj_jwl(JWL.from_case(mat)).rho


def build_state(case: dict) -> State:
    """Fill every body with particles, set their initial state and lighting times."""
    dim = case["domain"]["dimension"]
    names = list(case["materials"])
    table = np.array([material_row(case["materials"][nm]) for nm in names])
    parts = {k: [] for k in ("x", "v", "rho", "u", "m", "mat", "spacing", "body")}
    for k_body, body in enumerate(case["bodies"]):
        filled = fill_body(body, dim, case["domain"]["symmetry"])
        pts, spacing = filled.points, filled.spacing
        n = pts.shape[0]
        vel = np.zeros((n, 3))
        vel[:, :dim] = body["v"]
        parts["x"].append(pts)
        parts["v"].append(vel)
        parts["rho"].append(np.full(n, body["rho"]))
        parts["u"].append(np.full(n, body["u"]))
        parts["m"].append(np.full(n, body["rho"] * filled.particle_volume))
        parts["mat"].append(np.full(n, names.index(body["material"]), np.int64))
        parts["spacing"].append(np.full(n, spacing))
        parts["body"].append(np.full(n, k_body, np.int64))
    x = np.concatenate(parts["x"])
    n = x.shape[0]
    material = np.concatenate(parts["mat"])
    spacing = np.concatenate(parts["spacing"])
    explosive = (table[material, 0] == EOS_JWL).astype(np.int64)
    det_speed = np.where(explosive == 1, table[material, COL_D], 1.0)
    t_light = np.empty(n)
    lighting_times(x, explosive, det_speed, *_detonator_arrays(case), t_light)
    state = State(
        dim=dim,
        x=x,
        v=np.concatenate(parts["v"]),
        rho=np.concatenate(parts["rho"]),
        u=np.concatenate(parts["u"]),
        h=case["solver"]["h_factor"] * spacing,
        m=np.concatenate(parts["m"]),
        lam=np.where(explosive == 1, 0.0, 1.0),
        t_light=t_light,
        ramp_time=case["burn"]["ramp"] * spacing / det_speed,
        material=material,
        ids=np.arange(n, dtype=np.int64),
        body=np.concatenate(parts["body"]),
        spacing=spacing,
        material_table=table,
        material_names=names,
    )
    for name in ("p", "cs", "drho", "du", "dh", "mu_max"):
        setattr(state, name, np.zeros(n))
    state.f = np.ones(n)
    state.rho0 = state.rho.copy()
    state.h_initial = state.h.copy()
    cj_rho = [_cj_density(case["materials"][nm]) for nm in names]
    state.rho_cj = np.array(cj_rho)[material]
    state.acc = np.zeros((n, 3))
    apply_deposits(state, case)
    return state
