#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <sstream>
#include <vector>
#include <wallfollow/error.hpp>
#include <wallfollow/io.hpp>
#include <wallfollow/qtable.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow {
namespace {

constexpr char kNpyMagic[] = "\x93NUMPY";
constexpr char kNpyHeader[] = "{'descr': '<f8', 'fortran_order': False, 'shape': (81, 9), }";

// The value of 'key' in a compacted NPY header dict ("{'descr':'<f8','shape':(81,9),}"), or "".
std::string HeaderField(const std::string& header, const std::string& key) {
  const std::string quoted = "'" + key + "':";
  const size_t at = header.find(quoted);
  if (at == std::string::npos) return "";
  size_t end = at + quoted.size();
  int depth = 0;
  for (; end < header.size(); ++end) {
    const char c = header[end];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if ((c == ',' && depth == 0) || c == '}') break;
  }
  return header.substr(at + quoted.size(), end - at - quoted.size());
}

}  // namespace

int QTable::Greedy(int state) const {
  int best = 0;
  for (int a = 1; a < kNumActions; ++a) {
    if (at(state, a) > at(state, best)) best = a;
  }
  return best;
}

double QTable::MaxValue(int state) const { return at(state, Greedy(state)); }

std::string QTableToCsv(const QTable& q, const ActionSet& actions) {
  std::string out = "state";
  for (int a = 0; a < kNumActions; ++a) out += "," + ActionName(actions, a);
  out += "\n";
  for (int s = 0; s < kNumStates; ++s) {
    out += StateName(s);
    for (int a = 0; a < kNumActions; ++a) out += "," + FormatDouble(q.at(s, a));
    out += "\n";
  }
  return out;
}

std::string QTableToNpy(const QTable& q) {
  std::string header = kNpyHeader;
  // Magic (6) + version (2) + length (2) + header + '\n' is padded to a multiple of 64.
  const size_t total = (10 + header.size() + 1 + 63) / 64 * 64;
  header.append(total - 10 - header.size() - 1, ' ');
  header += '\n';
  std::string out(kNpyMagic, 6);
  out += '\x01';
  out += '\x00';
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  out += header;
  static_assert(std::endian::native == std::endian::little, "NPY output assumes little endian");
  out.append(reinterpret_cast<const char*>(q.values.data()), sizeof(double) * q.values.size());
  return out;
}

namespace {

// The header row must name the configuration's actions in index order: a table written for
// another action set, or with its columns swapped, would steer the robot with the wrong commands.
void CheckCsvHeader(const std::vector<std::string>& cells, const ActionSet& actions,
                    const std::string& source, int line_no) {
  if (cells.size() != 1 + kNumActions || Trim(cells[0]) != "state") {
    throw InputError(source, line_no, "a header 'state' followed by 9 action columns");
  }
  for (int a = 0; a < kNumActions; ++a) {
    const std::string name = Trim(cells[1 + static_cast<size_t>(a)]);
    if (name != ActionName(actions, a)) {
      throw InputError(
          source, line_no,
          "column " + std::to_string(a + 2) + " of the header: action '" + ActionName(actions, a) +
              "' (the configuration's actions.linear/angular, in index order), found '" + name +
              "'");
    }
  }
}

}  // namespace

QTable ParseQTableCsv(const std::string& raw, const std::string& source, const ActionSet& actions) {
  // A UTF-8 byte order mark (spreadsheets write one) is not part of the header.
  const std::string text = raw.rfind("\xEF\xBB\xBF", 0) == 0 ? raw.substr(3) : raw;
  int bad_line = 0;
  const std::string encoding = TextEncodingProblem(text, bad_line);
  if (!encoding.empty()) throw InputError(source, bad_line, encoding);
  QTable q;
  std::istringstream in(text);
  std::string line;
  int line_no = 0, row = -1;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (Trim(line).empty()) continue;
    const auto cells = Split(line, ',', EmptyItems::kKeep);
    if (row == -1) {
      CheckCsvHeader(cells, actions, source, line_no);
      row = 0;
      continue;
    }
    if (row >= kNumStates) throw InputError(source, line_no, "exactly 81 state rows (found more)");
    if (cells.size() != 1 + kNumActions) {
      throw InputError(
          source, line_no,
          "a state name and 9 values, found " + std::to_string(cells.size()) + " columns");
    }
    if (Trim(cells[0]) != StateName(row)) {
      throw InputError(source, line_no,
                       "expected state '" + StateName(row) + "' in row " + std::to_string(row) +
                           ", found '" + cells[0] + "'");
    }
    for (int a = 0; a < kNumActions; ++a) {
      const std::string cell = Trim(cells[1 + a]);
      const std::optional<double> v = ParseDecimal(cell);
      if (!v) {
        throw InputError(
            source, line_no,
            "a finite number in column " + std::to_string(a + 2) + ", found '" + cell + "'");
      }
      q.at(row, a) = *v;
    }
    ++row;
  }
  if (row < kNumStates) {
    throw InputError(source, line_no,
                     "81 state rows after the header, found " + std::to_string(std::max(row, 0)));
  }
  return q;
}

