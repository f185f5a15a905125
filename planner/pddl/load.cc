#include "planner/pddl/load.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "planner/pddl/domain_parser.h"
#include "planner/pddl/names.h"
#include "planner/pddl/ground.h"
#include "planner/pddl/problem_parser.h"

namespace sextant::planner::pddl {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// t in ticks, exact when it is a whole number of ticks, else rounded the way that makes the
// constraint stricter (`up`: towards later).
Time ToTicks(const Rational& t, Time resolution, bool up) {
  std::optional<Rational> ticks = Mul(t, Rational(resolution));
  if (!ticks) return up ? stn::kInfinity : 0;
  return up ? Ceil(*ticks) : Floor(*ticks);
}

absl::StatusOr<Pddl3Literal> Resolve(const Domain& domain, const Problem& problem, const Task& task,
                                     const NameIndex& names, const Literal& l) {
  Pddl3Literal out;
  out.positive = l.positive;
  std::vector<std::string> args;
  for (const Term& t : l.atom.args) args.push_back(problem.objects[t.id].name);
  bool value = false;
  if (l.atom.predicate == kEquality) {
    value = args.size() == 2 && args[0] == args[1];
  } else {
    const std::string& pred = domain.predicates[l.atom.predicate].name;
    const bool is_static = static_cast<size_t>(l.atom.predicate) < task.predicates.size() &&
                           task.predicates[l.atom.predicate].is_static;
    std::optional<FactId> f = is_static ? std::nullopt : names.FindFact(pred, args);
    if (f) {
      out.fact = *f;
      return out;
    }
    // Static, or never reachable (then false throughout).
    if (is_static) {
      for (const Atom& a : problem.init) {
        if (a.predicate != l.atom.predicate || a.args.size() != l.atom.args.size()) continue;
        bool same = true;
        for (size_t i = 0; i < a.args.size(); ++i) same = same && a.args[i].id == l.atom.args[i].id;
        if (same) value = true;
      }
    }
  }
  out.value = value == l.positive;
  return out;
}

absl::Status ResolvePddl3(const Domain& domain, const Problem& problem, const Task& task, Pddl3Spec* spec) {
  NameIndex names(task);
  spec->constraints.clear();
  for (const Pddl3ConstraintAst& c : problem.pddl3) {
    Pddl3Constraint r;
    r.kind = c.kind;
    r.preference = c.preference;
    r.text = c.text;
    r.where = FormatLocation(problem.file, c.loc);
    for (const Literal& l : c.a) {
      absl::StatusOr<Pddl3Literal> x = Resolve(domain, problem, task, names, l);
      if (!x.ok()) return x.status();
      r.a.push_back(*x);
    }
    for (const Literal& l : c.b) {
      absl::StatusOr<Pddl3Literal> x = Resolve(domain, problem, task, names, l);
      if (!x.ok()) return x.status();
      r.b.push_back(*x);
    }
    // Rounded to ticks the stricter way: a deadline earlier, a window wider.
    r.t1 = ToTicks(c.t1, task.resolution, /*up=*/false);
    r.t2 = c.kind == Pddl3Kind::kHoldDuring ? ToTicks(c.t2, task.resolution, /*up=*/true) : 0;
    if (!r.hard()) {
      r.weight = 1;
      for (const auto& [name, w] : problem.preference_weights) {
        if (name == r.preference) r.weight = static_cast<double>(w.num()) / static_cast<double>(w.den());
      }
    }
    spec->constraints.push_back(std::move(r));
  }
  return absl::OkStatus();
}

absl::StatusOr<Task> LoadImpl(std::string_view domain_text, std::string_view domain_file,
                              std::string_view problem_text, std::string_view problem_file,
                              Pddl3Spec* pddl3, const LoadOptions& options, GroundStats* stats) {
  GroundStats local;
  GroundStats& s = stats != nullptr ? *stats : local;
  s = GroundStats();
  const auto t0 = std::chrono::steady_clock::now();
  absl::StatusOr<Domain> domain = ParseDomain(domain_text, domain_file);
  if (!domain.ok()) return domain.status();
  absl::StatusOr<Problem> problem = ParseProblem(*domain, problem_text, problem_file);
  if (!problem.ok()) return problem.status();
  if (pddl3 == nullptr && !problem->pddl3.empty()) {
    return UnsupportedAt(problem_file, problem->pddl3.front().loc,
                         "PDDL3 preferences and constraints here (`sextant solve` and `sextant validate` "
                         "compile them, planner/pddl3; missions do not)");
  }
  s.parse_seconds = SecondsSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  absl::StatusOr<Task> task = Ground(*domain, *problem, options, &s);
  s.ground_seconds = SecondsSince(t1);
  if (task.ok() && pddl3 != nullptr) {
    absl::Status st = ResolvePddl3(*domain, *problem, *task, pddl3);
    if (!st.ok()) return st;
  }
  return task;
}

}  // namespace

absl::StatusOr<Task> LoadTask(std::string_view domain_text, std::string_view domain_file,
                              std::string_view problem_text, std::string_view problem_file,
                              const LoadOptions& options, GroundStats* stats) {
  return LoadImpl(domain_text, domain_file, problem_text, problem_file, nullptr, options, stats);
}

absl::StatusOr<Task> LoadTaskWithPddl3(std::string_view domain_text, std::string_view domain_file,
                                       std::string_view problem_text, std::string_view problem_file,
                                       Pddl3Spec* pddl3, const LoadOptions& options, GroundStats* stats) {
  return LoadImpl(domain_text, domain_file, problem_text, problem_file, pddl3, options, stats);
}

absl::StatusOr<Task> LoadTaskFromFilesWithPddl3(const std::string& domain_path, const std::string& problem_path,
                                                Pddl3Spec* pddl3, const LoadOptions& options, GroundStats* stats) {
  absl::StatusOr<std::string> domain = ReadTextFile(domain_path);
  if (!domain.ok()) return domain.status();
  absl::StatusOr<std::string> problem = ReadTextFile(problem_path);
  if (!problem.ok()) return problem.status();
  return LoadTaskWithPddl3(*domain, domain_path, *problem, problem_path, pddl3, options, stats);
}

absl::StatusOr<std::string> ReadTextFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat("cannot open ", path, ": ", std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) return absl::UnavailableError(absl::StrCat("cannot read ", path));
  return text.str();
}

absl::StatusOr<Task> LoadTaskFromFiles(const std::string& domain_path, const std::string& problem_path,
                                       const LoadOptions& options, GroundStats* stats) {
  absl::StatusOr<std::string> domain = ReadTextFile(domain_path);
  if (!domain.ok()) return domain.status();
  absl::StatusOr<std::string> problem = ReadTextFile(problem_path);
  if (!problem.ok()) return problem.status();
  return LoadTask(*domain, domain_path, *problem, problem_path, options, stats);
}

}  // namespace sextant::planner::pddl
