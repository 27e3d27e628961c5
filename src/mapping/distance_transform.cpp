#include "distance_transform.h"

#include <algorithm>
#include <cstring>
#include <limits>

// The vector helpers below are internal and inlined: the ABI GCC warns about never applies.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace active_hpe::mapping::detail {
namespace {

// kLanes adjacent lanes as one value (GCC vector extension: SIMD where the target has it, and the
// functions below get an AVX2 clone, picked at load time where the CPU has it).
using Lanes = std::int32_t __attribute__((vector_size(kLanes * sizeof(std::int32_t))));

// The helpers that take or return Lanes are always inlined: called as functions from the AVX2 clones
// they would pass the vectors in memory (and clang refuses to compile that).
[[gnu::always_inline]] inline Lanes load(const std::int32_t* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

static_assert(kLanes == 8, "reduce() is written for 8 lanes");

// The lanes of v reordered: lane i of the result is lane order[i] of v (GCC and clang, which builds
// the fuzz targets, spell it differently).
#if defined(__clang__)
#define PERMUTE_LANES(v, ...) __builtin_shufflevector(v, v, __VA_ARGS__)
#else
#define PERMUTE_LANES(v, ...) __builtin_shuffle(v, Lanes{__VA_ARGS__})
#endif

template <typename Op>
[[gnu::always_inline]] inline std::int32_t reduce(const Lanes& lanes, Op op) {
  Lanes v = lanes;
  v = op(v, PERMUTE_LANES(v, 4, 5, 6, 7, 0, 1, 2, 3));
  v = op(v, PERMUTE_LANES(v, 2, 3, 0, 1, 6, 7, 4, 5));
  v = op(v, PERMUTE_LANES(v, 1, 0, 3, 2, 5, 4, 7, 6));
  return v[0];
}

[[gnu::always_inline]] inline Lanes maximum(const Lanes& x, const Lanes& y) { return x > y ? x : y; }
[[gnu::always_inline]] inline Lanes minimum(const Lanes& x, const Lanes& y) { return x < y ? x : y; }

// A distance farther than any line: its square exceeds any value and stays far from overflow.
constexpr int kFarCells = 1 << 15;

// A block of signed values as the two transforms see it: toward occupied cells max(v, 0), toward free
// cells max(-v, 0) (one of the two is 0 on every lane).
struct Split {
  Lanes to_occupied, to_free;
};

[[gnu::always_inline]] inline Split split(const Lanes& v) {
  const Lanes to_occupied = v > 0 ? v : 0;
  return {to_occupied, to_occupied - v};
}

// The largest rise over the lanes of both transforms from `from` to `to`.
[[gnu::always_inline]] inline std::int32_t largestRise(const Split& from, const Split& to) {
  return reduce(maximum(to.to_occupied - from.to_occupied, to.to_free - from.to_free), maximum);
}

// The sources of one side as the kernels read them (see SquaredDistanceTransform::Sources).
struct SourceView {
  const int* positions;
  const int* reach;
  const std::int32_t* rows;
};

// Lists, in one read of the lanes, the sources that serve their right (rising to the next position
// by more than 1 in some lane of either transform), those that serve their left (lower than the
// previous by more than 1), and the queries: the positions where some lane is outside [-1, 1] (any
// other source is at least 1 away, so values within it are final), each with its nearest sources.
__attribute__((target_clones("avx2", "default"))) void classifyPositions(
    const std::int32_t* __restrict data, int n, std::size_t stride, int* __restrict serving_right,
    int* __restrict serving_right_count, int* __restrict serving_left, int* __restrict serving_left_count,
    SquaredDistanceTransform::Query* __restrict queries, int* __restrict query_count) {
  auto any = [](const Lanes& x, const Lanes& y) -> Lanes { return x | y; };
  int right_end = 0, left_end = 0, query_end = 0;
  Split a = split(load(data));
  for (int p = 0; p < n; ++p) {
    // Bit 0: p rises to p + 1 by more than 1; bit 1: p + 1 is lower than p by more than 1; bit 2: p is
    // a query. A lane's magnitude is the larger of its two values (the other is 0).
    Lanes flags = ((a.to_occupied | a.to_free) > 1) & 4;
    if (p + 1 < n) {
      // The next block of lanes is next in memory: fetch its line now.
      __builtin_prefetch(data + (p + 1) * stride + 2 * kLanes);
      const Split b = split(load(data + (p + 1) * stride));
      const Lanes rise_occupied = b.to_occupied - a.to_occupied, rise_free = b.to_free - a.to_free;
      flags |= (maximum(rise_occupied, rise_free) > 1) & 1;
      flags |= (minimum(rise_occupied, rise_free) < -1) & 2;
      a = b;
    }
    const std::uint32_t any_lane = reduce(flags, any);
    queries[query_end] = {p, right_end - 1, left_end};
    query_end += any_lane >> 2;
    serving_right[right_end] = p;
    right_end += any_lane & 1;
    serving_left[left_end] = p + 1;
    left_end += (any_lane >> 1) & 1;
  }
  *serving_right_count = right_end;
  *serving_left_count = left_end;
  *query_count = query_end;
}

// f'(q) = min(f(q), min over the sources p that reach q of f(p) + (q - p)^2) at the queries for both
// transforms, scanning outwards from q, nearer side first, only while (q - p)^2 can still lower some
// lane and the side's remaining sources reach q.
__attribute__((target_clones("avx2", "default"))) void minimumOverSources(
    const SourceView& serving_right, const SourceView& serving_left,
    const SquaredDistanceTransform::Query* __restrict queries, int query_count, std::int32_t* __restrict data,
    std::size_t stride) {
  // Locals: stores through `data` may not alias them, the loop below keeps them in registers.
  const int* __restrict before_positions = serving_right.positions;
  const int* __restrict before_reach = serving_right.reach;
  const std::int32_t* __restrict before_rows = serving_right.rows;
  const int* __restrict after_positions = serving_left.positions;
  const int* __restrict after_reach = serving_left.reach;
  const std::int32_t* __restrict after_rows = serving_left.rows;
  for (int k = 0; k < query_count; ++k) {
    const int q = queries[k].position;
    int before = queries[k].source_before, after = queries[k].source_after;
    // A side is done where its next source does not reach q: by the reach's definition no source
    // beyond it does either (and the sentinels at both ends reach nothing).
    auto distanceBefore = [&] { return before_reach[before] >= q ? q - before_positions[before] : kFarCells; };
    auto distanceAfter = [&] { return after_reach[after] <= q ? after_positions[after] - q : kFarCells; };
    int d_before = distanceBefore(), d_after = distanceAfter();
    if (d_before == kFarCells && d_after == kFarCells) continue;  // no source reaches q
    std::int32_t* own = data + q * stride;
    Split best = split(load(own));
    // The bound tightens as the lanes find near sources.
    std::int32_t bound = reduce(best.to_occupied | best.to_free, maximum);
    for (;;) {
      const bool take_after = d_after <= d_before;
      const int d = take_after ? d_after : d_before;
      const std::int32_t squared = d * d;
      if (squared >= bound) break;
      const std::int32_t* row = take_after ? after_rows + 2 * after++ * kLanes : before_rows + 2 * before-- * kLanes;
      best.to_occupied = minimum(best.to_occupied, load(row) + squared);
      best.to_free = minimum(best.to_free, load(row + kLanes) + squared);
      bound = reduce(best.to_occupied | best.to_free, maximum);
      if (take_after)
        d_after = distanceAfter();
      else
        d_before = distanceBefore();
    }
    const Lanes result = best.to_occupied - best.to_free;
    std::memcpy(own, &result, sizeof result);
  }
}

}  // namespace

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "transformZ finds a run's end by the lowest differing byte");

