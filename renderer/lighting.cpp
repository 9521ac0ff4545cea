#include "lighting.h"

#include <cstdio>

#include "error.h"

namespace tauview {

const char* segment_lighting_name(SegmentLighting s) {
  return s == SegmentLighting::interpolated ? "interpolated" : "constant";
}

SegmentLighting parse_segment_lighting(const std::string& name) {
  if (name == "interpolated") return SegmentLighting::interpolated;
  if (name == "constant") return SegmentLighting::constant;
  throw Error("unknown segment lighting '" + name + "' (expected interpolated or constant)");
}

void parse_light(const std::string& text, Shading& s) {
  if (text == "head") {
    s.headlight = true;
    return;
  }
  double az = 0, el = 0;
  char tail = 0;
  if (text.rfind("fixed:", 0) == 0 && std::sscanf(text.c_str() + 6, "%lf,%lf%c", &az, &el, &tail) == 2 &&
      std::isfinite(az) && std::isfinite(el)) {
    s.headlight = false;
    s.light_azimuth = az, s.light_elevation = el;
    return;
  }
  throw Error("--light: expected head or fixed:AZ,EL (degrees), got '" + text + "'");
}

std::string light_name(const Shading& s) {
  if (s.headlight) return "head";
  char buf[64];
  std::snprintf(buf, sizeof buf, "fixed:%g,%g", s.light_azimuth, s.light_elevation);
  return buf;
}

void parse_gradient_opacity(const std::string& text, Shading& s) {
  if (text == "off") {
    s.gradient_opacity = false;
    return;
  }
  double lo = 0, hi = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf,%lf%c", &lo, &hi, &tail) == 2 && std::isfinite(lo) && std::isfinite(hi) &&
      lo >= 0 && lo < hi) {
    s.gradient_opacity = true;
    s.gradient_lo = lo, s.gradient_hi = hi;
    return;
  }
  throw Error("--gradient-opacity: expected off or LO,HI with 0 <= LO < HI (data units per world unit), got '" +
              text + "'");
}

std::string gradient_opacity_name(const Shading& s) {
  if (!s.gradient_opacity) return "off";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g,%g", s.gradient_lo, s.gradient_hi);
  return buf;
}

void validate(const Shading& s) {
  auto coeff = [](double v, const char* what) {
    if (!(v >= 0 && v <= 10)) throw Error(std::string(what) + " must be in [0, 10]");
  };
  coeff(s.ambient, "ambient");
  coeff(s.diffuse, "diffuse");
  coeff(s.specular, "specular");
  if (!(s.specular_power >= 1 && s.specular_power <= 128)) throw Error("specular power must be in [1, 128]");
  if (!std::isfinite(s.light_azimuth) || !std::isfinite(s.light_elevation))
    throw Error("light direction must be finite");
  if (s.gradient_opacity &&
      !(std::isfinite(s.gradient_lo) && std::isfinite(s.gradient_hi) && s.gradient_lo >= 0 && s.gradient_lo < s.gradient_hi))
    throw Error("gradient opacity needs finite bounds with 0 <= lo < hi");
}

LightSetup make_light_setup(const Shading& s, const Camera& cam) {
  const Vec3 view = -cam.forward;  // towards the viewer
  Vec3 l = view;
  if (!s.headlight) {
    const double az = s.light_azimuth * M_PI / 180, el = s.light_elevation * M_PI / 180;
    l = {std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az)};
  }
  Vec3 h = l + view;
  h = length(h) > 1e-9 ? normalize(h) : l;
  LightSetup L;
  for (int a = 0; a < 3; ++a) L.l[a] = float(l[a]), L.h[a] = float(h[a]);
  L.ka = float(s.ambient), L.kd = float(s.diffuse), L.ks = float(s.specular), L.p = float(s.specular_power);
  L.p_int = s.specular_power == std::round(s.specular_power) ? int(s.specular_power) : 0;
  L.go = s.gradient_opacity;
  if (L.go) L.go_lo = float(s.gradient_lo), L.go_inv = float(1.0 / (s.gradient_hi - s.gradient_lo));
  return L;
}

}  // namespace tauview

// [SECTION] The first-moment table (tables.h)

#include "tables.h"
#include "transfer_function.h"

namespace tauview {

void bake_moments(const TransferFunction& tf, const BakeParams& p, BakedTables& t) {
  const int n = t.size;
  const double w = (p.window.hi - p.window.lo) / (n - 1);
  const double zb = t.zero_below;
  t.moment.assign(size_t(n), Rgba{});
  double acc[4] = {0, 0, 0, 0};
  constexpr int kSub = 8;  // Simpson's rule per cell, as the summed table's
  for (int i = 1; i < n; ++i) {
    if (i > t.zero_below) {  // cells up to the threshold's entry are zero, as in `summed`
      const double h = 1.0 / kSub;
      for (int k = 0; k < kSub; ++k) {
        const double us[3] = {i - 1 + k * h, i - 1 + (k + 0.5) * h, i - 1 + (k + 1) * h};
        const double wt[3] = {1, 4, 1};
        for (int q = 0; q < 3; ++q) {
          const double u = us[q], tau = u < zb ? 0.0 : tf.tau(p.window.lo + u * w);
          const auto c = tf.rgb(p.window.lo + u * w);
          const double f = h / 6.0 * wt[q] * u * tau * p.step;
          acc[0] += f * c[0], acc[1] += f * c[1], acc[2] += f * c[2], acc[3] += f;
        }
      }
    }
    t.moment[size_t(i)] = {float(acc[0]), float(acc[1]), float(acc[2]), float(acc[3])};
  }
}

}  // namespace tauview
