#include "planner/plan/plan_reader.h"

#include <cctype>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "absl/container/flat_hash_map.h"
#include "absl/container/flat_hash_set.h"
#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace sextant::planner {
namespace {

std::string Lower(std::string_view s) {
  std::string out(s);
  absl::AsciiStrToLower(&out);
  return out;
}

// Key of a ground action: lower-case schema and arguments joined by single spaces.
std::string ActionKey(std::string_view schema, const std::vector<std::string>& args) {
  std::string key = Lower(schema);
  for (const std::string& a : args) absl::StrAppend(&key, " ", Lower(a));
  return key;
}

bool IsNameChar(char c) {
  return !std::isspace(static_cast<unsigned char>(c)) && c != '(' && c != ')' && c != '[' &&
         c != ']' && c != ';' && c != ':';
}

class LineParser {
 public:
  LineParser(std::string_view file, int line_number, std::string_view line)
      : file_(file), line_number_(line_number), line_(line) {}

  absl::Status Error(size_t col, std::string_view what) const {
    return absl::InvalidArgumentError(
        absl::StrCat(std::string(file_), ":", line_number_, ":", col + 1, ": ", std::string(what)));
  }

  void SkipSpace() {
    while (pos_ < line_.size() && std::isspace(static_cast<unsigned char>(line_[pos_]))) ++pos_;
  }
  // True at the end of the line or at a comment.
  bool AtEnd() {
    SkipSpace();
    return pos_ >= line_.size() || line_[pos_] == ';';
  }
  size_t pos() const { return pos_; }
  char Peek() const { return pos_ < line_.size() ? line_[pos_] : '\0'; }
  void Advance() { ++pos_; }

  // A run of characters up to whitespace or punctuation.
  std::string_view Word() {
    const size_t begin = pos_;
    while (pos_ < line_.size() && IsNameChar(line_[pos_])) ++pos_;
    return line_.substr(begin, pos_ - begin);
  }
  // A number token: digits, sign, decimal point (stops at ':' or ']').
  std::string_view NumberText() {
    const size_t begin = pos_;
    while (pos_ < line_.size() && (std::isdigit(static_cast<unsigned char>(line_[pos_])) ||
                                   line_[pos_] == '.' || line_[pos_] == '+' ||
                                   line_[pos_] == '-' || line_[pos_] == 'e' ||
                                   line_[pos_] == 'E')) {
      ++pos_;
    }
    return line_.substr(begin, pos_ - begin);
  }

