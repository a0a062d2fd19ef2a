// The configuration front end as a user meets it: an output's ending names its format.
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "io/table.hpp"

using namespace gouge;

TEST(TablePath, TheEndingNamesTheFormat) {
  EXPECT_NO_THROW(check_path_ending("r.h5", "--out", {".h5"}, "the result file"));
  try {
    check_path_ending("r.csv", "--out", {".h5"}, "the result file");
    FAIL() << "r.csv accepted as HDF5";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--out r.csv: the result file is written as .h5");
  }
  try {
    check_table_path("t.txt", "--out");
    FAIL() << "t.txt accepted as a table";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "--out t.txt: a table is written as .csv or .h5");
  }
}

