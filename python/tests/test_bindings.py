"""The C++ simulator from Python: Gymnasium-style Env, the vectorised VecEnv, train and evaluate
returning the CLIs' numbers. Skipped when the bindings are not built."""

import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

wallfollow = pytest.importorskip("wallfollow")
if not hasattr(wallfollow, "VecEnv"):
    pytest.skip("wallfollow._core is not built", allow_module_level=True)

SRC = os.path.join(os.path.dirname(__file__), "..", "..")
MAZE = os.path.join(SRC, "maps", "largemaze.yaml")
UTURN = os.path.join(SRC, "maps", "u_turn.yaml")
BIN = os.environ.get("WALLFOLLOW_BIN", "")


def test_env_follows_the_gymnasium_api_and_is_deterministic():
    m = wallfollow.load_map(MAZE)
    assert m.name == "largemaze" and m.tasks == ["maze_loop"]
    runs = []
    for _ in range(2):
        env = wallfollow.Env(m, seed=3)
        obs, info = env.reset()
        assert obs.shape == (360,) and obs.dtype == np.float32 and 0 <= info["state"] < 81
        seq = [obs]
        for k in range(50):
            obs, reward, terminated, truncated, info = env.step(k % 9)
            seq.append(obs)
            if terminated or truncated:
                obs, info = env.reset()
        runs.append(np.array(seq))
    assert np.array_equal(runs[0], runs[1])
    state_env = wallfollow.Env(m, observation="state")
    s, _ = state_env.reset(seed=1)
    assert isinstance(s, int)
    with pytest.raises(ValueError):
        state_env.step(9)


def test_vecenv_is_the_same_for_any_thread_count_and_auto_resets():
    m = wallfollow.load_map(MAZE)
    out = []
    for threads in (1, 2):
        vec = wallfollow.VecEnv(16, m, seed=7, threads=threads, settings={"train.max_steps": 30})
        obs, info = vec.reset(seed=7)
        assert obs.shape == (16, 360) and info["state"].shape == (16,)
        rng = np.random.default_rng(0)
        frames, ends = [], 0
        for _ in range(80):
            obs, rew, term, trunc, info = vec.step(rng.integers(0, 9, size=16))
            frames.append(obs.copy())
            ends += int(term.sum() + trunc.sum())
        out.append((np.array(frames), ends))
    assert np.array_equal(out[0][0], out[1][0])
    assert out[0][1] >= 16  # every env ended at least once (30-step limit): auto-reset works
    with pytest.raises(ValueError):
        vec.step(np.zeros(3, dtype=np.int32))


@pytest.mark.skipif(not BIN, reason="WALLFOLLOW_BIN not set")
def test_train_and_evaluate_return_the_clis_numbers(tmp_path):
    r = wallfollow.train([MAZE], preset="report", seed=5)
    subprocess.run([os.path.join(BIN, "wallfollow-train"), "--preset", "report", "--seed", "5",
                    "--map", MAZE, "--out", str(tmp_path), "--no-figures", "--quiet"], check=True,
                   stdout=subprocess.DEVNULL)
    assert np.array_equal(r["qtable"], np.load(tmp_path / "qtable.npy"))
    assert r["episodes"] == len(open(tmp_path / "episodes.csv").readlines()) - 1
    py = wallfollow.evaluate(r["qtable"], UTURN)
    subprocess.run([os.path.join(BIN, "wallfollow-eval"), "--qtable", str(tmp_path / "qtable.npy"),
                    "--map", UTURN, "--config", str(tmp_path / "config.yaml"), "--json",
                    str(tmp_path / "e.json")], check=True, stdout=subprocess.DEVNULL)
    cli = json.load(open(tmp_path / "e.json"))["tasks"]
    assert [t["steps"] for t in py] == [t["steps"] for t in cli]
    assert [t["success"] for t in py] == [t["success"] for t in cli]


def test_gymnasium_check_env():
    gymnasium = pytest.importorskip("gymnasium")
    from gymnasium.utils.env_checker import check_env

    import wallfollow.gym

    wallfollow.gym.register()
    env = gymnasium.make("WallFollow-v0", map_path=MAZE).unwrapped
    check_env(env, skip_render_check=True)


