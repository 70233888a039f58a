"""The state encoder of wallfollow, bit for bit with the C++ perception (src/core/perception.cpp).

Every operation that decides a bin is done as the C++ code does it, in IEEE double: beam angles
wrapped with ``math.remainder`` (C's remainder), the sector minimum over float32 ranges, the
orientation fit as sequential sums in beam order and the 2x2 normal equations solved as Eigen's
LDLT with pivoting does. Ranges follow REP 117: below ``range_min``, zero, NaN and -inf are
invalid (no return), +inf and readings above ``range_max`` are no return. A scan of another layout
than the trained one is read at the trained beams' directions (``StateEncoder``'s
``trained_layout``); ``scan_layout_problem`` says when a layout cannot be.
"""

from __future__ import annotations

import csv
import io
import math
import re
import sys
from dataclasses import dataclass, field
from typing import Iterable, List, Optional, Sequence, Tuple

import numpy as np

NUM_STATES = 81
NUM_ACTIONS = 9
ACTIONS_LINEAR = (0.2, 0.5, 0.8)  # m/s
ACTIONS_ANGULAR = (-math.pi / 4, 0.0, math.pi / 4)  # rad/s
_BINS = ("Close", "Good", "Far")
_ORIENTATIONS = ("left_biased", "aligned", "right_biased")
_DEG = math.pi / 180.0


@dataclass
class PerceptionConfig:
    """The ``perception:`` section of a wallfollow config.yaml (degrees and meters)."""

    front_from: float = -15.0
    front_to: float = 15.0
    front_right_from: float = -60.0
    front_right_to: float = -30.0
    right_from: float = -105.0
    right_to: float = -75.0
    close_below: float = 0.5
    far_above: float = 1.0
    fit_from: float = -135.0
    fit_to: float = -45.0
    fit_max_range: float = 3.0
    fit_min_points: int = 5
    aligned_within: float = 22.5


@dataclass
class Observation:
    """What the robot perceives of one scan, as the C++ Observation."""

    front: float
    front_right: float
    right: float
    phi: float
    fit_points: int
    front_bin: int
    front_right_bin: int
    right_bin: int
    orientation: int

    @property
    def state(self) -> int:
        return ((self.front_bin * 3 + self.front_right_bin) * 3 + self.right_bin) * 3 + self.orientation


def _index(what: str, value, count: int) -> int:
    """``value`` as an index 0..count-1: an int (numpy's too), not a bool (True is 1 to Python)
    nor a float, and never negative (Python would count -1 from the end: the last action)."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{what}: an integer 0..{count - 1}, got {value!r}")
    if not 0 <= value < count:
        raise ValueError(f"{what}: an integer 0..{count - 1}, got {value!r}")
    return int(value)


def state_name(state: int) -> str:
    """``front/front_right/right/orientation``, e.g. ``Close/Good/Far/aligned``."""
    state = _index("state", state, NUM_STATES)
    return "/".join(
        (_BINS[state // 27], _BINS[state // 9 % 3], _BINS[state // 3 % 3], _ORIENTATIONS[state % 3])
    )


def sector_tolerance(angle_increment: float) -> float:
    """Degrees a beam may lie outside a sector's bounds and still belong to it (as the C++).

    1 % of a beam step, at least 1e-4 degrees: a LaserScan's float32 angle_min and angle_increment
    move a beam by up to ~4e-5 degrees, and a bound that falls on a beam must still select it.
    """
    return max(0.01 * abs(angle_increment) / _DEG, 1e-4)


def _beam_degrees(angle_min: float, angle_increment: float, i: int, tol: float) -> float:
    """Beam i's angle in degrees, wrapped to (-180, 180] (within the tolerance), as the C++."""
    a = math.remainder((angle_min + i * angle_increment) / _DEG, 360.0)
    return a + 360.0 if a <= -180.0 + tol else a


def _beams_in(num_beams: int, angle_min: float, angle_increment: float, lo: float, hi: float) -> List[int]:
    """The beams in [lo, hi] degrees (within the tolerance), as the C++ BeamsIn."""
    tol = sector_tolerance(angle_increment)
    return [i for i in range(num_beams) if lo - tol <= _beam_degrees(angle_min, angle_increment, i, tol) <= hi + tol]


