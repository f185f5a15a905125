#include "planner/pddl/load.h"

#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "planner/pddl/domain_parser.h"
#include "planner/pddl/ground.h"
#include "planner/pddl/problem_parser.h"

namespace sextant::planner::pddl {
namespace {

double SecondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

absl::StatusOr<Task> LoadTask(std::string_view domain_text, std::string_view domain_file,
                              std::string_view problem_text, std::string_view problem_file,
                              const LoadOptions& options, GroundStats* stats) {
  GroundStats local;
  GroundStats& s = stats != nullptr ? *stats : local;
  s = GroundStats();
  const auto t0 = std::chrono::steady_clock::now();
  absl::StatusOr<Domain> domain = ParseDomain(domain_text, domain_file);
  if (!domain.ok()) return domain.status();
  absl::StatusOr<Problem> problem = ParseProblem(*domain, problem_text, problem_file);
  if (!problem.ok()) return problem.status();
  s.parse_seconds = SecondsSince(t0);
  const auto t1 = std::chrono::steady_clock::now();
  absl::StatusOr<Task> task = Ground(*domain, *problem, options, &s);
  s.ground_seconds = SecondsSince(t1);
  return task;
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
