"""Real LaserScans that differ from the trained layout, against the trained layout's states.

Each case is a layout a careful user's LiDAR may send (another start angle, clockwise beams,
359/361/720 beams, float32 angles, a shorter range_max, driver values for no return, NaN, -inf,
readings below range_min, a scan narrower than 360 degrees). For the same surroundings, the
encoder must give the state the trained layout (360 beams from 0, 0.2-10 m) gives, or the
controller must stop with a stop_reason; and with the bindings built, the C++ perception must
agree with the Python encoder exactly.
"""

import math
from types import SimpleNamespace

import numpy as np
import pytest

from wallfollow import PerceptionConfig, StateEncoder, scan_layout_problem
from wallfollow.robot import ControllerParams, TableController

try:
    from wallfollow import _core
except ImportError:  # the numpy-only package
    _core = None

F32 = np.float32
DEG = math.pi / 180

# A room of 5 m x 4 m with a box in it and a slanted wall across a corner (meters).
WALLS = np.array([
    [(0, 0), (5, 0)], [(5, 0), (5, 4)], [(5, 4), (0, 4)], [(0, 4), (0, 0)],
    [(2.0, 1.5), (3.0, 1.5)], [(3.0, 1.5), (3.0, 2.2)], [(3.0, 2.2), (2.0, 2.2)], [(2.0, 2.2), (2.0, 1.5)],
    [(4.0, 4.0), (5.0, 3.2)],
], dtype=np.float64)


def cast(pose, angles, range_min=0.0, range_max=10.0):
    """Exact ranges (float32) from pose (x, y, yaw) along robot-frame `angles`: +inf for no return
    within range_max; surfaces nearer than range_min are not seen (as the simulator)."""
    x, y, yaw = pose
    a = yaw + np.asarray(angles, dtype=np.float64)
    dx, dy = np.cos(a)[:, None], np.sin(a)[:, None]
    p, q = WALLS[:, 0], WALLS[:, 1]
    ex, ey = (q - p)[:, 0][None, :], (q - p)[:, 1][None, :]
    wx, wy = (p[:, 0] - x)[None, :], (p[:, 1] - y)[None, :]
    den = dx * ey - dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (wx * ey - wy * ex) / den
        u = (wx * dy - wy * dx) / den
    hit = (np.abs(den) > 1e-12) & (t >= range_min) & (u >= 0) & (u <= 1)
    r = np.where(hit, t, np.inf).min(axis=1)
    return np.where(r <= range_max, r, np.inf).astype(np.float32)


def poses(n=300, seed=7):
    rng = np.random.default_rng(seed)
    out = []
    while len(out) < n:
        x, y, yaw = rng.uniform(0.4, 4.6), rng.uniform(0.4, 3.6), rng.uniform(-math.pi, math.pi)
        if min(cast((x, y, 0.0), np.arange(360) * DEG)) > 0.35:
            out.append((x, y, yaw))
    return out


TRAINED = dict(n=360, angle_min=0.0, inc=DEG, range_min=0.2, range_max=10.0)


def layout(n, angle_min, inc, range_min=0.2, range_max=10.0):
    """A LaserScan's layout: its angles as float32, as the message carries them."""
    return dict(n=n, angle_min=float(F32(angle_min)), inc=float(F32(inc)), range_min=float(F32(range_min)),
                range_max=float(F32(range_max)))


def angles_of(lay):
    return lay["angle_min"] + np.arange(lay["n"]) * lay["inc"]


def msg(lay, ranges, intensities=()):
    return SimpleNamespace(ranges=[float(v) for v in ranges], intensities=list(intensities),
                           angle_min=lay["angle_min"], angle_increment=lay["inc"],
                           angle_max=lay["angle_min"] + (lay["n"] - 1) * lay["inc"],
                           range_min=lay["range_min"], range_max=lay["range_max"])


TRAINED_LAYOUT = (360, 0.0, DEG)


def encoder(lay, config=None):
    """The encoder for scans of layout `lay` and a table trained with the TRAINED LiDAR."""
    return StateEncoder(lay["n"], lay["angle_min"], lay["inc"], lay["range_min"], config,
                        trained_layout=TRAINED_LAYOUT, range_max=lay["range_max"])


def near_an_edge(o, c, margin=0.03):
    """Whether an observation lies so near a bin edge that another sampling of the same walls may
    bin it otherwise (beams a fraction of a degree apart see a wall a few mm nearer or farther)."""
    edges = (c.close_below, c.far_above)
    if any(abs(r - e) < margin for r in (o.front, o.front_right, o.right) for e in edges):
        return True
    return o.fit_points < c.fit_min_points + 5 or abs(abs(o.phi) - c.aligned_within * DEG) < 2 * DEG


