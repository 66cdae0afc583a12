#pragma once
// Exact squared Euclidean distance transform, Felzenszwalb & Huttenlocher (2012), "Distance
// Transforms of Sampled Functions": one O(n) lower-envelope pass per axis. Used by the costmap
// inflation (2D) and the ESDF (3D). Written here because it is 40 lines and the pass must run on
// strided rows of our own grids without copies into a library's layout.

#include <cstddef>
#include <limits>
#include <vector>

namespace morphnav::mapping::edt {

inline constexpr float kInf = std::numeric_limits<float>::infinity();

/// Scratch buffers for one 1D pass over up to n samples.
struct Scratch {
  std::vector<float> f, d, z;
  std::vector<int> v;
  explicit Scratch(std::size_t n) : f(n), d(n), z(n + 1), v(n) {}
};

/// In place: data[i * stride] (i < n) becomes min_j (data[j] + (i - j)^2).
inline void pass1d(float* data, int n, std::ptrdiff_t stride, Scratch& s) {
  int first = -1;
  for (int i = 0; i < n; ++i) {
    s.f[i] = data[i * stride];
    if (first < 0 && s.f[i] != kInf) first = i;
  }
  if (first < 0) return;                // no finite sample: stays infinite
  const auto cut = [&](int q, int p) {  // where parabola q starts to lie below parabola p
    return ((s.f[q] + float(q) * q) - (s.f[p] + float(p) * p)) / (2.0f * float(q - p));
  };
  int k = 0;
  s.v[0] = first;
  s.z[0] = -kInf;
  s.z[1] = kInf;
  for (int q = first + 1; q < n; ++q) {
    if (s.f[q] == kInf) continue;
    float x = cut(q, s.v[k]);
    while (x <= s.z[k])
      x = cut(q, s.v[--k]);  // z[0] = -inf ends the loop at k = 0
    ++k;
    s.v[k] = q;
    s.z[k] = x;
    s.z[k + 1] = kInf;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (s.z[j + 1] < float(q))
      ++j;
    const float dq = float(q - s.v[j]);
    data[q * stride] = dq * dq + s.f[s.v[j]];
  }
}

}  // namespace morphnav::mapping::edt