def _nearest_beam(num_beams: int, angle_min: float, angle_increment: float, angle: float) -> int:
    """The scan beam nearest direction `angle` (radians), -1 when none lies within half a step;
    the nearer of two, the lower index on a tie (as the C++ NearestBeam)."""
    best, best_err = -1, 0.0
    for turns in range(-2, 3):
        d = (angle + turns * 2 * math.pi - angle_min) / angle_increment
        k = math.floor(d + 0.5)
        err = abs(d - k)
        if k < 0 or k >= num_beams:
            continue
        if best < 0 or err < best_err or (err == best_err and k < best):
            best, best_err = int(k), err
    return best


def _g(x: float) -> str:
    return "%g" % x  # as C's %g


def scan_layout_problem(num_beams: int, angle_min: float, angle_increment: float, range_min: float,
                        range_max: float, config: PerceptionConfig | None = None,
                        trained: Tuple[int, float, float] | None = None) -> Optional[str]:
    """Why scans of this layout cannot give the states a table trained with `config` and the LiDAR
    `trained` = (num_beams, angle_min, angle_increment) (None: this layout) would for the same
    surroundings, or None; the same text as the C++ ScanLayoutProblem."""
    c = config or PerceptionConfig()
    t = trained or (num_beams, angle_min, angle_increment)
    if not range_max > range_min:
        return f"range_max {_g(range_max)} m is not above range_min {_g(range_min)} m"
    needed = max(c.far_above, c.fit_max_range)
    if range_max < needed:
        return (f"range_max {_g(range_max)} m is below the {_g(needed)} m the table's perception reads "
                f"(far_above {_g(c.far_above)} m, fit_max_range {_g(c.fit_max_range)} m)")
    # Beams over more than one turn (an angle_increment of 2 pi: every beam straight ahead) were
    # each "within half a step" of any direction, and the robot drove by them.
    span = abs(angle_increment) * (num_beams - 1)
    if num_beams > 1 and span > 2 * math.pi + abs(angle_increment) / 2:
        return (f"beams over {_g(span / _DEG)} degrees, more than one turn ({num_beams} beams "
                f"{_g(abs(angle_increment) / _DEG)} degrees apart)")
    tol = sector_tolerance(t[2])
    for name, lo, hi in (("front", c.front_from, c.front_to),
                         ("front_right", c.front_right_from, c.front_right_to),
                         ("right", c.right_from, c.right_to),
                         ("orientation fit", c.fit_from, c.fit_to)):
        for i in _beams_in(*t, lo, hi):
            if _nearest_beam(num_beams, angle_min, angle_increment, t[1] + i * t[2]) < 0:
                return (f"no beam within half a step of {_g(_beam_degrees(t[1], t[2], i, tol))} degrees: "
                        f"the scan does not cover the {name} sector ({_g(lo)} to {_g(hi)} degrees)")
    return None


def _solve_ldlt(sxx: float, sx: float, n: float, sxy: float, sy: float) -> float:
    """The slope m of Eigen's LDLT solve of [[sxx, sx], [sx, n]] [m, c] = [sxy, sy]."""
    a = [[sxx, sx], [sx, n]]
    b = [sxy, sy]
    swap = abs(n) > abs(sxx)  # Eigen pivots on the largest diagonal (first on ties)
    if swap:
        a = [[n, sx], [sx, sxx]]
        b = [sy, sxy]
    d0 = a[0][0]
    l10 = a[1][0] / d0 if d0 != 0 else a[1][0]
    d1 = a[1][1] - l10 * (d0 * l10)
    y0 = b[0]
    y1 = b[1] - l10 * y0
    tiny = np.finfo(np.float64).tiny
    y0 = y0 / d0 if abs(d0) > tiny else 0.0
    y1 = y1 / d1 if abs(d1) > tiny else 0.0
    x1 = y1
    x0 = y0 - l10 * x1
    return x1 if swap else x0


def _finite(name: str, value) -> float:
    # A number, not text or a bool that float() would also take: the encoder computes with it as is.
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name}: expected a finite number, got {value!r}")
    v = float(value)
    if not math.isfinite(v):
        raise ValueError(f"{name}: expected a finite number, got {value!r}")
    return v


