// yaml-cpp errors as wallfollow's one input error type, shared by the map and config loaders.
// Private to src/ (core and io).
#pragma once

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <set>
#include <sstream>
#include <string>
#include <vector>
#include <wallfollow/error.hpp>
#include <wallfollow/text.hpp>

namespace wallfollow {

// Walks a document's parse events before it is loaded, refusing what yaml-cpp accepts silently:
// a key twice in one mapping (the later block would be dropped) and aliases (*name), which let a
// small file expand to any size. Our files have no use for either. It also refuses a quoted
// scalar that the file ends inside: yaml-cpp reads it as closed at the end of the file.
class YamlShapeCheck : public YAML::EventHandler {
 public:
  YamlShapeCheck(const std::string& source, const std::string& text)
      : source_(source), text_(text) {}

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { Node(nullptr); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t) override {
    throw InputError(source_, mark.line + 1,
                     "no YAML aliases (*name): write the value out where it is used");
  }
  void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t,
                const std::string& value) override {
    if (tag == "!") CheckQuoteClosed(mark);  // "!": a quoted (or block) scalar, not a plain one
    Node(&value, mark);
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {
    Node(nullptr);
    frames_.push_back({false, true, {}});
  }
  void OnSequenceEnd() override { frames_.pop_back(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {
    Node(nullptr);
    frames_.push_back({true, true, {}});
  }
  void OnMapEnd() override { frames_.pop_back(); }

 private:
  struct Frame {
    bool is_map;
    bool expecting_key;
    std::set<std::string> keys;
  };

  // A scalar starting with a quote must have its closing quote before the end of the text
  // ('' in single quotes and \" in double quotes do not close it).
  void CheckQuoteClosed(const YAML::Mark& mark) const {
    // yaml-cpp counts positions after a UTF-8 byte-order mark. UTF-16 and UTF-32 text (whose
    // positions would not be offsets into `text_`) LoadYaml refuses before parsing.
    const bool bom = text_.rfind("\xEF\xBB\xBF", 0) == 0;
    const size_t at = static_cast<size_t>(mark.pos) + (bom ? 3 : 0);
    if (mark.pos < 0 || at >= text_.size()) return;
    const char quote = text_[at];
    if (quote != '"' && quote != '\'') return;
    for (size_t i = at + 1; i < text_.size(); ++i) {
      if (quote == '"' && text_[i] == '\\') {
        ++i;
      } else if (text_[i] == quote) {
        if (quote == '"' || i + 1 >= text_.size() || text_[i + 1] != '\'') return;
        ++i;
      }
    }
    throw InputError(source_, mark.line + 1,
                     std::string("a closing ") + quote +
                         " for the quoted value that starts here "
                         "(the file ends inside it)");
  }

  // One node in the innermost collection: in a mapping, keys and values alternate.
  void Node(const std::string* scalar, const YAML::Mark& mark = YAML::Mark::null_mark()) {
    if (frames_.empty() || !frames_.back().is_map) return;
    Frame& f = frames_.back();
    if (f.expecting_key && scalar != nullptr && !f.keys.insert(*scalar).second) {
      throw InputError(source_, mark.line + 1,
                       "each key once in a mapping, but '" + *scalar + "' is given again");
    }
    f.expecting_key = !f.expecting_key;
  }

  const std::string& source_;
  const std::string& text_;
  std::vector<Frame> frames_;
};

// The 1-based line of the second "---" document marker of `text` (or of the first, if the file
// starts without one), for the error line; 0 if none is found.
inline int LineOfSecondDocument(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  int n = 0, markers = 0, content = 0;
  while (std::getline(in, line)) {
    ++n;
    if (line.rfind("---", 0) == 0) {
      if (++markers == 2 || content > 0) return n;
    } else if (!line.empty() && line[0] != '#') {
      ++content;
    }
  }
  return 0;
}

// The 1-based number of the first line of `text` starting with `prefix`, or 0.
inline int LineStartingWith(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    if (line.rfind(prefix, 0) == 0) return n;
  }
  return 0;
}

// Parses YAML text; a syntax error, a duplicate key or an alias is an InputError naming `source`
// and the line.
inline YAML::Node LoadYaml(const std::string& text, const std::string& source) {
  int line = 0;
  const std::string encoding = TextEncodingProblem(text, line);
  if (!encoding.empty()) throw InputError(source, line, encoding);
  // yaml-cpp expands a %TAG handle's tags and then ignores them: a directive that changes nothing
  // the file means is a mistake.
  if (const int tag = LineStartingWith(text, "%TAG"); tag > 0) {
    throw InputError(source, tag, "no %TAG directive (tags mean nothing in a wallfollow file)");
  }
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    YamlShapeCheck check(source, text);
    parser.HandleNextDocument(check);
    // A second document ("---" and more) would be dropped silently by YAML::Load.
    YamlShapeCheck rest(source, text);
    if (parser.HandleNextDocument(rest)) {
      throw InputError(source, LineOfSecondDocument(text),
                       "one YAML document, but the file holds another after it ('---')");
    }
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.line + 1, "malformed YAML (" + e.msg + ")");
  }
}

// Runs `fn`, turning any yaml-cpp exception that escaped the field checks (a missing node read
// as a sequence, say) into an InputError naming the line; `what` is what was expected.
template <class Fn>
auto GuardYaml(const std::string& source, const std::string& what, Fn&& fn) {
  try {
    return fn();
  } catch (const YAML::Exception& e) {
    throw InputError(source, e.mark.is_null() ? 0 : e.mark.line + 1, what + " (" + e.msg + ")");
  }
}

}  // namespace wallfollow
