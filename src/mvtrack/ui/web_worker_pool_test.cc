#include "mvtrack/ui/web_worker_pool.h"

#include <atomic>
#include <chrono>
#include <future>
#include <latch>

#include <gtest/gtest.h>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

using namespace std::chrono_literals;

TEST(WorkerPool, RunsJobsOnAtMostItsThreads) {
  std::atomic<int> running{0}, most{0}, done{0};
  {
    WorkerPool pool(3, 100);
    for (int i = 0; i < 60; ++i)
      pool.Enqueue([&] {
        const int now = ++running;
        for (int m = most; now > m && !most.compare_exchange_weak(m, now);) {
        }
        std::this_thread::sleep_for(1ms);
        --running;
        ++done;
      });
    pool.Shutdown();  // runs what is queued, then joins
  }
  EXPECT_EQ(done, 60);
  EXPECT_LE(most, 3);
  EXPECT_GE(most, 2);  // they do run side by side
}

TEST(WorkerPool, EnqueueBlocksWhileTheQueueIsFull) {
  WorkerPool pool(1, 2);
  std::latch release(1);
  std::latch started(1);
  pool.Enqueue([&] {
    started.count_down();
    release.wait();
  });
  started.wait();       // the only worker is busy
  pool.Enqueue([] {});  // queued: 1
  pool.Enqueue([] {});  // queued: 2 = the bound
  EXPECT_EQ(pool.num_queued(), 2);
  auto third = std::async(std::launch::async, [&] { pool.Enqueue([] {}); });
  EXPECT_EQ(third.wait_for(300ms), std::future_status::timeout) << "a third job was queued past the bound";
  EXPECT_EQ(pool.num_queued(), 2);
  release.count_down();  // the worker frees up, the queue drains, the third gets in
  EXPECT_EQ(third.wait_for(5s), std::future_status::ready);
  pool.Shutdown();
  EXPECT_EQ(pool.num_queued(), 0);
}

TEST(WorkerPool, AStopFlagEndsTheBlocking) {
  std::atomic<bool> stop{false};
  WorkerPool pool(1, 1, &stop);
  std::latch release(1);
  std::latch started(1);
  pool.Enqueue([&] {
    started.count_down();
    release.wait();
  });
  started.wait();
  pool.Enqueue([] {});
  auto blocked = std::async(std::launch::async, [&] { pool.Enqueue([] {}); });
  EXPECT_EQ(blocked.wait_for(200ms), std::future_status::timeout);
  stop = true;  // a stopping server must leave its accept loop even while workers are busy
  EXPECT_EQ(blocked.wait_for(5s), std::future_status::ready);
  release.count_down();
  pool.Shutdown();
}

TEST(WorkerPool, RefusesEmptySizes) {
  EXPECT_THROW(WorkerPool(0, 1), InternalError);
  EXPECT_THROW(WorkerPool(1, 0), InternalError);
}

}  // namespace
}  // namespace mvtrack
