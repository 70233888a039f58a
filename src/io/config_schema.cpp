#include "config_schema.hpp"

#include <wallfollow/error.hpp>

namespace wallfollow::schema {
namespace {

// Learning, stopping and validation.
std::vector<Row> TrainRows() {
  using R = Range;
  return {
      {"train.seed", "integer", Ref<std::uint64_t>{&At<&Config::train, &TrainConfig::seed>}},
      {"train.rule", "q|sarsa|expected_sarsa|double_q",
       Choice{[](const Config& c) { return std::string(LearningRuleName(c.train.learner.rule)); },
              [](Config& c, const std::string& v) { c.train.learner.rule = ParseLearningRule(v); },
              "q, sarsa, expected_sarsa or double_q"}},
      {"train.alpha", "learning rate",
       Ref<double>{&At<&Config::train, &TrainConfig::learner, &LearnerConfig::alpha>,
                   R::kProbability}},
      {"train.gamma", "discount",
       Ref<double>{&At<&Config::train, &TrainConfig::learner, &LearnerConfig::gamma>,
                   R::kProbability}},
      {"train.alpha_start",
       "step size max(alpha, alpha_start / n) at an entry's n-th update, 0: off",
       Ref<double>{&At<&Config::train, &TrainConfig::learner, &LearnerConfig::alpha_start>,
                   R::kProbability}},
      {"train.lambda", "eligibility-trace decay, 0: one-step TD (q: Watkins, sarsa: Sarsa(lambda))",
       Ref<double>{&At<&Config::train, &TrainConfig::learner, &LearnerConfig::lambda>,
                   R::kProbability}},
      {"train.epsilon0", "probability",
       Ref<double>{&At<&Config::train, &TrainConfig::epsilon0>, R::kProbability}},
      {"train.beta", "decay per episode",
       Ref<double>{&At<&Config::train, &TrainConfig::beta>, R::kProbability}},
      {"train.epsilon_min", "probability, floor of the schedule",
       Ref<double>{&At<&Config::train, &TrainConfig::epsilon_min>, R::kProbability}},
      {"train.q_init", "reward units, initial value of every entry",
       Ref<double>{&At<&Config::train, &TrainConfig::q_init>}},
      {"train.return_threshold", "reward units",
       Ref<double>{&At<&Config::train, &TrainConfig::return_threshold>}},
      {"train.max_steps", "steps per episode",
       Ref<int>{&At<&Config::train, &TrainConfig::max_steps>, R::kPositive}},
      {"train.truncate_after", "steps without a wall-following reward, 0: off",
       Ref<int>{&At<&Config::train, &TrainConfig::truncate_after>, R::kNonNegative}},
      {"train.max_episodes", "episodes",
       Ref<int>{&At<&Config::train, &TrainConfig::max_episodes>, R::kPositive}},
      {"train.max_total_steps", "steps per run, 0: no cap",
       Ref<std::uint64_t>{&At<&Config::train, &TrainConfig::max_total_steps>}},
      {"train.convergence_window", "episodes",
       Ref<int>{&At<&Config::train, &TrainConfig::convergence_window>, R::kPositive}},
      {"train.suite",
       "generated training courses gen:N:SEED, bld:N:SEED or both joined by +, or empty",
       Ref<std::string>{&At<&Config::train, &TrainConfig::suite>}},
      {"train.map_weight", "share of episodes on the --map worlds when train.suite is set",
       Ref<double>{&At<&Config::train, &TrainConfig::map_weight>, R::kProbability}},
      {"train.focus", "failure-focused sampling: weight x (1 + focus x collision rate), 0: off",
       Ref<double>{&At<&Config::train, &TrainConfig::focus>, R::kNonNegative}},
      {"train.explore_starts", "share of episodes starting in the least updated state, 0: off",
       Ref<double>{&At<&Config::train, &TrainConfig::explore_starts>, R::kProbability}},
      {"train.min_tries", "updates of every action of a state before epsilon-greedy, 0: off",
       Ref<int>{&At<&Config::train, &TrainConfig::min_tries>, R::kNonNegative}},
      {"train.guide",
       "probability of the demonstrator's (PD wall follower's) action at episode 0, 0: off",
       Ref<double>{&At<&Config::train, &TrainConfig::guide>, R::kProbability}},
      {"train.guide_decay", "factor per episode of train.guide",
       Ref<double>{&At<&Config::train, &TrainConfig::guide_decay>, R::kProbability}},
      {"train.guide_per", "step|episode, what one draw of train.guide decides",
       Choice{[](const Config& c) { return std::string(GuideUnitName(c.train.guide_per)); },
              [](Config& c, const std::string& v) { c.train.guide_per = ParseGuideUnit(v); },
              "step or episode"}},
      {"train.guide_by", "pd|rule, the demonstrator of train.guide",
       Choice{[](const Config& c) { return std::string(GuideByName(c.train.guide_by)); },
              [](Config& c, const std::string& v) { c.train.guide_by = ParseGuideBy(v); },
              "pd or rule"}},
      {"train.fallback", "none|nearest, for states never visited",
       Choice{[](const Config& c) { return std::string(FallbackName(c.train.fallback)); },
              [](Config& c, const std::string& v) { c.train.fallback = ParseFallback(v); },
              "none or nearest"}},
  };
}

// The table repair after training (repair.hpp).
std::vector<Row> RepairRows() {
  using R = Range;
  return {
      {"train.repair", "control steps of table repair after training, 0: off",
       Ref<std::uint64_t>{&At<&Config::train, &TrainConfig::repair, &RepairConfig::budget>}},
      {"train.repair_window", "steps before a repair course's failure whose states are changed",
       Ref<int>{&At<&Config::train, &TrainConfig::repair, &RepairConfig::window>, R::kPositive}},
      {"train.repair_alternatives", "actions tried per state by the repair, best Q value first",
       Ref<int>{&At<&Config::train, &TrainConfig::repair, &RepairConfig::alternatives>,
                R::kNonNegative}},
      {"train.repair_depth", "changes made together for one failing repair course",
       Ref<int>{&At<&Config::train, &TrainConfig::repair, &RepairConfig::depth>, R::kPositive}},
      {"train.repair_on", "train|validate|both, the courses the repair runs",
       Choice{[](const Config& c) { return std::string(RepairSuiteName(c.train.repair.on)); },
              [](Config& c, const std::string& v) { c.train.repair.on = ParseRepairSuite(v); },
              "train, validate or both"}},
      {"train.repair_noise", "checks|none, the repair's runs with the checks' noise or clean",
       Choice{[](const Config& c) { return std::string(c.train.repair.noisy ? "checks" : "none"); },
              [](Config& c, const std::string& v) {
                if (v != "checks" && v != "none") throw InputError("", "checks or none");
                c.train.repair.noisy = v == "checks";
              },
              "checks or none"}},
      {"train.repair_draws", "runs per repair course, each with its own noise draw",
       Ref<int>{&At<&Config::train, &TrainConfig::repair, &RepairConfig::draws>, R::kPositive}},
  };
}

// The selection of the kept table by validation checks.
std::vector<Row> ValidateRows() {
  using R = Range;
  return {
      {"validate.every", "episodes between validation checks, 0: off",
       Ref<int>{&At<&Config::train, &TrainConfig::validation, &ValidationConfig::every>,
                R::kNonNegative}},
      {"validate.patience", "checks in a row passing every course to stop",
       Ref<int>{&At<&Config::train, &TrainConfig::validation, &ValidationConfig::patience>,
                R::kPositive}},
      {"validate.suite", "validation courses gen:N:SEED, bld:N:SEED or both joined by +",
       Ref<std::string>{&At<&Config::train, &TrainConfig::validation, &ValidationConfig::suite>}},
      {"validate.quality", "good|speed, the tie-break between checks passing as many courses",
       Choice{[](const Config& c) {
                return std::string(ValidationQualityName(c.train.validation.quality));
              },
              [](Config& c, const std::string& v) {
                c.train.validation.quality = ParseValidationQuality(v);
              },
              "good or speed"}},
      {"validate.noise_stddev", "m, LiDAR range noise of the checks' runs, 0: lidar.noise_stddev",
       Ref<double>{&At<&Config::train, &TrainConfig::validation, &ValidationConfig::noise_stddev>,
                   R::kNonNegative}},
      {"validate.dropout", "dropped-beam probability of the checks' runs, 0: lidar.dropout",
       Ref<double>{&At<&Config::train, &TrainConfig::validation, &ValidationConfig::dropout>,
                   R::kProbability}},
  };
}

// The robot, its task and the physics.
std::vector<Row> EnvRows() {
  using R = Range;
  return {
      {"env.spawn", "origin|starts|random",
       Choice{[](const Config& c) { return std::string(SpawnModeName(c.env.spawn)); },
              [](Config& c, const std::string& v) { c.env.spawn = ParseSpawnMode(v); },
              "origin, starts or random"}},
      {"env.collision_distance", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::collision_distance>, R::kNonNegative}},
      {"env.spawn_clearance", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::spawn_clearance>, R::kNonNegative}},
      {"env.start_jitter", "m, uniform +- on x and y of a start pose",
       Ref<double>{&At<&Config::env, &EnvConfig::start_jitter>, R::kNonNegative}},
      {"env.start_jitter_yaw", "rad, uniform +- on the yaw of a start pose",
       Ref<double>{&At<&Config::env, &EnvConfig::start_jitter_yaw>, R::kNonNegative}},
      {"env.v_noise", "fraction, Gaussian stddev of the commanded speed",
       Ref<double>{&At<&Config::env, &EnvConfig::v_noise>, R::kNonNegative}},
      {"env.w_noise", "rad/s, Gaussian stddev added to the commanded turn rate",
       Ref<double>{&At<&Config::env, &EnvConfig::w_noise>, R::kNonNegative}},
      {"world.robot_radius", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::world, &WorldConfig::robot_radius>, R::kPositive}},
      {"world.robot_density", "kg/m^2",
       Ref<double>{&At<&Config::env, &EnvConfig::world, &WorldConfig::robot_density>,
                   R::kPositive}},
      {"world.control_period", "s",
       Ref<double>{&At<&Config::env, &EnvConfig::world, &WorldConfig::control_period>,
                   R::kPositive}},
      {"world.substeps", "Box2D steps per control period",
       Ref<int>{&At<&Config::env, &EnvConfig::world, &WorldConfig::substeps>, R::kPositive}},
      {"world.velocity_iterations", "iterations",
       Ref<int>{&At<&Config::env, &EnvConfig::world, &WorldConfig::velocity_iterations>,
                R::kPositive}},
      {"world.position_iterations", "iterations",
       Ref<int>{&At<&Config::env, &EnvConfig::world, &WorldConfig::position_iterations>,
                R::kPositive}},
  };
}

