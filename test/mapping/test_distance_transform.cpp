// The separable transform's 1-D step against brute force, on signed lines (+ free, - occupied) made
// to take each of its paths: short distances, sources far apart or missing, flat lines with dips,
// the least values a source can lower, smooth fields whose sources reach only part of the line, constant and source-free lines (already
// final), lines long and wide enough to be transformed in tiles; and pass z.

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

// Both transforms of a signed line, by definition: toward occupied cells on max(v, 0), toward free
// cells on max(-v, 0), combined as their difference.
Line bruteForceSigned(const Line& v) {
  Line to_occupied(v.size()), to_free(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    to_occupied[i] = std::max(v[i], 0);
    to_free[i] = std::max(-v[i], 0);
  }
  const Line a = bruteForce(to_occupied), b = bruteForce(to_free);
  Line out(v.size());
  for (size_t i = 0; i < v.size(); ++i) out[i] = a[i] - b[i];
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
    const Line expected = bruteForceSigned(lines[first + l]);
    for (int i = 0; i < n; ++i) ASSERT_EQ(data[i * width + l], expected[i]) << "lane " << first + l << " position " << i;
  }
}

// transformAxis on the lines side by side equals brute force on each.
void expectTransformAxisIsBruteForce(SquaredDistanceTransform& transform, const std::vector<Line>& lines) {
  std::vector<std::int32_t> data = interleave(lines);
  transform.transformAxis(data.data(), static_cast<int>(lines.front().size()), lines.size());
  expectBruteForce(lines, data.data(), lines.size());
}

constexpr int kKinds = 7;

// `width` random signed lines of length n of one of kKinds kinds: magnitudes of the kind, in runs of
// one sign (obstacles are runs of occupied cells), or, for every other line, with independent signs.
std::vector<Line> randomLines(std::mt19937& rng, int n, int width, int kind) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Line> lines(width, Line(n));
  for (int l = 0; l < width; ++l) {
    Line& line = lines[l];
    const int flat = static_cast<int>(unit(rng) * 2000);
    int walk = static_cast<int>(unit(rng) * 30);
    // A smooth field: the lower envelope of a few parabolas, like a pass's output one axis on.
    std::vector<std::pair<double, double>> parabolas(1 + static_cast<int>(unit(rng) * 4));
    for (auto& [centre, height] : parabolas) {
      centre = unit(rng) * n;
      height = unit(rng) * 400;
    }
    int sign = unit(rng) < 0.5 ? 1 : -1;
    for (int i = 0; i < n; ++i) {
      const double u = unit(rng);
      std::int32_t magnitude;
      switch (kind) {
        case 0: magnitude = static_cast<std::int32_t>(u * 20); break;                            // short distances
        case 1: magnitude = static_cast<std::int32_t>(u * 3); break;                             // 2 is the least to lower
        case 2: magnitude = u < 0.02 ? static_cast<std::int32_t>(u * 500) : kFarSquared; break;  // sparse
        case 3: magnitude = u < 0.05 ? 0 : flat; break;                                          // flat with dips
        case 4: magnitude = u < 0.3 ? static_cast<std::int32_t>(u * 100000) : kFarSquared; break;
        case 5:  // small steps (which sources can win is decided by them), and gaps
          walk = std::max(0, walk + static_cast<int>(u * 7) - 3);
          magnitude = i % 5 == 4 ? kFarSquared : walk;
          break;
        default: {
          double lowest = 1e9;
          for (const auto& [centre, height] : parabolas) lowest = std::min(lowest, (i - centre) * (i - centre) + height);
          magnitude = static_cast<std::int32_t>(lowest);
        }
      }
      if (l % 2 == 0 ? unit(rng) < 0.05 : unit(rng) < 0.5) sign = -sign;
      line[i] = sign * magnitude;
    }
  }
  return lines;
}

}  // namespace

TEST(SquaredDistanceTransform, MatchesBruteForceOnEveryPath) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  SquaredDistanceTransform transform;
  for (int trial = 0; trial < 360; ++trial) {
    const int n = 1 + static_cast<int>(unit(rng) * 220);
    const int width = kLanes * (1 + trial % 3);
    expectTransformAxisIsBruteForce(transform, randomLines(rng, n, width, trial % kKinds));
  }
}

TEST(SquaredDistanceTransform, MatchesBruteForceWhereEachLaneHasItsOwnKind) {
  // The lanes of a block share their sources: mix every kind in one block.
  std::mt19937 rng(23);
  SquaredDistanceTransform transform;
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 20 + trial;
    std::vector<Line> lines;
    for (int l = 0; l < kLanes; ++l) lines.push_back(randomLines(rng, n, 1, (trial + l) % kKinds).front());
    expectTransformAxisIsBruteForce(transform, lines);
  }
}

