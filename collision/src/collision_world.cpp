#include "faultnav/collision/collision_world.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/geometry/shape/box.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <mutex>
#include <numbers>

#include "faultnav/collision/clearance_grid.hpp"
#include "faultnav/collision/height_band.hpp"
#include "faultnav/collision/planar_distance.hpp"
#include "faultnav/core/error.hpp"
#include "faultnav/core/field_checks.hpp"
#include "faultnav/robot/mecanum_kinematics.hpp"
#include "part_grid.hpp"

namespace faultnav {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

fcl::Transform3d planar_transform(double x, double y, double z, double yaw) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = fcl::Vector3d(x, y, z);
  tf.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return tf;
}

// One convex planar piece of an obstacle as sliced through the height band (height_band.hpp).
struct PlanarPart {
  std::array<Eigen::Vector2d, kMaxPieceVertices> vertices;
  std::uint8_t count = 0;
  int obstacle = 0;
  BoundingCircle circle;
  [[nodiscard]] span<const Eigen::Vector2d> polygon() const { return {vertices.data(), count}; }
};

// The robot's box for one query. It is the query's own: FCL's CollisionObject constructor
// writes the geometry's local AABB, so one box shared by every query would be written by every
// thread that queries the world at once. Held by an owner-less shared_ptr (no allocation, no
// reference count); it is a base so that it is built before the object that points to it.
struct RobotBox {
  explicit RobotBox(const fcl::Vector3d& sides) : box(sides) {}
  fcl::Boxd box;
};

// The robot as the broadphase sees it, with the exact AABB of the rotated footprint. FCL's own
// computeAABB bounds a rotated box by the cube of its 3-D half diagonal (1.2 m for the omniRob
// against at most 0.69 m), which leaves the distance query's pruning needlessly weak.
class RobotObject : private RobotBox, public fcl::CollisionObjectd {
 public:
  RobotObject(const fcl::Vector3d& sides, const Pose2& pose, double cos_yaw, double sin_yaw)
      : RobotBox(sides),
        fcl::CollisionObjectd(std::shared_ptr<fcl::Boxd>(std::shared_ptr<void>(), &box),
                              transform(pose, cos_yaw, sin_yaw)) {
    const double hl = 0.5 * sides.x();
    const double hw = 0.5 * sides.y();
    const double ex = std::abs(cos_yaw) * hl + std::abs(sin_yaw) * hw;
    const double ey = std::abs(sin_yaw) * hl + std::abs(cos_yaw) * hw;
    const double hz = 0.5 * sides.z();
    aabb = fcl::AABBd(fcl::Vector3d(pose.x_m - ex, pose.y_m - ey, 0.5 - hz),
                      fcl::Vector3d(pose.x_m + ex, pose.y_m + ey, 0.5 + hz));
  }
  RobotObject(const RobotObject&) = delete;  // the object points into itself
  RobotObject& operator=(const RobotObject&) = delete;

 private:
  static fcl::Transform3d transform(const Pose2& pose, double c, double s) {
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = fcl::Vector3d(pose.x_m, pose.y_m, 0.5);
    tf.linear() << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
    return tf;
  }
};

struct DistanceQuery {
  const fcl::CollisionObjectd* robot = nullptr;
  const RectangleFrame* footprint = nullptr;
  const std::vector<PlanarPart>* parts = nullptr;
  PlanarDistance best{std::numeric_limits<double>::infinity(), {}, {}};
  int nearest_obstacle = -1;
  bool in_contact = false;
};

