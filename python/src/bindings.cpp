// wallfollow._core: the simulator, the vectorised environment, training and evaluation for
// Python (pybind11). Numbers are the CLIs' numbers: the same library calls, the same seeds.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <future>
#include <memory>
#include <mutex>
#include <span>
#include <string_view>
#include <thread>
#include <tuple>
#include <type_traits>
#include <utility>
#include <wallfollow/config.hpp>
#include <wallfollow/env.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/perception.hpp>
#include <wallfollow/policy.hpp>
#include <wallfollow/qtable.hpp>
#include <wallfollow/robot_profile.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/task_check.hpp>
#include <wallfollow/vec_env.hpp>
#include <wallfollow/wall_index.hpp>

namespace py = pybind11;
namespace wf = wallfollow;

// A number argument that refuses a bool: True is an int to Python, and pybind11's int and float
// casters take it (Env.step(True) was action 1, Env.command(True, 0) drove at 1 m/s, a seed of
// True was seed 1). numpy's bool_ is refused too; anything else is converted as T would be.
template <class T>
struct NotBool {
  T value;
};

namespace pybind11::detail {
template <class T>
struct type_caster<NotBool<T>> {
  PYBIND11_TYPE_CASTER(NotBool<T>, make_caster<T>::name);
  bool load(handle src, bool convert) {
    const std::string_view type = Py_TYPE(src.ptr())->tp_name;
    if (PyBool_Check(src.ptr()) || type == "numpy.bool_" || type == "numpy.bool") return false;
    make_caster<T> inner;
    if (!inner.load(src, convert)) return false;
    value.value = cast_op<T>(inner);
    return true;
  }
  static handle cast(const NotBool<T>& v, return_value_policy policy, handle parent) {
    return make_caster<T>::cast(v.value, policy, parent);
  }
};
}  // namespace pybind11::detail

// A file-system path argument: str, bytes or os.PathLike. load_map, train, evaluate and
// load_qtable took only str (pathlib.Path was "incompatible function arguments"), and a str was
// encoded as UTF-8, so a file name that is not UTF-8 (os.listdir gives it with surrogates) could
// not be named at all: it is encoded as os.fsencode does, and given back as os.fsdecode does.
struct FsPath {
  std::string value;
};

namespace pybind11::detail {
template <>
struct type_caster<FsPath> {
  PYBIND11_TYPE_CASTER(FsPath, const_name("os.PathLike"));
  bool load(handle src, bool /*convert*/) {
    object path = reinterpret_steal<object>(PyOS_FSPath(src.ptr()));
    if (path && PyUnicode_Check(path.ptr())) {
      path = reinterpret_steal<object>(PyUnicode_EncodeFSDefault(path.ptr()));
    }
    char* data = nullptr;
    Py_ssize_t size = 0;
    if (!path || PyBytes_AsStringAndSize(path.ptr(), &data, &size) != 0) {
      PyErr_Clear();
      return false;
    }
    value.value.assign(data, static_cast<size_t>(size));
    return true;
  }
  static handle cast(const FsPath& p, return_value_policy /*policy*/, handle /*parent*/) {
    return PyUnicode_DecodeFSDefaultAndSize(p.value.data(),
                                            static_cast<Py_ssize_t>(p.value.size()));
  }
};
}  // namespace pybind11::detail

