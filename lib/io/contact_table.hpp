// The per-frame contact-statistics table of analyze-contacts --out: TABLE.csv (a row per
// frame, units and provenance in a '#' header) or TABLE.h5 (a dataset per column under
// /contact_statistics, each with its unit), both from one declaration of the columns.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "analysis/contact_statistics.hpp"
#include "io/provenance.hpp"

namespace gouge {

struct ContactFrame {
  std::string path;  // the checkpoint the frame was read from
  std::int64_t step;
  double time;
  ContactStatistics stats;
};

// The bytes of the table, CSV or HDF5 by the name's ending (.csv, otherwise .h5), for a set of
// outputs published together (PendingOutputs).
std::string contact_table_bytes(const std::string& path, const std::vector<ContactFrame>& frames,
                                const ContactStatisticsSettings& cs, const std::string& groups,
                                const Provenance& provenance);

}  // namespace gouge