__attribute__((target_clones("avx2", "default"))) void transformZ(const std::uint8_t* labels, int columns, int nz,
                                                                   int padded_nz, std::int32_t* signed_squared) {
  for (int column = 0; column < columns; ++column, labels += nz, signed_squared += padded_nz) {
    // In a run [a, end) of equal labels the other kind is at a - 1 and end (where inside the column).
    for (int a = 0; a < nz;) {
      // The run's end, 8 labels at a time (columns are mostly long runs): the first label that differs.
      const std::uint64_t run_of_8 = 0x0101010101010101ull * labels[a];
      int end = a + 1;
      bool ended = false;
      for (; end + 8 <= nz; end += 8) {
        std::uint64_t next_8;
        std::memcpy(&next_8, labels + end, sizeof next_8);
        if (const std::uint64_t differ = next_8 ^ run_of_8) {
          end += __builtin_ctzll(differ) / 8;
          ended = true;
          break;
        }
      }
      if (!ended)  // the column's last few
        while (end < nz && labels[end] == labels[a]) ++end;
      const int sign = labels[a] ? -1 : 1;
      const int far = nz + 1;  // farther than any cell of the column
      const int below = a > 0 ? a - 1 : -far, above = end < nz ? end : nz + far;
      for (int z = a; z < end; ++z) {
        const int d = std::min(z - below, above - z);
        signed_squared[z] = sign * (d >= far ? kFarSquared : d * d);
      }
      a = end;
    }
    std::fill(signed_squared + nz, signed_squared + padded_nz, 0);
  }
}

