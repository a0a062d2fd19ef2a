// A table of named time series, stored as H5MD observables (/observables/NAME/{step,time,value}).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "io/provenance.hpp"

namespace gouge {

struct TimeSeries {
  std::vector<std::string> names;          // column names (besides step and time)
  std::vector<std::int64_t> step;
  std::vector<double> time;
  std::vector<std::vector<double>> columns;  // columns[c][row]

  explicit TimeSeries(std::vector<std::string> column_names = {});
  void add(std::int64_t s, double t, const std::vector<double>& values);
  std::size_t rows() const { return time.size(); }
  const std::vector<double>& column(const std::string& name) const;
  void truncate(std::size_t rows);

  // Atomic; extra writes further groups (slip events, say) into the same file.
  void write(const std::string& path, const Provenance& provenance,
             const std::function<void(const h5::File&)>& extra = {}) const;
  static TimeSeries read(const std::string& path);
  // The /observables groups alone, in an open file (a rolling restart carries the series so far).
  void write_observables(const h5::File& f) const;
  static TimeSeries read_observables(const h5::File& f, const std::string& path);
};

}  // namespace gouge
