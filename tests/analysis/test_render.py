"""Off-screen pyvista render of a snapshot, and Fig. 2 to PNG."""

import numpy as np
from click.testing import CliRunner
from PIL import Image

from fvsph_cli.cli import main


def test_render_snapshot_off_screen(run_case_file, tmp_path):
    outdir, _ = run_case_file("tnt_slab_1d.toml", ["solver.t_end=2e-6"])
    png = tmp_path / "render.png"
    res = CliRunner().invoke(main, ["plot", str(outdir), "--render", "pressure", "-o", str(png)])
    assert res.exit_code == 0, res.output
    img = np.asarray(Image.open(png).convert("L"), dtype=float)
    assert img.shape[0] > 100 and img.std() > 5.0  # not a blank frame
    res = CliRunner().invoke(main, ["plot", str(outdir), "--render", "nonsense"])
    assert res.exit_code == 2 and "unknown scalar field" in res.output
