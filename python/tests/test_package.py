"""The package as `pip install .` installs it (tests/pip_test.sh sets WALLFOLLOW_INSTALLED): the
bindings built for this Python, the maps as package data, WallFollow-v0 registered on import."""

import os
import sys

import pytest

pytestmark = pytest.mark.skipif(not os.environ.get("WALLFOLLOW_INSTALLED"),
                                reason="run by tests/pip_test.sh on an installed package")


def test_the_bindings_are_built_for_this_python_and_installed_beside_the_package():
    import wallfollow
    from wallfollow import _core

    site = os.path.dirname(os.path.dirname(wallfollow.__file__))
    assert site.startswith(sys.prefix), wallfollow.__file__
    assert os.path.dirname(_core.__file__) == os.path.dirname(wallfollow.__file__)
    assert f"cpython-{sys.version_info[0]}{sys.version_info[1]}" in os.path.basename(_core.__file__)


def test_the_shipped_maps_are_package_data():
    import wallfollow

    for name in ("largemaze", "u_turn", "turtlebot3_world"):
        path = wallfollow.map_path(name)
        assert path.startswith(wallfollow.MAPS_DIR), path
        assert wallfollow.load_map(path).tasks


def test_gymnasium_make_works_after_import_anywhere(tmp_path, monkeypatch):
    gymnasium = pytest.importorskip("gymnasium")
    monkeypatch.chdir(tmp_path)  # no maps/ folder here
    import wallfollow  # noqa: F401  (registers WallFollow-v0)

    env = gymnasium.make("WallFollow-v0")
    obs, info = env.reset(seed=3)
    assert obs.shape == (360,) and 0 <= info["state"] < 81
    obs, reward, terminated, truncated, info = env.step(4)
    assert obs.dtype.name == "float32"
    small = gymnasium.make("WallFollow-v0", map_path=wallfollow.map_path("turtlebot3_world"),
                           robot="turtlebot3_burger")
    obs, _ = small.reset(seed=0)
    assert small.unwrapped._env.range_max == 3.5
