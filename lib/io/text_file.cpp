#include "io/text_file.hpp"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <unistd.h>

#include "core/error.hpp"
#include "io/temporary_file.hpp"

namespace gouge {

void write_text_file(const std::string& path, const std::string& text) {
  // The same path as every HDF5 output: a temporary name, fsync, rename; a full disk is
  // reported as such and leaves nothing behind.
  PendingOutputs out;
  out.add(path, text);
  out.publish();
}

void write_text_file(const std::string& path, const std::function<void(std::ostream&)>& body) {
  std::ostringstream text;
  body(text);
  write_text_file(path, text.str());
}

}  // namespace gouge
