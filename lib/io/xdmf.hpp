// XDMF sidecar for a checkpoint: a small XML file beside FILE.h5 (FILE.xdmf) that lets
// ParaView open the particles (positions, radius, velocity, spin, force, group, id) straight
// from the HDF5 datasets.
#pragma once
#include <string>

#include "engine/state.hpp"

namespace gouge {

// Path of the sidecar of an HDF5 file: FILE.h5 -> FILE.xdmf.
std::string xdmf_path_for(const std::string& h5_path);
// Writes it atomically (temporary name, then rename).
void write_xdmf_sidecar(const std::string& h5_path, const State& state);

}  // namespace gouge
