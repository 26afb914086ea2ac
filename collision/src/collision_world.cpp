#include "faultnav/collision/collision_world.hpp"

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/broadphase/default_broadphase_callbacks.h>
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "faultnav/robot/error.hpp"
#include "faultnav/robot/mecanum_kinematics.hpp"

namespace faultnav {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

fcl::Transform3d planar_transform(double x, double y, double z, double yaw) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = fcl::Vector3d(x, y, z);
  tf.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return tf;
}

using Mesh = fcl::BVHModel<fcl::OBBRSSd>;

std::shared_ptr<Mesh> mesh_of(const std::vector<fcl::Vector3d>& vertices, const std::vector<fcl::Triangle>& triangles) {
  auto model = std::make_shared<Mesh>();
  model->beginModel();
  model->addSubModel(vertices, triangles);
  model->endModel();
  model->computeLocalAABB();
  return model;
}

// A centred length × width box between z_lo and z_hi, as 12 triangles.
std::shared_ptr<Mesh> box_mesh(double length, double width, double z_lo, double z_hi) {
  std::vector<fcl::Vector3d> v;
  for (const double z : {z_lo, z_hi}) {
    for (const auto& [x, y] : {std::pair{0.5, 0.5}, {-0.5, 0.5}, {-0.5, -0.5}, {0.5, -0.5}}) {
      v.emplace_back(x * length, y * width, z);
    }
  }
  const std::array<std::array<int, 4>, 6> quads{{{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}}};
  std::vector<fcl::Triangle> t;
  for (const auto& q : quads) {
    t.emplace_back(q[0], q[1], q[2]);
    t.emplace_back(q[0], q[2], q[3]);
  }
  return mesh_of(v, t);
}

struct DistanceQuery {
  const fcl::CollisionObjectd* robot = nullptr;
  fcl::DistanceRequestd request;
  double best = kInfinity;
  Eigen::Vector3d on_robot = Eigen::Vector3d::Zero();
  Eigen::Vector3d on_obstacle = Eigen::Vector3d::Zero();
  const fcl::CollisionObjectd* nearest = nullptr;
};

// Broadphase callback: exact distance for one candidate pair, keeping the nearest points
// straight (FCL may swap its arguments internally, so read result.o1).
bool distance_callback(fcl::CollisionObjectd* a, fcl::CollisionObjectd* b, void* data, double& dist) {
  auto* query = static_cast<DistanceQuery*>(data);
  const fcl::CollisionObjectd* robot = query->robot;
  const fcl::CollisionObjectd* other = a == robot ? b : a;
  fcl::DistanceResultd result;
  double d = 0.0;
  Eigen::Vector3d on_robot = robot->getTranslation();
  Eigen::Vector3d on_other = other->getTranslation();
  try {
    fcl::distance(robot, other, query->request, result);
    d = result.min_distance;
    const bool robot_first = result.o1 == robot->collisionGeometry().get();
    on_robot = result.nearest_points[robot_first ? 0 : 1];
    on_other = result.nearest_points[robot_first ? 1 : 0];
  } catch (const std::exception&) {
    d = 0.0;  // a solver failure is treated as contact: never report false clearance
  }
  if (d < query->best) {
    query->best = std::max(d, 0.0);
    query->on_robot = on_robot;
    query->on_obstacle = on_other;
    query->nearest = other;
  }
  dist = query->best;
  return query->best <= 0.0;
}

}  // namespace

struct CollisionWorld::Impl {
  Bounds2 bounds;
  std::vector<Obstacle> obstacles;
  Footprint footprint;
  // Two views of every obstacle: exact primitives for contact (FCL's box–box test is SAT
  // based and exact; a mesh is only a surface, so a box swallowed whole would be missed), and
  // BVH meshes for distance (exact triangle distances; GJK box–box distance is not).
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> contact_objects;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> distance_objects;
  fcl::DynamicAABBTreeCollisionManagerd contact_manager;
  fcl::DynamicAABBTreeCollisionManagerd distance_manager;
  std::shared_ptr<fcl::Boxd> robot_solid;
  std::shared_ptr<Mesh> robot_surface;
  std::size_t triangles = 0;

