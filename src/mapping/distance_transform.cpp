#include "distance_transform.h"

#include <algorithm>
#include <cstring>

// The vector helpers below are internal and inlined: the ABI GCC warns about never applies.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace active_hpe::mapping::detail {
namespace {

// kLanes adjacent lanes as one value (GCC vector extension: SIMD where the target has it, and the
// functions below get an AVX2 clone, picked at load time where the CPU has it).
using Lanes = std::int32_t __attribute__((vector_size(kLanes * sizeof(std::int32_t))));

Lanes load(const std::int32_t* p) {
  Lanes v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

static_assert(kLanes == 8, "reduce() is written for 8 lanes");

template <typename Op>
std::int32_t reduce(const Lanes& lanes, Op op) {
  Lanes v = lanes;
  v = op(v, __builtin_shuffle(v, Lanes{4, 5, 6, 7, 0, 1, 2, 3}));
  v = op(v, __builtin_shuffle(v, Lanes{2, 3, 0, 1, 6, 7, 4, 5}));
  v = op(v, __builtin_shuffle(v, Lanes{1, 0, 3, 2, 5, 4, 7, 6}));
  return v[0];
}

// Lists, in one read of the lanes, (1) the candidates: the positions p that can be the strict
// minimiser of some other position in some lane. p beats p + 1 at some q > p only if f(p + 1) >
// f(p) + 1 (otherwise (q - p - 1)^2 + f(p + 1) <= (q - p)^2 + f(p) for every q > p), and mirrored
// for q < p; usually the few edges of obstacles. (2) The active positions: those where some lane is
// > 1 (any other source is at least 1 away, so values <= 1 are final).
__attribute__((target_clones("avx2", "default"))) void classifyPositions(const std::int32_t* __restrict data, int n,
                                                                          std::size_t stride,
                                                                          int* __restrict candidates,
                                                                          int* __restrict candidate_count,
                                                                          int* __restrict active,
                                                                          int* __restrict active_count) {
  auto any = [](const Lanes& x, const Lanes& y) -> Lanes { return x | y; };
  int candidate_end = 0, active_end = 0;
  int serves_left = 0;  // p is lower than p - 1 by more than 1 in some lane
  Lanes a = load(data);
  for (int p = 0; p < n; ++p) {
    // Bit 0: p rises to p + 1 by more than 1 (p serves q > p); bit 1: p + 1 serves q <= p; bit 2: active.
    std::int32_t flags;
    if (p + 1 < n) {
      // The next block of lanes is next in memory: fetch its line now.
      __builtin_prefetch(data + (p + 1) * stride + 2 * kLanes);
      const Lanes b = load(data + (p + 1) * stride);
      const Lanes rise = b - a;
      flags = reduce(((rise > 1) & 1) | ((rise < -1) & 2) | ((a > 1) & 4), any);
      a = b;
    } else {
      flags = reduce((a > 1) & 4, any);
    }
    candidates[candidate_end] = p;
    candidate_end += ((flags & 1) | serves_left) != 0;
    active[active_end] = p;
    active_end += (flags & 4) != 0;
    serves_left = flags & 2;
  }
  *candidate_count = candidate_end;
  *active_count = active_end;
}

// f'(q) = min(f(q), min over the candidates p of f(p) + (q - p)^2) at the active q, scanning outwards
// from q only while (q - p)^2 can still lower some lane; `rows` holds the candidates' lanes before
// the pass.
__attribute__((target_clones("avx2", "default"))) void minimumOverCandidates(
    const int* __restrict candidates, const std::int32_t* __restrict rows, int candidate_count,
    const int* __restrict active, int active_count, std::int32_t* __restrict data, std::size_t stride) {
  auto min = [](const Lanes& x, const Lanes& y) -> Lanes { return x < y ? x : y; };
  auto max = [](const Lanes& x, const Lanes& y) -> Lanes { return x > y ? x : y; };
  constexpr int kFarCells = 1 << 15;  // farther than any line, (kFarCells)^2 >= any bound
  int next = 0;  // first candidate >= q
  for (int k = 0; k < active_count; ++k) {
    const int q = active[k];
    while (next < candidate_count && candidates[next] < q) ++next;
    std::int32_t* own = data + q * stride;
    Lanes best = load(own);
    // Outwards by distance, nearer side first; the bound tightens as the lanes find near sources.
    std::int32_t bound = reduce(best, max);
    int right = next, left = next - 1;
    for (;;) {
      const int d_right = right < candidate_count ? candidates[right] - q : kFarCells;
      const int d_left = left >= 0 ? q - candidates[left] : kFarCells;
      const int i = d_right <= d_left ? right++ : left--;
      const int d = std::min(d_right, d_left);
      if (d * d >= bound) break;
      best = min(best, load(rows + i * kLanes) + d * d);
      bound = reduce(best, max);
    }
    std::memcpy(own, &best, sizeof best);
  }
}

}  // namespace

__attribute__((target_clones("avx2", "default"))) void transformZ(const std::uint8_t* labels, int columns, int nz,
                                                                   int padded_nz, std::int32_t* to_occupied,
                                                                   std::int32_t* to_free) {
  for (int column = 0; column < columns; ++column, labels += nz, to_occupied += padded_nz, to_free += padded_nz) {
    // In a run [a, end) of equal labels the other kind is at a - 1 and end (where inside the column).
    for (int a = 0; a < nz;) {
      // The run's end, 8 labels at a time while they all equal labels[a] (columns are mostly long runs).
      const std::uint64_t run_of_8 = 0x0101010101010101ull * labels[a];
      int end = a + 1;
      while (end + 8 <= nz) {
        std::uint64_t next_8;
        std::memcpy(&next_8, labels + end, sizeof next_8);
        if (next_8 != run_of_8) break;
        end += 8;
      }
      while (end < nz && labels[end] == labels[a]) ++end;
      std::int32_t* to_own = labels[a] ? to_occupied : to_free;
      std::int32_t* to_other = labels[a] ? to_free : to_occupied;
      const int far = nz + 1;  // farther than any cell of the column
      const int below = a > 0 ? a - 1 : -far, above = end < nz ? end : nz + far;
      for (int z = a; z < end; ++z) {
        const int d = std::min(z - below, above - z);
        to_own[z] = 0;
        to_other[z] = d >= far ? kFarSquared : d * d;
      }
      a = end;
    }
    for (int z = nz; z < padded_nz; ++z) to_occupied[z] = to_free[z] = 0;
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
  candidates_.resize(n);
  active_.resize(n);
  int candidate_count, active_count;
  classifyPositions(data, n, stride, candidates_.data(), &candidate_count, active_.data(), &active_count);
  if (candidate_count == 0 || active_count == 0) return;  // the lanes are final
  candidate_rows_.resize(static_cast<size_t>(candidate_count) * kLanes);
  for (int i = 0; i < candidate_count; ++i)
    std::copy_n(data + candidates_[i] * stride, kLanes, candidate_rows_.data() + i * kLanes);
  minimumOverCandidates(candidates_.data(), candidate_rows_.data(), candidate_count, active_.data(), active_count, data,
                        stride);
}

}  // namespace active_hpe::mapping::detail
