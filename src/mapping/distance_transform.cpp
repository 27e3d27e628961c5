#include "distance_transform.h"

#include <algorithm>
#include <cmath>

namespace active_hpe::mapping::detail {
namespace {

// Brute force over the window of each position; lanes are independent, so the inner loop
// vectorises (an AVX2 clone is picked at load time where the CPU has it).
__attribute__((target_clones("avx2", "default"))) void windowedMinimum(const std::int32_t* __restrict block,
                                                                       const int* __restrict reach, int n,
                                                                       std::int32_t* __restrict result) {
  for (int q = 0; q < n; ++q) {
    std::int32_t best[kLanes];
    for (int l = 0; l < kLanes; ++l) best[l] = block[q * kLanes + l];
    const int lo = std::max(0, q - reach[q]), hi = std::min(n - 1, q + reach[q]);
    for (int p = lo; p <= hi; ++p) {
      const std::int32_t d2 = (q - p) * (q - p);
      for (int l = 0; l < kLanes; ++l) best[l] = std::min(best[l], block[p * kLanes + l] + d2);
    }
    for (int l = 0; l < kLanes; ++l) result[q * kLanes + l] = best[l];
  }
}

// Largest |q - p| at which a source p can still lower a value f: (q - p)^2 < f.
int reachOf(std::int32_t f, int n) {
  if (f >= kFarSquared) return n;
  if (f == 0) return -1;
  int r = static_cast<int>(std::sqrt(float(f - 1)));  // floor(sqrt(f - 1)), corrected for rounding
  if (r * r > f - 1) --r;
  if ((r + 1) * (r + 1) <= f - 1) ++r;
  return r;
}

// Rough cycles: a window step serves all lanes in ~2 cycles, an envelope step ~30 per lane.
constexpr double kWindowStepCost = 2.0, kEnvelopeStepCost = 30.0;

}  // namespace

void SquaredDistanceTransform::transformZ(const std::uint8_t* labels, std::uint8_t target, int ny, int nz,
                                          std::int32_t* out_plane) {
  // Between two consecutive targets a and b the distance is min(z - a, b - z): find the targets,
  // then fill each gap in a loop the compiler vectorises.
  for (int y = 0; y < ny; ++y) {
    const std::uint8_t* in = labels + static_cast<size_t>(y) * nz;
    std::int32_t* out = out_plane + static_cast<size_t>(y) * nz;
    int previous = -1;
    for (int z = 0; z < nz; ++z) {
      if (in[z] != target) continue;
      if (previous < 0) {
        for (int i = 0; i < z; ++i) out[i] = (z - i) * (z - i);
      } else {
        for (int i = previous + 1; i < z; ++i) {
          const int d = std::min(i - previous, z - i);
          out[i] = d * d;
        }
      }
      out[z] = 0;
      previous = z;
    }
    if (previous < 0) {
      std::fill(out, out + nz, kFarSquared);
    } else {
      for (int i = previous + 1; i < nz; ++i) out[i] = (i - previous) * (i - previous);
    }
  }
}

void SquaredDistanceTransform::transformLanes(std::int32_t* data, int n, std::size_t stride, int lanes) {
  // Most blocks are already final (every lane constant along the line, or without any source):
  // find out by reading only.
  std::int32_t lo[kLanes], hi[kLanes];
  for (int l = 0; l < kLanes; ++l) lo[l] = hi[l] = l < lanes ? data[l] : 0;
  if (lanes == kLanes) {  // the common case, in a form the compiler vectorises
    for (int i = 1; i < n; ++i) {
      const std::int32_t* in = data + i * stride;
      for (int l = 0; l < kLanes; ++l) {
        lo[l] = std::min(lo[l], in[l]);
        hi[l] = std::max(hi[l], in[l]);
      }
    }
  } else {
    for (int i = 1; i < n; ++i)
      for (int l = 0; l < lanes; ++l) {
        lo[l] = std::min(lo[l], data[i * stride + l]);
        hi[l] = std::max(hi[l], data[i * stride + l]);
      }
  }
  bool final = true;
  for (int l = 0; l < lanes; ++l) final = final && (lo[l] == hi[l] || lo[l] >= kFarSquared);
  if (final) return;

  // Unused lanes hold 0 (a source): they cost nothing and are not written back.
  block_.assign(static_cast<size_t>(n) * kLanes, 0);
  for (int i = 0; i < n; ++i) std::copy(data + i * stride, data + i * stride + lanes, block_.data() + i * kLanes);
  reach_.resize(n);
  double window_steps = 0.0;
  for (int q = 0; q < n; ++q) {
    const std::int32_t* row = block_.data() + q * kLanes;
    reach_[q] = reachOf(*std::max_element(row, row + kLanes), n);
    window_steps += std::min(n, 2 * reach_[q] + 1);
  }
  if (window_steps * kWindowStepCost <= double(n) * lanes * kEnvelopeStepCost) {
    result_.resize(block_.size());
    windowedMinimum(block_.data(), reach_.data(), n, result_.data());
    for (int i = 0; i < n; ++i) std::copy(result_.data() + i * kLanes, result_.data() + i * kLanes + lanes, data + i * stride);
    return;
  }
  line_.resize(n);
  for (int l = 0; l < lanes; ++l) {
    for (int i = 0; i < n; ++i) line_[i] = block_[i * kLanes + l];
    transformLine(line_.data(), n);
    for (int i = 0; i < n; ++i) data[i * stride + l] = line_[i];
  }
}

void SquaredDistanceTransform::transformLine(std::int32_t* f, int n) {
  vertex_.resize(n);
  height_.resize(n);
  int* __restrict vertex = vertex_.data();
  std::int64_t* __restrict height = height_.data();
  // Lower envelope of the parabolas of the only sources that can win somewhere else: p can be the
  // minimiser at q > p only if f[p + 1] > f[p] + 2 (q - p) - 1 >= f[p] + 1 (and mirrored for q < p),
  // so a line that is flat apart from a few dips only enters its dips. Intersections are compared by
  // cross-multiplication (no division): parabola p (left neighbour r) is hidden by q when
  // s(p, q) <= s(r, p), s(a, b) = (H(b) - H(a)) / 2 (b - a), H(a) = f[a] + a^2.
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] >= kFarSquared) continue;
    const bool serves_right = q + 1 < n && f[q + 1] > f[q] + 1;
    const bool serves_left = q > 0 && f[q - 1] > f[q] + 1;
    if (!serves_right && !serves_left) continue;
    const std::int64_t hq = std::int64_t(f[q]) + std::int64_t(q) * q;
    while (k >= 1 && (hq - height[k]) * (vertex[k] - vertex[k - 1]) <= (height[k] - height[k - 1]) * (q - vertex[k])) --k;
    ++k;
    vertex[k] = q;
    height[k] = hq;
  }
  if (k < 0) return;  // every cell is its own best source
  // Read the envelope (parabola j + 1 takes over from j where s(j, j + 1) < q), in place, against
  // each cell's own value: (q - p)^2 + f[p] = q^2 - 2 q p + H(p).
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (j < k && height[j + 1] - height[j] < 2 * std::int64_t(q) * (vertex[j + 1] - vertex[j])) ++j;
    const std::int64_t from_envelope = height[j] + std::int64_t(q) * (q - 2 * vertex[j]);
    f[q] = static_cast<std::int32_t>(std::min<std::int64_t>(f[q], from_envelope));
  }
}

}  // namespace active_hpe::mapping::detail
