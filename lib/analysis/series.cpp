#include "analysis/series.hpp"

#include <cmath>

#include "config/units.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"

namespace gouge {

namespace {

// The unit a file gives an observable; a missing or unreadable one is no unit (the values
// themselves are checked when they are read).
std::string unit_of(const h5::File& f, const std::string& name) {
  const std::string value = "/observables/" + name + "/value";
  try {
    return h5::exists(f, value) && h5::has_attr(f, value, "unit") ? h5::attr_text(f, value, "unit") : "";
  } catch (const Error&) {
    return "";
  }
}

}  // namespace

TimeSeries::TimeSeries(const std::vector<SeriesColumn>& declared) : columns(declared.size()) {
  for (const auto& c : declared) {
    names.push_back(c.name);
    units.push_back(c.unit);
  }
}

void TimeSeries::add(std::int64_t s, double t, const std::vector<double>& values) {
  step.push_back(s);
  time.push_back(t);
  for (std::size_t c = 0; c < columns.size(); ++c) columns[c].push_back(values.at(c));
}

bool TimeSeries::has_column(const std::string& name) const {
  for (const auto& n : names)
    if (n == name) return true;
  return false;
}

const std::vector<double>& TimeSeries::column(const std::string& name) const {
  for (std::size_t c = 0; c < names.size(); ++c)
    if (names[c] == name) return columns[c];
  throw Error("time series has no column '" + name + "'");
}

void TimeSeries::truncate(std::size_t n) {
  step.resize(n);
  time.resize(n);
  for (auto& c : columns) c.resize(n);
}

void TimeSeries::take_rows_of(const TimeSeries& stored, const std::string& path) {
  step = stored.step;
  time = stored.time;
  for (std::size_t c = 0; c < names.size(); ++c) {
    if (!stored.has_column(names[c])) throw Error(path + ": the stored series has no column '" + names[c] + "'");
    columns[c] = stored.column(names[c]);
  }
}

void TimeSeries::write(const std::string& path, const Provenance& provenance,
                       const std::function<void(const h5::File&)>& extra) const {
  PendingOutputs out;
  add_to(out, path, provenance, extra);
  out.publish();
}

void TimeSeries::add_to(PendingOutputs& out, const std::string& path, const Provenance& provenance,
                        const std::function<void(const h5::File&)>& extra) const {
  out.add(path, h5_image(path, [&](const h5::File& f) {
            write_h5md_header(f, provenance);
            write_observables(f);
            provenance.write(f);
            if (extra) extra(f);
          }));
}

void TimeSeries::write_observables(const h5::File& f) const {
  const hsize_t n = rows();
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string g = "/observables/" + names[c];
    h5::write(f, g + "/step", step, {{n}});
    h5::write(f, g + "/time", time, {{n}});
    h5::write(f, g + "/value", columns[c], {{n}});
    h5::set_unit(f, g + "/time", units::symbol::kTime);  // H5MD unit attributes
    // A dimensionless quantity (mu, a fraction, a count) carries the H5MD unit "1" (a numeric
    // factor is a valid H5MD unit string), so that every value says what it is.
    h5::set_unit(f, g + "/value", c < units.size() && !units[c].empty() ? units[c] : std::string("1"));
  }
}

TimeSeries TimeSeries::read(const std::string& path) {
  h5::File f = h5::File::open_read(path);
  return read_observables(f, path);
}

namespace {
// Equal sample for sample, NaN included (a damaged time is reported by the caller's checks).
bool same_clock(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (!(a[k] == b[k]) && !(std::isnan(a[k]) && std::isnan(b[k]))) return false;
  return true;
}
}  // namespace

TimeSeries TimeSeries::read_observables(const h5::File& f, const std::string& path) {
  if (!h5::exists(f, "/observables")) throw Error(path + ": no /observables group (not a time series)");
  std::vector<SeriesColumn> stored;
  for (const auto& name : h5::member_names(f, "/observables")) stored.push_back({name, unit_of(f, name), ""});
  TimeSeries ts(stored);
  if (ts.names.empty()) throw Error(path + ": /observables is empty");
  for (std::size_t c = 0; c < ts.names.size(); ++c) {
    const std::string g = "/observables/" + ts.names[c];
    ts.columns[c] = h5::read_doubles(f, g + "/value", {0});
    if (c > 0 && ts.columns[c].size() != ts.time.size())
      throw Error(path + ": observable " + ts.names[c] + " has a different length");
    // Every observable keeps its own time and step (H5MD); the table has one clock, so each
    // must equal the first's: a reader of mu must not be handed another column's time.
    std::vector<double> time = h5::read_doubles(f, g + "/time", {ts.columns[c].size()});
    std::vector<std::int64_t> step = h5::read_ints(f, g + "/step", {ts.columns[c].size()});
    if (c == 0) {
      ts.time = std::move(time);
      ts.step = std::move(step);
    } else if (!same_clock(time, ts.time) || step != ts.step) {
      throw Error(path + ": observable " + ts.names[c] + " has another time or step than " + ts.names[0]);
    }
  }
  return ts;
}

}  // namespace gouge