// The LiDAR, perception, reward, actions and the wall index.
std::vector<Row> SensorRows() {
  using R = Range;
  return {
      {"lidar.num_beams", "beams",
       Ref<int>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::num_beams>, R::kPositive}},
      {"lidar.angle_min", "rad",
       Ref<double>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::angle_min>}},
      {"lidar.angle_increment", "rad",
       Ref<double>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::angle_increment>,
                   R::kPositive}},
      {"lidar.range_min", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::range_min>, R::kNonNegative}},
      {"lidar.range_max", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::range_max>, R::kPositive}},
      {"lidar.noise_stddev", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::noise_stddev>,
                   R::kNonNegative}},
      {"lidar.dropout", "probability that a beam reports no return",
       Ref<double>{&At<&Config::env, &EnvConfig::lidar, &LidarConfig::dropout>, R::kProbability}},
      {"lidar.dropout_value", "inf|zero, what a dropped beam reads",
       Choice{
           [](const Config& c) { return std::string(DropoutValueName(c.env.lidar.dropout_value)); },
           [](Config& c, const std::string& v) {
             c.env.lidar.dropout_value = ParseDropoutValue(v);
           },
           "inf or zero"}},
      {"perception.front_from", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::front_from>}},
      {"perception.front_to", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::front_to>}},
      {"perception.front_right_from", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::front_right_from>}},
      {"perception.front_right_to", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::front_right_to>}},
      {"perception.right_from", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::right_from>}},
      {"perception.right_to", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::right_to>}},
      {"perception.close_below", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::close_below>,
                   R::kPositive}},
      {"perception.far_above", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::far_above>,
                   R::kPositive}},
      {"perception.fit_from", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::fit_from>}},
      {"perception.fit_to", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::fit_to>}},
      {"perception.fit_max_range", "m",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::fit_max_range>,
                   R::kPositive}},
      {"perception.fit_min_points", "points",
       Ref<int>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::fit_min_points>,
                R::kPositive}},
      {"perception.aligned_within", "deg",
       Ref<double>{&At<&Config::env, &EnvConfig::perception, &PerceptionConfig::aligned_within>,
                   R::kPositive}},
      {"reward.good_aligned", "reward units",
       Ref<double>{&At<&Config::env, &EnvConfig::reward, &RewardConfig::good_aligned>}},
      {"reward.close", "reward units",
       Ref<double>{&At<&Config::env, &EnvConfig::reward, &RewardConfig::close>}},
      {"reward.follow_step", "reward units per step",
       Ref<double>{&At<&Config::env, &EnvConfig::reward, &RewardConfig::follow_step>}},
      {"reward.collision", "reward units",
       Ref<double>{&At<&Config::env, &EnvConfig::reward, &RewardConfig::collision>}},
      {"reward.progress", "reward units per m/s of commanded speed on a wall-following step",
       Ref<double>{&At<&Config::env, &EnvConfig::reward, &RewardConfig::progress>}},
      {"reward.front_penalty",
       "reward units per m/s of commanded speed on a step ending with the front Good or Close",
       Ref<double>{&At<&Config::env, &EnvConfig::reward, &RewardConfig::front_penalty>,
                   R::kNonNegative}},
      {"reward.streak_cap", "steps of the streak the streak term pays for (0: no cap)",
       Ref<int>{&At<&Config::env, &EnvConfig::reward, &RewardConfig::streak_cap>, R::kNonNegative}},
      {"actions.linear", "m/s, three values",
       Ref<Triple>{&At<&Config::env, &EnvConfig::actions, &ActionSet::linear>}},
      {"actions.angular", "rad/s, three values",
       Ref<Triple>{&At<&Config::env, &EnvConfig::actions, &ActionSet::angular>}},
  };
}

