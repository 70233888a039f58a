// wallfollow._core: the simulator, the vectorised environment, training and evaluation for
// Python (pybind11). Numbers are the CLIs' numbers: the same library calls, the same seeds.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <wallfollow/config.hpp>
#include <wallfollow/env.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/evaluate.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/policy.hpp>
#include <wallfollow/robot_profile.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/vec_env.hpp>
#include <wallfollow/wall_index.hpp>

namespace py = pybind11;
namespace wf = wallfollow;

namespace {

// A loaded map and its index, shared by the environments made on it.
struct MapHandle {
  std::string path;
  wf::Suite suite;  // one map
  const wf::Map& map() const { return suite.map(0); }
};

std::shared_ptr<MapHandle> LoadMapHandle(const std::string& path) {
  auto h = std::make_shared<MapHandle>();
  h->path = path;
  h->suite.Add(wf::LoadMap(path));
  return h;
}

wf::Config MakeConfig(const std::string& preset, const py::dict& settings,
                      const std::string& robot = "") {
  wf::ConfigSources s;
  s.preset = preset;
  s.robot = robot;
  for (const auto& [k, v] : settings) {
    s.sets.push_back(py::str(k).cast<std::string>() + "=" + py::str(v).cast<std::string>());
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
        std::uint64_t seed, const std::string& observation, const std::string& robot)
      : map_(std::move(map)),
        config_(MakeConfig(preset, settings, robot)),
        env_(map_->suite.index(0), config_.env),
        seed_(seed),
        state_obs_(observation == "state") {
    if (observation != "state" && observation != "ranges") {
      throw wf::InputError("observation", "ranges or state, got '" + observation + "'");
    }
  }

  py::tuple Reset(std::optional<std::uint64_t> seed) {
    if (seed) {
      seed_ = *seed;
      episode_ = 0;
    }
    wf::Rng rng(wf::DeriveSeed(seed_, episode_++));
    const int state = env_.Reset(rng).state();
    return py::make_tuple(Obs(state), Info(env_, state));
  }

  py::tuple Step(int action) {
    if (action < 0 || action >= wf::kNumActions) throw py::value_error("action in 0..8");
    const wf::StepResult r = env_.Step(action);
    const int state = r.observation->state();
    const bool truncated = !r.collided && env_.steps() >= config_.train.max_steps;
    return py::make_tuple(Obs(state), r.reward, r.collided, truncated, Info(env_, state));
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
};

// n environments stepped in C++ threads per call (see wallfollow::VecEnv), batched numpy outputs.
class PyVecEnv {
 public:
  PyVecEnv(int n, std::shared_ptr<MapHandle> map, const py::dict& settings,
           const std::string& preset, std::uint64_t seed, int threads, const std::string& robot)
      : map_(std::move(map)), config_(MakeConfig(preset, settings, robot)) {
    if (n < 1) throw py::value_error("n >= 1");
    worlds_.indices.push_back(&map_->suite.index(0));
    vec_ = std::make_unique<wf::VecEnv>(worlds_, config_.env, n, seed, threads,
                                        config_.train.max_steps);
  }

  py::tuple Reset(std::optional<std::uint64_t> seed) {
    const auto n = static_cast<py::ssize_t>(vec_->size());
    py::array_t<float> obs({n, static_cast<py::ssize_t>(vec_->num_beams())});
    py::array_t<std::int32_t> state(n);
    {
      py::gil_scoped_release release;
      vec_->Reset(seed.value_or(0), obs.mutable_data(), state.mutable_data());
    }
    py::dict info;
    info["state"] = state;
    return py::make_tuple(obs, info);
  }

  py::tuple Step(const py::array_t<std::int32_t, py::array::c_style | py::array::forcecast>& a) {
    const auto n = static_cast<py::ssize_t>(vec_->size());
    if (a.ndim() != 1 || a.shape(0) != n) throw py::value_error("actions of shape (n,)");
    for (py::ssize_t i = 0; i < n; ++i) {
      if (a.data()[i] < 0 || a.data()[i] >= wf::kNumActions)
        throw py::value_error("action in 0..8");
    }
    py::array_t<float> obs({n, static_cast<py::ssize_t>(vec_->num_beams())});
    py::array_t<std::int32_t> state(n);
    py::array_t<double> reward(n);
    py::array_t<bool> terminated(n), truncated(n);
    {
      py::gil_scoped_release release;
      vec_->Step(a.data(), obs.mutable_data(), state.mutable_data(), reward.mutable_data(),
                 reinterpret_cast<std::uint8_t*>(terminated.mutable_data()),
                 reinterpret_cast<std::uint8_t*>(truncated.mutable_data()));
    }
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
};

py::array_t<double> TableArray(const wf::QTable& q) {
  py::array_t<double> a({wf::kNumStates, wf::kNumActions});
  std::copy(q.values.begin(), q.values.end(), a.mutable_data());
  return a;
}

wf::QTable TableFrom(const py::array_t<double, py::array::c_style | py::array::forcecast>& a) {
  if (a.ndim() != 2 || a.shape(0) != wf::kNumStates || a.shape(1) != wf::kNumActions) {
    throw py::value_error("a Q-table of shape (81, 9)");
  }
  wf::QTable q;
  std::copy(a.data(), a.data() + q.values.size(), q.values.begin());
  return q;
}

// wallfollow-train for one learner: the same worlds, recipe and seeds.
py::dict Train(const std::vector<std::string>& maps, const std::string& preset, std::uint64_t seed,
               const py::dict& settings, const std::string& robot) {
  wf::Config config = MakeConfig(preset, settings, robot);
  config.train.seed = seed;
  const auto worlds = wf::PrepareTraining(maps, config.train, config.index);
  wf::TrainResult r;
  {
    py::gil_scoped_release release;
    r = wf::TrainOn(*worlds, config.env, config.train, 1, 1, {});
  }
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
py::list Evaluate(const py::array_t<double, py::array::c_style | py::array::forcecast>& qtable,
                  const std::string& map, const std::string& preset, std::uint64_t seed,
                  const py::dict& settings, const std::string& robot) {
  const wf::Config config = MakeConfig(preset, settings, robot);
  const wf::QTable q = TableFrom(qtable);
  const wf::Map m = wf::LoadMap(map);
  const wf::WallIndex index(m, config.index);
  wf::Env env(index, config.env);
  py::list out;
  for (size_t k = 0; k < m.tasks.size(); ++k) {
    const wf::TaskResult r = wf::EvaluateTask(env, q, m.tasks[k], wf::DeriveSeed(seed, k));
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

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "wallfollow's C++ simulator, vectorised environment, trainer and evaluator";
  py::register_exception<wf::InputError>(m, "InputError", PyExc_ValueError);
  py::class_<MapHandle, std::shared_ptr<MapHandle>>(m, "Map")
      .def_property_readonly("name", [](const MapHandle& h) { return h.map().name; })
      .def_property_readonly("path", [](const MapHandle& h) { return h.path; })
      .def_property_readonly("bounds",
                             [](const MapHandle& h) {
                               return py::make_tuple(h.map().lower.x, h.map().lower.y,
                                                     h.map().upper.x, h.map().upper.y);
                             })
      .def_property_readonly("tasks", [](const MapHandle& h) {
        std::vector<std::string> names;
        for (const auto& t : h.map().tasks) names.push_back(t.name);
        return names;
      });
  m.def("load_map", &LoadMapHandle, py::arg("path"), "Loads a wallfollow or ROS map YAML file.");
  py::class_<PyEnv>(m, "Env")
      .def(py::init<std::shared_ptr<MapHandle>, py::dict, std::string, std::uint64_t, std::string,
                    std::string>(),
           py::arg("map"), py::arg("settings") = py::dict(), py::arg("preset") = "report",
           py::arg("seed") = 0, py::arg("observation") = "ranges", py::arg("robot") = "")
      .def("reset", &PyEnv::Reset, py::arg("seed") = py::none())
      .def("step", &PyEnv::Step, py::arg("action"))
      .def_property_readonly("num_beams", &PyEnv::num_beams)
      .def_property_readonly("range_max", &PyEnv::range_max)
      .def_property_readonly("state_observation", &PyEnv::state_observation);
  py::class_<PyVecEnv>(m, "VecEnv")
      .def(py::init<int, std::shared_ptr<MapHandle>, py::dict, std::string, std::uint64_t, int,
                    std::string>(),
           py::arg("n"), py::arg("map"), py::arg("settings") = py::dict(),
           py::arg("preset") = "report", py::arg("seed") = 0, py::arg("threads") = 2,
           py::arg("robot") = "")
      .def("reset", &PyVecEnv::Reset, py::arg("seed") = py::none())
      .def("step", &PyVecEnv::Step, py::arg("actions"))
      .def_property_readonly("num_envs", &PyVecEnv::size);
  m.def("train", &Train, py::arg("maps"), py::arg("preset") = "default", py::arg("seed") = 1,
        py::arg("settings") = py::dict(), py::arg("robot") = "");
  m.def("evaluate", &Evaluate, py::arg("qtable"), py::arg("map"), py::arg("preset") = "report",
        py::arg("seed") = 0, py::arg("settings") = py::dict(), py::arg("robot") = "");
  m.def("resolve_config", &ResolvedConfig, py::arg("preset") = "default", py::arg("robot") = "",
        py::arg("settings") = py::dict(),
        "Every configuration field (key -> text) of a preset, robot profile and overrides.");
  m.def("robot_profiles", &RobotProfiles,
        "The robot profiles: name -> description, length_scale, settings, courses, map.");
}
