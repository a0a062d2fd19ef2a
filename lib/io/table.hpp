// A results table, declared once and written as CSV or HDF5: each column has a name, a unit
// and its values. CSV: '#' lines (notes, the units of every column, the provenance), a header
// line, one row per line, NaN as an empty field. HDF5: one dataset per column under a group,
// each with its "unit" attribute, the notes as an attribute of the group, and the provenance.
// The format follows the file name (.csv or .h5).
#pragma once
#include <string>
#include <vector>

#include "io/h5.hpp"
#include "io/provenance.hpp"

namespace gouge {

class Table {
 public:
  struct Column {
    std::string name, unit;          // unit "" for a text column
    bool text = false;
    std::vector<double> numbers;
    std::vector<std::string> words;  // text columns
  };

  explicit Table(std::string group) : group_(std::move(group)) {}
  // Every column must have the same number of rows as the first (std::logic_error otherwise).
  void add(std::string name, std::string unit, std::vector<double> values);
  void add_text(std::string name, std::vector<std::string> values);
  void note(std::string line) { notes_.push_back(std::move(line)); }

  std::size_t rows() const { return columns_.empty() ? 0 : columns_.front().text ? columns_.front().words.size() : columns_.front().numbers.size(); }
  const std::vector<Column>& columns() const { return columns_; }
  const std::vector<std::string>& notes() const { return notes_; }

  std::string csv(const Provenance& provenance) const;
  void write_h5(const h5::File& f, const Provenance& provenance) const;

 private:
  void check_rows(std::size_t n) const;
  std::string group_;
  std::vector<Column> columns_;
  std::vector<std::string> notes_;
};

// A UsageError naming the option (`what`) and `path` unless the name ends in one of `endings`
// (".csv", ".h5"): a tool picks the format by the ending, so a wrong one is a mistake, not a
// file of the other format under a misleading name. `kind` says what the file is.
void check_path_ending(const std::string& path, const std::string& what, const std::vector<std::string>& endings,
                       const std::string& kind);
// check_path_ending for a table: .csv or .h5.
void check_table_path(const std::string& path, const std::string& what);
// Writes the table to `path` atomically, CSV or HDF5 by its ending.
void write_table(const std::string& path, const Table& table, const Provenance& provenance);
// The bytes write_table would write (for PendingOutputs, several files published together).
std::string table_bytes(const std::string& path, const Table& table, const Provenance& provenance);

// One column's values from rows: column_of(rows, [](const Row& r) { return r.x; }).
template <class Row, class Get>
auto column_of(const std::vector<Row>& rows, Get get) {
  std::vector<decltype(get(rows.front()))> out;
  out.reserve(rows.size());
  for (const Row& r : rows) out.push_back(get(r));
  return out;
}

}  // namespace gouge
