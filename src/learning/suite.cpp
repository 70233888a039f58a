#include <algorithm>
#include <cassert>
#include <filesystem>
#include <limits>
#include <numeric>
#include <wallfollow/course_gen.hpp>
#include <wallfollow/error.hpp>
#include <wallfollow/map_loader.hpp>
#include <wallfollow/suite.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow {
namespace {

constexpr int kMaxGenerated = 100000;
// Validation noise streams start here, apart from every episode's stream index.
constexpr std::uint64_t kValidationStream = 0x5641'4C00'0000'0000ull;

}  // namespace

std::optional<GenSpec> ParseGenSpec(const std::string& spec, const std::string& where) {
  const bool buildings = spec.rfind("bld:", 0) == 0;
  if (spec.rfind("gen:", 0) != 0 && !buildings) return std::nullopt;
  const std::vector<std::string> parts = Split(spec.substr(4), ':');
  const auto bad = [&] {
    return InputError(where,
                      std::string("expected ") + (buildings ? "bld" : "gen") +
                          ":N[:SEED[:SCALE]] with 1 <= N <= " + std::to_string(kMaxGenerated) +
                          ", SEED + N - 1 <= 18446744073709551615 and 0.01 <= SCALE <= "
                          "100, got '" +
                          spec + "'");
  };
  // Split drops a trailing empty part: "gen:1:" would read as gen:1.
  if (parts.empty() || parts.size() > 3 || spec.back() == ':') throw bad();
  GenSpec g;
  if (buildings) g.family = kBuildingFamilyIndex;
  const std::optional<std::int64_t> n = ParseInteger(parts[0], 1, kMaxGenerated);
  if (!n) throw bad();
  g.count = static_cast<int>(*n);
  if (parts.size() >= 2) {
    const std::optional<std::uint64_t> s = ParseUnsigned(parts[1]);
    if (!s) throw bad();
    g.first_seed = *s;
    // Course k has seed SEED + k: the last one must not wrap around to seed 0.
    if (g.first_seed >
        std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(g.count - 1)) {
      throw bad();
    }
  }
  if (parts.size() == 3) {
    const std::optional<double> scale = ParseDecimal(parts[2]);
    if (!scale || !(*scale >= 0.01 && *scale <= 100)) throw bad();
    g.scale = *scale;
  }
  return g;
}

bool IsGeneratedSuite(const std::string& spec, const std::string& where) {
  bool generated = true;
  for (const std::string& part : Split(spec, '+', EmptyItems::kKeep)) {
    generated = ParseGenSpec(part, where).has_value() && generated;
  }
  return generated;
}

void Suite::Add(Map map, const WallIndexConfig& index) {
  maps_.push_back(std::make_unique<Map>(std::move(map)));
  indices_.push_back(std::make_unique<WallIndex>(*maps_.back(), index));
}

namespace {

// A map given twice (a, ./a, a symlink to it) would count its tasks twice, or double its share of
// training episodes, without a word.
void RefuseRepeatedFiles(const std::vector<std::string>& paths, const std::string& where) {
  for (size_t k = 0; k < paths.size(); ++k) {
    for (size_t j = 0; j < k; ++j) {
      std::error_code ec;
      if (paths[k] == paths[j] || (std::filesystem::equivalent(paths[k], paths[j], ec) && !ec)) {
        throw InputError(
            where, "each map once, but " + paths[k] + " is given again (as " + paths[j] + ")");
      }
    }
  }
}

}  // namespace

