// SPDX-License-Identifier: Apache-2.0
#pragma once

// A mutex with priority inheritance and a condition variable for it (header only, POSIX threads). A lock
// shared with a real-time (SCHED_FIFO) thread must be one of these: while a lower-priority thread holds it,
// that thread runs at the waiter's priority, so a thread of middle priority cannot hold the real-time one
// off (priority inversion). std::mutex gives no such guarantee (glibc: PTHREAD_PRIO_NONE).
//
//     PiMutex m;
//     PiConditionVariable ready;
//     { std::unique_lock<PiMutex> lock(m); ready.waitFor(lock, 20, [&] { return count > 0; }); }

#include <pthread.h>

#include <cerrno>
#include <cstdint>
#include <ctime>
#include <mutex>

namespace fidpose::platform {

/// A non-recursive mutex with PTHREAD_PRIO_INHERIT; BasicLockable and Lockable (std::lock_guard,
/// std::unique_lock, std::try_to_lock). Never allocates.
class PiMutex {
 public:
  PiMutex() {
    pthread_mutexattr_t attr;
    pthread_mutexattr_init(&attr);
    pthread_mutexattr_settype(&attr, PTHREAD_MUTEX_NORMAL);
    pthread_mutexattr_setprotocol(&attr, PTHREAD_PRIO_INHERIT);
    pthread_mutexattr_getprotocol(&attr, &protocol_);
    if (pthread_mutex_init(&mutex_, &attr) != 0) {
      // PI futexes refused by the kernel: a plain mutex still excludes (reported by protocol()).
      pthread_mutex_init(&mutex_, nullptr);
      protocol_ = PTHREAD_PRIO_NONE;
    }
    pthread_mutexattr_destroy(&attr);
  }
  ~PiMutex() { pthread_mutex_destroy(&mutex_); }
  PiMutex(const PiMutex&) = delete;
  PiMutex& operator=(const PiMutex&) = delete;

  void lock() { pthread_mutex_lock(&mutex_); }
  void unlock() { pthread_mutex_unlock(&mutex_); }
  bool try_lock() { return pthread_mutex_trylock(&mutex_) == 0; }  // NOLINT(readability-identifier-naming)

  /// The protocol the mutex was made with: PTHREAD_PRIO_INHERIT (PTHREAD_PRIO_NONE only if refused).
  [[nodiscard]] int protocol() const { return protocol_; }
  /// The underlying pthread mutex (for PiConditionVariable).
  pthread_mutex_t* native() { return &mutex_; }

 private:
  pthread_mutex_t mutex_;
  int protocol_ = PTHREAD_PRIO_NONE;
};

/// A condition variable for PiMutex, timed on CLOCK_MONOTONIC (a wall-clock step does not change a wait).
/// Never allocates.
class PiConditionVariable {
 public:
  PiConditionVariable() {
    pthread_condattr_t attr;
    pthread_condattr_init(&attr);
    pthread_condattr_setclock(&attr, CLOCK_MONOTONIC);
    pthread_cond_init(&cond_, &attr);
    pthread_condattr_destroy(&attr);
  }
  ~PiConditionVariable() { pthread_cond_destroy(&cond_); }
  PiConditionVariable(const PiConditionVariable&) = delete;
  PiConditionVariable& operator=(const PiConditionVariable&) = delete;

  void notifyOne() { pthread_cond_signal(&cond_); }
  void notifyAll() { pthread_cond_broadcast(&cond_); }

  /// Waits until `pred()` holds or `timeout_ms` passed (`lock` held on entry and on return); returns
  /// pred() at the end, as std::condition_variable::wait_for with a predicate.
  template <typename Pred>
  bool waitFor(std::unique_lock<PiMutex>& lock, int timeout_ms, Pred pred) {
    timespec deadline{};
    clock_gettime(CLOCK_MONOTONIC, &deadline);
    const std::int64_t ns = static_cast<std::int64_t>(deadline.tv_nsec) +
                            static_cast<std::int64_t>(timeout_ms > 0 ? timeout_ms : 0) * 1'000'000;
    deadline.tv_sec += static_cast<time_t>(ns / 1'000'000'000);
    deadline.tv_nsec = static_cast<long>(ns % 1'000'000'000);
    while (!pred()) {
      if (pthread_cond_timedwait(&cond_, lock.mutex()->native(), &deadline) == ETIMEDOUT) return pred();
    }
    return true;
  }

 private:
  pthread_cond_t cond_;
};

}  // namespace fidpose::platform
