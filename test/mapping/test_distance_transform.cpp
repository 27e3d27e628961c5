// The separable transform's 1-D step against brute force, on lines made to take each of its paths:
// short distances (windowed brute force), sources far apart or missing (lower envelope), constant
// and source-free lines (already final), and partial lane blocks.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "../../src/mapping/distance_transform.h"

using active_hpe::mapping::detail::kFarSquared;
using active_hpe::mapping::detail::kLanes;
using active_hpe::mapping::detail::SquaredDistanceTransform;

namespace {

// f'(q) = min_p (q - p)^2 + f(p) over the p with f(p) < kFarSquared.
std::vector<std::int32_t> bruteForce(const std::vector<std::int32_t>& f) {
  const int n = static_cast<int>(f.size());
  std::vector<std::int32_t> out(n, kFarSquared);
  for (int q = 0; q < n; ++q)
    for (int p = 0; p < n; ++p)
      if (f[p] < kFarSquared) out[q] = std::min(out[q], (q - p) * (q - p) + f[p]);
  return out;
}

// Lanes laid out like a z-contiguous grid: value i of lane l at data[i * stride + l].
void checkLanes(const std::vector<std::vector<std::int32_t>>& lines, int stride) {
  const int n = static_cast<int>(lines.front().size()), lanes = static_cast<int>(lines.size());
  std::vector<std::int32_t> data(static_cast<size_t>(n) * stride, -1);
  for (int l = 0; l < lanes; ++l)
    for (int i = 0; i < n; ++i) data[i * stride + l] = lines[l][i];
  SquaredDistanceTransform transform;
  transform.transformLanes(data.data(), n, stride, lanes);
  for (int l = 0; l < lanes; ++l) {
    const std::vector<std::int32_t> expected = bruteForce(lines[l]);
    for (int i = 0; i < n; ++i) ASSERT_EQ(data[i * stride + l], expected[i]) << "lane " << l << " position " << i;
  }
  for (int i = 0; i < n; ++i)  // the padding between lanes is not touched
    for (int l = lanes; l < stride; ++l) ASSERT_EQ(data[i * stride + l], -1);
}

}  // namespace

TEST(SquaredDistanceTransform, MatchesBruteForceOnEveryPath) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(unit(rng) * 220);
    const int lanes = 1 + trial % kLanes;
    const int kind = trial % 5;
    std::vector<std::vector<std::int32_t>> lines(lanes, std::vector<std::int32_t>(n));
    for (auto& line : lines) {
      const int flat = static_cast<int>(unit(rng) * 2000);
      int walk = static_cast<int>(unit(rng) * 30);
      for (int i = 0; i < n; ++i) {
        const double u = unit(rng);
        switch (kind) {
          case 0: line[i] = static_cast<std::int32_t>(u * 20); break;                  // short distances
          case 1: line[i] = u < 0.02 ? static_cast<std::int32_t>(u * 500) : kFarSquared; break;  // sparse
          case 2: line[i] = u < 0.05 ? 0 : flat; break;                                // flat with dips
          case 3: line[i] = u < 0.3 ? static_cast<std::int32_t>(u * 100000) : kFarSquared; break;
          default:  // small steps (which sources can win is decided by them), gaps force the envelope
            walk = std::max(0, walk + static_cast<int>(u * 7) - 3);
            line[i] = i % 5 == 4 ? kFarSquared : walk;
        }
      }
    }
    checkLanes(lines, kLanes + 3);
  }
}

TEST(SquaredDistanceTransform, FinalLinesAreLeftAlone) {
  checkLanes({std::vector<std::int32_t>(50, 7), std::vector<std::int32_t>(50, kFarSquared)}, kLanes);
}

TEST(SquaredDistanceTransform, PassZIsTheDistanceToTheNearestTarget) {
  const std::vector<std::uint8_t> labels = {0, 0, 1, 0, 0, 0, 0, 1, 0,   // one line per y
                                            0, 0, 0, 0, 0, 0, 0, 0, 0};
  std::vector<std::int32_t> out(labels.size());
  SquaredDistanceTransform::transformZ(labels.data(), 1, 2, 9, out.data());
  const std::vector<std::int32_t> expected = {4, 1, 0, 1, 4, 4, 1, 0, 1};
  for (int z = 0; z < 9; ++z) EXPECT_EQ(out[z], expected[z]) << z;
  for (int z = 9; z < 18; ++z) EXPECT_EQ(out[z], kFarSquared) << z;
}
