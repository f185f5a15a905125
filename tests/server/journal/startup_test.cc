// The real sextantd on a data dir, started and stopped as an operator does: two started at
// the same moment (one runs, the other names it), a backup of a killed server's journal
// (`sextantd --backup`), a WAL tail cut off by a crash (said in the log), and a restart with the
// same `--mission` file (one true log line).

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "absl/strings/str_cat.h"
#include "gmock/gmock.h"
#include "gtest/gtest.h"
#include "tests/server/journal/client.h"
#include "tests/server/journal/daemon.h"
#include "tests/server/journal/mission_script.h"

namespace sextant::server::journal_test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::unique_ptr<v1::Sextant::Stub> Connect(int port) {
  return v1::Sextant::NewStub(grpc::CreateChannel(absl::StrCat("127.0.0.1:", port),
                                                  grpc::InsecureChannelCredentials()));
}

class StartupTest : public ::testing::Test {
 protected:
  void SetUp() override {
    base_ = (std::filesystem::temp_directory_path() /
             absl::StrCat("sextant_startup_test_", ::getpid(), "_",
                          ::testing::UnitTest::GetInstance()->current_test_info()->name()))
                .string();
    std::filesystem::remove_all(base_);
    std::filesystem::create_directories(base_);
  }
  void TearDown() override {
    if (!HasFailure() && std::getenv("SEXTANT_KEEP") == nullptr) std::filesystem::remove_all(base_);
  }

  // A server on `dir` (journaled), with `extra` arguments.
  std::unique_ptr<Daemon> Server(const std::string& dir, const std::string& log,
                                 std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {"--listen", "127.0.0.1:0", "--data-dir", dir,
                                     "--event-history", "100000"};
    args.insert(args.end(), extra.begin(), extra.end());
    return std::make_unique<Daemon>(std::move(args), base_ + "/" + log);
  }

  // Creates the script's mission "m" and takes its first `inputs` inputs; its state after.
  static State Drive(v1::Sextant::Stub& stub, int inputs) {
    EXPECT_TRUE(SendCreate(stub, CreateRequest("m")).ok());
    State s;
    for (int k = 0; k < inputs; ++k) {
      EXPECT_TRUE(ReadState(stub, "m", &s).ok());
      Input in = NextInput(k, inputs, "m", s.mission, s.plan, s.goals);
      if (in.request == nullptr) break;
      EXPECT_TRUE(Send(stub, in, absl::StrCat("in-", k)).ok());
    }
    EXPECT_TRUE(ReadState(stub, "m", &s).ok());
    return s;
  }

  std::string base_;
};

// Two sextantd started at the same moment on a fresh data dir: one runs, the other refuses at
// once with a message naming the data dir, the lock file and the pid of the one that runs.
TEST_F(StartupTest, TwoServersStartedTogetherOneRunsTheOtherNamesIt) {
  for (int round = 0; round < 4; ++round) {
    const std::string dir = absl::StrCat(base_, "/data", round);
    std::unique_ptr<Daemon> a = Server(dir, absl::StrCat("a", round, ".log"));
    std::unique_ptr<Daemon> b = Server(dir, absl::StrCat("b", round, ".log"));
    a->Spawn();
    b->Spawn();
    a->Go();
    b->Go();
    const int port_a = a->AwaitPort();
    const int port_b = b->AwaitPort();
    ASSERT_EQ((port_a != 0) + (port_b != 0), 1)
        << "round " << round << "\nfirst:\n" << a->log() << "\nsecond:\n" << b->log();
    Daemon& winner = port_a != 0 ? *a : *b;
    Daemon& loser = port_a != 0 ? *b : *a;
    EXPECT_EQ(loser.exit_code(), 1);
    const std::string why = loser.log();
    EXPECT_THAT(why, HasSubstr("data dir " + dir + " is in use by another process"));
    EXPECT_THAT(why, HasSubstr(absl::StrCat("pid ", winner.pid())));
    EXPECT_THAT(why, HasSubstr(dir + "/journal.lock"));
    // The winner serves.
    std::unique_ptr<v1::Sextant::Stub> stub = Connect(port_a != 0 ? port_a : port_b);
    EXPECT_TRUE(SendCreate(*stub, CreateRequest("m")).ok());
    stub.reset();  // an open channel holds sextantd's shutdown up to its 5 s deadline
    EXPECT_EQ(winner.Stop(SIGTERM), 0);
  }
}

