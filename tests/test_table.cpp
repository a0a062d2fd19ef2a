// Results tables: the CSV form (notes, units, quoting, NaN as an empty field) and the HDF5
// form read back (one dataset per column with its unit), and refused shapes and names.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.hpp"
#include "io/h5.hpp"
#include "io/table.hpp"

namespace gouge {
namespace {

Table sample() {
  Table t("/results");
  t.note("two runs");
  t.add_text("file", {"a.h5", "b, c.h5"});
  t.add("strain", "1", {1e-6, NAN});
  t.add("time", "t0 (1 s)", {0.1, 2.5});
  return t;
}

TEST(Table, CsvHasNotesUnitsHeaderAndRows) {
  Provenance p;
  p.tool = "test";
  const std::string csv = sample().csv(p);
  std::istringstream in(csv);
  std::vector<std::string> data;
  std::string notes;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("#", 0) == 0)
      notes += line + "\n";
    else
      data.push_back(line);
  }
  EXPECT_NE(notes.find("# two runs"), std::string::npos);
  EXPECT_NE(notes.find("strain [1]; time [t0 (1 s)];"), std::string::npos);
  ASSERT_EQ(data.size(), 3u);
  EXPECT_EQ(data[0], "file,strain,time");
  EXPECT_EQ(data[1], "a.h5,1e-06,0.1") << "the shortest text that reads back as the same double";
  EXPECT_EQ(data[2], "\"b, c.h5\",,2.5") << "a comma is quoted, NaN is empty";
}

TEST(Table, Hdf5HasADatasetPerColumnWithItsUnit) {
  const std::string path = (std::filesystem::temp_directory_path() / "gouge_test_table.h5").string();
  std::filesystem::remove(path);
  write_table(path, sample(), Provenance{});
  const h5::File f = h5::File::open_read(path);
  const std::vector<double> strain = h5::read_doubles(f, "/results/strain", {2});
  EXPECT_EQ(strain[0], 1e-6);
  EXPECT_TRUE(std::isnan(strain[1]));
  EXPECT_EQ(h5::attr_text(f, "/results/time", "unit"), "t0 (1 s)");
  EXPECT_EQ(h5::attr_strings(f, "/results", "columns"), (std::vector<std::string>{"file", "strain", "time"}));
  EXPECT_TRUE(h5::exists(f, "/results/file"));
  std::filesystem::remove(path);
}

TEST(Table, RefusesRaggedColumnsAndUnknownFormats) {
  Table t("/x");
  t.add("a", "1", {1, 2});
  EXPECT_THROW(t.add("b", "1", {1}), std::logic_error);
  EXPECT_THROW(check_table_path("out.txt", "--out"), UsageError);
  EXPECT_NO_THROW(check_table_path("out.csv", "--out"));
}

}  // namespace
}  // namespace gouge
