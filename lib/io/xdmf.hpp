// XDMF sidecars: small XML files beside FILE.h5 (FILE.xdmf) that let ParaView open the data
// straight from the HDF5 datasets. For a checkpoint: the particles (positions, radius,
// velocity, spin, force, group, id); for a contact network file: its segments with fn, ft and
// the strong flag. Checked with ParaView's XDMF readers by `make check-paraview`.
#pragma once
#include <cstddef>
#include <string>

#include "engine/state.hpp"

namespace gouge {

// Path of the sidecar of an HDF5 file: FILE.h5 -> FILE.xdmf.
std::string xdmf_path_for(const std::string& h5_path);
// The sidecar's text (the writers publish it together with the HDF5 file).
std::string xdmf_sidecar_text(const std::string& h5_path, const State& state);
// Sidecar of a contact network file (lib/io/network_file.hpp) holding `contacts` segments.
std::string network_xdmf_text(const std::string& h5_path, std::size_t contacts, double time);

}  // namespace gouge
