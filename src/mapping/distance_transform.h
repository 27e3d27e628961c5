#pragma once
// Exact squared Euclidean distance transforms in cell units, separable over the three axes (Felzenszwalb
// & Huttenlocher's f'(q) = min_p (q - p)^2 + f(p) per axis). Private to the mapping library; EsdfMap
// composes the passes over a row-major (nx, ny, padded nz) grid, z fastest, with nz padded to a
// multiple of kLanes so that every pass works on whole blocks of kLanes adjacent z-lanes.
//
// Pass z is a run-length pass on the binary labels, for both targets at once. Passes y and x take
// kLanes adjacent z-lanes at once (contiguous in memory, so no transposes; integer SIMD across the
// lanes). Of the lower envelope only its possible parabolas are tried: the "candidates", positions
// that are lower than a neighbour by more than 1 (usually the few edges of obstacles), each scanned
// outwards from the query only while it can still win. Cells whose lanes are all <= 1, and blocks
// without candidates, are final and left alone. Pass x reads lines whose rows are a plane apart, so
// it works on tiles copied to contiguous memory, and hands them on without writing them back.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace active_hpe::mapping::detail {

// "No source on this line (yet)": never wins, and adding a squared window extent cannot overflow.
constexpr std::int32_t kFarSquared = 1 << 29;
constexpr int kLanes = 8;
// Lines longer than this (n * width * 4 bytes) are transformed in tiles copied to contiguous memory:
// the rows of a line are then far apart, and reading them in place is a cache miss each.
constexpr std::size_t kTileBytes = 512 * 1024;

// Pass z for `columns` consecutive columns of nz labels (0 free, 1 occupied): the squared distance
// along z to the nearest occupied and to the nearest free cell (0 on cells of that kind, kFarSquared
// where the column has none), written to columns of padded_nz values with the padding set to 0.
void transformZ(const std::uint8_t* labels, int columns, int nz, int padded_nz, std::int32_t* to_occupied,
                std::int32_t* to_free);

class SquaredDistanceTransform {
 public:
  // The 1-D transform along an axis of n positions with `width` lanes each (a multiple of kLanes):
  // the value at position i of lane l is data[i * width + l]. In place.
  void transformAxis(std::int32_t* data, int n, std::size_t width);

  // The same on two fields a and b at once, for their last pass: tiles of whole groups of
  // `group` lanes (width a multiple of group, group a multiple of kLanes) are copied to contiguous memory,
  // transformed and handed to finish(first, tile_width, tile_a, tile_b) (lane first + l of position i
  // at tile_x[i * tile_width + l]), so the results are used while in cache and never written back.
  template <typename Finish>
  void finishAxis(const std::int32_t* a, const std::int32_t* b, int n, std::size_t width, std::size_t group,
                  Finish&& finish) {
    const std::size_t tile_width =
        std::min(width, group * std::max<std::size_t>(1, kTileBytes / (2 * n * group * sizeof(std::int32_t))));
    tile_.resize(2 * n * tile_width);
    for (std::size_t first = 0; first < width; first += tile_width) {
      const std::size_t w = std::min(tile_width, width - first);
      std::int32_t* tile_a = tile_.data();
      std::int32_t* tile_b = tile_a + n * w;
      for (int i = 0; i < n; ++i) {
        std::copy_n(a + i * width + first, w, tile_a + i * w);
        std::copy_n(b + i * width + first, w, tile_b + i * w);
      }
      for (std::size_t l = 0; l < w; l += kLanes) {
        transformLanes(tile_a + l, n, w);
        transformLanes(tile_b + l, n, w);
      }
      finish(first, w, static_cast<const std::int32_t*>(tile_a), static_cast<const std::int32_t*>(tile_b));
    }
  }

 private:
  // The same for kLanes adjacent lanes, at data[i * stride + l].
  void transformLanes(std::int32_t* data, int n, std::size_t stride);

  std::vector<std::int32_t> tile_;
  std::vector<int> candidates_, active_;
  std::vector<std::int32_t> candidate_rows_;  // the candidates' lanes before the pass
};

}  // namespace active_hpe::mapping::detail
