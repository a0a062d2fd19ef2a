// Which of the tools' files an HDF5 file is, from the groups each kind writes: for bin/inspect,
// and for the error of a reader handed the wrong kind (a series given as --in).
#pragma once
#include <string>

#include "io/h5.hpp"

namespace gouge {

enum class FileKind { network, checkpoint, restart_checkpoint, series, contact_statistics, clock_advance,
                      modulus_probe, unknown };

FileKind file_kind(const h5::File& f);
// "checkpoint", "series", "modulus probe", ... (inspect's "kind:" line).
std::string kind_name(FileKind kind);
// The kind and the option that writes it, for an error message: "a time series (--series of
// shear or perturb)".
std::string kind_description(FileKind kind);

}  // namespace gouge
