// The contact network file: an HDF5 file with /h5md metadata, the network's segments and
// forces under /contact_network, and provenance; plus an XDMF sidecar (Polyline) so ParaView
// draws the force chains. Layout in docs/checkpoint-format.md.
#pragma once
#include <string>

#include "analysis/contact_network.hpp"
#include "io/provenance.hpp"
#include "io/temporary_file.hpp"

namespace gouge {

// Atomic like every output: a failed write leaves `path` as it was.
void write_contact_network(const std::string& path, const ContactNetwork& net, const Provenance& provenance);
// The network and its sidecar added to a set of files the caller publishes together.
void add_contact_network(PendingOutputs& out, const std::string& path, const ContactNetwork& net,
                         const Provenance& provenance);

}  // namespace gouge
