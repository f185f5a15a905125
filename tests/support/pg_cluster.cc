#include "tests/support/pg_cluster.h"

#include <fcntl.h>
#include <grp.h>
#include <libpq-fe.h>
#include <pwd.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "absl/strings/str_cat.h"

namespace sextant::test_support {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The last lines of a log, for an error message.
std::string Tail(const std::string& text, size_t max_chars = 1500) {
  return text.size() <= max_chars ? text : "..." + text.substr(text.size() - max_chars);
}

// Runs `args` (args[0] a path) and waits; as root, as the `postgres` user. Its output goes to
// `log` (appended). The exit status, or -1 when it could not be started.
int RunAsPostgres(const std::vector<std::string>& args, const std::string& cwd,
                  const std::string& log) {
  uid_t uid = 0;
  gid_t gid = 0;
  const bool root = ::geteuid() == 0;
  if (root) {
    const passwd* pw = ::getpwnam("postgres");
    if (pw == nullptr) return -1;
    uid = pw->pw_uid;
    gid = pw->pw_gid;
  }
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    // Only async-signal-safe calls from here to exec.
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd >= 0) {
      ::dup2(fd, 1);
      ::dup2(fd, 2);
    }
    if (root && (::setgroups(0, nullptr) != 0 || ::setgid(gid) != 0 || ::setuid(uid) != 0)) {
      ::_exit(126);
    }
    if (::chdir(cwd.c_str()) != 0) ::_exit(126);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string Bin(const char* name) { return absl::StrCat(kPgBinDir, "/", name); }

}  // namespace

absl::StatusOr<std::unique_ptr<PgCluster>> PgCluster::Start() {
  for (const char* tool : {"initdb", "pg_ctl", "postgres"}) {
    if (::access(Bin(tool).c_str(), X_OK) != 0) {
      return absl::FailedPreconditionError(absl::StrCat(
          "PostgreSQL server binary ", Bin(tool), " not found: run scripts/setup.sh (as root) "
          "to install postgresql-15"));
    }
  }
  if (::geteuid() == 0 && ::getpwnam("postgres") == nullptr) {
    return absl::FailedPreconditionError(
        "running as root and there is no `postgres` user to run initdb as: run "
        "scripts/setup.sh (postgresql-15 creates it)");
  }
  // The socket's path must stay short (108 bytes): /tmp, not a long $TMPDIR.
  char templ[] = "/tmp/sextant_pg_XXXXXX";
  if (::mkdtemp(templ) == nullptr) {
    return absl::UnavailableError(absl::StrCat("mkdtemp: ", std::strerror(errno)));
  }
  std::unique_ptr<PgCluster> cluster(new PgCluster(templ));
  const std::string& dir = cluster->dir_;
  if (::geteuid() == 0) {
    const passwd* pw = ::getpwnam("postgres");
    if (::chown(dir.c_str(), pw->pw_uid, pw->pw_gid) != 0) {
      return absl::UnavailableError(absl::StrCat("chown ", dir, ": ", std::strerror(errno)));
    }
  }
  ::chmod(dir.c_str(), 0700);
  const std::string log = dir + "/initdb.log";
  // --no-sync: the cluster's creation need not survive a crash; the commits under test are
  // fsync'd by the server (fsync = on below).
  const int rc = RunAsPostgres({Bin("initdb"), "-D", dir + "/data", "-A", "trust", "-U",
                                "postgres", "-E", "UTF8", "--locale=C", "--no-sync"},
                               dir, log);
  if (rc != 0) {
    return absl::UnavailableError(
        absl::StrCat("initdb in ", dir, " failed (exit ", rc, "): ", Tail(Slurp(log))));
  }
  {
    std::ofstream conf(dir + "/data/postgresql.conf", std::ios::app);
    conf << "\n# sextant tests: a Unix socket in the cluster's directory only\n"
         << "listen_addresses = ''\n"
         << "unix_socket_directories = '" << dir << "'\n"
         << "port = 5432\n"
         << "fsync = on\n"
         << "synchronous_commit = on\n"
         << "max_connections = 40\n"
         << "shared_buffers = 16MB\n";
    if (!conf) return absl::UnavailableError(absl::StrCat("cannot write ", dir, "/data/postgresql.conf"));
  }
  if (absl::Status st = cluster->Resume(); !st.ok()) return st;
  if (absl::Status st = cluster->CreateDatabase("sextant"); !st.ok()) return st;
  return cluster;
}

PgCluster::~PgCluster() {
  if (running_) (void)Ctl("immediate");
  std::error_code ec;
  std::filesystem::remove_all(dir_, ec);
}

absl::Status PgCluster::Ctl(const std::string& action) {
  const std::string log = dir_ + "/pg_ctl.log";
  std::vector<std::string> args = {Bin("pg_ctl"), "-D", dir_ + "/data", "-w", "-t", "30"};
  if (action == "start") {
    args.insert(args.end(), {"-l", dir_ + "/server.log", "start"});
  } else {
    args.insert(args.end(), {"-m", action, "stop"});
  }
  const int rc = RunAsPostgres(args, dir_, log);
  if (rc != 0) {
    return absl::UnavailableError(absl::StrCat(
        "pg_ctl ", action, " in ", dir_, " failed (exit ", rc, "): ", Tail(Slurp(log)),
        "\nserver log: ", Tail(Slurp(dir_ + "/server.log"))));
  }
  return absl::OkStatus();
}

absl::Status PgCluster::Stop() {
  if (!running_) return absl::OkStatus();
  absl::Status st = Ctl("fast");
  if (st.ok()) running_ = false;
  return st;
}

absl::Status PgCluster::Resume() {
  if (running_) return absl::OkStatus();
  absl::Status st = Ctl("start");
  if (st.ok()) running_ = true;
  return st;
}

std::string PgCluster::conninfo(const std::string& database) const {
  return absl::StrCat("host=", dir_, " port=5432 user=postgres dbname=", database);
}

std::string PgCluster::url(const std::string& database) const {
  std::string host;
  for (char c : dir_) host += c == '/' ? std::string("%2F") : std::string(1, c);
  return absl::StrCat("postgresql://postgres@", host, ":5432/", database);
}

absl::StatusOr<std::string> PgCluster::Query(const std::string& sql,
                                             const std::string& database) const {
  PGconn* conn = PQconnectdb(conninfo(database).c_str());
  if (PQstatus(conn) != CONNECTION_OK) {
    std::string why = PQerrorMessage(conn);
    PQfinish(conn);
    return absl::UnavailableError(absl::StrCat("connecting to ", conninfo(database), ": ", why));
  }
  PQsetNoticeProcessor(conn, [](void*, const char*) {}, nullptr);  // "drop cascades to ..."
  PGresult* r = PQexec(conn, sql.c_str());
  const ExecStatusType status = PQresultStatus(r);
  absl::StatusOr<std::string> out = std::string();
  if (status != PGRES_TUPLES_OK && status != PGRES_COMMAND_OK) {
    out = absl::UnknownError(absl::StrCat(sql, ": ", PQresultErrorMessage(r)));
  } else if (status == PGRES_TUPLES_OK && PQntuples(r) > 0 && PQnfields(r) > 0) {
    out = std::string(PQgetvalue(r, 0, 0));
  }
  PQclear(r);
  PQfinish(conn);
  return out;
}

absl::Status PgCluster::CreateDatabase(const std::string& name) {
  absl::StatusOr<std::string> r = Query(absl::StrCat("CREATE DATABASE ", name), "postgres");
  return r.ok() ? absl::OkStatus() : r.status();
}

}  // namespace sextant::test_support
