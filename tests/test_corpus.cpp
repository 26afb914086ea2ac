// Real public worlds nobody in this project wrote (../shared/corpus, or FAULTNAV_WORLD_CORPUS),
// read as they are; skipped, with the reason, where the corpus is absent.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "faultnav/scene/sdf_world.hpp"
#include "test_support.hpp"

namespace faultnav {
namespace {

std::filesystem::path corpus_dir() {
  if (const char* env = std::getenv("FAULTNAV_WORLD_CORPUS")) return env;
  return test::source_path("../shared/corpus");
}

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
