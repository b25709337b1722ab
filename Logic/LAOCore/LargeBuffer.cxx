#include "LAOCore/LargeBuffer.h"

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <thread>
#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace lao {

void adviseHugePages(const void* p, std::size_t bytes) {
#if defined(MADV_HUGEPAGE)
  constexpr std::uintptr_t kHuge = std::uintptr_t(2) << 20;
  const std::uintptr_t a = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t lo = (a + kHuge - 1) & ~(kHuge - 1), hi = (a + bytes) & ~(kHuge - 1);
  if (p && hi > lo)
    madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE); // advice only: ignore errors
#else
  (void)p;
  (void)bytes;
#endif
}

namespace {
// One thread for the process, started at the first release and never stopped: a VTK array may release its
// buffer while statics are destroyed at exit, so the releaser is never destroyed (what is queued then is
// the process's to drop).
class Releaser {
public:
  Releaser() {
    std::thread([this] { run(); }).detach();
  }
  void release(std::shared_ptr<const void> p) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      queue_.push_back(std::move(p));
    }
    cv_.notify_all();
  }

private:
  void run() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      cv_.wait(lock, [&] { return !queue_.empty(); });
      std::deque<std::shared_ptr<const void>> batch;
      batch.swap(queue_);
      lock.unlock();
      batch.clear(); // the frees, off the caller's thread
      lock.lock();
    }
  }
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<std::shared_ptr<const void>> queue_;
};
} // namespace

void releaseInBackground(std::shared_ptr<const void> p) {
  if (!p) return;
  static Releaser* releaser = new Releaser; // never destroyed (see Releaser)
  releaser->release(std::move(p));
}

} // namespace lao
