#include "volume.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "error.h"

namespace tauview {

const char* sample_type_name(SampleType t) {
  switch (t) {
    case SampleType::u8: return "uint8";
    case SampleType::u16: return "uint16";
    case SampleType::i16: return "int16";
    case SampleType::f32: return "float32";
  }
  return "?";
}

SampleType parse_sample_type(const std::string& name) {
  if (name == "uint8" || name == "u8") return SampleType::u8;
  if (name == "uint16" || name == "u16") return SampleType::u16;
  if (name == "int16" || name == "i16") return SampleType::i16;
  if (name == "float32" || name == "float" || name == "f32") return SampleType::f32;
  throw Error("unknown sample type '" + name + "' (expected uint8, uint16, int16 or float32)");
}

int sample_type_bytes(SampleType t) {
  switch (t) {
    case SampleType::u8: return 1;
    case SampleType::u16:
    case SampleType::i16: return 2;
    case SampleType::f32: return 4;
  }
  return 1;
}

ValueRange value_range(const Volume& v) {
  uint32_t lo = std::numeric_limits<uint32_t>::max(), hi = 0;
  if (v.is16) {
    auto [a, b] = std::minmax_element(v.data16.begin(), v.data16.end());
    if (a != v.data16.end()) lo = *a, hi = *b;
  } else {
    auto [a, b] = std::minmax_element(v.data8.begin(), v.data8.end());
    if (a != v.data8.end()) lo = *a, hi = *b;
  }
  if (lo > hi) return {};
  return {lo * v.value_scale + v.value_offset, hi * v.value_scale + v.value_offset};
}

std::vector<uint64_t> histogram(const Volume& v, ValueRange range, int bins) {
  TAUVIEW_CHECK(bins > 0);
  std::vector<uint64_t> h(size_t(bins), 0);
  double width = range.max - range.min;
  double scale = width > 0 ? bins / width : 0.0;
  size_t n = v.voxel_count();
  for (size_t i = 0; i < n; ++i) {
    double b = (v.value(i) - range.min) * scale;
    int bi = std::clamp(int(b), 0, bins - 1);
    ++h[size_t(bi)];
  }
  return h;
}

void validate(const Volume& v, const std::string& what) {
  for (int a = 0; a < 3; ++a) {
    if (v.dims[a] < 2)
      throw Error(what + ": dimension " + std::to_string(a) + " is " + std::to_string(v.dims[a]) +
                  " (each dimension must be at least 2)");
    if (!(v.spacing[a] > 0) || !std::isfinite(v.spacing[a]))
      throw Error(what + ": spacing must be positive and finite");
  }
  size_t n = v.voxel_count();
  if ((v.is16 ? v.data16.size() : v.data8.size()) != n)
    throw Error(what + ": sample count does not match the dimensions");
}

// [SECTION] Built-in volumes

Volume make_constant(std::array<int, 3> dims, uint8_t value) {
  Volume v;
  v.dims = dims;
  v.data8.assign(v.voxel_count(), value);
  v.name = "constant";
  return v;
}

Volume make_ramp_x(std::array<int, 3> dims, double v0, double v1, bool is16) {
  Volume v;
  v.dims = dims;
  v.is16 = is16;
  v.source_type = is16 ? SampleType::u16 : SampleType::u8;
  size_t n = v.voxel_count();
  if (is16) v.data16.resize(n); else v.data8.resize(n);
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) {
        double t = dims[0] > 1 ? double(x) / (dims[0] - 1) : 0.0;
        double val = std::round(v0 + (v1 - v0) * t);
        size_t i = v.index(x, y, z);
        if (is16) v.data16[i] = uint16_t(std::clamp(val, 0.0, 65535.0));
        else v.data8[i] = uint8_t(std::clamp(val, 0.0, 255.0));
      }
  v.name = "ramp";
  return v;
}

