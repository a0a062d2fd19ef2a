// The one command-line front-end every tool shares: --help, --version, --config FILE.ini,
// dotted keys on the command line (command line over file over input checkpoint over
// defaults), --print-config, --quiet, and the mapping of failures to exit statuses.
#pragma once
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "cli/file_guard.hpp"
#include "config/schema.hpp"
#include "io/provenance.hpp"

namespace gouge {

class Invocation {
 public:
  Invocation(std::string tool, ConfigSchema& schema, std::vector<std::string> argv,
             std::map<std::string, std::string> explicit_values, bool quiet, bool print_config,
             std::string config_path = "");

  // The file check (lib/cli/file_guard.hpp) on every input and output the schema declares,
  // --config included, plus `extra_outputs` (names a tool learns only after reading its input).
  // Frontend::main runs it before the tool's body; a tool calls it again for late names.
  void check_files(const std::vector<FileUse>& extra_outputs = {}) const;

  // Applies the configuration stored in an input file, then the user's explicit values again,
  // so that the command line and --config win over the checkpoint.
  void apply_base(const std::map<std::string, std::string>& stored, const std::string& origin);
  // The same for a file another tool wrote: stored keys this tool does not have are ignored.
  void apply_base_known(const std::map<std::string, std::string>& stored, const std::string& origin);
  // The rules between keys (ConfigSchema::add_rule) on the command line and --config alone, for
  // a tool that reads no stored configuration (pack): apply_base runs them for the others.
  void check_rules() const;
  // With --print-config: prints the effective configuration as a --config file of this tool
  // (ConfigSchema::to_ini(true)) and returns true (tool stops).
  bool stop_after_print_config() const;
  bool quiet() const { return quiet_; }
  bool given(const std::string& key) const { return explicit_.count(key) > 0; }
  std::string command_line() const;
  Provenance provenance() const;  // tool, version, command line, effective configuration

 private:
  std::string tool_;
  ConfigSchema& schema_;
  std::vector<std::string> argv_;
  std::map<std::string, std::string> explicit_;
  bool quiet_, print_config_;
  std::string config_path_;
};

// The key = value pairs of INI text (as stored in a file's provenance), keys "section.key";
// origin names the text in errors.
std::map<std::string, std::string> parse_ini_text(const std::string& text, const std::string& origin);

class Frontend {
 public:
  // summary: one paragraph saying what the tool reads and writes (shown by --help).
  Frontend(std::string tool, std::string summary);
  ConfigSchema& schema() { return schema_; }
  // One bare word on the command line stands for this key (bin/inspect FILE); any other bare
  // word stays a usage error.
  void positional(const std::string& key) { positional_key_ = key; }
  // A switch without a value (--json), not a configuration key: absent false, given true.
  void add_flag(const std::string& name, bool* target, const std::string& help) { flags_.push_back({name, target, help}); }
  // Parses argv, checks the files (Invocation::check_files), then runs body; returns the exit
  // status (0 ok, 2 usage, 3 refused result, 1 other failure, also when stdout could not be
  // written, 128 + N after signal N).
  int main(int argc, char** argv, const std::function<void(Invocation&)>& body);
  // The same without signal handlers, letting every exception out instead of mapping it to a
  // status, so that a fuzz target can tell gouge errors from the rest. 0 after --help/--version.
  int run(int argc, char** argv, const std::function<void(Invocation&)>& body);

 private:
  std::string tool_, summary_, positional_key_;
  ConfigSchema schema_;
  struct Flag {
    std::string name;
    bool* target;
    std::string help;
  };
  std::vector<Flag> flags_;
  int dispatch(int argc, char** argv, const std::function<void(Invocation&)>& body);
  bool rethrow_ = false;  // set by run()
};

}  // namespace gouge
