"""A fake rclpy for testing wallfollow_ros2 without ROS 2: records what the node does.

Parameters are typed as rclpy types them (the default's type, unless the descriptor allows
dynamic typing); publishing after shutdown raises, as on current rclpy.
"""
EVENTS = []  # ("publish", topic, msg), ("shutdown",), ...
OVERRIDES = {}  # parameter values as a launch file would give them
SPIN = None  # called by spin(node); default: raise KeyboardInterrupt (Ctrl-C)
_ok = False
INIT_KWARGS = {}


def init(args=None, **kwargs):
    global _ok
    _ok = True
    INIT_KWARGS.clear()
    INIT_KWARGS.update(kwargs)


def ok():
    return _ok


def shutdown():
    global _ok
    if not _ok:
        raise RuntimeError("rclpy.shutdown() called twice")
    _ok = False
    EVENTS.append(("shutdown",))


def try_shutdown():
    if _ok:
        shutdown()


def spin(node):
    if SPIN is None:
        raise KeyboardInterrupt
    SPIN(node)


def reset():
    global _ok, SPIN
    EVENTS.clear()
    OVERRIDES.clear()
    INIT_KWARGS.clear()
    SPIN = None
    _ok = False