def _check_layout(num_beams, angle_min, angle_increment, range_min, c: PerceptionConfig) -> None:
    """The same bounds as the C++ configuration (src/io/config_validate.cpp), one clear line each."""
    if isinstance(num_beams, bool) or not isinstance(num_beams, (int, np.integer)):
        raise ValueError(f"num_beams: expected an integer, got {num_beams!r}")
    if not 1 <= num_beams <= 100000:
        raise ValueError(f"num_beams: expected 1 to 100000 beams, got {num_beams}")
    if abs(_finite("angle_min", angle_min)) > 2 * math.pi:
        raise ValueError(f"angle_min: expected at most 2 pi radians in magnitude, got {angle_min!r}")
    inc = _finite("angle_increment", angle_increment)
    if not 1e-5 <= abs(inc) <= 2 * math.pi:
        raise ValueError(f"angle_increment: expected 1e-5 to 2 pi radians in magnitude, got {angle_increment!r}")
    if not 0 <= _finite("range_min", range_min) < 1000:
        raise ValueError(f"range_min: expected 0 to 1000 meters (the longest LiDAR range), got {range_min!r}")
    for name in ("front", "front_right", "right", "fit"):
        lo = _finite(f"perception.{name}_from", getattr(c, f"{name}_from"))
        hi = _finite(f"perception.{name}_to", getattr(c, f"{name}_to"))
        if not -180 <= lo <= hi <= 180:
            raise ValueError(f"perception.{name}_from/_to: expected -180 <= from <= to <= 180 degrees, got {lo} and {hi}")
    for name in ("close_below", "far_above", "fit_max_range", "aligned_within"):
        if _finite(f"perception.{name}", getattr(c, name)) <= 0:
            raise ValueError(f"perception.{name}: expected a positive value, got {getattr(c, name)!r}")
    if not isinstance(c.fit_min_points, (int, np.integer)) or c.fit_min_points < 1:
        raise ValueError(f"perception.fit_min_points: expected a positive integer, got {c.fit_min_points!r}")


