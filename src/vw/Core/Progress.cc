// ProgressCallback bookkeeping, the terminal bar, and the sub-range mapping.
#include <vw/Core/Progress.h>
#include <vw/Core/Exception.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <ostream>

#include <unistd.h>

namespace vw {

// ---- ProgressCallback ---------------------------------------------------------------------

namespace {
class DummyProgressCallback final : public ProgressCallback {
public:
  void report_progress(double) const override {}
  void report_incremental_progress(double) const override {}
  void report_aborted(std::string) const override {}
  void report_finished() const override {}
};
} // namespace

void ProgressCallback::report_progress(double fraction) const {
  m_progress.store(fraction, std::memory_order_release);
}

void ProgressCallback::report_incremental_progress(double delta) const {
  std::scoped_lock lock(m_increment_mutex);
  report_progress(progress() + delta);
}

void ProgressCallback::report_aborted(std::string) const {}

void ProgressCallback::report_finished() const { ProgressCallback::report_progress(1.0); }

void ProgressCallback::request_abort() const noexcept {
  if (this == &dummy_instance()) return;  // shared by everyone: must never abort anything
  m_abort_requested.store(true, std::memory_order_release);
}

bool ProgressCallback::abort_requested() const noexcept {
  if (m_abort_requested.load(std::memory_order_acquire)) return true;
  return m_abort_parent != nullptr && m_abort_parent->abort_requested();
}

void ProgressCallback::abort_if_requested() const {
  if (abort_requested()) vw_throw(Aborted() << "Operation aborted by request");
}

ProgressCallback const& ProgressCallback::dummy_instance() {
  static DummyProgressCallback const dummy;
  return dummy;
}

// ---- TerminalProgressCallback -----------------------------------------------------------------

TerminalProgressCallback::TerminalProgressCallback(std::string log_namespace, std::string prefix,
                                                   int level)
    : m_namespace(std::move(log_namespace)), m_prefix(std::move(prefix)), m_level(level),
      m_style(::isatty(STDERR_FILENO) ? Style::bar : Style::lines) {}

TerminalProgressCallback::TerminalProgressCallback(std::ostream& stream, std::string prefix, Style style)
    : m_prefix(std::move(prefix)), m_stream(&stream), m_style(style) {}

std::ostream* TerminalProgressCallback::target() const {
  if (m_stream) return m_stream;
  // Consult the console's rules each time, so a --quiet set after construction still counts.
  return system_log().console_log().rule_set()(m_level, m_namespace) ? &std::cerr : nullptr;
}

namespace {
// The whole percent shown for a fraction. The small bias keeps 0.29 (28.999...% in binary)
// at 29 rather than 28.
int percent_of(double fraction) {
  if (!(fraction > 0.0)) return 0;  // also catches NaN
  if (fraction >= 1.0) return 100;
  return std::min(100, static_cast<int>(std::floor(fraction * 100.0 + 1e-9)));
}
} // namespace

void TerminalProgressCallback::draw(std::ostream& os, int percent) const {
  if (m_style == Style::lines) {
    os << m_prefix << percent << "%\n";
    return;
  }
  int const stars = percent * bar_width / 100;
  os << '\r' << m_prefix << '[' << std::string(static_cast<std::size_t>(stars), '*')
     << std::string(static_cast<std::size_t>(bar_width - stars), '.') << "] " << percent << '%';
}

void TerminalProgressCallback::report_progress(double fraction) const {
  ProgressCallback::report_progress(fraction);
  int percent = percent_of(fraction);
  if (m_style == Style::lines) percent -= percent % 10;  // a line per tenth
  std::scoped_lock lock(m_draw_mutex);
  if (percent == m_last_percent || (m_style == Style::lines && percent < m_last_percent)) return;
  m_last_percent = percent;
  if (std::ostream* os = target()) {
    draw(*os, percent);
    os->flush();
  }
}

void TerminalProgressCallback::report_aborted(std::string why) const {
  std::scoped_lock lock(m_draw_mutex);
  if (std::ostream* os = target()) {
    if (m_style == Style::bar) draw(*os, std::max(0, m_last_percent));
    else *os << m_prefix;
    *os << (m_style == Style::bar ? " Aborted" : "Aborted") << (why.empty() ? "" : ": ") << why << '\n';
    os->flush();
  }
  m_last_percent = -1;  // the line is closed; a new run starts a new one
}

void TerminalProgressCallback::report_finished() const {
  ProgressCallback::report_progress(1.0);
  std::scoped_lock lock(m_draw_mutex);
  if (std::ostream* os = target()) {
    if (m_last_percent != 100) draw(*os, 100);
    if (m_style == Style::bar) *os << '\n';
    os->flush();
  }
  m_last_percent = -1;
}

// ---- SubProgressCallback --------------------------------------------------------------------

void SubProgressCallback::report_progress(double fraction) const {
  ProgressCallback::report_progress(fraction);
  m_parent.report_progress(m_from + fraction * (m_to - m_from));
}

void SubProgressCallback::report_aborted(std::string why) const {
  m_parent.report_aborted(std::move(why));
}

void SubProgressCallback::report_finished() const { report_progress(1.0); }

} // namespace vw