namespace {

// The most environments and C++ threads one VecEnv may hold: beyond this a typo (n=10**9, or
// threads=3000) would exhaust memory or the process's threads instead of failing.
constexpr int kMaxVecEnvs = 65536;
constexpr int kMaxThreads = 256;
// The largest command Env.command takes: the bound the configuration puts on actions.linear and
// actions.angular (m/s, rad/s). Beyond it Box2D's float32 velocities overflow (1e300 crashed).
constexpr double kMaxCommand = 10;

// A path from Python: a str may hold NUL, which the file system would cut the path at (so
// "a.yaml\0b" would open a.yaml).
const std::string& CheckedPath(const std::string& path, const char* what) {
  if (path.find('\0') != std::string::npos) {
    throw py::value_error(std::string(what) + ": a path without NUL characters");
  }
  return path;
}

// Runs `fn` on a worker thread while this one, holding the GIL in short turns, checks for Ctrl-C:
// on a KeyboardInterrupt `stop` is set, the worker is waited for (it acts on `stop` promptly) and
// the interrupt raised. `fn`'s own exceptions propagate.
template <class Fn>
auto RunInterruptible(std::atomic<bool>& stop, Fn&& fn) {
  std::future<decltype(fn())> work;
  {
    py::gil_scoped_release release;
    work = std::async(std::launch::async, std::forward<Fn>(fn));
  }
  for (;;) {
    std::future_status status = std::future_status::timeout;
    {
      py::gil_scoped_release release;
      status = work.wait_for(std::chrono::milliseconds(50));
    }
    if (status == std::future_status::ready) break;
    if (PyErr_CheckSignals() != 0) {
      stop = true;
      {
        py::gil_scoped_release release;
        work.wait();
      }
      throw py::error_already_set();
    }
  }
  return work.get();
}

// Thrown by an evaluation's controller once `stop` is set: ends the task at its next step.
struct EvaluationStopped {};

// A loaded map and its index, shared by the environments made on it.
struct MapHandle {
  std::string path;
  wf::Suite suite;  // one map
  const wf::Map& map() const { return suite.map(0); }
};

std::shared_ptr<MapHandle> LoadMapHandle(const FsPath& path) {
  auto h = std::make_shared<MapHandle>();
  h->path = CheckedPath(path.value, "load_map");
  h->suite.Add(wf::LoadMap(h->path));
  return h;
}

wf::Config MakeConfig(const std::string& preset, const py::dict& settings,
                      const std::string& robot = "") {
  wf::ConfigSources s;
  s.preset = preset;
  s.robot = robot;
  for (const auto& [k, v] : settings) {
    // actions.linear=(0.2, 0.5, 0.8) as the config's "0.2,0.5,0.8"; a number as its repr.
    std::string value;
    if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
      const std::string key = py::str(k).cast<std::string>();
      const auto fields = wf::ConfigFields();
      const bool list_key = std::any_of(fields.begin(), fields.end(), [&](const auto& f) {
        return f.key == key && !f.default_value.empty() && f.default_value[0] == '[';
      });
      if (!list_key) throw py::value_error("settings: " + key + ": a single value, not a list");
      for (const auto& item : v) {
        value += (value.empty() ? "" : ",") + py::repr(item).cast<std::string>();
      }
    } else {
      value = py::str(v).cast<std::string>();
    }
    s.sets.push_back(py::str(k).cast<std::string>() + "=" + value);
  }
  return wf::ResolveConfig(s);
}

py::dict Info(const wf::Env& env, int state) {
  const wf::Pose p = env.pose();
  py::dict info;
  info["state"] = state;
  info["pose"] = py::make_tuple(p.x, p.y, p.yaw);
  info["steps"] = env.steps();
  return info;
}

// One environment behind the Gymnasium API: reset(seed) -> (obs, info); step(a) -> (obs, reward,
// terminated, truncated, info). obs is the scan (float32 ranges) or, with observation="state",
// the state index.
class PyEnv {
 public:
  PyEnv(std::shared_ptr<MapHandle> map, const py::dict& settings, const std::string& preset,
        NotBool<std::uint64_t> seed, const std::string& observation, const std::string& robot)
      : map_(std::move(map)),
        config_(MakeConfig(preset, settings, robot)),
        env_(map_->suite.index(0), config_.env),
        seed_(seed.value),
        state_obs_(observation == "state") {
    if (observation != "state" && observation != "ranges") {
      throw wf::InputError("observation", "ranges or state, got '" + observation + "'");
    }
  }

  py::tuple Reset(std::optional<NotBool<std::uint64_t>> seed) {
    if (seed) {
      seed_ = seed->value;
      episode_ = 0;
    }
    wf::Rng rng(wf::DeriveSeed(seed_, episode_++));
    const int state = env_.Reset(rng).state();
    started_ = true;
    return py::make_tuple(Obs(state), Info(env_, state));
  }

