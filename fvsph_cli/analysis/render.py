"""Off-screen 3D renders of a snapshot with pyvista (what a ParaView user sees)."""

from pathlib import Path

import numpy as np

from fvsph_cli.analysis.runs import load_run


def render_snapshot(outdir: Path, png: Path, field: str = "pressure", index: int = -1) -> Path:
    """Particles of snapshot `index` as points coloured by `field`, rendered off screen."""
    import pyvista as pv
    from vtkmodules.vtkCommonCore import vtkLogger

    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)  # no X server here: that is fine
    case, snaps = load_run(outdir)
    snap = snaps[index]
    if field not in snap or np.ndim(snap[field]) != 1:
        scalars = [k for k, v in snap.items() if isinstance(v, np.ndarray) and v.ndim == 1]
        raise ValueError(f"--field: unknown scalar field {field!r}; one of {', '.join(scalars)}")
    cloud = pv.PolyData(np.asarray(snap["position"], dtype=float))
    cloud.point_data[field] = snap[field]
    plotter = pv.Plotter(off_screen=True, window_size=(1200, 500))
    plotter.add_mesh(
        cloud,
        scalars=field,
        render_points_as_spheres=True,
        point_size=9,
        cmap="inferno",
        scalar_bar_args={"title": field},
    )
    plotter.add_text(f"{case.get('title', '')}, t = {snap['time'] * 1e6:.3g} us", font_size=10)
    plotter.show_bounds(
        xtitle="x (m)", ytitle="y (m)", ztitle="z (m)", font_size=10, fmt="%.3f", location="outer"
    )
    if snap["dimension"] < 3:
        plotter.view_xy()
    plotter.camera.zoom(1.3)
    png.parent.mkdir(parents=True, exist_ok=True)
    plotter.screenshot(str(png))
    plotter.close()
    return png
