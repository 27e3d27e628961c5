// The separable transform's 1-D step against brute force, on lines made to take each of its paths:
// short distances, sources far apart or missing, flat lines with dips, constant and source-free lines
// (already final), lines long and wide enough to be transformed in tiles; and pass z on both targets.

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "../../src/mapping/distance_transform.h"

using active_hpe::mapping::detail::kFarSquared;
using active_hpe::mapping::detail::kLanes;
using active_hpe::mapping::detail::kTileBytes;
using active_hpe::mapping::detail::SquaredDistanceTransform;
using active_hpe::mapping::detail::transformZ;

namespace {

using Line = std::vector<std::int32_t>;

// f'(q) = min_p (q - p)^2 + f(p) over the p with f(p) < kFarSquared.
Line bruteForce(const Line& f) {
  const int n = static_cast<int>(f.size());
  Line out(n, kFarSquared);
  for (int q = 0; q < n; ++q)
    for (int p = 0; p < n; ++p)
      if (f[p] < kFarSquared) out[q] = std::min(out[q], (q - p) * (q - p) + f[p]);
  return out;
}

// Lanes laid out like the grid: value i of lane l at data[i * width + l].
std::vector<std::int32_t> interleave(const std::vector<Line>& lines) {
  const int n = static_cast<int>(lines.front().size()), width = static_cast<int>(lines.size());
  std::vector<std::int32_t> data(static_cast<size_t>(n) * width);
  for (int l = 0; l < width; ++l)
    for (int i = 0; i < n; ++i) data[i * width + l] = lines[l][i];
  return data;
}

void expectBruteForce(const std::vector<Line>& lines, const std::int32_t* data, size_t width, size_t first = 0) {
  const int n = static_cast<int>(lines.front().size());
  for (size_t l = 0; l < width; ++l) {
    const Line expected = bruteForce(lines[first + l]);
    for (int i = 0; i < n; ++i) ASSERT_EQ(data[i * width + l], expected[i]) << "lane " << first + l << " position " << i;
  }
}

// `width` random lines of length n of one of five kinds.
std::vector<Line> randomLines(std::mt19937& rng, int n, int width, int kind) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Line> lines(width, Line(n));
  for (auto& line : lines) {
    const int flat = static_cast<int>(unit(rng) * 2000);
    int walk = static_cast<int>(unit(rng) * 30);
    for (int i = 0; i < n; ++i) {
      const double u = unit(rng);
      switch (kind) {
        case 0: line[i] = static_cast<std::int32_t>(u * 20); break;                            // short distances
        case 1: line[i] = u < 0.02 ? static_cast<std::int32_t>(u * 500) : kFarSquared; break;  // sparse
        case 2: line[i] = u < 0.05 ? 0 : flat; break;                                          // flat with dips
        case 3: line[i] = u < 0.3 ? static_cast<std::int32_t>(u * 100000) : kFarSquared; break;
        default:  // small steps (which sources can win is decided by them), and gaps
          walk = std::max(0, walk + static_cast<int>(u * 7) - 3);
          line[i] = i % 5 == 4 ? kFarSquared : walk;
      }
    }
  }
  return lines;
}

}  // namespace

TEST(SquaredDistanceTransform, MatchesBruteForceOnEveryPath) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SquaredDistanceTransform transform;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + static_cast<int>(unit(rng) * 220);
    const int width = kLanes * (1 + trial % 3);
    const std::vector<Line> lines = randomLines(rng, n, width, trial % 5);
    std::vector<std::int32_t> data = interleave(lines);
    transform.transformAxis(data.data(), n, width);
    expectBruteForce(lines, data.data(), width);
  }
}

TEST(SquaredDistanceTransform, WideLinesAreTransformedInTiles) {
  std::mt19937 rng(5);
  SquaredDistanceTransform transform;
  for (int kind = 0; kind < 5; ++kind) {
    const int n = 150;
    const int width = kLanes * static_cast<int>(3 * kTileBytes / (n * kLanes * sizeof(std::int32_t)) + 1);
    ASSERT_GT(n * width * sizeof(std::int32_t), 2 * kTileBytes);  // at least three tiles, the last one partial
    const std::vector<Line> lines = randomLines(rng, n, width, kind);
    std::vector<std::int32_t> data = interleave(lines);
    transform.transformAxis(data.data(), n, width);
    expectBruteForce(lines, data.data(), width);
  }
}

