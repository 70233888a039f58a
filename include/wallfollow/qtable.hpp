#pragma once

#include <array>
#include <string>
#include <wallfollow/spaces.hpp>

namespace wallfollow {

// The 81 x 9 action-value table, row-major by state then action.
struct QTable {
  std::array<double, kNumStates * kNumActions> values{};  // reward units

  double& at(int state, int action) { return values[state * kNumActions + action]; }
  double at(int state, int action) const { return values[state * kNumActions + action]; }
  // The greedy action: the first action with the largest value (numpy argmax's tie rule).
  int Greedy(int state) const;
  double MaxValue(int state) const;
};

// CSV: a header "state,<9 action names>" and 81 rows "<state name>,<9 values>" in index order.
std::string QTableToCsv(const QTable& q, const ActionSet& actions);
// NPY 1.0: little-endian float64, C order, shape (81, 9).
std::string QTableToNpy(const QTable& q);

// Loads a .csv or .npy table, checking its shape, state order and values, and for a CSV that its
// header names `actions` in index order (an NPY file carries no action names). Throws InputError
// naming the file and line (CSV) or header field (NPY).
QTable LoadQTable(const std::string& path, const ActionSet& actions);
QTable ParseQTableCsv(const std::string& text, const std::string& source, const ActionSet& actions);
QTable ParseQTableNpy(const std::string& bytes, const std::string& source);

// Writes qtable.csv and qtable.npy-style files atomically.
void SaveQTable(const QTable& q, const ActionSet& actions, const std::string& path);

}  // namespace wallfollow