// After a kill the last inputs live in journal.sqlite-wal: the database file alone is not a
// backup. `sextantd --backup DEST` writes a consistent copy that a server starts on.
TEST_F(StartupTest, BackupOfAKilledServersJournalHasItsMissions) {
  const std::string dir = base_ + "/data";
  std::unique_ptr<Daemon> server = Server(dir, "server.log");
  server->Spawn();
  server->Go();
  const int port = server->AwaitPort();
  ASSERT_NE(port, 0) << server->log();
  std::unique_ptr<v1::Sextant::Stub> stub = Connect(port);
  const State before = Drive(*stub, 12);
  std::vector<std::string> events;
  ASSERT_TRUE(ReadEvents(*stub, "m", 1, before.mission.last_sequence(), &events).ok());
  // A backup while the server runs is refused, naming it.
  {
    Daemon backup({"--data-dir", dir, "--backup", base_ + "/refused"}, base_ + "/refused.log");
    backup.Spawn();
    backup.Go();
    EXPECT_EQ(backup.Wait(), 1);
    EXPECT_THAT(backup.log(), HasSubstr(absl::StrCat("pid ", server->pid())));
  }
  ASSERT_EQ(server->Stop(SIGKILL), -SIGKILL);
  ASSERT_TRUE(std::filesystem::exists(dir + "/journal.sqlite-wal"));
  ASSERT_GT(std::filesystem::file_size(dir + "/journal.sqlite-wal"), 0u);

  // The database file alone: the missions are not in it.
  std::filesystem::create_directories(base_ + "/file-only");
  std::filesystem::copy_file(dir + "/journal.sqlite", base_ + "/file-only/journal.sqlite");
  {
    std::unique_ptr<Daemon> partial = Server(base_ + "/file-only", "file-only.log");
    partial->Spawn();
    partial->Go();
    const int p = partial->AwaitPort();
    ASSERT_NE(p, 0) << partial->log();
    {
      std::unique_ptr<v1::Sextant::Stub> s = Connect(p);
      grpc::ClientContext ctx;
      v1::ListMissionsResponse list;
      ASSERT_TRUE(s->ListMissions(&ctx, v1::ListMissionsRequest(), &list).ok());
      EXPECT_EQ(list.missions_size(), 0);
    }
    EXPECT_EQ(partial->Stop(SIGTERM), 0);
  }

  // The backup.
  Daemon backup({"--data-dir", dir, "--backup", base_ + "/copy"}, base_ + "/backup.log");
  backup.Spawn();
  backup.Go();
  ASSERT_EQ(backup.Wait(), 0) << backup.log();
  EXPECT_THAT(backup.log(), HasSubstr(base_ + "/copy/journal.sqlite"));
  EXPECT_THAT(backup.log(), HasSubstr("1 missions"));
  ASSERT_TRUE(std::filesystem::exists(base_ + "/copy/journal.sqlite"));
  EXPECT_FALSE(std::filesystem::exists(base_ + "/copy/journal.sqlite-wal"));
  // Again onto the same copy: refused, nothing overwritten.
  {
    Daemon again({"--data-dir", dir, "--backup", base_ + "/copy"}, base_ + "/again.log");
    again.Spawn();
    again.Go();
    EXPECT_EQ(again.Wait(), 1);
    EXPECT_THAT(again.log(), HasSubstr("already holds a journal"));
  }

  std::unique_ptr<Daemon> restored = Server(base_ + "/copy", "restored.log");
  restored->Spawn();
  restored->Go();
  const int restored_port = restored->AwaitPort();
  ASSERT_NE(restored_port, 0) << restored->log();
  stub = Connect(restored_port);
  State after;
  ASSERT_TRUE(ReadState(*stub, "m", &after).ok());
  EXPECT_EQ(after.mission.SerializeAsString(), before.mission.SerializeAsString());
  EXPECT_EQ(after.plan.SerializeAsString(), before.plan.SerializeAsString());
  EXPECT_EQ(after.goals.SerializeAsString(), before.goals.SerializeAsString());
  std::vector<std::string> restored_events;
  ASSERT_TRUE(ReadEvents(*stub, "m", 1, before.mission.last_sequence(), &restored_events).ok());
  EXPECT_EQ(restored_events, events);
  stub.reset();
  EXPECT_EQ(restored->Stop(SIGTERM), 0);
}

