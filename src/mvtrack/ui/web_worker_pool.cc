#include "mvtrack/ui/web_worker_pool.h"

#include <chrono>

#include "mvtrack/util/error.h"

namespace mvtrack {
namespace {

// How often a blocked Enqueue looks at the stop flag (nobody notifies it when the flag is set).
constexpr auto kStopPollInterval = std::chrono::milliseconds(50);

}  // namespace

WorkerPool::WorkerPool(int num_threads, int max_queued, const std::atomic<bool>* stop)
    : max_queued_(static_cast<size_t>(max_queued)), stop_(stop) {
  MVTRACK_CHECK_MSG(num_threads >= 1 && max_queued >= 1, "threads {}, queue {}", num_threads, max_queued);
  for (int i = 0; i < num_threads; ++i) threads_.emplace_back([this] { Work(); });
}

WorkerPool::~WorkerPool() { Shutdown(); }

void WorkerPool::Enqueue(std::function<void()> job) {
  std::unique_lock lock(mutex_);
  while (jobs_.size() >= max_queued_ && !(stop_ != nullptr && *stop_))
    space_free_.wait_for(lock, kStopPollInterval);
  jobs_.push_back(std::move(job));
  job_ready_.notify_one();
}

void WorkerPool::Shutdown() {
  {
    std::lock_guard lock(mutex_);
    if (shutting_down_ && threads_.empty()) return;
    shutting_down_ = true;
  }
  job_ready_.notify_all();
  for (std::thread& thread : threads_) thread.join();
  threads_.clear();
}

int WorkerPool::num_queued() const {
  std::lock_guard lock(mutex_);
  return static_cast<int>(jobs_.size());
}

void WorkerPool::Work() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      job_ready_.wait(lock, [this] { return !jobs_.empty() || shutting_down_; });
      if (jobs_.empty()) return;  // shutting down and nothing left
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    space_free_.notify_one();
    job();
  }
}

}  // namespace mvtrack
