// The system log: vw_out(level, namespace) streams, rule sets choosing which messages each
// log stream (console or file) records, and the Log that dispatches whole lines.
//
//   vw_out(vw::DebugMessage, "cache") << "evicted block " << id << "\n";
//
// Text is buffered per thread and sent as one line at each '\n' (std::endl too), so lines
// of different threads never interleave. Files get "<date> <time> {<thread>} [ <ns> ] : "
// before each line; the console gets only the message. The system log follows the
// configuration file (see ConfigFile.h and Settings.h) and rebuilds itself when it changes.
#ifndef VW_CORE_LOG_H
#define VW_CORE_LOG_H

#include <cstdint>
#include <fstream>
#include <memory>
#include <mutex>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace vw {

enum MessageLevel {
  NoMessage = -1,
  ErrorMessage = 0,
  WarningMessage = 10,
  InfoMessage = 20,
  DebugMessage = 30,
  VerboseDebugMessage = 40,
  EveryMessage = 100
};

/// '*' matches any run of characters, '?' any one character; everything else literally.
bool log_namespace_matches(std::string_view pattern, std::string_view log_namespace);

/// Which messages a log stream records: a message passes if ANY rule passes, and a rule
/// (level, pattern) passes messages of level <= its level in a matching namespace.
/// A default-constructed set holds the single rule (InfoMessage, "*"): errors, warnings and
/// information from every namespace. A cleared set passes nothing. Thread-safe.
class LogRuleSet {
public:
  struct Rule {
    int level;
    std::string log_namespace;
    bool operator==(Rule const&) const = default;
  };

  LogRuleSet();
  LogRuleSet(LogRuleSet const& other);
  LogRuleSet& operator=(LogRuleSet const& other);

  /// Adds a rule; use EveryMessage for "all levels" and "*" for "all namespaces".
  void add_rule(int level, std::string namespace_pattern);
  /// Removes every rule (the set then passes nothing).
  void clear();
  /// Back to the default rule (InfoMessage, "*").
  void reset();

  bool operator()(int level, std::string_view log_namespace) const;
  std::vector<Rule> rules() const;
  /// The highest level any rule passes (NoMessage when there are none).
  int max_level() const;

private:
  mutable std::mutex m_mutex;
  std::vector<Rule> m_rules;
};

/// One log stream: a file (opened for appending) or a caller's std::ostream, with its rules.
class LogInstance {
public:
  /// Appends to `filename`; IOErr naming the file if it cannot be opened.
  explicit LogInstance(std::string const& filename, bool prepend_infostamp = true);
  /// Writes to `stream`, which must outlive the instance.
  explicit LogInstance(std::ostream& stream, bool prepend_infostamp = false);
  ~LogInstance();
  LogInstance(LogInstance const&) = delete;
  LogInstance& operator=(LogInstance const&) = delete;

  /// As the file constructor, but nullptr instead of an error.
  static std::shared_ptr<LogInstance> try_open(std::string const& filename, bool prepend_infostamp = true);

  LogRuleSet& rule_set() { return m_rules; }
  LogRuleSet const& rule_set() const { return m_rules; }
  bool prepend_infostamp() const { return m_prepend_infostamp; }
  /// The file's name, or "" for a stream instance.
  std::string const& filename() const { return m_filename; }

  /// Writes one line: `infostamp` (used only if prepend_infostamp()), `message`, '\n'.
  void write_line(std::string_view infostamp, std::string_view message);

private:
  friend class Log;
  struct Opened {};
  LogInstance(Opened, std::string filename, std::unique_ptr<std::ofstream> file, bool prepend_infostamp);
  void set_stream(std::ostream& stream);

  std::mutex m_write_mutex;  // the instance may be shared by several Logs
  std::string m_filename;
  std::unique_ptr<std::ofstream> m_file;
  std::ostream* m_stream;
  bool m_prepend_infostamp;
  LogRuleSet m_rules;
};

namespace detail {
class LogCore;
}

/// A set of log streams: the console (std::cout unless changed) plus any added instances.
/// A Log you construct yourself ignores the configuration file; system_log() follows it.
class Log {
public:
  Log();
  /// Emits the calling thread's pending partial line; other threads' pending text is lost.
  ~Log();
  Log(Log const&) = delete;
  Log& operator=(Log const&) = delete;

  /// The calling thread's stream for messages of `level` in `log_namespace`. If no stream
  /// wants them, a stream that discards everything (badbit set, no formatting work).
  std::ostream& operator()(int level, std::string_view log_namespace = "console");

  /// True if some stream would record a message of this level and namespace.
  bool would_log(int level, std::string_view log_namespace);

  /// Adds a log stream (ArgumentErr on nullptr). Adding one twice has no effect.
  void add(std::shared_ptr<LogInstance> instance);
  void remove(std::shared_ptr<LogInstance> const& instance);
  /// Removes every added instance and resets the console rules to the default.
  void clear();
  /// The added instances (not the console).
  std::vector<std::shared_ptr<LogInstance>> instances() const;

  LogInstance& console_log();
  /// Sends console output to `stream` (which must outlive its use), keeping the rules.
  void set_console_stream(std::ostream& stream);

  /// Emits the calling thread's pending partial line, if any, as a line of its own.
  void flush();

private:
  struct FollowConfig {};
  explicit Log(FollowConfig);
  friend Log& system_log();
  std::shared_ptr<detail::LogCore> m_core;
};

/// The process-wide log that vw_out writes to. It follows the configuration file: when the
/// file changes, all its instances and rules are replaced by the file's (instances added by
/// the program too). Never destroyed.
Log& system_log();

/// system_log()(level, log_namespace).
std::ostream& vw_out(int level = InfoMessage, std::string_view log_namespace = "console");

} // namespace vw

#endif // VW_CORE_LOG_H