Suite Suite::Load(const std::string& spec, const std::string& where, const WallIndexConfig& index,
                  const std::atomic<bool>* stop) {
  Suite s;
  const auto stopped = [&] { return stop != nullptr && stop->load(); };
  // Joined suites are generated ones ("gen:...+bld:..."): a path may hold a '+'.
  if ((spec.rfind("gen:", 0) == 0 || spec.rfind("bld:", 0) == 0) &&
      spec.find('+') != std::string::npos) {
    const std::vector<std::string> parts = Split(spec, '+', EmptyItems::kKeep);
    for (const std::string& part : parts) {
      if (!ParseGenSpec(part, where)) {
        throw InputError(where, "generated suites joined by '+' (gen:... or bld:...), got '" +
                                    part + "' in '" + spec + "'");
      }
    }
    for (const std::string& part : parts) {
      Suite one = Load(part, where, index, stop);
      for (size_t k = 0; k < one.size(); ++k) {
        s.maps_.push_back(std::move(one.maps_[k]));
        s.indices_.push_back(std::move(one.indices_[k]));
      }
    }
    return s;
  }
  if (const auto gen = ParseGenSpec(spec, where)) {
    // Generated courses are small and each is driven briefly: building their visible sets costs
    // more than the sets save (the scans are the same either way).
    WallIndexConfig courses = index;
    courses.visible_sets_from = 0;
    for (int k = 0; k < gen->count && !stopped(); ++k) {
      const int family = gen->family >= 0 ? gen->family : k % kNumCourseFamilies;
      const GeneratedCourse c =
          GenerateCourse(family, gen->first_seed + static_cast<std::uint64_t>(k));
      // Solved at the report's scale, then scaled: the same drafts for every robot.
      s.Add(gen->scale == 1.0 ? CourseMap(c) : ScaledMap(CourseMap(c), gen->scale), courses);
    }
    return s;
  }
  std::vector<std::string> paths;
  // Without an error code a spec too long for a path (ENAMETOOLONG) threw here, an error that
  // named the spec but not its field; as a map list it is refused with both.
  std::error_code ec;
  if (std::filesystem::is_directory(spec, ec)) {
    for (const auto& e : std::filesystem::directory_iterator(spec)) {
      if (e.is_regular_file() && e.path().extension() == ".yaml")
        paths.push_back(e.path().string());
    }
    std::sort(paths.begin(), paths.end());
    if (paths.empty()) throw InputError(where, "a folder holding map .yaml files: " + spec);
  } else {
    for (const std::string& p : Split(spec, ',', EmptyItems::kKeep)) paths.push_back(Trim(p));
    // "a.yaml,,b.yaml" or "a.yaml,": a name left out, not a list of two.
    if (std::find(paths.begin(), paths.end(), "") != paths.end()) {
      throw InputError(where, std::string(kGeneratedSuiteForms) +
                                  ", a folder of maps or map files F,F,... "
                                  "without empty entries, got '" +
                                  spec + "'");
    }
  }
  RefuseRepeatedFiles(paths, where);
  // Results, summaries and figures are keyed by task name: two maps' tasks of one name could not
  // be told apart.
  std::map<std::string, std::string> owner;
  for (size_t k = 0; k < paths.size() && !stopped(); ++k) {
    s.Add(LoadMap(paths[k]), index);
    for (const Task& t : s.map(k).tasks) {
      const auto [it, added] = owner.emplace(t.name, paths[k]);
      if (!added) {
        throw InputError(where, paths[k] + ": task '" + t.name + "' is also a task of " +
                                    it->second +
                                    "; task names must differ across the maps of a set, as "
                                    "results are keyed by them (rename one in its tasks:)");
      }
    }
  }
  return s;
}

SuiteRunner::SuiteRunner(const Suite& suite, const EnvConfig& config)
    : suite_(suite), config_(config), envs_(suite.size()) {}

std::vector<TaskResult> SuiteRunner::Run(const Controller& controller, std::uint64_t seed) {
  return Run(controller, seed, nullptr);
}

std::vector<TaskResult> SuiteRunner::Run(
    const Controller& controller, std::uint64_t seed,
    const std::function<bool(const std::vector<TaskResult>&)>& more) {
  std::vector<TaskResult> out;
  std::uint64_t k = 0;
  for (size_t m = 0; m < suite_.size(); ++m) {
    for (const Task& t : suite_.map(m).tasks) {
      if (more && !more(out)) return out;
      out.push_back(EvaluateTask(env(m), controller, t, DeriveSeed(seed, k++), false));
    }
  }
  return out;
}

Env& SuiteRunner::env(size_t m) {
  // Made when first needed, so that a stop request does not wait for every map's.
  if (!envs_[m]) envs_[m] = std::make_unique<Env>(suite_.index(m), config_);
  return *envs_[m];
}

size_t SuiteRunner::tasks() const {
  size_t n = 0;
  for (size_t m = 0; m < suite_.size(); ++m) n += suite_.map(m).tasks.size();
  return n;
}

std::vector<TaskResult> EvaluateSuite(const Suite& suite, const EnvConfig& config,
                                      const Controller& controller, std::uint64_t seed) {
  return SuiteRunner(suite, config).Run(controller, seed);
}

SuiteValidator::SuiteValidator(const Suite& suite, const EnvConfig& config, std::uint64_t seed,
                               ValidationQuality quality)
    : suite_(suite),
      runner_(suite, config),
      actions_(config.actions),
      seed_(seed),
      quality_(quality),
      deterministic_(config.lidar.noise_stddev == 0.0 && config.lidar.dropout == 0.0 &&
                     config.v_noise == 0.0 && config.w_noise == 0.0) {
  for (size_t m = 0; m < suite_.size(); ++m) {
    for (const Task& t : suite_.map(m).tasks) courses_.push_back({m, &t});
  }
  const size_t n = courses_.size();
  last_.resize(n);
  last_failed_.assign(n, -1);
  value_.assign(n, 0.0);
  order_.resize(n);
  std::iota(order_.begin(), order_.end(), size_t{0});
}

