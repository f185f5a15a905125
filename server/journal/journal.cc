#include "server/journal/journal.h"

#include <sqlite3.h>

#include <filesystem>
#include <system_error>
#include <utility>

#include "absl/strings/str_cat.h"

namespace sextant::server::journal {
namespace {

constexpr char kSchema[] = R"sql(
CREATE TABLE inputs (
  id INTEGER PRIMARY KEY,
  mission TEXT NOT NULL,
  seq INTEGER NOT NULL,
  method TEXT NOT NULL,
  payload BLOB NOT NULL,
  at INTEGER NOT NULL,
  request_id TEXT NOT NULL,
  UNIQUE (mission, seq)
);
)sql";

// What every refusal to open says after naming the problem: the server must not start empty.
constexpr char kNotStarting[] =
    "; sextantd does not start on an empty state in its place: restore the file, or move it "
    "away to start without the missions it holds";

class Statement {
 public:
  Statement(sqlite3* db, const char* sql) { rc_ = sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr); }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  bool ok() const { return rc_ == SQLITE_OK; }
  int rc() const { return rc_; }
  sqlite3_stmt* get() const { return stmt_; }

 private:
  sqlite3_stmt* stmt_ = nullptr;
  int rc_;
};

// The first column of the first row of `sql` as an integer (PRAGMA reads).
absl::StatusOr<int64_t> QueryInt(sqlite3* db, const char* sql) {
  Statement st(db, sql);
  if (!st.ok()) return absl::UnknownError(sqlite3_errmsg(db));
  const int rc = sqlite3_step(st.get());
  if (rc != SQLITE_ROW) return absl::UnknownError(sqlite3_errmsg(db));
  return sqlite3_column_int64(st.get(), 0);
}

absl::StatusOr<std::string> QueryText(sqlite3* db, const char* sql) {
  Statement st(db, sql);
  if (!st.ok()) return absl::UnknownError(sqlite3_errmsg(db));
  if (sqlite3_step(st.get()) != SQLITE_ROW) return absl::UnknownError(sqlite3_errmsg(db));
  const unsigned char* text = sqlite3_column_text(st.get(), 0);
  return std::string(text == nullptr ? "" : reinterpret_cast<const char*>(text));
}

bool Unreadable(int code) {
  const int primary = code & 0xff;
  return primary == SQLITE_NOTADB || primary == SQLITE_CORRUPT;
}

}  // namespace