def test_gymnasium_make_works_after_import_with_the_shipped_map_and_default_preset():
    gymnasium = pytest.importorskip("gymnasium")
    import wallfollow  # registers WallFollow-v0

    env = gymnasium.make("WallFollow-v0").unwrapped
    assert env._env.num_beams == 360
    obs, info = env.reset(seed=1)
    assert obs.shape == (360,) and 0 <= info["state"] < 81
    # The default preset truncates at 3000 steps, the report's at 50000.
    assert wallfollow.resolve_config("default")["train.max_steps"] == "3000"
    assert wallfollow.map_path("largemaze").endswith("largemaze.yaml")


def test_robot_profiles_are_exposed_with_their_settings():
    tb = wallfollow.robot_profile("turtlebot3_burger")
    assert tb["lidar.range_min"] == 0.12 and tb["lidar.range_max"] == 3.5
    assert tb["actions.linear"] == [0.05, 0.13, 0.22] and tb["world.robot_radius"] == 0.105
    assert wallfollow.robot_profiles()["turtlebot3_burger"]["length_scale"] == 0.4
    cfg = wallfollow.resolve_config("default", "turtlebot3_burger")
    # The default recipe's Close band (0.35 m) scaled with the robot, as the report's 0.5 m is to 0.2 m.
    assert cfg["perception.close_below"] == "0.14" and cfg["train.suite"] == "gen:90:100000:0.4"
    assert wallfollow.resolve_config("report", "turtlebot3_burger")["perception.close_below"] == "0.2"
    env = wallfollow.Env(wallfollow.load_map(wallfollow.map_path("turtlebot3_world")),
                         robot="turtlebot3_burger")
    obs, _ = env.reset(seed=0)
    assert np.all(np.isinf(obs) | (obs <= 3.5))
    with pytest.raises(ValueError, match="turtlebot3_burger"):
        wallfollow.Env(wallfollow.load_map(MAZE), robot="roomba")
    r = wallfollow.train([wallfollow.map_path("turtlebot3_world")], preset="report", seed=2,
                         robot="turtlebot3_burger")
    p = wallfollow.parse_policy(r["policy"])
    assert p.robot == "turtlebot3_burger"
    np.testing.assert_array_equal(p.q, r["qtable"])


def test_stepping_before_reset_raises_instead_of_crashing():
    m = wallfollow.load_map(MAZE)
    with pytest.raises(ValueError, match="reset"):
        wallfollow.Env(m).step(0)
    with pytest.raises(ValueError, match="reset"):
        wallfollow.VecEnv(4, m).step(np.zeros(4, dtype=np.int64))


def test_a_none_map_raises_instead_of_crashing():
    # pybind11 passed None as an empty map handle, which the constructors dereferenced (signal 11).
    for make in (lambda: wallfollow.Env(None), lambda: wallfollow.VecEnv(4, None)):
        with pytest.raises(TypeError):
            make()


def test_vecenv_refuses_float_and_out_of_range_actions_and_unbounded_sizes():
    m = wallfollow.load_map(MAZE)
    vec = wallfollow.VecEnv(4, m, threads=2)
    vec.reset(seed=1)
    with pytest.raises(TypeError, match="integer actions"):
        vec.step(np.array([0.5, 1, 2, 3]))
    for bad in (np.array([0, 1, 2, 9]), np.array([0, 1, 2, -1]), np.array([0, 1, 2, 2**32 + 1]),
                np.array([0, 1, 2, 2**63 + 5], dtype=np.uint64)):
        with pytest.raises(ValueError, match="actions in 0..8"):
            vec.step(bad)
    # A uint64 is shown as given (2^63 read -9223372036854775808).
    with pytest.raises(ValueError, match="got 9223372036854775808 at index 3"):
        vec.step(np.array([0, 1, 2, 2**63], dtype=np.uint64))
    with pytest.raises(TypeError, match="map_path: a shipped map's name"):
        wallfollow.map_path(3)  # was an AttributeError
    vec.step(np.array([0, 1, 2, 8], dtype=np.uint8))  # any integer dtype in range is fine
    with pytest.raises(TypeError):
        wallfollow.Env(m).step(1.5)
    for n, threads in ((0, 1), (10**6, 1), (4, 0), (4, 3000)):
        with pytest.raises(ValueError, match="VecEnv"):
            wallfollow.VecEnv(n, m, threads=threads)


