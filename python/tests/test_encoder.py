"""The Python encoder against the C++ perception, on reference logs of wallfollow-eval --log.

WALLFOLLOW_LOGS names a folder of such logs (tests/python_test.sh writes them: several maps, a
learned table and the PD controller, with and without range noise and dropout as +inf and as 0).
"""

import csv
import glob
import math
import os

import numpy as np
import pytest

from wallfollow import (
    ACTIONS_ANGULAR,
    ACTIONS_LINEAR,
    PerceptionConfig,
    StateEncoder,
    greedy_command,
    load_qtable,
    state_name,
    unvisited_states,
)
from wallfollow.encoder import _load_qtable_python

LOGS = os.environ.get("WALLFOLLOW_LOGS", "")
# Every STRIDE-th logged scan (tests/python_test.sh sets 4 in the sanitizer build, whose pass is
# for the C++ bindings; the Release pass compares every scan).
STRIDE = int(os.environ.get("WALLFOLLOW_SCAN_STRIDE", "1"))


def rows():
    for path in sorted(glob.glob(os.path.join(LOGS, "*.csv"))):
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader)
            first = header.index("r0")
            for k, row in enumerate(reader):
                if k % STRIDE == 0:
                    yield path, header, first, row


@pytest.mark.skipif(not LOGS, reason="WALLFOLLOW_LOGS not set (run tests/python_test.sh)")
def test_states_and_minima_agree_exactly_on_every_logged_scan():
    encoder = StateEncoder()
    scans = mismatched = 0
    phi_error = 0.0
    for path, header, first, row in rows():
        ranges = np.array([float(v) for v in row[first:]], dtype=np.float32)
        o = encoder.perceive(ranges)
        cpp = dict(zip(header[:first], row[:first]))
        scans += 1
        same = (
            o.state == int(cpp["state"])
            and o.front == float(cpp["front"])
            and o.front_right == float(cpp["front_right"])
            and o.right == float(cpp["right"])
            and o.fit_points == int(cpp["fit_points"])
        )
        mismatched += 0 if same else 1
        phi_error = max(phi_error, abs(o.phi - float(cpp["phi"])))
        assert same, f"{path} step {cpp['step']}: python {o} vs C++ {cpp}"
    assert scans >= 10000 // STRIDE, f"only {scans} scans in {LOGS}"
    assert mismatched == 0
    assert phi_error == 0.0, f"phi differs by up to {phi_error}"


def test_rep117_invalid_readings_are_no_return():
    encoder = StateEncoder()
    ranges = np.full(360, np.inf, dtype=np.float32)
    ranges[270] = 0.75  # right, Good
    base = encoder.perceive(ranges)
    assert state_name(base.state) == "Far/Far/Good/aligned"
    for invalid in (0.0, np.nan, 0.1):  # zero, NaN and below range_min
        r = ranges.copy()
        r[0:10] = invalid
        r[265:270] = invalid
        assert encoder.perceive(r).state == base.state


def test_any_beam_layout_reads_the_same_sectors():
    # A ROS driver's layout: 720 beams from -pi, half a degree apart.
    ros = StateEncoder(num_beams=720, angle_min=-math.pi, angle_increment=math.pi / 360)
    ours = StateEncoder()
    angles_ours = np.arange(360) * math.pi / 180
    angles_ros = -math.pi + np.arange(720) * math.pi / 360

    def wall_right(angles, d=0.7):
        # A wall parallel to the heading, d meters to the right: y = -d.
        s = np.sin(angles)
        r = np.where(s < -1e-6, -d / np.where(s < -1e-6, s, 1), np.inf)
        return np.where(r < 10, r, np.inf).astype(np.float32)

    assert ours.state(wall_right(angles_ours)) == ros.state(wall_right(angles_ros))
    with pytest.raises(ValueError):
        ros.state(wall_right(angles_ours))


def test_ranges_are_real_numbers_not_complex_bools_or_text():
    # Complex ranges lost their imaginary part (a ComplexWarning), bools read as 1 m, text parsed.
    enc = StateEncoder()
    assert enc.state(np.ones(360)) == enc.state([1.0] * 360)
    for ranges in (np.ones(360, dtype=complex), np.ones(360, dtype=bool), ["1.0"] * 360):
        with pytest.raises(ValueError, match="ranges: expected real numbers"):
            enc.state(ranges)


