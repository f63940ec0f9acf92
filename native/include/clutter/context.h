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
    fraction = from_ + span_ * fraction;
    double seen = progress_.load(std::memory_order_relaxed);
    while (fraction > seen && !progress_.compare_exchange_weak(seen, fraction, std::memory_order_relaxed)) {
    }
  }
  // Called when a new long call starts with this context.
  void restartProgress() { progress_.store(from_, std::memory_order_relaxed); }
  // Maps the 0 to 1 that a part of a call reports into [from, to] of the whole, as when a job
  // runs the scene analysis as its first step. Set it before that part starts its threads.
  void setProgressSpan(double from, double to) {
    from_ = from;
    span_ = to - from;
  }
  // Throws Cancelled when a cancel was requested; call at safe points.
  void checkCancelled() const;

 private:
  std::atomic<bool> cancelled_{false};
  std::atomic<double> progress_{0.0};
  double from_ = 0.0, span_ = 1.0;
};

// How many elements a long loop handles between two polls of the cancel flag: a poll is one
// relaxed load, and 2^16 welded vertices took 30 ms on a 5M-triangle scene.
constexpr unsigned kCancelPollInterval = 1u << 12;

// Lets the core take an optional context without null checks everywhere.
inline void checkCancelled(const Context* ctx) {
  if (ctx) ctx->checkCancelled();
}

// Polls the cancel flag once every kCancelPollInterval calls, for a loop of cheap steps (or a
// sort's comparisons) over millions of elements.
class CancelPoll {
 public:
  explicit CancelPoll(const Context* context) : context_(context) {}
  void operator()() {
    if (++steps_ % kCancelPollInterval == 0) checkCancelled(context_);
  }

 private:
  const Context* context_;
  unsigned steps_ = 0;
};
inline void setProgress(Context* ctx, double fraction) {
  if (ctx) ctx->setProgress(fraction);
}

// A context's progress span for one scope; the whole call's span again after it.
class ProgressSpan {
 public:
  ProgressSpan(Context* ctx, double from, double to) : ctx_(ctx) {
    if (ctx_) ctx_->setProgressSpan(from, to);
  }
  ~ProgressSpan() {
    if (ctx_) ctx_->setProgressSpan(0.0, 1.0);
  }
  ProgressSpan(const ProgressSpan&) = delete;
  ProgressSpan& operator=(const ProgressSpan&) = delete;

 private:
  Context* ctx_;
};

}  // namespace clutter
