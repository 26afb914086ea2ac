// SDF worlds as Gazebo loads them: what libsdformat refuses but does not change collisions is a
// warning (strict: an error), <state> poses, SDFormat 1.9 frames (checked against libsdformat's
// own pose graph), and where files are found.

#include <gtest/gtest.h>

#include <sdf/Collision.hh>
#include <sdf/Link.hh>
#include <sdf/Model.hh>
#include <sdf/Root.hh>
#include <sdf/World.hh>

#include <Eigen/Geometry>
#include <cstdlib>
#include <map>
#include <set>

#include "faultnav/core/error.hpp"
#include "faultnav/scene/sdf_world.hpp"
#include "sdf_test_support.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

using test::sdf_data;

Eigen::Vector3d centroid(const Obstacle& o) {
  const auto& m = std::get<TriangleMesh>(o.shape);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const auto& v : m.vertices) sum += v;
  return sum / static_cast<double>(m.vertices.size());
}

std::map<std::string, const Obstacle*> by_name(const SdfWorld& w) {
  std::map<std::string, const Obstacle*> out;
  for (const auto& o : w.obstacles) out[o.name] = &o;
  return out;
}

std::set<std::string> kinds(const SdfWorld& w) {
  std::set<std::string> out;
  for (const auto& warning : w.report.warnings) out.insert(warning.kind);
  return out;
}

