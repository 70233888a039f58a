#!/usr/bin/env python3
"""Writes a hand-written rule table over the report's 81 states and 9 actions as a Q-table CSV
(1 for the rule's action, 0 elsewhere): the baseline scripts/study compares the learned tables
with (docs/learning-study.md).

Usage: scripts/rule_table.py OUT.csv    (- writes the table to standard output)
The file is written whole or not at all (a temporary file beside it, then renamed); an error is
one line and exit status 2 (a bad path) or 1 (the disk failed)."""
import errno
import os
import sys
import tempfile

PROGRAM = "rule_table.py"

CLOSE, GOOD, FAR = 0, 1, 2  # distance bins
LEFT_BIASED, ALIGNED, RIGHT_BIASED = 0, 1, 2  # orientation of the right wall
SPEEDS = ("0.2", "0.5", "0.8")  # m/s, the report's (and the default recipe's) linear speeds
TURNS = ("-0.785", "+0.000", "+0.785")  # rad/s: right, straight, left


def action(speed, turn):  # speed 0..2, turn 0 right, 1 straight, 2 left
    return 3 * speed + turn


def rule(front, front_right, right, orientation):
    """What a careful engineer does in each state, most urgent first."""
    if front == CLOSE or front_right == CLOSE:
        return action(0, 2)  # a wall close ahead: turn left slowly
    if right == CLOSE:  # too near the wall on the right: away from it, unless already leaving
        if orientation == LEFT_BIASED:
            return action(1, 1) if front == FAR else action(0, 1)
        return action(1, 2) if front == FAR else action(0, 2)
    if front == GOOD:  # a wall ahead within 1 m: start the left turn
        return action(0, 2) if orientation == RIGHT_BIASED else action(1, 2)
    if right == GOOD:  # following: straight along it, correcting the heading
        if orientation == ALIGNED:
            return action(2, 1) if front_right == FAR else action(1, 1)
        return action(1, 2) if orientation == RIGHT_BIASED else action(1, 0)
    if front_right == GOOD:  # the wall is ahead on the right: keep going towards it
        return action(1, 0) if orientation == LEFT_BIASED else action(1, 1)
    # Nothing near on the right: the wall ended (or was lost): turn right round its end.
    return action(1, 0) if front == FAR else action(0, 0)


def table_text():
    bins = ("Close", "Good", "Far")
    orientations = ("left_biased", "aligned", "right_biased")
    lines = ["state," + ",".join(f"v{v}_w{w}" for v in SPEEDS for w in TURNS)]
    for s in range(81):  # state index ((front * 3 + front_right) * 3 + right) * 3 + orientation
        f, fr, r, o = s // 27, s // 9 % 3, s // 3 % 3, s % 3
        a = rule(f, fr, r, o)
        name = f"{bins[f]}/{bins[fr]}/{bins[r]}/{orientations[o]}"
        lines.append(name + "," + ",".join("1" if k == a else "0" for k in range(9)))
    return "\n".join(lines) + "\n"


def write_atomic(path, text):
    """Writes `text` to `path` through a temporary file beside it and a rename, so a reader never
    sees half a table; a device or FIFO (/dev/stdout) is written in place; a symlink is kept and
    its target replaced."""
    if os.path.exists(path) and not os.path.isfile(path):
        if os.path.isdir(path):
            raise IsADirectoryError(errno.EISDIR, "a file to write, but it is a folder", path)
        with open(path, "w") as out:
            out.write(text)
        return
    target = os.path.realpath(path)
    folder = os.path.dirname(target) or "."
    if not os.path.isdir(folder):
        raise FileNotFoundError(errno.ENOENT, f"a file in an existing folder, but {folder} is not one",
                                path)
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(target) + ".tmp.", dir=folder)
    try:
        with os.fdopen(fd, "w") as out:
            out.write(text)
            out.flush()
            os.fsync(out.fileno())
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, target)
    except BaseException:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        raise


def _umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


def main(argv):
    if len(argv) == 1 and argv[0] in ("-h", "--help"):
        print(__doc__.strip())
        return 0
    if len(argv) != 1 or argv[0] == "" or (argv[0].startswith("-") and argv[0] != "-"):
        what = "no output file" if not argv else f"unexpected arguments {' '.join(argv)!r}"
        print(f"{PROGRAM}: {what}: usage: scripts/rule_table.py OUT.csv (- for standard output)",
              file=sys.stderr)
        return 2
    out = argv[0]
    text = table_text()
    try:
        if out == "-":
            sys.stdout.write(text)
            sys.stdout.flush()
        else:
            write_atomic(out, text)
    except OSError as e:
        machine = e.errno in (errno.ENOSPC, errno.EDQUOT, errno.EIO, errno.EROFS)
        reason = e.strerror or str(e)
        print(f"{PROGRAM}: {out}: cannot write ({reason})", file=sys.stderr)
        return 1 if machine else 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