std::vector<Row> IndexRows() {
  using R = Range;
  return {
      {"index.leaf_size", "surfaces per leaf of the LiDAR's tree",
       Ref<int>{&At<&Config::index, &WallIndexConfig::leaf_size>, R::kPositive}},
      {"index.clearance_margin", "m, exact clearance up to this distance",
       Ref<double>{&At<&Config::index, &WallIndexConfig::clearance_margin>, R::kPositive}},
      {"index.visible_sets_from", "surfaces; visible sets for maps this big, 0: off",
       Ref<int>{&At<&Config::index, &WallIndexConfig::visible_sets_from>, R::kNonNegative}},
      {"index.visible_set_cell", "m, cell side of the visible sets, 0: from the map's area",
       Ref<double>{&At<&Config::index, &WallIndexConfig::visible_set_cell>, R::kNonNegative}},
      {"index.visible_set_range", "m, the longest lidar.range_max the sets serve",
       Ref<double>{&At<&Config::index, &WallIndexConfig::visible_set_range>, R::kPositive}},
  };
}

}  // namespace

// Every field, in the order of --list-keys and config.yaml. Built once.
const std::vector<Row>& Rows() {
  static const std::vector<Row> rows = [] {
    std::vector<Row> all;
    for (const auto& part :
         {TrainRows(), RepairRows(), ValidateRows(), EnvRows(), SensorRows(), IndexRows()}) {
      all.insert(all.end(), part.begin(), part.end());
    }
    return all;
  }();
  return rows;
}

const Row* FindRow(const std::string& key) {
  for (const Row& r : Rows()) {
    if (key == r.key) return &r;
  }
  return nullptr;
}

}  // namespace wallfollow::schema