  py::tuple Step(NotBool<int> given) {
    const int action = given.value;
    if (!started_) throw py::value_error("Env.step: call reset() first");
    if (action < 0 || action >= wf::kNumActions) {
      throw py::value_error("Env.step: an action in 0..8, got " + std::to_string(action));
    }
    const wf::StepResult r = env_.Step(action);
    const int state = r.observation->state();
    const bool truncated = !r.collided && env_.steps() >= config_.train.max_steps;
    return py::make_tuple(Obs(state), r.reward, r.collided, truncated, Info(env_, state));
  }

  // Places the robot at a pose (a new episode, as wallfollow-eval starts a task); `noise_seed`
  // seeds the range noise. For simulators that place the robot themselves.
  py::tuple ResetTo(NotBool<double> given_x, NotBool<double> given_y, NotBool<double> given_yaw,
                    NotBool<std::uint64_t> noise_seed) {
    const double x = given_x.value, y = given_y.value, yaw = given_yaw.value;
    if (!wf::PoseRepresentable({x, y, yaw})) {
      throw py::value_error("Env.reset_to: a pose of finite numbers within +-" +
                            wf::FormatDouble(wf::kMaxPoseValue) + " (meters, radians)");
    }
    // As every task's start (wallfollow/task_check.hpp): never inside a wall.
    if (wf::ClearanceBruteForce(map_->map(), {x, y}) <= 0.0) {
      throw py::value_error("Env.reset_to: a pose in free space, but (" + wf::FormatDouble(x) +
                            ", " + wf::FormatDouble(y) + ") is inside a wall");
    }
    const int state = env_.ResetTo({x, y, yaw}, noise_seed.value).state();
    started_ = true;
    return py::make_tuple(Obs(state), Info(env_, state));
  }

  // Applies a command (v m/s, w rad/s) for one control period: (obs, collided, info).
  py::tuple Command(NotBool<double> given_v, NotBool<double> given_w) {
    const double v = given_v.value, w = given_w.value;
    if (!started_) throw py::value_error("Env.command: call reset() or reset_to() first");
    if (!(std::abs(v) <= kMaxCommand) || !(std::abs(w) <= kMaxCommand)) {
      throw py::value_error(
          "Env.command: |v| <= 10 m/s and |w| <= 10 rad/s (the bounds of "
          "actions.linear and actions.angular), got v " +
          wf::FormatDouble(v) + ", w " + wf::FormatDouble(w));
    }
    const wf::StepResult r = env_.StepCommand(v, w);
    const int state = r.observation->state();
    return py::make_tuple(Obs(state), r.collided, Info(env_, state));
  }

  py::tuple pose() const {
    const wf::Pose p = env_.pose();
    return py::make_tuple(p.x, p.y, p.yaw);
  }
  double control_period() const { return config_.env.world.control_period; }
  py::dict lidar() const {
    const wf::LidarConfig& l = config_.env.lidar;
    py::dict d;
    d["num_beams"] = l.num_beams;
    d["angle_min"] = l.angle_min;
    d["angle_increment"] = l.angle_increment;
    d["range_min"] = l.range_min;
    d["range_max"] = l.range_max;
    return d;
  }
  int num_beams() const { return config_.env.lidar.num_beams; }
  double range_max() const { return config_.env.lidar.range_max; }
  bool state_observation() const { return state_obs_; }

 private:
  py::object Obs(int state) const {
    if (state_obs_) return py::int_(state);
    const auto scan = env_.scan();
    py::array_t<float> a(static_cast<py::ssize_t>(scan.size()));
    std::copy(scan.begin(), scan.end(), a.mutable_data());
    return std::move(a);
  }

  std::shared_ptr<MapHandle> map_;
  wf::Config config_;
  wf::Env env_;
  std::uint64_t seed_;
  std::uint64_t episode_ = 0;
  bool state_obs_;
  bool started_ = false;  // reset() was called: the robot has a pose
};

