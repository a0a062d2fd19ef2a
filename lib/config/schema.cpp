#include "config/schema.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "config/units.hpp"
#include "core/error.hpp"

namespace gouge {

std::string format_double(double v) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string escape_control(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte != 0x7f) {
      out += c;
      continue;
    }
    char hex[5];
    std::snprintf(hex, sizeof hex, "\\x%02x", byte);
    out += hex;
  }
  return out;
}

std::string shorten_value(const std::string& text) {
  constexpr std::size_t kMax = 60;
  if (text.size() <= kMax) return escape_control(text);
  return escape_control(text.substr(0, kMax)) + "...(" + std::to_string(text.size()) + " characters)";
}

namespace {

[[noreturn]] void bad_value(const std::string& key, const std::string& text, const std::string& why) {
  throw UsageError("bad value '" + shorten_value(text) + "' for " + key + ": " + why);
}

// The value without a trailing " UNIT" (the key's model unit, as --help and --print-config
// show it): "0.002 t0" reads as 0.002. No other unit is converted.
std::string without_unit(const std::string& text, const std::string& unit) {
  if (unit.empty() || text.size() <= unit.size() || text.compare(text.size() - unit.size(), unit.size(), unit) != 0)
    return text;
  const std::string number = text.substr(0, text.size() - unit.size());
  if (number.back() != ' ') return text;
  return number;
}

double parse_double(const std::string& key, const std::string& text, const std::string& unit) {
  const std::string number = without_unit(text, unit);
  const char* begin = number.c_str();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  const bool converted = end != begin;  // (strtod skips leading blanks, but " " is no number)
  while (*end == ' ') ++end;
  if (!converted || *end != '\0')
    bad_value(key, text, unit.empty() ? "not a number" : "not a number in " + unit + " (model units: the number alone, or followed by " + unit + ")");
  if (!std::isfinite(v)) bad_value(key, text, "must be finite");
  return v;
}

void check_range(const std::string& key, const std::string& text, double v, const Range& r) {
  if (r.min_open ? !(v > r.min) : !(v >= r.min))
    bad_value(key, text, std::string("must be ") + (r.min_open ? "> " : ">= ") + format_double(r.min));
  if (!(v <= r.max)) bad_value(key, text, "must be <= " + format_double(r.max));
}

}  // namespace

void ConfigSchema::add(const std::string& key, double* target, const std::string& help, Range range,
                       bool persistent) {
  push(key, help, persistent,
                      [=, unit = unit_of_key(key)](const std::string& t) {
                        const double v = parse_double(key, t, unit);
                        check_range(key, t, v, range);
                        *target = v;
                      },
                      [=] { return format_double(*target); });
}

void ConfigSchema::add(const std::string& key, long* target, const std::string& help, Range range,
                       bool persistent) {
  push(key, help, persistent,
                      [=](const std::string& t) {
                        char* end = nullptr;
                        const long v = std::strtol(t.c_str(), &end, 10);
                        const bool converted = end != t.c_str();
                        while (*end == ' ') ++end;  // trailing blanks, as a number's
                        if (!converted || *end != '\0') bad_value(key, t, "not an integer");
                        check_range(key, t, static_cast<double>(v), range);
                        *target = v;
                      },
                      [=] { return std::to_string(*target); });
}

void ConfigSchema::add(const std::string& key, bool* target, const std::string& help, bool persistent) {
  push(key, help, persistent,
                      [=](const std::string& t) {
                        if (t == "true" || t == "1" || t == "yes" || t == "on")
                          *target = true;
                        else if (t == "false" || t == "0" || t == "no" || t == "off")
                          *target = false;
                        else
                          bad_value(key, t, "expected true or false");
                      },
                      [=] { return std::string(*target ? "true" : "false"); });
}

void ConfigSchema::add(const std::string& key, Vec3* target, const std::string& help, bool persistent) {
  push(key, help, persistent,
                      [=, unit = unit_of_key(key)](const std::string& t) {
                        std::string s = without_unit(t, unit);
                        for (char& c : s)
                          if (c == ',') c = ' ';
                        std::istringstream in(s);
                        std::string a, b, c, extra;
                        if (!(in >> a >> b >> c) || (in >> extra))
                          bad_value(key, t, "expected three numbers 'x,y,z'" + (unit.empty() ? "" : " in " + unit));
                        *target = Vec3(parse_double(key, a, ""), parse_double(key, b, ""), parse_double(key, c, ""));
                      },
                      [=] {
                        return format_double((*target)[0]) + "," + format_double((*target)[1]) + "," +
                               format_double((*target)[2]);
                      });
}

void ConfigSchema::add(const std::string& key, std::string* target, const std::string& help,
                       std::vector<std::string> choices, bool persistent) {
  std::string full_help = help;
  if (!choices.empty()) {
    full_help += " (";
    for (std::size_t k = 0; k < choices.size(); ++k) full_help += (k ? "|" : "") + choices[k];
    full_help += ")";
  }
  push(key, full_help, persistent,
                      [=](const std::string& t) {
                        if (!choices.empty()) {
                          bool ok = false;
                          for (const auto& c : choices) ok = ok || c == t;
                          if (!ok) bad_value(key, t, "not one of the choices");
                        }
                        *target = t;
                      },
                      [=] { return *target; });
}

