#include "render/stale_segments.h"

#include <signal.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace sandray::render {

size_t removeStaleSegments(const std::string& prefix) {
  namespace fs = std::filesystem;
  size_t removed = 0;
  std::error_code error;
  for (fs::directory_iterator it("/dev/shm", error), end; !error && it != end; it.increment(error)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    char* after = nullptr;
    errno = 0;
    const long pid = std::strtol(name.c_str() + prefix.size(), &after, 10);
    if (errno || pid <= 0 || *after != '-') continue;
    // Gone only when no process has the pid; one we may not signal (EPERM) is alive.
    if (kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    if (shm_unlink(("/" + name).c_str()) == 0) ++removed;
  }
  return removed;
}

}  // namespace sandray::render
