"""The ParaView files open with pyvista's readers and hold the snapshot values."""

import h5py
import numpy as np
import pyvista as pv


def _mesh(reader, k):
    reader.set_active_time_value(reader.time_values[k])
    mesh = reader.read()
    return mesh[0] if isinstance(mesh, pv.MultiBlock) else mesh


def test_xdmf_and_pvd_match_the_hdf5_snapshots(run_case_file, snapshot_fields):
    fields = snapshot_fields - {"position"}
    outdir, summary = run_case_file(
        "tnt_slab_1d.toml", ['output.formats=["hdf5", "xdmf", "vtu"]', "solver.t_end=3e-6"]
    )
    times = [s["time"] for s in summary["snapshots"]]
    xdmf = pv.get_reader(str(outdir / "particles.xdmf"))
    pvd = pv.get_reader(str(outdir / "particles.pvd"))
    assert np.allclose(xdmf.time_values, times, rtol=1e-12, atol=0)
    assert np.allclose(pvd.time_values, times, rtol=1e-12, atol=0)
    for k in range(len(times)):
        with h5py.File(outdir / "snapshots" / f"snap_{k:06d}.h5") as f:
            ref = {name: f["particles"][name][...] for name in f["particles"]}
        for reader in (xdmf, pvd):
            mesh = _mesh(reader, k)
            assert fields <= set(mesh.point_data.keys())
            assert np.allclose(mesh.points, ref["position"])
            for name in fields:
                assert np.array_equal(np.asarray(mesh.point_data[name]), ref[name]), name
