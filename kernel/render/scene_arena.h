// The shared-memory segment the render scene lives in (a Boost.Interprocess managed
// segment in /dev/shm), so that a sandboxed worker can map the same bytes instead of
// receiving a copy. Everything inside refers to the rest by offset (ArenaArray,
// boost::interprocess::offset_ptr), never by raw pointer: each process maps the segment at
// its own address. Only the creating process writes; the segment's name is removed when
// the arena is destroyed.
#pragma once

#include <boost/interprocess/offset_ptr.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <new>
#include <string>

namespace sandray::render {

// An array inside an arena: an offset pointer and a length, valid in every process that
// maps the arena.
template <class T>
class ArenaArray {
 public:
  T* data() const { return data_.get(); }
  size_t size() const { return size_t(size_); }
  bool empty() const { return size_ == 0; }
  T& operator[](size_t i) const { return data_.get()[i]; }
  T* begin() const { return data_.get(); }
  T* end() const { return data_.get() + size_; }
  // Shortens the array to its first n elements (the memory stays allocated).
  void shrink(size_t n) {
    if (n < size_) size_ = n;
  }

 private:
  friend class SceneArena;
  boost::interprocess::offset_ptr<T> data_;
  uint64_t size_ = 0;
};

class SceneArena {
 public:
  // Creates a segment of `bytes` under a name unique to this process. Throws
  // std::runtime_error when /dev/shm refuses.
  explicit SceneArena(size_t bytes);
  // Maps the segment another process created, read-only (what a worker does), with the
  // handle of its root object; null when there is no such segment.
  static std::unique_ptr<SceneArena> openReadOnly(const std::string& name, uint64_t rootHandle);
  ~SceneArena();
  SceneArena(const SceneArena&) = delete;
  SceneArena& operator=(const SceneArena&) = delete;

  const std::string& name() const { return name_; }
  size_t size() const;
  size_t freeBytes() const;

  // `n` value-initialized elements; false (and `a` empty) when the arena is full.
  template <class T>
  bool allocate(ArenaArray<T>& a, size_t n) {
    release(a);
    if (n == 0) return true;
    void* p = allocateBytes(n * sizeof(T), alignof(T));
    if (!p) return false;
    T* items = static_cast<T*>(p);
    for (size_t i = 0; i < n; ++i) new (items + i) T();
    a.data_ = items;
    a.size_ = n;
    return true;
  }
  template <class T>
  void release(ArenaArray<T>& a) {
    if (!a.data_) return;
    for (size_t i = 0; i < a.size(); ++i) a.data_.get()[i].~T();
    releaseBytes(a.data_.get());
    a.data_ = nullptr;
    a.size_ = 0;
  }
  // One object, value-initialized; null when the arena is full.
  template <class T>
  T* create() {
    void* p = allocateBytes(sizeof(T), alignof(T));
    return p ? new (p) T() : nullptr;
  }
  template <class T>
  void destroy(T* object) {
    if (!object) return;
    object->~T();
    releaseBytes(object);
  }

  // The object a process that maps the arena starts from (the scene's tables), and its
  // handle: its offset in the segment, the same in every process.
  void setRoot(void* object);
  void* root() const;
  uint64_t rootHandle() const { return rootHandle_; }

 private:
  struct Segment;
  SceneArena(std::unique_ptr<Segment> segment, std::string name, uint64_t rootHandle);
  void* allocateBytes(size_t bytes, size_t alignment);
  void releaseBytes(void* p);

  std::unique_ptr<Segment> segment_;
  std::string name_;
  bool owner_ = true;
  uint64_t rootHandle_ = 0;  // 0: no root yet
};

}  // namespace sandray::render
