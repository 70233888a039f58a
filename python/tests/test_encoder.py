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

from wallfollow import StateEncoder, greedy_command, load_qtable, state_name, unvisited_states

LOGS = os.environ.get("WALLFOLLOW_LOGS", "")


def rows():
    for path in sorted(glob.glob(os.path.join(LOGS, "*.csv"))):
        with open(path, newline="") as f:
            reader = csv.reader(f)
            header = next(reader)
            first = header.index("r0")
            for row in reader:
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
    assert scans >= 10000, f"only {scans} scans in {LOGS}"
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


def test_qtables_load_from_npy_and_csv(tmp_path):
    q = np.zeros((81, 9))
    q[40, 7] = 3.0
    np.save(tmp_path / "q.npy", q)
    with open(tmp_path / "q.csv", "w") as f:
        f.write("state," + ",".join(f"a{k}" for k in range(9)) + "\n")
        for s in range(81):
            f.write(state_name(s) + "," + ",".join(str(v) for v in q[s]) + "\n")
    for name in ("q.npy", "q.csv"):
        t = load_qtable(str(tmp_path / name))
        assert greedy_command(t, 40) == (0.8, 0.0)
        assert 40 not in unvisited_states(t) and 0 in unvisited_states(t)
    np.save(tmp_path / "bad.npy", np.zeros((80, 9)))
    with pytest.raises(ValueError, match="found"):
        load_qtable(str(tmp_path / "bad.npy"))
