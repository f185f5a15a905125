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
//
// One server per data dir: Open takes an exclusive lock on `<data dir>/journal.lock` (flock,
// released by the kernel when the process dies) before it touches the database, and writes
// its pid there; a second Open fails at once naming the holder. Two servers started at the
// same moment: exactly one wins.
//
// After a crash the last acknowledged rows may live only in `journal.sqlite-wal` (SQLite's
// write-ahead log, folded into the main file at checkpoints): the two files together are the
// journal. SQLite drops a WAL tail it cannot verify (a frame cut off by the crash, a damaged
// frame, a transaction never committed); Open reads the WAL first and reports such a tail in
// warnings() (the file, the bytes and frames dropped). BackupTo writes a consistent copy
// (SQLite's online backup API) as one self-contained file.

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
// The lock file of a data dir: held (flock) by the one process that has the journal open.
inline constexpr char kLockFileName[] = "journal.lock";

struct Record {
  std::string mission;
  int64_t seq = 0;       // per mission, consecutive from 1 (1: the mission's creation)
  std::string method;    // "CreateMission", "AddGoal", ..., "AdvanceTo" (a clock step)
  std::string payload;   // the serialized request (AdvanceTo: the target time, decimal)
  int64_t at = 0;        // the mission time just before the input was applied
  std::string request_id;  // the client's idempotency key, or empty

  bool operator==(const Record&) const = default;
};

// What the WAL of a journal held when it was opened (InspectWal).
struct WalInspection {
  bool exists = false;
  int64_t file_bytes = 0;
  bool header_valid = false;
  int64_t frames_committed = 0;  // frames SQLite replays: up to the last complete transaction
  int64_t bytes_dropped = 0;     // after those: damaged, cut off or never committed
  int64_t frames_dropped = 0;    // frames among those bytes (a cut-off one counted)
  // What SQLite will drop and why, in words (empty when it drops nothing of this WAL).
  std::string dropped;
};
// Reads `wal_path` the way SQLite's WAL recovery does (header, salts, cumulative checksums,
// commit frames) without changing it. Frames left over from before a checkpoint restarted the
// log (an older salt) are not damage: they are skipped silently, as SQLite does.
WalInspection InspectWal(const std::string& wal_path);

struct OpenOptions {
  // Create the directory and an empty journal when missing; false: NOT_FOUND instead.
  bool create = true;
};

struct BackupInfo {
  std::string path;  // the copy: `dest`/journal.sqlite
  int64_t missions = 0;
  int64_t rows = 0;
  int64_t bytes = 0;
};

class Journal {
 public:
  // Opens `dir`/journal.sqlite, creating the directory and an empty journal when missing.
  // FAILED_PRECONDITION for a newer schema or a file that is not a Sextant journal, DATA_LOSS
  // for a damaged one, UNAVAILABLE when it cannot be opened or created at all, or when another
  // process holds the data dir (the message names it: pid, start time, lock file).
  static absl::StatusOr<std::unique_ptr<Journal>> Open(const std::string& dir,
                                                       const OpenOptions& options = {});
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

  // Writes a consistent copy of the journal to `dest_dir`/journal.sqlite (the directory is
  // created; ALREADY_EXISTS when it already holds a journal) with SQLite's online backup API:
  // one self-contained file (rollback-journal mode, no -wal beside it), checked and fsync'd,
  // that `sextantd --data-dir dest_dir` starts on.
  absl::StatusOr<BackupInfo> BackupTo(const std::string& dest_dir) const;

  const std::string& path() const { return path_; }
  // What Open found worth an operator's attention but did not stop for (a WAL tail SQLite
  // dropped), one sentence each naming the file.
  const std::vector<std::string>& warnings() const { return warnings_; }

 private:
  Journal(sqlite3* db, std::string path, int lock_fd)
      : db_(db), path_(std::move(path)), lock_fd_(lock_fd) {}
  absl::Status Error(const char* what) const;  // mu_ held

  mutable std::mutex mu_;
  sqlite3* db_;
  const std::string path_;
  const int lock_fd_;  // the data dir's lock (journal.lock), held until destruction
  std::vector<std::string> warnings_;
};

}  // namespace sextant::server::journal

#endif  // SEXTANT_SERVER_JOURNAL_JOURNAL_H_
