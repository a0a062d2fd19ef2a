#include "io/temporary_file.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "core/error.hpp"

namespace gouge {

std::string temporary_path(const std::string& path) { return path + ".part-" + std::to_string(::getpid()); }

void remove_stale_parts(const std::string& path) {
  const auto slash = path.rfind('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  const std::string prefix = (slash == std::string::npos ? path : path.substr(slash + 1)) + ".part-";
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    char* end = nullptr;
    const long pid = std::strtol(name.c_str() + prefix.size(), &end, 10);
    if (*end != '\0' || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) std::remove((dir + "/" + name).c_str());
  }
  ::closedir(d);
}

std::string mount_point_of(const std::string& path) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    const auto slash = path.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : (slash == 0 ? "/" : path.substr(0, slash));
    if (::stat(dir.c_str(), &info) != 0) return "the device of " + dir;
  }
  // /proc/self/mountinfo: "id parent major:minor root mount-point options ..."
  std::ifstream mounts("/proc/self/mountinfo");
  const std::string device = std::to_string(major(info.st_dev)) + ":" + std::to_string(minor(info.st_dev));
  std::string found;
  for (std::string line; std::getline(mounts, line);) {
    std::istringstream fields(line);
    std::string id, parent, dev, root, point;
    if (fields >> id >> parent >> dev >> root >> point && dev == device) found = point;  // the last mount wins
  }
  return found.empty() ? "the device of " + path : found;
}

namespace {

[[noreturn]] void write_failed(const std::string& path, int err) {
  if (err == ENOSPC || err == EDQUOT)
    throw Error("no space left on " + mount_point_of(path) + " while writing " + path);
  throw Error(path + ": cannot write (" + std::strerror(err) + ")");
}

// Writes bytes to tmp and makes them durable; returns 0 or the errno of the failure.
int write_durably(const std::string& tmp, const std::string& bytes) {
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return errno;
  const char* p = bytes.data();
  std::size_t left = bytes.size();
  int err = 0;
  while (left > 0) {
    const ssize_t n = ::write(fd, p, left);
    if (n < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    p += n;
    left -= static_cast<std::size_t>(n);
  }
  if (!err && ::fsync(fd) != 0) err = errno;
  if (::close(fd) != 0 && !err) err = errno;
  return err;
}

}  // namespace

void PendingOutputs::add(const std::string& path, const std::string& bytes) {
  remove_stale_parts(path);
  const std::string tmp = temporary_path(path);
  files_.emplace_back(path, tmp);
  if (const int err = write_durably(tmp, bytes)) {
    discard();
    write_failed(path, err);
  }
}

void PendingOutputs::publish() {
  for (std::size_t k = 0; k < files_.size(); ++k)
    if (std::rename(files_[k].second.c_str(), files_[k].first.c_str()) != 0) {
      const int err = errno;
      const std::string path = files_[k].first;
      files_.erase(files_.begin(), files_.begin() + static_cast<long>(k));  // those are in place
      discard();
      throw Error(path + ": cannot move the finished file into place (" + std::strerror(err) + ")");
    }
  files_.clear();
}

void PendingOutputs::discard() {
  for (const auto& f : files_) std::remove(f.second.c_str());
  files_.clear();
}

PendingOutputs::~PendingOutputs() { discard(); }

}  // namespace gouge