TEST(SquaredDistanceTransform, WideLinesAreTransformedInTiles) {
  std::mt19937 rng(5);
  SquaredDistanceTransform transform;
  for (int kind = 0; kind < kKinds; ++kind) {
    const int n = 150;
    const int width = kLanes * static_cast<int>(3 * kTileBytes / (n * kLanes * sizeof(std::int32_t)) + 1);
    ASSERT_GT(n * width * sizeof(std::int32_t), 2 * kTileBytes);  // at least three tiles, the last one partial
    expectTransformAxisIsBruteForce(transform, randomLines(rng, n, width, kind));
  }
}

TEST(SquaredDistanceTransform, FinishAxisHandsOverEveryTile) {
  std::mt19937 rng(9);
  SquaredDistanceTransform transform;
  const int n = 120, group = 3 * kLanes;
  const int width = group * static_cast<int>(2 * kTileBytes / (n * group * sizeof(std::int32_t)) + 3);
  const std::vector<Line> lines = randomLines(rng, n, width, 5);
  const std::vector<std::int32_t> data = interleave(lines);
  std::vector<int> seen(width, 0);
  int tiles = 0;
  transform.finishAxis(data.data(), n, width, group, [&](size_t first, size_t tile_width, const std::int32_t* tile) {
    ++tiles;
    EXPECT_EQ(first % group, 0u);
    EXPECT_EQ(tile_width % group, 0u);
    for (size_t l = first; l < first + tile_width; ++l) ++seen[l];
    expectBruteForce(lines, tile, tile_width, first);
  });
  EXPECT_GT(tiles, 1);
  for (int l = 0; l < width; ++l) ASSERT_EQ(seen[l], 1) << l;
}

TEST(SquaredDistanceTransform, FinalLinesAreLeftAlone) {
  std::vector<Line> lines(kLanes, Line(50, 7));
  lines[1] = Line(50, -7);
  lines[3] = Line(50, kFarSquared);
  lines[4] = Line(50, -kFarSquared);
  lines[5] = Line(50, 0);
  std::vector<std::int32_t> data = interleave(lines);
  SquaredDistanceTransform transform;
  transform.transformAxis(data.data(), 50, kLanes);
  EXPECT_EQ(data, interleave(lines));
}

TEST(SquaredDistanceTransform, PassZIsTheSignedDistanceToTheNearestCellOfTheOtherKind) {
  auto check = [](const std::vector<std::uint8_t>& labels, const Line& expected) {
    const int nz = static_cast<int>(labels.size());
    Line out(nz, -1);
    transformZ(labels.data(), 1, nz, nz, out.data());
    EXPECT_EQ(out, expected);
  };
  check({0, 0, 1, 0, 0, 0, 0, 1, 0}, {4, 1, -1, 1, 4, 4, 1, -1, 1});
  check({1, 1, 1, 0}, {-9, -4, -1, 1});
  check({0, 1, 1, 1, 1, 0}, {1, -1, -4, -4, -1, 1});
  check({0, 0, 0}, {kFarSquared, kFarSquared, kFarSquared});
  check({1, 1}, {-kFarSquared, -kFarSquared});
  check({1}, {-kFarSquared});
  // Long runs (read 8 labels at a time) ending anywhere.
  for (int nz = 1; nz <= 40; ++nz)
    for (int split = 0; split <= nz; ++split) {
      std::vector<std::uint8_t> labels(nz, 1);
      std::fill(labels.begin() + split, labels.end(), 0);
      Line expected(nz);
      for (int z = 0; z < nz; ++z)
        expected[z] = z < split ? -(split < nz ? (split - z) * (split - z) : kFarSquared)
                                : (split > 0 ? (z - split + 1) * (z - split + 1) : kFarSquared);
      check(labels, expected);
    }
}

TEST(SquaredDistanceTransform, PassZFillsPaddedColumnsOneAfterAnother) {
  const std::vector<std::uint8_t> labels = {0, 1, 0,  1, 1, 1};  // two columns of 3
  Line out(10, -1);                                                // padded to 5
  transformZ(labels.data(), 2, 3, 5, out.data());
  EXPECT_EQ(out, (Line{1, -1, 1, 0, 0, -kFarSquared, -kFarSquared, -kFarSquared, 0, 0}));
}
