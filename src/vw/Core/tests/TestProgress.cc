// Tests of <vw/Core/Progress.h>: the bar's exact text, redraw rule, log filtering, the
// sub-range mapping, increments from many threads, and abort requests.
#include <vw/Core/Progress.h>
#include <vw/Core/Exception.h>
#include <vw/Core/Log.h>

#include <gtest/gtest.h>

#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

std::string bar(std::string const& prefix, int stars, int percent) {
  return "\r" + prefix + "[" + std::string(stars, '*') + std::string(40 - stars, '.') + "] " +
         std::to_string(percent) + "%";
}

TEST(TerminalProgressCallback, DrawsExactBars) {
  std::ostringstream out;
  vw::TerminalProgressCallback progress(out, "Converting: ");
  EXPECT_EQ(progress.prefix(), "Converting: ");
  progress.report_progress(0.0);
  EXPECT_EQ(out.str(), bar("Converting: ", 0, 0));

  out.str("");
  progress.report_progress(0.45);
  EXPECT_EQ(out.str(), "\rConverting: [******************......................] 45%");

  out.str("");
  progress.report_progress(0.29);  // 28.999...% in binary: still shown as 29
  EXPECT_EQ(out.str(), bar("Converting: ", 11, 29));

  out.str("");
  progress.report_progress(1.0);
  EXPECT_EQ(out.str(), bar("Converting: ", 40, 100));
}

TEST(TerminalProgressCallback, RedrawsOnlyWhenThePercentChanges) {
  std::ostringstream out;
  vw::TerminalProgressCallback progress(out, "");
  progress.report_progress(0.500);
  progress.report_progress(0.503);
  progress.report_progress(0.509);
  EXPECT_EQ(out.str(), bar("", 20, 50));
  progress.report_progress(0.51);
  EXPECT_EQ(out.str(), bar("", 20, 50) + bar("", 20, 51));
  EXPECT_DOUBLE_EQ(progress.progress(), 0.51);
}

// Where stderr is not a terminal: a line per tenth, never a carriage return.
TEST(TerminalProgressCallback, WritesALinePerTenthWithoutATerminal) {
  std::ostringstream out;
  vw::TerminalProgressCallback progress(out, "Finding: ", vw::TerminalProgressCallback::Style::lines);
  for (int i = 0; i <= 1000; ++i) progress.report_progress(i / 1000.0 * 0.35);
  EXPECT_EQ(out.str(), "Finding: 0%\nFinding: 10%\nFinding: 20%\nFinding: 30%\n");
  progress.report_finished();
  EXPECT_EQ(out.str(), "Finding: 0%\nFinding: 10%\nFinding: 20%\nFinding: 30%\nFinding: 100%\n");
  out.str("");
  progress.report_progress(0.42);
  progress.report_aborted("stopped");
  EXPECT_EQ(out.str(), "Finding: 40%\nFinding: Aborted: stopped\n");
}

TEST(TerminalProgressCallback, ClampsOutOfRangeFractions) {
  std::ostringstream out;
  vw::TerminalProgressCallback progress(out, "x ");
  progress.report_progress(-0.5);
  progress.report_progress(2.0);
  EXPECT_EQ(out.str(), bar("x ", 0, 0) + bar("x ", 40, 100));
}

TEST(TerminalProgressCallback, FinishedEndsTheLine) {
  std::ostringstream out;
  vw::TerminalProgressCallback progress(out, "Done? ");
  progress.report_progress(0.25);
  progress.report_finished();
  EXPECT_EQ(out.str(), bar("Done? ", 10, 25) + bar("Done? ", 40, 100) + "\n");
  EXPECT_DOUBLE_EQ(progress.progress(), 1.0);

  // Already at 100%: only the newline. A new run starts a fresh line.
  out.str("");
  progress.report_progress(1.0);
  progress.report_finished();
  EXPECT_EQ(out.str(), bar("Done? ", 40, 100) + "\n");
}

TEST(TerminalProgressCallback, AbortedEndsTheLineWithTheReason) {
  std::ostringstream out;
  vw::TerminalProgressCallback progress(out, "");
  progress.report_progress(0.6);
  progress.report_aborted("user hit ^C");
  EXPECT_EQ(out.str(), bar("", 24, 60) + bar("", 24, 60) + " Aborted: user hit ^C\n");
  out.str("");
  progress.report_aborted();
  EXPECT_EQ(out.str(), bar("", 0, 0) + " Aborted\n");
}

// Swaps std::cerr's buffer for a string buffer for the test's duration.
class CaptureCerr {
public:
  CaptureCerr() : m_old(std::cerr.rdbuf(m_buffer.rdbuf())) {}
  ~CaptureCerr() { std::cerr.rdbuf(m_old); }
  std::string text() const { return m_buffer.str(); }

private:
  std::ostringstream m_buffer;
  std::streambuf* m_old;
};

