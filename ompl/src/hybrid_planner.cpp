#include "faultnav/ompl/hybrid_planner.hpp"

#include <fmt/format.h>

#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <queue>
#include <tuple>
#include <unordered_map>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/ompl/ompl_problem.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/robot/robot_scale.hpp"
#include "nearest_point_grid.hpp"

namespace faultnav {

namespace ob = ompl::base;
namespace og = ompl::geometric;

HybridOptions hybrid_options_for(const RobotParameters& robot) {
  HybridOptions o;
  const RobotScale scale = robot_scale(robot);
  RouteParameters& r = o.route;
  for (double* distance :
       {&o.full_mobility_clearance_m, &o.reduced_mobility_clearance_m, &o.via_spacing_m, &o.via_radius_m,
        &o.influence_range_m, &r.smallest_margin_m, &r.smallest_margin_offset_pivot_m, &r.tree_min_hop_m,
        &r.tree_max_hop_m, &r.preferred_extra_room_m, &r.passage_spacing_m, &r.passage_room_m, &r.lattice_step_m,
        &r.lattice_cell_m, &r.lattice_cusp_cost_m, &r.lattice_smallest_margin_m}) {
    *distance = scale.distance_m(*distance);
  }
  o.stuck_time_s = scale.time_s(o.stuck_time_s);
  return o;
}

void validate(const HybridOptions& o, std::string_view source) {
  require_positive(o.route_time_s, source, "route_time_s");
  require_positive(o.stuck_time_s, source, "stuck_time_s");
  require_positive(o.via_spacing_m, source, "via_spacing_m");
  require_positive(o.via_radius_m, source, "via_radius_m");
  require_positive(o.influence_range_m, source, "influence_range_m");
  require_non_negative(o.full_mobility_clearance_m, source, "full_mobility_clearance_m");
  require_non_negative(o.reduced_mobility_clearance_m, source, "reduced_mobility_clearance_m");
  validate(o.route, source);
  if (o.max_replans < 0 || o.max_replans > 1000)
    throw Error(fmt::format("{}: field 'max_replans' must be in 0..1000", source));
}

void validate(const RouteParameters& p, std::string_view source) {
  require_positive(p.smallest_margin_m, source, "route.smallest_margin_m");
  require_positive(p.smallest_margin_offset_pivot_m, source, "route.smallest_margin_offset_pivot_m");
  require_positive(p.room_fraction, source, "route.room_fraction");
  require_positive(p.last_budget_factor, source, "route.last_budget_factor");
  if (p.tree_samples < 1 || p.lattice_expansions < 1) {
    throw Error(fmt::format("{}: route: need tree_samples >= 1 and lattice_expansions >= 1", source));
  }
  require_positive(p.tree_budget_fraction, source, "route.tree_budget_fraction");
  require_positive(p.tree_hop_fraction, source, "route.tree_hop_fraction");
  require_positive(p.tree_min_hop_m, source, "route.tree_min_hop_m");
  require_positive(p.tree_max_hop_m, source, "route.tree_max_hop_m");
  require_non_negative(p.goal_bias, source, "route.goal_bias");
  require_non_negative(p.seed_bias, source, "route.seed_bias");
  require_non_negative(p.preferred_extra_room_m, source, "route.preferred_extra_room_m");
  require_non_negative(p.tight_cost_factor, source, "route.tight_cost_factor");
  require_positive(p.passage_spacing_m, source, "route.passage_spacing_m");
  require_non_negative(p.passage_room_m, source, "route.passage_room_m");
  require_positive(p.lattice_step_m, source, "route.lattice_step_m");
  require_positive(p.lattice_cell_m, source, "route.lattice_cell_m");
  require_non_negative(p.lattice_turn_cost, source, "route.lattice_turn_cost");
  require_non_negative(p.lattice_cusp_cost_m, source, "route.lattice_cusp_cost_m");
  require_positive(p.lattice_budget_factor, source, "route.lattice_budget_factor");
  require_positive(p.lattice_smallest_margin_m, source, "route.lattice_smallest_margin_m");
  if (p.lattice_heading_bins < 8 || p.lattice_heading_bins > 65536 || !(p.lattice_heuristic_weight >= 1.0)) {
    throw Error(
        fmt::format("{}: route: need lattice_heading_bins in 8..65536 and lattice_heuristic_weight >= 1", source));
  }
  if (p.room_fraction > 1.0 || p.tree_budget_fraction > 1.0 || p.goal_bias + p.seed_bias > 1.0 ||
      p.tree_min_hop_m > p.tree_max_hop_m) {
    throw Error(
        fmt::format("{}: route: need room_fraction, tree_budget_fraction and goal_bias + seed_bias <= 1, "
                    "and tree_min_hop_m <= tree_max_hop_m",
                    source));
  }
}

double route_clearance_m(FaultSet faults, const HybridOptions& options) {
  return faults.count() >= 2 ? options.reduced_mobility_clearance_m : options.full_mobility_clearance_m;
}

namespace {

// Valid and at least `margin` away from every obstacle and the boundary.
class MarginValidityChecker : public ob::StateValidityChecker {
 public:
  MarginValidityChecker(const ob::SpaceInformationPtr& si, const CollisionWorld& world, double margin_m)
      : ob::StateValidityChecker(si), world_(world), margin_m_(margin_m) {}
  bool isValid(const ob::State* state) const override {
    const NearestObstacle n = world_.nearest(pose_of(*si_->getStateSpace(), state));
    return !n.in_collision && n.distance_m >= margin_m_;
  }

 private:
  const CollisionWorld& world_;
  double margin_m_;
};

// Turns are checked in chords of at most this.
constexpr double kTurnChord_rad = 0.1;

int turn_chords(double turn_rad) {
  return std::max(1, static_cast<int>(std::ceil(std::abs(turn_rad) / kTurnChord_rad)));
}

// Turning about a body point: the pose sequence, checked chord by chord. A chord of angle δ
// strays at most |p| δ²/8 from the arc, which the margin absorbs.
bool turn_is_clear(const CollisionWorld& world, const Eigen::Vector2d& pivot_world, const Eigen::Vector2d& pivot_body,
                   double from_rad, double to_rad, double margin_m) {
  const double turn = wrap_angle(to_rad - from_rad);
  const int chords = turn_chords(turn);
  const double delta = turn / chords;
  const double sagitta = pivot_body.norm() * delta * delta / 8.0;
  Pose2 previous = pose_with_point_at(pivot_world, from_rad, pivot_body);
  for (int k = 1; k <= chords; ++k) {
    const Pose2 next = pose_with_point_at(pivot_world, from_rad + k * delta, pivot_body);
    if (!check_motion(world, previous, next, margin_m + sagitta).free) return false;
    previous = next;
  }
  return true;
}

// Driving the pivot straight from `from` to `to` facing `heading_rad` first: the turn there,
// then the straight drive. Returns the heading it drives with, or nothing when not clear.
std::optional<double> drive_is_clear(const CollisionWorld& world, const DriveKinematics& k, const Eigen::Vector2d& from,
                                     double heading_rad, const Eigen::Vector2d& to, double margin_m) {
  const SegmentDrive drive = segment_drive(k, heading_rad, from, to);
  if (!turn_is_clear(world, from, k.pivot_m, heading_rad, drive.heading_rad, margin_m)) return std::nullopt;
  if (!check_motion(world, pose_with_point_at(from, drive.heading_rad, k.pivot_m),
                    pose_with_point_at(to, drive.heading_rad, k.pivot_m), margin_m)
           .free) {
    return std::nullopt;
  }
  return drive.heading_rad;
}

// A rapidly-exploring random tree for the pivot, whose steering is the follower's own motion
// (turn about the pivot, then drive straight): each node keeps the heading the robot arrives
// with, so every edge is checked from the heading it really starts at. OMPL's geometric
// planners join states by interpolation and check pairs of states, which cannot express that
// the turn at a vertex depends on the way the robot came in. A first version (RRTConnect on SE(2)
// with a turn-drive-turn motion validator, random headings at every state) found an S3 robot's
// route through the 2 m maze only after several 5 s attempts; this tree finds one in seconds.
struct TreeNode {
  Eigen::Vector2d pivot;
  double heading_rad;
  int parent;
};

// The pivot tree of plan_drivable for one world, drive kinematics, goal and margin.
class DrivableTree {
 public:
  DrivableTree(const CollisionWorld& world, const DriveKinematics& k, const Eigen::Vector2d& goal, double tolerance_m,
               double margin_m, const RouteParameters& parameters)
      : world_(world),
        k_(k),
        goal_(goal),
        tolerance_m_(tolerance_m),
        margin_m_(margin_m),
        parameters_(parameters),
        pivots_(world.bounds()) {
    const Bounds2& b = world.bounds();
    range_m_ = std::clamp(parameters.tree_hop_fraction * std::hypot(b.x_max_m - b.x_min_m, b.y_max_m - b.y_min_m),
                          parameters.tree_min_hop_m, parameters.tree_max_hop_m);
  }