// Broadphase callback: exact planar distance to one candidate part; `dist` lets FCL prune.
bool distance_callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data, double& dist) {
  auto* query = static_cast<DistanceQuery*>(data);
  const fcl::CollisionObjectd* other = a == query->robot ? b : a;
  const auto& part = (*query->parts)[reinterpret_cast<std::uintptr_t>(other->getUserData())];
  // FCL's box test leaves many parts that are not near: the box of a turned footprint is much
  // larger than the footprint. The slack keeps the skips exact: a part skipped could not be
  // nearer even by rounding.
  const double beat_m = query->best.distance_m + 1e-9;
  const PlanarSeparation separation = is_farther_than(*query->footprint, part.circle, beat_m)
                                          ? PlanarSeparation{false, true, {}}
                                          : rectangle_polygon_separation(*query->footprint, part.polygon(), beat_m);
  if (separation.beyond) {
    dist = query->best.distance_m;
    return false;
  }
  if (separation.overlap) {
    const Eigen::Vector2d& centre = query->footprint->rectangle().center;
    query->best = {0.0, centre, centre};
    query->nearest_obstacle = part.obstacle;
    query->in_contact = true;
    dist = 0.0;
    return true;
  }
  const PlanarDistance& d = separation.distance;
  if (d.distance_m < query->best.distance_m) {
    query->best = d;
    query->nearest_obstacle = part.obstacle;
  }
  dist = query->best.distance_m;
  return dist <= 0.0;
}

struct ContactQuery {
  const fcl::CollisionObjectd* robot = nullptr;
  const RectangleFrame* footprint = nullptr;
  const std::vector<PlanarPart>* parts = nullptr;
  bool contact = false;
};

// Broadphase callback for contact: the exact planar overlap test on one candidate part.
bool contact_callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data) {
  auto* query = static_cast<ContactQuery*>(data);
  const fcl::CollisionObjectd* other = a == query->robot ? b : a;
  const auto& part = (*query->parts)[reinterpret_cast<std::uintptr_t>(other->getUserData())];
  query->contact = rectangle_polygon_separation(*query->footprint, part.polygon()).overlap;
  return query->contact;
}

// A part's box in the plane.
detail::Box2 part_box(const PlanarPart& part) {
  detail::Box2 box{part.vertices[0], part.vertices[0]};
  for (const auto& v : part.polygon()) {
    box.lo = box.lo.cwiseMin(v);
    box.hi = box.hi.cwiseMax(v);
  }
  return box;
}

std::shared_ptr<fcl::Boxd> aabb_box(const PlanarPart& part, fcl::Transform3d& at) {
  const detail::Box2 box = part_box(part);
  const Eigen::Vector2d size = (box.hi - box.lo).cwiseMax(1e-9);
  at = planar_transform(0.5 * (box.lo.x() + box.hi.x()), 0.5 * (box.lo.y() + box.hi.y()), 0.5, 0.0);
  return std::make_shared<fcl::Boxd>(size.x(), size.y(), 1.0);
}

}  // namespace

struct CollisionWorld::Impl {
  Bounds2 bounds;
  std::vector<Obstacle> obstacles;
  Footprint footprint;
  HeightBand band;
  std::vector<BandCounts> band_counts;  // per obstacle
  // Contact and distance: every obstacle as convex planar parts (its slice through the band),
  // culled by FCL's AABB tree and tested exactly in the plane.
  std::vector<PlanarPart> parts;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> part_objects;
  fcl::DynamicAABBTreeCollisionManagerd distance_manager;
  detail::PartGrid part_grid;  // the parts' boxes, for gathering the parts near a point
  fcl::Vector3d robot_sides = fcl::Vector3d::Zero();
  std::size_t triangles = 0;
  mutable std::once_flag grid_once;
  mutable std::unique_ptr<ClearanceGrid> grid;

  // The robot box spans z [−0.5, 1.5] around obstacles normalised to [0, 1].
  [[nodiscard]] RobotObject robot_at(const Pose2& pose, double cos_yaw, double sin_yaw) const {
    return {robot_sides, pose, cos_yaw, sin_yaw};
  }
  [[nodiscard]] RectangleFrame frame_at(const Pose2& pose, double cos_yaw, double sin_yaw) const {
    return {{Eigen::Vector2d(pose.x_m, pose.y_m), pose.theta_rad, 0.5 * footprint.length_m, 0.5 * footprint.width_m},
            cos_yaw,
            sin_yaw};
  }
};