const TaskResult& SuiteValidator::RunOrRecall(const QTable& q, size_t k, std::uint64_t seed) {
  LastRun& last = last_[k];
  if (deterministic_ && last.valid) {
    bool same = true;
    for (int s = 0; s < kNumStates && same; ++s) {
      const int a = last.action[static_cast<size_t>(s)];
      same = a < 0 || q.Greedy(s) == a;
    }
    if (same) {
      ++recalled_;
      return last.result;
    }
  }
  last.action.fill(-1);
  const Controller greedy = [&q, &last, this](const Observation& o) {
    const int s = o.state();
    const int a = q.Greedy(s);
    last.action[static_cast<size_t>(s)] = static_cast<std::int16_t>(a);
    return Command{actions_.v(a), actions_.w(a)};
  };
  last.result = EvaluateTask(runner_.env(courses_[k].map), greedy, *courses_[k].task, seed, false);
  last.valid = true;
  ++runs_;
  return last.result;
}

ValidationScore SuiteValidator::Check(const QTable& q, int check, int needed) {
  const int total = static_cast<int>(courses_.size());
  const std::uint64_t seed =
      DeriveSeed(seed_, kValidationStream + static_cast<std::uint64_t>(check));
  ValidationScore s;
  s.total = total;
  int failed = 0, run = 0;
  std::fill(value_.begin(), value_.end(), 0.0);
  for (const size_t k : order_) {
    // A table that can no longer pass `needed` courses would not be kept: its check stops.
    if (total - failed < needed) break;
    const TaskResult& r = RunOrRecall(q, k, DeriveSeed(seed, k));
    ++run;
    s.passed += r.success ? 1 : 0;
    failed += r.success ? 0 : 1;
    if (!r.success) last_failed_[k] = check;
    value_[k] = quality_ == ValidationQuality::kSpeed ? (r.success ? r.mean_speed_mps() : 0.0)
                                                      : r.good_fraction;
  }
  // Summed in suite order: a complete check's score does not depend on the order of its runs.
  for (const double v : value_) s.quality += v;
  s.complete = run == total;
  if (s.total > 0) s.quality /= s.total;
  // The next check runs the most recent failures first: a table that cannot reach the best
  // check then stops sooner.
  std::iota(order_.begin(), order_.end(), size_t{0});
  std::stable_sort(order_.begin(), order_.end(),
                   [this](size_t a, size_t b) { return last_failed_[a] > last_failed_[b]; });
  return s;
}

std::unique_ptr<TrainingWorlds> PrepareTraining(const std::vector<std::string>& map_paths,
                                                const TrainConfig& train,
                                                const WallIndexConfig& index,
                                                const std::atomic<bool>* stop) {
  auto w = std::make_unique<TrainingWorlds>();
  const auto stopped = [&] { return stop != nullptr && stop->load(); };
  RefuseRepeatedFiles(map_paths, "--map");
  for (size_t k = 0; k < map_paths.size() && !stopped(); ++k) {
    w->maps.Add(LoadMap(map_paths[k]), index);
  }
  if (!train.suite.empty()) {
    try {
      w->generated = Suite::Load(train.suite, "train.suite", index, stop);
    } catch (const InputError& e) {
      // A map of a folder or list the key names: say which key named it.
      if (e.where() == "train.suite") throw;
      throw InputError("train.suite", e.what());
    }
  }
  if (train.validation.every > 0) {
    if (!IsGeneratedSuite(train.validation.suite, "validate.suite")) {
      throw InputError("validate.suite", std::string(kGeneratedSuiteForms) +
                                             " (validation never uses evaluation maps), got '" +
                                             train.validation.suite + "'");
    }
    w->validation = Suite::Load(train.validation.suite, "validate.suite", index, stop);
  }
  if (stopped()) return w;
  const size_t given = w->maps.size(), generated = w->generated.size();
  const auto given_d = static_cast<double>(given), generated_d = static_cast<double>(generated);
  for (size_t k = 0; k < given; ++k) w->worlds.indices.push_back(&w->maps.index(k));
  for (size_t k = 0; k < generated; ++k) w->worlds.indices.push_back(&w->generated.index(k));
  if (given > 0 && generated > 0) {
    for (size_t k = 0; k < given; ++k) w->worlds.weights.push_back(train.map_weight / given_d);
    for (size_t k = 0; k < generated; ++k) {
      w->worlds.weights.push_back((1.0 - train.map_weight) / generated_d);
    }
  }
  if (w->worlds.indices.empty()) throw InputError("--map", "at least one map to train on");
  return w;
}