QTable ParseQTableNpy(const std::string& bytes, const std::string& source) {
  if (bytes.size() < 10 || std::memcmp(bytes.data(), kNpyMagic, 6) != 0) {
    throw InputError(source, "an NPY file (magic \\x93NUMPY)");
  }
  const int major = static_cast<unsigned char>(bytes[6]);
  size_t len = 0, start = 0;
  if (major == 1) {
    len = static_cast<unsigned char>(bytes[8]) | static_cast<unsigned char>(bytes[9]) << 8;
    start = 10;
  } else if (major == 2 || major == 3) {
    if (bytes.size() < 12) throw InputError(source, "an NPY header");
    for (int k = 0; k < 4; ++k)
      len |= static_cast<size_t>(static_cast<unsigned char>(bytes[8 + k])) << (8 * k);
    start = 12;
  } else {
    throw InputError(source, "NPY format version 1, 2 or 3");
  }
  if (bytes.size() < start + len) throw InputError(source, "an NPY header (file is truncated)");
  std::string header = bytes.substr(start, len);
  std::string compact;
  for (char c : header) {
    if (!std::isspace(static_cast<unsigned char>(c))) compact += c;
  }
  const std::string descr = HeaderField(compact, "descr");
  const std::string order = HeaderField(compact, "fortran_order");
  const std::string shape = HeaderField(compact, "shape");
  if (descr != "'<f8'" && descr != "'<f4'") {
    throw InputError(source, "header field descr: '<f8' (little-endian float64) or '<f4', found " +
                                 (descr.empty() ? std::string("none") : descr));
  }
  if (order != "False") {
    throw InputError(source, "header field fortran_order: False (C order), found " +
                                 (order.empty() ? std::string("none") : order));
  }
  if (shape != "(81,9)") {
    throw InputError(source, "header field shape: (81, 9) (81 states x 9 actions), found " +
                                 (shape.empty() ? std::string("none") : shape));
  }
  // numpy refuses a header with any other key ("Header does not contain the correct keys").
  int entries = 0, depth = 0;
  for (size_t k = 0; k < compact.size(); ++k) {
    const char c = compact[k];
    depth += (c == '(' || c == '{' || c == '[') - (c == ')' || c == '}' || c == ']');
    if (c == ':' && depth == 1) ++entries;
  }
  if (entries != 3) {
    throw InputError(source, "header fields descr, fortran_order and shape only, found " +
                                 std::to_string(entries) + " fields");
  }
  const size_t data = start + len;
  const size_t width = descr == "'<f4'" ? sizeof(float) : sizeof(double);
  if (bytes.size() != data + width * kNumStates * kNumActions) {
    throw InputError(source, "81 * 9 values after the header, found " +
                                 std::to_string((bytes.size() - data) / width));
  }
  QTable q;
  if (width == sizeof(float)) {
    std::vector<float> f(q.values.size());
    std::memcpy(f.data(), bytes.data() + data, sizeof(float) * f.size());
    std::copy(f.begin(), f.end(), q.values.begin());
  } else {
    std::memcpy(q.values.data(), bytes.data() + data, sizeof(double) * q.values.size());
  }
  for (size_t i = 0; i < q.values.size(); ++i) {
    if (!std::isfinite(q.values[i])) {
      throw InputError(source, "finite values, found a NaN or infinity at state " +
                                   std::to_string(i / kNumActions) + ", action " +
                                   std::to_string(i % kNumActions));
    }
  }
  return q;
}

QTable LoadQTable(const std::string& path, const ActionSet& actions) {
  const std::string bytes = ReadFile(path);
  const auto ends = [&](const char* s) {
    const size_t n = std::strlen(s);
    return path.size() >= n && path.compare(path.size() - n, n, s) == 0;
  };
  if (ends(".npy")) return ParseQTableNpy(bytes, path);
  if (ends(".csv")) return ParseQTableCsv(bytes, path, actions);
  throw InputError(path, "a Q-table file ending in .csv or .npy");
}

void SaveQTable(const QTable& q, const ActionSet& actions, const std::string& path) {
  const bool npy = path.size() >= 4 && path.compare(path.size() - 4, 4, ".npy") == 0;
  WriteFileAtomic(path, npy ? QTableToNpy(q) : QTableToCsv(q, actions));
}

}  // namespace wallfollow
