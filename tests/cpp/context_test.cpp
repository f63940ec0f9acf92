// Context: the cancel flag polled across threads, and progress that only moves forward, mapped
// through spans when one call runs another as a part.
#include "clutter/context.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "clutter/errors.h"

namespace clutter {
namespace {

TEST(Context, AFreshContextIsNeitherCancelledNorProgressed) {
  Context ctx;
  EXPECT_FALSE(ctx.cancelled());
  EXPECT_EQ(ctx.progress(), 0.0);
  EXPECT_NO_THROW(ctx.checkCancelled());
}

TEST(Context, CancelMakesTheNextCheckThrowCancelled) {
  Context ctx;
  ctx.cancel();
  EXPECT_TRUE(ctx.cancelled());
  EXPECT_THROW(ctx.checkCancelled(), Cancelled);
  EXPECT_THROW(checkCancelled(&ctx), Cancelled);
  try {
    ctx.checkCancelled();
  } catch (const Error& e) {  // one of the core's errors, so callers may catch them together
    EXPECT_STREQ(e.what(), "the operation was cancelled");
  }
}

TEST(Context, WithoutAContextTheHelpersDoNothing) {
  EXPECT_NO_THROW(checkCancelled(nullptr));
  EXPECT_NO_THROW(setProgress(nullptr, 0.5));
  ProgressSpan span(nullptr, 0.2, 0.4);  // nor does a span
}

TEST(Context, ACancelFromAnotherThreadReachesAPollingLoop) {
  Context ctx;
  std::atomic<bool> polling{false};
  std::atomic<bool> stopped{false};
  std::thread worker([&] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    try {
      while (std::chrono::steady_clock::now() < until) {
        polling = true;
        ctx.checkCancelled();
      }
    } catch (const Cancelled&) {
      stopped = true;
    }
  });
  while (!polling.load()) std::this_thread::yield();
  ctx.cancel();
  worker.join();
  EXPECT_TRUE(stopped.load());
}

TEST(Context, ProgressOnlyMovesForward) {
  Context ctx;
  ctx.setProgress(0.5);
  EXPECT_EQ(ctx.progress(), 0.5);
  ctx.setProgress(0.3);
  EXPECT_EQ(ctx.progress(), 0.5);
  setProgress(&ctx, 1.0);
  EXPECT_EQ(ctx.progress(), 1.0);
}

TEST(Context, ProgressFromManyThreadsEndsAtTheLargestAndNeverFallsBack) {
  Context ctx;
  std::atomic<bool> done{false};
  bool fellBack = false;
  std::thread watcher([&] {
    double last = 0.0;
    while (!done.load()) {
      const double now = ctx.progress();
      if (now < last) fellBack = true;
      last = now;
    }
  });
  std::vector<std::thread> reporters;
  for (int t = 0; t < 4; ++t)
    reporters.emplace_back([&ctx, t] {
      // Interleaved values: each thread's steps are forward, but behind the others' at times.
      for (int k = 0; k <= 1000; ++k) ctx.setProgress((k * 4 + t) / 4003.0);
    });
  for (std::thread& r : reporters) r.join();
  done = true;
  watcher.join();
  EXPECT_FALSE(fellBack);
  EXPECT_EQ(ctx.progress(), 4003.0 / 4003.0);
}

TEST(Context, ASpanMapsAPartsProgressIntoTheWhole) {
  Context ctx;
  ctx.setProgressSpan(0.2, 0.6);
  ctx.restartProgress();
  EXPECT_DOUBLE_EQ(ctx.progress(), 0.2);  // a part that starts begins at its span's start
  ctx.setProgress(0.5);
  EXPECT_DOUBLE_EQ(ctx.progress(), 0.4);
  ctx.setProgress(1.0);
  EXPECT_DOUBLE_EQ(ctx.progress(), 0.6);
}

TEST(Context, AScopedSpanGivesTheWholeCallsSpanBackAfterIt) {
  Context ctx;
  {
    ProgressSpan analysis(&ctx, 0.0, 0.25);
    ctx.setProgress(1.0);
    EXPECT_DOUBLE_EQ(ctx.progress(), 0.25);
  }
  ctx.setProgress(0.5);
  EXPECT_DOUBLE_EQ(ctx.progress(), 0.5);
  ctx.setProgress(1.0);
  EXPECT_DOUBLE_EQ(ctx.progress(), 1.0);
}

TEST(Context, RestartingAFinishedContextReportsAfresh) {
  Context ctx;
  ctx.setProgress(1.0);
  ctx.restartProgress();
  EXPECT_EQ(ctx.progress(), 0.0);
  ctx.setProgress(0.1);
  EXPECT_DOUBLE_EQ(ctx.progress(), 0.1);
}

}  // namespace
}  // namespace clutter