  // Grows the tree from `start` until a node puts the centre at the goal, or `max_samples`
  // are drawn, or the deadline passes; the pivot path to that node.
  std::optional<std::vector<TreeNode>> grow(const Pose2& start, const std::vector<Eigen::Vector2d>& seeds,
                                            long max_samples, std::chrono::steady_clock::time_point deadline) {
    const std::vector<Eigen::Vector2d> samples = guide_samples(start, seeds);
    tree_.clear();
    pivots_.clear();
    add_node({world_point(start, k_.pivot_m), start.theta_rad, -1});
    ompl::RNG rng(tree_seed(start));
    int reached = at_goal(tree_[0].pivot, tree_[0].heading_rad) ? 0 : -1;
    const Bounds2& bounds = world_.bounds();
    constexpr long kSamplesPerClockRead = 16;
    for (long drawn = 0; reached < 0 && drawn < max_samples; ++drawn) {
      if (drawn % kSamplesPerClockRead == 0 && std::chrono::steady_clock::now() >= deadline) break;
      const double draw = rng.uniform01();
      const bool toward_goal = draw < parameters_.goal_bias;
      Eigen::Vector2d sample = toward_goal ? goal_
                                           : Eigen::Vector2d(rng.uniformReal(bounds.x_min_m, bounds.x_max_m),
                                                             rng.uniformReal(bounds.y_min_m, bounds.y_max_m));
      if (!toward_goal && draw < parameters_.goal_bias + parameters_.seed_bias && !samples.empty()) {
        sample = samples[static_cast<std::size_t>(rng.uniformInt(0, static_cast<int>(samples.size()) - 1))];
      }
      const std::size_t nearest = nearest_node(sample);
      if (toward_goal) sample = goal_pivot_from(tree_[nearest]);
      reached = extend(nearest, sample);
    }
    if (reached < 0) return std::nullopt;
    std::vector<TreeNode> path;
    for (int i = reached; i >= 0; i = tree_[static_cast<std::size_t>(i)].parent) {
      path.push_back(tree_[static_cast<std::size_t>(i)]);
    }
    std::reverse(path.begin(), path.end());
    return path;
  }

  // Shortcut: from each kept vertex, drive straight to the farthest later vertex that can be
  // reached, provided the robot, arriving with the new heading, can still drive the tree's next
  // edge and arrives at its end as the tree did (so every later tree edge stays valid, and the
  // last vertex still puts the centre at the goal).
  std::optional<std::vector<Pose2>> shortcut(const std::vector<TreeNode>& path) const {
    std::vector<TreeNode> kept{path.front()};
    std::size_t i = 0;
    while (i + 1 < path.size()) {
      std::size_t next = i + 1;
      double next_heading = path[i + 1].heading_rad;
      if (const auto jump = farthest_reachable(kept.back(), path, i)) {
        std::tie(next, next_heading) = *jump;
      } else {
        // The tree's own edge, but from the heading the robot now arrives with. By the rule
        // above the robot arrives at i as the tree did, so this is the tree's edge.
        const auto heading = clear(kept.back(), path[next].pivot);
        if (!heading) return std::nullopt;
        next_heading = *heading;
      }
      kept.push_back({path[next].pivot, next_heading, -1});
      i = next;
    }
    std::vector<Pose2> route;
    route.reserve(kept.size());
    for (const TreeNode& n : kept) route.push_back(pose_with_point_at(n.pivot, n.heading_rad, k_.pivot_m));
    return route;
  }

  // The shuffle search's path, straightened: from each kept vertex, the farthest of the next
  // `window` vertices it reaches straight from which the robot, arriving with whatever heading
  // that gives, still reaches the vertex after (at the goal: arrives there). Unlike shortcut(),
  // later headings may change, so each step is checked from the heading the robot really has;
  // nothing when that leaves no way on.
  std::optional<std::vector<TreeNode>> straighten(const std::vector<TreeNode>& path, std::size_t window) const {
    std::vector<TreeNode> kept{path.front()};
    std::size_t i = 0;
    const std::size_t last = path.size() - 1;
    while (i < last) {
      std::optional<std::pair<std::size_t, double>> jump;
      for (std::size_t j = std::min(last, i + window); j > i && !jump; --j) {
        const auto heading = clear(kept.back(), path[j].pivot);
        if (!heading) continue;
        const TreeNode there{path[j].pivot, *heading, -1};
        if (j == last) {
          if (at_goal(there.pivot, there.heading_rad)) jump.emplace(j, *heading);
          continue;
        }
        const auto after = clear(there, path[j + 1].pivot);
        if (after && (j + 1 < last || at_goal(path[j + 1].pivot, *after))) jump.emplace(j, *heading);
      }
      if (!jump) return std::nullopt;
      kept.push_back({path[jump->first].pivot, jump->second, -1});
      i = jump->first;
    }
    return kept;
  }

 private:
  std::optional<double> clear(const TreeNode& from, const Eigen::Vector2d& to) const {
    return drive_is_clear(world_, k_, from.pivot, from.heading_rad, to, margin_m_);
  }

  // Seeded by the problem (and OMPL's global seed), not by how many generators the process made
  // before: a case gives the same route alone (`run`) as in a batch (`verify`, any --jobs).
  std::uint_fast32_t tree_seed(const Pose2& start) const {
    std::uint64_t h = 0x9e3779b97f4a7c15ULL ^ ompl::RNG::getSeed();
    for (const double v : {start.x_m, start.y_m, start.theta_rad, goal_.x(), goal_.y(), tolerance_m_, margin_m_}) {
      h ^= std::bit_cast<std::uint64_t>(v) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
    }
    return static_cast<std::uint_fast32_t>(h ^ (h >> 32));
  }

  bool at_goal(const Eigen::Vector2d& pivot, double heading) const {
    const Pose2 p = pose_with_point_at(pivot, heading, k_.pivot_m);
    return std::hypot(p.x_m - goal_.x(), p.y_m - goal_.y()) <= tolerance_m_;
  }

  // Where the pivot must stop for the centre to be at the goal depends on the heading it
  // arrives with, which depends on where it stops: a few fixed-point steps settle it.
  Eigen::Vector2d goal_pivot_from(const TreeNode& from) const {
    constexpr int kFixedPointSteps = 5;
    Eigen::Vector2d target = goal_;
    for (int it = 0; it < kFixedPointSteps; ++it) {
      const double heading = segment_drive(k_, from.heading_rad, from.pivot, target).heading_rad;
      target = goal_ + world_point({0.0, 0.0, heading}, k_.pivot_m);
    }
    return target;
  }

