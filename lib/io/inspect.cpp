#include "io/inspect.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "config/schema.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/file_kind.hpp"

namespace gouge {

namespace {

std::string unit_attr(const h5::File& f, const std::string& path) {
  return h5::has_attr(f, path, "unit") ? h5::attr_text(f, path, "unit") : "";
}

// Every dataset of a group as a column of the same length (the slip-event table).
std::vector<Column> read_table(const h5::File& f, const std::string& group) {
  std::vector<Column> out;
  for (const auto& name : h5::member_names(f, group)) {
    const std::string path = group + "/" + name;
    out.push_back({name, unit_attr(f, path), h5::read_doubles(f, path, {0})});
    if (out.back().values.size() != out.front().values.size())
      throw Error(f.path() + ": " + path + " has a different length from " + group + "/" + out.front().name);
  }
  return out;
}

// The numeric columns of a table group: every 1-D dataset with a unit attribute (text columns,
// file names say, carry none) of the first one's length.
std::vector<Column> read_numeric_columns(const h5::File& f, const std::string& group) {
  std::vector<Column> out;
  for (const auto& name : h5::member_names(f, group)) {
    const std::string path = group + "/" + name;
    if (!h5::has_attr(f, path, "unit") || h5::shape_of(f, path).dims.size() != 1) continue;
    Column c{name, unit_attr(f, path), h5::read_doubles(f, path, {0})};
    if (!out.empty() && c.values.size() != out.front().values.size()) continue;  // (bin edges)
    out.push_back(std::move(c));
  }
  return out;
}

void read_probe_result(const h5::File& f, FileReport& r) {
  for (const auto& name : h5::attr_names(f, "/units"))
    r.quantities.push_back({name, h5::attr_text(f, "/units", name), h5::attr_double(f, "/", name)});
  if (h5::has_attr(f, "/", "warnings")) r.warnings = h5::attr_text(f, "/", "warnings");
}

void read_series(const h5::File& f, FileReport& r) {
  const auto names = h5::member_names(f, "/observables");
  if (names.empty()) throw Error(f.path() + ": /observables is empty");
  for (const auto& name : names) {
    const std::string g = "/observables/" + name;
    Column c{name, unit_attr(f, g + "/value"), h5::read_doubles(f, g + "/value", {0})};
    if (r.series.empty()) {
      r.series_time = h5::read_doubles(f, g + "/time", {c.values.size()});
    } else if (c.values.size() != r.series_time.size()) {
      throw Error(f.path() + ": observable " + name + " has a different length");
    }
    r.series.push_back(std::move(c));
  }
}

// Stored and default values are written by the same formatter; numbers are compared as
// numbers all the same, so that a hand-written "6e7" equals "60000000".
bool same_value(const std::string& a, const std::string& b) {
  if (a == b) return true;
  char *ea = nullptr, *eb = nullptr;
  const double x = std::strtod(a.c_str(), &ea), y = std::strtod(b.c_str(), &eb);
  return !a.empty() && !b.empty() && *ea == '\0' && *eb == '\0' && x == y;
}

void read_checkpoint_part(const std::string& path, const std::map<std::string, std::string>& defaults, FileReport& r) {
  const LoadedCheckpoint c = read_checkpoint(path);
  const Particles& p = c.state.particles;
  r.has_clock = true;
  r.step = c.state.step;
  r.time = c.state.time;
  r.particles = p.size();
  r.contacts = c.state.contacts.size();
  r.bonds = c.state.bonds.size();
  r.walls = c.state.walls.size();
  std::vector<std::size_t> count(p.group_names.size(), 0);
  for (std::size_t k = 0; k < p.size(); ++k) ++count[p.group[k]];
  for (std::size_t g = 0; g < count.size(); ++g) r.groups.push_back({p.group_names[g], count[g]});
  for (int a = 0; a < 3; ++a) {
    r.edges[a] = c.state.box.edges[a];
    r.boundary.push_back(c.state.box.periodic[a] ? "periodic" : "none");
  }
  for (const auto& [key, value] : c.parameters) {
    const auto it = defaults.find(key);
    if (it == defaults.end())
      r.unknown.push_back(key);
    else if (!same_value(value, it->second))
      r.changed[key] = {value, it->second};
  }
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (unsigned char ch : s) {
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += static_cast<char>(ch);
    } else if (ch < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", ch);
      out += buf;
    } else {
      out += static_cast<char>(ch);
    }
  }
  return out + "\"";
}

std::string json_number(double v) { return std::isfinite(v) ? format_double(v) : "null"; }

// The range of the defined values: a series marks undefined samples NaN (mu where the layer
// lost its load); NaN when there are none.
std::pair<double, double> range_of(const std::vector<double>& v) {
  double lo = NAN, hi = NAN;
  for (double x : v) {
    if (std::isnan(x)) continue;
    lo = std::isnan(lo) ? x : std::min(lo, x);
    hi = std::isnan(hi) ? x : std::max(hi, x);
  }
  return {lo, hi};
}

// Columns (of a series or a table) with their units and ranges: one line each as text, or a
// JSON object keyed by name.
void columns_text(std::ostringstream& out, const std::vector<Column>& columns) {
  for (const auto& c : columns) {
    const auto range = range_of(c.values);
    out << "  " << c.name << (c.unit.empty() ? "" : " [" + c.unit + "]") << ": " << format_double(range.first)
        << " .. " << format_double(range.second) << "\n";
  }
}

std::string columns_json(const std::vector<Column>& columns) {
  std::ostringstream o;
  o << "{";
  for (std::size_t k = 0; k < columns.size(); ++k) {
    const auto range = range_of(columns[k].values);
    o << (k ? ", " : "") << "\n    " << json_string(columns[k].name) << ": {\"unit\": " << json_string(columns[k].unit)
      << ", \"min\": " << json_number(range.first) << ", \"max\": " << json_number(range.second) << "}";
  }
  o << "}";
  return o.str();
}

// The tools' text outputs (CSV tables headed by '#' lines, XDMF sidecars) are meant to be read
// as they are: say so instead of "not an HDF5 file".
void refuse_text_outputs(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return;  // open_read names the problem
  char head[6] = {0};
  const std::size_t n = std::fread(head, 1, sizeof head - 1, f);
  std::fclose(f);
  const std::string start(head, n);
  if (start.rfind("<?xml", 0) == 0)
    throw Error(path + ": an XDMF sidecar (text): inspect reads the HDF5 file its DataItems name");
  if (start.rfind("#", 0) == 0)
    throw Error(path + ": a CSV table (text): its '#' header lines give its source's hash and provenance, then the "
                       "columns with their units; inspect reads the tools' HDF5 files");
}

}  // namespace

