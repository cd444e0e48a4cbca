// Tests of the system log (Log.h): rule sets, line formats, per-thread line buffering, and
// the system log following the configuration file.
#include <gtest/gtest.h>

#include <vw/Core/Exception.h>
#include <vw/Core/Log.h>
#include <vw/Core/Settings.h>
#include <vw/Core/Thread.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <latch>
#include <map>
#include <regex>
#include <thread>
#include <unistd.h>

using namespace vw;
using namespace std::chrono_literals;

namespace {

std::filesystem::path temp_path(std::string const& what) {
  static int counter = 0;
  return std::filesystem::temp_directory_path() /
         ("vw-test-log-" + std::to_string(::getpid()) + "-" + std::to_string(counter++) + "-" + what);
}

std::vector<std::string> read_lines(std::filesystem::path const& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// <date> <time> {<thread_id>} [ <namespace> ] : <message>
std::regex const line_format(
    R"(^(\d{4})-(Jan|Feb|Mar|Apr|May|Jun|Jul|Aug|Sep|Oct|Nov|Dec)-(\d{2}) (\d{2}):(\d{2}):(\d{2}) \{(\d+)\} \[ (\S+) \] : (.*)$)");

/// A file log instance on a fresh temporary file, removed afterwards.
struct TempLogFile {
  explicit TempLogFile(std::string const& what = "file.log") : path(temp_path(what)) {}
  ~TempLogFile() { std::filesystem::remove(path); }
  std::filesystem::path path;
};

} // namespace

// ---- Rule sets ------------------------------------------------------------------------------

TEST(LogRuleSet, DefaultPassesInfoAndBelowEverywhere) {
  LogRuleSet rules;
  EXPECT_TRUE(rules(ErrorMessage, "console"));
  EXPECT_TRUE(rules(WarningMessage, "cache"));
  EXPECT_TRUE(rules(InfoMessage, "anything.at.all"));
  EXPECT_FALSE(rules(DebugMessage, "console"));
  EXPECT_FALSE(rules(VerboseDebugMessage, "cache"));
  EXPECT_EQ(rules.max_level(), InfoMessage);
}

TEST(LogRuleSet, ClearedPassesNothing) {
  LogRuleSet rules;
  rules.clear();
  EXPECT_FALSE(rules(ErrorMessage, "console"));
  EXPECT_TRUE(rules.rules().empty());
  EXPECT_EQ(rules.max_level(), NoMessage);
  rules.reset();
  EXPECT_TRUE(rules(InfoMessage, "console"));
}

TEST(LogRuleSet, AnyRuleMayPass) {
  LogRuleSet rules;
  rules.clear();
  rules.add_rule(InfoMessage, "thread");
  rules.add_rule(EveryMessage, "cache");
  rules.add_rule(DebugMessage, "stereo*");
  EXPECT_TRUE(rules(InfoMessage, "thread"));
  EXPECT_FALSE(rules(DebugMessage, "thread"));
  EXPECT_TRUE(rules(VerboseDebugMessage, "cache"));
  EXPECT_TRUE(rules(EveryMessage, "cache"));
  EXPECT_TRUE(rules(DebugMessage, "stereo"));
  EXPECT_TRUE(rules(DebugMessage, "stereo.correlate"));
  EXPECT_FALSE(rules(VerboseDebugMessage, "stereo.correlate"));
  EXPECT_FALSE(rules(ErrorMessage, "ster"));
  EXPECT_FALSE(rules(ErrorMessage, "fileio"));
  EXPECT_EQ(rules.max_level(), EveryMessage);
}

TEST(LogRuleSet, CopiesAreIndependent) {
  LogRuleSet a;
  a.add_rule(DebugMessage, "x");
  LogRuleSet b = a;
  a.clear();
  EXPECT_TRUE(b(DebugMessage, "x"));
  EXPECT_FALSE(a(DebugMessage, "x"));
}

TEST(LogNamespace, Globs) {
  EXPECT_TRUE(log_namespace_matches("*", ""));
  EXPECT_TRUE(log_namespace_matches("*", "cache"));
  EXPECT_TRUE(log_namespace_matches("cache", "cache"));
  EXPECT_FALSE(log_namespace_matches("cache", "cache2"));
  EXPECT_FALSE(log_namespace_matches("cache", "Cache"));
  EXPECT_TRUE(log_namespace_matches("stereo*", "stereo"));
  EXPECT_TRUE(log_namespace_matches("*io", "fileio"));
  EXPECT_FALSE(log_namespace_matches("*io", "fileio.png"));
  EXPECT_TRUE(log_namespace_matches("a*b*c", "aXXbYYbc"));
  EXPECT_FALSE(log_namespace_matches("a*b*c", "aXXbYY"));
  EXPECT_TRUE(log_namespace_matches("th?ead", "thread"));
  EXPECT_FALSE(log_namespace_matches("", "x"));
}

// ---- A Log and its streams ----------------------------------------------------------------

TEST(Log, ConsoleGetsOnlyTheMessage) {
  Log log;
  std::ostringstream console;
  log.set_console_stream(console);
  log(InfoMessage, "thread") << "The default number of threads is " << 8 << ".\n";
  log(ErrorMessage) << "second" << std::endl;
  EXPECT_EQ(console.str(), "The default number of threads is 8.\nsecond\n");
}

TEST(Log, UnwantedMessagesGoNowhere) {
  Log log;
  std::ostringstream console;
  log.set_console_stream(console);
  std::ostream& discarded = log(DebugMessage, "cache");
  EXPECT_TRUE(discarded.bad());
  EXPECT_EQ(discarded.rdbuf(), nullptr);
  discarded << "never " << 42 << "\n";
  EXPECT_FALSE(log.would_log(DebugMessage, "cache"));
  EXPECT_TRUE(log.would_log(InfoMessage, "cache"));
  EXPECT_EQ(console.str(), "");

  log.console_log().rule_set().add_rule(DebugMessage, "cache");
  log(DebugMessage, "cache") << "now\n";
  EXPECT_EQ(console.str(), "now\n");
}

TEST(Log, TextWaitsForTheNewline) {
  Log log;
  std::ostringstream console;
  log.set_console_stream(console);
  log(InfoMessage, "a") << "part one, ";
  EXPECT_EQ(console.str(), "");
  log(InfoMessage, "a") << "part two" << std::flush;  // same kind: the same line
  EXPECT_EQ(console.str(), "");
  log(InfoMessage, "a") << "\nnext\nlast";
  EXPECT_EQ(console.str(), "part one, part two\nnext\n");
  log.flush();
  EXPECT_EQ(console.str(), "part one, part two\nnext\nlast\n");
}

TEST(Log, AnotherKindOfMessageEndsThePendingLine) {
  Log log;
  TempLogFile file;
  auto instance = std::make_shared<LogInstance>(file.path.string());
  log.add(instance);
  log.console_log().rule_set().clear();
  log(InfoMessage, "first") << "unfinished";
  log(WarningMessage, "second") << "complete\n";
  log(InfoMessage, "first") << "level " << 1;
  log(WarningMessage, "first") << "level 2\n";
  auto lines = read_lines(file.path);
  ASSERT_EQ(lines.size(), 4u);
  std::smatch m;
  std::vector<std::pair<std::string, std::string>> expected{
      {"first", "unfinished"}, {"second", "complete"}, {"first", "level 1"}, {"first", "level 2"}};
  for (std::size_t i = 0; i < lines.size(); ++i) {
    ASSERT_TRUE(std::regex_match(lines[i], m, line_format)) << lines[i];
    EXPECT_EQ(m[8].str(), expected[i].first);
    EXPECT_EQ(m[9].str(), expected[i].second);
  }
}

TEST(Log, FileLinesCarryTheInfostamp) {
  Log log;
  std::ostringstream console;
  log.set_console_stream(console);
  TempLogFile file;
  auto instance = std::make_shared<LogInstance>(file.path.string());
  EXPECT_TRUE(instance->prepend_infostamp());
  EXPECT_EQ(instance->filename(), file.path.string());
  log.add(instance);
  log(InfoMessage, "thread") << "The message\n";
  auto lines = read_lines(file.path);
  ASSERT_EQ(lines.size(), 1u);
  std::smatch m;
  ASSERT_TRUE(std::regex_match(lines[0], m, line_format)) << lines[0];
  int year = std::stoi(m[1].str());
  EXPECT_GE(year, 2024);
  EXPECT_LE(std::stoi(m[3].str()), 31);
  EXPECT_LE(std::stoi(m[4].str()), 23);
  EXPECT_EQ(m[7].str(), std::to_string(Thread::id()));
  EXPECT_EQ(m[8].str(), "thread");
  EXPECT_EQ(m[9].str(), "The message");
  EXPECT_EQ(console.str(), "The message\n");
}

TEST(Log, FilesAreAppendedTo) {
  TempLogFile file;
  { std::ofstream(file.path) << "old line\n"; }
  Log log;
  log.add(std::make_shared<LogInstance>(file.path.string(), false));
  std::ostringstream console;
  log.set_console_stream(console);
  log(InfoMessage, "x") << "new line\n";
  EXPECT_EQ(read_lines(file.path), (std::vector<std::string>{"old line", "new line"}));
}

TEST(Log, StreamInstancesAndTheirRules) {
  Log log;
  std::ostringstream console, debug_stream;
  log.set_console_stream(console);
  auto debug = std::make_shared<LogInstance>(debug_stream);
  EXPECT_FALSE(debug->prepend_infostamp());
  debug->rule_set().clear();
  debug->rule_set().add_rule(DebugMessage, "cache");
  log.add(debug);
  log.add(debug);  // no duplicate
  EXPECT_EQ(log.instances().size(), 1u);

  log(DebugMessage, "cache") << "evicted\n";
  log(InfoMessage, "thread") << "hello\n";
  EXPECT_EQ(debug_stream.str(), "evicted\n");
  EXPECT_EQ(console.str(), "hello\n");

  log.remove(debug);
  log(DebugMessage, "cache") << "gone\n";
  EXPECT_EQ(debug_stream.str(), "evicted\n");

  log.add(debug);
  log.console_log().rule_set().clear();
  log.clear();  // drops the instance, resets the console rules
  EXPECT_TRUE(log.instances().empty());
  log(InfoMessage, "thread") << "back\n";
  EXPECT_EQ(console.str(), "hello\nback\n");
  EXPECT_THROW(log.add(nullptr), ArgumentErr);
}

TEST(Log, FormattingDoesNotLeakIntoTheNextMessage) {
  Log log;
  std::ostringstream console;
  log.set_console_stream(console);
  log(InfoMessage) << std::hex << 255 << "\n";
  log(InfoMessage) << 255 << "\n";
  EXPECT_EQ(console.str(), "ff\n255\n");
}

TEST(Log, UnopenableFileIsAnIOErrNamingIt) {
  std::string bad = "/nonexistent-vw-dir/sub/log.txt";
  try {
    LogInstance instance(bad);
    FAIL() << "no exception";
  } catch (IOErr const& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  EXPECT_EQ(LogInstance::try_open(bad), nullptr);
}

// ---- Several threads ------------------------------------------------------------------------

TEST(LogConcurrency, LinesOfThreadsNeverInterleave) {
  constexpr int threads = 8, lines_per_thread = 2000;
  Log log;
  std::ostringstream console;
  log.set_console_stream(console);
  log.console_log().rule_set().clear();
  TempLogFile file;
  log.add(std::make_shared<LogInstance>(file.path.string()));

  std::latch start(threads);
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t)
    workers.emplace_back([&, t] {
      start.arrive_and_wait();
      for (int i = 0; i < lines_per_thread; ++i) {
        // Piecewise, over several vw_out calls of the same kind.
        log(InfoMessage, "worker") << "thread " << t << " line ";
        log(InfoMessage, "worker") << i << " of";
        log(InfoMessage, "worker") << ' ' << lines_per_thread << " end" << (i % 2 ? "\n" : "") ;
        if (i % 2 == 0) log(InfoMessage, "worker") << std::endl;
      }
    });
  for (auto& w : workers) w.join();

  auto lines = read_lines(file.path);
  ASSERT_EQ(lines.size(), std::size_t(threads * lines_per_thread));
  std::regex const message(R"(thread (\d+) line (\d+) of 2000 end)");
  std::map<int, int> next;           // thread -> next expected line
  std::map<int, std::string> ids;    // thread -> its {id}
  std::smatch m, mm;
  for (auto const& line : lines) {
    ASSERT_TRUE(std::regex_match(line, m, line_format)) << line;
    ASSERT_EQ(m[8].str(), "worker");
    std::string text = m[9].str();
    ASSERT_TRUE(std::regex_match(text, mm, message)) << line;
    int t = std::stoi(mm[1].str()), i = std::stoi(mm[2].str());
    ASSERT_EQ(i, next[t]) << line;  // in order, none missing, none doubled
    ++next[t];
    auto [it, fresh] = ids.emplace(t, m[7].str());
    ASSERT_EQ(it->second, m[7].str()) << "thread ids must be stable";
  }
  ASSERT_EQ(next.size(), std::size_t(threads));
  for (auto const& [t, count] : next) EXPECT_EQ(count, lines_per_thread) << "thread " << t;
  EXPECT_EQ(console.str(), "");
}

TEST(LogConcurrency, PendingTextIsFlushedWhenTheThreadEnds) {
  Log log;
  std::ostringstream console;
  log.set_console_stream(console);
  std::thread([&] { log(InfoMessage, "worker") << "unfinished " << 7; }).join();
  EXPECT_EQ(console.str(), "unfinished 7\n");

  // Several threads, each ending with a partial line.
  std::vector<std::thread> workers;
  for (int t = 0; t < 4; ++t)
    workers.emplace_back([&, t] { log(InfoMessage, "w") << "done\npartial " << t; });
  for (auto& w : workers) w.join();
  std::string text = console.str();
  for (int t = 0; t < 4; ++t) EXPECT_NE(text.find("partial " + std::to_string(t) + "\n"), std::string::npos);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 1 + 8);
}

