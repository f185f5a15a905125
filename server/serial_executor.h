#ifndef SEXTANT_SERVER_SERIAL_EXECUTOR_H_
#define SEXTANT_SERVER_SERIAL_EXECUTOR_H_

// One worker thread running tasks one at a time, in the order they are due: the owner of a
// mission's state. Everything that touches a mission (RPC work, clock ticks, replanning) is
// posted here, so a mission's state is never shared between threads; different missions have
// different executors and run in parallel.
//
// The executor may be destroyed by its own thread (a task dropping the last reference to its
// owner): the worker's state outlives the object and the thread then ends by itself.
//
// Tasks posted with Post run in posting order. Tasks posted with PostAt run once their wall
// time has come, after the tasks already due. Stop() runs no further task: the ones still
// queued are destroyed without running (their captures must tolerate that, e.g. a promise that
// is then broken).

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <thread>
#include <utility>

namespace sextant::server {

class SerialExecutor {
 public:
  using Task = std::function<void()>;
  using Clock = std::chrono::steady_clock;

  SerialExecutor();
  ~SerialExecutor();  // Stop() and join
  SerialExecutor(const SerialExecutor&) = delete;
  SerialExecutor& operator=(const SerialExecutor&) = delete;

  // False (task dropped) once stopped.
  bool Post(Task task);
  bool PostAt(Clock::time_point when, Task task);

  // Stops taking tasks, lets the running one finish, drops the rest, joins the thread. Must not
  // be called from a task of this executor (it would wait for itself): then it only stops.
  void Stop();

  bool InThisThread() const { return std::this_thread::get_id() == thread_id_; }
  // Tasks queued and not yet run (immediate and timed).
  size_t pending() const;

 private:
  struct State {
    mutable std::mutex mu;
    std::condition_variable cv;
    std::deque<Task> ready;
    // Timed tasks by due time, then posting order (determinism among equal times).
    std::multimap<std::pair<Clock::time_point, uint64_t>, Task> timed;
    uint64_t timed_counter = 0;
    bool stopping = false;
  };
  static void Run(std::shared_ptr<State> state);

  std::shared_ptr<State> state_;
  std::thread thread_;
  std::thread::id thread_id_;
};

}  // namespace sextant::server

#endif  // SEXTANT_SERVER_SERIAL_EXECUTOR_H_