  std::vector<Eigen::Vector2d> guide_samples(const Pose2& start, const std::vector<Eigen::Vector2d>& seeds) const {
    std::vector<Eigen::Vector2d> samples = seeds;
    // Approach lines: the directions from which the robot, driving in, fits at the goal with
    // the margin (near a wall only some do); points on them are samples too.
    constexpr int kApproachDirections = 16;  // every 22.5°: a door's axis is within 11° of one
    for (int i = 0; i < kApproachDirections; ++i) {
      const double direction = i * 2.0 * std::numbers::pi / kApproachDirections;
      const Eigen::Vector2d along(std::cos(direction), std::sin(direction));
      for (const double sign : {1.0, -1.0}) {
        const double heading = wrap_angle(direction - k_.drive_angle_rad(sign));
        const Eigen::Vector2d q = goal_ + world_point({0.0, 0.0, heading}, k_.pivot_m);
        if (check_motion(world_, pose_with_point_at(q - along, heading, k_.pivot_m),
                         pose_with_point_at(q, heading, k_.pivot_m), margin_m_)
                .free) {
          samples.push_back(q - along);
          samples.push_back(q - 2.5 * along);
        }
      }
    }
    // Escape lines: where the robot has no room to turn (an offset pivot sweeps a 2.4 m
    // circle), it can only drive along its drive axis, which random samples never hit exactly.
    const Eigen::Vector2d start_pivot = world_point(start, k_.pivot_m);
    for (const double sign : {1.0, -1.0}) {
      if (!k_.reversible && sign != k_.preferred_sign) continue;
      const double direction = start.theta_rad + k_.drive_angle_rad(sign);
      for (const double distance_m : {0.5, 1.0, 2.0, 4.0}) {
        samples.push_back(start_pivot + distance_m * Eigen::Vector2d(std::cos(direction), std::sin(direction)));
      }
    }
    return samples;
  }

  std::size_t nearest_node(const Eigen::Vector2d& sample) const { return pivots_.nearest(sample); }

  void add_node(const TreeNode& node) {
    tree_.push_back(node);
    pivots_.add(node.pivot);
  }

  // Extends toward the sample in hops of at most range_m_ until it is reached or blocked (as
  // RRT-Connect does): only the first hop turns, so corridors are explored quickly. Then, from
  // the newest node, tries the goal straight away (open maps need no more). The node at the
  // goal, or -1.
  int extend(std::size_t nearest, const Eigen::Vector2d& sample) {
    for (int hop = 0; hop < 1000; ++hop) {
      const TreeNode from = tree_[nearest];
      const double gap = (sample - from.pivot).norm();
      if (gap < 1e-3) break;
      const Eigen::Vector2d target =
          gap > range_m_ ? Eigen::Vector2d(from.pivot + (sample - from.pivot) * (range_m_ / gap)) : sample;
      const auto heading = clear(from, target);
      if (!heading) break;
      add_node({target, *heading, static_cast<int>(nearest)});
      nearest = tree_.size() - 1;
      if (at_goal(target, *heading)) return static_cast<int>(nearest);
      if (gap <= range_m_) break;
    }
    if (nearest + 1 == tree_.size() && tree_.size() > 1) {
      const TreeNode from = tree_[nearest];
      const Eigen::Vector2d target = goal_pivot_from(from);
      if (const auto heading = clear(from, target); heading && at_goal(target, *heading)) {
        add_node({target, *heading, static_cast<int>(nearest)});
        return static_cast<int>(tree_.size()) - 1;
      }
    }
    return -1;
  }

  // The farthest vertex after i+1 that `from` reaches straight, keeping the rest of the path
  // drivable; with the heading it arrives with.
  std::optional<std::pair<std::size_t, double>> farthest_reachable(const TreeNode& from,
                                                                   const std::vector<TreeNode>& path,
                                                                   std::size_t i) const {
    for (std::size_t j = path.size() - 1; j > i + 1; --j) {
      const auto heading = clear(from, path[j].pivot);
      if (!heading) continue;
      if (j + 1 < path.size()) {
        const auto after = clear({path[j].pivot, *heading, -1}, path[j + 1].pivot);
        if (!after || std::abs(wrap_angle(*after - path[j + 1].heading_rad)) > 1e-9) continue;
      }
      if (j + 1 == path.size() && !at_goal(path[j].pivot, *heading)) continue;
      return std::make_pair(j, *heading);
    }
    return std::nullopt;
  }

  const CollisionWorld& world_;
  const DriveKinematics& k_;
  Eigen::Vector2d goal_;
  double tolerance_m_;
  double margin_m_;
  const RouteParameters& parameters_;
  double range_m_ = 1.0;
  std::vector<TreeNode> tree_;
  detail::NearestPointGrid pivots_;  // tree_'s pivots, for nearest_node
};

std::chrono::steady_clock::time_point deadline_after(double time_s) {
  return std::chrono::steady_clock::now() +
         std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(time_s));
}

// The budget of a try: what the parameters give, × last_budget_factor at the smallest margin.
struct SearchBudget {
  double factor = 1.0;
  double time_s = 0.0;
  long scaled(long count) const { return static_cast<long>(std::ceil(factor * static_cast<double>(count))); }
};

std::optional<std::vector<Pose2>> plan_drivable(const CollisionWorld& world, const DriveKinematics& k,
                                                const Pose2& start, const Eigen::Vector2d& goal, double tolerance_m,
                                                double margin_m, const SearchBudget& budget,
                                                const std::vector<Eigen::Vector2d>& seeds,
                                                const RouteParameters& parameters) {
  DrivableTree tree(world, k, goal, tolerance_m, margin_m, parameters);
  const auto path = tree.grow(start, seeds, budget.scaled(parameters.tree_samples), deadline_after(budget.time_s));
  if (!path) return std::nullopt;
  return tree.shortcut(*path);
}

std::optional<std::vector<Pose2>> plan_with_margin(const CollisionWorld& world, const Pose2& start,
                                                   const Eigen::Vector2d& goal, double tolerance_m, double margin_m,
                                                   double time_s) {
  const auto space = planar_space(world.bounds());
  og::SimpleSetup setup(space);
  const ob::SpaceInformationPtr& si = setup.getSpaceInformation();
  si->setStateValidityChecker(std::make_shared<MarginValidityChecker>(si, world, margin_m));
  // The world outlives the setup (both live in this call), so a non-owning pointer is enough.
  const std::shared_ptr<const CollisionWorld> borrowed(&world, [](const CollisionWorld*) {});
  si->setMotionValidator(std::make_shared<ClearanceMotionValidator>(si, borrowed, std::max(margin_m, 1e-4)));
  ob::ScopedState<ob::SE2StateSpace> s(space);
  s->setXY(start.x_m, start.y_m);
  s->setYaw(start.theta_rad);
  setup.setStartState(s);
  setup.setGoal(std::make_shared<PositionGoal>(si, goal, tolerance_m));
  setup.setPlanner(std::make_shared<og::RRTConnect>(si));
  if (setup.solve(time_s) != ob::PlannerStatus::EXACT_SOLUTION) return std::nullopt;
  setup.simplifySolution(std::min(0.5, time_s));
  std::vector<Pose2> route;
  for (const ob::State* state : setup.getSolutionPath().getStates()) route.push_back(pose_of(*space, state));
  return route;
}

// A monotone priority queue (a radix heap): with a consistent heuristic, A* never pushes a key
// below the last one popped, and then pushing and popping cost O(1) amortised (bucket by the
// highest bit in which a key differs from the last popped) instead of a binary heap's
// O(log n) with cache misses; the guide search on the office took 8.6 ms with std::priority_queue.
class RadixHeap {
 public:
  [[nodiscard]] bool empty() const { return size_ == 0; }
  void push(std::uint64_t key, std::uint32_t value) {
    key = std::max(key, last_);  // rounding of the quantised keys only
    buckets_[bucket(key)].emplace_back(key, value);
    ++size_;
  }
  std::uint32_t pop() {
    if (buckets_[0].empty()) {
      std::size_t i = 1;
      while (buckets_[i].empty()) ++i;
      last_ = std::min_element(buckets_[i].begin(), buckets_[i].end())->first;
      for (const auto& entry : buckets_[i]) buckets_[bucket(entry.first)].push_back(entry);
      buckets_[i].clear();
    }
    const std::uint32_t value = buckets_[0].back().second;
    buckets_[0].pop_back();
    --size_;
    return value;
  }