class StateEncoder:
    """Scan -> Observation -> state index, for one beam layout.

    The layout is that of a ``sensor_msgs/LaserScan``: beam i points at ``angle_min + i *
    angle_increment`` in the robot frame (x forward, y left, counter-clockwise positive). Given the
    layout the table was trained with, ``trained_layout`` = (num_beams, angle_min, angle_increment)
    (or (angle_min, angle_increment) with this scan's number of beams), each trained sector beam
    reads the scan's beam nearest its direction, at the trained angle (as the C++ Perception with
    a trained and a scan LiDAR): a scan with a beam in every trained direction (-pi..pi, 720 beams,
    clockwise, float32 angles) reads the trained readings bit for bit.
    """

    def __init__(
        self,
        num_beams: int = 360,
        angle_min: float = 0.0,
        angle_increment: float = math.pi / 180.0,
        range_min: float = 0.2,
        config: PerceptionConfig | None = None,
        trained_layout: Tuple[float, ...] | None = None,
        range_max: float = math.inf,
    ) -> None:
        """Readings above `range_max` (a driver's value for no return) are no return."""
        c = config or PerceptionConfig()
        _check_layout(num_beams, angle_min, angle_increment, range_min, c)
        self.config = c
        self.num_beams = num_beams
        if trained_layout is None:
            trained_layout = (num_beams, angle_min, angle_increment)
        elif len(trained_layout) == 2:
            trained_layout = (num_beams, *trained_layout)
        t = (int(trained_layout[0]), float(trained_layout[1]), float(trained_layout[2]))
        _check_layout(t[0], t[1], t[2], range_min, c)
        self.trained_layout = t
        self.range_min = float(np.float32(range_min))  # the C++ compares with a float32 copy
        rm = float(range_max)
        self.range_max = math.inf if math.isnan(rm) else float(np.float32(rm))

        def scan_beams(lo: float, hi: float) -> List[int]:
            return [_nearest_beam(num_beams, angle_min, angle_increment, t[1] + i * t[2])
                    for i in _beams_in(*t, lo, hi)]

        self.front = scan_beams(c.front_from, c.front_to)
        self.front_right = scan_beams(c.front_right_from, c.front_right_to)
        self.right = scan_beams(c.right_from, c.right_to)
        self.fit = scan_beams(c.fit_from, c.fit_to)
        trained_fit = _beams_in(*t, c.fit_from, c.fit_to)
        self.fit_cos = [math.cos(t[1] + i * t[2]) for i in trained_fit]
        self.fit_sin = [math.sin(t[1] + i * t[2]) for i in trained_fit]
        self.aligned = c.aligned_within * _DEG

    @classmethod
    def for_scan(cls, msg, config: PerceptionConfig | None = None,
                 trained_layout: Tuple[float, float] | None = None) -> "StateEncoder":
        """An encoder for the layout of a LaserScan-like message."""
        return cls(len(msg.ranges), msg.angle_min, msg.angle_increment, msg.range_min, config, trained_layout,
                   getattr(msg, "range_max", math.inf))

    def _bin(self, r: float) -> int:
        if r < self.config.close_below:
            return 0
        if r > self.config.far_above:
            return 2
        return 1

    def _min(self, scan: np.ndarray, beams: Sequence[int]) -> float:
        m = math.inf
        for i in beams:
            v = float(scan[i]) if i >= 0 else math.inf
            if v >= self.range_min and v <= self.range_max and v < m:  # NaN compares false: ignored
                m = v
        return m

    def perceive(self, ranges: Iterable[float]) -> Observation:
        """The observation of one scan (ranges in meters, as float32 like a LaserScan)."""
        raw = np.asarray(ranges)
        if raw.dtype.kind in "bcSUV":
            # Complex ranges lost their imaginary part, bools read as 1 m, text was parsed.
            raise ValueError(f"ranges: expected real numbers in meters, got an array of {raw.dtype}")
        scan = np.asarray(raw, dtype=np.float32)
        if scan.shape != (self.num_beams,):
            raise ValueError(f"expected {self.num_beams} ranges, got shape {scan.shape}")
        front = self._min(scan, self.front)
        front_right = self._min(scan, self.front_right)
        right = self._min(scan, self.right)
        sxx = sx = sxy = sy = 0.0
        n = 0
        for k, i in enumerate(self.fit):
            r = float(scan[i]) if i >= 0 else math.inf
            near = r < self.config.fit_max_range and r >= self.range_min and r <= self.range_max
            x = r * self.fit_cos[k] if near else 0.0
            y = r * self.fit_sin[k] if near else 0.0
            sxx += x * x
            sx += x
            sxy += x * y
            sy += y
            n += 1 if near else 0
        bins = (self._bin(front), self._bin(front_right), self._bin(right))
        if n < self.config.fit_min_points:
            return Observation(front, front_right, right, 0.0, n, *bins, 1)
        spread = sxx - sx * sx / n
        if spread <= 1e-12 * max(1.0, sxx):
            phi = math.pi / 2
        else:
            phi = math.atan(_solve_ldlt(sxx, sx, float(n), sxy, sy))
        orientation = 0 if phi < -self.aligned else 2 if phi > self.aligned else 1
        return Observation(front, front_right, right, phi, n, *bins, orientation)

    def state(self, ranges: Iterable[float]) -> int:
        return self.perceive(ranges).state


