#pragma once
// The one shortest-path search over a clearance grid's cells that the guide route (A* from the
// start to the goal) and the shuffle search's heuristic (Dijkstra from the goal over the whole
// grid) share.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <vector>

#include "faultnav/collision/clearance_grid.hpp"
#include "radix_heap.hpp"

namespace faultnav::detail {

// Calls visit(neighbour, step length) for each of the (up to 8) grid neighbours of `cell`.
template <typename Visit>
void for_each_neighbour(const ClearanceGrid& grid, std::size_t cell, Visit&& visit) {
  const int column = static_cast<int>(cell % static_cast<std::size_t>(grid.columns()));
  const int row = static_cast<int>(cell / static_cast<std::size_t>(grid.columns()));
  for (int dr = -1; dr <= 1; ++dr) {
    for (int dc = -1; dc <= 1; ++dc) {
      const int c = column + dc;
      const int r = row + dr;
      if ((dr == 0 && dc == 0) || c < 0 || r < 0 || c >= grid.columns() || r >= grid.rows()) continue;
      visit(grid.index(c, r), (dr != 0 && dc != 0 ? std::numbers::sqrt2 : 1.0) * grid.resolution_m());
    }
  }
}

struct GridPaths {
  std::vector<float> cost;             // from the source; infinite where not reached
  std::vector<std::uint32_t> parent;   // the cell each reached cell was reached from
  std::optional<std::size_t> reached;  // the cell at which policy.done() stopped the search
};

// Best-first from `source` in the order of cost + heuristic, until policy.done(cell) holds for
// a settled cell or every reachable cell is settled. The policy gives
//   double path_cost(cell, cost of cell, neighbour, step_m): the neighbour's cost through the
//     cell, or infinity where it is closed;
//   double heuristic(cell): consistent (never more than the cost of any path on);
//   bool done(cell).
// Keys are quantised to 1/4096 of a cell, so the radix heap orders them.
template <typename Policy>
GridPaths search_grid(const ClearanceGrid& grid, std::size_t source, const Policy& policy) {
  const std::size_t cells = static_cast<std::size_t>(grid.columns()) * static_cast<std::size_t>(grid.rows());
  const double key_per_m = 4096.0 / grid.resolution_m();
  const auto key = [key_per_m](double f) { return static_cast<std::uint64_t>(f * key_per_m); };
  GridPaths out{std::vector<float>(cells, std::numeric_limits<float>::infinity()), std::vector<std::uint32_t>(cells),
                std::nullopt};
  std::vector<std::uint8_t> closed(cells, 0);
  RadixHeap open;
  out.cost[source] = 0.0F;
  open.push(key(policy.heuristic(source)), static_cast<std::uint32_t>(source));
  while (!open.empty()) {
    const std::size_t cell = open.pop();
    if (closed[cell] != 0) continue;  // a stale entry
    closed[cell] = 1;
    if (policy.done(cell)) {
      out.reached = cell;
      break;
    }
    for_each_neighbour(grid, cell, [&](std::size_t next, double step_m) {
      if (closed[next] != 0) return;
      const double g = policy.path_cost(cell, out.cost[cell], next, step_m);
      if (!(g < out.cost[next])) return;
      out.cost[next] = static_cast<float>(g);
      out.parent[next] = static_cast<std::uint32_t>(cell);
      open.push(key(g + policy.heuristic(next)), static_cast<std::uint32_t>(next));
    });
  }
  return out;
}

// The cells from the source to `cell`, in order.
inline std::vector<std::size_t> path_to(const GridPaths& paths, std::size_t source, std::size_t cell) {
  std::vector<std::size_t> path;
  for (; cell != source; cell = paths.parent[cell]) path.push_back(cell);
  path.push_back(source);
  return {path.rbegin(), path.rend()};
}

}  // namespace faultnav::detail