FileReport inspect_file(const std::string& path, const std::map<std::string, std::string>& defaults) {
  FileReport r;
  r.path = path;
  refuse_text_outputs(path);
  {
    const h5::File f = h5::File::open_read(path);
    const FileKind kind = file_kind(f);
    r.kind = kind_name(kind);
    if (kind == FileKind::network) {
      const std::string g = "/contact_network";
      r.network_contacts = h5::read_doubles(f, g + "/fn", {0}).size();
      r.has_clock = true;
      r.step = h5::attr_int(f, g, "step");
      r.time = h5::attr_double(f, g, "time");
      r.network_groups = h5::has_attr(f, g, "groups") ? h5::attr_text(f, g, "groups") : "";
      r.mean_fn = h5::attr_double(f, g, "mean_fn");
      r.strong_fraction = h5::attr_double(f, g, "strong_fraction");
    } else if (kind == FileKind::checkpoint || kind == FileKind::restart_checkpoint) {
      if (h5::has_attr(f, "/gouge/state", "dt")) r.dt = h5::attr_double(f, "/gouge/state", "dt");
    } else if (kind == FileKind::contact_statistics || kind == FileKind::clock_advance) {
      r.table_group = kind == FileKind::contact_statistics ? "/contact_statistics" : "/clock_advance";
      r.table = read_numeric_columns(f, r.table_group);
    } else if (kind == FileKind::modulus_probe) {
      read_probe_result(f, r);
    } else if (kind == FileKind::unknown) {
      throw Error(path + ": not a file the tools write (no /particles, /observables, /contact_network, "
                         "/contact_statistics, /clock_advance or modulus probe result)");
    }
    if (h5::exists(f, "/observables")) read_series(f, r);
    if (h5::exists(f, "/gouge/slip_events")) r.events = read_table(f, "/gouge/slip_events");
    r.has_provenance = h5::exists(f, "/gouge/provenance");
    if (r.has_provenance) r.provenance = Provenance::read(f);
  }
  if (r.kind == "checkpoint" || r.kind == "restart checkpoint") read_checkpoint_part(path, defaults, r);
  return r;
}

