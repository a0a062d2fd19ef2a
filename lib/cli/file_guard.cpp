#include "cli/file_guard.hpp"

#include <fnmatch.h>
#include <limits.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>

#include "core/error.hpp"
#include "io/xdmf.hpp"

namespace gouge {

namespace {

// Where a path leads: the file itself (device and inode) when it exists, and in any case the
// canonical directory plus the file name, so that two spellings of a file not yet written
// compare equal too.
struct Identity {
  const FileUse* use = nullptr;
  bool exists = false;
  struct stat info {};
  std::string dir, name;  // canonical directory (or the path as given if it has none) and name
};

std::string canonical(const std::string& path, bool& ok) {
  char buf[PATH_MAX];
  ok = ::realpath(path.c_str(), buf) != nullptr;
  return ok ? std::string(buf) : path;
}

Identity identify(const FileUse& use) {
  Identity id;
  id.use = &use;
  const std::string& p = use.path;
  const auto slash = p.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : p.substr(0, slash));
  id.name = slash == std::string::npos ? p : p.substr(slash + 1);
  bool ok = false;
  id.dir = canonical(dir, ok);
  if (!use.pattern && ::stat(p.c_str(), &id.info) == 0) {
    id.exists = true;
    // A symbolic link compares as the file it leads to.
    bool resolved = false;
    const std::string full = canonical(p, resolved);
    if (resolved) {
      const auto s = full.rfind('/');
      id.dir = s == 0 ? "/" : full.substr(0, s);
      id.name = full.substr(s + 1);
    }
  }
  return id;
}

bool same_file(const Identity& a, const Identity& b) {
  if (a.use->pattern && b.use->pattern) return false;  // two families: no names to compare
  if (a.use->pattern || b.use->pattern) {
    const Identity& family = a.use->pattern ? a : b;
    const Identity& file = a.use->pattern ? b : a;
    return family.dir == file.dir && ::fnmatch(family.name.c_str(), file.name.c_str(), FNM_PERIOD) == 0;
  }
  if (a.exists && b.exists) return a.info.st_dev == b.info.st_dev && a.info.st_ino == b.info.st_ino;
  return a.dir == b.dir && a.name == b.name;
}

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISFIFO(mode)) return "a fifo";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

void check_writable_place(const Identity& out) {
  const std::string& p = out.use->path;
  if (out.exists && !S_ISREG(out.info.st_mode))
    throw UsageError(p + ": " + out.use->option + " exists and is " + kind_of(out.info.st_mode) +
                     ", not a regular file; it is not written over");
  if (out.name.empty() || out.name == "." || out.name == "..")
    throw UsageError(p + ": " + out.use->option + " names a directory, not a file");
  struct stat dir {};
  if (::stat(out.dir.c_str(), &dir) != 0 || !S_ISDIR(dir.st_mode))
    throw UsageError(p + ": " + out.use->option + ": the directory " + out.dir + " does not exist");
  if (::access(out.dir.c_str(), W_OK | X_OK) != 0)
    throw UsageError(p + ": " + out.use->option + ": the directory " + out.dir + " is not writable");
}

// An input that exists must be a regular file: reading a fifo blocks until someone writes to
// it, and a device or a directory is never a file the tools wrote. A missing input is left to
// its reader, which names it as missing.
void check_readable_kind(const Identity& in) {
  if (in.exists && !in.use->companion && !S_ISREG(in.info.st_mode))
    throw UsageError(in.use->path + ": " + in.use->option + " is " + kind_of(in.info.st_mode) +
                     ", not a regular file");
}

}  // namespace

void check_file_uses(const std::vector<FileUse>& inputs, const std::vector<FileUse>& outputs) {
  std::vector<Identity> in, out;
  for (const auto& u : inputs) in.push_back(identify(u));
  for (const auto& i : in) check_readable_kind(i);
  for (const auto& u : outputs) out.push_back(identify(u));
  for (const auto& o : out) {
    check_writable_place(o);
    for (const auto& i : in)
      if (same_file(o, i)) {
        // A numbered family is named by the member that is the input, not by its pattern.
        const std::string& named = o.use->pattern ? i.use->path : o.use->path;
        const std::string family = o.use->pattern ? " (" + o.use->path + ")" : "";
        throw UsageError(named + ": " + o.use->option + family + " would write over the input " + i.use->option +
                         " " + i.use->path + " (inputs are never overwritten)");
      }
  }
  for (std::size_t a = 0; a < out.size(); ++a)
    for (std::size_t b = a + 1; b < out.size(); ++b)
      if (same_file(out[a], out[b])) {
        const Identity& named = out[a].use->pattern ? out[b] : out[a];
        const Identity& other = &named == &out[a] ? out[b] : out[a];
        throw UsageError(named.use->path + ": " + named.use->option + " and " + other.use->option +
                         " name the same file (the outputs of one command must differ)");
      }
}

void check_distinct_files(const std::vector<FileUse>& a, const std::vector<FileUse>& b, const std::string& why) {
  std::vector<Identity> first, second;
  for (const auto& u : a) first.push_back(identify(u));
  for (const auto& u : b) second.push_back(identify(u));
  for (const auto& x : first)
    for (const auto& y : second)
      if (same_file(x, y))
        throw UsageError(y.use->path + ": given as " + y.use->option + " and as " + x.use->option + " " + x.use->path +
                         " (" + why + ")");
}

std::vector<DerivedOutput> xdmf_sidecar_of(const std::string& path) { return {{xdmf_path_for(path)}}; }

void declared_file_uses(const ConfigSchema& schema, std::vector<FileUse>& inputs, std::vector<FileUse>& outputs) {
  for (const auto& e : schema.entries()) {
    if (e.role == FileRole::none) continue;
    const std::string option = "--" + e.key;
    for (const std::string& path : e.paths()) {
      if (e.role == FileRole::input) {
        inputs.push_back({option, path});
        for (const auto& derive : e.derived)
          for (const auto& d : derive(path)) inputs.push_back({option + " (its sidecar)", d.path, d.pattern, true});
        continue;
      }
      outputs.push_back({option, path});
      for (const auto& derive : e.derived)
        for (const auto& d : derive(path)) outputs.push_back({"the file derived from " + option, d.path, d.pattern});
    }
  }
}

}  // namespace gouge
