// `sextant` as a process against an in-process sextantd on an ephemeral port: the online
// subcommands' output and exit statuses.

#include <string>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "server/server.h"
#include "tests/clients/cli/run_process.h"

namespace sextant::cli {
namespace {

// Options with only the address set (designated initializers would have to name every field).
server::ServerOptions ListenOn(const std::string& address) {
  server::ServerOptions options;
  options.listen = address;
  return options;
}


using ::testing::HasSubstr;
using testing::ProcessResult;
using testing::RunProcess;

class OnlineCliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto server = server::SextantServer::Start(ListenOn("127.0.0.1:0"));
    ASSERT_TRUE(server.ok()) << server.status();
    server_ = std::move(*server);
    address_ = absl::StrCat("127.0.0.1:", server_->port());
  }
  void TearDown() override { server_->Shutdown(); }

  ProcessResult Run(std::vector<std::string> args) {
    std::vector<std::string> argv = {SEXTANT_CLI_PATH};
    argv.insert(argv.end(), args.begin(), args.end());
    argv.push_back("--server");
    argv.push_back(address_);
    return RunProcess(argv);
  }

  ProcessResult CreateExperiment() {
    return Run({"mission", "create", "--config", SEXTANT_EXAMPLES_DIR "/auv/experiment-200.textproto"});
  }

  std::unique_ptr<server::SextantServer> server_;
  std::string address_;
};

TEST_F(OnlineCliTest, CreateListShowAdvanceWatchExport) {
  ProcessResult r = CreateExperiment();
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, "experiment-200\n");

  r = Run({"mission", "list"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("experiment-200"));
  EXPECT_THAT(r.out, HasSubstr("EXECUTING"));

  r = Run({"plan", "show", "experiment-200"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("(go auv1 ship waypoint1)"));
  EXPECT_THAT(r.out, HasSubstr("proactive"));
  EXPECT_THAT(r.out, HasSubstr("P proactive, D deferred"));  // the timeline's legend

  r = Run({"clock", "advance", "experiment-200", "20s"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("now t=20"));

  r = Run({"watch", "experiment-200", "--from", "1", "--until", "10s"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("DISPATCH start (go auv1 ship waypoint1)"));
  EXPECT_THAT(r.out, HasSubstr("PLAN     version"));

  r = Run({"watch", "experiment-200", "--from", "1", "--until", "1s", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"sequence\":\"1\""));

  r = Run({"plan", "export", "experiment-200"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr(": (go auv1 ship waypoint1) ["));

  r = Run({"plan", "dot", "experiment-200"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("digraph plan"));
  EXPECT_THAT(r.out, HasSubstr("palegreen"));

  r = Run({"goal", "list", "experiment-200"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("(sampled waypoint10) ADMITTED (proactive)"));

  r = Run({"goal", "add", "experiment-200", "(sampled waypoint8)", "--policy", "earliest", "--dry-run"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("would admit"));
  r = Run({"goal", "list", "experiment-200"});
  EXPECT_THAT(r.out, ::testing::Not(HasSubstr("waypoint8")));

  r = Run({"mission", "end", "experiment-200"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("ENDED"));
}

TEST_F(OnlineCliTest, ErrorsHaveMeaningfulExitStatuses) {
  ASSERT_EQ(CreateExperiment().exit_code, 0);
  ProcessResult r = Run({"mission", "show", "nope"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("no mission 'nope'"));

  r = Run({"goal", "add", "experiment-200", "(sampled atlantis)"});
  EXPECT_EQ(r.exit_code, 3);
  EXPECT_THAT(r.err, HasSubstr("atlantis"));

  r = Run({"clock", "advance", "experiment-200", "3x"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("DURATION"));

  r = Run({"watch", "experiment-200", "--until", "11:30"});  // no start clock time
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.err, HasSubstr("no start clock time"));

  r = CreateExperiment();  // the id is taken
  EXPECT_EQ(r.exit_code, 4);

  r = RunProcess({SEXTANT_CLI_PATH, "mission", "list", "--server", "127.0.0.1:1", "--timeout", "2"});
  EXPECT_EQ(r.exit_code, 5);
}

}  // namespace
}  // namespace sextant::cli
