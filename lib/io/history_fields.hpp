// The checkpoint's per-contact history: one dataset per field the law's parts declare
// (H::for_each_field, contact/history.hpp), <group>/<field name>, one row per contact in the
// records' order. For the shipped laws these are /gouge/contacts/spring and sliding (and the
// same under /gouge/wall_contacts), the layout of schema version 1, so files written before
// the history was declared by the law read unchanged.
#pragma once
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "config/units.hpp"
#include "contact/history.hpp"
#include "core/types.hpp"
#include "io/h5.hpp"

namespace gouge {

// Errors name the file, the dataset and the element (io/checkpoint.cpp).
void require_finite(const h5::File& f, const std::string& path, const std::vector<double>& v);
void require_flags(const h5::File& f, const std::string& path, const std::vector<std::int64_t>& v);

namespace detail {
template <class T>
constexpr hsize_t history_columns() {
  if constexpr (std::is_same_v<T, Vec3>) {
    return 3;
  } else {
    static_assert(std::is_same_v<T, double> || std::is_same_v<T, std::uint8_t>,
                  "a history field is a Vec3, a double or a byte flag");
    return 1;
  }
}
// One field's values over the records: a Vec3's components side by side, a flag as 0 or 1.
struct HistoryColumn {
  std::vector<double> values;
  std::vector<std::int64_t> flags;
};
}  // namespace detail

// Writes the records' fields as <group>/<field> datasets.
template <class H>
void write_history(const h5::File& f, const std::string& group, const std::vector<H>& records) {
  // One column per declared field, filled record by record.
  const H prototype{};
  std::vector<detail::HistoryColumn> columns;
  H::for_each_field(prototype, [&](const HistoryField&, const auto&) { columns.emplace_back(); });
  for (const H& h : records) {
    std::size_t n = 0;
    H::for_each_field(h, [&](const HistoryField&, const auto& member) {
      using T = std::decay_t<decltype(member)>;
      detail::HistoryColumn& column = columns[n++];
      if constexpr (std::is_same_v<T, Vec3>)
        for (int a = 0; a < 3; ++a) column.values.push_back(member[a]);
      else if constexpr (std::is_same_v<T, double>)
        column.values.push_back(member);
      else
        column.flags.push_back(member ? 1 : 0);
    });
  }
  const hsize_t c = records.size();
  std::size_t n = 0;
  H::for_each_field(prototype, [&](const HistoryField& field, const auto& member) {
    using T = std::decay_t<decltype(member)>;
    const std::string path = group + "/" + field.name;
    const detail::HistoryColumn& column = columns[n++];
    if constexpr (std::is_same_v<T, std::uint8_t>) {
      const std::vector<std::int8_t> bytes(column.flags.begin(), column.flags.end());
      h5::write(f, path, bytes, {{c}});
    } else {
      if (detail::history_columns<T>() == 3)
        h5::write(f, path, column.values, {{c, 3}});
      else
        h5::write(f, path, column.values, {{c}});
      if (field.quantity == HistoryField::Quantity::length) h5::set_unit(f, path, units::symbol::kLength);
    }
  });
}

// Reads c records' fields from <group>/<field> datasets (each must exist, with c rows; values
// finite, flags 0 or 1).
template <class H>
std::vector<H> read_history(const h5::File& f, const std::string& group, hsize_t c) {
  const H prototype{};
  std::vector<detail::HistoryColumn> columns;
  H::for_each_field(prototype, [&](const HistoryField& field, const auto& member) {
    using T = std::decay_t<decltype(member)>;
    const std::string path = group + "/" + field.name;
    detail::HistoryColumn& column = columns.emplace_back();
    if constexpr (std::is_same_v<T, std::uint8_t>) {
      column.flags = h5::read_ints(f, path, {c});
      require_flags(f, path, column.flags);
    } else {
      column.values = h5::read_doubles(f, path, detail::history_columns<T>() == 3 ? std::vector<hsize_t>{c, 3}
                                                                                  : std::vector<hsize_t>{c});
      require_finite(f, path, column.values);
    }
  });
  std::vector<H> records(c);
  for (std::size_t k = 0; k < c; ++k) {
    std::size_t n = 0;
    H::for_each_field(records[k], [&](const HistoryField&, auto& member) {
      using T = std::decay_t<decltype(member)>;
      const detail::HistoryColumn& column = columns[n++];
      if constexpr (std::is_same_v<T, Vec3>)
        member = Vec3(column.values[3 * k], column.values[3 * k + 1], column.values[3 * k + 2]);
      else if constexpr (std::is_same_v<T, double>)
        member = column.values[k];
      else
        member = static_cast<std::uint8_t>(column.flags[k] ? 1 : 0);
    });
  }
  return records;
}

}  // namespace gouge
