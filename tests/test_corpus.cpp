// Real public worlds nobody in this project wrote (../shared/corpus, or FAULTNAV_WORLD_CORPUS),
// read as they are; skipped, with the reason, where the corpus is absent.

#include <gtest/gtest.h>

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>

#include "faultnav/collision/collision_world.hpp"
#include "faultnav/scene/mesh_loader.hpp"
#include "faultnav/scene/sdf_world.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

std::filesystem::path corpus_dir() {
  if (const char* env = std::getenv("FAULTNAV_WORLD_CORPUS")) return env;
  return test::source_path("../shared/corpus");
}

// FCL on the whole 3-D mesh, as OMPL.app plans in it. Validity: the footprint as a box spanning
// the mesh's height (and more), so that it meets the caps of any solid it stands in. Distance
// (from a valid pose): the footprint as a box spanning the band.
class WholeMeshReference {
 public:
  explicit WholeMeshReference(const TriangleMesh& mesh) {
    auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    std::vector<fcl::Triangle> triangles;
    for (const auto& t : mesh.triangles) triangles.emplace_back(t[0], t[1], t[2]);
    model->beginModel();
    model->addSubModel(mesh.vertices, triangles);
    model->endModel();
    mesh_ = std::make_unique<fcl::CollisionObjectd>(model);
    z_lo_ = z_hi_ = mesh.vertices.front().z();
    for (const auto& v : mesh.vertices) {
      z_lo_ = std::min(z_lo_, v.z());
      z_hi_ = std::max(z_hi_, v.z());
    }
  }

  std::pair<bool, double> query(const Pose2& pose, const Footprint& footprint, const HeightBand& band) const {
    fcl::CollisionRequestd creq;
    fcl::CollisionResultd cres;
    const auto tall = placed(pose, footprint, z_lo_ - 1.0, z_hi_ + 1.0);
    fcl::collide(tall.get(), mesh_.get(), creq, cres);
    if (cres.isCollision()) return {true, 0.0};
    fcl::DistanceRequestd dreq;
    dreq.gjk_solver_type = fcl::GST_LIBCCD;
    dreq.distance_tolerance = 1e-10;
    fcl::DistanceResultd dres;
    const auto in_band = placed(pose, footprint, band.min_obstacle_height_m, band.max_obstacle_height_m);
    fcl::distance(in_band.get(), mesh_.get(), dreq, dres);
    return {false, dres.min_distance};
  }