// ---- The system log and the configuration file ---------------------------------------------

namespace {

/// Points the system log at a temporary configuration file and captures its console; puts
/// everything back afterwards.
class SystemLogFixture : public ::testing::Test {
protected:
  void SetUp() override {
    m_saved_config = vw_settings().config_file();
    system_log().set_console_stream(m_console);
  }
  void TearDown() override {
    vw_settings().set_config_file(m_saved_config);
    vw_settings().set_config_check_interval(Settings::default_config_check_interval);
    system_log().would_log(InfoMessage, "console");  // applies the forced reload now
    system_log().clear();
    system_log().set_console_stream(std::cout);
    std::filesystem::remove(m_config);
  }
  void write_config(std::string const& text) { std::ofstream(m_config, std::ios::trunc) << text; }
  std::string console() const { return m_console.str(); }

  std::filesystem::path m_config = temp_path("config.vwrc");
  std::ostringstream m_console;
  std::string m_saved_config;
};

using LogConfig = SystemLogFixture;
using LogConfigConcurrency = SystemLogFixture;

} // namespace

TEST_F(LogConfig, FollowsTheConfigurationFile) {
  TempLogFile file("from-config.log");
  write_config("[logfile console]\n20 = alpha\n");
  vw_settings().set_config_check_interval(0ms);
  vw_settings().set_config_file(m_config.string());

  vw_out(InfoMessage, "alpha") << "a1\n";
  vw_out(InfoMessage, "beta") << "b1\n";
  EXPECT_EQ(console(), "a1\n");
  EXPECT_TRUE(system_log().instances().empty());

  // Another size, so the change is seen even within one mtime tick.
  write_config("[logfile console]\n" "DebugMessage = beta\n\n"
               "[logfile " + file.path.string() + "]\n" "* = *\n");
  vw_out(DebugMessage, "beta") << "b2\n";
  vw_out(InfoMessage, "alpha") << "a2\n";  // no console rule for alpha any more
  EXPECT_EQ(console(), "a1\nb2\n");
  ASSERT_EQ(system_log().instances().size(), 1u);
  EXPECT_EQ(system_log().instances()[0]->filename(), file.path.string());
  auto lines = read_lines(file.path);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_TRUE(std::regex_match(lines[0], line_format));
  EXPECT_NE(lines[0].find("[ beta ] : b2"), std::string::npos);
  EXPECT_NE(lines[1].find("[ alpha ] : a2"), std::string::npos);

  // Removing the file returns to the defaults: console at InfoMessage, no file streams.
  std::filesystem::remove(m_config);
  vw_out(DebugMessage, "beta") << "b3\n";
  vw_out(InfoMessage, "gamma") << "g1\n";
  EXPECT_EQ(console(), "a1\nb2\ng1\n");
  EXPECT_TRUE(system_log().instances().empty());
}

