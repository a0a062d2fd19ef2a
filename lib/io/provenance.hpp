// Where a file came from: tool, version, command line, configuration, seed and parent files
// (with their SHA-256 and their own provenance), written into every output.
#pragma once
#include <string>
#include <vector>

#include "io/h5.hpp"

namespace gouge {

struct ParentFile {
  std::string path, sha256;
  std::string provenance_text;  // the parent's own provenance, flattened
};

struct Provenance {
  std::string tool, version, command_line, config_ini, seed;
  std::vector<ParentFile> parents;

  void add_parent(const std::string& path);  // hashes the file and reads its provenance
  void write(const h5::File& f, const std::string& group = "/gouge/provenance") const;
  static Provenance read(const h5::File& f, const std::string& group = "/gouge/provenance");
  // One-paragraph text form, nested parents indented (used to embed in children).
  std::string text() const;
};

std::string sha256_file(const std::string& path);
std::string version_string();  // git describe of the build

}  // namespace gouge