namespace {

void require_plausible(const Bounds2& bounds, const Footprint& footprint) {
  if (!(bounds.x_max_m > bounds.x_min_m && bounds.y_max_m > bounds.y_min_m) || !std::isfinite(bounds.width_m()) ||
      !std::isfinite(bounds.height_m())) {
    throw Error(fmt::format("bounds: [{}, {}, {}, {}] is not a non-empty finite rectangle", bounds.x_min_m,
                            bounds.y_min_m, bounds.x_max_m, bounds.y_max_m));
  }
  if (!(footprint.length_m > 0 && footprint.width_m > 0)) throw Error("footprint: length and width must be > 0");
}

// The band an obstacle is read through: the world's, with the obstacle's own limits.
HeightBand band_of(const Obstacle& obstacle, const HeightBand& world_band) {
  HeightBand band = world_band;
  if (obstacle.min_obstacle_height_m) band.min_obstacle_height_m = *obstacle.min_obstacle_height_m;
  if (obstacle.max_obstacle_height_m) band.max_obstacle_height_m = *obstacle.max_obstacle_height_m;
  validate(band, fmt::format("obstacle '{}'", obstacle.name));
  return band;
}

SlicedObstacle slice(const Obstacle& obstacle, const HeightBand& band) {
  if (const auto* box = std::get_if<BoxObstacle>(&obstacle.shape)) {
    if (!(box->length_m > 0 && box->width_m > 0 && box->height_m > 0)) {
      throw Error(fmt::format("obstacle '{}': box sizes must be > 0", obstacle.name));
    }
    return slice_box(*box, band);
  }
  const auto& mesh = std::get<TriangleMesh>(obstacle.shape);
  if (mesh.triangles.empty()) throw Error(fmt::format("{}: mesh has no triangles", mesh.source));
  return slice_mesh(mesh, band);
}

}  // namespace

CollisionWorld::CollisionWorld(Bounds2 bounds, std::vector<Obstacle> obstacles, Footprint footprint, HeightBand band)
    : impl_(std::make_unique<Impl>()) {
  require_plausible(bounds, footprint);
  validate(band, "height band");
  impl_->bounds = bounds;
  impl_->footprint = footprint;
  impl_->band = band;
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const SlicedObstacle sliced = slice(obstacles[i], band_of(obstacles[i], band));
    impl_->band_counts.push_back(sliced.counts);
    if (const auto* mesh = std::get_if<TriangleMesh>(&obstacles[i].shape)) impl_->triangles += mesh->triangles.size();
    for (const PlanarPiece& piece : sliced.pieces) {
      if (piece.size() > kMaxPieceVertices) {
        throw Error(fmt::format("obstacle '{}': a sliced piece has {} vertices (at most {})", obstacles[i].name,
                                piece.size(), kMaxPieceVertices));
      }
      PlanarPart part;
      std::copy(piece.begin(), piece.end(), part.vertices.begin());
      part.count = static_cast<std::uint8_t>(piece.size());
      part.circle = bounding_circle(part.polygon());
      part.obstacle = static_cast<int>(i);
      impl_->parts.push_back(part);
    }
  }
  for (std::size_t p = 0; p < impl_->parts.size(); ++p) {
    fcl::Transform3d at;
    auto box = aabb_box(impl_->parts[p], at);
    auto object = std::make_unique<fcl::CollisionObjectd>(box, at);
    object->setUserData(reinterpret_cast<void*>(static_cast<std::uintptr_t>(p)));
    object->computeAABB();
    impl_->part_objects.push_back(std::move(object));
  }
  impl_->robot_sides = fcl::Vector3d(footprint.length_m, footprint.width_m, 2.0);
  std::vector<fcl::CollisionObjectd*> raw;
  raw.reserve(impl_->part_objects.size());
  for (auto& o : impl_->part_objects) raw.push_back(o.get());
  impl_->distance_manager.registerObjects(raw);
  impl_->distance_manager.setup();
  std::vector<detail::Box2> boxes;
  boxes.reserve(impl_->parts.size());
  for (const PlanarPart& part : impl_->parts) boxes.push_back(part_box(part));
  impl_->part_grid = detail::PartGrid(std::move(boxes));
  impl_->obstacles = std::move(obstacles);
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