namespace {

// The environment of the validation checks' runs (and of a table repair's): the training run's,
// with validate.noise_stddev and validate.dropout in place of the LiDAR's own.
EnvConfig CheckEnv(const EnvConfig& env, const TrainConfig& train) {
  EnvConfig checks = env;
  if (train.validation.noise_stddev > 0) checks.lidar.noise_stddev = train.validation.noise_stddev;
  if (train.validation.dropout > 0) checks.lidar.dropout = train.validation.dropout;
  return checks;
}

// The environment of a table repair's runs: the checks', or without range noise and dropout.
EnvConfig RepairEnv(const EnvConfig& env, const TrainConfig& train) {
  if (train.repair.noisy) return CheckEnv(env, train);
  EnvConfig clean = env;
  clean.lidar.noise_stddev = 0;
  clean.lidar.dropout = 0;
  return clean;
}

// Table repair's noise streams start here, apart from the episodes' and the checks'.
constexpr std::uint64_t kRepairStream = 0x5245'5000'0000'0000ull;

// The repair's cases: every task of the generated training courses and/or the validation
// courses (never the --map worlds, which may be evaluation courses), train.repair_draws runs
// each with fixed noise seeds, the second and later from a start jittered as env.start_jitter
// and env.start_jitter_yaw jitter an episode's (a jittered start too near a wall is not used).
std::vector<RepairCase> RepairCases(const TrainingWorlds& worlds, const EnvConfig& env,
                                    const TrainConfig& train) {
  std::vector<RepairCase> cases;
  const auto add = [&](const Suite& suite) {
    for (size_t m = 0; m < suite.size(); ++m) {
      for (const Task& t : suite.map(m).tasks) {
        for (int d = 0; d < std::max(train.repair.draws, 1); ++d) {
          const std::uint64_t seed = DeriveSeed(train.seed, kRepairStream + cases.size());
          RepairCase c{&suite.index(m), t, seed};
          if (d > 0) {
            Rng rng(DeriveSeed(seed, 1));
            const double j = env.start_jitter, jy = env.start_jitter_yaw;
            const Pose p{t.start.x + rng.Uniform(-j, j), t.start.y + rng.Uniform(-j, j),
                         t.start.yaw + rng.Uniform(-jy, jy)};
            if (suite.index(m).Clearance({p.x, p.y}) > env.collision_distance) c.task.start = p;
          }
          cases.push_back(std::move(c));
        }
      }
    }
  };
  if (train.repair.on != RepairSuite::kValidate) add(worlds.generated);
  if (train.repair.on != RepairSuite::kTrain) add(worlds.validation);
  return cases;
}

}  // namespace

std::unique_ptr<SuiteValidator> MakeSuiteValidator(const TrainingWorlds& worlds,
                                                   const EnvConfig& env, const TrainConfig& train) {
  if (train.validation.every <= 0) return nullptr;
  return std::make_unique<SuiteValidator>(worlds.validation, CheckEnv(env, train), train.seed,
                                          train.validation.quality);
}

void RepairTrained(const TrainingWorlds& worlds, const EnvConfig& env, const TrainConfig& train,
                   TrainResult* result) {
  assert(result != nullptr);
  if (train.repair.budget <= 0 || result->interrupted) return;
  result->repair =
      RepairTable(result->q, RepairCases(worlds, env, train), RepairEnv(env, train), train.repair);
}

TrainResult TrainOn(const TrainingWorlds& worlds, const EnvConfig& env, const TrainConfig& train,
                    int batch, int threads, TrainOptions options) {
  const std::unique_ptr<SuiteValidator> validator = MakeSuiteValidator(worlds, env, train);
  if (validator) options.validator = validator.get();
  TrainResult result;
  if (batch > 1) {
    result = TrainBatched(worlds.worlds, env, train, batch, threads, options);
  } else {
    // A second thread runs each check while the next episodes train: the same result.
    options.overlap_validation = threads >= 2;
    EnvSet envs(worlds.worlds, env);
    result = Train(envs, &worlds.worlds, train, options);
  }
  RepairTrained(worlds, env, train, &result);
  return result;
}

}  // namespace wallfollow
