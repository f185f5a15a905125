#ifndef SEXTANT_SERVER_JOURNAL_JOURNAL_H_
#define SEXTANT_SERVER_JOURNAL_JOURNAL_H_

// The durable journal of every input a mission took, in the order it took them: a SQLite
// database (`<data dir>/journal.sqlite`, WAL mode, synchronous=FULL) with one row per input.
// Append returns only once the row is on disk (fsync'd), so an input the server acknowledges
// after appending survives a crash; missions are rebuilt by replaying their rows in order.
//
// The journal knows nothing of gRPC or protobuf: a row holds the method's name and the
// serialized request as opaque bytes. Thread-safe: one connection behind a mutex (every
// mission's thread appends; appends are short).
//
// A file that is not a journal, is damaged, or was written by a newer schema is refused by
// Open with an error naming the file: the server must never start on a silently empty state.

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

struct sqlite3;

namespace sextant::server::journal {

// Version of the tables this code writes (PRAGMA user_version); a journal with a higher one
// comes from a newer sextantd and is refused, as is version 1 (its requests' times were ticks,
// before the API wrote every time as a google.protobuf.Duration).
inline constexpr int kSchemaVersion = 2;
// PRAGMA application_id of a Sextant journal ("SXTJ"): tells it apart from other SQLite files.
inline constexpr int32_t kApplicationId = 0x5358544A;
inline constexpr char kFileName[] = "journal.sqlite";

struct Record {
  std::string mission;
  int64_t seq = 0;       // per mission, consecutive from 1 (1: the mission's creation)
  std::string method;    // "CreateMission", "AddGoal", ..., "AdvanceTo" (a clock step)
  std::string payload;   // the serialized request (AdvanceTo: the target time, decimal)
  int64_t at = 0;        // the mission time just before the input was applied
  std::string request_id;  // the client's idempotency key, or empty

  bool operator==(const Record&) const = default;
};

class Journal {
 public:
  // Opens `dir`/journal.sqlite, creating the directory and an empty journal when missing.
  // FAILED_PRECONDITION for a newer schema or a file that is not a Sextant journal, DATA_LOSS
  // for a damaged one, UNAVAILABLE when it cannot be opened or created at all.
  static absl::StatusOr<std::unique_ptr<Journal>> Open(const std::string& dir);
  ~Journal();
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  // Durable on OK. ALREADY_EXISTS when (mission, seq) is taken (a bug in the caller's
  // numbering); UNAVAILABLE on an I/O failure (disk full...): the input must then be refused.
  absl::Status Append(const Record& record);
  // Every record, in append order.
  absl::StatusOr<std::vector<Record>> ReadAll() const;
  // Forgets a mission (its creation failed before it was acknowledged).
  absl::Status DeleteMission(const std::string& mission);

  const std::string& path() const { return path_; }

 private:
  Journal(sqlite3* db, std::string path) : db_(db), path_(std::move(path)) {}
  absl::Status Error(const char* what) const;  // mu_ held

  mutable std::mutex mu_;
  sqlite3* db_;
  const std::string path_;
};

}  // namespace sextant::server::journal

#endif  // SEXTANT_SERVER_JOURNAL_JOURNAL_H_
