// progress.hpp: Ctrl-C, SIGTERM and SIGHUP stop a run instead of killing it, and the bars a
// long run draws stay off a stderr that is not a terminal.
#include "trigrasp/support/progress.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <sstream>
#include <string>

namespace trigrasp {
namespace {

std::atomic<int> g_custom_calls{0};
extern "C" void CustomHandler(int) { g_custom_calls.fetch_add(1); }

TEST(InterruptGuard, SigintSetsStopAndTheHandlerIsRestored) {
  auto* const before = std::signal(SIGINT, CustomHandler);
  {
    InterruptGuard guard;
    EXPECT_FALSE(InterruptGuard::interrupted());
    ASSERT_EQ(std::raise(SIGINT), 0);
    EXPECT_TRUE(InterruptGuard::interrupted());
    EXPECT_TRUE(InterruptGuard::stop().load());
    EXPECT_EQ(g_custom_calls.load(), 0);  // the guard's handler ran, not the one before
  }
  {
    InterruptGuard again;  // a new guard starts unstopped
    EXPECT_FALSE(InterruptGuard::interrupted());
  }
  ASSERT_EQ(std::raise(SIGINT), 0);  // the guard put the previous handler back
  EXPECT_EQ(g_custom_calls.load(), 1);
  std::signal(SIGINT, before == SIG_ERR ? SIG_DFL : before);
}

// SIGTERM (kill, timeout, Slurm) and SIGHUP stop a run as SIGINT does, and
// the guard says which signal came first (the exit status is 128 + it).
TEST(InterruptGuard, SigtermAndSighupStopAsSigintDoes) {
  for (const int sig : {SIGTERM, SIGHUP, SIGINT}) {
    auto* const before = std::signal(sig, CustomHandler);
    const int calls = g_custom_calls.load();
    {
      InterruptGuard guard;
      EXPECT_EQ(InterruptGuard::signal(), 0);
      ASSERT_EQ(std::raise(sig), 0);
      EXPECT_TRUE(InterruptGuard::interrupted()) << InterruptGuard::SignalName(sig);
      EXPECT_EQ(InterruptGuard::signal(), sig);
      EXPECT_EQ(g_custom_calls.load(), calls);
    }
    ASSERT_EQ(std::raise(sig), 0);  // restored
    EXPECT_EQ(g_custom_calls.load(), calls + 1);
    std::signal(sig, before == SIG_ERR ? SIG_DFL : before);
  }
  EXPECT_EQ(InterruptGuard::SignalName(SIGTERM), "SIGTERM");
  EXPECT_EQ(InterruptGuard::SignalName(SIGHUP), "SIGHUP");
  EXPECT_EQ(InterruptGuard::SignalName(SIGINT), "SIGINT");
}

TEST(Controls, StopIsTheGuardsFlagAndLogLinesGoToTheStream) {
  InterruptGuard guard;
  ProgressBar bar("test");
  const RunControl run = BarRunControl(bar);
  EXPECT_EQ(run.stop, &InterruptGuard::stop());
  std::ostringstream out;
  const StudyControl study = BarStudyControl(bar, out);
  EXPECT_EQ(study.stop, &InterruptGuard::stop());
  testing::internal::CaptureStderr();
  run.progress(1, 2);
  study.progress(1, 2, 0.5, 4.0);
  study.log("one finished step");
  BarLog(bar, out)("another");
  PhaseBars phases;
  phases.Update(1, 2);  // before any phase: nothing to draw
  phases.Phase("phase one");
  phases.Update(1, 2);
  phases.Finish();
  // stderr is captured to a file, not a terminal: no bar is drawn.
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_EQ(out.str(), "one finished step\nanother\n");
}

}  // namespace
}  // namespace trigrasp
