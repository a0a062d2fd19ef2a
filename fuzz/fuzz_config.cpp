// libFuzzer target for the configuration front end every tool shares (lib/cli, lib/config):
// the input is read as an INI file given with --config, and again, split on whitespace, as a
// command line. A gouge error of one line is the expected answer to bad input (naming the
// INI file when the file is at fault); another exception, a sanitizer report, or an accepted
// configuration whose --print-config text does not read back to the same values is a finding.
#include <cctype>
#include <cstdint>
#include <string>
#include <typeinfo>
#include <vector>

#include "cli/frontend.hpp"
#include "contact/contact_law.hpp"
#include "core/error.hpp"
#include "fuzz/scratch.hpp"
#include "fuzz/tool_keys.hpp"

using gouge::fuzz::finding;

namespace {

struct Outcome {
  bool accepted = false;
  std::string ini;  // the effective configuration as --print-config prints it
};

void check_message(const std::string& msg, const std::string& must_name) {
  if (msg.empty()) finding("an error with an empty message");
  if (msg.find('\n') != std::string::npos) finding("an error message of several lines: " + msg);
  if (!must_name.empty() && msg.find(must_name) == std::string::npos)
    finding("an error about the INI file does not name it: " + msg);
}

// Runs the front end as a tool would. `ini_path`: the --config file (errors must name it).
Outcome run_frontend(const std::vector<std::string>& args, const std::string& ini_path) {
  gouge::fuzz::ToolKeys keys;
  gouge::Frontend fe("fuzz-config", "fuzz target");
  keys.register_all(fe.schema());
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  Outcome out;
  bool in_body = false;
  try {
    fe.run(static_cast<int>(args.size()), argv.data(), [&](gouge::Invocation&) {
      in_body = true;
      // The cross-key check every run makes before it starts (Simulation does it).
      gouge::make_contact_model(keys.config.contact);
      out.accepted = true;
      out.ini = fe.schema().to_ini();
    });
  } catch (const gouge::Error& e) {
    // Cross-key errors (mu_dynamic > mu_static) cannot point at one source, so only parse
    // errors must name the file.
    check_message(e.what(), in_body ? "" : ini_path);
  } catch (const std::exception& e) {
    finding(std::string("exception ") + typeid(e).name() + " (not a gouge error): " + e.what());
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string ini = gouge::fuzz::scratch_path("config.ini");
  static const std::string again = gouge::fuzz::scratch_path("printed.ini");

  gouge::fuzz::write_bytes(ini, data, size);
  const Outcome first = run_frontend({"fuzz-config", "--config", ini}, ini);
  if (first.accepted) {
    // What --print-config prints must configure the same run when given back as --config.
    gouge::fuzz::write_bytes(again, reinterpret_cast<const std::uint8_t*>(first.ini.data()), first.ini.size());
    const Outcome second = run_frontend({"fuzz-config", "--config", again}, again);
    if (!second.accepted || second.ini != first.ini)
      finding("the printed configuration does not read back the same:\n--- printed\n" + first.ini +
              "--- read back\n" + (second.accepted ? second.ini : std::string("(rejected)")));
  }

  // The same bytes as a command line. A token with a '/' could name a file anywhere (say
  // --config /dev/stdin, which blocks), so such inputs are left to the INI half; bare names
  // resolve in the empty directory the fuzzer runs in.
  std::vector<std::string> args{"fuzz-config"};
  std::string token;
  for (std::size_t k = 0; k <= size; ++k) {
    const char c = k < size ? static_cast<char>(data[k]) : ' ';
    if (std::isspace(static_cast<unsigned char>(c)) || c == '\0') {
      if (!token.empty()) args.push_back(token);
      token.clear();
    } else {
      if (c == '/') return 0;
      token += c;
    }
  }
  run_frontend(args, "");
  return 0;
}
