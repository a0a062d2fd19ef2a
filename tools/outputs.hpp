// Outputs of probe-modulus and analyze-contacts. Path checks, done before any work: an output
// must not be an input however its path is spelled (same device and inode), must not be an
// existing non-regular file (a device node), must differ from every other output, and its
// directory must exist. Text files are written like the HDF5 ones: to a temporary name, then
// renamed, so a failed write leaves the path as it was.
#pragma once
#include <sys/stat.h>

#include <cstdio>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/temporary_file.hpp"

namespace gouge {

inline bool same_file(const std::string& a, const std::string& b) {
  struct stat sa, sb;
  if (stat(a.c_str(), &sa) != 0 || stat(b.c_str(), &sb) != 0) return false;
  return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

inline std::string directory_of(const std::string& path) {
  const auto slash = path.find_last_of('/');
  return slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
}

// outputs: (option name, path) pairs; empty paths are skipped.
inline void check_outputs(const std::vector<std::string>& inputs,
                          const std::vector<std::pair<std::string, std::string>>& outputs) {
  for (std::size_t k = 0; k < outputs.size(); ++k) {
    const auto& [option, path] = outputs[k];
    if (path.empty()) continue;
    for (const auto& in : inputs)
      if (path == in || same_file(path, in))
        throw UsageError("--" + option + " " + path + " is an input (inputs are never overwritten)");
    struct stat st;
    if (stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
      throw UsageError("--" + option + " " + path + " exists and is not a regular file");
    struct stat dir;
    const std::string d = directory_of(path);
    if (stat(d.c_str(), &dir) != 0 || !S_ISDIR(dir.st_mode))
      throw UsageError("--" + option + " " + path + ": directory " + d + " does not exist");
    for (std::size_t m = 0; m < k; ++m)
      if (!outputs[m].second.empty() && (outputs[m].second == path || same_file(outputs[m].second, path)))
        throw UsageError("--" + option + " and --" + outputs[m].first + " name the same file " + path);
  }
}

inline void write_text_atomically(const std::string& path, const std::function<void(std::ostream&)>& body) {
  const std::string part = temporary_path(path);
  {
    std::ofstream out(part);
    body(out);
    out.flush();
    if (!out) {
      std::remove(part.c_str());
      throw Error(path + ": cannot write (" + part + ")");
    }
  }
  if (std::rename(part.c_str(), path.c_str()) != 0) {
    std::remove(part.c_str());
    throw Error(path + ": cannot rename " + part + " into place");
  }
}

}  // namespace gouge
