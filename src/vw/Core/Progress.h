// Progress reporting for long operations: ProgressCallback (thread-safe; also carries the
// abort request), TerminalProgressCallback (a one-line text bar) and SubProgressCallback
// (one stage of a larger operation).
//
//   vw::TerminalProgressCallback bar("tools", "Converting: ");
//   vw::parallel_for(n, work, bar);     // Converting: [*****************.....] 74%
#ifndef VW_CORE_PROGRESS_H
#define VW_CORE_PROGRESS_H

#include <vw/Core/Log.h>
#include <vw/Core/Thread.h>

#include <atomic>
#include <iosfwd>
#include <string>

namespace vw {

/// Receives progress as a fraction in [0, 1]. The base class records it and otherwise does
/// nothing. Every member may be called from several threads at once. Overrides of
/// report_progress should call ProgressCallback::report_progress so progress() stays current.
class ProgressCallback {
public:
  ProgressCallback() = default;
  virtual ~ProgressCallback() = default;
  ProgressCallback(ProgressCallback const&) = delete;
  ProgressCallback& operator=(ProgressCallback const&) = delete;

  virtual void report_progress(double fraction) const;
  /// Reports progress() + delta. Concurrent increments are serialized, so none is lost; the
  /// lock is held while report_progress runs (which therefore must not call back here).
  virtual void report_incremental_progress(double delta) const;
  virtual void report_aborted(std::string why = "") const;
  virtual void report_finished() const;

  /// The last fraction reported (0 before any).
  double progress() const noexcept { return m_progress.load(std::memory_order_acquire); }

  /// Asks the operation being reported to stop; it notices at its next check.
  void request_abort() const noexcept;
  /// True after request_abort() here or on the parent of a SubProgressCallback.
  bool abort_requested() const noexcept;
  /// Throws vw::Aborted when abort_requested().
  void abort_if_requested() const;

  /// A shared callback that ignores everything (and never aborts), for "no progress wanted".
  static ProgressCallback const& dummy_instance();

protected:
  /// For callbacks whose abort state follows another's (SubProgressCallback).
  explicit ProgressCallback(ProgressCallback const* abort_parent) : m_abort_parent(abort_parent) {}

private:
  mutable std::atomic<double> m_progress{0.0};
  mutable std::atomic<bool> m_abort_requested{false};
  mutable Mutex m_increment_mutex;
  ProgressCallback const* const m_abort_parent = nullptr;
};

/// Draws `<prefix>[*********...........] 45%` on one line, redrawn with a carriage return
/// only when the integer percent changes; report_finished ends the line at 100%, and
/// report_aborted ends it with "Aborted". The bar is 40 characters wide. Where no one
/// watches a terminal (stderr is a file or a pipe: a log, a batch job) it writes instead a
/// line `<prefix>10%` at each tenth, which a log keeps readable.
class TerminalProgressCallback : public ProgressCallback {
public:
  static constexpr int bar_width = 40;
  enum class Style { bar, lines };

  /// Draws on std::cerr, but only when the system log would show a message of `level` in
  /// `log_namespace` on the console, so the tools' --quiet and --verbose govern it. A bar
  /// when stderr is a terminal, otherwise lines.
  explicit TerminalProgressCallback(std::string log_namespace = "console", std::string prefix = "",
                                    int level = InfoMessage);
  /// Always draws on `stream` (which must outlive the callback), in the given style.
  TerminalProgressCallback(std::ostream& stream, std::string prefix, Style style = Style::bar);

  void report_progress(double fraction) const override;
  void report_aborted(std::string why = "") const override;
  void report_finished() const override;

  std::string const& prefix() const noexcept { return m_prefix; }

private:
  std::ostream* target() const;  // where to draw now, or nullptr for nowhere
  void draw(std::ostream& os, int percent) const;

  std::string m_namespace;
  std::string m_prefix;
  int m_level = InfoMessage;
  std::ostream* m_stream = nullptr;  // nullptr: std::cerr, filtered by the log rules
  Style m_style = Style::bar;
  mutable Mutex m_draw_mutex;        // guards m_last_percent and the drawing itself
  mutable int m_last_percent = -1;   // -1: nothing on the current line yet
};

/// Maps its own [0, 1] onto [from, to] of `parent` (which must outlive it), for one stage of
/// a longer operation. It is aborted when the parent is; report_aborted goes to the parent,
/// and report_finished reports `to` (the parent is not finished).
class SubProgressCallback : public ProgressCallback {
public:
  SubProgressCallback(ProgressCallback const& parent, double from, double to)
      : ProgressCallback(&parent), m_parent(parent), m_from(from), m_to(to) {}

  void report_progress(double fraction) const override;
  void report_aborted(std::string why = "") const override;
  void report_finished() const override;

  ProgressCallback const& parent() const noexcept { return m_parent; }
  double from() const noexcept { return m_from; }
  double to() const noexcept { return m_to; }

private:
  ProgressCallback const& m_parent;
  double m_from, m_to;
};

} // namespace vw

#endif // VW_CORE_PROGRESS_H
