#pragma once

#include <wallfollow/perception.hpp>
#include <wallfollow/spaces.hpp>

namespace wallfollow {

// A velocity command.
struct Command {
  double v = 0;  // m/s along the heading
  double w = 0;  // rad/s, counter-clockwise positive
};

// The classical reference: a PD wall follower on the right-wall distance and the fitted wall
// angle from the same LiDAR perception the learner sees, with a front guard and a search arc
// when the wall is lost. Not learned; limited to the action set's speed and turn ranges.
struct PdConfig {
  double target = 0.75;               // meters from the right wall
  double kp = 1.6;                    // rad/s per meter of distance error
  double kd = 1.2;                    // rad/s per radian of wall angle
  double cruise = 0.5;                // m/s along a wall
  double slow = 0.2;                  // m/s when the front is close
  double front_guard = 0.9;           // meters; nearer than this ahead, turn left
  double slow_over = 1.5;             // meters beyond front_guard over which v rises to cruise
  double lost_above = 1.4;            // meters; a right wall farther than this is lost
  double search_radius = 0.75;        // meters, radius of the right arc that looks for a lost wall
  double w_max = 0.7853981633974483;  // rad/s
  double v_min = 0.2, v_max = 0.8;    // m/s
};

// The command for one observation.
Command PdWallFollower(const PdConfig& c, const Observation& o);

// The PD reference for a robot of other size and speeds: its distances scaled by the middle of
// the Good band (against the report's 0.75 m), its speeds the actions' (slowest, middle, fastest),
// its turn limit the actions' largest turn rate, and its gains scaled so that the response keeps
// its shape in time (rates by speed over length, kp once more by 1 / length). The report's
// perception and actions give PdConfig{} exactly.
PdConfig PdConfigFor(const PerceptionConfig& perception, const ActionSet& actions);

// The action of `actions` nearest to `cmd`: the nearest linear speed and the nearest turn rate,
// each on its own axis (ties: the lower index).
int NearestAction(const ActionSet& actions, const Command& cmd);

// The hand-written rule of scripts/rule_table.py over the 81 states: its action index (speed
// 0..2 times 3 plus turn 0 right, 1 straight, 2 left) in `state`. A wall close ahead or ahead on
// the right: turn left slowly; right Close: away from the wall; front Good: start the left turn;
// right Good: straight on, correcting the heading; nothing on the right: turn round the wall's end.
int RuleAction(int state);

// The PD wall follower as a policy over the learner's actions: its command for `o` snapped to the
// nearest action (the demonstrator of train.guide).
inline int PdAction(const PdConfig& c, const ActionSet& actions, const Observation& o) {
  return NearestAction(actions, PdWallFollower(c, o));
}

}  // namespace wallfollow