// The actions of a VecEnv step: an integer array of shape (n,) with values in 0..8. Floats are
// refused rather than truncated, and the range is checked before any narrowing.
std::vector<std::int32_t> CheckedActions(const py::array& a, py::ssize_t n) {
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u') {
    throw py::type_error(std::string("VecEnv.step: integer actions, got dtype ") +
                         py::str(a.dtype()).cast<std::string>());
  }
  if (a.ndim() != 1 || a.shape(0) != n) {
    throw py::value_error("VecEnv.step: actions of shape (" + std::to_string(n) + ",)");
  }
  std::vector<std::int32_t> out(static_cast<size_t>(n));
  // Read in the array's own signedness: a uint64 above 2^63 read as int64 was refused with its
  // value shown negative (-9223372036854775808 for 2^63).
  const auto check = [&](auto wide) {
    for (py::ssize_t i = 0; i < n; ++i) {
      const auto v = wide.data()[i];
      if (std::cmp_less(v, 0) || std::cmp_greater_equal(v, wf::kNumActions)) {
        throw py::value_error("VecEnv.step: actions in 0..8, got " + std::to_string(v) +
                              " at index " + std::to_string(i));
      }
      out[static_cast<size_t>(i)] = static_cast<std::int32_t>(v);
    }
  };
  constexpr int kFlags = py::array::c_style | py::array::forcecast;
  if (kind == 'u') {
    check(py::array_t<std::uint64_t, kFlags>::ensure(a));
  } else {
    check(py::array_t<std::int64_t, kFlags>::ensure(a));
  }
  return out;
}

// n environments stepped in C++ threads per call (see wallfollow::VecEnv), batched numpy outputs.
class PyVecEnv {
 public:
  PyVecEnv(NotBool<int> given_n, std::shared_ptr<MapHandle> map, const py::dict& settings,
           const std::string& preset, NotBool<std::uint64_t> seed, NotBool<int> given_threads,
           const std::string& robot)
      : map_(std::move(map)), config_(MakeConfig(preset, settings, robot)) {
    const int n = given_n.value;
    int threads = given_threads.value;
    if (n < 1 || n > kMaxVecEnvs) {
      throw py::value_error("VecEnv: n in 1.." + std::to_string(kMaxVecEnvs) + ", got " +
                            std::to_string(n));
    }
    if (threads < 1 || threads > kMaxThreads) {
      throw py::value_error("VecEnv: threads in 1.." + std::to_string(kMaxThreads) + ", got " +
                            std::to_string(threads));
    }
    // More threads than environments would only wait.
    threads = std::min(threads, n);
    worlds_.indices.push_back(&map_->suite.index(0));
    vec_ = std::make_unique<wf::VecEnv>(worlds_, config_.env, n, seed.value, threads,
                                        config_.train.max_steps);
  }

  py::tuple Reset(std::optional<NotBool<std::uint64_t>> given_seed) {
    const std::uint64_t seed = given_seed ? given_seed->value : 0;
    const auto n = static_cast<py::ssize_t>(vec_->size());
    py::array_t<float> obs({n, static_cast<py::ssize_t>(vec_->num_beams())});
    py::array_t<std::int32_t> state(n);
    float* obs_out = obs.mutable_data();
    std::int32_t* state_out = state.mutable_data();
    {
      // The GIL is released while C++ threads step; the mutex keeps a second Python thread out
      // of the same environments (taken after the release, so the two locks never deadlock).
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(busy_);
      vec_->Reset(seed, obs_out, state_out);
      started_ = true;
    }
    py::dict info;
    info["state"] = state;
    return py::make_tuple(obs, info);
  }

  py::tuple Step(const py::array& a) {
    const auto n = static_cast<py::ssize_t>(vec_->size());
    const std::vector<std::int32_t> actions = CheckedActions(a, n);
    py::array_t<float> obs({n, static_cast<py::ssize_t>(vec_->num_beams())});
    py::array_t<std::int32_t> state(n);
    py::array_t<double> reward(n);
    py::array_t<bool> terminated(n), truncated(n);
    float* obs_out = obs.mutable_data();
    std::int32_t* state_out = state.mutable_data();
    double* reward_out = reward.mutable_data();
    auto* terminated_out = reinterpret_cast<std::uint8_t*>(terminated.mutable_data());
    auto* truncated_out = reinterpret_cast<std::uint8_t*>(truncated.mutable_data());
    bool started = false;
    {
      py::gil_scoped_release release;
      const std::lock_guard<std::mutex> lock(busy_);
      started = started_;
      if (started) {
        vec_->Step(actions.data(), obs_out, state_out, reward_out, terminated_out, truncated_out);
      }
    }
    if (!started) throw py::value_error("VecEnv.step: call reset() first");
    py::dict info;
    info["state"] = state;
    return py::make_tuple(obs, reward, terminated, truncated, info);
  }