 private:
  [[nodiscard]] std::size_t bucket(std::uint64_t key) const {
    return key == last_ ? 0 : static_cast<std::size_t>(64 - std::countl_zero(key ^ last_));
  }
  std::array<std::vector<std::pair<std::uint64_t, std::uint32_t>>, 65> buckets_;
  std::uint64_t last_ = 0;
  std::size_t size_ = 0;
};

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

// The shortest way for the robot's centre through cells whose clearance leaves room for the
// footprint's half width plus `margin_m` (less the grid's error: so where this finds nothing,
// no pose sequence keeps the margin), weighted to keep away from walls up to `preferred_m`
// (the circumradius plus the margin, where any heading fits, plus 0.5 m), ending within
// `arrive_within_m` of the goal. Then straightened: a vertex is skipped where the straight line
// keeps what the path kept (up to `preferred_m`) and at least the band the footprint sweeps
// driving along it, and a kept vertex, where the robot will turn, is one with room to turn.
// A grid search is complete and takes milliseconds where a sampling planner needs long to find
// a door with centimetres to spare (on the office, RRTConnect found none in 40 ms at 0.3 m and
// 0.15 m margins that the doors leave room for), and it can tell that there is no route.
// The search behind guide_route: A* over the clearance grid's cells, then the cell path
// simplified to lines the footprint can drive along with its drive axis.
class GuideSearch {
 public:
  GuideSearch(const CollisionWorld& world, const ClearanceGrid& grid, const DriveKinematics& k, const Pose2& start,
              const Eigen::Vector2d& goal, double arrive_within_m, double margin_m, const RouteParameters& parameters)
      : world_(world),
        grid_(grid),
        k_(k),
        start_(start),
        goal_(goal),
        arrive_within_m_(arrive_within_m),
        margin_m_(margin_m),
        h_(grid.resolution_m()),
        tight_cost_factor_(parameters.tight_cost_factor) {
    const Footprint& footprint = world.footprint();
    needed_m_ = 0.5 * std::min(footprint.length_m, footprint.width_m) + margin_m - 2.0 * grid.error_bound_m();
    turn_room_m_ = 0.5 * std::hypot(footprint.length_m, footprint.width_m) + margin_m + grid.error_bound_m();
    preferred_m_ = turn_room_m_ + parameters.preferred_extra_room_m;
    // Driving along a line, the footprint sweeps a band this wide either side of it (the half
    // extent across the drive axis); the line's sampled clearance errs by up to the grid's
    // error plus a quarter cell between samples.
    band_error_m_ = grid.error_bound_m() + 0.25 * grid.resolution_m();
    band_m_ = 0.5 * (footprint.length_m * std::abs(k.drive_axis.y()) + footprint.width_m * std::abs(k.drive_axis.x())) +
              margin_m + band_error_m_;
    const auto [goal_column, goal_row] = grid.cell(goal);
    goal_column_ = goal_column;
    goal_row_ = goal_row;
    const auto [start_column, start_row] = grid.cell({start.x_m, start.y_m});
    source_ = grid.index(start_column, start_row);
    target_ = grid.index(goal_column, goal_row);
  }

  // A* from the start's cell to any cell near enough the goal (next to a wall, the goal itself
  // may leave less room than the tolerance allows); the cells in order.
  std::optional<std::vector<std::size_t>> cell_path() const {
    const std::size_t cells = static_cast<std::size_t>(grid_.columns()) * static_cast<std::size_t>(grid_.rows());
    std::vector<float> cost(cells, std::numeric_limits<float>::infinity());
    std::vector<std::uint32_t> parent(cells);
    std::vector<std::uint8_t> closed(cells, 0);
    RadixHeap open;
    cost[source_] = 0.0F;
    open.push(key(heuristic(source_)), static_cast<std::uint32_t>(source_));
    std::optional<std::size_t> reached;
    while (!open.empty()) {
      const std::size_t cell = open.pop();
      if (closed[cell] != 0) continue;  // a stale entry
      closed[cell] = 1;
      if (cell == target_ || (centre(cell) - goal_).norm() <= arrive_within_m_) {
        reached = cell;
        break;
      }
      relax_neighbours(cell, cost, parent, closed, open);
    }
    if (!reached) return std::nullopt;
    std::vector<std::size_t> path;
    for (std::size_t cell = *reached; cell != source_; cell = parent[cell]) path.push_back(cell);
    path.push_back(source_);
    std::reverse(path.begin(), path.end());
    return path;
  }

  // From each kept point, the farthest cell in sight, but where the robot must turn there, the
  // farthest one with room to turn on the spot (a turn at a door's edge would sweep the
  // footprint into it).
  std::vector<Eigen::Vector2d> lines(const std::vector<std::size_t>& path) const {
    std::vector<Eigen::Vector2d> kept{point_of(path, 0)};
    for (std::size_t i = 0; i + 1 < path.size();) {
      std::size_t farthest = i + 1;
      std::size_t turnable = grid_.clearance_m(path[i + 1]) >= turn_room_m_ ? i + 1 : 0;
      double kept_clearance = grid_.clearance_m(path[i + 1]);
      for (std::size_t j = i + 2; j < path.size(); ++j) {
        kept_clearance = std::min(kept_clearance, static_cast<double>(grid_.clearance_m(path[j])));
        const double wanted = std::max(band_m_, std::min(preferred_m_, kept_clearance - h_));
        const double line_m = line_clearance(kept.back(), point_of(path, j));
        // Within the grid's error of the band (a door with centimetres to spare): the
        // footprint itself decides.
        if (line_m < wanted &&
            !(line_m >= band_m_ - 2.0 * band_error_m_ && line_is_clear(kept.back(), point_of(path, j)))) {
          break;
        }
        farthest = j;
        if (grid_.clearance_m(path[j]) >= turn_room_m_) turnable = j;
      }
      const std::size_t next = farthest + 1 == path.size() || turnable == 0 ? farthest : turnable;
      kept.push_back(point_of(path, next));
      i = next;
    }
    return kept;
  }

 private:
  // Octile distance, admissible (the cost factor is at least 1).
  double heuristic(std::size_t cell) const {
    const double dx = std::abs(column_of(cell) - goal_column_);
    const double dy = std::abs(row_of(cell) - goal_row_);
    return std::max(0.0,
                    h_ * (std::max(dx, dy) + (std::numbers::sqrt2 - 1.0) * std::min(dx, dy) - 1.0) - arrive_within_m_);
  }
  // Keys: f in units of 1/4096 of a cell.
  std::uint64_t key(double f) const { return static_cast<std::uint64_t>(f * (4096.0 / h_)); }
  int column_of(std::size_t cell) const { return static_cast<int>(cell % static_cast<std::size_t>(grid_.columns())); }
  int row_of(std::size_t cell) const { return static_cast<int>(cell / static_cast<std::size_t>(grid_.columns())); }
  Eigen::Vector2d centre(std::size_t cell) const { return grid_.centre(column_of(cell), row_of(cell)); }

  // The cost of a metre in a cell (< 0: closed to the centre). The start and goal poses are
  // valid at this margin (plan_route sees to it), so their cells are open whatever the grid's
  // rounding says.
  double factor(std::size_t cell) const {
    const double c =
        cell == source_ || cell == target_ ? std::max(needed_m_, grid_.clearance_m(cell)) : grid_.clearance_m(cell);
    return c < needed_m_ ? -1.0 : 1.0 + tight_cost_factor_ * std::max(0.0, preferred_m_ - c) / preferred_m_;
  }

  void relax_neighbours(std::size_t cell, std::vector<float>& cost, std::vector<std::uint32_t>& parent,
                        const std::vector<std::uint8_t>& closed, RadixHeap& open) const {
    const double cell_factor = factor(cell);
    for_each_neighbour(grid_, cell, [&](std::size_t next, double step_m) {
      if (closed[next] != 0) return;
      const double next_factor = factor(next);
      if (next_factor < 0.0) return;
      const double g = cost[cell] + step_m * 0.5 * (cell_factor + next_factor);
      if (g < cost[next]) {
        cost[next] = static_cast<float>(g);
        parent[next] = static_cast<std::uint32_t>(cell);
        open.push(key(g + heuristic(next)), static_cast<std::uint32_t>(next));
      }
    });
  }

  Eigen::Vector2d point_of(const std::vector<std::size_t>& path, std::size_t i) const {
    if (i == 0) return {start_.x_m, start_.y_m};
    if (i + 1 == path.size() && path[i] == target_) return goal_;
    return centre(path[i]);
  }