 private:
  static std::unique_ptr<fcl::CollisionObjectd> placed(const Pose2& pose, const Footprint& footprint, double z0,
                                                       double z1) {
    auto box = std::make_shared<fcl::Boxd>(footprint.length_m, footprint.width_m, z1 - z0);
    fcl::Transform3d tf = fcl::Transform3d::Identity();
    tf.translation() = Eigen::Vector3d(pose.x_m, pose.y_m, 0.5 * (z0 + z1));
    tf.linear() = Eigen::AngleAxisd(pose.theta_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    return std::make_unique<fcl::CollisionObjectd>(box, tf);
  }

  std::unique_ptr<fcl::CollisionObjectd> mesh_;
  double z_lo_ = 0.0;
  double z_hi_ = 0.0;
};

// What each scene's geometry allows beyond the band's own reading (measured on 20 000 poses):
// - BugTrap is tilted by 0.15 degrees, so its walls lean 2 cm over its 8 m height: a box that
//   spans that height meets a wall a footprint in the band clears (2 of 20 000 poses), and
//   FCL's distance, perpendicular to the leaning walls, is shorter by 1 - cos 0.15 deg = 3.4e-6.
// - RandomPolygons has bottom faces that stick out beyond their walls by up to 0.8 m at z = 0,
//   which the band reads as ground (7 of 20 000 poses; distances to 0.46 m near them).
struct SceneTolerance {
  const char* name;
  double disagreeing_fraction;  // of the poses, validity
  double distance_relative;     // distance, beyond 1e-6 m
  double worst_distance_m;      // any one pose
};

void PrintTo(const SceneTolerance& scene, std::ostream* out) {
  *out << scene.name;
}

class OmplAppScene : public ::testing::TestWithParam<SceneTolerance> {};

struct Agreement {
  int cases = 0;
  int collisions = 0;   // poses both call in collision
  int disagreeing = 0;  // validity differs
  double worst_m = 0.0;
};

// The scene read through `band` against the whole-mesh reference at random poses. Each valid
// pose's distance error must stay within 1e-6 m + `distance_relative` of the distance, where
// `check_each` (else only the worst is returned). `spanning`: the scene lifted 1 m clear of the
// ground, and the band from the ground to 1 m above the scene's top instead.
Agreement agreement(const char* name, HeightBand band, double distance_relative, bool check_each, bool spanning) {
  const auto path = corpus_dir() / "omplapp" / (std::string(name) + "_planar_env.dae");
  TriangleMesh mesh = load_mesh(path);
  if (spanning) {
    double z_lo = mesh.vertices.front().z();
    double z_hi = z_lo;
    for (const auto& v : mesh.vertices) {
      z_lo = std::min(z_lo, v.z());
      z_hi = std::max(z_hi, v.z());
    }
    for (auto& v : mesh.vertices) v.z() += 1.0 - z_lo;
    band = HeightBand{0.5, z_hi - z_lo + 2.0};
  }
  const Footprint footprint{1.2, 0.7};
  const CollisionWorld world(Bounds2{-60, -60, 60, 60}, {Obstacle{"scene", mesh}}, footprint, band);
  const WholeMeshReference reference(mesh);
  test::Random rnd(test::seed() + 11);
  Agreement a;
  a.cases = test::case_count(1000);
  for (int k = 0; k < a.cases; ++k) {
    const Pose2 pose{rnd.uniform(-55, 55), rnd.uniform(-55, 55), rnd.uniform(-3.14159, 3.14159)};
    const auto [in_collision, distance_m] = reference.query(pose, footprint, band);
    if (world.collides_with_obstacle(pose) != in_collision) {
      ++a.disagreeing;
      continue;
    }
    a.collisions += in_collision ? 1 : 0;
    if (in_collision) continue;
    const double error_m = std::abs(world.nearest_obstacle(pose).distance_m - distance_m);
    a.worst_m = std::max(a.worst_m, error_m);
    if (check_each) {
      EXPECT_LE(error_m, 1e-6 + distance_relative * distance_m)
          << name << " at " << pose.x_m << ", " << pose.y_m << ", " << pose.theta_rad;
    }
  }
  std::cout << name << ", band " << band.min_obstacle_height_m << "-" << band.max_obstacle_height_m
            << " m: " << a.collisions << " of " << a.cases << " poses in collision, " << a.disagreeing
            << " disagree with FCL, worst distance " << a.worst_m << " m\n";
  return a;
}

bool scene_present(const char* name) {
  return std::filesystem::exists(corpus_dir() / "omplapp" / (std::string(name) + "_planar_env.dae"));
}

TEST_P(OmplAppScene, SolidsAgreeWithFclOnTheWholeMesh) {
  const SceneTolerance& scene = GetParam();
  if (!scene_present(scene.name)) GTEST_SKIP() << "no world corpus at " << corpus_dir().string();
  const Agreement a =
      agreement(scene.name, HeightBand{0.05, 0.6}, scene.distance_relative, scene.worst_distance_m <= 1e-6, false);
  EXPECT_LE(a.disagreeing, scene.disagreeing_fraction * a.cases) << scene.name;
  EXPECT_LE(a.worst_m, std::max(scene.worst_distance_m, 1e-6 + scene.distance_relative * 60.0)) << scene.name;
  // The scenes are cluttered: a good share of random poses stand inside solid material.
  EXPECT_GT(a.collisions, a.cases / 5) << scene.name;
}

// Where the band spans the whole mesh (the scene lifted clear of the ground), the reading is the
// reference's own question, a footprint box spanning the mesh's height: validity equal at every
// pose in every scene and the distance to 1e-6 m (20 000 poses: 0 differ, worst 1.4e-14 m). The
// band's differences above are the band's: what it reads as ground and how much of a leaning
// wall it meets.
TEST_P(OmplAppScene, SolidsAgreeWithFclEverywhereWhenTheBandSpansTheMesh) {
  const SceneTolerance& scene = GetParam();
  if (!scene_present(scene.name)) GTEST_SKIP() << "no world corpus at " << corpus_dir().string();
  const Agreement a = agreement(scene.name, HeightBand{}, 0.0, true, true);
  EXPECT_EQ(a.disagreeing, 0) << scene.name;
  EXPECT_GT(a.collisions, a.cases / 5) << scene.name;
}

INSTANTIATE_TEST_SUITE_P(Corpus, OmplAppScene,
                         ::testing::Values(SceneTolerance{"Maze", 0.0, 0.0, 0.0},
                                           SceneTolerance{"BugTrap", 0.001, 4e-6, 0.0},
                                           SceneTolerance{"RandomPolygons", 0.002, 0.0, 0.5}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(Bookstore, LoadsUnmodifiedWithEveryModelReadOnce) {
  const auto root = corpus_dir() / "aws-robomaker-bookstore-world";
  if (!std::filesystem::exists(root)) GTEST_SKIP() << "no world corpus at " << root.string();
  SdfOptions options;
  options.model_paths = {root / "models"};
  options.skip_missing_models = true;  // one model names its mesh in another letter case
  const SdfWorld w = load_sdf_world(root / "worlds" / "bookstore.world", options);
  EXPECT_EQ(w.obstacles.size(), 138U);  // 141 includes, 3 spotlights skipped
  ASSERT_EQ(w.report.skipped.size(), 1U);
  EXPECT_NE(w.report.skipped[0].find("aws_Spotlight_01_collision.DAE"), std::string::npos);
  EXPECT_EQ(w.report.model_files_read, 26U);
  std::size_t triangles = 0;
  for (const auto& o : w.obstacles) triangles += std::get<TriangleMesh>(o.shape).triangles.size();
  EXPECT_EQ(triangles, 6254U);
}

}  // namespace
}  // namespace faultnav
