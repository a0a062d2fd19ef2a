// Typed configuration keys ("contact.mu_static") bound to fields of settings structs; parses
// and prints values so that INI files, command lines and checkpoints share one vocabulary.
#pragma once
#include <functional>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/types.hpp"

namespace gouge {

struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  // true: value must be > min
  static Range positive() { return {0.0, std::numeric_limits<double>::infinity(), true}; }
  static Range non_negative() { return {0.0, std::numeric_limits<double>::infinity(), false}; }
  static Range unit() { return {0.0, 1.0, false}; }
};

// What a string key names, for the check Frontend::main makes before a tool starts
// (lib/cli/file_guard.hpp): a file the tool reads, or one it writes.
enum class FileRole { none, input, output };

// A file a tool writes besides an output, named after it: its XDMF sidecar, a rolling restart,
// or a numbered family ("END.stick[0-9][0-9].h5" with pattern = true: the file name is an
// fnmatch(3) pattern, the directory is literal).
struct DerivedOutput {
  std::string path;
  bool pattern = false;
};
using DeriveOutputs = std::function<std::vector<DerivedOutput>(const std::string& output_path)>;

class ConfigSchema {
 public:
  struct Entry {
    std::string key, help;
    bool persistent;  // stored with the simulation state (physics), not a per-run option
    std::function<void(const std::string&)> set;  // throws UsageError naming key and value
    std::function<std::string()> get;
    bool multiple = false;  // a list: several values after one option (files, say)
    FileRole role = FileRole::none;
    std::vector<DeriveOutputs> derived;  // further files named after this one (an input's companions)
    std::string unit;                    // model unit of the value ("" for none), from config/units
    std::function<std::vector<std::string>()> paths;  // files: the names given (none when empty)
    // The tool that reads the key when it is not this one (scene.* is pack's): this tool only
    // carries the value from its input's /parameters to its outputs, so it cannot be given here.
    std::string read_by;
  };

  void add(const std::string& key, double* target, const std::string& help, Range range = {},
           bool persistent = true);
  void add(const std::string& key, long* target, const std::string& help, Range range = {},
           bool persistent = true);
  void add(const std::string& key, bool* target, const std::string& help, bool persistent = true);
  void add(const std::string& key, Vec3* target, const std::string& help, bool persistent = true);
  // choices empty: any string
  void add(const std::string& key, std::string* target, const std::string& help,
           std::vector<std::string> choices = {}, bool persistent = true);

  // A list of words (file names): `--key a b c` on the command line, `key = a b c` in a file.
  void add(const std::string& key, std::vector<std::string>* target, const std::string& help,
           bool persistent = false);
  // A file the tool reads (never written over by any output of the same command).
  // `companions` names files that belong to it and are protected as it is (a checkpoint's
  // XDMF sidecar: replacing it would leave the checkpoint without its ParaView view).
  void add_input(const std::string& key, std::string* target, const std::string& help,
                 DeriveOutputs companions = {});
  // Several files the tool reads: `--key A.h5 B.h5 ...`.
  void add_inputs(const std::string& key, std::vector<std::string>* target, const std::string& help,
                  DeriveOutputs companions = {});
  // A file the tool writes; `derived` names the files written beside it (evaluated after the
  // command line and --config are applied, so it may read other settings).
  void add_output(const std::string& key, std::string* target, const std::string& help,
                  DeriveOutputs derived = {});
  // More files derived from an output key registered elsewhere (a protocol's checkpoints).
  void add_derived_outputs(const std::string& key, DeriveOutputs derived);

  // A rule between keys (contact.mu_dynamic <= contact.mu_static); `check` throws UsageError.
  // Invocation::apply_base runs the rules once a stored configuration is in place, so that a
  // file breaking one is named as the culprit.
  struct Rule {
    std::vector<std::string> keys;
    std::function<void()> check;
  };
  void add_rule(std::vector<std::string> keys, std::function<void()> check);
  const std::vector<Rule>& rules() const { return rules_; }

  // Marks the keys of `section` ("scene") registered so far as read by `tool` ("pack") alone
  // (Entry::read_by): a tool that registers them only to carry them from its input refuses
  // them on its command line and in --config.
  void carry(const std::string& section, const std::string& tool);

  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* find(const std::string& key) const;
  // Applies key=value pairs; an unknown key is a UsageError naming `origin`.
  void apply(const std::map<std::string, std::string>& values, const std::string& origin);
  std::map<std::string, std::string> persistent_values() const;
  // INI text of every key with its current value, grouped by section. With `config_file`, the
  // keys a --config file cannot hold (lists, keys another tool reads) are comment lines, so
  // that the text is a valid --config file of the same tool (--print-config).
  std::string to_ini(bool config_file = false) const;

 private:
  void push(const std::string& key, const std::string& help, bool persistent,
            std::function<void(const std::string&)> set, std::function<std::string()> get);
  std::vector<Entry> entries_;
  std::vector<Rule> rules_;
};

// A value as error messages quote it: at most 60 characters, longer ones cut with their length
// said (a 10 MB value in an INI file must not become a 10 MB error line), control characters
// escaped (escape_control) so that a value cannot drive the user's terminal.
std::string shorten_value(const std::string& text);
// Control characters (below 0x20, and 0x7f) as \xHH; other bytes, UTF-8 included, as they are.
std::string escape_control(const std::string& text);

// Number formatting that round-trips a double exactly (17 significant digits when needed).
std::string format_double(double v);

}  // namespace gouge