absl::StatusOr<std::unique_ptr<Journal>> Journal::Open(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    return absl::UnavailableError(
        absl::StrCat("data dir ", dir, ": cannot be created (", ec.message(), ")"));
  }
  const std::string path = (std::filesystem::path(dir) / kFileName).string();
  sqlite3* db = nullptr;
  const int open_rc = sqlite3_open_v2(path.c_str(), &db,
                                      SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr);
  if (open_rc != SQLITE_OK) {
    std::string why = db != nullptr ? sqlite3_errmsg(db) : sqlite3_errstr(open_rc);
    sqlite3_close(db);
    return absl::UnavailableError(absl::StrCat("journal ", path, ": cannot be opened (", why, ")"));
  }
  std::unique_ptr<Journal> journal(new Journal(db, path));
  auto fail = [&](absl::StatusCode code, const std::string& what) {
    return absl::Status(code, absl::StrCat("journal ", path, ": ", what, kNotStarting));
  };
  auto sqlite_fail = [&](const char* doing) {
    const int code = sqlite3_extended_errcode(db);
    if (Unreadable(code)) {
      return fail(absl::StatusCode::kDataLoss,
                  absl::StrCat("cannot be read (", sqlite3_errmsg(db), ")"));
    }
    if ((code & 0xff) == SQLITE_BUSY || (code & 0xff) == SQLITE_LOCKED) {
      return absl::UnavailableError(absl::StrCat(
          "journal ", path, ": in use by another process (is another sextantd running on this "
          "data dir?)"));
    }
    return absl::UnavailableError(
        absl::StrCat("journal ", path, ": ", doing, " failed (", sqlite3_errmsg(db), ")"));
  };
  // One server per journal: the lock is taken at the first write below and held until close
  // (the kernel releases it when the process dies, so a crashed server does not block).
  if (sqlite3_exec(db, "PRAGMA locking_mode=EXCLUSIVE", nullptr, nullptr, nullptr) != SQLITE_OK) {
    return sqlite_fail("setting the locking mode");
  }
  absl::StatusOr<int64_t> app_id = QueryInt(db, "PRAGMA application_id");
  if (!app_id.ok()) return sqlite_fail("reading its header");
  absl::StatusOr<int64_t> version = QueryInt(db, "PRAGMA user_version");
  if (!version.ok()) return sqlite_fail("reading its header");
  absl::StatusOr<int64_t> tables = QueryInt(db, "SELECT count(*) FROM sqlite_master");
  if (!tables.ok()) return sqlite_fail("reading its tables");
  const bool fresh = *app_id == 0 && *version == 0 && *tables == 0;
  if (!fresh) {
    if (*app_id != kApplicationId) {
      return fail(absl::StatusCode::kFailedPrecondition,
                  "is an SQLite database but not a Sextant journal (application_id " +
                      std::to_string(*app_id) + ")");
    }
    if (*version > kSchemaVersion) {
      return fail(absl::StatusCode::kFailedPrecondition,
                  absl::StrCat("was written by a newer sextantd (schema version ", *version,
                               "; this one reads versions up to ", kSchemaVersion, ")"));
    }
    if (*version < 1) {
      return fail(absl::StatusCode::kDataLoss,
                  absl::StrCat("has no valid schema version (", *version, ")"));
    }
    if (*version < kSchemaVersion) {
      // Version 1 journaled requests whose times were integer ticks; the API's times are now
      // google.protobuf.Durations, and those payloads cannot be replayed as they were.
      return fail(absl::StatusCode::kFailedPrecondition,
                  absl::StrCat("was written by an older sextantd (schema version ", *version,
                               ", API times in ticks); this one reads version ", kSchemaVersion,
                               ": finish its missions with that sextantd, or start on a new "
                               "--data-dir"));
    }
  }
  // WAL: an append is one small sequential write; synchronous=FULL: fsync'd at every commit.
  absl::StatusOr<std::string> mode = QueryText(db, "PRAGMA journal_mode=WAL");
  if (!mode.ok()) return sqlite_fail("switching to WAL mode");
  if (*mode != "wal") {
    return absl::UnavailableError(
        absl::StrCat("journal ", path, ": WAL mode refused (journal_mode is ", *mode, ")"));
  }
  if (sqlite3_exec(db, "PRAGMA synchronous=FULL", nullptr, nullptr, nullptr) != SQLITE_OK) {
    return sqlite_fail("setting synchronous=FULL");
  }
  if (fresh) {
    const std::string create = absl::StrCat("BEGIN IMMEDIATE;", kSchema,
                                            "PRAGMA user_version=", kSchemaVersion, ";",
                                            "PRAGMA application_id=", kApplicationId, ";COMMIT;");
    if (sqlite3_exec(db, create.c_str(), nullptr, nullptr, nullptr) != SQLITE_OK) {
      absl::Status st = sqlite_fail("creating its tables");
      sqlite3_exec(db, "ROLLBACK", nullptr, nullptr, nullptr);
      return st;
    }
  } else {
    // Takes the exclusive lock now (not at the first input) and checks every page.
    if (sqlite3_exec(db, "BEGIN IMMEDIATE; COMMIT;", nullptr, nullptr, nullptr) != SQLITE_OK) {
      return sqlite_fail("locking it");
    }
    absl::StatusOr<std::string> check = QueryText(db, "PRAGMA quick_check");
    if (!check.ok()) return sqlite_fail("checking it");
    if (*check != "ok") {
      return fail(absl::StatusCode::kDataLoss, absl::StrCat("is damaged (", *check, ")"));
    }
    absl::StatusOr<int64_t> has_inputs = QueryInt(
        db, "SELECT count(*) FROM sqlite_master WHERE type='table' AND name='inputs'");
    if (!has_inputs.ok()) return sqlite_fail("reading its tables");
    if (*has_inputs != 1) return fail(absl::StatusCode::kDataLoss, "has no inputs table");
  }
  return journal;
}

