"""Lighting times by the shortest detonation path (fvsph_cli/lighting.py) against exact paths."""

from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest

from fvsph_cli.case import CaseError, load_case, loads_case
from fvsph_cli.lighting import detonator_arrays, shortest_path_times
from fvsph_cli.solver.state import build_state

ROOT = Path(__file__).resolve().parents[1]
D = 7000.0


def _det(kind="point", position=(0.0, 0.0, 0.0), time=0.0, **keys):
    keys.setdefault("normal", None)
    return SimpleNamespace(kind=kind, position=position, time=time, **keys)


def _line(n, spacing=1e-3):
    x = np.zeros((n, 3))
    x[:, 0] = (np.arange(n) + 0.5) * spacing
    return x


def _times(x, material, dets, dimension, spacing=1e-3):
    n = x.shape[0]
    return shortest_path_times(x, np.asarray(material), np.full(n, D), np.full(n, spacing),
                               dets, dimension)  # fmt: skip


def _lattice(shape, spacing=1e-3):
    axes = [(np.arange(k) - 0.5 * (k - 1)) * spacing for k in shape]
    grid = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, len(shape))
    x = np.zeros((grid.shape[0], 3))
    x[:, : len(shape)] = grid
    return x


def test_line_of_sight_is_the_straight_line_rule():
    x = _line(50)
    t, report = _times(x, np.zeros(50, np.int64), [_det(time=1e-6)], 1)
    assert t == pytest.approx(1e-6 + x[:, 0] / D, rel=1e-15)
    assert (report.line_of_sight, report.around, report.unreached) == (50, 0, 0)
    x2 = _lattice((12, 12))
    plane = _det("plane", (0.0, -0.006, 0.0), normal=(0.0, 1.0, 0.0))
    t, _ = _times(x2, np.zeros(len(x2), np.int64), [plane], 2)
    assert t == pytest.approx((x2[:, 1] + 0.006) / D, rel=1e-14)  # distance to the plane


def test_inert_gap_shadows_and_the_earliest_detonator_wins():
    x = _line(100)
    material = np.zeros(100, np.int64)
    material[40:50] = -1  # 10 spacings of inert
    t, report = _times(x, material, [_det()], 1)
    assert np.isinf(t[40:]).all() and report.unreached == 50
    far = _det(position=(0.1, 0.0, 0.0), time=2e-6)
    t, report = _times(x, material, [_det(), far], 1)
    assert np.isinf(t[40:50]).all()
    assert t[50:] == pytest.approx(2e-6 + (0.1 - x[50:, 0]) / D, rel=1e-14)
    assert report.unreached == 0


def test_line_and_ring_detonators_in_line_of_sight():
    x = _lattice((15, 15, 9))
    material = np.zeros(len(x), np.int64)
    line = _det("line", (-0.004, 0.0, 0.0), end=(0.004, 0.0, 0.0))
    t, _ = _times(x, material, [line], 3)
    along = np.clip(x[:, 0], -0.004, 0.004)
    exact = np.sqrt((x[:, 0] - along) ** 2 + x[:, 1] ** 2 + x[:, 2] ** 2) / D
    assert t == pytest.approx(exact, rel=1e-12, abs=1e-18)
    ring = _det("ring", (0.0, 0.0, 0.0), radius=0.005, normal=(0.0, 0.0, 1.0))
    t, _ = _times(x, material, [ring], 3)
    exact = np.hypot(np.hypot(x[:, 0], x[:, 1]) - 0.005, x[:, 2]) / D
    assert t == pytest.approx(exact, rel=1e-12, abs=1e-18)


def test_mirror_images_of_detonators_off_the_plane_only():
    on = _det(position=(0.0, 0.01, 0.0))
    off = _det(position=(0.02, 0.01, 0.0))
    kind, pos, *_ = detonator_arrays([on, off], np.array([0]))
    assert len(kind) == 3 and pos[2] == pytest.approx([-0.02, 0.01, 0.0])


def test_petn_front_drives_the_tnt_at_its_own_speed():
    """Issue 13: each TNT particle lights when the PETN front arrives, within half a spacing's
    travel of 0.02 / D_PETN + (x - 0.02) / D_TNT (the straight-line rule gave x / D_TNT)."""
    state = build_state(load_case(ROOT / "cases" / "petn_tnt_1d.toml"))
    d_petn, d_tnt = (m.detonation_speed() for m in state.materials)
    x = state.x[:, 0]
    tnt = state.material == 1
    exact = np.where(tnt, 0.02 / d_petn + (x - 0.02) / d_tnt, x / d_petn)
    half_spacing = 0.5 * state.spacing / np.where(tnt, d_tnt, d_petn)
    assert np.abs(state.t_light - exact).max() < half_spacing.min()
    assert (x[tnt] / d_tnt - state.t_light[tnt]).max() > 20 * half_spacing.max()  # old rule


