#pragma once
// Exact signed squared Euclidean distance transforms in cell units, separable over the three axes
// (Felzenszwalb & Huttenlocher's f'(q) = min_p (q - p)^2 + f(p) per axis). Private to the mapping
// library; EsdfMap composes the passes over a row-major (nx, ny, padded nz) grid, z fastest, with nz
// padded to a multiple of kLanes so that every pass works on whole blocks of kLanes adjacent z-lanes.
//
// One value per cell carries both targets: +s on a free cell, s = the squared distance to the nearest
// occupied cell, and -s on an occupied cell, s = the squared distance to the nearest free cell (0 only
// in the padding). A pass transforms both at once: toward occupied cells it sees max(v, 0) (0 on the
// occupied cells, its sources), toward free cells max(-v, 0); each cell is 0 in one of the two before
// and after the pass, so the result is again their difference. One field instead of two halves the
// memory the passes stream through, and the two share their bookkeeping.
//
// Pass z is a run-length pass on the binary labels. Passes y and x take kLanes adjacent z-lanes at
// once (contiguous in memory, so no transposes; integer SIMD across the lanes). Of the lower envelope
// only its possible parabolas are tried: the "sources", positions lower than a neighbour by more than
// 1 (usually the few edges of obstacles), each only on the side of that neighbour and only as far as
// it can win there, and scanned outwards from the query only while they can still lower a lane.
// Cells whose lanes are all within [-1, 1], and blocks without sources, are final and left alone.
// Pass x reads lines whose rows are a plane apart, so it works on tiles copied to contiguous memory,
// and hands them on without writing them back.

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

// Pass z for `columns` consecutive columns of nz labels (0 free, 1 occupied): the signed squared
// distance along z to the nearest cell of the other kind (+ on free cells, - on occupied ones,
// +-kFarSquared where the column has none), written to columns of padded_nz values, the padding 0.
void transformZ(const std::uint8_t* labels, int columns, int nz, int padded_nz, std::int32_t* signed_squared);

class SquaredDistanceTransform {
 public:
  // The 1-D transform along an axis of n positions with `width` lanes each (a multiple of kLanes):
  // the value at position i of lane l is data[i * width + l]. In place.
  void transformAxis(std::int32_t* data, int n, std::size_t width);

  // The same for the last pass: tiles of whole groups of `group` lanes (width a multiple of group,
  // group a multiple of kLanes) are copied to contiguous memory, transformed and handed to
  // finish(first, tile_width, tile) (lane first + l of position i at tile[i * tile_width + l]), so the
  // results are used while in cache and never written back.
  template <typename Finish>
  void finishAxis(const std::int32_t* data, int n, std::size_t width, std::size_t group, Finish&& finish) {
    const std::size_t tile_width =
        std::min(width, group * std::max<std::size_t>(1, kTileBytes / (n * group * sizeof(std::int32_t))));
    tile_.resize(n * tile_width);
    for (std::size_t first = 0; first < width; first += tile_width) {
      const std::size_t w = std::min(tile_width, width - first);
      for (int i = 0; i < n; ++i) std::copy_n(data + i * width + first, w, tile_.data() + i * w);
      for (std::size_t l = 0; l < w; l += kLanes) transformLanes(tile_.data() + l, n, w);
      finish(first, w, static_cast<const std::int32_t*>(tile_.data()));
    }
  }

  // A position some source may lower, with the index of the nearest source before it that serves
  // its right and of the nearest after it that serves its left.
  struct Query {
    int position, source_before, source_after;
  };

 private:
  // The same for kLanes adjacent lanes, at data[i * stride + l].
  void transformLanes(std::int32_t* data, int n, std::size_t stride);

  // The sources of one side, ascending: their positions, their lanes before the pass as the two
  // transforms see them (kLanes toward occupied, then kLanes toward free cells, per source), and how
  // far each side's sources reach (see transformLanes). One slot more than sources for a sentinel.
  struct Sources {
    std::vector<int> positions, reach;
    std::vector<std::int32_t> rows;
  };

  std::vector<std::int32_t> tile_;
  Sources serving_right_, serving_left_;
  std::vector<Query> queries_;
};

}  // namespace active_hpe::mapping::detail
