// Shared-memory segments that sandray processes left in /dev/shm when they were killed (a
// SIGKILL, a SIGPIPE from `| head`) before they could remove them: the render scene's
// ("sandray-scene-PID-N") and the sandbox channels' ("sandray-worker-PID-N").
#pragma once

#include <cstddef>
#include <string>

namespace sandray::render {

// Removes the segments in /dev/shm named `prefix` + PID + "-..." whose PID no process has.
// A live process's segments, and names that do not parse, are left alone. Returns how many
// it removed. Never throws.
size_t removeStaleSegments(const std::string& prefix);

}  // namespace sandray::render