def _around_disc(p, c, radius, q):
    """Exact shortest path length from p to each q around the disc (c, radius) in 2D."""
    length = np.linalg.norm(q - p, axis=1)
    d = q - p
    f = p - c
    a = (d * d).sum(axis=1)
    b = 2.0 * d @ f
    disc = b * b - 4.0 * a * (f @ f - radius**2)
    root = np.sqrt(np.maximum(disc, 0.0))
    crosses = (disc > 0) & ((-b - root) / (2 * a) < 1.0) & ((-b + root) / (2 * a) > 0.0)
    pc = np.linalg.norm(p - c)
    qc = np.linalg.norm(q - c, axis=1)
    angle = np.arccos(np.clip((q - c) @ (p - c) / (pc * qc), -1.0, 1.0))
    arc = angle - np.arccos(radius / pc) - np.arccos(radius / qc)
    around = np.sqrt(pc**2 - radius**2) + np.sqrt(qc**2 - radius**2) + radius * arc
    return np.where(crosses, around, length), crosses


def test_disc_shadow_lights_by_the_path_around():
    """The wave-shaper case: behind the inert disc the times follow the exact path around it
    (tangent, arc, tangent) within a spacing's travel; in line of sight they are exact."""
    state = build_state(load_case(ROOT / "cases" / "wave_shaper_2d.toml"))
    lit = state.material == 0
    q = state.x[lit, :2]
    speed = state.materials[0].detonation_speed()
    spacing = state.spacing[lit][0]
    path, shadow = _around_disc(np.array([0.0, 0.08]), np.array([0.0, 0.048]), 0.012, q)
    error = (state.t_light[lit] * speed - path) / spacing
    assert shadow.sum() > 500 and state.lighting.around > 500
    assert np.abs(error[~shadow]).max() < 1e-9
    assert error[shadow].max() < 0.75 and error[shadow].min() > -0.25
    straight = np.linalg.norm(q - [0.0, 0.08], axis=1)
    assert ((path - straight)[shadow] / spacing).max() > 5.0  # the straight-line rule fails


def test_inert_bodies_beyond_the_explosive_stay_out_of_the_sweep_around():
    """Inert particles far outside the explosive's raster (a target below a charge) are left
    out of the sweep's cell lists: their cell -1 once wrote past the list (a heap corruption
    on a 3D target case). The times are those without them."""
    from fvsph_cli.lighting import _cell_lists

    x = np.array([[0.5, 0.5, 0.0], [5.0, 0.5, 0.0], [1.5, 0.5, 0.0], [-3.0, 0.0, 0.0]])
    order, start = _cell_lists(x, np.zeros(3), 1.0, np.array([2, 1, 1]))
    assert start[-1] == 2 and sorted(order) == [0, 2]
    line = _line(100)
    material = np.zeros(100, np.int64)
    material[40:50] = -1  # a gap: some explosive is out of sight, so the sweep runs
    far = _line(50) + [1.0, 0.0, 0.0]  # an inert block a metre beyond
    dets = [_det(), _det(position=(0.1, 0.0, 0.0), time=2e-6)]  # two: the sweep runs
    alone, _ = _times(line, material, dets, 1)
    both, report = _times(np.vstack([line, far]), np.r_[material, np.full(50, -1)], dets, 1)
    assert report.line_of_sight == 90 and np.isinf(both[100:]).all()  # two detonators: swept
    assert both[:100] == pytest.approx(alone, rel=1e-15)


