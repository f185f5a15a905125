#include "server/mission_file.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "absl/strings/str_cat.h"
#include "google/protobuf/io/tokenizer.h"
#include "google/protobuf/text_format.h"
#include "sextant/v1/sextant.pb.h"

namespace sextant::server {
namespace {

absl::StatusOr<std::string> ReadFile(const std::string& path, const std::string& what,
                                     int64_t max_bytes) {
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) {
    return absl::NotFoundError(absl::StrCat(what, ": cannot open ", path));
  }
  if (!std::filesystem::is_regular_file(status)) {
    return absl::InvalidArgumentError(absl::StrCat(what, ": ", path, " is not a regular file"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::NotFoundError(absl::StrCat(what, ": cannot open ", path));
  // Read in chunks, at most one byte more than allowed: a file growing while it is read is
  // still bounded.
  std::string text;
  char chunk[1 << 16];
  while (in && static_cast<int64_t>(text.size()) <= max_bytes) {
    in.read(chunk, sizeof(chunk));
    text.append(chunk, static_cast<size_t>(in.gcount()));
  }
  if (static_cast<int64_t>(text.size()) > max_bytes) {
    return absl::ResourceExhaustedError(
        absl::StrCat(what, ": ", path, " is larger than ", max_bytes, " bytes"));
  }
  return text;
}

// Collects the parser's first error with its place.
class Collector : public google::protobuf::io::ErrorCollector {
 public:
  explicit Collector(std::string file) : file_(std::move(file)) {}
  void AddError(int line, google::protobuf::io::ColumnNumber column,
                const std::string& message) override {
    if (first_.empty()) first_ = absl::StrCat(file_, ":", line + 1, ":", column + 1, ": ", message);
  }
  const std::string& first() const { return first_; }

 private:
  std::string file_;
  std::string first_;
};

}  // namespace

absl::Status ParseMissionConfig(std::string_view text, const std::string& path,
                                v1::MissionConfig* config) {
  Collector errors(path);
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(std::string(text), config)) {
    return absl::InvalidArgumentError(errors.first().empty() ? absl::StrCat(path, ": malformed")
                                                             : errors.first());
  }
  return absl::OkStatus();
}

absl::Status LoadMissionFile(const std::string& path, v1::CreateMissionRequest* request,
                             int64_t max_file_bytes) {
  absl::StatusOr<std::string> text = ReadFile(path, "mission file", max_file_bytes);
  if (!text.ok()) return text.status();
  v1::MissionConfig config;
  if (absl::Status st = ParseMissionConfig(*text, path, &config); !st.ok()) return st;
  if (config.domain_file().empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": domain_file: missing"));
  }
  if (config.problem_file().empty()) {
    return absl::InvalidArgumentError(absl::StrCat(path, ": problem_file: missing"));
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  const std::string domain = (dir / config.domain_file()).lexically_normal().string();
  const std::string problem = (dir / config.problem_file()).lexically_normal().string();
  absl::StatusOr<std::string> domain_text =
      ReadFile(domain, absl::StrCat(path, ": domain_file"), max_file_bytes);
  if (!domain_text.ok()) return domain_text.status();
  absl::StatusOr<std::string> problem_text =
      ReadFile(problem, absl::StrCat(path, ": problem_file"), max_file_bytes);
  if (!problem_text.ok()) return problem_text.status();
  request->Clear();
  request->set_domain_pddl(*domain_text);
  request->set_problem_pddl(*problem_text);
  request->set_domain_name(domain);
  request->set_problem_name(problem);
  *request->mutable_config() = config;
  return absl::OkStatus();
}

}  // namespace sextant::server
