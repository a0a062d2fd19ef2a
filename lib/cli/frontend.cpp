#include "cli/frontend.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <boost/program_options.hpp>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <optional>
#include <iostream>
#include <sstream>

#include "cli/signals.hpp"
#include "core/error.hpp"

namespace po = boost::program_options;

namespace {
// libgomp's idle threads spin (GOMP_SPINCOUNT, 300,000 rounds by default) before they sleep; on
// cores shared with other jobs the spinner takes the core its partner needs, and 2 threads ran
// 4x slower than 1. libgomp reads the policy once, while it is loaded, before main: a function
// in the executable's .preinit_array runs before any shared library's initialiser, the one
// place early enough. An explicit OMP_WAIT_POLICY or GOMP_SPINCOUNT from the user wins.
void prefer_passive_waiting(int, char**, char**) {
  if (!std::getenv("OMP_WAIT_POLICY") && !std::getenv("GOMP_SPINCOUNT")) setenv("OMP_WAIT_POLICY", "passive", 0);
}
[[gnu::used, gnu::section(".preinit_array")]] void (*const passive_waiting_at_start)(int, char**, char**) =
    prefer_passive_waiting;
}  // namespace

namespace gouge {

Invocation::Invocation(std::string tool, ConfigSchema& schema, std::vector<std::string> argv,
                       std::map<std::string, std::string> explicit_values, bool quiet, bool print_config,
                       std::string config_path)
    : tool_(std::move(tool)),
      schema_(schema),
      argv_(std::move(argv)),
      explicit_(std::move(explicit_values)),
      quiet_(quiet),
      print_config_(print_config),
      config_path_(std::move(config_path)) {
  schema_.apply(explicit_, "command line");
}

void Invocation::check_files(const std::vector<FileUse>& extra_outputs) const {
  std::vector<FileUse> inputs, outputs;
  if (!config_path_.empty()) inputs.push_back({"--config", config_path_});
  declared_file_uses(schema_, inputs, outputs);
  outputs.insert(outputs.end(), extra_outputs.begin(), extra_outputs.end());
  check_file_uses(inputs, outputs);
}

void Invocation::apply_base(const std::map<std::string, std::string>& stored, const std::string& origin) {
  std::map<std::string, std::string> known;
  for (const auto& [key, value] : stored) {
    const auto* entry = schema_.find(key);
    if (!entry) throw Error(origin + ": unknown configuration key '" + key + "' in /parameters");
    if (entry->persistent) known[key] = value;
  }
  try {
    schema_.apply(known, origin);
  } catch (const UsageError& e) {
    throw Error(origin + ": " + e.what());  // a bad stored value is a bad file, not bad usage
  }
  schema_.apply(explicit_, "command line");
  // A rule broken by stored values alone is the file's fault; with a key of the rule given
  // by the user, it is a usage error.
  for (const auto& rule : schema_.rules()) {
    try {
      rule.check();
    } catch (const UsageError& e) {
      for (const auto& key : rule.keys)
        if (explicit_.count(key)) throw;
      throw Error(origin + ": /parameters: " + e.what());
    }
  }
}

void Invocation::check_rules() const {
  for (const auto& rule : schema_.rules()) rule.check();
}

void Invocation::apply_base_known(const std::map<std::string, std::string>& stored, const std::string& origin) {
  std::map<std::string, std::string> known;
  for (const auto& [key, value] : stored)
    if (schema_.find(key)) known[key] = value;
  apply_base(known, origin);
}

bool Invocation::stop_after_print_config() const {
  if (print_config_) std::cout << schema_.to_ini(true);
  return print_config_;
}

std::string Invocation::command_line() const {
  std::string s;
  for (const auto& a : argv_) {
    if (!s.empty()) s += ' ';
    const bool plain = !a.empty() && a.find_first_of(" \t\"'\\$") == std::string::npos;
    s += plain ? a : "'" + a + "'";
  }
  return s;
}

Provenance Invocation::provenance() const {
  Provenance p;
  p.tool = tool_;
  p.version = version_string();
  p.command_line = command_line();
  p.config_ini = schema_.to_ini();
  return p;
}

std::map<std::string, std::string> parse_ini_text(const std::string& text, const std::string& origin) {
  std::istringstream in(text);
  std::map<std::string, std::string> values;
  try {
    const po::parsed_options parsed = po::parse_config_file(in, po::options_description(), true);
    for (const auto& o : parsed.options)
      if (!o.value.empty()) values[o.string_key] = o.value.front();
  } catch (const po::error& e) {
    throw Error(origin + ": " + e.what());
  }
  return values;
}

namespace {

// A configuration file is a few kilobytes of text; the bound keeps /dev/zero or a wrong file
// from filling the memory, and a directory or a fifo is refused before it is opened.
constexpr long kMaxConfigBytes = 1 << 20;

// The INI parser stops a line at a NUL byte (the rest of it silently lost) and reads UTF-16 as
// bytes, so a file that is not UTF-8 text is refused with one line instead.
void check_utf8_text(const std::string& text, const std::string& path) {
  // UTF-32 LE starts like UTF-16 LE (FF FE), so it is caught here too.
  const std::string marks[] = {"\xFF\xFE", "\xFE\xFF", std::string("\0\0\xFE\xFF", 4)};
  for (const std::string& mark : marks)
    if (text.compare(0, mark.size(), mark) == 0)
      throw UsageError(path + ": not a UTF-8 text file (it starts with a UTF-16 or UTF-32 byte-order mark)");
  const auto nul = text.find('\0');
  if (nul != std::string::npos) {
    const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n');
    throw UsageError(path + ": not a UTF-8 text file (NUL byte at line " + std::to_string(line) + ")");
  }
}

std::string read_config_file(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0)
    throw UsageError(path + ": cannot open configuration file (" + std::strerror(errno) + ")");
  if (!S_ISREG(info.st_mode)) throw UsageError(path + ": the configuration file is not a regular file");
  if (info.st_size > kMaxConfigBytes)
    throw UsageError(path + ": the configuration file is larger than " + std::to_string(kMaxConfigBytes) +
                     " bytes (not an INI file?)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw UsageError(path + ": cannot open configuration file");
  std::string text(static_cast<std::size_t>(kMaxConfigBytes) + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (static_cast<long>(text.size()) > kMaxConfigBytes)
    throw UsageError(path + ": the configuration file is larger than " + std::to_string(kMaxConfigBytes) + " bytes");
  check_utf8_text(text, path);
  // Windows editors start UTF-8 files with a byte-order mark, which the INI parser would take
  // for part of the first line.
  if (text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);
  return text;
}

// One line of at most kMaxMessage characters: a message can quote a value from a file (the
// parser's own messages quote whole lines), whose control characters are shown escaped.
constexpr std::size_t kMaxMessage = 400;
std::string one_line(std::string m) {
  for (char& c : m)
    if (c == '\n' || c == '\r') c = ' ';
  if (m.size() > kMaxMessage) m = m.substr(0, kMaxMessage) + "... (" + std::to_string(m.size()) + " characters)";
  return escape_control(m);
}

// A key another tool reads (ConfigSchema::carry) comes from the input checkpoint; given here,
// it would be ignored by the run and yet recorded in its outputs' /parameters.
void refuse_carried(const ConfigSchema::Entry& e, const std::string& tool, const std::string& where) {
  if (e.read_by.empty()) return;
  const std::string section = e.key.substr(0, e.key.find('.'));
  throw UsageError(where + e.key + ": only " + e.read_by + " reads " + section + ".* keys (" + tool +
                   " takes them from its input checkpoint)");
}

// What the tool printed is its result: a write to stdout that failed (a full disk, a closed
// pipe) must not end in success. Flushes stdout; empty when everything was written. The reason
// is known when this last flush fails; stdio keeps no reason for an earlier failed write.
std::string stdout_failure() {
  errno = 0;
  std::cout.flush();  // synced with stdio (the default): this flushes stdout, printf's lines too
  const bool flushed = std::fflush(stdout) == 0 && !std::cout.bad();
  const int reason = errno;
  if (flushed && !std::ferror(stdout)) return "";
  return std::string("standard output: write failed") + (reason ? std::string(": ") + std::strerror(reason) : "");
}

// The --help line of a key: its default and unit, or what kind of file it names.
std::string describe(const ConfigSchema::Entry& e) {
  if (e.role == FileRole::input) return e.help + " [input file]";
  if (e.role == FileRole::output) return e.help + " [output file]";
  if (!e.read_by.empty()) return e.help + " [read by " + e.read_by + "; taken from the input checkpoint]";
  return e.help + " [" + e.get() + (e.unit.empty() ? "" : " " + e.unit) + "]";
}

}  // namespace

Frontend::Frontend(std::string tool, std::string summary) : tool_(std::move(tool)), summary_(std::move(summary)) {}

int Frontend::run(int argc, char** argv, const std::function<void(Invocation&)>& body) {
  rethrow_ = true;
  return dispatch(argc, argv, body);
}

int Frontend::main(int argc, char** argv, const std::function<void(Invocation&)>& body) {
  // From the start, so that SIGINT/SIGTERM during set-up also end in a clean stop.
  install_stop_handlers();
  const int status = dispatch(argc, argv, body);
  const std::string failure = stdout_failure();
  if (failure.empty()) return status;
  std::cerr << tool_ << ": error: " << failure << "\n";
  return status == 0 ? 1 : status;  // a failure already reported keeps its own status
}

int Frontend::dispatch(int argc, char** argv, const std::function<void(Invocation&)>& body) {
  try {
    po::options_description generic("General options");
    generic.add_options()("help,h", "show this help and exit")("version", "show the version and exit")(
        "config", po::value<std::string>(), "read settings from an INI file ([section] key = value)")(
        "print-config", "print the effective configuration as INI and exit")("quiet,q", "no progress lines and no commentary on what is run or written (results and errors are still printed)");
    for (const auto& f : flags_) generic.add_options()(f.name.c_str(), f.help.c_str());
    po::options_description settings("Settings (also valid in --config files as [section] key = value)");
    for (const auto& e : schema_.entries()) {
      if (e.multiple)
        settings.add_options()(e.key.c_str(), po::value<std::vector<std::string>>()->multitoken(),
                               describe(e).c_str());
      else
        settings.add_options()(e.key.c_str(), po::value<std::string>(), describe(e).c_str());
    }
    po::options_description all;
    all.add(generic).add(settings);

    po::variables_map cli;
    std::optional<std::string> bare_word;
    try {
      // No guessing: an abbreviation (--dur) that means --duration today would silently mean
      // another option once one with the same prefix is added.
      const auto style = po::command_line_style::default_style & ~po::command_line_style::allow_guessing;
      const po::parsed_options parsed = po::command_line_parser(argc, argv).options(all).style(style).run();
      // Boost keeps words that belong to no option aside. Except for the one a tool declares
      // (Frontend::positional), each is a mistake: a list written with spaces
      // ("--output.checkpoint_times 0.2, 0.3") or a file name without its option.
      for (const auto& o : parsed.options) {
        if (!o.string_key.empty()) continue;
        const std::string word = o.original_tokens.empty() ? std::string() : o.original_tokens.front();
        if (!positional_key_.empty() && !bare_word) {
          bare_word = word;
          continue;
        }
        throw UsageError("unexpected argument '" + shorten_value(word) +
                         "' (every value follows its --option; lists are written without spaces: 1,2.5)");
      }
      po::store(parsed, cli);
    } catch (const po::error& e) {
      throw UsageError(e.what());
    }
    if (cli.count("help")) {
      std::cout << "Usage: " << tool_ << " [options]" << (positional_key_.empty() ? "" : " [" + positional_key_ + "]")
                << "\n\n" << summary_ << "\n\n" << generic << "\n" << settings;
      return 0;
    }
    if (cli.count("version")) {
      std::cout << tool_ << " (gouge-dem) " << version_string() << "\n";
      return 0;
    }
    for (const auto& f : flags_) *f.target = cli.count(f.name) > 0;
    std::map<std::string, std::string> values;
    for (const auto& e : schema_.entries()) {
      if (!cli.count(e.key)) continue;
      refuse_carried(e, tool_, "--");
      if (!e.multiple) {
        values[e.key] = cli[e.key].as<std::string>();
        continue;
      }
      std::string lines;  // a list's words, one per line (ConfigSchema's list entries split them so)
      for (const auto& w : cli[e.key].as<std::vector<std::string>>()) lines += w + "\n";
      values[e.key] = lines;
    }
    if (bare_word) {
      if (values.count(positional_key_))
        throw UsageError("unexpected argument '" + shorten_value(*bare_word) + "' (--" + positional_key_ + " is given)");
      values[positional_key_] = *bare_word;
    }
    std::string config_path;
    if (cli.count("config")) {
      const std::string path = config_path = cli["config"].as<std::string>();
      std::istringstream in(read_config_file(path));
      po::variables_map file_values;
      try {
        po::store(po::parse_config_file(in, settings, false), file_values);
      } catch (const po::error& e) {
        throw UsageError(path + ": " + e.what());
      }
      for (const auto& e : schema_.entries()) {
        if (!file_values.count(e.key) || values.count(e.key)) continue;
        refuse_carried(e, tool_, path + ": ");
        if (e.multiple) throw UsageError(path + ": list option '" + e.key + "' belongs on the command line");
        const std::string value = file_values[e.key].as<std::string>();
        // Checked here so that a bad value names the file it came from (Invocation sets it again).
        try {
          e.set(value);
        } catch (const UsageError& err) {
          throw UsageError(path + ": " + err.what());
        }
        values[e.key] = value;
      }
    }
    std::vector<std::string> args(argv, argv + argc);
    const bool print_config = cli.count("print-config") > 0;
    Invocation inv(tool_, schema_, args, values, cli.count("quiet") > 0, print_config, config_path);
    if (!print_config) inv.check_files();
    body(inv);
    // A signal that no loop of the tool saw (it came while the last outputs were written, or
    // the tool has none): still not a success, so that make stops.
    if (!rethrow_ && stop_requested()) {
      std::cerr << tool_ << ": stopped by signal " << stop_signal() << " as it finished (its outputs are complete)\n";
      return 128 + stop_signal();
    }
    return 0;
  } catch (const Interrupted& e) {
    if (rethrow_) throw;
    std::cerr << tool_ << ": " << e.what() << "; outputs not written\n";
    return 128 + e.signal;
  } catch (const UsageError& e) {
    if (rethrow_) throw;
    std::cerr << tool_ << ": error: " << one_line(e.what()) << " (see " << tool_ << " --help)\n";
    return 2;
  } catch (const RefusedResult& e) {
    if (rethrow_) throw;
    std::cerr << tool_ << ": error: " << one_line(e.what()) << "\n";
    return 3;
  } catch (const std::bad_alloc&) {
    if (rethrow_) throw;
    std::cerr << tool_ << ": error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    if (rethrow_) throw;
    std::cerr << tool_ << ": error: " << one_line(e.what()) << "\n";
    return 1;
  }
}

}  // namespace gouge
