#pragma once
// Seeded randomness for property tests. FAULTNAV_TEST_CASES raises the case count and
// FAULTNAV_TEST_SEED changes the seed, so a failure can be rerun and a soak run made.

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <string>

namespace faultnav::test {

inline int case_count(int default_count) {
  if (const char* env = std::getenv("FAULTNAV_TEST_CASES")) return std::max(1, std::atoi(env));
  return default_count;
}

inline std::uint64_t seed() {
  if (const char* env = std::getenv("FAULTNAV_TEST_SEED")) return std::strtoull(env, nullptr, 10);
  return 20261214;
}

class Random {
 public:
  explicit Random(std::uint64_t s = seed()) : rng_(s) {}
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng_); }
  std::mt19937_64& engine() { return rng_; }

 private:
  std::mt19937_64 rng_;
};

inline std::string source_path(const std::string& relative) { return std::string(FAULTNAV_SOURCE_DIR) + "/" + relative; }

inline std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace faultnav::test