@pytest.mark.parametrize(
    ("dimension", "detonator", "key"),
    [
        (1, "kind = 'line'\nposition = [0.0]\nend = [0.01]", "detonators.0.kind"),
        (2, "kind = 'ring'\nposition = [0.0, 0.0]\nradius = 0.01\nnormal = [0.0, 1.0]",
         "detonators.0.normal"),
        (2, "kind = 'line'\nposition = [0.0, 0.0]\nend = [0.0, 0.0]", "detonators.0.end"),
        (3, "kind = 'ring'\nposition = [0.0, 0.0, 0.0]\nradius = 0.0", "detonators.0.radius"),
    ],
)  # fmt: skip
def test_line_and_ring_detonators_refused_where_they_cannot_be_meant(dimension, detonator, key):
    lo = ", ".join(["-0.05"] * dimension)
    hi = ", ".join(["0.05"] * dimension)
    shape = (
        "{ kind = 'segment', x0 = -0.05, x1 = 0.05 }"
        if dimension == 1
        else f"{{ kind = '{'rectangle' if dimension == 2 else 'box'}', lo = [{lo}], hi = [{hi}] }}"
    )
    text = f"""
[domain]
dimension = {dimension}
[materials.TNT]
preset = "TNT"
[[bodies]]
material = "TNT"
shape = {shape}
spacing = 0.01
[[detonators]]
{detonator}
[solver]
t_end = 1e-6
"""
    with pytest.raises(CaseError) as info:
        loads_case(text)
    assert key in str(info.value)


@pytest.mark.parametrize(
    "case_file, overrides",
    [("tnt_slab_1d.toml", []), ("compb_cylinder_3d.toml", ["bodies.0.spacing=5e-3"])],
)
def test_skipping_the_sweep_around_changes_no_time(monkeypatch, case_file, overrides):
    """One explosive, one detonator, every particle in sight: the sweep is skipped (it would
    lower nothing); forcing it gives the same times bit for bit (every shipped case does, at
    full size: checked when the skip was added)."""
    import fvsph_cli.lighting as lighting

    case = load_case(ROOT / "cases" / case_file, overrides)
    skipped = build_state(case)
    assert skipped.lighting.around == 0
    monkeypatch.setattr(lighting, "_line_of_sight_is_shortest", lambda *args: False)
    swept = build_state(case)
    assert np.array_equal(skipped.t_light, swept.t_light)


@pytest.mark.parametrize(
    "detonator, time",
    [
        (_det(), 0.0),  # at the run's end, half a spacing out: the slab
        (_det(position=(0.05, 0.0, 0.0)), 1e-6),  # past the far end, within a spacing
        (_det(position=(0.021, 0.0, 0.0)), 0.0),  # inside, between particles
        (_det("plane", (0.0302, 0.0, 0.0), normal=(1.0, 0.0, 0.0)), 2e-7),
        (_det("plane", (0.0, 0.0, 0.0), normal=(-1.0, 0.0, 0.0)), 0.0),
    ],
)
def test_the_1d_straight_line_path_gives_the_raster_times(monkeypatch, detonator, time):
    """One explosive in 1D with no gap: the times come without the raster (nothing of it is
    built), and are those of the raster's line-of-sight pass bit for bit, its report too."""
    import fvsph_cli.lighting as lighting

    x = _line(50)
    x[:, 0] += 1e-5 * np.sin(np.arange(50))  # off the lattice, gaps under 1.2 spacings
    material = np.zeros(50, np.int64)
    detonator.time = time

    def no_raster(*args):
        raise AssertionError("the raster was built")

    with monkeypatch.context() as patched:
        patched.setattr(lighting, "_raster", no_raster)
        straight, straight_report = _times(x, material, [detonator], 1)
    monkeypatch.setattr(lighting, "_straight_line_1d", lambda *args: None)
    rastered, raster_report = _times(x, material, [detonator], 1)
    assert np.array_equal(straight, rastered)
    assert straight_report == raster_report
    assert np.array_equal(straight_report.fire_time, raster_report.fire_time)


@pytest.mark.parametrize(
    "change",
    ["gap", "two_explosives", "far_detonator", "two_detonators", "inert_particle"],
)
def test_the_1d_straight_line_path_is_not_taken_where_it_may_be_wrong(monkeypatch, change):
    """A gap over 1.2 spacings, a second explosive, a detonator more than a spacing off the
    run, two detonators or an inert particle in the run: the raster decides."""
    import fvsph_cli.lighting as lighting

    x = _line(40)
    material = np.zeros(40, np.int64)
    dets = [_det()]
    if change == "gap":
        x[20:, 0] += 0.5e-3
    elif change == "two_explosives":
        material[30:] = 1
    elif change == "far_detonator":
        dets = [_det(position=(-1.6e-3, 0.0, 0.0))]
    elif change == "two_detonators":
        dets = [_det(), _det(position=(0.04, 0.0, 0.0))]
    else:
        material[10] = -1
    built = []
    real_raster = lighting._raster
    monkeypatch.setattr(lighting, "_raster", lambda *a: built.append(1) or real_raster(*a))
    _times(x, material, dets, 1)
    assert built