TEST_F(LogConfig, UnopenableLogFileIsReportedOnce) {
  write_config("[logfile /nonexistent-vw-dir/x.log]\n* = *\n");
  vw_settings().set_config_check_interval(0ms);
  vw_settings().set_config_file(m_config.string());
  vw_out(InfoMessage, "console") << "one\n";
  vw_settings().reload_config();
  vw_out(InfoMessage, "console") << "two\n";
  std::string text = console();
  std::string warning = "Could not open log file \"/nonexistent-vw-dir/x.log\"";
  ASSERT_NE(text.find(warning), std::string::npos) << text;
  EXPECT_EQ(text.find(warning), text.rfind(warning)) << text;
  EXPECT_NE(text.find("one\n"), std::string::npos);
  EXPECT_NE(text.find("two\n"), std::string::npos);
  EXPECT_TRUE(system_log().instances().empty());
}

TEST_F(LogConfig, SettingsComeFromTheSameFile) {
  write_config("[general]\ndefault_num_threads = 6\nsystem_cache_size = 32\n");
  vw_settings().set_config_file(m_config.string());
  EXPECT_EQ(vw_settings().default_num_threads(), 6);
  EXPECT_EQ(Thread::default_num_threads(), 6);
  EXPECT_EQ(vw_settings().system_cache_size(), std::size_t(32) << 20);
}

TEST_F(LogConfigConcurrency, NothingIsLostWhileTheFileIsFirstRead) {
  constexpr int threads = 8, lines_per_thread = 300;
  TempLogFile file("race.log");
  // The default console rules drop DebugMessage: only the file's stream records these lines,
  // so a thread that logged before the streams were built would lose its lines.
  write_config("[logfile " + file.path.string() + "]\nDebugMessage = race\n");
  vw_settings().set_config_check_interval(1h);
  vw_settings().set_config_file(m_config.string());  // read lazily, by the first to log

  std::latch start(threads);
  std::vector<std::thread> workers;
  for (int t = 0; t < threads; ++t)
    workers.emplace_back([&, t] {
      start.arrive_and_wait();
      for (int i = 0; i < lines_per_thread; ++i) vw_out(DebugMessage, "race") << t << ' ' << i << '\n';
    });
  for (auto& w : workers) w.join();
  EXPECT_EQ(read_lines(file.path).size(), std::size_t(threads * lines_per_thread));
  EXPECT_EQ(console(), "");
}
