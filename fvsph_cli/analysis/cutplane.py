"""Cut planes through 2D and 3D runs: the seed's Figs. 4-6 (density, pressure and velocity
arrows in a plane through the charge axis), and the maxima a shaped charge is judged by."""

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from fvsph_cli.analysis.runs import load_run  # noqa: E402

AXES = {"x": 0, "y": 1, "z": 2}


def section(snap: dict, case: dict, spacing: float) -> dict:
    """Particles of a plane through the axis, in plot coordinates (horizontal, vertical).

    3D: the plane y = 0 (particles with |y| < spacing), charge axis z vertical; 2D: the whole
    plane, y vertical. Mirror planes of domain.symmetry are unfolded so the section is whole.
    """
    dim = case["domain"]["dimension"]
    x, v = snap["position"], snap["velocity"]
    if dim == 3:
        keep = np.abs(x[:, 1]) < spacing
        hz, vt = 0, 2
    else:
        keep = np.ones(x.shape[0], dtype=bool)
        hz, vt = 0, 1
    out = {
        "h": x[keep, hz], "v": x[keep, vt], "uh": v[keep, hz], "uv": v[keep, vt],
        "density": snap["density"][keep], "pressure": snap["pressure"][keep],
        "speed": np.sqrt((v[keep] ** 2).sum(axis=1)),
    }  # fmt: skip
    if "x" in case["domain"]["symmetry"]:
        mirrored = {k: val.copy() for k, val in out.items()}
        mirrored["h"] = -mirrored["h"]
        mirrored["uh"] = -mirrored["uh"]
        out = {k: np.concatenate([out[k], mirrored[k]]) for k in out}
    return out


def pick_snapshots(snaps: list[dict], times: list[float] | None) -> list[dict]:
    """The snapshots closest to the requested times (default: the last two)."""
    if not times:
        return snaps[-2:] if len(snaps) > 1 else snaps
    return [min(snaps, key=lambda s, t=t: abs(s["time"] - t)) for t in times]


def plot_cut(outdir: Path, png: Path, times: list[float] | None = None) -> Path:
    """Rows: the chosen times; columns: density, pressure, velocity arrows over speed."""
    case, snaps = load_run(outdir)
    spacing = min(float(b["spacing"]) for b in case["bodies"])
    chosen = pick_snapshots(snaps, times)
    fig, axes = plt.subplots(len(chosen), 3, figsize=(15, 4.6 * len(chosen)), squeeze=False)
    for row, snap in zip(axes, chosen, strict=True):
        sec = section(snap, case, spacing)
        size = max(2.0, 8.0 * (len(sec["h"]) / 4000.0) ** -0.5)
        panels = (("density", "density (kg/m³)", 1.0, "viridis"),
                  ("pressure", "pressure (GPa)", 1e-9, "inferno"),
                  ("speed", "speed (km/s)", 1e-3, "plasma"))  # fmt: skip
        for ax, (key, label, scale, cmap) in zip(row, panels, strict=True):
            sc = ax.scatter(
                sec["h"] * 1e3, sec["v"] * 1e3, c=sec[key] * scale, s=size, cmap=cmap, linewidths=0
            )
            fig.colorbar(sc, ax=ax, label=label, shrink=0.85)
            ax.set_aspect("equal")
            ax.set_title(f"{key}, t = {snap['time'] * 1e6:.3g} µs")
            ax.set_xlabel("x (mm)")
            ax.set_ylabel("z (mm)" if case["domain"]["dimension"] == 3 else "y (mm)")
        step = max(1, len(sec["h"]) // 1500)
        row[2].quiver(
            sec["h"][::step] * 1e3,
            sec["v"][::step] * 1e3,
            sec["uh"][::step],
            sec["uv"][::step],
            color="k",
            width=0.002,
            scale=2.0e5,
            alpha=0.6,
        )
    fig.suptitle(
        f"{case.get('title', '')}: {case['solver']['method']}, {snaps[0]['id'].shape[0]} particles"
    )
    fig.tight_layout()
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=100)
    plt.close(fig)
    return png


def charge_maxima(snap: dict, case: dict) -> dict:
    """Maximum density, speed and pressure of a snapshot, the same on the charge axis (z in 3D,
    y in 2D, through the origin: particles within two spacings of it), and how far from the
    axis the fastest particle is."""
    dim = case["domain"]["dimension"]
    x, v = snap["position"], snap["velocity"]
    speed = np.sqrt((v**2).sum(axis=1))
    k = int(np.argmax(speed))
    radius = np.hypot(x[:, 0], x[:, 1]) if dim == 3 else np.abs(x[:, 0])
    on_axis = radius < 2.0 * min(float(b["spacing"]) for b in case["bodies"])
    return {
        "time": snap["time"],
        "max_density": float(snap["density"].max()),
        "max_pressure": float(snap["pressure"].max()),
        "max_speed": float(speed[k]),
        "fastest_radius": float(radius[k]),
        "fastest_axial": float(x[k, 2] if dim == 3 else x[k, 1]),
        "axis_max_density": float(snap["density"][on_axis].max()),
        "axis_max_pressure": float(snap["pressure"][on_axis].max()),
        "axis_max_speed": float(speed[on_axis].max()),
    }