# Layouts that cover the sectors: each must read every pose as the trained layout does.
SAME_GEOMETRY = {
    "trained, float32": layout(360, 0.0, DEG),
    "-pi..pi": layout(360, -math.pi, DEG),
    "0..2pi from behind": layout(360, math.pi, DEG),
    "clockwise from 0": layout(360, 0.0, -DEG),
    "clockwise from pi": layout(360, math.pi, -DEG),
    "359 beams, 1 degree, -pi..178": layout(359, -math.pi, DEG),
    "359 beams over 360 degrees": layout(359, -math.pi, 2 * math.pi / 359),
    "361 beams, -pi..pi inclusive": layout(361, -math.pi, DEG),
    "720 beams, float32 half degrees": layout(720, -math.pi, math.pi / 360),
    "720 beams, (max - min) / (n - 1)": layout(720, -math.pi, 2 * math.pi / 719),
    "1440 beams clockwise": layout(1440, math.pi, -math.pi / 720),
    "range_max 3.5 (LDS-01)": layout(360, 0.0, DEG, range_min=0.12, range_max=3.5),
    "270-degree scan": layout(541, -135 * DEG, 0.5 * DEG),
}


# Layouts with a beam in every trained direction (within float32 rounding).
EXACT = ["trained, float32", "-pi..pi", "0..2pi from behind", "clockwise from 0", "clockwise from pi",
         "359 beams, 1 degree, -pi..178", "361 beams, -pi..pi inclusive", "720 beams, float32 half degrees",
         "1440 beams clockwise", "270-degree scan"]


@pytest.mark.parametrize("name", sorted(SAME_GEOMETRY))
def test_a_layout_that_covers_the_sectors_reads_the_trained_state(name):
    lay = SAME_GEOMETRY[name]
    c = PerceptionConfig()
    assert scan_layout_problem(lay["n"], lay["angle_min"], lay["inc"], lay["range_min"], lay["range_max"],
                               trained=TRAINED_LAYOUT) is None
    trained, real = encoder(TRAINED), encoder(lay)
    compared, differ = 0, []
    for pose in poses():
        t = trained.perceive(cast(pose, angles_of(TRAINED), 0.2, 10.0))
        if near_an_edge(t, c):
            continue
        r = real.perceive(cast(pose, angles_of(lay), lay["range_min"], lay["range_max"]))
        compared += 1
        if r.state != t.state:
            differ.append((pose, r, t))
    assert compared >= 150, f"only {compared} poses away from the bin edges"
    if name in EXACT:
        assert not differ, f"{name}: {differ[0]}"
    else:
        # Beams up to half a step off the trained directions: a reading that lands on another
        # wall (a corner in the fit) may tip the orientation; nearly every pose reads the same.
        assert len(differ) <= 0.03 * compared, f"{name}: {len(differ)} of {compared} differ, e.g. {differ[0]}"


@pytest.mark.parametrize("name", EXACT)
def test_a_beam_in_every_trained_direction_gives_the_trained_observation_bit_for_bit(name):
    lay = SAME_GEOMETRY[name]
    real, plain = encoder(lay), StateEncoder()
    for pose in poses(60):
        # The scan's beams in the trained directions read exactly what the trained beams read.
        want = cast(pose, angles_of(TRAINED), 0.2)
        r = np.full(lay["n"], np.inf, dtype=np.float32)
        for sector in ("front", "front_right", "right", "fit"):
            r[getattr(real, sector)] = want[getattr(plain, sector)]
        assert real.perceive(r) == plain.perceive(want)


def test_exact_layouts_map_each_trained_beam_to_the_scan_beam_in_its_direction():
    for name in EXACT:
        lay = SAME_GEOMETRY[name]
        real, scan_deg = encoder(lay), np.degrees(angles_of(lay))
        for sector in ("front", "front_right", "right", "fit"):
            for i, t in zip(getattr(real, sector), getattr(StateEncoder(), sector)):
                assert math.remainder(scan_deg[i] - t, 360.0) == pytest.approx(0.0, abs=1e-4), (name, sector)


def test_driver_values_for_no_return_read_as_no_return():
    # +inf (REP 117), or a value above range_max (older drivers: range_max + 1, 65.5 m).
    lay = layout(360, -math.pi, DEG, range_max=8.0)
    e = encoder(lay)
    for pose in poses(60):
        clean = cast(pose, angles_of(lay), 0.2, 8.0)
        base = e.perceive(clean)
        for no_return in (9.0, 65.533):
            r = np.where(np.isinf(clean), F32(no_return), clean)
            got = e.perceive(r)
            assert (got.state, got.front, got.fit_points) == (base.state, base.front, base.fit_points)


