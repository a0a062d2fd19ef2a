#include "io/table.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "config/schema.hpp"
#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/text_file.hpp"

namespace gouge {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

// A CSV field: quoted when it holds a comma, a quote or a line break (RFC 4180).
std::string csv_field(const std::string& w) {
  if (w.find_first_of(",\"\n") == std::string::npos) return w;
  std::string q = "\"";
  for (char c : w) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

void Table::check_rows(std::size_t n) const {
  if (!columns_.empty() && n != rows())
    throw std::logic_error("Table " + group_ + ": a column of " + std::to_string(n) + " rows in a table of " +
                           std::to_string(rows()));
}

void Table::add(std::string name, std::string unit, std::vector<double> values) {
  check_rows(values.size());
  Column c;
  c.name = std::move(name);
  c.unit = std::move(unit);
  c.numbers = std::move(values);
  columns_.push_back(std::move(c));
}

void Table::add_text(std::string name, std::vector<std::string> values) {
  check_rows(values.size());
  Column c;
  c.name = std::move(name);
  c.text = true;
  c.words = std::move(values);
  columns_.push_back(std::move(c));
}

std::string Table::csv(const Provenance& provenance) const {
  std::ostringstream out;
  for (const auto& n : notes_) out << "# " << n << "\n";
  out << "# units:";
  for (const Column& c : columns_) out << " " << c.name << " [" << (c.text ? "text" : c.unit) << "];";
  out << "\n";
  std::istringstream prov(provenance.text());
  for (std::string line; std::getline(prov, line);) out << "# " << line << "\n";
  for (std::size_t k = 0; k < columns_.size(); ++k) out << (k ? "," : "") << columns_[k].name;
  out << "\n";
  for (std::size_t r = 0; r < rows(); ++r) {
    for (std::size_t k = 0; k < columns_.size(); ++k) {
      const Column& c = columns_[k];
      if (k) out << ",";
      if (c.text)
        out << csv_field(c.words[r]);
      else if (std::isfinite(c.numbers[r]))
        out << format_double(c.numbers[r]);
    }
    out << "\n";
  }
  return out.str();
}

void Table::write_h5(const h5::File& f, const Provenance& provenance) const {
  write_h5md_header(f, provenance);
  h5::create_group(f, group_);
  const h5::Shape shape{{static_cast<hsize_t>(rows())}};
  std::vector<std::string> order;
  for (const Column& c : columns_) {
    const std::string path = group_ + "/" + c.name;
    order.push_back(c.name);
    if (c.text) {
      h5::write_strings(f, path, c.words);
    } else {
      h5::write(f, path, c.numbers, shape);
      h5::set_unit(f, path, c.unit);
    }
  }
  h5::set_attr(f, group_, "columns", order);
  h5::set_attr(f, group_, "notes", notes_);
  provenance.write(f);
}

void check_path_ending(const std::string& path, const std::string& what, const std::vector<std::string>& endings,
                       const std::string& kind) {
  std::string listed;
  for (std::size_t k = 0; k < endings.size(); ++k) {
    if (ends_with(path, endings[k])) return;
    listed += (k == 0 ? "" : k + 1 == endings.size() ? " or " : ", ") + endings[k];
  }
  throw UsageError(what + " " + path + ": " + kind + " is written as " + listed);
}

void check_table_path(const std::string& path, const std::string& what) {
  check_path_ending(path, what, {".csv", ".h5"}, "a table");
}

std::string table_bytes(const std::string& path, const Table& table, const Provenance& provenance) {
  check_table_path(path, "table");
  if (ends_with(path, ".csv")) return table.csv(provenance);
  return h5_image(path, [&](const h5::File& f) { table.write_h5(f, provenance); });
}

void write_table(const std::string& path, const Table& table, const Provenance& provenance) {
  check_table_path(path, "table");
  if (ends_with(path, ".csv"))
    write_text_file(path, table.csv(provenance));
  else
    write_atomically(path, [&](const h5::File& f) { table.write_h5(f, provenance); });
}

}  // namespace gouge