std::string report_text(const FileReport& r) {
  std::ostringstream out;
  out << "file: " << r.path << "\nkind: " << r.kind << "\n";
  if (r.has_clock) out << "step: " << r.step << "\ntime: " << format_double(r.time) << " t0\n";
  if (r.dt > 0) out << "time step: " << format_double(r.dt) << " t0\n";
  if (r.particles) {
    out << "particles: " << r.particles << " (";
    for (std::size_t g = 0; g < r.groups.size(); ++g)
      out << (g ? ", " : "") << r.groups[g].first << " " << r.groups[g].second;
    out << ")\nbox: " << format_double(r.edges[0]) << " x " << format_double(r.edges[1]) << " x "
        << format_double(r.edges[2]) << " L0 (" << r.boundary[0] << ", " << r.boundary[1] << ", " << r.boundary[2]
        << ")\ncontacts: " << r.contacts << ", bonds: " << r.bonds << ", walls: " << r.walls << "\n";
    out << "parameters that differ from the defaults: " << r.changed.size() << "\n";
    for (const auto& [key, v] : r.changed) out << "  " << key << " = " << v.first << " (default " << v.second << ")\n";
    for (const auto& key : r.unknown) out << "  " << key << ": no built-in default (another tool's key)\n";
  }
  if (r.kind == "network")
    out << "network contacts: " << r.network_contacts << " (groups: " << (r.network_groups.empty() ? "all" : r.network_groups)
        << ")\nmean normal force: " << format_double(r.mean_fn) << " M0 L0/t0^2\nstrong fraction: "
        << format_double(r.strong_fraction) << "\n";
  if (!r.series.empty()) {
    const auto t = range_of(r.series_time);
    out << "series: " << r.series_time.size() << " rows, t = " << format_double(t.first) << " .. "
        << format_double(t.second) << " t0\n";
    columns_text(out, r.series);
  }
  if (!r.table_group.empty()) {
    out << "table: " << r.table_group << ", " << (r.table.empty() ? 0 : r.table.front().values.size()) << " rows\n";
    columns_text(out, r.table);
  }
  if (!r.quantities.empty()) {
    out << "quantities:\n";
    for (const auto& q : r.quantities) out << "  " << q.name << " = " << format_double(q.value) << " " << q.unit << "\n";
    out << "warnings: " << (r.warnings.empty() ? "none" : r.warnings) << "\n";
  }
  if (!r.events.empty()) {
    const std::size_t rows = r.events.front().values.size();
    out << "slip events: " << rows << "\n ";
    for (const auto& c : r.events) out << " " << c.name << (c.unit.empty() ? "" : " [" + c.unit + "]");
    out << "\n";  // "-": undefined (the recurrence of the first large slip and of microslips)
    for (std::size_t k = 0; k < rows; ++k) {
      out << " ";
      for (const auto& c : r.events) out << " " << (std::isnan(c.values[k]) ? "-" : format_double(c.values[k]));
      out << "\n";
    }
  }
  if (r.has_provenance) {
    out << "provenance:\n";
    std::istringstream lines(r.provenance.text());
    for (std::string line; std::getline(lines, line);) out << "  " << line << "\n";
  }
  return out.str();
}