  // The least clearance along the straight line from a to b, sampled at half a cell.
  double line_clearance(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const int samples = std::max(1, static_cast<int>(std::ceil((b - a).norm() / (0.5 * h_))));
    double least = std::numeric_limits<double>::infinity();
    for (int s = 0; s <= samples; ++s) {
      const auto [c, r] = grid_.cell(a + (b - a) * (static_cast<double>(s) / samples));
      least = std::min(least, grid_.clearance_m(c, r));
    }
    return least;
  }

  // The footprint driven along a line with its drive axis (for a pivot off centre, the
  // centre's line stands in for the pivot's: this is a guide).
  bool line_is_clear(const Eigen::Vector2d& a, const Eigen::Vector2d& b) const {
    const double heading = wrap_angle(std::atan2(b.y() - a.y(), b.x() - a.x()) - k_.drive_angle_rad(1.0));
    return check_motion(world_, {a.x(), a.y(), heading}, {b.x(), b.y(), heading}, margin_m_).free;
  }

  const CollisionWorld& world_;
  const ClearanceGrid& grid_;
  const DriveKinematics& k_;
  Pose2 start_;
  Eigen::Vector2d goal_;
  double arrive_within_m_;
  double margin_m_;
  double h_;
  double tight_cost_factor_;
  double needed_m_ = 0.0;
  double turn_room_m_ = 0.0;
  double preferred_m_ = 0.0;
  double band_error_m_ = 0.0;
  double band_m_ = 0.0;
  int goal_column_ = 0;
  int goal_row_ = 0;
  std::size_t source_ = 0;
  std::size_t target_ = 0;
};

// Cell-by-cell steps through a passage are one line.
std::vector<Eigen::Vector2d> merge_collinear(const std::vector<Eigen::Vector2d>& kept) {
  std::vector<Eigen::Vector2d> merged{kept.front()};
  for (std::size_t i = 1; i < kept.size(); ++i) {
    if (merged.size() >= 2 && i + 1 < kept.size()) {
      const Eigen::Vector2d u = kept[i] - merged.back();
      const Eigen::Vector2d w = kept[i + 1] - kept[i];
      if (std::abs(u.x() * w.y() - u.y() * w.x()) < 1e-9 * u.norm() * w.norm() && u.dot(w) > 0.0) continue;
    }
    merged.push_back(kept[i]);
  }
  return merged;
}

std::optional<std::vector<Pose2>> guide_route(const CollisionWorld& world, const ClearanceGrid& grid,
                                              const DriveKinematics& k, const Pose2& start, const Eigen::Vector2d& goal,
                                              double arrive_within_m, double margin_m,
                                              const RouteParameters& parameters) {
  const GuideSearch search(world, grid, k, start, goal, arrive_within_m, margin_m, parameters);
  const auto path = search.cell_path();
  if (!path) return std::nullopt;
  const std::vector<Eigen::Vector2d> kept = merge_collinear(search.lines(*path));
  // Each vertex faces the next (the last, along its arrival); the first keeps the start heading.
  std::vector<Pose2> route;
  route.reserve(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const Eigen::Vector2d towards =
        i + 1 < kept.size() ? Eigen::Vector2d(kept[i + 1] - kept[i]) : Eigen::Vector2d(kept[i] - kept[i - 1]);
    route.push_back({kept[i].x(), kept[i].y(), i == 0 ? start.theta_rad : std::atan2(towards.y(), towards.x())});
  }
  return route;
}

// The any-heading route itself, driven vertex to vertex by a robot that turns on the spot
// (pivot at the centre): often drivable as it is, and then no tree is needed.
std::optional<std::vector<Pose2>> drive_as_is(const CollisionWorld& world, const DriveKinematics& k, const Pose2& start,
                                              const std::vector<Pose2>& free_route, double margin_m) {
  if (k.pivot_m.norm() > 0.0 || free_route.size() < 2) return std::nullopt;
  std::vector<Pose2> route{start};
  for (std::size_t i = 1; i < free_route.size(); ++i) {
    const Eigen::Vector2d from(route.back().x_m, route.back().y_m);
    const Eigen::Vector2d to(free_route[i].x_m, free_route[i].y_m);
    if ((to - from).norm() < 1e-6) continue;
    const auto heading = drive_is_clear(world, k, from, route.back().theta_rad, to, margin_m);
    if (!heading) return std::nullopt;
    route.push_back({to.x(), to.y(), *heading});
  }
  return route;
}

// Where a drivable route must thread through: along a route that may take any heading (found
// quickly, by RRTConnect), the tight spots — where the robot driving along it would keep less
// than `margin_m` + 0.3 m — are searched for the line (direction within ±20°, offset within
// ±0.5 m, then refined to 1° and 2 cm) that keeps the most clearance over ±0.4 m of its length. Points on that line
// before, in and after the spot, up to where the robot can turn onto it, make samples; the smallest such clearance is
// the bottleneck, which tells which margin is worth trying at all.
struct Passages {
  std::vector<Eigen::Vector2d> seeds;
  double bottleneck_m = std::numeric_limits<double>::infinity();
};

Passages find_passages(const CollisionWorld& world, const DriveKinematics& k, const std::vector<Pose2>& free_route,
                       double margin_m, const RouteParameters& parameters) {
  const auto aligned_clearance = [&](const Eigen::Vector2d& q, double direction) {
    double best = 0.0;
    for (const double sign : {1.0, -1.0}) {
      if (!k.reversible && sign != k.preferred_sign) continue;
      best = std::max(
          best, world.clearance(pose_with_point_at(q, wrap_angle(direction - k.drive_angle_rad(sign)), k.pivot_m)));
    }
    return best;
  };
  double turn_radius_m = 0.0;
  for (const auto& corner : world.footprint_corners({0.0, 0.0, 0.0}))
    turn_radius_m = std::max(turn_radius_m, (corner - k.pivot_m).norm());
  Passages out;
  const double spacing_m = parameters.passage_spacing_m;
  constexpr double kDegree_rad = std::numbers::pi / 180.0;
  for (std::size_t i = 1; i < free_route.size(); ++i) {
    const Eigen::Vector2d a(free_route[i - 1].x_m, free_route[i - 1].y_m);
    const Eigen::Vector2d b(free_route[i].x_m, free_route[i].y_m);
    const double length = (b - a).norm();
    if (length < 1e-6) continue;
    const double route_direction = std::atan2(b.y() - a.y(), b.x() - a.x());
    for (double s = 0.0; s < length; s += spacing_m) {
      const Eigen::Vector2d c = a + (b - a) * (s / length);
      if (aligned_clearance(c, route_direction) >= margin_m + parameters.passage_room_m) continue;
      double best = -1.0;
      Eigen::Vector2d best_point = c;
      double best_direction = route_direction;
      // `centre` by value: the refinement passes best_point, which the search overwrites.
      const auto search = [&](Eigen::Vector2d centre, double direction,
                              double turn_step,  // NOLINT(performance-unnecessary-value-param)
                              double offset_step) {
        // A coarse search (±20°, ±0.5 m) then a fine one around its best (±4°, ±0.1 m).
        constexpr int kTurnSteps = 4;
        constexpr int kOffsetSteps = 5;
        for (int turn = -kTurnSteps; turn <= kTurnSteps; ++turn) {
          const double d = direction + turn * turn_step;
          const Eigen::Vector2d normal(-std::sin(d), std::cos(d));
          const Eigen::Vector2d along(std::cos(d), std::sin(d));
          for (int offset = -kOffsetSteps; offset <= kOffsetSteps; ++offset) {
            const Eigen::Vector2d q = centre + offset * offset_step * normal;
            // The line, not the point: a spot next to a door must find the line through it.
            double v = std::numeric_limits<double>::infinity();
            for (int t = -2; t <= 2 && v > best; ++t) v = std::min(v, aligned_clearance(q + 0.2 * t * along, d));
            if (v > best) {
              best = v;
              best_point = q;
              best_direction = d;
            }
          }
        }
      };
      search(c, route_direction, 5.0 * kDegree_rad, 0.1);
      search(best_point, best_direction, 1.0 * kDegree_rad, 0.02);
      out.bottleneck_m = std::min(out.bottleneck_m, best);
      if (best < margin_m) continue;
      const Eigen::Vector2d along(std::cos(best_direction), std::sin(best_direction));
      // Also where the robot has room to turn onto the line: its footprint's farthest corner
      // from the pivot (1.18 m for S3/S4, whose pivot is off centre) plus some.
      for (const double t : {-1.0, 0.0, 1.0}) out.seeds.push_back(best_point + t * along);
      for (const double t : {turn_radius_m + 0.3, turn_radius_m + 1.0}) {
        out.seeds.push_back(best_point + t * along);
        out.seeds.push_back(best_point - t * along);
      }
    }
  }
  return out;
}

// Where the pivot tree finds no route, the robot may still get through by shuffling, as a car
// parks: the 1.5 m AGV's S3/S4 pivot, 0.88 m off centre, sweeps a 3.05 m circle in a full turn,
// but its body fits across the maze's 2 m corridors, and a few degrees of turn at a time with
// short drives between turn it there. Random samples almost never line up such a sequence; a
// hybrid A* over the pivot's position and heading whose edges are the follower's own motions
// (turn about the pivot by a few heading steps, drive one step either way) searches them
// systematically. It is complete at its resolution but slower than the tree where the tree
// finds a route, so plan_route tries it last.
class PivotLattice {
 public:
  PivotLattice(const CollisionWorld& world, const DriveKinematics& k, const Eigen::Vector2d& goal, double tolerance_m,
               double margin_m, const RouteParameters& parameters)
      : world_(world),
        grid_(world.clearance_grid()),
        k_(k),
        goal_(goal),
        tolerance_m_(tolerance_m),
        margin_m_(margin_m),
        parameters_(parameters),
        heading_step_rad_(2.0 * std::numbers::pi / parameters.lattice_heading_bins) {
    for (const auto& corner : world.footprint_corners({0.0, 0.0, 0.0}))
      turn_radius_m_ = std::max(turn_radius_m_, (corner - k.pivot_m).norm());
    circumradius_m_ = 0.5 * std::hypot(world.footprint().length_m, world.footprint().width_m);
    // Turns of up to just under a quarter turn: beyond it segment_drive would drive the other
    // way round instead, which is another edge.
    const int widest = (parameters.lattice_heading_bins - 1) / 4;
    for (const int j : {0, 1, 2, 4, 8, 16}) {
      if (j > widest) continue;
      turns_.push_back(j);
      if (j != 0) turns_.push_back(-j);
    }
    distance_to_goal();
  }

