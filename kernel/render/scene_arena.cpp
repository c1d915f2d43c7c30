#include "render/scene_arena.h"

#include "render/stale_segments.h"

#include <boost/interprocess/managed_shared_memory.hpp>

#include <algorithm>
#include <atomic>
#include <mutex>
#include <stdexcept>

#include <unistd.h>

namespace sandray::render {

namespace bip = boost::interprocess;

struct SceneArena::Segment {
  bip::managed_shared_memory memory;
};

SceneArena::SceneArena(size_t bytes) {
  // Once a process: what killed renderers left behind (their names cannot be removed early:
  // workers open them by name).
  static std::once_flag swept;
  std::call_once(swept, [] {
    removeStaleSegments("sandray-scene-");
    removeStaleSegments("sandray-worker-");
  });
  static std::atomic<unsigned> counter{0};
  name_ = "sandray-scene-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  bip::shared_memory_object::remove(name_.c_str());  // a stale segment of a dead process with our pid
  try {
    segment_ = std::make_unique<Segment>(Segment{bip::managed_shared_memory(bip::create_only, name_.c_str(), bytes)});
  } catch (const bip::interprocess_exception& e) {
    bip::shared_memory_object::remove(name_.c_str());
    throw std::runtime_error("cannot create the render scene's shared memory (" + std::to_string(bytes >> 20) +
                             " MiB in /dev/shm): " + e.what());
  }
}

SceneArena::SceneArena(std::unique_ptr<Segment> segment, std::string name, uint64_t rootHandle)
    : segment_(std::move(segment)), name_(std::move(name)), owner_(false), rootHandle_(rootHandle) {}

std::unique_ptr<SceneArena> SceneArena::openReadOnly(const std::string& name, uint64_t rootHandle) {
  try {
    // Read-only: the segment manager's lock cannot be taken, so nothing is looked up by
    // name; the root comes as a handle.
    auto segment = std::make_unique<Segment>(Segment{bip::managed_shared_memory(bip::open_read_only, name.c_str())});
    if (rootHandle == 0 || rootHandle >= segment->memory.get_size()) return nullptr;
    return std::unique_ptr<SceneArena>(new SceneArena(std::move(segment), name, rootHandle));
  } catch (const bip::interprocess_exception&) {
    return nullptr;
  }
}

SceneArena::~SceneArena() {
  segment_.reset();
  if (owner_) bip::shared_memory_object::remove(name_.c_str());
}

size_t SceneArena::size() const { return segment_->memory.get_size(); }

size_t SceneArena::freeBytes() const { return segment_->memory.get_free_memory(); }

void* SceneArena::allocateBytes(size_t bytes, size_t alignment) {
  return segment_->memory.allocate_aligned(bytes, std::max<size_t>(alignment, 16), std::nothrow);
}

void SceneArena::releaseBytes(void* p) { segment_->memory.deallocate(p); }

void SceneArena::setRoot(void* object) {
  rootHandle_ = object ? uint64_t(segment_->memory.get_handle_from_address(object)) : 0;
}

void* SceneArena::root() const {
  return rootHandle_ ? segment_->memory.get_address_from_handle(bip::managed_shared_memory::handle_t(rootHandle_)) : nullptr;
}

}  // namespace sandray::render
