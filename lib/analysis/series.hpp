// A table of named time series, stored as H5MD observables (/observables/NAME/{step,time,value}).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "io/provenance.hpp"
#include "io/temporary_file.hpp"

namespace gouge {

// One column as its producer declares it: the name of its observable, its H5MD unit ("" for
// a dimensionless column) and how it is computed, in one place (the docs quote `meaning`).
struct SeriesColumn {
  std::string name, unit, meaning;
};

struct TimeSeries {
  std::vector<std::string> names;          // column names (besides step and time)
  std::vector<std::string> units;          // units[c]: the H5MD unit of column c ("" dimensionless)
  std::vector<std::int64_t> step;
  std::vector<double> time;
  std::vector<std::vector<double>> columns;  // columns[c][row]

  explicit TimeSeries(const std::vector<SeriesColumn>& declared = {});
  void add(std::int64_t s, double t, const std::vector<double>& values);
  std::size_t rows() const { return time.size(); }
  const std::vector<double>& column(const std::string& name) const;
  bool has_column(const std::string& name) const;
  void truncate(std::size_t rows);

  // Atomic; extra writes further groups (slip events, say) into the same file.
  void write(const std::string& path, const Provenance& provenance,
             const std::function<void(const h5::File&)>& extra = {}) const;
  // The same file added to a set the caller publishes together (a run's end state and series).
  void add_to(PendingOutputs& out, const std::string& path, const Provenance& provenance,
              const std::function<void(const h5::File&)>& extra = {}) const;
  static TimeSeries read(const std::string& path);
  // The /observables groups alone, in an open file (a rolling restart carries the series so far).
  void write_observables(const h5::File& f) const;
  // Names and units as the file stores them.
  static TimeSeries read_observables(const h5::File& f, const std::string& path);
  // The rows of `stored` (a restart's series so far) under this series' own columns, taken by
  // name: a column the file lacks is an Error naming `path`.
  void take_rows_of(const TimeSeries& stored, const std::string& path);
};

}  // namespace gouge