  // The pivot path from `start` to a node whose centre is within the tolerance of the goal.
  std::optional<std::vector<TreeNode>> search(const Pose2& start, long max_expansions,
                                              std::chrono::steady_clock::time_point deadline) const {
    std::vector<Node> nodes{{world_point(start, k_.pivot_m), start.theta_rad, bin_of(start.theta_rad), 0.0, -1, 0.0}};
    std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>> open;
    std::unordered_map<std::uint64_t, double> best_cost;
    open.emplace(estimate(nodes[0]), 0);
    for (long expanded = 0; !open.empty() && expanded < max_expansions; ++expanded) {
      if (expanded % 64 == 0 && std::chrono::steady_clock::now() >= deadline) return std::nullopt;
      const auto [f, index] = open.top();
      open.pop();
      const Node node = nodes[static_cast<std::size_t>(index)];
      if (node.cost > best_cost.try_emplace(key(node), node.cost).first->second) continue;  // stale
      if (centre_at_goal(node)) return path_to(nodes, index);
      expand(node, index, nodes, best_cost, open);
    }
    return std::nullopt;
  }

 private:
  struct Node {
    Eigen::Vector2d pivot;
    double heading_rad;
    int bin;
    double cost;
    int parent;
    double sign;  // of the drive that arrived here; 0 at the start
  };

  void expand(
      const Node& node, int index, std::vector<Node>& nodes, std::unordered_map<std::uint64_t, double>& best,
      std::priority_queue<std::pair<double, int>, std::vector<std::pair<double, int>>, std::greater<>>& open) const {
    const double step_m = parameters_.lattice_step_m;
    const int widest = turns_.empty() ? 0 : *std::max_element(turns_.begin(), turns_.end());
    const int left = clear_turn_steps(node, 1, widest);
    const int right = clear_turn_steps(node, -1, widest);
    for (const int j : turns_) {
      if (j > left || -j > right) continue;
      const int bin = ((node.bin + j) % parameters_.lattice_heading_bins + parameters_.lattice_heading_bins) %
                      parameters_.lattice_heading_bins;
      const double heading = bin * heading_step_rad_;
      const double turn = std::abs(wrap_angle(heading - node.heading_rad));
      if (turn >= 0.5 * std::numbers::pi - 1e-6 && k_.reversible) continue;
      // The route's check (turn_is_clear) cuts a turn into chords: where those are the scan's
      // steps, the scan has checked it; other turns (and the start's, off the steps) are
      // checked as the route will be.
      const bool scanned = node.parent >= 0 && turn_chords(std::abs(j) * heading_step_rad_) == std::abs(j);
      if (turn > 1e-12 && !scanned && !turn_clear(node.pivot, node.heading_rad, heading)) continue;
      for (const double sign : {1.0, -1.0}) {
        if (!k_.reversible && sign != k_.preferred_sign) continue;
        const double direction = heading + k_.drive_angle_rad(sign);
        const Eigen::Vector2d along(std::cos(direction), std::sin(direction));
        // Where a whole step would come too close, a quarter step (a start a few centimetres
        // from a wall has room for no more).
        double drive_m = step_m;
        Eigen::Vector2d to = node.pivot + drive_m * along;
        if (!drive_clear(node.pivot, to, heading)) {
          drive_m = 0.25 * step_m;
          to = node.pivot + drive_m * along;
          if (!drive_clear(node.pivot, to, heading)) continue;
        }
        const bool cusp = node.sign != 0.0 && sign != node.sign;
        Node next{to,
                  heading,
                  bin,
                  node.cost + drive_m + parameters_.lattice_turn_cost * turn_radius_m_ * turn +
                      (cusp ? parameters_.lattice_cusp_cost_m : 0.0),
                  index,
                  sign};
        const double h = estimate(next);
        if (!std::isfinite(h)) continue;
        auto [it, inserted] = best.try_emplace(key(next), next.cost);
        if (!inserted && it->second <= next.cost + 1e-12) continue;
        it->second = next.cost;
        nodes.push_back(next);
        open.emplace(next.cost + h, static_cast<int>(nodes.size()) - 1);
      }
    }
  }

  // How many heading steps the robot at `node` can turn towards `direction` (±1), up to `most`:
  // step by step, so each arc is checked once for all the turns that pass over it.
  int clear_turn_steps(const Node& node, int direction, int most) const {
    if (quickly_clear(pose_with_point_at(node.pivot, node.heading_rad, k_.pivot_m),
                      turn_sweep_m((most + 1) * heading_step_rad_))) {
      return most;
    }
    double from = node.heading_rad;
    for (int m = 1; m <= most; ++m) {
      const double to = (node.bin + direction * m) * heading_step_rad_;
      if (!turn_clear(node.pivot, from, to)) return m - 1;
      from = to;
    }
    return most;
  }

