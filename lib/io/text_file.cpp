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
  remove_stale_parts(path);
  const std::string tmp = temporary_path(path);
  std::FILE* out = std::fopen(tmp.c_str(), "w");
  if (!out) throw Error(path + ": cannot create (" + std::strerror(errno) + ")");
  const bool written = std::fwrite(text.data(), 1, text.size(), out) == text.size() && std::fflush(out) == 0 &&
                       fsync(fileno(out)) == 0;
  const int err = errno;
  const bool closed = std::fclose(out) == 0;
  if (!written || !closed) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot write (" + std::strerror(err) + ")");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error(path + ": cannot move the finished file into place");
  }
}

void write_text_file(const std::string& path, const std::function<void(std::ostream&)>& body) {
  std::ostringstream text;
  body(text);
  write_text_file(path, text.str());
}

}  // namespace gouge
