#include "server/serial_executor.h"

#include <atomic>
#include <chrono>
#include <future>
#include <memory>
#include <thread>
#include <vector>

#include "gtest/gtest.h"

namespace sextant::server {
namespace {

using namespace std::chrono_literals;

TEST(SerialExecutorTest, RunsTasksOneAtATimeInPostingOrder) {
  SerialExecutor ex;
  std::vector<int> order;  // touched only by the executor's thread
  std::atomic<int> running{0};
  std::atomic<bool> overlap{false};
  std::vector<std::thread> posters;
  std::promise<void> done;
  for (int i = 0; i < 100; ++i) {
    ex.Post([&, i] {
      if (running.fetch_add(1) != 0) overlap = true;
      order.push_back(i);
      running.fetch_sub(1);
    });
  }
  ex.Post([&] { done.set_value(); });
  done.get_future().wait();
  EXPECT_FALSE(overlap);
  ASSERT_EQ(order.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(order[i], i);
}

TEST(SerialExecutorTest, TimedTasksRunWhenDueInDueOrder) {
  SerialExecutor ex;
  const auto t0 = SerialExecutor::Clock::now();
  std::vector<int> order;
  std::promise<void> done;
  ex.PostAt(t0 + 60ms, [&] {
    order.push_back(2);
    done.set_value();
  });
  ex.PostAt(t0 + 20ms, [&] { order.push_back(1); });
  ex.Post([&] { order.push_back(0); });
  done.get_future().wait();
  EXPECT_GE(SerialExecutor::Clock::now() - t0, 60ms);
  EXPECT_EQ(order, std::vector<int>({0, 1, 2}));
}

TEST(SerialExecutorTest, StopDropsQueuedTasksAndRefusesNewOnes) {
  auto ex = std::make_unique<SerialExecutor>();
  std::promise<void> started;
  std::promise<void> release;
  auto released = release.get_future().share();
  ex->Post([&, released] {
    started.set_value();
    released.wait();
  });
  auto dropped = std::make_shared<int>(0);
  std::weak_ptr<int> watch = dropped;
  ex->Post([dropped] { ++*dropped; });
  dropped.reset();
  started.get_future().wait();
  std::thread stopper([&] { ex->Stop(); });
  std::this_thread::sleep_for(10ms);
  release.set_value();
  stopper.join();
  EXPECT_TRUE(watch.expired());  // the queued task was destroyed, not run
  EXPECT_FALSE(ex->Post([] {}));
}

// The worker sleeps until the next timed task is due; Stop() drops that task meanwhile. The
// wait must not read the dropped task's deadline afterwards (ASan caught it doing so).
TEST(SerialExecutorTest, StopWhileWaitingForATimedTaskDropsItCleanly) {
  auto ex = std::make_unique<SerialExecutor>();
  auto dropped = std::make_shared<int>(0);
  std::weak_ptr<int> watch = dropped;
  ex->PostAt(SerialExecutor::Clock::now() + 1h, [dropped] { ++*dropped; });
  dropped.reset();
  std::this_thread::sleep_for(20ms);  // the worker is now waiting for that deadline
  const auto t0 = SerialExecutor::Clock::now();
  ex->Stop();
  EXPECT_LT(SerialExecutor::Clock::now() - t0, 1min);  // did not wait for the hour
  EXPECT_TRUE(watch.expired());
  EXPECT_EQ(ex->pending(), 0u);
}

TEST(SerialExecutorTest, MayBeDestroyedByItsOwnTask) {
  auto ex = std::make_shared<std::unique_ptr<SerialExecutor>>(std::make_unique<SerialExecutor>());
  std::promise<void> done;
  SerialExecutor* raw = ex->get();
  raw->Post([ex, &done] {
    ex->reset();  // destroys the executor from its own thread
    done.set_value();
  });
  ex.reset();
  done.get_future().wait();
  std::this_thread::sleep_for(10ms);  // the thread then ends on its own
  SUCCEED();
}

}  // namespace
}  // namespace sextant::server