  // A motion whose every footprint point moves at most `sweep_m` is clear where the grid's lower
  // bound at its start leaves that much beyond the margin (most steps, away from walls);
  // otherwise the exact check decides.
  bool quickly_clear(const Pose2& from, double sweep_m) const {
    return grid_.footprint_clearance_lower_bound_m(from) >= margin_m_ + sweep_m;
  }
  // How far a turn's chords (interpolated in centre and heading) move a footprint point, plus
  // the sagitta turn_is_clear adds to the margin.
  double turn_sweep_m(double turn_rad) const {
    return (k_.pivot_m.norm() + circumradius_m_) * std::abs(turn_rad) +
           k_.pivot_m.norm() * kTurnChord_rad * kTurnChord_rad / 8.0;
  }
  bool turn_clear(const Eigen::Vector2d& pivot, double from_rad, double to_rad) const {
    const double sweep = turn_sweep_m(wrap_angle(to_rad - from_rad));
    return quickly_clear(pose_with_point_at(pivot, from_rad, k_.pivot_m), sweep) ||
           turn_is_clear(world_, pivot, k_.pivot_m, from_rad, to_rad, margin_m_);
  }
  bool drive_clear(const Eigen::Vector2d& from, const Eigen::Vector2d& to, double heading_rad) const {
    const Pose2 a = pose_with_point_at(from, heading_rad, k_.pivot_m);
    return quickly_clear(a, (to - from).norm()) ||
           check_motion(world_, a, pose_with_point_at(to, heading_rad, k_.pivot_m), margin_m_).free;
  }

  Eigen::Vector2d centre(const Node& n) const {
    const Pose2 p = pose_with_point_at(n.pivot, n.heading_rad, k_.pivot_m);
    return {p.x_m, p.y_m};
  }
  bool centre_at_goal(const Node& n) const { return (centre(n) - goal_).norm() <= tolerance_m_; }
  int bin_of(double heading_rad) const {
    const int n = parameters_.lattice_heading_bins;
    return (static_cast<int>(std::lround(heading_rad / heading_step_rad_)) % n + n) % n;
  }
  std::uint64_t key(const Node& n) const {
    const double cell = parameters_.lattice_cell_m;
    const auto column = static_cast<std::int64_t>(std::floor(n.pivot.x() / cell));
    const auto row = static_cast<std::int64_t>(std::floor(n.pivot.y() / cell));
    return (static_cast<std::uint64_t>(column & 0xFFFFFF) << 40) | (static_cast<std::uint64_t>(row & 0xFFFFFF) << 16) |
           static_cast<std::uint64_t>(n.bin);
  }
  // Weighted distance left for the centre through the grid (infinite: the centre cannot get
  // there at this margin, whatever the heading).
  double estimate(const Node& n) const {
    const auto [column, row] = grid_.cell(centre(n));
    const double d = goal_distance_m_[grid_.index(column, row)];
    return parameters_.lattice_heuristic_weight * std::max(0.0, d - tolerance_m_);
  }

  // Dijkstra from the goal over the cells where the centre has room for the half width plus the
  // margin (less the grid's error, so no valid pose is shut out).
  void distance_to_goal() {
    const Footprint& footprint = world_.footprint();
    const double needed_m =
        0.5 * std::min(footprint.length_m, footprint.width_m) + margin_m_ - 2.0 * grid_.error_bound_m();
    const std::size_t cells = static_cast<std::size_t>(grid_.columns()) * static_cast<std::size_t>(grid_.rows());
    goal_distance_m_.assign(cells, std::numeric_limits<float>::infinity());
    const auto [goal_column, goal_row] = grid_.cell(goal_);
    const std::size_t target = grid_.index(goal_column, goal_row);
    const double h = grid_.resolution_m();
    RadixHeap open;
    goal_distance_m_[target] = 0.0F;
    open.push(0, static_cast<std::uint32_t>(target));
    std::vector<std::uint8_t> closed(cells, 0);
    while (!open.empty()) {
      const std::size_t cell = open.pop();
      if (closed[cell] != 0) continue;
      closed[cell] = 1;
      for_each_neighbour(grid_, cell, [&](std::size_t next, double step_m) {
        if (closed[next] != 0 || grid_.clearance_m(next) < needed_m) return;
        const float d = goal_distance_m_[cell] + static_cast<float>(step_m);
        if (d < goal_distance_m_[next]) {
          goal_distance_m_[next] = d;
          open.push(static_cast<std::uint64_t>(d * (4096.0 / h)), static_cast<std::uint32_t>(next));
        }
      });
    }
  }

  static std::vector<TreeNode> path_to(const std::vector<Node>& nodes, int index) {
    std::vector<TreeNode> path;
    for (int i = index; i >= 0; i = nodes[static_cast<std::size_t>(i)].parent) {
      const Node& n = nodes[static_cast<std::size_t>(i)];
      path.push_back({n.pivot, n.heading_rad, n.parent});
    }
    std::reverse(path.begin(), path.end());
    return path;
  }

  const CollisionWorld& world_;
  const ClearanceGrid& grid_;
  const DriveKinematics& k_;
  Eigen::Vector2d goal_;
  double tolerance_m_;
  double margin_m_;
  const RouteParameters& parameters_;
  double heading_step_rad_;
  double turn_radius_m_ = 0.0;
  double circumradius_m_ = 0.0;
  std::vector<int> turns_;
  std::vector<float> goal_distance_m_;
};

std::optional<std::vector<Pose2>> plan_shuffle(const CollisionWorld& world, const DriveKinematics& k,
                                               const Pose2& start, const Eigen::Vector2d& goal, double tolerance_m,
                                               double margin_m, double time_s, const RouteParameters& parameters) {
  const PivotLattice lattice(world, k, goal, tolerance_m, margin_m, parameters);
  const auto path = lattice.search(start, parameters.lattice_expansions, deadline_after(time_s));
  if (!path) return std::nullopt;
  const DrivableTree tree(world, k, goal, tolerance_m, margin_m, parameters);
  // 40 steps (6.4 m at the default step): enough to straighten a corridor's zig-zag, and
  // cheap (tens of milliseconds).
  constexpr std::size_t kStraightenWindow = 40;
  const auto straight = tree.straighten(*path, kStraightenWindow);
  return tree.shortcut(straight ? *straight : *path);
}

}  // namespace

std::optional<std::vector<Pose2>> plan_route(const CollisionWorld& world, const Pose2& start,
                                             const Eigen::Vector2d& goal, double tolerance_m, double clearance_m,
                                             double time_s, const DriveKinematics* kinematics,
                                             const RouteParameters& parameters) {
  validate(parameters, "route parameters");
  // No margin beyond what the start and the roomiest goal heading have: they must be valid.
  const double room = std::min(world.clearance(start), world.best_clearance_at(goal));
  double margin = std::min(clearance_m, parameters.room_fraction * room);
  if (kinematics == nullptr) {
    for (int attempt = 0; attempt < 3; ++attempt) {
      if (auto route = plan_with_margin(world, start, goal, tolerance_m, margin, time_s)) return route;
      margin = attempt == 0 ? 0.5 * margin : 0.0;
    }
    return std::nullopt;
  }
  // A tracked route is followed to a few centimetres, so the margin halves down to a few
  // centimetres (RouteParameters::smallest_margin_m) but never to contact.
  const double smallest_margin_m =
      kinematics->pivot_m.norm() > 1e-3 ? parameters.smallest_margin_offset_pivot_m : parameters.smallest_margin_m;
  // Open ground: straight to the goal, or to the near edge of its tolerance.
  const Eigen::Vector2d start_xy(start.x_m, start.y_m);
  if ((goal - start_xy).norm() > tolerance_m) {
    for (const Eigen::Vector2d& end :
         {goal, Eigen::Vector2d(goal + (start_xy - goal).normalized() * 0.5 * tolerance_m)}) {
      if (auto route = drive_as_is(world, *kinematics, start, {start, {end.x(), end.y(), 0.0}}, margin)) return route;
    }
  }
  const ClearanceGrid& grid = world.clearance_grid();
  std::optional<std::vector<Pose2>> free_route;
  for (;;) {
    // The last try gets longer: where only a tight route exists, finding it is slower.
    const double budget_factor = margin <= smallest_margin_m ? parameters.last_budget_factor : 1.0;
    const SearchBudget tree_budget{budget_factor, parameters.tree_budget_fraction * budget_factor * time_s};
    // A guide route on the clearance grid comes first: it is a relaxation (where there is none
    // at this margin, there is no drivable one either, and the margin shrinks at once), it takes
    // milliseconds, and its tight spots say where the drivable route must thread through and
    // which margin they leave room for.
    // A route found at a larger margin keeps any smaller one too, so it is planned once.
    if (!free_route) {
      free_route = guide_route(world, grid, *kinematics, start, goal, 0.5 * tolerance_m, margin, parameters);
    }
    if (free_route) {
      if (auto route = drive_as_is(world, *kinematics, start, *free_route, margin)) return route;
      const Passages passages = find_passages(world, *kinematics, *free_route, margin, parameters);
      if (passages.bottleneck_m >= margin) {
        if (auto route = plan_drivable(world, *kinematics, start, goal, tolerance_m, margin, tree_budget,
                                       passages.seeds, parameters)) {
          return route;
        }
      } else if (margin > smallest_margin_m) {
        // Too tight somewhere on the way: skip straight to a margin the bottleneck leaves room
        // for (with room to hit the line: the search is on a grid).
        margin = std::max(smallest_margin_m, std::min(0.5 * margin, 0.6 * passages.bottleneck_m));
        continue;
      } else if (auto route = plan_drivable(world, *kinematics, start, goal, tolerance_m, margin, tree_budget,
                                            passages.seeds, parameters)) {
        return route;  // the bottleneck is an estimate on a grid: try anyway at the last margin
      }
    }
    if (margin <= smallest_margin_m) {
      if (!free_route) return std::nullopt;  // not even the centre gets through
      const double shuffle_margin_m =
          std::max(margin, std::min(parameters.lattice_smallest_margin_m, parameters.room_fraction * room));
      return plan_shuffle(world, *kinematics, start, goal, tolerance_m, shuffle_margin_m,
                          parameters.lattice_budget_factor * time_s, parameters);
    }
    margin = std::max(smallest_margin_m, 0.5 * margin);
  }
}