const Bounds2& CollisionWorld::bounds() const {
  return impl_->bounds;
}
const std::vector<Obstacle>& CollisionWorld::obstacles() const {
  return impl_->obstacles;
}
const Footprint& CollisionWorld::footprint() const {
  return impl_->footprint;
}
std::size_t CollisionWorld::triangle_count() const {
  return impl_->triangles;
}
const HeightBand& CollisionWorld::band() const {
  return impl_->band;
}
const std::vector<BandCounts>& CollisionWorld::band_counts() const {
  return impl_->band_counts;
}

const ClearanceGrid& CollisionWorld::clearance_grid() const {
  std::call_once(impl_->grid_once, [this] {
    impl_->grid = std::make_unique<ClearanceGrid>(*this, ClearanceGrid::default_resolution_m(impl_->bounds));
  });
  return *impl_->grid;
}

std::size_t CollisionWorld::ground_polygon_count() const {
  return impl_->parts.size();
}

std::vector<span<const Eigen::Vector2d>> CollisionWorld::ground_polygons() const {
  std::vector<span<const Eigen::Vector2d>> out;
  out.reserve(impl_->parts.size());
  for (const PlanarPart& part : impl_->parts) out.push_back(part.polygon());
  return out;
}

std::vector<span<const Eigen::Vector2d>> CollisionWorld::ground_polygons_near(const Eigen::Vector2d& centre_m,
                                                                              double radius_m) const {
  std::vector<span<const Eigen::Vector2d>> out;
  for (const GroundPart& part : ground_parts_near(centre_m, radius_m)) out.push_back(part.polygon);
  return out;
}

std::vector<GroundPart> CollisionWorld::ground_parts_near(const Eigen::Vector2d& centre_m, double radius_m) const {
  if (impl_->parts.empty() || !(radius_m >= 0.0) || !centre_m.allFinite()) return {};
  const detail::Box2 region{centre_m.array() - radius_m, centre_m.array() + radius_m};
  std::vector<GroundPart> found;
  impl_->part_grid.for_each_overlapping(region, [&](std::uint32_t i) {
    const PlanarPart& part = impl_->parts[i];
    found.push_back({part.polygon(), part.circle});
  });
  return found;
}

namespace {
// A pose with a NaN or infinite coordinate is nowhere: in collision, at distance 0.
NearestObstacle nowhere(const Pose2& pose) {
  NearestObstacle out;
  out.in_collision = true;
  out.distance_m = 0.0;
  out.point_on_robot = Eigen::Vector2d(pose.x_m, pose.y_m);
  out.point_on_obstacle = out.point_on_robot;
  return out;
}
}  // namespace

std::array<Eigen::Vector2d, 4> CollisionWorld::footprint_corners(const Pose2& pose) const {
  BoxObstacle box;
  box.center_x_m = pose.x_m;
  box.center_y_m = pose.y_m;
  box.length_m = impl_->footprint.length_m;
  box.width_m = impl_->footprint.width_m;
  box.yaw_rad = pose.theta_rad;
  return corners(box);
}

bool CollisionWorld::inside_bounds(const Pose2& pose) const {
  if (!is_finite(pose)) return false;
  for (const auto& p : footprint_corners(pose)) {
    if (!impl_->bounds.contains(p.x(), p.y())) return false;
  }
  return true;
}

bool CollisionWorld::collides_with_obstacle(const Pose2& pose) const {
  if (!is_finite(pose)) return true;
  if (impl_->parts.empty()) return false;
  const double c = std::cos(pose.theta_rad);
  const double s = std::sin(pose.theta_rad);
  RobotObject robot = impl_->robot_at(pose, c, s);
  const RectangleFrame footprint = impl_->frame_at(pose, c, s);
  ContactQuery query{&robot, &footprint, &impl_->parts};
  impl_->distance_manager.collide(&robot, &query, contact_callback);
  return query.contact;
}

bool CollisionWorld::is_valid(const Pose2& pose) const {
  return is_finite(pose) && inside_bounds(pose) && !collides_with_obstacle(pose);
}