// A WAL whose tail a crash cut off: SQLite drops the incomplete transaction; sextantd says so
// in its log (a warning naming the file and the bytes dropped), and starts.
TEST_F(StartupTest, ATornWalTailIsSaidInTheLog) {
  const std::string dir = base_ + "/data";
  std::unique_ptr<Daemon> server = Server(dir, "server.log");
  server->Spawn();
  server->Go();
  const int port = server->AwaitPort();
  ASSERT_NE(port, 0) << server->log();
  std::unique_ptr<v1::Sextant::Stub> stub = Connect(port);
  const State before = Drive(*stub, 8);
  ASSERT_EQ(server->Stop(SIGKILL), -SIGKILL);
  const std::string wal = dir + "/journal.sqlite-wal";
  const auto size = std::filesystem::file_size(wal);
  ASSERT_GT(size, 2000u);
  std::filesystem::resize_file(wal, size - 1000);  // the last frame half written

  std::unique_ptr<Daemon> again = Server(dir, "again.log");
  again->Spawn();
  again->Go();
  const int again_port = again->AwaitPort();
  ASSERT_NE(again_port, 0) << again->log();
  const std::string log = again->log();
  EXPECT_THAT(log, HasSubstr("warning sextantd journal " + wal + ": "));
  EXPECT_THAT(log, HasSubstr("damaged or cut off"));
  EXPECT_THAT(log,
              ::testing::ContainsRegex("[0-9]+ bytes \\([0-9]+ frames?\\) after frame [0-9]+"));
  // The mission is back without the input whose row was cut off.
  stub = Connect(again_port);
  State after;
  ASSERT_TRUE(ReadState(*stub, "m", &after).ok());
  EXPECT_LT(after.mission.last_sequence(), before.mission.last_sequence());
  stub.reset();
  EXPECT_EQ(again->Stop(SIGTERM), 0);
}

// `--mission FILE --data-dir DIR` restarted: the journaled mission comes back, the file is not
// preloaded again, and the log says that once (it used to add "preloaded from FILE" as well).
TEST_F(StartupTest, RestartWithTheSameMissionFileLogsOneTrueLine) {
  const std::string dir = base_ + "/data";
  const std::string file = SEXTANT_EXAMPLES_DIR "/auv/mission-12h.textproto";
  for (int start = 0; start < 2; ++start) {
    std::unique_ptr<Daemon> server =
        Server(dir, absl::StrCat("start", start, ".log"), {"--mission", file});
    server->Spawn();
    server->Go();
    ASSERT_NE(server->AwaitPort(), 0) << server->log();
    EXPECT_EQ(server->Stop(SIGTERM), 0);
    const std::string log = server->log();
    if (start == 0) {
      EXPECT_THAT(log, HasSubstr("mission=auv-12h preloaded from " + file));
      EXPECT_THAT(log, Not(HasSubstr("not preloaded again")));
    } else {
      EXPECT_THAT(log, HasSubstr("mission=auv-12h recovered from the journal; " + file +
                                 " not preloaded again"));
      EXPECT_THAT(log, Not(HasSubstr("preloaded from")));
    }
  }
}

}  // namespace
}  // namespace sextant::server::journal_test
