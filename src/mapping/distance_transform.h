#pragma once
// Exact squared Euclidean distance transforms in cell units over a row-major (nx, ny, nz) grid, z
// fastest. Private to the mapping library; EsdfMap composes the passes.
//
// Pass z is a two-sweep 1-D distance on the binary labels. Passes y and x work on blocks of
// kLanes adjacent z-lanes at once (contiguous in memory, so no transposes), with the exact 1-D
// transform f'(q) = min_p (q - p)^2 + f(p) computed by one of:
//  - a vectorised brute force over the only p that can win, |q - p| < sqrt(f(q)) (cheap while
//    distances are short, the common case near obstacles), or
//  - Felzenszwalb & Huttenlocher's lower envelope of parabolas per lane (O(n), but branchy),
// whichever a cost estimate says is cheaper for the block.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace active_hpe::mapping::detail {

// "No source on this line (yet)": never wins, and adding a squared window extent cannot overflow.
constexpr std::int32_t kFarSquared = 1 << 29;
constexpr int kLanes = 8;

class SquaredDistanceTransform {
 public:
  // Pass z for one x-plane (ny lines of nz labels): squared distance along z to the nearest label
  // equal to `target`, kFarSquared where the line has none.
  static void transformZ(const std::uint8_t* labels, std::uint8_t target, int ny, int nz, std::int32_t* out);

  // The 1-D transform along an axis for `lanes` (<= kLanes) adjacent lanes: the value at position i
  // of lane l is data[i * stride + l], i < n. In place.
  void transformLanes(std::int32_t* data, int n, std::size_t stride, int lanes);

 private:
  // Felzenszwalb's lower envelope on one contiguous line, in place.
  void transformLine(std::int32_t* f, int n);

  std::vector<std::int32_t> block_, result_, line_;
  std::vector<int> reach_;
  std::vector<int> vertex_;           // parabolas of the lower envelope
  std::vector<std::int64_t> height_;  // f[p] + p^2 of each envelope parabola
};

}  // namespace active_hpe::mapping::detail