namespace {

double planar_length_m(const std::vector<Pose2>& route) {
  double length = 0.0;
  for (std::size_t i = 1; i < route.size(); ++i) {
    length += std::hypot(route[i].x_m - route[i - 1].x_m, route[i].y_m - route[i - 1].y_m);
  }
  return length;
}

// Points every `spacing` along the route after its start, without the goal (the mission's).
std::vector<Eigen::Vector2d> via_points(const std::vector<Pose2>& route, double spacing) {
  std::vector<Eigen::Vector2d> via;
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Eigen::Vector2d a(route[i - 1].x_m, route[i - 1].y_m);
    const Eigen::Vector2d b(route[i].x_m, route[i].y_m);
    const int pieces = std::max(1, static_cast<int>(std::ceil((b - a).norm() / spacing)));
    for (int k = 1; k <= pieces; ++k) via.push_back(a + (b - a) * (static_cast<double>(k) / pieces));
  }
  if (!via.empty()) via.pop_back();
  return via;
}

void append_leg(RunResult& total, const RunResult& leg, double offset_s) {
  for (TrajectorySample s : leg.trajectory) {
    s.time_s += offset_s;
    total.trajectory.push_back(s);
  }
  total.path_length_m += leg.path_length_m;
  total.collisions += leg.collisions;
  total.boundary_violations += leg.boundary_violations;
  total.safety_stops += leg.safety_stops;
  total.control_effort_N2m2s += leg.control_effort_N2m2s;
  total.steps += leg.steps;
  total.wall_time_s += leg.wall_time_s;
  total.min_clearance_m = std::min(total.min_clearance_m, leg.min_clearance_m);
  total.fdi.false_alarms += leg.fdi.false_alarms;
  for (FdiReport::Detection d : leg.fdi.detections) {
    d.fault_time_s += offset_s;
    if (d.detection_time_s) *d.detection_time_s += offset_s;
    const auto earlier = std::find_if(total.fdi.detections.begin(), total.fdi.detections.end(),
                                      [&](const FdiReport::Detection& e) { return e.wheel == d.wheel; });
    if (earlier == total.fdi.detections.end()) {
      total.fdi.detections.push_back(d);
    } else if (!earlier->detection_time_s && d.detection_time_s) {
      // A wheel that failed before this leg and was not reported in the earlier ones: its
      // latency counts from when it failed.
      earlier->detection_time_s = d.detection_time_s;
    }
  }
}

}  // namespace

HybridRunResult run_hybrid(const MecanumModel& model, const CollisionWorld& world, const FuzzyRuleBases& rules,
                           const Mission& mission, FaultSet initial, const std::vector<FaultEvent>& schedule,
                           const RunOptions& options, const HybridOptions& hybrid) {
  validate(options, "run options");
  validate(hybrid, "hybrid options");
  HybridRunResult out;
  RunResult& total = out.run;
  total.min_clearance_m = std::numeric_limits<double>::infinity();
  const FaultSet final_faults = faults_at(initial, schedule, std::numeric_limits<double>::infinity());
  total.faults = final_faults;
  total.paper_state = classify(final_faults);
  if (!analyze(model, final_faults).controllable) {
    // The closed loop refuses it with its message; nothing to plan for.
    total = run_closed_loop(model, world, rules, mission, initial, schedule, options);
    return out;
  }
  RobotState current{mission.start, options.start_twist};
  double elapsed = 0.0;
  double limit_s = options.max_sim_time_s;  // grows with each route when it fits the mission
  for (int attempt = 0;; ++attempt) {
    const FaultSet now = faults_at(initial, schedule, elapsed);
    const auto planning_start = std::chrono::steady_clock::now();
    const DriveKinematics kinematics = route_drive_kinematics(model, now);
    auto route = plan_route(world, current.pose, mission.goal, options.goal_tolerance_m, route_clearance_m(now, hybrid),
                            hybrid.route_time_s, hybrid.track_route ? &kinematics : nullptr, hybrid.route);
    out.planning_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - planning_start).count();
    if (!route) {
      total.outcome = Outcome::stuck;
      total.message = fmt::format("no route to the goal from ({:.2f}, {:.2f})", current.pose.x_m, current.pose.y_m);
      break;
    }
    out.routes.push_back(*route);
    limit_s = std::max(limit_s, elapsed + time_limit_s(model, options, now, planar_length_m(*route)));
    Mission leg = mission;
    leg.start = current.pose;
    leg.via_m = via_points(*route, hybrid.via_spacing_m);
    RunOptions o = options;
    o.via_radius_m = hybrid.via_radius_m;
    o.controller.influence_range_m = std::min(o.controller.influence_range_m, hybrid.influence_range_m);
    o.start_twist = current.twist;
    o.clock_start_s = options.clock_start_s + elapsed;
    o.stuck_time_s = hybrid.stuck_time_s;
    o.max_sim_time_s = std::max(limit_s - elapsed, o.control_period_s);
    o.time_limit_fits_mission = false;  // fitted to the route above
    o.seed = options.seed + static_cast<std::uint64_t>(attempt);
    if (hybrid.track_route) o.tracked_route = TrackedRoute{*route, now};
    std::vector<FaultEvent> later;
    for (const auto& e : schedule) {
      if (e.time_s > elapsed) later.push_back({e.time_s - elapsed, e.wheels});
    }
    const RunResult r = run_closed_loop(model, world, rules, leg, now, later, o);
    append_leg(total, r, elapsed);
    if (r.reached) total.time_to_goal_s = elapsed + r.time_to_goal_s;
    elapsed += r.time_s;
    current = r.final_state;
    total.outcome = r.outcome;
    total.reached = r.reached;
    total.message = r.reached ? fmt::format("reached the goal at t = {:.2f} s", total.time_to_goal_s) : r.message;
    if (r.outcome != Outcome::stuck || o.max_sim_time_s <= o.control_period_s) break;
    // A new fault re-plans for the wheels left (at most 4 times); being stuck uses up a re-plan.
    if (!r.route_invalidated) {
      if (out.replans >= hybrid.max_replans) break;
      ++out.replans;
    } else {
      ++out.fault_replans;
    }
  }
  if (out.replans > 0) total.message += fmt::format(" (after {} re-plan{})", out.replans, out.replans == 1 ? "" : "s");
  total.time_s = elapsed;
  total.final_state = current;
  if (!std::isfinite(total.min_clearance_m)) total.min_clearance_m = 0.0;
  total.wall_time_s += out.planning_time_s;
  return out;
}

}  // namespace faultnav
