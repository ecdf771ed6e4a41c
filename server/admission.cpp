#include "admission.hpp"

namespace quadify::server {

std::optional<Refusal> Admission::admit_call() {
  std::lock_guard lock(mutex_);
  if (draining_) return Refusal{Refusal::Reason::kShuttingDown, "server shutting down"};
  // A call waits behind calls_ − workers others; it may wait behind at most max_queue.
  if (calls_ >= limits_.workers + limits_.max_queue) {
    return Refusal{Refusal::Reason::kBusy, "server busy: " + std::to_string(calls_) + " requests in flight (" +
                                               std::to_string(limits_.workers) + " workers, --max-queue " +
                                               std::to_string(limits_.max_queue) + "); retry later"};
  }
  ++calls_;
  return std::nullopt;
}

std::optional<Refusal> Admission::admit_triangles(uint64_t triangles) {
  using Reason = Refusal::Reason;
  const std::string limit_of_one = " triangles; this server accepts at most ";
  if (triangles > limits_.max_triangles) {
    return Refusal{Reason::kTooLarge, "the mesh has " + std::to_string(triangles) + limit_of_one +
                                          std::to_string(limits_.max_triangles) + " per request (--max-triangles)"};
  }
  if (limits_.max_inflight_triangles > 0 && triangles > limits_.max_inflight_triangles) {
    return Refusal{Reason::kTooLarge, "the mesh has " + std::to_string(triangles) + limit_of_one +
                                          std::to_string(limits_.max_inflight_triangles) +
                                          " in flight at once (--max-inflight-triangles)"};
  }
  std::lock_guard lock(mutex_);
  if (closed_) return Refusal{Reason::kShuttingDown, "server shutting down"};
  if (limits_.max_inflight_triangles > 0 && triangles_ + triangles > limits_.max_inflight_triangles) {
    return Refusal{Reason::kBusy, "server busy: " + std::to_string(triangles_) +
                                      " triangles in flight, this request's " + std::to_string(triangles) +
                                      " would pass --max-inflight-triangles " +
                                      std::to_string(limits_.max_inflight_triangles) + "; retry later"};
  }
  triangles_ += triangles;
  ++converting_;
  return std::nullopt;
}

std::optional<Refusal> Admission::admit(uint64_t triangles) {
  if (auto refusal = admit_call()) return refusal;
  if (auto refusal = admit_triangles(triangles)) {
    answered(false);
    return refusal;
  }
  return std::nullopt;
}

void Admission::answered(bool weighed) {
  {
    std::lock_guard lock(mutex_);
    --calls_;
    if (weighed) --converting_;
  }
  answered_.notify_all();
}

void Admission::release(uint64_t triangles) {
  std::lock_guard lock(mutex_);
  triangles_ -= triangles;
}

size_t Admission::drain(std::chrono::steady_clock::duration grace) {
  std::unique_lock lock(mutex_);
  draining_ = true;
  // A conversion takes what the core takes; a peer gets `grace` from the moment no conversion runs.
  auto give_up = std::chrono::steady_clock::now() + grace;
  while (calls_ > 0) {
    if (converting_ > 0) {
      answered_.wait(lock);
      give_up = std::chrono::steady_clock::now() + grace;
    } else if (answered_.wait_until(lock, give_up) == std::cv_status::timeout && converting_ == 0) {
      break;
    }
  }
  closed_ = true;
  return calls_;
}

size_t Admission::in_flight() const {
  std::lock_guard lock(mutex_);
  return calls_;
}

}  // namespace quadify::server
