#pragma once
// Where the pivot tree finds no route, the robot may still get through by shuffling, as a car
// parks: the 1.5 m AGV's S3/S4 pivot, 0.88 m off centre, sweeps a 3.05 m circle in a full turn,
// but its body fits across the maze's 2 m corridors, and a few degrees of turn at a time with
// short drives between turn it there. Random samples almost never line up such a sequence; a
// hybrid A* over the pivot's position and heading whose edges are the follower's own motions
// (turn about the pivot by a few heading steps, drive one step either way) searches them
// systematically. It is complete at its resolution but slower than the tree where the tree
// finds a route, so the route planner tries it last.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <queue>
#include <unordered_map>
#include <utility>
#include <vector>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/route/route_parameters.hpp"
#include "pivot_motion.hpp"
#include "search_limit.hpp"

namespace faultnav::detail {

// The parts near a node are gathered per cell of this size (PlaceGathers): a search visits
// each cell many times, and a larger cell gathers more parts for every query.
inline constexpr double kGatherCell_m = 0.25;

class PivotLattice {
 public:
  // `motion` must outlive the lattice.
  PivotLattice(const PivotMotion& motion, const ShuffleParameters& parameters);

  // How a search went.
  struct Stats {
    long expanded = 0;         // expansions (the budget counts these)
    long states_expanded = 0;  // distinct states among them
    // The search ended because no pose was left to try: then no path exists at the lattice's
    // resolution, whatever the budget.
    bool exhausted = false;
  };

  // The pivot path from `start` to a node whose centre is within the tolerance of the goal;
  // nothing when none is found within `max_expansions` or before the limit.
  [[nodiscard]] std::optional<std::vector<PivotNode>> search(const Pose2& start, long max_expansions,
                                                             const SearchLimit& limit, Stats* stats = nullptr) const;

  // The centre's weighted grid distance left to the goal (infinite: the centre cannot get
  // there at this margin, whatever the heading): the search's heuristic, before its weight.
  [[nodiscard]] double grid_distance_m(const Eigen::Vector2d& centre) const;

 private:
  // A node is pushed before its turn and step are checked, and checked when it is popped: with
  // the greedy heuristic most pushed nodes are never popped.
  struct Node {
    Eigen::Vector2d pivot;
    double heading_rad;
    double cost;
    int bin;
    int parent;
    std::int8_t sign;        // of the drive that arrived here (±1); 0 at the start
    std::int8_t turn_steps;  // heading steps from the parent's heading (signed)
    bool checked;            // its turn and step are clear
    // Its own turns, as its children are checked: steps known clear per direction (left,
    // right), and whether the next one is blocked. 48 bytes in all: a search keeps millions.
    std::array<std::int8_t, 2> clear_steps{0, 0};
    std::array<bool, 2> blocked{false, false};
  };
  using OpenList = std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>>;
  // The cheapest checked node's cost per state, and whether the state has been expanded.
  struct Claim {
    double cost;
    bool expanded;
  };
  using BestCosts = std::unordered_map<std::uint64_t, Claim>;

  void expand(const Node& node, int index, std::vector<Node>& nodes, BestCosts& best, OpenList& open) const;
  // Pushes `node` where it is the cheapest way to its state so far.
  static void push(Node node, double estimate, std::vector<Node>& nodes, BestCosts& best, OpenList& open,
                   std::uint64_t state);
  // Checks a popped node's turn and step: true when it stands as it is; false when it is
  // blocked, or when a quarter step is clear instead (that node is pushed).
  [[nodiscard]] bool check_popped(Node& node, std::vector<Node>& nodes, BestCosts& best, OpenList& open,
                                  PlaceGathers& gathers) const;
  [[nodiscard]] double reach_m() const;
  // Whether `parent` can turn `steps` heading steps (signed) step by step, extending what it knows.
  [[nodiscard]] bool turn_steps_clear(PlaceChecks& checks, Node& parent, int steps) const;
  [[nodiscard]] bool quickly_clear(const Pose2& from, double sweep_m) const;
  [[nodiscard]] double turn_sweep_m(double turn_rad) const;
  [[nodiscard]] bool turn_clear(PlaceChecks& checks, const Eigen::Vector2d& pivot, double from_rad,
                                double to_rad) const;
  [[nodiscard]] bool drive_clear(PlaceChecks& checks, const Eigen::Vector2d& from, const Eigen::Vector2d& to,
                                 double heading_rad) const;
  [[nodiscard]] Eigen::Vector2d centre(const Node& n) const;
  [[nodiscard]] int bin_of(double heading_rad) const;
  [[nodiscard]] std::uint64_t key(const Node& n) const;
  [[nodiscard]] double estimate(const Node& n) const;
  void distance_to_goal();

  const PivotMotion& motion_;
  const ClearanceGrid& grid_;
  ShuffleParameters parameters_;
  double heading_step_rad_;
  double turn_radius_m_ = 0.0;
  double circumradius_m_ = 0.0;
  std::vector<int> turns_;
  std::vector<float> goal_distance_m_;
};

}  // namespace faultnav::detail
