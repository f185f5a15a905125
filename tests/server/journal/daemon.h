#ifndef SEXTANT_TESTS_SERVER_JOURNAL_DAEMON_H_
#define SEXTANT_TESTS_SERVER_JOURNAL_DAEMON_H_

// The real sextantd (SEXTANTD_PATH), or another program, as a child process of a test, its
// output in a log file:
// started (several at the same moment with Spawn + Go), awaited until it listens, signalled.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "gtest/gtest.h"

namespace sextant::server::journal_test {

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// One sextantd process; its stdout and stderr go to `log`.
class Daemon {
 public:
  Daemon(std::vector<std::string> args, std::string log)
      : Daemon(SEXTANTD_PATH, std::move(args), std::move(log)) {}
  // Another program (a client) run the same way.
  Daemon(std::string binary, std::vector<std::string> args, std::string log)
      : binary_(std::move(binary)), args_(std::move(args)), log_(std::move(log)) {}
  ~Daemon() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  Daemon(const Daemon&) = delete;
  Daemon& operator=(const Daemon&) = delete;

  // Forks the process; it runs sextantd once `Go` is called (several then start together).
  void Spawn() {
    // Everything the child needs is allocated before the fork: the test process has other
    // threads (gRPC's), and a child that calls malloc may wait forever on a lock one of them
    // held at the fork (seen under ASan). Between fork and exec only async-signal-safe calls.
    std::vector<char*> argv;
    argv.push_back(binary_.data());
    for (std::string& a : args_) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    ASSERT_EQ(::pipe(fds), 0);
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      ::close(fds[1]);
      char go;
      if (::read(fds[0], &go, 1) != 1) ::_exit(126);
      const int out = ::open(log_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (out >= 0) {
        ::dup2(out, 1);
        ::dup2(out, 2);
      }
      ::execv(binary_.c_str(), argv.data());
      ::_exit(127);
    }
    ::close(fds[0]);
    go_ = fds[1];
    pid_ = pid;
  }
  void Go() {
    if (go_ < 0) return;
    if (::write(go_, "g", 1) != 1) ADD_FAILURE() << "cannot start sextantd";
    ::close(go_);
    go_ = -1;
  }
  // The port it listens on, or 0 when it exited first (exit_code() says how).
  int AwaitPort() {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < give_up) {
      const std::string text = Slurp(log_);
      const auto at = text.find("sextantd listening on port ");
      if (at != std::string::npos && text.find('\n', at) != std::string::npos) {
        return std::atoi(text.c_str() + at + 27);
      }
      int status = 0;
      if (pid_ > 0 && ::waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = 0;
        exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
        return 0;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ADD_FAILURE() << "sextantd neither listened nor exited in 60 s: " << log();
    return 0;
  }
  // Sends `sig` and waits for the process to end; its exit code (-signal when killed).
  int Stop(int sig) {
    if (pid_ <= 0) return exit_code_;
    ::kill(pid_, sig);
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = 0;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    return exit_code_;
  }
  // Waits for a process that exits by itself (--backup).
  int Wait() {
    if (pid_ <= 0) return exit_code_;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = 0;
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
    return exit_code_;
  }
  pid_t pid() const { return pid_; }
  int exit_code() const { return exit_code_; }
  std::string log() const { return Slurp(log_); }

 private:
  std::string binary_;
  std::vector<std::string> args_;
  const std::string log_;
  pid_t pid_ = 0;
  int go_ = -1;
  int exit_code_ = -1;
};

}  // namespace sextant::server::journal_test

#endif  // SEXTANT_TESTS_SERVER_JOURNAL_DAEMON_H_