  [[nodiscard]] static fcl::CollisionObjectd robot_at(const std::shared_ptr<fcl::CollisionGeometryd>& shape,
                                                      const Pose2& pose) {
    fcl::CollisionObjectd robot(shape, planar_transform(pose.x_m, pose.y_m, 0.0, pose.theta_rad));
    robot.computeAABB();
    return robot;
  }
  [[nodiscard]] int index_of(const fcl::CollisionObjectd* object) const {
    return object == nullptr ? -1 : static_cast<int>(reinterpret_cast<std::intptr_t>(object->getUserData()));
  }
};

CollisionWorld::CollisionWorld(Bounds2 bounds, std::vector<Obstacle> obstacles, Footprint footprint)
    : impl_(std::make_unique<Impl>()) {
  if (!(bounds.x_max_m > bounds.x_min_m && bounds.y_max_m > bounds.y_min_m) || !std::isfinite(bounds.width_m()) ||
      !std::isfinite(bounds.height_m())) {
    throw Error(fmt::format("bounds: [{}, {}, {}, {}] is not a non-empty finite rectangle", bounds.x_min_m,
                            bounds.y_min_m, bounds.x_max_m, bounds.y_max_m));
  }
  if (!(footprint.length_m > 0 && footprint.width_m > 0)) throw Error("footprint: length and width must be > 0");
  impl_->bounds = bounds;
  impl_->footprint = footprint;
  // Planar semantics: every obstacle is given the same vertical extent [0, 1] m (x and y are
  // kept, z is mapped affinely), and the robot box spans [−0.5, 1.5] m. The 3-D distance is
  // then exactly the planar one, whatever the walls' real heights or offsets, and no shape
  // is tall and thin. Boxes are BVH meshes too: FCL 0.7's GJK box–box distance is off by up
  // to decimetres (fcl issue #508; measured against the analytic reference in the tests),
  // while mesh–mesh distance uses exact triangle–triangle distances.
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    std::shared_ptr<fcl::CollisionGeometryd> solid;
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    if (const auto* box = std::get_if<BoxObstacle>(&obstacles[i].shape)) {
      if (!(box->length_m > 0 && box->width_m > 0 && box->height_m > 0)) {
        throw Error(fmt::format("obstacle '{}': box sizes must be > 0", obstacles[i].name));
      }
      geometry = box_mesh(box->length_m, box->width_m, 0.0, 1.0);
      solid = std::make_shared<fcl::Boxd>(box->length_m, box->width_m, 1.0);
      tf = planar_transform(box->center_x_m, box->center_y_m, 0.0, box->yaw_rad);
    } else {
      const auto& mesh = std::get<TriangleMesh>(obstacles[i].shape);
      if (mesh.triangles.empty()) throw Error(fmt::format("{}: mesh has no triangles", mesh.source));
      double z_lo = std::numeric_limits<double>::infinity();
      double z_hi = -z_lo;
      for (const auto& v : mesh.vertices) {
        z_lo = std::min(z_lo, v.z());
        z_hi = std::max(z_hi, v.z());
      }
      const double z_span = z_hi - z_lo;
      std::vector<fcl::Vector3d> vertices;
      vertices.reserve(mesh.vertices.size());
      for (const auto& v : mesh.vertices) {
        vertices.emplace_back(v.x(), v.y(), z_span > 0 ? (v.z() - z_lo) / z_span : 0.5);
      }
      std::vector<fcl::Triangle> tris;
      tris.reserve(mesh.triangles.size());
      for (const auto& t : mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
      impl_->triangles += mesh.triangles.size();
      geometry = mesh_of(vertices, tris);
      solid = geometry;
    }
    const auto add = [i](auto& list, const std::shared_ptr<fcl::CollisionGeometryd>& shape, fcl::Transform3d at) {
      auto object = std::make_unique<fcl::CollisionObjectd>(shape, at);
      object->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(i)));
      object->computeAABB();
      list.push_back(std::move(object));
    };
    add(impl_->distance_objects, geometry, tf);
    fcl::Transform3d solid_tf = tf;
    if (solid != geometry) solid_tf.translation().z() = 0.5;  // fcl::Box is centred
    add(impl_->contact_objects, solid, solid_tf);
  }
  impl_->robot_surface = box_mesh(footprint.length_m, footprint.width_m, -0.5, 1.5);
  impl_->robot_solid = std::make_shared<fcl::Boxd>(footprint.length_m, footprint.width_m, 2.0);
  const auto register_all = [](auto& manager, auto& objects) {
    std::vector<fcl::CollisionObjectd*> raw;
    raw.reserve(objects.size());
    for (auto& o : objects) raw.push_back(o.get());
    manager.registerObjects(raw);
    manager.setup();
  };
  register_all(impl_->contact_manager, impl_->contact_objects);
  register_all(impl_->distance_manager, impl_->distance_objects);
  impl_->obstacles = std::move(obstacles);
}

