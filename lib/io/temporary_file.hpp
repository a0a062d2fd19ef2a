// Temporary names for outputs written atomically: PATH.part-PID is written, then renamed to
// PATH, so a reader never sees a half-written file; parts of killed writers are cleaned up.
#pragma once
#include <string>
#include <utility>
#include <vector>

namespace gouge {

std::string temporary_path(const std::string& path);  // PATH.part-PID of this process
// Removes PATH.part-PID files whose writer no longer runs (left by a killed run).
void remove_stale_parts(const std::string& path);

// Files that appear together or not at all: add() writes each one completely under its
// temporary name (and fsyncs it), publish() renames them all into place. Until publish(), a
// failure (no space left, say) or the object going out of scope removes every temporary
// written so far and leaves the target paths as they were. Errors name the file and say why:
// "no space left on /mnt/small while writing out.h5".
class PendingOutputs {
 public:
  PendingOutputs() = default;
  PendingOutputs(const PendingOutputs&) = delete;
  PendingOutputs& operator=(const PendingOutputs&) = delete;
  ~PendingOutputs();
  void add(const std::string& path, const std::string& bytes);
  void publish();

 private:
  void discard();
  std::vector<std::pair<std::string, std::string>> files_;  // (path, temporary)
};

// The mount point holding `path` (its directory if it does not exist yet), for messages.
std::string mount_point_of(const std::string& path);

}  // namespace gouge
