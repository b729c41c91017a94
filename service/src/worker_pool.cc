#include "worker_pool.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>

#include "frame_io.h"

extern char** environ;

namespace vsplan::service {

namespace {

constexpr int kWorkerFd = 3;

void Reap(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
}

}  // namespace

WorkerPool::WorkerPool(std::string executable, int count) : executable_(std::move(executable)), workers_(count) {
  for (Worker& worker : workers_) Spawn(&worker);
}

WorkerPool::~WorkerPool() { Shutdown(); }

void WorkerPool::Spawn(Worker* worker) {
  int sockets[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sockets) != 0) {
    std::perror("vsplan-server: socketpair");
    return;
  }
  // The child's end must not already be fd 3 (dup2 onto itself would keep
  // FD_CLOEXEC and the worker would lose it at exec).
  const int child_end = ::fcntl(sockets[1], F_DUPFD_CLOEXEC, 10);
  ::close(sockets[1]);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, child_end, kWorkerFd);
  std::string fd_flag = "--worker-fd=" + std::to_string(kWorkerFd);
  char* argv[] = {executable_.data(), fd_flag.data(), nullptr};
  // Workers get their own process group (a terminal's ^C goes to the server,
  // which finishes its requests before closing them) and no blocked signals.
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  sigset_t no_signals;
  sigemptyset(&no_signals);
  posix_spawnattr_setsigmask(&attributes, &no_signals);
  posix_spawnattr_setpgroup(&attributes, 0);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETPGROUP);
  pid_t pid = -1;
  const int spawned = ::posix_spawn(&pid, executable_.c_str(), &actions, &attributes, argv, environ);
  posix_spawnattr_destroy(&attributes);
  posix_spawn_file_actions_destroy(&actions);
  ::close(child_end);
  if (spawned != 0) {
    std::fprintf(stderr, "vsplan-server: cannot start a worker: %s\n", std::strerror(spawned));
    ::close(sockets[0]);
    return;
  }
  *worker = {pid, sockets[0], false};
}

void WorkerPool::Replace(Worker* worker, bool kill_first) {
  if (kill_first && worker->pid > 0) ::kill(worker->pid, SIGKILL);
  if (worker->fd >= 0) ::close(worker->fd);
  if (worker->pid > 0) Reap(worker->pid);
  *worker = Worker{};
  Spawn(worker);
}

WorkerPool::Worker* WorkerPool::AcquireIdle(Clock::time_point deadline) {
  std::unique_lock<std::mutex> lock(mutex_);
  while (true) {
    for (Worker& worker : workers_) {
      if (!worker.busy && worker.fd >= 0) {
        worker.busy = true;
        return &worker;
      }
    }
    if (shut_down_ || idle_changed_.wait_until(lock, deadline) == std::cv_status::timeout) return nullptr;
  }
}

void WorkerPool::Release(Worker* worker) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    worker->busy = false;
  }
  idle_changed_.notify_one();
}

WorkerPool::Outcome WorkerPool::Call(const std::string& request, Clock::time_point deadline, std::string* response) {
  if (size() == 0) return Outcome::kNoWorkers;
  Worker* worker = AcquireIdle(deadline);
  if (worker == nullptr) return Outcome::kTimeout;
  FrameStatus status = WriteFrame(worker->fd, request);
  if (status == FrameStatus::kOk) status = ReadFrame(worker->fd, response, deadline);
  if (status == FrameStatus::kOk) {
    Release(worker);
    return Outcome::kAnswered;
  }
  // A late or dead worker is replaced (the busy flag keeps others off it).
  const bool timed_out = status == FrameStatus::kTimeout;
  Replace(worker, /*kill_first=*/true);
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    ++restarts_;
    if (!timed_out) ++crashes_;
  }
  Release(worker);
  return timed_out ? Outcome::kTimeout : Outcome::kCrashed;
}

int WorkerPool::size() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  int alive = 0;
  for (const Worker& worker : workers_) alive += worker.fd >= 0;
  return alive;
}

int WorkerPool::idle() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  int idle = 0;
  for (const Worker& worker : workers_) idle += worker.fd >= 0 && !worker.busy;
  return idle;
}

long long WorkerPool::crashes() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return crashes_;
}

long long WorkerPool::restarts() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return restarts_;
}

void WorkerPool::Shutdown() {
  std::vector<Worker> workers;
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (shut_down_) return;
    shut_down_ = true;
    workers = workers_;
    for (Worker& worker : workers_) worker = Worker{};
  }
  idle_changed_.notify_all();
  for (const Worker& worker : workers) {
    if (worker.fd >= 0) ::close(worker.fd);  // the worker sees EOF and exits
  }
  for (const Worker& worker : workers) {
    if (worker.pid > 0) Reap(worker.pid);
  }
}

}  // namespace vsplan::service
