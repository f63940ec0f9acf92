#pragma once
// Progress and cancellation for long calls: an atomic flag polled by the worker and set from any
// thread, and a progress fraction the caller polls. No callbacks run in hot loops.
#include <atomic>

namespace clutter {

class Context {
 public:
  void cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }
  double progress() const { return progress_.load(std::memory_order_relaxed); }
  // Progress only moves forward, even when several threads report it.
  void setProgress(double fraction) {
    double seen = progress_.load(std::memory_order_relaxed);
    while (fraction > seen && !progress_.compare_exchange_weak(seen, fraction, std::memory_order_relaxed)) {
    }
  }
  // Called when a new long call starts with this context.
  void restartProgress() { progress_.store(0.0, std::memory_order_relaxed); }
  // Throws Cancelled when a cancel was requested; call at safe points.
  void checkCancelled() const;

 private:
  std::atomic<bool> cancelled_{false};
  std::atomic<double> progress_{0.0};
};

// How many elements a long loop handles between two polls of the cancel flag.
constexpr unsigned kCancelPollInterval = 1u << 16;

// Lets the core take an optional context without null checks everywhere.
inline void checkCancelled(const Context* ctx) {
  if (ctx) ctx->checkCancelled();
}
inline void setProgress(Context* ctx, double fraction) {
  if (ctx) ctx->setProgress(fraction);
}

}  // namespace clutter