void SquaredDistanceTransform::transformAxis(std::int32_t* data, int n, std::size_t width) {
  const std::size_t tile_width =
      std::min(width, kLanes * std::max<std::size_t>(1, kTileBytes / (n * kLanes * sizeof(std::int32_t))));
  if (tile_width == width) {
    for (std::size_t l = 0; l < width; l += kLanes) transformLanes(data + l, n, width);
    return;
  }
  tile_.resize(n * tile_width);
  for (std::size_t first = 0; first < width; first += tile_width) {
    const std::size_t w = std::min(tile_width, width - first);
    for (int i = 0; i < n; ++i) std::copy_n(data + i * width + first, w, tile_.data() + i * w);
    for (std::size_t l = 0; l < w; l += kLanes) transformLanes(tile_.data() + l, n, w);
    for (int i = 0; i < n; ++i) std::copy_n(tile_.data() + i * w, w, data + i * width + first);
  }
}

void SquaredDistanceTransform::transformLanes(std::int32_t* data, int n, std::size_t stride) {
  // The sources serving their right start at slot 1, after their sentinel; those serving their left
  // get theirs after the last.
  serving_right_.positions.resize(n + 1);
  serving_left_.positions.resize(n + 1);
  queries_.resize(n);
  int right_count, left_count, query_count;
  classifyPositions(data, n, stride, serving_right_.positions.data() + 1, &right_count,
                    serving_left_.positions.data(), &left_count, queries_.data(), &query_count);
  if (right_count + left_count == 0 || query_count == 0) return;  // the lanes are final

  // Of the minimisers for q take the one nearest to q, p: if p < q, p beats p + 1 strictly at q,
  // (q - p)^2 + f(p) < (q - p - 1)^2 + f(p + 1), that is 2 (q - p) <= f(p + 1) - f(p). So a source
  // reaches no farther than half its rise from the neighbour on the side it serves (mirrored for the
  // left). Each source's lanes and reach:
  auto prepare = [&](Sources& sources, int first, int count, int neighbour) {
    sources.rows.resize(2 * static_cast<std::size_t>(count) * kLanes);
    sources.reach.resize(count + 1);
    for (int i = 0; i < count; ++i) {
      const int p = sources.positions[first + i];
      const Split row = split(load(data + p * stride));
      std::memcpy(sources.rows.data() + 2 * i * kLanes, &row.to_occupied, sizeof row.to_occupied);
      std::memcpy(sources.rows.data() + (2 * i + 1) * kLanes, &row.to_free, sizeof row.to_free);
      const std::int32_t rise = largestRise(row, split(load(data + (p + neighbour) * stride)));
      sources.reach[first + i] = p + neighbour * (rise / 2);
    }
  };
  prepare(serving_right_, 1, right_count, 1);
  prepare(serving_left_, 0, left_count, -1);
  // Then the reach of a side as the scan from q meets it: the farthest q reached by this source or any
  // before it (serving right), the nearest reached by this one or any after it (serving left). The
  // sentinels reach nothing.
  std::vector<int>& right_reach = serving_right_.reach;
  std::vector<int>& left_reach = serving_left_.reach;
  right_reach[0] = std::numeric_limits<int>::min();
  for (int i = 2; i <= right_count; ++i) right_reach[i] = std::max(right_reach[i], right_reach[i - 1]);
  left_reach[left_count] = std::numeric_limits<int>::max();
  for (int i = left_count - 2; i >= 0; --i) left_reach[i] = std::min(left_reach[i], left_reach[i + 1]);

  minimumOverSources({serving_right_.positions.data() + 1, right_reach.data() + 1, serving_right_.rows.data()},
                     {serving_left_.positions.data(), left_reach.data(), serving_left_.rows.data()}, queries_.data(),
                     query_count, data, stride);
}

}  // namespace active_hpe::mapping::detail
