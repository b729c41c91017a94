#pragma once
// A pool of pre-started planning worker processes (planning_worker.h), each
// single-threaded, so plans run in parallel on all cores while Ipopt and
// CSDP (not thread-safe) never share a process, and a worker that dies
// (segfault, abort, CSDP's exit()) or overruns its deadline is replaced
// without affecting the server. Thread-safe.

#include <sys/types.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <vector>

namespace vsplan::service {

class WorkerPool {
 public:
  using Clock = std::chrono::steady_clock;

  // Starts `count` workers: `executable` run with --worker-fd=3.
  WorkerPool(std::string executable, int count);
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  enum class Outcome {
    kAnswered,   // `response` holds the worker's frame
    kTimeout,    // no worker free, or the worker overran: it was killed and replaced
    kCrashed,    // the worker died on this request; it was replaced
    kNoWorkers,  // the pool has no workers
  };
  // Sends one request to an idle worker and waits for its answer, both until
  // `deadline`.
  Outcome Call(const std::string& request, Clock::time_point deadline, std::string* response);

  int size() const;
  int idle() const;
  long long crashes() const;
  long long restarts() const;
  // Closes every worker's socket and reaps them (the workers exit on EOF).
  void Shutdown();

 private:
  struct Worker {
    pid_t pid = -1;
    int fd = -1;
    bool busy = false;
  };
  void Spawn(Worker* worker);
  void Replace(Worker* worker, bool kill_first);
  Worker* AcquireIdle(Clock::time_point deadline);
  void Release(Worker* worker);

  std::string executable_;
  mutable std::mutex mutex_;
  std::condition_variable idle_changed_;
  std::vector<Worker> workers_;
  long long crashes_ = 0;
  long long restarts_ = 0;
  bool shut_down_ = false;
};

}  // namespace vsplan::service
