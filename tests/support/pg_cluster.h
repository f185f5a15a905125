#ifndef SEXTANT_TESTS_SUPPORT_PG_CLUSTER_H_
#define SEXTANT_TESTS_SUPPORT_PG_CLUSTER_H_

// A throwaway PostgreSQL cluster for tests and benchmarks: Debian's postgresql-15 binaries,
// `initdb` in a fresh temporary directory, the server listening on a Unix socket in that
// directory only (no TCP), fsync and synchronous_commit on; removed by the destructor.
// initdb refuses to run as root: as root, the binaries run as the `postgres` user (Debian's
// package creates it) and the directory is given to it.
//
// A missing server is an error saying to run scripts/setup.sh: tests that need PostgreSQL
// fail on it, they never skip.

#include <memory>
#include <string>

#include "absl/status/status.h"
#include "absl/status/statusor.h"

namespace sextant::test_support {

inline constexpr char kPgBinDir[] = "/usr/lib/postgresql/15/bin";

class PgCluster {
 public:
  // initdb, start, and create the database `sextant`. FAILED_PRECONDITION when the server
  // binaries are missing; UNAVAILABLE when the cluster does not come up (initdb's or the
  // server's log in the message).
  static absl::StatusOr<std::unique_ptr<PgCluster>> Start();
  ~PgCluster();
  PgCluster(const PgCluster&) = delete;
  PgCluster& operator=(const PgCluster&) = delete;

  // A libpq conninfo for `database` on this cluster (superuser postgres, trust auth).
  std::string conninfo(const std::string& database = "sextant") const;
  // The same as a postgresql:// URL (the socket directory percent-encoded as its host).
  std::string url(const std::string& database = "sextant") const;
  const std::string& dir() const { return dir_; }

  absl::Status CreateDatabase(const std::string& name);
  // Runs `sql` on `database`; the first column of the first row as text ("" when none).
  absl::StatusOr<std::string> Query(const std::string& sql,
                                    const std::string& database = "sextant") const;

  // The database restarted under its clients: Stop (fast shutdown: every session is
  // terminated), then Resume.
  absl::Status Stop();
  absl::Status Resume();

 private:
  explicit PgCluster(std::string dir) : dir_(std::move(dir)) {}
  absl::Status Ctl(const std::string& action);

  const std::string dir_;  // holds data/ (the cluster), the socket, and the logs
  bool running_ = false;
};

}  // namespace sextant::test_support

#endif  // SEXTANT_TESTS_SUPPORT_PG_CLUSTER_H_
