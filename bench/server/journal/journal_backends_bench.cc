// The acknowledged (durable) append on each journal backend, in the same run: SQLite in a data
// dir under $TMPDIR (WAL, synchronous=FULL: an fsync per append) and PostgreSQL on a throwaway
// cluster on a Unix socket (tests/support/pg_cluster.h: fsync on, synchronous_commit on), the
// append being the fenced single-statement insert a leader makes. p50/p99 in microseconds.
//
//   build/bench/journal_backends_bench --benchmark_counters_tabular=true
//
// While PostgreSQL appends, a thread renews the lease every quarter of it, as sextantd's
// lease keeper does (renewals share the connection's mutex with the appends).

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <unistd.h>

#include "absl/strings/str_cat.h"
#include "benchmark/benchmark.h"
#include "server/journal/postgres_journal.h"
#include "server/journal/sqlite_journal.h"
#include "tests/support/pg_cluster.h"

namespace sextant::server::journal {
namespace {

void Percentiles(benchmark::State& state, std::vector<double>& micros) {
  std::sort(micros.begin(), micros.end());
  if (micros.empty()) return;
  state.counters["p50_us"] = micros[micros.size() / 2];
  state.counters["p99_us"] = micros[std::min(micros.size() - 1, micros.size() * 99 / 100)];
  state.counters["max_us"] = micros.back();
}

void Appends(benchmark::State& state, Journal& journal) {
  const std::string payload(static_cast<size_t>(state.range(0)), 'x');
  std::vector<double> micros;
  int64_t seq = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    absl::Status st = journal.Append({"m", ++seq, "AddGoal", payload, seq, ""});
    micros.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    if (!st.ok()) {
      state.SkipWithError(std::string(st.message()).c_str());
      break;
    }
  }
  Percentiles(state, micros);
}

void BM_SqliteAppend(benchmark::State& state) {
  const std::string dir = (std::filesystem::temp_directory_path() /
                           absl::StrCat("sextant_backends_bench_", ::getpid()))
                              .string();
  std::filesystem::remove_all(dir);
  absl::StatusOr<std::unique_ptr<SqliteJournal>> journal = SqliteJournal::Open(dir);
  if (!journal.ok()) {
    state.SkipWithError(std::string(journal.status().message()).c_str());
    return;
  }
  Appends(state, **journal);
  journal->reset();
  std::filesystem::remove_all(dir);
}
BENCHMARK(BM_SqliteAppend)->Arg(64)->Arg(4096)->Iterations(1000)->UseRealTime();

// One cluster for every PostgreSQL run, started by the first and stopped by main (a static
// left to the exit would leave the server running).
struct SharedCluster {
  bool tried = false;
  std::unique_ptr<test_support::PgCluster> cluster;
  std::string error;
};
SharedCluster& Shared() {
  static SharedCluster shared;
  return shared;
}

test_support::PgCluster* Cluster(std::string* error) {
  SharedCluster& shared = Shared();
  if (!shared.tried) {
    shared.tried = true;
    absl::StatusOr<std::unique_ptr<test_support::PgCluster>> started =
        test_support::PgCluster::Start();
    if (started.ok()) {
      shared.cluster = std::move(*started);
    } else {
      shared.error = std::string(started.status().message());
    }
  }
  *error = shared.error;
  return shared.cluster.get();
}

void BM_PostgresAppend(benchmark::State& state) {
  std::string error;
  test_support::PgCluster* cluster = Cluster(&error);
  if (cluster == nullptr) {
    state.SkipWithError(error.c_str());
    return;
  }
  absl::StatusOr<std::string> reset =
      cluster->Query("DROP SCHEMA public CASCADE; CREATE SCHEMA public");
  absl::StatusOr<std::unique_ptr<PostgresJournal>> journal = PostgresJournal::Open(
      {.conninfo = cluster->conninfo(), .advertise = "bench:1",
       .lease = std::chrono::milliseconds(2000)});
  if (!reset.ok() || !journal.ok()) {
    state.SkipWithError(
        std::string(reset.ok() ? journal.status().message() : reset.status().message()).c_str());
    return;
  }
  absl::StatusOr<PostgresJournal::Leadership> lead = (*journal)->TryAcquire();
  if (!lead.ok() || !lead->leader) {
    state.SkipWithError("the lease was not taken");
    return;
  }
  std::mutex mu;
  std::condition_variable cv;
  bool stop = false;
  std::thread keeper([&] {
    std::unique_lock<std::mutex> l(mu);
    while (!cv.wait_for(l, std::chrono::milliseconds(500), [&] { return stop; })) {
      l.unlock();
      (void)(*journal)->Renew();
      l.lock();
    }
  });
  Appends(state, **journal);
  {
    std::lock_guard<std::mutex> l(mu);
    stop = true;
  }
  cv.notify_all();
  keeper.join();
  (void)(*journal)->Release();
}
BENCHMARK(BM_PostgresAppend)->Arg(64)->Arg(4096)->Iterations(1000)->UseRealTime();

}  // namespace
}  // namespace sextant::server::journal

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  sextant::server::journal::Shared().cluster.reset();  // stops the server, removes its files
  return 0;
}