TEST(SquaredDistanceTransform, FinishAxisHandsOverEveryTileOfBothFields) {
  std::mt19937 rng(9);
  SquaredDistanceTransform transform;
  const int n = 120, group = 3 * kLanes;
  const int width = group * static_cast<int>(2 * kTileBytes / (n * group * sizeof(std::int32_t)) + 3);
  const std::vector<Line> lines_a = randomLines(rng, n, width, 2), lines_b = randomLines(rng, n, width, 4);
  const std::vector<std::int32_t> a = interleave(lines_a), b = interleave(lines_b);
  std::vector<int> seen(width, 0);
  int tiles = 0;
  transform.finishAxis(a.data(), b.data(), n, width, group,
                       [&](size_t first, size_t tile_width, const std::int32_t* tile_a, const std::int32_t* tile_b) {
                         ++tiles;
                         EXPECT_EQ(first % group, 0u);
                         EXPECT_EQ(tile_width % group, 0u);
                         for (size_t l = first; l < first + tile_width; ++l) ++seen[l];
                         expectBruteForce(lines_a, tile_a, tile_width, first);
                         expectBruteForce(lines_b, tile_b, tile_width, first);
                       });
  EXPECT_GT(tiles, 1);
  for (int l = 0; l < width; ++l) ASSERT_EQ(seen[l], 1) << l;
}

TEST(SquaredDistanceTransform, FinalLinesAreLeftAlone) {
  std::vector<Line> lines(kLanes, Line(50, 7));
  lines[3] = Line(50, kFarSquared);
  lines[5] = Line(50, 0);
  std::vector<std::int32_t> data = interleave(lines);
  SquaredDistanceTransform transform;
  transform.transformAxis(data.data(), 50, kLanes);
  EXPECT_EQ(data, interleave(lines));
}

TEST(SquaredDistanceTransform, PassZIsTheDistanceToTheNearestCellOfEachKind) {
  auto check = [](const std::vector<std::uint8_t>& labels, const Line& to_occupied, const Line& to_free) {
    const int nz = static_cast<int>(labels.size());
    Line occupied_out(nz, -1), free_out(nz, -1);
    transformZ(labels.data(), 1, nz, nz, occupied_out.data(), free_out.data());
    EXPECT_EQ(occupied_out, to_occupied);
    EXPECT_EQ(free_out, to_free);
  };
  check({0, 0, 1, 0, 0, 0, 0, 1, 0}, {4, 1, 0, 1, 4, 4, 1, 0, 1}, {0, 0, 1, 0, 0, 0, 0, 1, 0});
  check({1, 1, 1, 0}, {0, 0, 0, 1}, {9, 4, 1, 0});
  check({0, 1, 1, 1, 1, 0}, {1, 0, 0, 0, 0, 1}, {0, 1, 4, 4, 1, 0});
  check({0, 0, 0}, {kFarSquared, kFarSquared, kFarSquared}, {0, 0, 0});
  check({1, 1}, {0, 0}, {kFarSquared, kFarSquared});
  check({1}, {0}, {kFarSquared});
  // Long runs (read 8 labels at a time) ending anywhere.
  for (int nz = 1; nz <= 40; ++nz)
    for (int split = 0; split <= nz; ++split) {
      std::vector<std::uint8_t> labels(nz, 1);
      std::fill(labels.begin() + split, labels.end(), 0);
      Line to_occupied(nz), to_free(nz);
      for (int z = 0; z < nz; ++z) {
        to_occupied[z] = z < split ? 0 : split > 0 ? (z - split + 1) * (z - split + 1) : kFarSquared;
        to_free[z] = z >= split ? 0 : split < nz ? (split - z) * (split - z) : kFarSquared;
      }
      check(labels, to_occupied, to_free);
    }
}

TEST(SquaredDistanceTransform, PassZFillsPaddedColumnsOneAfterAnother) {
  const std::vector<std::uint8_t> labels = {0, 1, 0,  1, 1, 1};  // two columns of 3
  Line to_occupied(10, -1), to_free(10, -1);                       // padded to 5
  transformZ(labels.data(), 2, 3, 5, to_occupied.data(), to_free.data());
  EXPECT_EQ(to_occupied, (Line{1, 0, 1, 0, 0, 0, 0, 0, 0, 0}));
  EXPECT_EQ(to_free, (Line{0, 1, 0, 0, 0, kFarSquared, kFarSquared, kFarSquared, 0, 0}));
}