Volume sample_unit_cube(int n, const std::function<double(double, double, double)>& f) {
  Volume v;
  v.dims = {n, n, n};
  v.data8.resize(v.voxel_count());
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        // Map grid points onto [-1, 1]^3.
        double px = 2.0 * x / (n - 1) - 1, py = 2.0 * y / (n - 1) - 1, pz = 2.0 * z / (n - 1) - 1;
        double val = std::clamp(f(px, py, pz), 0.0, 1.0);
        v.data8[v.index(x, y, z)] = uint8_t(std::lround(val * 255.0));
      }
  return v;
}

namespace {

Volume generate(const std::string& name, int n, const std::function<double(double, double, double)>& f) {
  Volume v = sample_unit_cube(n, f);
  v.name = "builtin:" + name;
  return v;
}

// Marschner & Lobb (1994), "An evaluation of reconstruction filters for volume rendering":
// rho(x,y,z) = (1 - sin(pi z / 2) + alpha (1 + rho_r(sqrt(x^2+y^2)))) / (2 (1 + alpha)),
// rho_r(r) = cos(2 pi f_M cos(pi r / 2)), with f_M = 6, alpha = 0.25 on [-1, 1]^3.
double marschner_lobb(double x, double y, double z) {
  constexpr double kFm = 6.0, kAlpha = 0.25, kPi = 3.14159265358979323846;
  double r = std::sqrt(x * x + y * y);
  double rho_r = std::cos(2 * kPi * kFm * std::cos(kPi * r / 2));
  return (1 - std::sin(kPi * z / 2) + kAlpha * (1 + rho_r)) / (2 * (1 + kAlpha));
}

// Three soft concentric shells around an off-centre core: every transfer function shows
// structure, and rotation is obvious.
double nested_spheres(double x, double y, double z) {
  double r = std::sqrt(x * x + y * y + z * z);
  double core = std::exp(-((x - 0.25) * (x - 0.25) + y * y + (z + 0.1) * (z + 0.1)) / 0.02);
  double shells = 0.0;
  for (double rs : {0.35, 0.6, 0.85}) shells += 0.55 * std::exp(-(r - rs) * (r - rs) / 0.0025) * (1.2 - rs);
  double lobes = 0.4 * std::exp(-((x + 0.45) * (x + 0.45) + (y - 0.35) * (y - 0.35) + z * z) / 0.01);
  return std::max({core, shells, lobes});
}

// A CT-like phantom worth rotating, the viewer's first volume: a (2,3) torus knot of "bone"
// (stored 220) inside a thin ellipsoidal "skin" (stored 100) with four round holes, in air (0).
// Both edges are smooth over about two voxels (tanh profiles), so the central-difference
// gradients give clean normals: flat under unshaded rendering, it needs lighting to read.
// The knot's distance field is splatted segment by segment (each voxel keeps its nearest
// segment), which is exact and deterministic (min does not depend on order).
Volume make_knot(int n) {
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kTube = 0.1, kSkin = 0.032;  // tube radius, skin half-thickness
  const double voxel = 2.0 / (n - 1), w = 1.2 * voxel;  // edge width of the tanh profiles
  auto knot_point = [&](double t) {
    const double r = 0.5 + 0.22 * std::cos(3 * t);
    return Vec3{r * std::cos(2 * t), r * std::sin(2 * t), -0.3 * std::sin(3 * t)};
  };
  std::vector<float> dist(size_t(n) * size_t(n) * size_t(n), 1e9f);
  auto index = [n](int x, int y, int z) { return (size_t(z) * size_t(n) + size_t(y)) * size_t(n) + size_t(x); };
  auto to_grid = [&](double c) { return (c + 1) / voxel; };
  constexpr int kSegments = 720;
  const double reach = kTube + 4 * w;
  Vec3 a = knot_point(0);
  for (int i = 1; i <= kSegments; ++i) {
    const Vec3 b = knot_point(2 * kPi * i / kSegments), ab = b - a;
    const double ab2 = dot(ab, ab);
    int lo[3], hi[3];
    const double pa[3] = {a.x, a.y, a.z}, pb[3] = {b.x, b.y, b.z};
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::max(0, int(std::floor(to_grid(std::min(pa[k], pb[k]) - reach))));
      hi[k] = std::min(n - 1, int(std::ceil(to_grid(std::max(pa[k], pb[k]) + reach))));
    }
    for (int z = lo[2]; z <= hi[2]; ++z)
      for (int y = lo[1]; y <= hi[1]; ++y)
        for (int x = lo[0]; x <= hi[0]; ++x) {
          const Vec3 p{x * voxel - 1, y * voxel - 1, z * voxel - 1}, ap = p - a;
          const double t = std::clamp(dot(ap, ab) / ab2, 0.0, 1.0);
          const Vec3 q = ap - ab * t;
          float& d = dist[index(x, y, z)];
          d = std::min(d, float(std::sqrt(dot(q, q))));
        }
    a = b;
  }
  // Round holes (unit axis, half-angle in degrees): a wide one on top, which the default
  // camera (from +z) looks through onto the knot, two "eye sockets" at the front (-y) and one
  // at the back-left.
  struct Hole {
    Vec3 axis;
    double cos_half;
  };
  auto hole = [&](Vec3 axis, double deg) { return Hole{normalize(axis), std::cos(deg * kPi / 180)}; };
  const Hole holes[] = {hole({0, 0, 1}, 40), hole({0.38, -1, 0.25}, 24), hole({-0.38, -1, 0.25}, 24),
                        hole({-0.8, 0.6, -0.2}, 30)};
  const double axes[3] = {0.92, 0.92, 0.66};
  Volume v;
  v.dims = {n, n, n};
  v.data8.resize(v.voxel_count());
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const Vec3 p{x * voxel - 1, y * voxel - 1, z * voxel - 1};
        // The tanh profiles are 0 (or the full value) to well below half a step of the uint8
        // beyond 7 edge widths: skipped there, which makes generation several times faster.
        const double db = (kTube - dist[index(x, y, z)]) / w;
        const double bone = db < -7 ? 0 : 220 * 0.5 * (1 + std::tanh(db));
        // Distance to the ellipsoid, to first order: (|p / axes| - 1) times the smallest axis.
        const Vec3 e{p.x / axes[0], p.y / axes[1], p.z / axes[2]};
        const double er = length(e), ds = (kSkin - std::abs(er - 1) * axes[2]) / w;
        double skin = ds < -7 ? 0 : 100 * 0.5 * (1 + std::tanh(ds));
        if (skin > bone) {
          const Vec3 dir = normalize(p);
          for (const Hole& h : holes) {
            // Smooth rim: the skin fades over a few degrees inside the hole's cone.
            const double dh = (dot(dir, h.axis) - h.cos_half) / 0.012;
            if (dh > -7) skin *= 0.5 * (1 - std::tanh(dh));
          }
        }
        v.data8[v.index(x, y, z)] = uint8_t(std::lround(std::clamp(std::max(bone, skin), 0.0, 255.0)));
      }
  v.name = "builtin:knot";
  return v;
}

}  // namespace

// knot last: the viewer's File > Built-in volumes menu keeps the older entries where they were
// (tests/e2e/viewer_e2e.sh clicks them by position).
std::vector<std::string> builtin_names() { return {"nested-spheres", "marschner-lobb", "ramp", "knot"}; }

Volume make_builtin(const std::string& name) {
  if (name == "marschner-lobb") return generate(name, 64, marschner_lobb);
  if (name == "nested-spheres") return generate(name, 96, nested_spheres);
  if (name == "knot") return make_knot(kKnotSize);
  if (name == "ramp") {
    Volume v = make_ramp_x({64, 64, 64}, 0, 255);
    v.name = "builtin:ramp";
    return v;
  }
  std::string known;
  for (auto& n : builtin_names()) known += (known.empty() ? "" : ", ") + n;
  throw Error("unknown built-in volume 'builtin:" + name + "' (known: " + known + ")");
}

}  // namespace tauview
