// array_pool.h (internal): big arrays kept for reuse.
//
// A roadmap carried over by an incremental update is about as big as the one
// it replaces, which is dropped right after. Fresh memory for its arrays
// costs page faults (tens of milliseconds for the ~10 MB of a large
// visibility roadmap); the dropped roadmap's arrays have the pages already.
// So a dropped roadmap (Roadmap's destructor) and a dropped landmark table
// give their big arrays here, and the next update takes them. A few arrays
// of each element type are kept, process-wide, the latest first.
#pragma once

#include <algorithm>
#include <bit>
#include <cstddef>
#include <mutex>
#include <vector>

namespace navcore::detail {

template <class T>
class ArrayPool {
 public:
  static ArrayPool& instance() {
    static ArrayPool* pool = new ArrayPool;  // never destroyed: arrays may be given at static destruction
    return *pool;
  }
  void give(std::vector<T>&& v) {
    if (v.capacity() < kWorthKeeping) return;
    // Kept at its size: resize_from_pool then initializes only what it adds.
    const std::lock_guard<std::mutex> lock(mutex_);
    kept_.push_back(std::move(v));
    if (kept_.size() > kKept) kept_.erase(kept_.begin());  // the oldest goes
  }
  /// The latest kept array with room for `entries` and not much more, if any.
  bool take(std::size_t entries, std::vector<T>* out) {
    const std::lock_guard<std::mutex> lock(mutex_);
    for (std::size_t i = kept_.size(); i-- > 0;) {
      const std::size_t capacity = kept_[i].capacity();
      if (capacity < entries || capacity > entries + entries / 4 + kWorthKeeping) continue;
      *out = std::move(kept_[i]);
      kept_.erase(kept_.begin() + static_cast<std::ptrdiff_t>(i));
      return true;
    }
    return false;
  }

 private:
  static constexpr std::size_t kWorthKeeping = 1 << 12;  // elements: smaller arrays are cheap to allocate
  static constexpr std::size_t kKept = 4;
  std::mutex mutex_;
  std::vector<std::vector<T>> kept_;
};

/// Gives v's memory to the pool (v is left empty).
template <class T>
void give_to_pool(std::vector<T>&& v) {
  ArrayPool<T>::instance().give(std::move(v));
}

/// Resizes v (empty) to `entries` elements of unspecified value (a kept
/// array's old contents, zeros beyond them: every caller writes each
/// element), in a kept array when one fits, else in new memory whose
/// capacity is rounded up to a
/// granule of about 1/16 of it, so that later arrays of similar size fit: a
/// run of additions grows a roadmap by a few hundred entries each, and an
/// array that no longer fits costs its pages again.
template <class T>
void resize_from_pool(std::vector<T>& v, std::size_t entries) {
  if (!ArrayPool<T>::instance().take(entries, &v)) {
    const std::size_t granule = std::max<std::size_t>(4096, std::bit_floor(entries / 16 + 1));
    v.reserve((entries + granule - 1) / granule * granule);
  }
  v.resize(entries);
}

}  // namespace navcore::detail