TEST(TerminalProgressCallback, FollowsTheConsoleLogRules) {
  vw::LogRuleSet& rules = vw::system_log().console_log().rule_set();
  std::vector<vw::LogRuleSet::Rule> const saved = rules.rules();
  {
    CaptureCerr cerr;
    vw::TerminalProgressCallback progress("tools", "T ", vw::InfoMessage);
    rules.clear();  // --quiet
    progress.report_progress(0.1);
    EXPECT_EQ(cerr.text(), "");
    rules.add_rule(vw::InfoMessage, "tools");
    progress.report_progress(0.2);
    // A bar on a terminal, a line otherwise (the test's stderr may be either).
    std::string const shown = ::isatty(STDERR_FILENO) ? bar("T ", 8, 20) : "T 20%\n";
    EXPECT_EQ(cerr.text(), shown);

    vw::TerminalProgressCallback verbose_only("tools", "V ", vw::DebugMessage);
    verbose_only.report_progress(0.5);
    EXPECT_EQ(cerr.text(), shown);  // Debug not on: nothing more
  }
  rules.clear();
  for (auto const& rule : saved) rules.add_rule(rule.level, rule.log_namespace);
}

// Records the last fraction and the other calls.
class Recorder : public vw::ProgressCallback {
public:
  void report_aborted(std::string why) const override { aborted_why = why; ++aborted; }
  void report_finished() const override { ++finished; }
  mutable std::string aborted_why;
  mutable int aborted = 0, finished = 0;
};

TEST(SubProgressCallback, MapsOntoTheParentRange) {
  Recorder parent;
  vw::SubProgressCallback sub(parent, 0.2, 0.6);
  sub.report_progress(0.0);
  EXPECT_DOUBLE_EQ(parent.progress(), 0.2);
  sub.report_progress(0.5);
  EXPECT_DOUBLE_EQ(parent.progress(), 0.4);
  EXPECT_DOUBLE_EQ(sub.progress(), 0.5);
  sub.report_incremental_progress(0.25);
  EXPECT_DOUBLE_EQ(sub.progress(), 0.75);
  EXPECT_DOUBLE_EQ(parent.progress(), 0.5);
  sub.report_finished();
  EXPECT_DOUBLE_EQ(parent.progress(), 0.6);
  EXPECT_EQ(parent.finished, 0);  // only the stage is done
  sub.report_aborted("stage failed");
  EXPECT_EQ(parent.aborted, 1);
  EXPECT_EQ(parent.aborted_why, "stage failed");
}

TEST(SubProgressCallback, NestsAndDrivesATerminalBar) {
  std::ostringstream out;
  vw::TerminalProgressCallback bar_cb(out, "");
  vw::SubProgressCallback second_half(bar_cb, 0.5, 1.0);
  vw::SubProgressCallback last_quarter(second_half, 0.5, 1.0);
  last_quarter.report_progress(0.5);  // 0.5 -> 0.75 -> 0.875
  EXPECT_DOUBLE_EQ(bar_cb.progress(), 0.875);
  EXPECT_EQ(out.str(), bar("", 34, 87));  // 87 * 40 / 100 stars
}

TEST(ProgressCallback, AbortRequestsFollowParents) {
  vw::ProgressCallback parent;
  vw::SubProgressCallback sub(parent, 0, 1);
  vw::SubProgressCallback subsub(sub, 0, 0.5);
  EXPECT_FALSE(subsub.abort_requested());
  EXPECT_NO_THROW(subsub.abort_if_requested());

  vw::SubProgressCallback sibling(parent, 0, 1);
  sibling.request_abort();  // a stage's own abort does not reach the parent
  EXPECT_TRUE(sibling.abort_requested());
  EXPECT_FALSE(parent.abort_requested());

  parent.request_abort();
  EXPECT_TRUE(sub.abort_requested());
  EXPECT_TRUE(subsub.abort_requested());
  EXPECT_THROW(subsub.abort_if_requested(), vw::Aborted);
  EXPECT_THROW(parent.abort_if_requested(), vw::Aborted);
}

TEST(ProgressCallback, BaseRecordsProgress) {
  vw::ProgressCallback p;
  EXPECT_DOUBLE_EQ(p.progress(), 0.0);
  p.report_progress(0.3);
  p.report_incremental_progress(0.2);
  EXPECT_DOUBLE_EQ(p.progress(), 0.5);
  p.report_finished();
  EXPECT_DOUBLE_EQ(p.progress(), 1.0);
}

TEST(ProgressCallback, IncrementsFromManyThreadsAreNotLost) {
  vw::ProgressCallback p;
  {
    std::vector<vw::Thread> threads;
    for (int t = 0; t < 8; ++t)
      threads.emplace_back([&] {
        for (int i = 0; i < 1000; ++i) p.report_incremental_progress(1.0 / 8192);
      });
  }
  EXPECT_DOUBLE_EQ(p.progress(), 8000.0 / 8192);  // exact: powers of two add exactly
}

TEST(ProgressCallback, DummyIgnoresEverything) {
  vw::ProgressCallback const& dummy = vw::ProgressCallback::dummy_instance();
  EXPECT_EQ(&dummy, &vw::ProgressCallback::dummy_instance());
  dummy.report_progress(0.5);
  dummy.report_incremental_progress(0.1);
  dummy.report_finished();
  dummy.request_abort();
  EXPECT_FALSE(dummy.abort_requested());
  EXPECT_DOUBLE_EQ(dummy.progress(), 0.0);
}

} // namespace
