#include "pivot_tree.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <random>

namespace faultnav::detail {

namespace {

// Uniform draws from one Mersenne twister, as ompl::RNG(seed) makes them (so the tree's routes
// are those it planned when it drew from OMPL).
class UniformDraws {
 public:
  explicit UniformDraws(std::uint_fast32_t seed) : generator_(seed) {}
  double unit() { return unit_(generator_); }
  double real(double lower, double upper) { return (upper - lower) * unit_(generator_) + lower; }
  int integer(int lower, int upper) {
    const auto r = static_cast<int>(std::floor(real(lower, static_cast<double>(upper) + 1.0)));
    return std::min(r, upper);
  }

 private:
  std::mt19937 generator_;
  std::uniform_real_distribution<> unit_{0.0, 1.0};
};

}  // namespace

PivotTree::PivotTree(const PivotMotion& motion, const TreeParameters& parameters, std::uint64_t seed)
    : motion_(motion), parameters_(parameters), seed_(seed), pivots_(motion.world().bounds()) {
  const Bounds2& b = motion.world().bounds();
  hop_m_ = std::clamp(parameters.hop_fraction * std::hypot(b.x_max_m - b.x_min_m, b.y_max_m - b.y_min_m),
                      parameters.min_hop_m, parameters.max_hop_m);
}

std::optional<std::vector<PivotNode>> PivotTree::grow(const Pose2& start, const std::vector<Eigen::Vector2d>& seeds,
                                                      long max_samples, const SearchLimit& limit) {
  const std::vector<Eigen::Vector2d> samples = guide_samples(start, seeds);
  tree_.clear();
  turns_.clear();
  pivots_.clear();
  add_node({world_point(start, motion_.kinematics().pivot_m), start.theta_rad, -1});
  UniformDraws draws(sample_seed(start));
  int reached = motion_.at_goal(tree_[0].pivot, tree_[0].heading_rad) ? 0 : -1;
  const Bounds2& bounds = motion_.world().bounds();
  constexpr long kSamplesPerClockRead = 16;
  for (long drawn = 0; reached < 0 && drawn < max_samples; ++drawn) {
    if (drawn % kSamplesPerClockRead == 0 && limit.reached()) break;
    const double draw = draws.unit();
    const bool toward_goal = draw < parameters_.goal_bias;
    Eigen::Vector2d sample = toward_goal ? motion_.goal()
                                         : Eigen::Vector2d(draws.real(bounds.x_min_m, bounds.x_max_m),
                                                           draws.real(bounds.y_min_m, bounds.y_max_m));
    if (!toward_goal && draw < parameters_.goal_bias + parameters_.seed_bias && !samples.empty()) {
      sample = samples[static_cast<std::size_t>(draws.integer(0, static_cast<int>(samples.size()) - 1))];
    }
    const std::size_t nearest = pivots_.nearest(sample);
    if (toward_goal) sample = motion_.goal_pivot_from(tree_[nearest]);
    reached = extend(nearest, sample);
  }
  if (reached < 0) return std::nullopt;
  std::vector<PivotNode> path;
  for (int i = reached; i >= 0; i = tree_[static_cast<std::size_t>(i)].parent) {
    path.push_back(tree_[static_cast<std::size_t>(i)]);
  }
  std::reverse(path.begin(), path.end());
  return path;
}

// Seeded by the problem (and the caller's seed), not by how many generators the process made
// before: a case gives the same route alone (`run`) as in a batch (`verify`, any --jobs).
std::uint_fast32_t PivotTree::sample_seed(const Pose2& start) const {
  std::uint64_t h = 0x9e3779b97f4a7c15ULL ^ seed_;
  const Eigen::Vector2d& goal = motion_.goal();
  for (const double v :
       {start.x_m, start.y_m, start.theta_rad, goal.x(), goal.y(), motion_.tolerance_m(), motion_.margin_m()}) {
    h ^= std::bit_cast<std::uint64_t>(v) + 0x9e3779b97f4a7c15ULL + (h << 6) + (h >> 2);
  }
  return static_cast<std::uint_fast32_t>(h ^ (h >> 32));
}

std::vector<Eigen::Vector2d> PivotTree::guide_samples(const Pose2& start,
                                                      const std::vector<Eigen::Vector2d>& seeds) const {
  const DriveKinematics& k = motion_.kinematics();
  std::vector<Eigen::Vector2d> samples = seeds;
  // Approach lines: the directions from which the robot, driving in, fits at the goal with
  // the margin (near a wall only some do); points on them are samples too.
  constexpr int kApproachDirections = 16;  // every 22.5°: a door's axis is within 11° of one
  for (int i = 0; i < kApproachDirections; ++i) {
    const double direction = i * 2.0 * std::numbers::pi / kApproachDirections;
    const Eigen::Vector2d along(std::cos(direction), std::sin(direction));
    for (const double sign : {1.0, -1.0}) {
      const double heading = wrap_angle(direction - k.drive_angle_rad(sign));
      const Eigen::Vector2d q = motion_.goal() + world_point({0.0, 0.0, heading}, k.pivot_m);
      if (check_motion(motion_.world(), pose_with_point_at(q - along, heading, k.pivot_m),
                       pose_with_point_at(q, heading, k.pivot_m), motion_.margin_m())
              .free) {
        samples.push_back(q - along);
        samples.push_back(q - 2.5 * along);
      }
    }
  }
  // Escape lines: where the robot has no room to turn (an offset pivot sweeps a 2.4 m
  // circle), it can only drive along its drive axis, which random samples never hit exactly.
  const Eigen::Vector2d start_pivot = world_point(start, k.pivot_m);
  for (const double sign : {1.0, -1.0}) {
    if (!k.reversible && sign != k.preferred_sign) continue;
    const double direction = start.theta_rad + k.drive_angle_rad(sign);
    for (const double distance_m : {0.5, 1.0, 2.0, 4.0}) {
      samples.push_back(start_pivot + distance_m * Eigen::Vector2d(std::cos(direction), std::sin(direction)));
    }
  }
  return samples;
}

void PivotTree::add_node(const PivotNode& node) {
  tree_.push_back(node);
  turns_.emplace_back();
  pivots_.add(node.pivot);
}

// Extends toward the sample in hops of at most hop_m_ until it is reached or blocked (as
// RRT-Connect does): only the first hop turns, so corridors are explored quickly. Then, from
// the newest node, tries the goal straight away (open maps need no more). The node at the
// goal, or -1.
int PivotTree::extend(std::size_t nearest, const Eigen::Vector2d& sample) {
  constexpr int kMostHops = 1000;
  for (int hop = 0; hop < kMostHops; ++hop) {
    const PivotNode from = tree_[nearest];
    const double gap = (sample - from.pivot).norm();
    if (gap < 1e-3) break;
    const Eigen::Vector2d target =
        gap > hop_m_ ? Eigen::Vector2d(from.pivot + (sample - from.pivot) * (hop_m_ / gap)) : sample;
    const auto heading = motion_.clear(from, target, turns_[nearest]);
    if (!heading) break;
    add_node({target, *heading, static_cast<int>(nearest)});
    nearest = tree_.size() - 1;
    if (motion_.at_goal(target, *heading)) return static_cast<int>(nearest);
    if (gap <= hop_m_) break;
  }
  if (nearest + 1 == tree_.size() && tree_.size() > 1) {
    const PivotNode from = tree_[nearest];
    const Eigen::Vector2d target = motion_.goal_pivot_from(from);
    if (const auto heading = motion_.clear(from, target, turns_[nearest]);
        heading && motion_.at_goal(target, *heading)) {
      add_node({target, *heading, static_cast<int>(nearest)});
      return static_cast<int>(tree_.size()) - 1;
    }
  }
  return -1;
}

}  // namespace faultnav::detail