 private:
  std::string_view file_;
  int line_number_;
  std::string_view line_;
  size_t pos_ = 0;
};

struct ActionIndex {
  absl::flat_hash_map<std::string, ActionId> by_key;
  // Arity of every known schema: the domain's (Task::schemas) when the front end recorded
  // them, else those of the ground actions.
  absl::flat_hash_map<std::string, size_t> arity;
  absl::flat_hash_set<std::string> grounded;  // schemas with at least one ground action
  absl::flat_hash_set<std::string> objects;   // empty when the Task does not list them
};

ActionIndex BuildIndex(const Task& task) {
  ActionIndex index;
  index.by_key.reserve(task.actions.size());
  for (const SchemaInfo& s : task.schemas) index.arity.emplace(Lower(s.name), s.arity);
  for (const std::string& o : task.objects) index.objects.insert(Lower(o));
  for (size_t i = 0; i < task.actions.size(); ++i) {
    const GroundAction& a = task.actions[i];
    // The first action with a key wins, so that duplicates (never produced by the grounder)
    // still resolve deterministically.
    index.by_key.emplace(ActionKey(a.schema, a.args), static_cast<ActionId>(i));
    index.grounded.insert(Lower(a.schema));
    index.arity.emplace(Lower(a.schema), a.args.size());
  }
  return index;
}

absl::StatusOr<TimedAction> ParseLine(const Task& task, const ActionIndex& index,
                                      LineParser& p) {
  TimedAction out;
  // Start time.
  p.SkipSpace();
  const size_t time_col = p.pos();
  const std::string_view time_text = p.NumberText();
  if (time_text.empty()) {
    return p.Error(time_col, "expected a start time, as in '0.000: (action args) [duration]'");
  }
  absl::StatusOr<Time> start = ParseTime(time_text, task.resolution);
  if (!start.ok()) return p.Error(time_col, std::string(start.status().message()));
  if (*start < 0) {
    return p.Error(time_col, absl::StrCat("start time ", std::string(time_text),
                                          " is negative"));
  }
  out.start = *start;
  p.SkipSpace();
  if (p.Peek() != ':') return p.Error(p.pos(), "expected ':' after the start time");
  p.Advance();

  // (name args)
  p.SkipSpace();
  const size_t open_col = p.pos();
  if (p.Peek() != '(') return p.Error(open_col, "expected '(' before the action name");
  p.Advance();
  p.SkipSpace();
  const size_t name_col = p.pos();
  const std::string_view name = p.Word();
  if (name.empty()) return p.Error(name_col, "expected an action name");
  std::vector<std::string> args;
  std::vector<size_t> arg_cols;
  while (true) {
    p.SkipSpace();
    if (p.Peek() == ')') break;
    if (p.Peek() == '\0' || p.Peek() == ';') {
      return p.Error(p.pos(), absl::StrCat("missing ')' after action (", std::string(name)));
    }
    const size_t arg_col = p.pos();
    const std::string_view arg = p.Word();
    if (arg.empty()) {
      return p.Error(arg_col, absl::StrCat("unexpected '", std::string(1, p.Peek()),
                                           "' in the arguments of ", std::string(name)));
    }
    args.emplace_back(arg);
    arg_cols.push_back(arg_col);
  }
  p.Advance();  // ')'
  const std::string shown =
      args.empty() ? absl::StrCat("(", Lower(name), ")")
                   : absl::StrCat("(", Lower(name), " ", Lower(absl::StrJoin(args, " ")), ")");
  const std::string schema = Lower(name);
  const auto arity = index.arity.find(schema);
  if (arity == index.arity.end()) {
    return p.Error(name_col, absl::StrCat("unknown action '", schema,
                                          "': the task has no action of that name"));
  }
  if (arity->second != args.size()) {
    return p.Error(name_col, absl::StrCat("action ", shown, " has ", args.size(),
                                          " arguments; '", schema, "' takes ", arity->second));
  }
  if (!index.objects.empty()) {
    for (size_t k = 0; k < args.size(); ++k) {
      if (!index.objects.contains(Lower(args[k]))) {
        return p.Error(arg_cols[k], absl::StrCat("unknown object '", Lower(args[k]), "' in ",
                                                 shown));
      }
    }
  }
  const auto it = index.by_key.find(ActionKey(name, args));
  if (it == index.by_key.end()) {
    return p.Error(open_col,
                   absl::StrCat(shown, " is not a ground action of the task (wrong types, false ",
                                "static conditions, no duration, or unreachable from the ",
                                "initial state)",
                                index.grounded.contains(schema)
                                    ? ""
                                    : absl::StrCat("; '", schema, "' has no ground action at all")));
  }
  out.action = it->second;
  const GroundAction& action = task.actions[out.action];

  // [duration], optional for fixed durations.
  p.SkipSpace();
  if (p.Peek() == '[') {
    p.Advance();
    p.SkipSpace();
    const size_t dur_col = p.pos();
    const std::string_view dur_text = p.NumberText();
    if (dur_text.empty()) return p.Error(dur_col, "expected a duration after '['");
    absl::StatusOr<Time> duration = ParseTime(dur_text, task.resolution);
    if (!duration.ok()) return p.Error(dur_col, std::string(duration.status().message()));
    if (*duration < 0) {
      return p.Error(dur_col, absl::StrCat("duration ", std::string(dur_text), " is negative"));
    }
    out.duration = *duration;
    p.SkipSpace();
    if (p.Peek() != ']') return p.Error(p.pos(), "expected ']' after the duration");
    p.Advance();
  } else if (action.min_duration == action.max_duration) {
    out.duration = action.min_duration;
  } else {
    return p.Error(p.pos(), absl::StrCat("missing [duration] for ", shown,
                                         ", whose duration is not fixed"));
  }
  if (!p.AtEnd()) {
    return p.Error(p.pos(), "unexpected text after the action; one action per line");
  }
  return out;
}

}  // namespace

absl::StatusOr<IpcPlan> ReadPlan(const Task& task, std::string_view text,
                                 std::string_view filename) {
  const std::string_view file = filename.empty() ? std::string_view("plan") : filename;
  const ActionIndex index = BuildIndex(task);
  IpcPlan plan;
  int line_number = 0;
  size_t begin = 0;
  while (begin <= text.size()) {
    size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++line_number;
    LineParser parser(file, line_number, line);
    if (!parser.AtEnd()) {
      absl::StatusOr<TimedAction> action = ParseLine(task, index, parser);
      if (!action.ok()) return action.status();
      plan.actions.push_back(*action);
    }
    begin = end + 1;
  }
  return plan;
}

absl::StatusOr<IpcPlan> ReadPlanFile(const Task& task, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(path, ": cannot open plan file"));
  std::ostringstream contents;
  contents << in.rdbuf();
  return ReadPlan(task, contents.str(), path);
}

}  // namespace sextant::planner
