// Per-process scratch files for the fuzz targets, and the one way they report a finding.
// The readers under test take file paths, so each input is written to a file first; on
// /dev/shm (tmpfs) that costs microseconds and no disk traffic.
#pragma once
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace gouge::fuzz {

// Prints what broke and aborts, so libFuzzer saves the input as a crash artifact.
[[noreturn]] inline void finding(const std::string& what) {
  std::fprintf(stderr, "\nFUZZ FINDING: %s\n", what.c_str());
  std::abort();
}

inline std::vector<std::string>& scratch_files() {
  static std::vector<std::string> files;
  return files;
}

// A path unique to this process (removed at exit); `name` tells the targets' files apart.
inline std::string scratch_path(const std::string& name) {
  const char* dir = std::getenv("GOUGE_FUZZ_TMP");
  std::string base = dir ? dir : (::access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp");
  const std::string path = base + "/gouge-fuzz-" + std::to_string(::getpid()) + "-" + name;
  if (scratch_files().empty())
    std::atexit([] {
      for (const auto& f : scratch_files()) std::remove(f.c_str());
    });
  scratch_files().push_back(path);
  return path;
}

inline void write_bytes(const std::string& path, const std::uint8_t* data, std::size_t size) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) finding("cannot write the scratch file " + path);
  if (size && std::fwrite(data, 1, size, f) != size) finding("short write to " + path);
  std::fclose(f);
}

}  // namespace gouge::fuzz