  int size() const { return vec_->size(); }

 private:
  std::shared_ptr<MapHandle> map_;
  wf::Config config_;
  wf::WorldList worlds_;
  std::unique_ptr<wf::VecEnv> vec_;
  std::mutex busy_;       // held while C++ threads step vec_
  bool started_ = false;  // reset() was called (guarded by busy_)
};

py::array_t<double> TableArray(const wf::QTable& q) {
  py::array_t<double> a({wf::kNumStates, wf::kNumActions});
  std::copy(q.values.begin(), q.values.end(), a.mutable_data());
  return a;
}

wf::QTable TableFrom(const py::array& given) {
  if (!given) throw py::type_error("a Q-table: an array of shape (81, 9)");
  // Real numbers only: a complex table would lose its imaginary parts in the cast, text or objects
  // mean nothing.
  const char kind = given.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error("a Q-table of real numbers, got dtype " +
                         py::str(given.dtype()).cast<std::string>());
  }
  if (given.ndim() != 2 || given.shape(0) != wf::kNumStates || given.shape(1) != wf::kNumActions) {
    throw py::value_error("a Q-table of shape (81, 9)");
  }
  const auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(given);
  wf::QTable q;
  std::copy(a.data(), a.data() + q.values.size(), q.values.begin());
  // The CLI's loaders refuse NaN and infinite entries: a greedy policy over them is meaningless.
  for (size_t k = 0; k < q.values.size(); ++k) {
    if (!std::isfinite(q.values[k])) {
      throw py::value_error("a Q-table of finite values, found " + std::to_string(q.values[k]) +
                            " at state " + std::to_string(k / wf::kNumActions) + ", action " +
                            std::to_string(k % wf::kNumActions));
    }
  }
  return q;
}

// wallfollow-train for one learner: the same worlds, recipe and seeds.
py::dict Train(const std::vector<FsPath>& map_args, const std::string& preset,
               NotBool<std::uint64_t> seed, const py::dict& settings, const std::string& robot) {
  wf::Config config = MakeConfig(preset, settings, robot);
  config.train.seed = seed.value;
  std::vector<std::string> maps;
  for (const FsPath& m : map_args) maps.push_back(CheckedPath(m.value, "train: maps"));
  // Preparing the courses (train.suite, validate.suite) and training run on a worker thread: a
  // KeyboardInterrupt stops the preparation after the current course and training within one
  // episode's 1024 steps.
  std::atomic<bool> stop{false};
  wf::TrainOptions options;
  options.stop = &stop;
  const wf::TrainResult r = RunInterruptible(stop, [&] {
    const auto worlds = wf::PrepareTraining(maps, config.train, config.index, &stop);
    if (stop) return wf::TrainResult{};
    return wf::TrainOn(*worlds, config.env, config.train, 1, 1, options);
  });
  std::vector<double> returns;
  for (const auto& e : r.episodes) returns.push_back(e.episode_return);
  py::dict out;
  out["qtable"] = TableArray(r.q);
  out["episodes"] = r.episodes.size();
  out["total_steps"] = r.total_steps;
  out["converged"] = r.converged;
  out["stop_reason"] = r.stop_reason;
  out["returns"] = py::array_t<double>(static_cast<py::ssize_t>(returns.size()), returns.data());
  out["unvisited"] = r.unvisited;
  out["policy"] = wf::PolicyToJson(wf::MakePolicy(r.q, config));
  return out;
}