def action_command(action: int, linear=ACTIONS_LINEAR, angular=ACTIONS_ANGULAR) -> Tuple[float, float]:
    """(v m/s, w rad/s) of action 0..8 (index 3 * iv + iw)."""
    action = _index("action", action, NUM_ACTIONS)
    return linear[action // 3], angular[action % 3]


def greedy_command(q: np.ndarray, state: int, linear=ACTIONS_LINEAR, angular=ACTIONS_ANGULAR) -> Tuple[float, float]:
    """The greedy action's command; ties go to the first action, as numpy's argmax."""
    return action_command(int(np.argmax(q[_index("state", state, NUM_STATES)])), linear, angular)


def _action_name(linear, angular, action: int) -> str:
    # As the C++ ActionName: printf's "v%.3g_w%+.3f".
    return "v%.3g_w%+.3f" % (linear[action // 3], angular[action % 3])


# ASCII digits only: \d of a str pattern also takes full-width and other Unicode digits.
_DECIMAL = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?\Z", re.ASCII)
# The white space the C++ readers trim around a field (str.strip() also takes U+00A0 and others).
_ASCII_SPACE = " \t\r\n\f\v"


def _npy_header(path: str, f):
    """The header of an NPY file, checked as the C++ reader checks it before a byte of data is
    read: np.load made an array of the shape the header declares (a 100-byte file of shape
    (10**9, 9) asked for 67 GiB), took the last of a key given twice and ignored data beyond the
    table."""
    import ast
    from numpy.lib import format as npy_format
    version = npy_format.read_magic(f)
    if version not in ((1, 0), (2, 0), (3, 0)):
        raise ValueError(f"an NPY file of format version 1.0, 2.0 or 3.0, found {version[0]}.{version[1]}")
    start = f.tell()
    header_len_size = 2 if version == (1, 0) else 4
    raw_len = f.read(header_len_size)
    if len(raw_len) != header_len_size:
        raise ValueError("the file ends in its header")
    header_len = int.from_bytes(raw_len, "little")
    text = f.read(header_len)
    if len(text) != header_len:
        raise ValueError("the file ends in its header")
    tree = ast.parse(text.decode("latin1").strip(), mode="eval").body
    if not isinstance(tree, ast.Dict):
        raise ValueError("a header dictionary")
    keys = [k.value if isinstance(k, ast.Constant) else None for k in tree.keys]
    if sorted(map(str, keys)) != ["descr", "fortran_order", "shape"]:
        raise ValueError(f"header fields descr, fortran_order and shape only, found {len(keys)} fields")
    f.seek(start)
    if version == (1, 0):
        return npy_format.read_array_header_1_0(f)
    return npy_format.read_array_header_2_0(f)



def _double_holds(x: float) -> bool:
    """As the C++ number reader (strtod's ERANGE): finite, and 0 or at least the smallest normal
    double in magnitude (a denormal such as 5e-324 is refused there, so here too)."""
    try:
        x = float(x)
    except OverflowError:  # an int beyond a double (JSON's 1e400 is inf, 10**400 an int)
        return False
    return math.isfinite(x) and (x == 0 or abs(x) >= sys.float_info.min)


# What the C++ readers take of a text file (include/wallfollow/io.hpp, kMaxTextFileBytes).
MAX_TEXT_FILE_BYTES = 4 << 20


def read_text(path: str) -> str:
    """A UTF-8 text file as the C++ readers take it (src/core/text.cpp, TextEncodingProblem): a
    UTF-8 byte-order mark is dropped; UTF-16 or UTF-32 text, a NUL byte or bytes that are not
    UTF-8 raise ValueError naming the file (not a UnicodeDecodeError from deep in a parser)."""
    with open(path, "rb") as f:
        data = f.read(MAX_TEXT_FILE_BYTES + 1)
    if len(data) > MAX_TEXT_FILE_BYTES:
        raise ValueError(f"{path}: a file of at most 4 MiB ({MAX_TEXT_FILE_BYTES} bytes), but it has more")
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    if data[:2] in (b"\xff\xfe", b"\xfe\xff") or data[:4] == b"\x00\x00\xfe\xff" or b"\x00" in data[:4]:
        raise ValueError(f"{path}: UTF-8 text, but the file is UTF-16 or UTF-32 (convert it, e.g. iconv -f UTF-16 -t UTF-8)")
    nul = data.find(b"\x00")
    if nul >= 0:
        line = data[:nul].count(b"\n") + 1
        raise ValueError(f"{path}:{line}: text without NUL bytes, but one is at byte {nul}")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data[: e.start].count(b"\n") + 1
        raise ValueError(f"{path}:{line}: UTF-8 text (byte {e.start} is not)") from None


def _load_qtable_python(path: str, linear, angular) -> np.ndarray:
    """The trainer's checks without the C++ module: shape, state order, action header, finite."""
    path = str(path)
    if path.endswith(".npy"):
        try:
            with open(path, "rb") as f:
                shape, fortran, dtype = _npy_header(path, f)
                if dtype not in (np.float64, np.float32):
                    raise ValueError(f"header field descr: '<f8' or '<f4', found {dtype}")
                if shape != (NUM_STATES, NUM_ACTIONS):
                    raise ValueError(f"header field shape: (81, 9), found {shape}")
                want = NUM_STATES * NUM_ACTIONS * dtype.itemsize
                # One byte past the table tells data beyond it without reading it all.
                data = f.read(want + 1)
        except OSError as e:
            raise ValueError(f"{path}: a readable file ({e.strerror})") from None
        except Exception as e:  # numpy's header parser also raises TypeError, OverflowError, TokenError
            raise ValueError(f"{path}: expected an NPY table ({type(e).__name__}: {e})") from None
        if len(data) != want:
            found = "more" if len(data) > want else f"{len(data) / dtype.itemsize:g}"
            raise ValueError(f"{path}: 81 * 9 values after the header, found {found}")
        q = np.frombuffer(data, dtype=dtype).reshape(shape, order="F" if fortran else "C").astype(np.float64)
    elif path.endswith(".csv"):
        text = read_text(path)
        # Quotes are characters, as the C++ reader takes them: '"1"' is not the number 1.
        reader = csv.reader(io.StringIO(text, newline=""), quoting=csv.QUOTE_NONE)
        rows = [(n, r) for n, r in enumerate(reader, 1) if any(c.strip(_ASCII_SPACE) for c in r)]
        if not rows:
            raise ValueError(f"{path}:1: a header 'state' followed by 9 action columns")
        n, header = rows[0]
        if len(header) != 1 + NUM_ACTIONS or header[0].strip(_ASCII_SPACE) != "state":
            raise ValueError(f"{path}:{n}: a header 'state' followed by 9 action columns")
        for a in range(NUM_ACTIONS):
            want = _action_name(linear, angular, a)
            if header[1 + a].strip(_ASCII_SPACE) != want:
                raise ValueError(f"{path}:{n}: column {a + 2} of the header: action '{want}', found '{header[1 + a].strip(_ASCII_SPACE)}'")
        body = rows[1:]
        if len(body) != NUM_STATES:
            line = body[NUM_STATES][0] if len(body) > NUM_STATES else (body[-1][0] if body else n)
            raise ValueError(f"{path}:{line}: exactly 81 state rows, found {len(body)}")
        q = np.zeros((NUM_STATES, NUM_ACTIONS))
        for s, (n, row) in enumerate(body):
            if len(row) != 1 + NUM_ACTIONS:
                raise ValueError(f"{path}:{n}: a state name and 9 values, found {len(row)} columns")
            if row[0].strip(_ASCII_SPACE) != state_name(s):
                raise ValueError(f"{path}:{n}: expected state '{state_name(s)}' in row {s}, found '{row[0]}'")
            for a in range(NUM_ACTIONS):
                cell = row[1 + a].strip(_ASCII_SPACE)
                try:
                    # The C++ reader's decimal notation: float() alone also takes 1_000 and 'infinity'.
                    if not _DECIMAL.match(cell) or not _double_holds(float(cell)):
                        raise ValueError(cell)
                    q[s, a] = float(cell)
                except ValueError:
                    raise ValueError(f"{path}:{n}: a finite number in column {a + 2}, found '{cell}'") from None
    else:
        raise ValueError(f"{path}: a Q-table file ending in .csv or .npy")
    bad = np.argwhere(~np.isfinite(q))
    if len(bad):
        s, a = bad[0]
        raise ValueError(f"{path}: a table of finite values, found {q[s, a]} at state {s}, action {a}")
    return q


def load_qtable(path: str, linear=ACTIONS_LINEAR, angular=ACTIONS_ANGULAR) -> np.ndarray:
    """A (81, 9) float64 table from the trainer's qtable.npy or qtable.csv, with the trainer's
    checks (shape, state order, finite values, a CSV header naming the actions in order). Uses the
    C++ loader when the bindings are built; raises ValueError naming the file (and line)."""
    try:
        from . import _core  # the trainer's own loader, when built
    except ImportError:
        return _load_qtable_python(path, linear, angular)
    settings = {"actions.linear": ",".join(repr(float(v)) for v in linear),
                "actions.angular": ",".join(repr(float(w)) for w in angular)}
    return _core.load_qtable(str(path), "report", settings)


def unvisited_states(q: np.ndarray) -> List[int]:
    """States whose row is all zeros: never updated (unless the trainer filled a fallback)."""
    return [s for s in range(NUM_STATES) if not np.any(q[s])]
