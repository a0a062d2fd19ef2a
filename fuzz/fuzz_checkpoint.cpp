// libFuzzer target for the checkpoint reader (lib/io): the input is written to a scratch
// file and read the way `shear --in` reads it before the run starts: the state, /parameters
// applied to the tools' configuration, the drive's saved state, and the provenance (with the
// file's hash). The reader takes a path all the way down (read_checkpoint, read_parts,
// Provenance::add_parent each open it), so a file is used rather than an HDF5 memory image:
// that keeps the exact production path, H5Fis_hdf5 and H5Fopen included.
//
// A gouge error with one line naming the file is the expected answer to bad input; any other
// exception, a message that does not name the file, a sanitizer report, an abort or a hang
// is a finding.
#include <cstdint>
#include <string>
#include <typeinfo>

#include "cli/frontend.hpp"
#include "core/error.hpp"
#include "drive/shear_drive.hpp"
#include "fuzz/scratch.hpp"
#include "fuzz/tool_keys.hpp"
#include "io/checkpoint.hpp"
#include "io/provenance.hpp"

using gouge::fuzz::finding;

namespace {

void check_message(const std::string& msg, const std::string& path) {
  if (msg.find('\n') != std::string::npos) finding("an error message of several lines: " + msg);
  if (msg.find(path) == std::string::npos) finding("an error does not name the file: " + msg);
}

void read_like_shear(const std::string& path) {
  gouge::LoadedCheckpoint loaded = gouge::read_checkpoint(path);

  gouge::fuzz::ToolKeys keys;
  gouge::ConfigSchema schema;
  keys.register_all(schema);
  gouge::Invocation inv("shear", schema, {"shear"}, {}, true, false);
  inv.apply_base(loaded.parameters, path);

  // shear reads the drive's saved state when the scene has the driven row; the drive's own
  // checks (a kinematic row) are not reader errors and do not name the file, so they end here.
  if (loaded.state.particles.find_group(keys.drive.group) >= 0) {
    std::unique_ptr<gouge::ShearDrive> drive;
    try {
      drive = std::make_unique<gouge::ShearDrive>(keys.drive, loaded.state);
    } catch (const gouge::Error&) {
      return;
    }
    gouge::read_parts(path, {drive.get()});
  }

  gouge::Provenance provenance;
  provenance.add_parent(path);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = gouge::fuzz::scratch_path("checkpoint.h5");
  gouge::fuzz::write_bytes(path, data, size);
  try {
    read_like_shear(path);
  } catch (const gouge::Error& e) {
    check_message(e.what(), path);
  } catch (const std::exception& e) {
    finding(std::string("exception ") + typeid(e).name() + " (not a gouge error): " + e.what());
  }
  return 0;
}