std::string report_json(const FileReport& r) {
  std::ostringstream o;
  o << "{\n  \"file\": " << json_string(r.path) << ",\n  \"kind\": " << json_string(r.kind);
  if (r.has_clock) o << ",\n  \"step\": " << r.step << ",\n  \"time\": " << json_number(r.time);
  if (r.dt > 0) o << ",\n  \"dt\": " << json_number(r.dt);
  if (r.particles) {
    o << ",\n  \"particles\": " << r.particles << ",\n  \"groups\": {";
    for (std::size_t g = 0; g < r.groups.size(); ++g)
      o << (g ? ", " : "") << json_string(r.groups[g].first) << ": " << r.groups[g].second;
    o << "},\n  \"box\": {\"edges\": [" << json_number(r.edges[0]) << ", " << json_number(r.edges[1]) << ", "
      << json_number(r.edges[2]) << "], \"boundary\": [" << json_string(r.boundary[0]) << ", "
      << json_string(r.boundary[1]) << ", " << json_string(r.boundary[2]) << "], \"unit\": \"L0\"}";
    o << ",\n  \"contacts\": " << r.contacts << ",\n  \"bonds\": " << r.bonds << ",\n  \"walls\": " << r.walls;
    o << ",\n  \"changed_parameters\": {";
    bool first = true;
    for (const auto& [key, v] : r.changed) {
      o << (first ? "" : ", ") << "\n    " << json_string(key) << ": {\"value\": " << json_string(v.first)
        << ", \"default\": " << json_string(v.second) << "}";
      first = false;
    }
    o << "}";
  }
  if (r.kind == "network")
    o << ",\n  \"network\": {\"contacts\": " << r.network_contacts << ", \"groups\": " << json_string(r.network_groups)
      << ", \"mean_fn\": " << json_number(r.mean_fn) << ", \"strong_fraction\": " << json_number(r.strong_fraction) << "}";
  if (!r.series.empty()) {
    const auto t = range_of(r.series_time);
    o << ",\n  \"series\": {\"rows\": " << r.series_time.size() << ", \"time\": [" << json_number(t.first) << ", "
      << json_number(t.second) << "], \"columns\": " << columns_json(r.series) << "}";
  }
  if (!r.table_group.empty()) {
    o << ",\n  \"table\": {\"group\": " << json_string(r.table_group)
      << ", \"rows\": " << (r.table.empty() ? 0 : r.table.front().values.size())
      << ", \"columns\": " << columns_json(r.table) << "}";
  }
  if (!r.quantities.empty()) {
    o << ",\n  \"quantities\": {";
    for (std::size_t k = 0; k < r.quantities.size(); ++k)
      o << (k ? ", " : "") << "\n    " << json_string(r.quantities[k].name) << ": {\"value\": "
        << json_number(r.quantities[k].value) << ", \"unit\": " << json_string(r.quantities[k].unit) << "}";
    o << "},\n  \"warnings\": " << json_string(r.warnings);
  }
  if (!r.events.empty()) {
    o << ",\n  \"slip_events\": {";
    for (std::size_t k = 0; k < r.events.size(); ++k) {
      o << (k ? ", " : "") << "\n    " << json_string(r.events[k].name) << ": [";
      for (std::size_t i = 0; i < r.events[k].values.size(); ++i) o << (i ? ", " : "") << json_number(r.events[k].values[i]);
      o << "]";
    }
    o << "}";
  }
  if (r.has_provenance) {
    const Provenance& p = r.provenance;
    o << ",\n  \"provenance\": {\"tool\": " << json_string(p.tool) << ", \"version\": " << json_string(p.version)
      << ", \"command_line\": " << json_string(p.command_line) << ", \"seed\": " << json_string(p.seed)
      << ", \"parents\": [";
    for (std::size_t k = 0; k < p.parents.size(); ++k)
      o << (k ? ", " : "") << "{\"path\": " << json_string(p.parents[k].path) << ", \"sha256\": "
        << json_string(p.parents[k].sha256) << ", \"provenance\": " << json_string(p.parents[k].provenance_text) << "}";
    o << "]}";
  }
  o << "\n}\n";
  return o.str();
}

}  // namespace gouge