TEST(SdfGazebo, WhatGazeboLoadsLoadsWithWarningsAndStrictRefusesIt) {
  const SdfWorld w = load_sdf_world(sdf_data("gazebo_quirks.world"));
  ASSERT_EQ(w.obstacles.size(), 1U);  // the shelf; sun has no collision, ground_plane is dropped
  EXPECT_EQ(w.report.dropped_planes, 1U);
  EXPECT_NEAR((centroid(w.obstacles[0]) - Eigen::Vector3d(2, 0, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_EQ(kinds(w), (std::set<std::string>{"reserved_name", "link_inertia", "model_without_link", "pose_frame_ignored"}));
  SdfOptions strict;
  strict.strict = true;
  const std::string e = test::sdf_error_of(sdf_data("gazebo_quirks.world"), strict);
  EXPECT_NE(e.find("gazebo_quirks.world"), std::string::npos) << e;
  EXPECT_NE(e.find("--strict"), std::string::npos) << e;
}

TEST(SdfGazebo, StatePosesOverrideModelNestedModelAndLinkPoses) {
  const SdfWorld w = load_sdf_world(sdf_data("saved_state.world"));
  const auto o = by_name(w);
  EXPECT_NEAR((centroid(*o.at("a::link::c")) - Eigen::Vector3d(3, 0, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((centroid(*o.at("b::link::c")) - Eigen::Vector3d(0, 4, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((centroid(*o.at("outer::inner::link::c")) - Eigen::Vector3d(-3, -3, 0.5)).norm(), 0.0, 1e-12);
  EXPECT_EQ(w.report.state_model_poses, 4U);  // a, b, outer, outer::inner
  EXPECT_EQ(w.report.state_link_poses, 2U);
  EXPECT_EQ(kinds(w), (std::set<std::string>{"state_unknown_model"}));
}

Eigen::Isometry3d to_eigen(const ignition::math::Pose3d& p) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = Eigen::Vector3d(p.Pos().X(), p.Pos().Y(), p.Pos().Z());
  t.linear() = Eigen::Quaterniond(p.Rot().W(), p.Rot().X(), p.Rot().Y(), p.Rot().Z()).toRotationMatrix();
  return t;
}

// libsdformat's pose graph, as the reference: every collision's pose in the world frame.
std::map<std::string, Eigen::Isometry3d> sdformat_collision_poses(const std::filesystem::path& path) {
  sdf::Root root;
  const auto errors = root.Load(path.string());
  for (const auto& e : errors) ADD_FAILURE() << e.Message();
  std::map<std::string, Eigen::Isometry3d> out;
  const sdf::World& world = *root.WorldByIndex(0);
  for (std::uint64_t m = 0; m < world.ModelCount(); ++m) {
    const sdf::Model& model = *world.ModelByIndex(m);
    for (std::uint64_t l = 0; l < model.LinkCount(); ++l) {
      const sdf::Link& link = *model.LinkByIndex(l);
      for (std::uint64_t c = 0; c < link.CollisionCount(); ++c) {
        const sdf::Collision& col = *link.CollisionByIndex(c);
        ignition::math::Pose3d p;
        ignition::math::Pose3d link_pose;
        for (const auto& e : link.SemanticPose().Resolve(link_pose, "__model__")) ADD_FAILURE() << e.Message();
        ignition::math::Pose3d model_pose;
        for (const auto& e : model.SemanticPose().Resolve(model_pose, "world")) ADD_FAILURE() << e.Message();
        for (const auto& e : col.SemanticPose().Resolve(p, link.Name())) ADD_FAILURE() << e.Message();
        out[model.Name() + "::" + link.Name() + "::" + col.Name()] =
            to_eigen(model_pose) * to_eigen(link_pose) * to_eigen(p);
      }
    }
  }
  return out;
}

TEST(SdfGazebo, FrameSemanticsAgreeWithLibsdformat) {
  const auto path = sdf_data("frames_1_9.world");
  const SdfWorld w = load_sdf_world(path);
  const auto reference = sdformat_collision_poses(path);
  ASSERT_EQ(w.obstacles.size(), reference.size());
  for (const auto& o : w.obstacles) {
    const Eigen::Isometry3d& pose = reference.at(o.name);
    EXPECT_NEAR((centroid(o) - pose.translation()).norm(), 0.0, 1e-9) << o.name << " ours " << centroid(o).transpose() << " sdformat " << pose.translation().transpose();
    // The box's first corner (−x, −y, −z) shows its orientation too.
    const auto& mesh = std::get<TriangleMesh>(o.shape);
    const Eigen::Vector3d half = pose.inverse() * mesh.vertices[7];
    EXPECT_NEAR((pose * (-half) - mesh.vertices[0]).norm(), 0.0, 1e-9) << o.name;
  }
  EXPECT_TRUE(w.report.warnings.empty());
}

TEST(SdfGazebo, RelativeMeshPathsAreFoundThroughAModelPathsParent) {
  SdfOptions o;
  o.model_paths = {sdf_data("resource_pkg/models")};
  const SdfWorld w = load_sdf_world(sdf_data("resource_pkg/worlds/pillars.world"), o);
  ASSERT_EQ(w.obstacles.size(), 2U);
  EXPECT_EQ(w.report.model_files_read, 1U);  // two includes of one model file
  EXPECT_EQ(w.report.mesh_files_read, 1U);
  const auto names = by_name(w);
  const Eigen::Vector3d apart = centroid(*names.at("wrapped::pillar::link::c")) - centroid(*names.at("second::link::c"));
  EXPECT_NEAR((apart - Eigen::Vector3d(6, 0, 0)).norm(), 0.0, 1e-12);
}

TEST(SdfGazebo, ModelsAreFoundThroughGazeboModelPathAndMeshesThroughGazeboResourcePath) {
  const auto pkg = sdf_data("resource_pkg");
  ::setenv("GAZEBO_MODEL_PATH", (pkg / "models").c_str(), 1);
  EXPECT_EQ(load_sdf_world(pkg / "worlds/pillars.world").obstacles.size(), 2U);
  ::unsetenv("GAZEBO_MODEL_PATH");
  ::setenv("SDF_PATH", (pkg / "models").c_str(), 1);
  EXPECT_EQ(load_sdf_world(pkg / "worlds/pillars.world").obstacles.size(), 2U);
  ::unsetenv("SDF_PATH");
  // A model directory named directly, with its meshes under GAZEBO_RESOURCE_PATH only.
  SdfOptions o;
  o.model_paths = {pkg / "models"};
  ::setenv("GAZEBO_RESOURCE_PATH", pkg.c_str(), 1);
  EXPECT_EQ(load_sdf_world(pkg / "worlds/pillars.world", o).obstacles.size(), 2U);
  ::unsetenv("GAZEBO_RESOURCE_PATH");
}

TEST(SdfGazebo, AMissingMeshNamesEveryPlaceSearchedAndAFileThatDiffersInCase) {
  const auto world = sdf_data("resource_pkg/worlds/wrong_case.world");
  const std::string e = test::sdf_error_of(world, {});
  EXPECT_NE(e.find("wrong_case.world:7"), std::string::npos) << e;
  EXPECT_NE(e.find("searched: "), std::string::npos) << e;
  EXPECT_NE(e.find("Pillar.obj' differs only in letter case"), std::string::npos) << e;
  SdfOptions skip;
  skip.skip_missing_models = true;
  const SdfWorld w = load_sdf_world(world, skip);
  EXPECT_TRUE(w.obstacles.empty());
  ASSERT_EQ(w.report.skipped.size(), 1U);
  EXPECT_EQ(kinds(w), (std::set<std::string>{"missing_mesh"}));
}

}  // namespace
}  // namespace faultnav