def csv_header(order=range(9)):
    names = ["v%.3g_w%+.3f" % (ACTIONS_LINEAR[a // 3], ACTIONS_ANGULAR[a % 3]) for a in order]
    return "state," + ",".join(names) + "\n"


def write_csv(path, q, header=None, order=range(81)):
    with open(path, "w") as f:
        f.write(header or csv_header())
        for s in order:
            f.write(state_name(s) + "," + ",".join(repr(float(v)) for v in q[s]) + "\n")


@pytest.mark.parametrize("loader", ["public", "python"])
def test_qtable_loading_is_as_strict_as_the_trainers(tmp_path, loader):
    load = load_qtable if loader == "public" else lambda p: _load_qtable_python(p, ACTIONS_LINEAR, ACTIONS_ANGULAR)
    q = np.arange(81 * 9, dtype=np.float64).reshape(81, 9)
    write_csv(tmp_path / "ok.csv", q)
    assert np.array_equal(load(str(tmp_path / "ok.csv")), q)
    cases = {
        "swapped.csv": dict(header=csv_header([1, 0, 2, 3, 4, 5, 6, 7, 8])),
        "reversed.csv": dict(order=range(80, -1, -1)),
        "short.csv": dict(order=range(80)),
    }
    for name, kw in cases.items():
        write_csv(tmp_path / name, q, **kw)
        with pytest.raises(ValueError, match=name + ":"):
            load(str(tmp_path / name))
    # As the C++ reader (hostile pass nine): quotes are characters, digits and white space ASCII.
    good_row = state_name(0) + "," + ",".join(repr(float(v)) for v in q[0])
    for name, cell in {"quoted.csv": '"0.0"', "fullwidth.csv": "\uff10", "nbsp.csv": "\u00a00.0"}.items():
        write_csv(tmp_path / name, q)
        text = (tmp_path / name).read_text(encoding="utf-8").replace(good_row, state_name(0) + "," + cell + good_row[len(state_name(0)) + 4:], 1)
        (tmp_path / name).write_text(text, encoding="utf-8")
        with pytest.raises(ValueError, match=name + ":"):
            load(str(tmp_path / name))
    nan = q.copy()
    nan[3, 4] = np.nan
    write_csv(tmp_path / "nan.csv", nan)
    np.save(tmp_path / "nan.npy", nan)
    np.save(tmp_path / "ints.npy", np.zeros((81, 9), dtype=np.int64))
    np.save(tmp_path / "wide.npy", np.zeros((9, 81)))
    for name in ("nan.csv", "nan.npy", "ints.npy", "wide.npy"):
        with pytest.raises(ValueError, match=name):
            load(str(tmp_path / name))
    # Notations float() takes but the trainer does not, and NPY headers numpy's parser refuses
    # with TypeError, OverflowError or a tokenizer error: ValueError naming the file, as the rest.
    for k, cell in enumerate(("1_000", "infinity", "0x1p3")):
        with open(tmp_path / "ok.csv") as f:
            lines = f.read().splitlines(True)
        lines[1] = lines[1].rsplit(",", 1)[0] + "," + cell + "\n"
        (tmp_path / f"cell{k}.csv").write_text("".join(lines))
        with pytest.raises(ValueError, match=f"cell{k}.csv:2"):
            load(str(tmp_path / f"cell{k}.csv"))
    for k, shape in enumerate(("(True, 9)", "(99999999999999999999999, 9)")):
        header = ("{'descr': '<f8', 'fortran_order': False, 'shape': %s, }" % shape).encode()
        header += b" " * (63 - (10 + len(header)) % 64) + b"\n"
        (tmp_path / f"head{k}.npy").write_bytes(b"\x93NUMPY\x01\x00" + len(header).to_bytes(2, "little") + header)
        with pytest.raises(ValueError, match=f"head{k}.npy"):
            load(str(tmp_path / f"head{k}.npy"))
    # Another action set: refused for the default actions, accepted when named.
    other = (0.1, 0.5, 0.8)
    header = "state," + ",".join("v%.3g_w%+.3f" % (other[a // 3], ACTIONS_ANGULAR[a % 3]) for a in range(9)) + "\n"
    write_csv(tmp_path / "other.csv", q, header=header)
    with pytest.raises(ValueError, match="column 2 of the header"):
        load(str(tmp_path / "other.csv"))
    if loader == "python":
        assert np.array_equal(_load_qtable_python(str(tmp_path / "other.csv"), other, ACTIONS_ANGULAR), q)
    else:
        assert np.array_equal(load_qtable(str(tmp_path / "other.csv"), linear=other), q)


@pytest.mark.parametrize("field,value", [("angle_min", math.inf), ("angle_min", math.nan),
                                         ("angle_increment", 0.0), ("num_beams", 0),
                                         ("num_beams", 3.5), ("range_min", -math.inf)])
def test_encoder_refuses_a_non_finite_or_impossible_layout_in_one_line(field, value):
    kw = dict(num_beams=360, angle_min=0.0, angle_increment=math.pi / 180, range_min=0.2)
    kw[field] = value
    with pytest.raises(ValueError, match=field):
        StateEncoder(**kw)
    with pytest.raises(ValueError, match="perception.close_below"):
        StateEncoder(config=PerceptionConfig(close_below=math.nan))


def test_qtables_load_from_npy_and_csv(tmp_path):
    q = np.zeros((81, 9))
    q[40, 7] = 3.0
    np.save(tmp_path / "q.npy", q)
    with open(tmp_path / "q.csv", "w") as f:
        f.write(csv_header())
        for s in range(81):
            f.write(state_name(s) + "," + ",".join(str(v) for v in q[s]) + "\n")
    for name in ("q.npy", "q.csv"):
        t = load_qtable(str(tmp_path / name))
        assert greedy_command(t, 40) == (0.8, 0.0)
        assert 40 not in unvisited_states(t) and 0 in unvisited_states(t)
    np.save(tmp_path / "bad.npy", np.zeros((80, 9)))
    with pytest.raises(ValueError, match="found"):
        load_qtable(str(tmp_path / "bad.npy"))
    # The header is checked before any data is read, as the C++ reader does (hostile pass nine):
    # np.load made an array of the declared shape (67 GiB for (10**9, 9)), took the last of a key
    # given twice and ignored data beyond the table.
    def npy(header, data):
        h = header.encode("latin1")
        h += b" " * ((64 - (10 + len(h) + 1) % 64) % 64) + b"\n"
        return b"\x93NUMPY\x01\x00" + len(h).to_bytes(2, "little") + h + data
    table = np.zeros(81 * 9).tobytes()
    for name, header, data, message in [
            ("huge.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (1000000000, 9), }", table[:800], "shape"),
            ("dup.npy", "{'descr': '<f8', 'descr': '<f4', 'fortran_order': False, 'shape': (81, 9), }", table, "fields"),
            ("extra.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (81, 9), }", table + bytes(8), "values after the header"),
            ("short.npy", "{'descr': '<f8', 'fortran_order': False, 'shape': (81, 9), }", table[:-8], "values after the header")]:
        (tmp_path / name).write_bytes(npy(header, data))
        with pytest.raises(ValueError, match=message):
            _load_qtable_python(str(tmp_path / name), ACTIONS_LINEAR, ACTIONS_ANGULAR)
    # A text table beyond the C++ readers' 4 MiB is refused before it is parsed, as they do.
    (tmp_path / "big.csv").write_bytes(b"#" * ((4 << 20) + 1))
    with pytest.raises(ValueError, match="at most 4 MiB"):
        _load_qtable_python(str(tmp_path / "big.csv"), ACTIONS_LINEAR, ACTIONS_ANGULAR)
    (tmp_path / "f.npy").write_bytes(npy("{'descr': '<f8', 'fortran_order': True, 'shape': (81, 9), }",
                                         np.asfortranarray(q).tobytes(order="F")))
    assert np.array_equal(_load_qtable_python(str(tmp_path / "f.npy"), ACTIONS_LINEAR, ACTIONS_ANGULAR), q)


def _f32(x):
    return float(np.float32(x))


@pytest.mark.parametrize("num_beams,angle_min,inc", [(360, 0.0, math.pi / 180), (360, -math.pi, math.pi / 180),
                                                     (720, -math.pi, math.pi / 360)])
def test_float32_rounded_layouts_select_the_same_beams(num_beams, angle_min, inc):
    # A LaserScan carries angle_min and angle_increment as float32: every sector keeps its beams.
    exact = StateEncoder(num_beams, angle_min, inc)
    rounded = StateEncoder(num_beams, _f32(angle_min), _f32(inc))
    assert _f32(inc) != inc
    for name in ("front", "front_right", "right", "fit"):
        assert getattr(rounded, name) == getattr(exact, name), name
    # The bounds fall on beams: -15 degrees is in the front sector, -105 in the right one.
    for deg, sector in ((-15, "front"), (15, "front"), (-60, "front_right"), (-105, "right"), (-135, "fit")):
        beam = round((math.radians(deg) - angle_min) / inc) % num_beams
        assert beam in getattr(rounded, sector), (deg, sector)


@pytest.mark.skipif(not LOGS, reason="WALLFOLLOW_LOGS not set (run tests/python_test.sh)")
def test_float32_messages_give_the_logged_states():
    # The reference logs' layout (360 beams from 0, one degree apart) as a LaserScan sends it.
    # The encoder knows the layout the table was trained with, and so the exact beam angles.
    encoder = StateEncoder(360, _f32(0.0), _f32(math.pi / 180), trained_layout=(0.0, math.pi / 180))
    assert encoder.fit_cos == StateEncoder().fit_cos
    scans = 0
    for path, header, first, row in rows():
        ranges = np.array([float(v) for v in row[first:]], dtype=np.float32)
        cpp = dict(zip(header[:first], row[:first]))
        o = encoder.perceive(ranges)
        assert o.state == int(cpp["state"]), f"{path} step {cpp['step']}: python {o} vs C++ {cpp}"
        scans += 1
    assert scans >= 10000 // STRIDE


def test_random_hostile_layouts_are_refused_in_one_line_or_encode_every_scan():
    # A seeded fuzz of the encoder's layout and perception parsing (the Python side of what
    # tests/fuzz covers in C++): every combination either raises ValueError naming its field, or
    # gives an encoder whose states of any scan (NaN, inf, 0, negative ranges) are 0..80.
    rng = np.random.default_rng(25)
    numbers = [0.0, -0.0, 1e-300, 1e-6, 1e-5, 0.5, 1.0, -1.0, math.pi, 2 * math.pi, 7.0, 1e300,
               math.inf, -math.inf, math.nan, True, "1", None, np.float32(0.1), 3]
    beams = [0, 1, 2, 5, 360, 100001, -1, 3.5, True, math.nan, "360", None, np.int64(90)]
    fields = [f.name for f in PerceptionConfig.__dataclass_fields__.values()]

    def pick(pool):
        return pool[int(rng.integers(len(pool)))]

    accepted = 0
    for _ in range(400):
        kw = dict(num_beams=360, angle_min=-math.pi, angle_increment=math.pi / 180, range_min=0.1)
        perception = {}
        for _ in range(int(rng.integers(1, 4))):
            if rng.random() < 0.5:
                key = ["num_beams", "angle_min", "angle_increment", "range_min"][int(rng.integers(4))]
                kw[key] = pick(beams if key == "num_beams" else numbers)
            else:
                perception[fields[int(rng.integers(len(fields)))]] = pick(numbers + [-180.0, 180.0, 90.0])
        try:
            enc = StateEncoder(config=PerceptionConfig(**perception), **kw)
        except ValueError as e:
            assert "\n" not in str(e)
            assert any(str(e).startswith(k) for k in list(kw) + ["perception."]), str(e)
            continue
        accepted += 1
        scan = rng.choice(np.array([0.0, -1.0, 0.3, 0.7, 2.0, 50.0, np.inf, np.nan], dtype=np.float32),
                          size=enc.num_beams)
        assert 0 <= enc.state(scan) < 81
    assert 40 <= accepted <= 360  # both branches exercised


def test_indices_are_integers_in_range_never_bools_or_counted_from_the_end():
    # Python's list[-1] is the last action: action_command(-1) drove at 0.8 m/s, turning right.
    from wallfollow import action_command, greedy_command, policy_from_table, state_name

    q = np.zeros((81, 9))
    for call, error in ((lambda: action_command(-1), ValueError), (lambda: action_command(9), ValueError),
                        (lambda: action_command(True), TypeError), (lambda: action_command(2.0), TypeError),
                        (lambda: greedy_command(q, -1), ValueError), (lambda: greedy_command(q, np.True_), TypeError),
                        (lambda: state_name(81), ValueError), (lambda: policy_from_table(q).command(-1), ValueError)):
        with pytest.raises(error):
            call()
    assert action_command(np.int64(4)) == action_command(4)
    assert state_name(np.int32(80)) == state_name(80)


def test_text_files_that_are_not_utf8_are_refused_naming_the_file(tmp_path):
    from wallfollow.encoder import read_text

    p = tmp_path / "q.csv"
    for data, message in ((b"\xff\xfes\x00", "UTF-16 or UTF-32"), (b"s\x00t\x00", "UTF-16 or UTF-32"),
                          (b"state\n\x00", "q.csv:2: text without NUL"), (b"state\n\xe9", "q.csv:2: UTF-8 text")):
        p.write_bytes(data)
        with pytest.raises(ValueError, match=message):
            read_text(str(p))
    p.write_bytes(b"\xef\xbb\xbfstate\r\n")
    assert read_text(str(p)) == "state\r\n"