@pytest.mark.parametrize("invalid", [np.nan, 0.0, 0.05, -np.inf])
def test_invalid_readings_count_as_the_trained_layout_counts_them(invalid):
    # NaN, 0, below range_min and -inf (too close to measure) are no return, in the state as in
    # the simulator (a surface nearer than range_min is not seen).
    lay = layout(720, -math.pi, math.pi / 360)
    e = encoder(lay)
    for pose in poses(40):
        clean = cast(pose, angles_of(lay), 0.2)
        dirty = clean.copy()
        dirty[::7] = invalid
        expected = clean.copy()
        expected[::7] = np.inf
        assert e.perceive(dirty) == e.perceive(expected)


def controller(config=None):
    q = np.zeros((81, 9))
    q[:, 4] = 1.0  # (0.5, 0) everywhere
    return TableController(ControllerParams(), q=q, perception=config)


@pytest.mark.parametrize("lay,reason", [
    (layout(181, -90 * DEG, DEG), "does not cover the right sector"),
    (layout(360, 0.0, DEG, range_max=2.0), "range_max 2 m is below the 3 m"),
    (layout(360, 0.0, DEG, range_min=0.2, range_max=0.0), "range_max 0 m is not above range_min"),
    (layout(90, -135 * DEG, DEG), "does not cover the front sector"),
    # Every beam straight ahead: each was "within half a step" of any direction, and it drove.
    (layout(360, 0.0, 6.28), "more than one turn (360 beams 359.8"),
])
def test_a_layout_that_cannot_read_the_trained_states_stops_with_a_reason(lay, reason):
    c = controller()
    ranges = cast((2.5, 0.75, 0.0), angles_of(lay), lay["range_min"], max(lay["range_max"], 0.3))
    assert c.command(msg(lay, ranges)) == (0.0, 0.0)
    assert c.stop_reason is not None and reason in c.stop_reason, c.stop_reason
    assert c.stop_reason.startswith("the scan's layout: ")


def test_covering_layouts_drive_and_intensities_change_nothing():
    c = controller()
    for name, lay in SAME_GEOMETRY.items():
        ranges = cast((2.5, 0.75, 0.0), angles_of(lay), lay["range_min"], lay["range_max"])
        plain = c.command(msg(lay, ranges))
        assert plain == pytest.approx((0.5, 0.0)) and c.stop_reason is None, (name, c.stop_reason)
        state = c.last_state
        assert c.command(msg(lay, ranges, intensities=np.full(lay["n"], 47.0))) == plain
        assert c.last_state == state


def test_minus_infinity_ahead_stops_the_robot():
    # REP 117: -inf is a return too close to measure; ahead, it is an obstacle.
    lay = layout(360, -math.pi, DEG)
    ranges = cast((2.5, 0.75, 0.0), angles_of(lay), 0.2)
    c = controller()
    ahead = 180  # beam 180 of a -pi..pi scan points straight ahead
    ranges[ahead] = -np.inf
    assert c.command(msg(lay, ranges)) == (0.0, 0.0) and c.stop_reason == "obstacle ahead"
    ranges[ahead], ranges[0] = np.inf, -np.inf  # behind: no stop
    assert c.command(msg(lay, ranges)) == pytest.approx((0.5, 0.0))


CASES = dict(SAME_GEOMETRY, **{
    "180-degree scan": layout(181, -90 * DEG, DEG),
    "range_max 2": layout(360, 0.0, DEG, range_max=2.0),
    "range_max 0": layout(360, 0.0, DEG, range_max=0.0),
})


@pytest.mark.skipif(_core is None or not hasattr(_core, "perceive"), reason="the bindings are not built")
@pytest.mark.parametrize("name", sorted(CASES))
def test_the_cpp_perception_agrees_exactly(name):
    lay = CASES[name]
    problem = scan_layout_problem(lay["n"], lay["angle_min"], lay["inc"], lay["range_min"], lay["range_max"],
                                  trained=TRAINED_LAYOUT)
    py_encoder = encoder(lay)
    for k, pose in enumerate(poses(60)):
        r = cast(pose, angles_of(lay), lay["range_min"], max(lay["range_max"], 0.3))
        if k % 3 == 1:
            r[::11] = np.nan
            r[5::13] = 0.05
        if k % 3 == 2:
            r[::17] = -np.inf
            r[3::19] = F32(lay["range_max"] + 1.0)
        o = py_encoder.perceive(r)
        cpp = _core.perceive(r, lay["angle_min"], lay["inc"], lay["range_min"], lay["range_max"],
                             trained=TRAINED_LAYOUT)
        assert (o.state, o.front, o.front_right, o.right, o.phi, o.fit_points) == (
            cpp["state"], cpp["front"], cpp["front_right"], cpp["right"], cpp["phi"], cpp["fit_points"]), name
        assert (problem or "") == cpp["layout_problem"], name