void ConfigSchema::push(const std::string& key, const std::string& help, bool persistent,
                        std::function<void(const std::string&)> set, std::function<std::string()> get) {
  Entry e;
  e.key = key;
  e.help = help;
  e.persistent = persistent;
  e.set = std::move(set);
  e.get = std::move(get);
  e.unit = unit_of_key(key);
  entries_.push_back(std::move(e));
}

void ConfigSchema::add_rule(std::vector<std::string> keys, std::function<void()> check) {
  rules_.push_back({std::move(keys), std::move(check)});
}

void ConfigSchema::add_input(const std::string& key, std::string* target, const std::string& help,
                             DeriveOutputs companions) {
  add(key, target, help, {}, false);
  entries_.back().role = FileRole::input;
  entries_.back().paths = [target] { return target->empty() ? std::vector<std::string>{} : std::vector<std::string>{*target}; };
  if (companions) entries_.back().derived.push_back(std::move(companions));
}

void ConfigSchema::add_inputs(const std::string& key, std::vector<std::string>* target, const std::string& help,
                              DeriveOutputs companions) {
  add(key, target, help, false);
  entries_.back().role = FileRole::input;
  entries_.back().paths = [target] { return *target; };
  if (companions) entries_.back().derived.push_back(std::move(companions));
}

void ConfigSchema::add_output(const std::string& key, std::string* target, const std::string& help,
                              DeriveOutputs derived) {
  add(key, target, help, {}, false);
  entries_.back().role = FileRole::output;
  entries_.back().paths = [target] { return target->empty() ? std::vector<std::string>{} : std::vector<std::string>{*target}; };
  if (derived) entries_.back().derived.push_back(std::move(derived));
}

void ConfigSchema::add_derived_outputs(const std::string& key, DeriveOutputs derived) {
  for (auto& e : entries_)
    if (e.key == key && e.role == FileRole::output) {
      e.derived.push_back(std::move(derived));
      return;
    }
  throw std::logic_error("add_derived_outputs: no output key " + key);
}

void ConfigSchema::add(const std::string& key, std::vector<std::string>* target, const std::string& help,
                       bool persistent) {
  push(key, help, persistent,
       [=](const std::string& t) {
         // The command line hands the words over one per line; a file gives them on one line.
         const bool lines = t.find('\n') != std::string::npos;
         std::vector<std::string> words;
         std::istringstream in(t);
         for (std::string w; lines ? static_cast<bool>(std::getline(in, w)) : static_cast<bool>(in >> w);)
           if (!w.empty()) words.push_back(w);
         *target = words;
       },
       [=] {
         std::string s;
         for (const auto& w : *target) s += (s.empty() ? "" : " ") + w;
         return s;
       });
  entries_.back().multiple = true;
}

void ConfigSchema::carry(const std::string& section, const std::string& tool) {
  for (auto& e : entries_)
    if (e.key.rfind(section + ".", 0) == 0) e.read_by = tool;
}

const ConfigSchema::Entry* ConfigSchema::find(const std::string& key) const {
  for (const auto& e : entries_)
    if (e.key == key) return &e;
  return nullptr;
}

void ConfigSchema::apply(const std::map<std::string, std::string>& values, const std::string& origin) {
  for (const auto& [key, value] : values) {
    const Entry* e = find(key);
    if (!e) throw UsageError(origin + ": unknown configuration key '" + key + "'");
    e->set(value);
  }
}

std::map<std::string, std::string> ConfigSchema::persistent_values() const {
  std::map<std::string, std::string> out;
  for (const auto& e : entries_)
    if (e.persistent) out[e.key] = e.get();
  return out;
}

std::string ConfigSchema::to_ini(bool config_file) const {
  std::map<std::string, std::vector<const Entry*>> sections;
  for (const auto& e : entries_) {
    const auto dot = e.key.find('.');
    sections[dot == std::string::npos ? "" : e.key.substr(0, dot)].push_back(&e);
  }
  std::ostringstream out;
  for (const auto& [section, list] : sections) {
    if (!section.empty()) out << "[" << section << "]\n";
    for (const Entry* e : list) {
      const std::string name = section.empty() ? e->key : e->key.substr(section.size() + 1);
      out << "# " << e->help << (e->unit.empty() ? "" : " (" + e->unit + ")") << "\n";
      if (config_file && !e->read_by.empty())
        out << "# " << name << " = " << e->get() << "  (read by " << e->read_by << "; taken from the input)\n";
      else if (config_file && e->multiple)
        out << "# " << name << " = " << e->get() << "  (a list: on the command line only, --" << e->key << ")\n";
      else
        out << name << " = " << e->get() << "\n";
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace gouge