Journal::~Journal() { sqlite3_close(db_); }

absl::Status Journal::Error(const char* what) const {
  const int code = sqlite3_extended_errcode(db_);
  const std::string message =
      absl::StrCat("journal ", path_, ": ", what, " failed (", sqlite3_errmsg(db_), ")");
  if ((code & 0xff) == SQLITE_CONSTRAINT) return absl::AlreadyExistsError(message);
  if (Unreadable(code)) return absl::DataLossError(message);
  return absl::UnavailableError(message);
}

absl::Status Journal::Append(const Record& r) {
  std::lock_guard<std::mutex> l(mu_);
  Statement st(db_,
               "INSERT INTO inputs (mission, seq, method, payload, at, request_id) "
               "VALUES (?, ?, ?, ?, ?, ?)");
  if (!st.ok()) return Error("appending");
  sqlite3_bind_text(st.get(), 1, r.mission.data(), static_cast<int>(r.mission.size()),
                    SQLITE_STATIC);
  sqlite3_bind_int64(st.get(), 2, r.seq);
  sqlite3_bind_text(st.get(), 3, r.method.data(), static_cast<int>(r.method.size()),
                    SQLITE_STATIC);
  sqlite3_bind_blob(st.get(), 4, r.payload.data(), static_cast<int>(r.payload.size()),
                    SQLITE_STATIC);
  sqlite3_bind_int64(st.get(), 5, r.at);
  sqlite3_bind_text(st.get(), 6, r.request_id.data(), static_cast<int>(r.request_id.size()),
                    SQLITE_STATIC);
  if (sqlite3_step(st.get()) != SQLITE_DONE) return Error("appending");
  return absl::OkStatus();
}

absl::StatusOr<std::vector<Record>> Journal::ReadAll() const {
  std::lock_guard<std::mutex> l(mu_);
  Statement st(db_,
               "SELECT mission, seq, method, payload, at, request_id FROM inputs ORDER BY id");
  if (!st.ok()) return Error("reading");
  std::vector<Record> out;
  auto text = [&](int col) {
    const void* p = sqlite3_column_blob(st.get(), col);
    const int n = sqlite3_column_bytes(st.get(), col);
    return p == nullptr ? std::string() : std::string(static_cast<const char*>(p), n);
  };
  int rc;
  while ((rc = sqlite3_step(st.get())) == SQLITE_ROW) {
    Record r;
    r.mission = text(0);
    r.seq = sqlite3_column_int64(st.get(), 1);
    r.method = text(2);
    r.payload = text(3);
    r.at = sqlite3_column_int64(st.get(), 4);
    r.request_id = text(5);
    out.push_back(std::move(r));
  }
  if (rc != SQLITE_DONE) return Error("reading");
  return out;
}

absl::Status Journal::DeleteMission(const std::string& mission) {
  std::lock_guard<std::mutex> l(mu_);
  Statement st(db_, "DELETE FROM inputs WHERE mission = ?");
  if (!st.ok()) return Error("deleting a mission");
  sqlite3_bind_text(st.get(), 1, mission.data(), static_cast<int>(mission.size()), SQLITE_STATIC);
  if (sqlite3_step(st.get()) != SQLITE_DONE) return Error("deleting a mission");
  return absl::OkStatus();
}

}  // namespace sextant::server::journal
