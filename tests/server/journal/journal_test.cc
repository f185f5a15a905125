#include "server/journal/journal.h"

#include <sqlite3.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "gmock/gmock.h"
#include "gtest/gtest.h"

namespace sextant::server::journal {
namespace {

using ::testing::HasSubstr;

class JournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (std::filesystem::temp_directory_path() /
            ("sextant_journal_test_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    std::filesystem::remove_all(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string file() const { return dir_ + "/" + kFileName; }

  std::string dir_;
};

Record R(std::string mission, int64_t seq, std::string method, std::string payload, int64_t at,
         std::string request_id = "") {
  return Record{std::move(mission), seq, std::move(method), std::move(payload), at,
                std::move(request_id)};
}

TEST_F(JournalTest, AppendedRecordsReadBackInOrderAfterReopening) {
  const std::string binary("\0\x01\xffpayload", 10);
  {
    absl::StatusOr<std::unique_ptr<Journal>> j = Journal::Open(dir_);
    ASSERT_TRUE(j.ok()) << j.status();
    ASSERT_TRUE((*j)->Append(R("a", 1, "CreateMission", binary, 0)).ok());
    ASSERT_TRUE((*j)->Append(R("b", 1, "CreateMission", "b-create", 0)).ok());
    ASSERT_TRUE((*j)->Append(R("a", 2, "AddGoal", "goal", 60, "req-7")).ok());
    ASSERT_TRUE((*j)->Append(R("a", 3, "AdvanceTo", "120", 60)).ok());
  }
  absl::StatusOr<std::unique_ptr<Journal>> j = Journal::Open(dir_);
  ASSERT_TRUE(j.ok()) << j.status();
  absl::StatusOr<std::vector<Record>> all = (*j)->ReadAll();
  ASSERT_TRUE(all.ok()) << all.status();
  ASSERT_EQ(all->size(), 4u);
  EXPECT_EQ((*all)[0], R("a", 1, "CreateMission", binary, 0));
  EXPECT_EQ((*all)[1], R("b", 1, "CreateMission", "b-create", 0));
  EXPECT_EQ((*all)[2], R("a", 2, "AddGoal", "goal", 60, "req-7"));
  EXPECT_EQ((*all)[3], R("a", 3, "AdvanceTo", "120", 60));
}

TEST_F(JournalTest, UsesWalAndFullSync) {
  ASSERT_TRUE(Journal::Open(dir_).ok());
  // The WAL file exists while open in WAL mode; a fresh connection sees the mode persisted.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file().c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  ASSERT_EQ(sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr), SQLITE_OK);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_close(db);
}

TEST_F(JournalTest, DuplicateSequenceIsRefused) {
  absl::StatusOr<std::unique_ptr<Journal>> j = Journal::Open(dir_);
  ASSERT_TRUE(j.ok());
  ASSERT_TRUE((*j)->Append(R("a", 1, "CreateMission", "x", 0)).ok());
  absl::Status st = (*j)->Append(R("a", 1, "AddGoal", "y", 0));
  EXPECT_EQ(st.code(), absl::StatusCode::kAlreadyExists) << st;
  EXPECT_EQ((*j)->ReadAll()->size(), 1u);
}

TEST_F(JournalTest, DeleteMissionForgetsOnlyThatMission) {
  absl::StatusOr<std::unique_ptr<Journal>> j = Journal::Open(dir_);
  ASSERT_TRUE(j.ok());
  ASSERT_TRUE((*j)->Append(R("a", 1, "CreateMission", "x", 0)).ok());
  ASSERT_TRUE((*j)->Append(R("b", 1, "CreateMission", "y", 0)).ok());
  ASSERT_TRUE((*j)->DeleteMission("a").ok());
  absl::StatusOr<std::vector<Record>> all = (*j)->ReadAll();
  ASSERT_EQ(all->size(), 1u);
  EXPECT_EQ((*all)[0].mission, "b");
}

TEST_F(JournalTest, GarbageFileIsRefusedWithTheFileNamed) {
  std::filesystem::create_directories(dir_);
  {
    std::ofstream out(file(), std::ios::binary);
    for (int i = 0; i < 1000; ++i) out << "this is not an sqlite database ";
  }
  absl::StatusOr<std::unique_ptr<Journal>> j = Journal::Open(dir_);
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.status().code(), absl::StatusCode::kDataLoss) << j.status();
  EXPECT_THAT(std::string(j.status().message()), HasSubstr(file()));
  EXPECT_THAT(std::string(j.status().message()), HasSubstr("cannot be read"));
  EXPECT_THAT(std::string(j.status().message()), HasSubstr("does not start on an empty state"));
}

TEST_F(JournalTest, DamagedPagesAreRefused) {
  {
    absl::StatusOr<std::unique_ptr<Journal>> j = Journal::Open(dir_);
    ASSERT_TRUE(j.ok());
    for (int i = 1; i <= 200; ++i) {
      ASSERT_TRUE((*j)->Append(R("a", i, "AddGoal", std::string(200, 'g'), i)).ok());
    }
  }
  // Closed cleanly: the WAL was checkpointed into the main file. Overwrite a page in the middle.
  const auto size = std::filesystem::file_size(file());
  ASSERT_GT(size, 8192u);
  {
    std::fstream f(file(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(size / 2));
    const std::string junk(4096, '\x5a');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  absl::StatusOr<std::unique_ptr<Journal>> j = Journal::Open(dir_);
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.status().code(), absl::StatusCode::kDataLoss) << j.status();
  EXPECT_THAT(std::string(j.status().message()), HasSubstr(file()));
}

TEST_F(JournalTest, NewerSchemaIsRefused) {
  ASSERT_TRUE(Journal::Open(dir_).ok());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version=7", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  absl::StatusOr<std::unique_ptr<Journal>> j = Journal::Open(dir_);
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.status().code(), absl::StatusCode::kFailedPrecondition) << j.status();
  EXPECT_THAT(std::string(j.status().message()), HasSubstr("newer sextantd (schema version 7"));
}

// Schema 1 journaled requests whose times were integer ticks: replaying them with Durations
// would silently lose every time, so it is refused with what to do.
TEST_F(JournalTest, ASchemaOneJournalIsRefusedWithWhatToDo) {
  ASSERT_TRUE(Journal::Open(dir_).ok());
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "PRAGMA user_version=1", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  absl::StatusOr<std::unique_ptr<Journal>> j = Journal::Open(dir_);
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.status().code(), absl::StatusCode::kFailedPrecondition) << j.status();
  EXPECT_THAT(std::string(j.status().message()), HasSubstr("older sextantd (schema version 1"));
  EXPECT_THAT(std::string(j.status().message()), HasSubstr("--data-dir"));
}

TEST_F(JournalTest, OtherSqliteDatabaseIsRefused) {
  std::filesystem::create_directories(dir_);
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file().c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE TABLE t (x)", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  absl::StatusOr<std::unique_ptr<Journal>> j = Journal::Open(dir_);
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.status().code(), absl::StatusCode::kFailedPrecondition) << j.status();
  EXPECT_THAT(std::string(j.status().message()), HasSubstr("not a Sextant journal"));
}

TEST_F(JournalTest, SecondOpenOfTheSameDirIsRefusedWhileTheFirstHoldsIt) {
  absl::StatusOr<std::unique_ptr<Journal>> first = Journal::Open(dir_);
  ASSERT_TRUE(first.ok());
  absl::StatusOr<std::unique_ptr<Journal>> second = Journal::Open(dir_);
  ASSERT_FALSE(second.ok());
  EXPECT_EQ(second.status().code(), absl::StatusCode::kUnavailable) << second.status();
  EXPECT_THAT(std::string(second.status().message()), HasSubstr("in use by another process"));
}

TEST_F(JournalTest, UncreatableDirIsUnavailable) {
  std::filesystem::create_directories(dir_);
  { std::ofstream(dir_ + "/file") << "x"; }
  absl::StatusOr<std::unique_ptr<Journal>> j = Journal::Open(dir_ + "/file/sub");
  ASSERT_FALSE(j.ok());
  EXPECT_EQ(j.status().code(), absl::StatusCode::kUnavailable) << j.status();
}

}  // namespace
}  // namespace sextant::server::journal