NearestObstacle CollisionWorld::nearest_obstacle(const Pose2& pose) const {
  if (!is_finite(pose)) return nowhere(pose);
  NearestObstacle out;
  out.distance_m = kInfinity;
  out.point_on_robot = Eigen::Vector2d(pose.x_m, pose.y_m);
  if (impl_->parts.empty()) return out;
  // Contact and distance come from the same planar parts (overlap by separating axes), so
  // they always agree; FCL's own distance would report −1 without points in contact.
  const double c = std::cos(pose.theta_rad);
  const double s = std::sin(pose.theta_rad);
  RobotObject robot = impl_->robot_at(pose, c, s);
  const RectangleFrame footprint = impl_->frame_at(pose, c, s);
  DistanceQuery query;
  query.robot = &robot;
  query.footprint = &footprint;
  query.parts = &impl_->parts;
  impl_->distance_manager.distance(&robot, &query, distance_callback);
  if (query.in_contact) {
    out.in_collision = true;
    out.distance_m = 0.0;
    out.obstacle_index = query.nearest_obstacle;
    return out;
  }
  out.distance_m = query.best.distance_m;
  out.point_on_robot = query.best.on_rectangle;
  out.point_on_obstacle = query.best.on_polygon;
  out.obstacle_index = query.nearest_obstacle;
  const Eigen::Vector2d direction = out.point_on_obstacle - out.point_on_robot;
  const Eigen::Vector2d toward =
      direction.squaredNorm() > 0 ? direction : out.point_on_obstacle - Eigen::Vector2d(pose.x_m, pose.y_m);
  out.bearing_rad = wrap_angle(std::atan2(toward.y(), toward.x()) - pose.theta_rad);
  return out;
}

NearestObstacle CollisionWorld::nearest(const Pose2& pose) const {
  if (!is_finite(pose)) return nowhere(pose);
  // The boundary: the nearest point of a convex footprint to a bounding line is a corner.
  NearestObstacle boundary;
  boundary.distance_m = kInfinity;
  const Bounds2& b = impl_->bounds;
  for (const auto& p : footprint_corners(pose)) {
    const std::array<std::pair<double, Eigen::Vector2d>, 4> gaps{{
        {p.x() - b.x_min_m, Eigen::Vector2d(b.x_min_m, p.y())},
        {b.x_max_m - p.x(), Eigen::Vector2d(b.x_max_m, p.y())},
        {p.y() - b.y_min_m, Eigen::Vector2d(p.x(), b.y_min_m)},
        {b.y_max_m - p.y(), Eigen::Vector2d(p.x(), b.y_max_m)},
    }};
    for (const auto& [gap, foot] : gaps) {
      if (gap < boundary.distance_m) {
        boundary.distance_m = gap;
        boundary.point_on_robot = p;
        boundary.point_on_obstacle = foot;
      }
    }
  }
  const Eigen::Vector2d outward = boundary.point_on_obstacle - boundary.point_on_robot;
  boundary.bearing_rad = wrap_angle(std::atan2(outward.y(), outward.x()) - pose.theta_rad);
  if (boundary.distance_m <= 0.0) {
    boundary.in_collision = true;
    boundary.distance_m = 0.0;
    return boundary;
  }
  NearestObstacle obstacle = nearest_obstacle(pose);
  return obstacle.distance_m <= boundary.distance_m ? obstacle : boundary;
}

double CollisionWorld::clearance(const Pose2& pose) const {
  return nearest(pose).distance_m;
}

bool CollisionWorld::fits_at_some_heading(const Eigen::Vector2d& position_m) const {
  for (int k = 0; k < kPointHeadings; ++k) {
    if (is_valid({position_m.x(), position_m.y(), k * 2.0 * std::numbers::pi / kPointHeadings})) return true;
  }
  return false;
}

double CollisionWorld::best_clearance_at(const Eigen::Vector2d& position_m) const {
  double best = 0.0;
  for (int k = 0; k < kPointHeadings; ++k) {
    best = std::max(best, clearance({position_m.x(), position_m.y(), k * 2.0 * std::numbers::pi / kPointHeadings}));
  }
  return best;
}

}  // namespace faultnav