// wallfollow-eval on a map's tasks: the greedy policy of `qtable`, task k seeded DeriveSeed(seed,
// k).
py::list Evaluate(const py::object& qtable, const FsPath& map_arg, const std::string& preset,
                  NotBool<std::uint64_t> seed, const py::dict& settings, const std::string& robot) {
  const wf::Config config = MakeConfig(preset, settings, robot);
  const wf::QTable q = TableFrom(py::array::ensure(qtable));
  const std::string& map = CheckedPath(map_arg.value, "evaluate: map");
  const wf::Map m = wf::LoadMap(map);
  // As wallfollow-eval: no tasks is not "passed 0 of 0".
  if (m.tasks.empty()) {
    throw wf::InputError(map, "a map with at least one task (tasks:) to evaluate on");
  }
  // On a worker thread, the GIL released: Ctrl-C ends the evaluation at the task's next step.
  std::atomic<bool> stop{false};
  const auto results = RunInterruptible(stop, [&] {
    const wf::WallIndex index(m, config.index);
    wf::Env env(index, config.env);
    const wf::Controller greedy = wf::GreedyController(q, config.env.actions);
    const wf::Controller controller = [&](const wf::Observation& o) {
      if (stop) throw EvaluationStopped{};
      return greedy(o);
    };
    std::vector<wf::TaskResult> done;
    try {
      for (size_t k = 0; k < m.tasks.size(); ++k) {
        done.push_back(
            wf::EvaluateTask(env, controller, m.tasks[k], wf::DeriveSeed(seed.value, k)));
      }
    } catch (const EvaluationStopped&) {
      done.clear();  // interrupted: the caller raises KeyboardInterrupt
    }
    return done;
  });
  py::list out;
  for (const wf::TaskResult& r : results) {
    py::dict d;
    d["name"] = r.name;
    d["success"] = r.success;
    d["collided"] = r.collided;
    d["reached_goal"] = r.reached_goal;
    d["steps"] = r.steps;
    d["sim_time_s"] = r.sim_time_s;
    d["distance_m"] = r.distance_m;
    d["mean_abs_distance_error_m"] = r.mean_abs_distance_error_m;
    d["good_fraction"] = r.good_fraction;
    out.append(d);
  }
  return out;
}

// Every configuration field of a preset and robot with --set-style overrides, as text.
py::dict ResolvedConfig(const std::string& preset, const std::string& robot,
                        const py::dict& settings) {
  const wf::Config config = MakeConfig(preset, settings, robot);
  py::dict out;
  for (const auto& f : wf::ConfigFields()) out[py::str(f.key)] = wf::GetConfigValue(config, f.key);
  return out;
}

py::dict RobotProfiles() {
  py::dict out;
  for (const auto& p : wf::RobotProfiles()) {
    py::dict settings;
    for (const auto& [k, v] : p.settings) settings[py::str(k)] = v;
    py::dict d;
    d["description"] = p.description;
    d["length_scale"] = p.length_scale;
    d["settings"] = settings;
    d["courses"] = p.courses;
    d["map"] = p.map;
    out[py::str(p.name)] = d;
  }
  return out;
}

// The trainer's own loader: the same checks as wallfollow-eval --qtable (shape, state order,
// finite values, a CSV header naming the configuration's actions in order).
py::array_t<double> LoadTable(const FsPath& path, const std::string& preset,
                              const py::dict& settings, const std::string& robot) {
  return TableArray(wf::LoadQTable(CheckedPath(path.value, "load_qtable"),
                                   MakeConfig(preset, settings, robot).env.actions));
}

// The bounds the Python encoder's StateEncoder puts on a layout (encoder.py, _check_layout):
// beyond them (an angle_increment of 0 or NaN, 10^9 beams) the perception would divide by zero or
// run for ever.
void CheckLayout(const wf::LidarConfig& l, const std::string& what) {
  const auto fail = [&](const std::string& field, const std::string& expected) {
    throw py::value_error(what + ": " + field + ": expected " + expected);
  };
  constexpr double kTurn = 2 * 3.14159265358979323846;
  if (l.num_beams < 1 || l.num_beams > 100000) fail("num_beams", "1 to 100000 beams");
  if (!(std::abs(l.angle_min) <= kTurn)) fail("angle_min", "a finite angle within 2 pi radians");
  if (!(std::abs(l.angle_increment) >= 1e-5 && std::abs(l.angle_increment) <= kTurn)) {
    fail("angle_increment", "1e-5 to 2 pi radians in magnitude");
  }
  if (!(l.range_min >= 0 && l.range_min < 1000)) fail("range_min", "0 to 1000 meters");
}

