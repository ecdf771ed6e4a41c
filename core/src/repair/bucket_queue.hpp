// Internal to repair: the monotone bucket queue of its Dijkstra searches.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

namespace quadify::repair_detail {

// A monotone bucket queue. Dijkstra's keys never fall below the key last taken, so entries go into buckets of
// a fixed width and come out bucket by bucket, first in, first out within one: a push or a pop is O(1), where
// a binary heap of the same entries costs a cache miss per level, and the order is Dijkstra's to within one
// width. Deterministic: the order depends on the keys and the order of pushes only.

template <typename T>
class BucketQueue {
 public:
  void reset(double width) {
    for (size_t b = current_; b < used_; ++b) retire(b);
    width_ = width > 0 ? width : 1.0;
    current_ = head_ = used_ = 0;
  }

  // Inlined into the search's loop: out of line, the loop kept its state on the stack across each call.
  [[gnu::always_inline]] void push(double key, const T& item) {
    const double scaled = key / width_;
    size_t b = scaled < static_cast<double>(kMaxBuckets) ? static_cast<size_t>(std::max(0.0, scaled)) : kMaxBuckets;
    b = std::max(b, current_);  // rounding may put a key a hair below the one taken last
    if (b >= buckets_.size()) buckets_.resize(b + 1);
    if (buckets_[b].capacity() == 0 && !spare_.empty()) {  // storage of a bucket already emptied
      buckets_[b].swap(spare_.back());
      spare_.pop_back();
    }
    used_ = std::max(used_, b + 1);
    buckets_[b].push_back(item);
  }

  // The entry `ahead` places after the next one pop() returns, if it is in the same bucket (nullptr otherwise): what
  // the search will read soon, for prefetching.
  const T* peek(size_t ahead) const {
    if (current_ >= used_) return nullptr;
    const std::vector<T>& bucket = buckets_[current_];
    return head_ + ahead < bucket.size() ? &bucket[head_ + ahead] : nullptr;
  }

  bool pop(T& out) {
    for (; current_ < used_; ++current_, head_ = 0) {
      std::vector<T>& bucket = buckets_[current_];
      if (head_ < bucket.size()) {
        out = bucket[head_++];
        return true;
      }
      retire(current_);
    }
    return false;
  }

 private:
  static constexpr size_t kMaxBuckets = size_t{1} << 22;  // keys beyond share the last bucket

  // An emptied bucket's storage goes to the spares, so the queue holds about as much memory as its fullest
  // moment needs rather than all that ever passed through it (fresh pages are costly).
  void retire(size_t b) {
    buckets_[b].clear();
    if (buckets_[b].capacity() > 0) spare_.push_back(std::move(buckets_[b]));
    buckets_[b] = {};
  }

  std::vector<std::vector<T>> buckets_, spare_;
  double width_ = 1.0;
  size_t current_ = 0, head_ = 0, used_ = 0;
};

}  // namespace quadify::repair_detail