CollisionWorld::~CollisionWorld() = default;
CollisionWorld::CollisionWorld(CollisionWorld&&) noexcept = default;
CollisionWorld& CollisionWorld::operator=(CollisionWorld&&) noexcept = default;

const Bounds2& CollisionWorld::bounds() const { return impl_->bounds; }
const std::vector<Obstacle>& CollisionWorld::obstacles() const { return impl_->obstacles; }
const Footprint& CollisionWorld::footprint() const { return impl_->footprint; }
std::size_t CollisionWorld::triangle_count() const { return impl_->triangles; }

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
  for (const auto& p : footprint_corners(pose)) {
    if (!impl_->bounds.contains(p.x(), p.y())) return false;
  }
  return true;
}

bool CollisionWorld::collides_with_obstacle(const Pose2& pose) const {
  if (impl_->contact_objects.empty()) return false;
  // The solid box is centred at z = 0.5 and spans [−0.5, 1.5].
  fcl::CollisionObjectd robot = Impl::robot_at(impl_->robot_solid, pose);
  robot.setTranslation(fcl::Vector3d(pose.x_m, pose.y_m, 0.5));
  robot.computeAABB();
  fcl::DefaultCollisionData<double> data;
  impl_->contact_manager.collide(&robot, &data, fcl::DefaultCollisionFunction<double>);
  return data.result.isCollision();
}

bool CollisionWorld::is_valid(const Pose2& pose) const {
  return std::isfinite(pose.x_m) && std::isfinite(pose.y_m) && std::isfinite(pose.theta_rad) && inside_bounds(pose) &&
         !collides_with_obstacle(pose);
}

NearestObstacle CollisionWorld::nearest_obstacle(const Pose2& pose) const {
  NearestObstacle out;
  out.distance_m = kInfinity;
  if (impl_->distance_objects.empty()) return out;
  fcl::CollisionObjectd robot = Impl::robot_at(impl_->robot_surface, pose);
  out.point_on_robot = Eigen::Vector2d(pose.x_m, pose.y_m);
  if (collides_with_obstacle(pose)) {
    // Contact: distance is 0 by definition; do not ask the distance solver (FCL reports −1
    // without points there, and signed distance can abort on meshes).
    out.in_collision = true;
    out.distance_m = 0.0;
    return out;
  }
  DistanceQuery query;
  query.robot = &robot;
  query.request.enable_nearest_points = true;
  query.request.enable_signed_distance = false;
  impl_->distance_manager.distance(&robot, &query, distance_callback);
  out.distance_m = query.best;
  out.point_on_robot = query.on_robot.head<2>();
  out.point_on_obstacle = query.on_obstacle.head<2>();
  out.obstacle_index = impl_->index_of(query.nearest);
  out.in_collision = query.best <= 0.0;
  const Eigen::Vector2d direction = out.point_on_obstacle - out.point_on_robot;
  const Eigen::Vector2d toward = direction.squaredNorm() > 0 ? direction : out.point_on_obstacle - Eigen::Vector2d(pose.x_m, pose.y_m);
  out.bearing_rad = wrap_angle(std::atan2(toward.y(), toward.x()) - pose.theta_rad);
  return out;
}

NearestObstacle CollisionWorld::nearest(const Pose2& pose) const {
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

double CollisionWorld::clearance(const Pose2& pose) const { return nearest(pose).distance_m; }

}  // namespace faultnav