def test_vecenv_from_many_python_threads_is_serialised_not_corrupted():
    import threading

    m = wallfollow.load_map(MAZE)
    vec = wallfollow.VecEnv(8, m, threads=2, settings={"train.max_steps": 40})
    vec.reset(seed=3)
    errors = []

    def hammer(k):
        rng = np.random.default_rng(k)
        try:
            for i in range(60):
                if i % 25 == 0:
                    vec.reset(seed=k)
                obs, rew, term, trunc, info = vec.step(rng.integers(0, 9, size=8))
                assert obs.shape == (8, 360) and np.all(np.isfinite(rew))
        except Exception as e:  # noqa: BLE001 - collected for the assertion below
            errors.append(e)

    threads = [threading.Thread(target=hammer, args=(k,)) for k in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    # Still deterministic after the storm.
    a = vec.reset(seed=9)[0]
    b = wallfollow.VecEnv(8, m, threads=1, settings={"train.max_steps": 40}).reset(seed=9)[0]
    assert np.array_equal(a, b)


def test_threaded_stress_every_binding_at_once_gives_the_serial_results():
    # Python threads using the bindings together, as a careless program would: one VecEnv shared
    # by all, VecEnvs made and dropped (their worker pools started and joined), private Envs,
    # train() (which releases the GIL) and evaluate(). Under the sanitizer build (.ci/run) this is
    # the race and lifetime check of the bindings; everywhere it checks that each result equals
    # the same call made alone.
    import threading

    m = wallfollow.load_map(MAZE)
    shared = wallfollow.VecEnv(6, m, threads=3, settings={"train.max_steps": 30})
    shared.reset(seed=1)
    settings = {"train.max_episodes": 4}
    alone_train = wallfollow.train([UTURN], preset="report", seed=7, settings=settings)["qtable"]
    alone_eval = [t["steps"] for t in wallfollow.evaluate(alone_train, UTURN)]
    env = wallfollow.Env(m, seed=2)
    env.reset()
    alone_env = [env.step(k % 9)[1] for k in range(50)]
    errors = []

    def worker(k):
        rng = np.random.default_rng(k)
        try:
            for i in range(4):
                shared.step(rng.integers(0, 9, size=6))
                own = wallfollow.VecEnv(4, m, threads=2, settings={"train.max_steps": 20})
                own.reset(seed=k)
                for _ in range(5):
                    own.step(rng.integers(0, 9, size=4))
                del own
                if (k + i) % 2 == 0:
                    q = wallfollow.train([UTURN], preset="report", seed=7, settings=settings)["qtable"]
                    assert np.array_equal(q, alone_train)
                    assert [t["steps"] for t in wallfollow.evaluate(q, UTURN)] == alone_eval
                else:
                    e = wallfollow.Env(m, seed=2)
                    e.reset()
                    assert [e.step(j % 9)[1] for j in range(50)] == alone_env
        except Exception as e:  # noqa: BLE001 - collected for the assertion below
            errors.append(e)

    threads = [threading.Thread(target=worker, args=(k,)) for k in range(6)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors


def test_evaluate_refuses_a_table_the_cli_would_refuse(tmp_path):
    with pytest.raises(ValueError, match="finite"):
        wallfollow.evaluate(np.full((81, 9), np.nan), UTURN)
    q = np.zeros((81, 9))
    q[5, 2] = np.inf
    with pytest.raises(ValueError, match="state 5, action 2"):
        wallfollow.evaluate(q, UTURN)
    # No tasks is not "passed 0 of 0", as in wallfollow-eval.
    (tmp_path / "walls.yaml").write_text("walls:\n  - points: [[0, 0], [4, 0]]\n")
    with pytest.raises(ValueError, match="at least one task"):
        wallfollow.evaluate(np.zeros((81, 9)), str(tmp_path / "walls.yaml"))


def test_train_stops_promptly_on_ctrl_c():
    import signal
    import threading
    import time

    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    start = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        wallfollow.train([MAZE], preset="report", seed=1,
                         settings={"train.max_episodes": 1000000, "train.return_threshold": 1e9})
    assert time.monotonic() - start < 5


def _interrupt_after(seconds):
    import signal
    import threading

    timer = threading.Timer(seconds, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_train_stops_promptly_on_ctrl_c_while_preparing_its_courses():
    import time

    start = time.monotonic()
    _interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):  # 3000 generated courses take a minute to prepare
        wallfollow.train([UTURN], preset="default", settings={"train.suite": "gen:3000:1"})
    assert time.monotonic() - start < 4


def test_evaluate_stops_promptly_on_ctrl_c(tmp_path):
    import time

    # Turning on the spot in a 100 m room until the 10^5 s time limit: 10^6 steps.
    (tmp_path / "room.yaml").write_text(
        "walls:\n  - points: [[-50, -50], [50, -50], [50, 50], [-50, 50], [-50, -50]]\n"
        "tasks:\n  - {name: spin, start: [0, 0, 0], goal: [40, 40, 0.3], time_limit: 100000}\n")
    q = np.zeros((81, 9))
    q[:, 2] = 1
    start = time.monotonic()
    _interrupt_after(0.5)
    with pytest.raises(KeyboardInterrupt):
        wallfollow.evaluate(q, str(tmp_path / "room.yaml"))
    assert time.monotonic() - start < 4


def test_paths_with_nul_lists_as_settings_and_tables_of_other_kinds():
    with pytest.raises(ValueError, match="NUL"):
        wallfollow.load_map(UTURN + "\0.yaml")  # would open u_turn.yaml
    with pytest.raises(ValueError, match="NUL"):
        wallfollow.evaluate(np.zeros((81, 9)), UTURN + "\0x")
    m = wallfollow.load_map(UTURN)
    env = wallfollow.Env(m, settings={"actions.linear": (0.2, 0.5, 0.8)})
    assert env.reset()[1]["steps"] == 0
    with pytest.raises(ValueError, match="a single value"):
        wallfollow.Env(m, settings={"train.alpha": [0.1]})
    with pytest.raises(TypeError, match="real numbers"):
        wallfollow.evaluate(np.zeros((81, 9), dtype=complex), UTURN)
    ones = np.ones((81, 9))
    assert wallfollow.evaluate(ones.tolist(), UTURN) == wallfollow.evaluate(ones, UTURN)
    wide = np.zeros((81, 18))
    wide[:, ::2] = np.arange(729).reshape(81, 9) % 7
    assert wallfollow.evaluate(wide[:, ::2], UTURN) == wallfollow.evaluate(wide[:, ::2].copy(), UTURN)


def test_paths_are_path_like_and_any_bytes_and_errors_quote_them(tmp_path):
    # pathlib.Path was "incompatible function arguments" to load_map, train, evaluate and
    # load_qtable; a file name that is not UTF-8 (os.listdir gives it with surrogates) could not
    # be named, an error quoting one had an empty message, and a Latin-1 map name made Map.name
    # raise UnicodeDecodeError (sixth hostile pass).
    path = pathlib.Path(UTURN)
    assert wallfollow.load_map(path).path == UTURN
    q = np.zeros((81, 9))
    assert wallfollow.evaluate(q, path) == wallfollow.evaluate(q, UTURN)
    odd = os.fsdecode(os.fsencode(tmp_path) + b"/caf\xe9.yaml")
    with open(UTURN, "rb") as f:
        text = f.read().replace(b"name: u_turn", b'name: "caf\xe9"', 1)
    with open(odd, "wb") as f:
        f.write(text)
    m = wallfollow.load_map(odd)
    assert m.path == odd and m.name == "caf\ufffd"
    with pytest.raises(wallfollow.InputError, match="caf\udce9.yamlx: a readable file"):
        wallfollow.load_map(odd + "x")
    with pytest.raises(TypeError):
        wallfollow.load_map(3)


def test_perceive_refuses_layouts_it_cannot_read():
    from wallfollow import _core

    scan = np.ones(360, np.float32)
    for bad in (dict(angle_increment=0.0), dict(angle_min=float("nan")), dict(range_min=float("inf"))):
        kw = dict(angle_min=0.0, angle_increment=math.pi / 180, range_min=0.1, range_max=10.0)
        kw.update(bad)
        with pytest.raises(ValueError):
            _core.perceive(scan, kw["angle_min"], kw["angle_increment"], kw["range_min"], kw["range_max"])
    with pytest.raises(ValueError, match="num_beams"):
        _core.perceive(scan, 0.0, math.pi / 180, 0.1, 10.0, trained=(10**9, 0.0, 1e-9))


def test_load_qtable_is_the_cpp_loader(tmp_path):
    from wallfollow import _core

    q = np.zeros((81, 9))
    np.save(tmp_path / "q.npy", q[::-1, :].copy().reshape(9, 81))
    with pytest.raises(ValueError, match="shape"):
        _core.load_qtable(str(tmp_path / "q.npy"))
    with pytest.raises(ValueError, match="q.npy"):
        wallfollow.load_qtable(str(tmp_path / "q.npy"))


def test_env_places_the_robot_in_free_space_and_takes_commands_within_the_action_bounds():
    m = wallfollow.load_map(UTURN)
    spec = m.task_specs[0]
    assert spec["name"] == m.tasks[0] and len(spec["start"]) == 3 and len(spec["goal"]) == 3
    env = wallfollow.Env(m)
    with pytest.raises(ValueError, match="reset"):
        env.command(0.5, 0.0)
    lidar = env.lidar
    assert lidar["num_beams"] == env.num_beams and lidar["range_min"] > 0 and env.control_period > 0
    obs, info = env.reset_to(*spec["start"])
    assert env.pose == pytest.approx(spec["start"]) and info["steps"] == 0
    obs2, collided, info = env.command(0.5, 0.0)
    x, y, yaw = env.pose
    dx, dy = x - spec["start"][0], y - spec["start"][1]
    assert not collided and info["steps"] == 1
    assert math.hypot(dx, dy) == pytest.approx(0.5 * env.control_period, rel=1e-3)
    # The same commands from the same pose: the same scans, bit for bit.
    again, _ = env.reset_to(*spec["start"])
    assert np.array_equal(again, obs) and np.array_equal(env.command(0.5, 0.0)[0], obs2)
    # Driving into the wall ahead collides.
    env.reset_to(spec["start"][0], spec["start"][1], spec["start"][2] - math.pi / 2)
    hit = False
    for _ in range(100):
        _, hit, _ = env.command(0.5, 0.0)
        if hit:
            break
    assert hit
    # Box2D's float32 velocities overflowed on 1e300 (a segfault); NaN compares false.
    for v, w in ((float("nan"), 0.0), (1e300, 0.0), (-1e30, 1e30), (0.5, 10.5)):
        with pytest.raises(ValueError, match="10 m/s"):
            env.command(v, w)
    with pytest.raises(ValueError, match="finite"):
        env.reset_to(0.0, float("inf"), 0.0)
    with pytest.raises(ValueError, match="finite"):
        env.reset_to(1e300, 0.0, 0.0)
    x0, y0 = m.bounds[0], m.bounds[1]  # a corner of the walls' bounding box: inside a wall
    with pytest.raises(ValueError, match="inside a wall"):
        env.reset_to(x0 + 0.01, y0 + 0.01, 0.0)


def test_bools_are_not_numbers_to_any_binding():
    # True is an int to Python: step(True) was action 1, command(True, 0) 1 m/s, seed=True seed 1.
    m = wallfollow.load_map(UTURN)
    env = wallfollow.Env(m)
    env.reset()
    for call in (lambda: env.step(True), lambda: env.step(np.True_), lambda: env.command(True, 0.0),
                 lambda: env.command(0.1, np.False_), lambda: env.reset(seed=True),
                 lambda: env.reset_to(True, 1.0, 0.0), lambda: wallfollow.Env(m, seed=True),
                 lambda: wallfollow.VecEnv(True, m), lambda: wallfollow.VecEnv(2, m, threads=True),
                 lambda: wallfollow.VecEnv(2, m).reset(seed=True),
                 lambda: wallfollow.evaluate(np.zeros((81, 9)), UTURN, seed=True)):
        with pytest.raises(TypeError):
            call()
    # numpy integers and floats are still numbers.
    env.step(np.int64(3))
    env.command(np.float32(0.1), 0)


def test_the_python_policy_loader_refuses_what_the_cpp_configuration_refuses():
    # Every policy setting at edge values: parse_policy (the ROS nodes' pure-Python loader) and the
    # C++ configuration (resolve_config, as the C++ loader validates a policy's settings) must agree.
    from wallfollow.policy import REPORT_SETTINGS

    values = [0, -0.0, -1, 5e-324, 1e-300, 1e-4, 0.5, 1.5, 11, 360.0, 1001, 1e308, True]
    disagree = []
    for key, default in REPORT_SETTINGS.items():
        tried = [[v, v, v] for v in values] + [[0.2, -0.5, 0.8]] if isinstance(default, list) else values
        for v in tried:
            settings = dict(REPORT_SETTINGS, **{key: v})
            policy = {"format": "wallfollow-policy", "version": 1, "robot": "custom", "settings": settings,
                      "states": [], "actions": [], "qtable": []}
            try:
                wallfollow.parse_policy(json.dumps(policy))
                py_ok = True
            except ValueError as e:
                py_ok = "settings" not in str(e)  # refused later, for the empty names: settings passed
            text = {k: json.dumps(x).replace("[", "").replace("]", "") for k, x in settings.items()}
            try:
                wallfollow.resolve_config("default", "", text)
                cpp_ok = True
            except (ValueError, wallfollow.InputError):
                cpp_ok = False
            if py_ok != cpp_ok:
                disagree.append((key, v, "Python" if py_ok else "C++", "accepts"))
    assert disagree == []
