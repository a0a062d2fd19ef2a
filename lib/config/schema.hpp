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

class ConfigSchema {
 public:
  struct Entry {
    std::string key, help;
    bool persistent;  // stored with the simulation state (physics), not a per-run option
    std::function<void(const std::string&)> set;  // throws UsageError naming key and value
    std::function<std::string()> get;
    bool multiple = false;  // a list: several values after one option (files, say)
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

  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* find(const std::string& key) const;
  // Applies key=value pairs; an unknown key is a UsageError naming `origin`.
  void apply(const std::map<std::string, std::string>& values, const std::string& origin);
  std::map<std::string, std::string> persistent_values() const;
  // INI text of every key with its current value, grouped by section.
  std::string to_ini() const;

 private:
  std::vector<Entry> entries_;
};

// Number formatting that round-trips a double exactly (17 significant digits when needed).
std::string format_double(double v);

}  // namespace gouge
