#pragma once

#include <chrono>
#include <functional>

namespace faultnav::detail {

// When a search must give up: at a deadline, or when its caller asks (an OMPL termination
// condition, through RouteRequest::stop_requested).
struct SearchLimit {
  std::chrono::steady_clock::time_point deadline = std::chrono::steady_clock::time_point::max();
  std::function<bool()> stop_requested;
  mutable bool was_reached = false;  // a search gave up here, not at its budget

  [[nodiscard]] static SearchLimit after(double time_s, std::function<bool()> stop = {}) {
    return {std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(time_s)),
            std::move(stop)};
  }
  [[nodiscard]] bool reached() const {
    was_reached = was_reached || std::chrono::steady_clock::now() >= deadline || (stop_requested && stop_requested());
    return was_reached;
  }
};

}  // namespace faultnav::detail
