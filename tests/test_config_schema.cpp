// The configuration front end as a user meets it: an output's ending names its format,
// --print-config writes a file that --config reads back, keys another tool reads are refused,
// a configuration file that is not UTF-8 text is refused with its line, and quoted values
// cannot carry control characters to the terminal.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include "cli/frontend.hpp"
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

namespace {

// A tool with a plain key, a list and a section it carries for another tool.
struct Keys {
  double mu = 0.5, lx = 10.0;
  std::vector<std::string> files;
  void register_keys(ConfigSchema& s) {
    s.add("contact.mu_static", &mu, "static friction");
    s.add("scene.lx", &lx, "box length");
    s.add("in", &files, "input files");
    s.carry("scene", "pack");
  }
};

// Runs a front end over `words`; returns the UsageError's message ("" when none).
std::string usage_error(std::vector<std::string> words, Keys& keys, std::string* printed = nullptr) {
  Frontend fe("tool", "test");
  keys.register_keys(fe.schema());
  words.insert(words.begin(), "tool");
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  try {
    fe.run(static_cast<int>(argv.size()), argv.data(), [&](Invocation&) {
      if (printed) *printed = fe.schema().to_ini(true);  // what --print-config prints
    });
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

std::string write_file(const std::string& name, const std::string& bytes) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

}  // namespace

TEST(ConfigSchema, PrintedConfigurationHoldsOnlyWhatAConfigFileCan) {
  Keys keys;
  ConfigSchema s;
  keys.register_keys(s);
  keys.files = {"a.h5", "b.h5"};
  const std::string ini = s.to_ini(true);
  EXPECT_NE(ini.find("\nmu_static = 0.5\n"), std::string::npos) << ini;
  EXPECT_NE(ini.find("\n# in = a.h5 b.h5  (a list: on the command line only, --in)\n"), std::string::npos) << ini;
  EXPECT_NE(ini.find("\n# lx = 10  (read by pack; taken from the input)\n"), std::string::npos) << ini;
  // The provenance keeps every value as a key (it is the effective configuration, not a file to edit).
  EXPECT_NE(s.to_ini().find("\nlx = 10\n"), std::string::npos);
}

TEST(ConfigSchema, PrintConfigReadsBackAsConfig) {
  Keys keys;
  std::string printed;
  ASSERT_EQ(usage_error({"--in", "x.h5", "--contact.mu_static", "0.3"}, keys, &printed), "");
  const std::string path = write_file("printed.ini", printed);
  Keys again;
  std::string reprinted;
  EXPECT_EQ(usage_error({"--config", path, "--in", "x.h5"}, again, &reprinted), "");
  EXPECT_EQ(again.mu, 0.3);
  EXPECT_EQ(reprinted, printed);
}

TEST(ConfigSchema, KeysAnotherToolReadsAreRefusedWithItsName) {
  Keys keys;
  EXPECT_EQ(usage_error({"--scene.lx", "99"}, keys),
            "--scene.lx: only pack reads scene.* keys (tool takes them from its input checkpoint)");
  const std::string path = write_file("scene.ini", "[scene]\nlx = 99\n");
  Keys from_file;
  EXPECT_EQ(usage_error({"--config", path}, from_file),
            path + ": scene.lx: only pack reads scene.* keys (tool takes them from its input checkpoint)");
  EXPECT_EQ(from_file.lx, 10.0);
}

TEST(ConfigSchema, ControlCharactersInQuotedValuesAreEscaped) {
  EXPECT_EQ(escape_control("a\x1b[31mb\x7f\tc"), "a\\x1b[31mb\\x7f\\x09c");
  EXPECT_EQ(escape_control("50 \xc2\xb5m"), "50 \xc2\xb5m") << "UTF-8 passes as it is";
  EXPECT_EQ(shorten_value("\x1b[2J"), "\\x1b[2J");
  const std::string shortened = shorten_value(std::string(100, '\x07'));
  EXPECT_EQ(shortened.find('\x07'), std::string::npos);
  EXPECT_NE(shortened.find("(100 characters)"), std::string::npos);
}

TEST(ConfigSchema, AConfigFileThatIsNotUtf8TextIsRefused) {
  Keys keys;
  const std::string nul = write_file("nul.ini", std::string("[contact]\nmu_static = 0.4\0junk\n", 31));
  EXPECT_EQ(usage_error({"--config", nul}, keys), nul + ": not a UTF-8 text file (NUL byte at line 2)");
  EXPECT_EQ(keys.mu, 0.5) << "nothing of the file is applied";
  for (const std::string& bom : {std::string("\xff\xfe"), std::string("\xfe\xff"), std::string("\xff\xfe\0\0", 4),
                                 std::string("\0\0\xfe\xff", 4)}) {
    Keys k;
    const std::string path = write_file("bom.ini", bom + std::string("[\0c\0]\0", 6));
    EXPECT_NE(usage_error({"--config", path}, k).find(": not a UTF-8 text file (it starts with a UTF-16 or UTF-32"),
              std::string::npos);
  }
  Keys utf8;  // a UTF-8 byte-order mark is read as before
  const std::string path = write_file("utf8.ini", "\xef\xbb\xbf[contact]\nmu_static = 0.7\n");
  EXPECT_EQ(usage_error({"--config", path}, utf8), "");
  EXPECT_EQ(utf8.mu, 0.7);
}
