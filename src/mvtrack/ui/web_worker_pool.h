#pragma once
// The worker threads of WebServer (web_server.h): a fixed number of threads and a bounded
// queue of accepted connections waiting for one. When the queue is full, Enqueue blocks the
// server's accept loop, so further connections wait unaccepted in the kernel's listen backlog:
// a flood of connections costs neither threads nor unbounded memory in the server.

#include <atomic>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace mvtrack {

class WorkerPool {
 public:
  // Throws InternalError for num_threads < 1 or max_queued < 1. Once `*stop` (may be null) is
  // set, Enqueue no longer blocks, so a stopping server can leave its accept loop.
  WorkerPool(int num_threads, int max_queued, const std::atomic<bool>* stop = nullptr);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  // Queues `job` for a worker; blocks while `max_queued` jobs are waiting (not while they run).
  void Enqueue(std::function<void()> job);
  // Runs the jobs still queued, then joins the workers. Idempotent; the destructor calls it.
  void Shutdown();
  int num_queued() const;

 private:
  void Work();

  const size_t max_queued_;
  const std::atomic<bool>* stop_;
  std::vector<std::thread> threads_;
  std::deque<std::function<void()>> jobs_;
  bool shutting_down_ = false;
  mutable std::mutex mutex_;
  std::condition_variable job_ready_;
  std::condition_variable space_free_;
};

}  // namespace mvtrack
