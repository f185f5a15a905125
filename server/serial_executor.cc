#include "server/serial_executor.h"

namespace sextant::server {

SerialExecutor::SerialExecutor()
    : state_(std::make_shared<State>()), thread_([s = state_] { Run(s); }),
      thread_id_(thread_.get_id()) {}

SerialExecutor::~SerialExecutor() {
  Stop();
  // Destroyed by one of its own tasks: the loop ends by itself on the shared state.
  if (thread_.joinable()) thread_.detach();
}

bool SerialExecutor::Post(Task task) {
  {
    std::lock_guard<std::mutex> l(state_->mu);
    if (state_->stopping) return false;
    state_->ready.push_back(std::move(task));
  }
  state_->cv.notify_one();
  return true;
}

bool SerialExecutor::PostAt(Clock::time_point when, Task task) {
  {
    std::lock_guard<std::mutex> l(state_->mu);
    if (state_->stopping) return false;
    state_->timed.emplace(std::make_pair(when, state_->timed_counter++), std::move(task));
  }
  state_->cv.notify_one();
  return true;
}

void SerialExecutor::Stop() {
  std::deque<Task> ready;
  std::multimap<std::pair<Clock::time_point, uint64_t>, Task> timed;
  {
    std::lock_guard<std::mutex> l(state_->mu);
    state_->stopping = true;
    ready.swap(state_->ready);
    timed.swap(state_->timed);
  }
  state_->cv.notify_all();
  // The dropped tasks die here, outside the lock: their destructors may post elsewhere.
  ready.clear();
  timed.clear();
  if (thread_.joinable() && !InThisThread()) thread_.join();
}

size_t SerialExecutor::pending() const {
  std::lock_guard<std::mutex> l(state_->mu);
  return state_->ready.size() + state_->timed.size();
}

void SerialExecutor::Run(std::shared_ptr<State> s) {
  std::unique_lock<std::mutex> l(s->mu);
  while (!s->stopping) {
    // Due timed tasks join the ready queue in due order, behind what is already there.
    const Clock::time_point now = Clock::now();
    while (!s->timed.empty() && s->timed.begin()->first.first <= now) {
      s->ready.push_back(std::move(s->timed.begin()->second));
      s->timed.erase(s->timed.begin());
    }
    if (!s->ready.empty()) {
      Task task = std::move(s->ready.front());
      s->ready.pop_front();
      l.unlock();
      task();
      task = nullptr;  // captures die outside the lock (and may destroy the executor)
      l.lock();
      continue;
    }
    if (s->timed.empty()) {
      s->cv.wait(l);
    } else {
      // A copy: Stop() may free the map's node while we wait, and wait_until reads its
      // deadline argument again on waking.
      const Clock::time_point due = s->timed.begin()->first.first;
      s->cv.wait_until(l, due);
    }
  }
  // Stopped: whatever is still queued (posted between Stop's swap and now: nothing) dies here.
}

}  // namespace sextant::server