// The C++ perception of one scan of any layout (a real LaserScan's), for comparing it with the
// Python encoder: the observation, and ScanLayoutProblem's reason ("" when there is none).
py::dict Perceive(const py::array_t<float, py::array::c_style | py::array::forcecast>& ranges,
                  double angle_min, double angle_increment, double range_min, double range_max,
                  const py::dict& perception, const py::object& trained) {
  if (ranges.ndim() != 1 || ranges.size() < 1) {
    throw wf::InputError("ranges", "a one-dimensional array of at least one range");
  }
  wf::LidarConfig lidar;
  lidar.num_beams = static_cast<int>(ranges.size());
  lidar.angle_min = angle_min;
  lidar.angle_increment = angle_increment;
  lidar.range_min = range_min;
  lidar.range_max = range_max;
  const wf::PerceptionConfig config = MakeConfig("report", perception).env.perception;
  wf::LidarConfig trained_lidar = lidar;  // None: the scan's own layout
  if (!trained.is_none()) {
    const auto t = trained.cast<std::tuple<int, double, double>>();
    trained_lidar.num_beams = std::get<0>(t);
    trained_lidar.angle_min = std::get<1>(t);
    trained_lidar.angle_increment = std::get<2>(t);
  }
  CheckLayout(lidar, "perceive");
  CheckLayout(trained_lidar, "perceive: trained");
  const wf::Observation o =
      wf::Perception(config, trained_lidar, lidar)
          .Perceive(std::span<const float>(ranges.data(), static_cast<size_t>(ranges.size())));
  py::dict d;
  d["state"] = o.state();
  d["front"] = o.front;
  d["front_right"] = o.front_right;
  d["right"] = o.right;
  d["phi"] = o.phi;
  d["fit_points"] = o.fit_points;
  d["layout_problem"] = wf::ScanLayoutProblem(config, trained_lidar, lidar);
  return d;
}

