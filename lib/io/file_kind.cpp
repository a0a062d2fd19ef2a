#include "io/file_kind.hpp"

namespace gouge {

FileKind file_kind(const h5::File& f) {
  if (h5::exists(f, "/contact_network")) return FileKind::network;
  if (h5::exists(f, "/particles"))
    return h5::exists(f, "/gouge/run") ? FileKind::restart_checkpoint : FileKind::checkpoint;
  if (h5::exists(f, "/observables")) return FileKind::series;
  if (h5::exists(f, "/contact_statistics")) return FileKind::contact_statistics;
  if (h5::exists(f, "/clock_advance")) return FileKind::clock_advance;
  if (h5::exists(f, "/units") && h5::has_attr(f, "/", "bulk_modulus")) return FileKind::modulus_probe;
  return FileKind::unknown;
}

std::string kind_name(FileKind kind) {
  switch (kind) {
    case FileKind::network: return "network";
    case FileKind::checkpoint: return "checkpoint";
    case FileKind::restart_checkpoint: return "restart checkpoint";
    case FileKind::series: return "series";
    case FileKind::contact_statistics: return "contact statistics";
    case FileKind::clock_advance: return "clock-advance table";
    case FileKind::modulus_probe: return "modulus probe";
    case FileKind::unknown: break;
  }
  return "unknown";
}

std::string kind_description(FileKind kind) {
  switch (kind) {
    case FileKind::network: return "a contact network (--network of analyze-contacts)";
    case FileKind::checkpoint: return "a checkpoint (--out of pack, shear or perturb)";
    case FileKind::restart_checkpoint: return "a restart checkpoint (output.checkpoint_every)";
    case FileKind::series: return "a time series (--series of shear or perturb)";
    case FileKind::contact_statistics: return "a contact statistics table (--out of analyze-contacts)";
    case FileKind::clock_advance: return "a clock-advance table (--out of clock-advance)";
    case FileKind::modulus_probe: return "a modulus probe result (--out of probe-modulus)";
    case FileKind::unknown: break;
  }
  return "not a file the tools write";
}

}  // namespace gouge
