#include "tables.h"

#include <algorithm>
#include <cmath>

#include "error.h"
#include "volume.h"

namespace tauview {

const char* method_name(Method m) {
  switch (m) {
    case Method::standard: return "standard";
    case Method::preint: return "preint";
    case Method::preint_simple: return "preint-simple";
    case Method::preint_exact: return "preint-exact";
    case Method::preint_full: return "preint-full";
    case Method::reference: return "reference";
  }
  return "?";
}

Method parse_method(const std::string& name) {
  for (Method m : kAllMethods)
    if (name == method_name(m)) return m;
  throw Error("unknown method '" + name +
              "' (expected standard, preint, preint-simple, preint-exact, preint-full or reference)");
}

DataWindow default_window(const Volume& v) {
  if (!v.is16 && v.value_scale == 1.0 && v.value_offset == 0.0) return {0, 255};
  ValueRange r = value_range(v);
  if (!(r.max > r.min)) return {r.min, r.min + 1};
  return {r.min, r.max};
}

double BakedTables::coord_of(double value) const {
  return (value - window.lo) * (size - 1) / (window.hi - window.lo);
}

bool BakedTables::range_is_empty(float u_lo, float u_hi) const {
  // A lookup at u reads cell min(floor(u), size - 2) (both endpoints of it).
  auto cell = [&](float u) { return std::clamp(int(std::floor(u)), 0, size - 2); };
  int c0 = cell(u_lo), c1 = cell(u_hi);
  return cell_prefix[size_t(c1) + 1] == cell_prefix[size_t(c0)];
}

namespace {

// Simpson's rule over [u0, u1] of f (exact for the quadratic c tau on each linear piece).
template <class F>
void simpson(double u0, double u1, int n, F&& f, double out[4]) {
  double h = (u1 - u0) / n;
  for (int k = 0; k < 4; ++k) out[k] = 0;
  for (int i = 0; i < n; ++i) {
    double a = u0 + i * h, m = a + 0.5 * h, b = a + h;
    double fa[4], fm[4], fb[4];
    f(a, fa), f(m, fm), f(b, fb);
    for (int k = 0; k < 4; ++k) out[k] += h / 6.0 * (fa[k] + 4 * fm[k] + fb[k]);
  }
}

}  // namespace

BakedTables bake(const TransferFunction& tf, const BakeParams& p) {
  if (p.size != 256 && p.size != 1024 && p.size != 4096)
    throw Error("table size must be 256, 1024 or 4096 (got " + std::to_string(p.size) + ")");
  if (!(p.step > 0) || !std::isfinite(p.step)) throw Error("sample distance must be positive");
  if (!(p.window.hi > p.window.lo) || !std::isfinite(p.window.lo) || !std::isfinite(p.window.hi))
    throw Error("data window must have lo < hi");
  const int n = p.size;
  BakedTables t;
  t.size = n;
  t.step = float(p.step);
  t.window = p.window;
  const double w = (p.window.hi - p.window.lo) / (n - 1);
  auto value_at = [&](double u) { return p.window.lo + u * w; };

  if (p.threshold) {
    double uc = t.coord_of(*p.threshold);
    t.threshold_coord = float(uc);
    t.zero_below = std::clamp(int(std::ceil(uc)), 0, n);
  }
  const double zb = t.zero_below;
  auto tau_at = [&](double u) { return u < zb ? 0.0 : tf.tau(value_at(u)); };
  // Point tables: entry zero_below itself is zero too, so that standard's lerp below the
  // threshold reads only zeros.
  auto point_tau = [&](int i) { return (p.threshold && i <= t.zero_below) ? 0.0 : tf.tau(value_at(i)); };

  t.summed.resize(size_t(n));
  t.point.resize(size_t(n));
  t.color_tau.resize(size_t(n));
  std::vector<double> T(size_t(n) * 4, 0.0);  // double-precision running integrals
  std::vector<bool> cell_nonzero(size_t(n), false);
  double acc[4] = {0, 0, 0, 0};
  for (int i = 0; i < n; ++i) {
    if (i > 0) {
      // Integrate c tau and tau over the cell [i-1, i]; split at the threshold's zero edge.
      double part[4];
      simpson(i - 1, i, 8, [&](double u, double out[4]) {
        double ta = tau_at(u);
        auto c = tf.rgb(value_at(u));
        out[0] = c[0] * ta, out[1] = c[1] * ta, out[2] = c[2] * ta, out[3] = ta;
      }, part);
      // Cells below the threshold's entry are zero as a whole, so T is constant on [0, zb].
      if (i <= t.zero_below) part[0] = part[1] = part[2] = part[3] = 0;
      for (int k = 0; k < 4; ++k) acc[k] += part[k] * p.step;
      cell_nonzero[size_t(i - 1)] = part[3] > 0;
    }
    for (int k = 0; k < 4; ++k) T[size_t(i) * 4 + k] = acc[k];
    t.summed[size_t(i)] = {float(acc[0]), float(acc[1]), float(acc[2]), float(acc[3])};

    double ta = point_tau(i);
    auto c = tf.rgb(value_at(i));
    double alpha = -std::expm1(-ta * p.step);
    t.point[size_t(i)] = {float(c[0] * alpha), float(c[1] * alpha), float(c[2] * alpha), float(alpha)};
    t.color_tau[size_t(i)] = {float(c[0]), float(c[1]), float(c[2]), float(ta * p.step)};
  }
  for (int i = 0; i + 1 < n; ++i)
    if (t.point[size_t(i)].a > 0 || t.point[size_t(i) + 1].a > 0) cell_nonzero[size_t(i)] = true;
  t.cell_prefix.assign(size_t(n) + 1, 0);
  for (int i = 0; i < n; ++i) t.cell_prefix[size_t(i) + 1] = t.cell_prefix[size_t(i)] + (cell_nonzero[size_t(i)] ? 1 : 0);

  if (p.full_table) {
    if (n != 256) throw Error("preint-full needs a table size of 256");
    // Engel et al.'s 2D table with self-attenuation: the segment from s_f (front) to s_b
    // (back) is cut into sub-segments, each integrated without self-attenuation (double
    // precision, exact exp) and composited front to back.
    auto lookup = [&](double u, double out[4]) {
      int i = std::clamp(int(u), 0, n - 2);
      double f = u - i;
      for (int k = 0; k < 4; ++k) out[k] = T[size_t(i) * 4 + k] + f * (T[size_t(i + 1) * 4 + k] - T[size_t(i) * 4 + k]);
    };
    t.full.resize(size_t(n) * size_t(n));
    for (int f = 0; f < n; ++f)
      for (int b = 0; b < n; ++b) {
        double lo[4], hi[4];
        lookup(std::min(f, b), lo), lookup(std::max(f, b), hi);
        double depth = hi[3] - lo[3];
        if (f == b) depth = T[size_t(std::min(f + 1, n - 1)) * 4 + 3] - T[size_t(std::min(f + 1, n - 1) - 1) * 4 + 3];
        int m = std::clamp(std::abs(b - f) + int(std::ceil(depth * 4)), 4, 64);
        double C[3] = {0, 0, 0}, trans = 1;
        for (int k = 0; k < m && trans > 0; ++k) {
          double u0 = f + (b - f) * double(k) / m, u1 = f + (b - f) * double(k + 1) / m;
          double e[4];
          if (std::abs(u1 - u0) < 1e-9) {
            int c = std::clamp(int(u0), 0, n - 2);
            for (int q = 0; q < 4; ++q) e[q] = (T[size_t(c + 1) * 4 + q] - T[size_t(c) * 4 + q]) / m;
          } else {
            double a[4], z[4];
            lookup(std::min(u0, u1), a), lookup(std::max(u0, u1), z);
            for (int q = 0; q < 4; ++q) e[q] = (z[q] - a[q]) / std::abs(u1 - u0) / m;
          }
          double alpha = -std::expm1(-e[3]);
          // Emission of a homogeneous sub-segment with self-attenuation: C = c (1 - e^-x),
          // where c = K / T is the sub-segment's mean colour.
          double scale = e[3] > 1e-12 ? alpha / e[3] : 1.0;
          for (int q = 0; q < 3; ++q) C[q] += trans * e[q] * scale;
          trans *= 1 - alpha;
        }
        t.full[size_t(f) * size_t(n) + size_t(b)] = {float(C[0]), float(C[1]), float(C[2]), float(1 - trans)};
      }
  }
  return t;
}

BakedTables bake_for(const TransferFunction& tf, const BakeParams& p, const Volume& v) {
  BakedTables t = bake(tf, p);
  if (p.moments) bake_moments(tf, p, t);
  double k = (p.size - 1) / (p.window.hi - p.window.lo);
  t.coord_scale = float(v.value_scale * k);
  t.coord_offset = float((v.value_offset - p.window.lo) * k);
  return t;
}

}  // namespace tauview