// Text from a file as a Python str, bytes that are not UTF-8 as U+FFFD (as the JSON outputs write
// them): a map's name: in Latin-1 made Map.name raise UnicodeDecodeError.
py::str Utf8Text(const std::string& s) {
  return py::reinterpret_steal<py::str>(
      PyUnicode_DecodeUTF8(s.data(), static_cast<Py_ssize_t>(s.size()), "replace"));
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "wallfollow's C++ simulator, vectorised environment, trainer and evaluator";
  // The message as os.fsdecode reads it: a path that is not UTF-8 in it made the message empty
  // (register_exception's PyErr_SetString cannot decode it), so the error named nothing.
  static py::exception<wf::InputError> input_error(m, "InputError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const wf::InputError& e) {
      const py::object text =
          py::reinterpret_steal<py::object>(PyUnicode_DecodeFSDefault(e.what()));
      PyErr_SetObject(input_error.ptr(), text.ptr());
    }
  });
  py::class_<MapHandle, std::shared_ptr<MapHandle>>(m, "Map")
      .def_property_readonly("name", [](const MapHandle& h) { return Utf8Text(h.map().name); })
      .def_property_readonly("path", [](const MapHandle& h) { return FsPath{h.path}; })
      .def_property_readonly("bounds",
                             [](const MapHandle& h) {
                               return py::make_tuple(h.map().lower.x, h.map().lower.y,
                                                     h.map().upper.x, h.map().upper.y);
                             })
      .def_property_readonly("tasks",
                             [](const MapHandle& h) {
                               std::vector<std::string> names;
                               for (const auto& t : h.map().tasks) names.push_back(t.name);
                               return names;
                             })
      .def_property_readonly("task_specs",
                             [](const MapHandle& h) {
                               py::list out;
                               for (const auto& t : h.map().tasks) {
                                 py::dict d;
                                 d["name"] = t.name;
                                 d["start"] = py::make_tuple(t.start.x, t.start.y, t.start.yaw);
                                 d["goal"] = py::make_tuple(t.goal.center.x, t.goal.center.y,
                                                            t.goal.radius);
                                 d["time_limit"] = t.time_limit;
                                 out.append(d);
                               }
                               return out;
                             })
      .def_property_readonly("start_poses", [](const MapHandle& h) {
        py::list out;
        for (const auto& p : h.map().starts) out.append(py::make_tuple(p.x, p.y, p.yaw));
        return out;
      });
  m.def("load_map", &LoadMapHandle, py::arg("path"), "Loads a wallfollow or ROS map YAML file.");
  py::class_<PyEnv>(m, "Env")
      .def(py::init<std::shared_ptr<MapHandle>, py::dict, std::string, NotBool<std::uint64_t>,
                    std::string, std::string>(),
           // none(false): pybind11 passes None as an empty holder, which the constructor would
           // dereference (a crash, not a TypeError).
           py::arg("map").none(false), py::arg("settings") = py::dict(),
           py::arg("preset") = "report", py::arg("seed") = 0, py::arg("observation") = "ranges",
           py::arg("robot") = "")
      .def("reset", &PyEnv::Reset, py::arg("seed") = py::none())
      .def("step", &PyEnv::Step, py::arg("action"))
      .def("reset_to", &PyEnv::ResetTo, py::arg("x"), py::arg("y"), py::arg("yaw"),
           py::arg("noise_seed") = 0)
      .def("command", &PyEnv::Command, py::arg("v"), py::arg("w"))
      .def_property_readonly("pose", &PyEnv::pose)
      .def_property_readonly("control_period", &PyEnv::control_period)
      .def_property_readonly("lidar", &PyEnv::lidar)
      .def_property_readonly("num_beams", &PyEnv::num_beams)
      .def_property_readonly("range_max", &PyEnv::range_max)
      .def_property_readonly("state_observation", &PyEnv::state_observation);
  py::class_<PyVecEnv>(m, "VecEnv")
      .def(py::init<NotBool<int>, std::shared_ptr<MapHandle>, py::dict, std::string,
                    NotBool<std::uint64_t>, NotBool<int>, std::string>(),
           py::arg("n"), py::arg("map").none(false), py::arg("settings") = py::dict(),
           py::arg("preset") = "report", py::arg("seed") = 0, py::arg("threads") = 2,
           py::arg("robot") = "")
      .def("reset", &PyVecEnv::Reset, py::arg("seed") = py::none())
      .def("step", &PyVecEnv::Step, py::arg("actions"))
      .def_property_readonly("num_envs", &PyVecEnv::size);
  m.def("train", &Train, py::arg("maps"), py::arg("preset") = "default", py::arg("seed") = 1,
        py::arg("settings") = py::dict(), py::arg("robot") = "");
  m.def("load_qtable", &LoadTable, py::arg("path"), py::arg("preset") = "report",
        py::arg("settings") = py::dict(), py::arg("robot") = "",
        "Loads a qtable.csv or qtable.npy with the trainer's checks; raises InputError.");
  m.def("evaluate", &Evaluate, py::arg("qtable"), py::arg("map"), py::arg("preset") = "report",
        py::arg("seed") = 0, py::arg("settings") = py::dict(), py::arg("robot") = "");
  m.def("resolve_config", &ResolvedConfig, py::arg("preset") = "default", py::arg("robot") = "",
        py::arg("settings") = py::dict(),
        "Every configuration field (key -> text) of a preset, robot profile and overrides.");
  m.def("perceive", &Perceive, py::arg("ranges"), py::arg("angle_min"), py::arg("angle_increment"),
        py::arg("range_min"), py::arg("range_max"), py::arg("perception") = py::dict(),
        py::arg("trained") = py::none(),
        "The C++ perception of one scan of this layout, for a table trained with the LiDAR "
        "trained = (num_beams, angle_min, angle_increment) (None: this layout); perception: "
        "perception.* settings.");
  m.def("robot_profiles", &RobotProfiles,
        "The robot profiles: name -> description, length_scale, settings, courses, map.");
}
