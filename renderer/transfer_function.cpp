#include "transfer_function.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "builtin_look.h"
#include "error.h"
#include "json.h"
#include "volume.h"

namespace tauview {

double tau_from_opacity(double a, double unit_distance) { return -std::log1p(-a) / unit_distance; }
double opacity_from_tau(double tau, double unit_distance) { return -std::expm1(-tau * unit_distance); }

namespace {

// Index of the segment [p[i], p[i+1]] holding s, with the weight of p[i+1]; constant beyond ends.
template <class P>
std::pair<size_t, double> locate(const std::vector<P>& p, double s) {
  if (p.size() == 1 || s <= p.front().s) return {0, 0.0};
  if (s >= p.back().s) return {p.size() - 1, 0.0};
  auto it = std::upper_bound(p.begin(), p.end(), s, [](double v, const P& q) { return v < q.s; });
  size_t i = size_t(it - p.begin()) - 1;
  double w = (s - p[i].s) / (p[i + 1].s - p[i].s);
  return {i, w};
}

}  // namespace

double TransferFunction::tau(double s) const {
  if (opacity.empty()) return 0.0;
  auto [i, w] = locate(opacity, s);
  double t0 = tau_from_opacity(opacity[i].a, unit_distance);
  if (w == 0.0) return t0;
  double t1 = tau_from_opacity(opacity[i + 1].a, unit_distance);
  return t0 + w * (t1 - t0);
}

std::array<double, 3> TransferFunction::rgb(double s) const {
  if (color.empty()) return {1, 1, 1};
  auto [i, w] = locate(color, s);
  const ColorPoint& a = color[i];
  if (w == 0.0) return {a.r, a.g, a.b};
  const ColorPoint& b = color[i + 1];
  return {a.r + w * (b.r - a.r), a.g + w * (b.g - a.g), a.b + w * (b.b - a.b)};
}

void TransferFunction::validate(const std::string& what) const {
  if (!(unit_distance > 0) || !std::isfinite(unit_distance))
    throw Error(what + ": unit_distance must be a positive number");
  if (opacity.empty()) throw Error(what + ": \"opacity\" has no points");
  if (color.empty()) throw Error(what + ": \"color\" has no points");
  for (size_t i = 0; i < opacity.size(); ++i) {
    const auto& p = opacity[i];
    std::string at = what + ": opacity point " + std::to_string(i);
    if (!std::isfinite(p.s) || !std::isfinite(p.a)) throw Error(at + " is not a finite number");
    if (p.a < 0 || p.a >= 1) throw Error(at + " has opacity " + std::to_string(p.a) + " (must be in [0, 1))");
    if (i > 0 && !(p.s > opacity[i - 1].s))
      throw Error(at + (p.s == opacity[i - 1].s ? " duplicates" : " is not after") +
                  " the previous point's value (points must be strictly increasing)");
  }
  for (size_t i = 0; i < color.size(); ++i) {
    const auto& p = color[i];
    std::string at = what + ": color point " + std::to_string(i);
    if (!std::isfinite(p.s) || !std::isfinite(p.r) || !std::isfinite(p.g) || !std::isfinite(p.b))
      throw Error(at + " is not a finite number");
    for (double c : {p.r, p.g, p.b})
      if (c < 0 || c > 1) throw Error(at + " has a channel outside [0, 1]");
    if (i > 0 && !(p.s > color[i - 1].s))
      throw Error(at + (p.s == color[i - 1].s ? " duplicates" : " is not after") +
                  " the previous point's value (points must be strictly increasing)");
  }
}

// [SECTION] JSON

TransferFunction tf_from_json(const Json& j, const std::string& what) {
  if (!j.is_object()) throw Error(what + ": a transfer function must be a JSON object");
  TransferFunction tf;
  if (const Json* u = j.find("unit_distance")) {
    if (!u->is_number()) throw Error(what + ": \"unit_distance\" must be a number");
    tf.unit_distance = u->as_number();
  }
  auto rows = [&](const char* key, size_t width) {
    const Json* a = j.find(key);
    if (!a) throw Error(what + ": missing \"" + key + "\"");
    if (!a->is_array()) throw Error(what + ": \"" + key + "\" must be an array of points");
    std::vector<std::vector<double>> out;
    for (size_t i = 0; i < a->items().size(); ++i) {
      const Json& row = a->items()[i];
      if (!row.is_array() || row.items().size() != width)
        throw Error(what + ": \"" + key + "\" point " + std::to_string(i) + " must be an array of " +
                    std::to_string(width) + " numbers");
      std::vector<double> r;
      for (const Json& v : row.items()) {
        if (!v.is_number())
          throw Error(what + ": \"" + key + "\" point " + std::to_string(i) + " holds a non-number");
        r.push_back(v.as_number());
      }
      out.push_back(std::move(r));
    }
    return out;
  };
  for (auto& r : rows("opacity", 2)) tf.opacity.push_back({r[0], r[1]});
  for (auto& r : rows("color", 4)) tf.color.push_back({r[0], r[1], r[2], r[3]});
  tf.validate(what);
  return tf;
}

TransferFunction parse_tf(const std::string& text, const std::string& what) {
  return tf_from_json(Json::parse(text, what), what);
}

std::string read_text_file(const std::string& path) {
  // A device or a FIFO named by mistake would make the read hang (or never end); a huge file
  // would exhaust memory. TF, session and descriptor files are small.
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec))
    throw Error(path + ": cannot open (not a regular file)");
  if (auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxTextFileBytes)
    throw Error(path + ": " + std::to_string(size) + " bytes is too large for a JSON or text file");
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open file");
  std::ostringstream ss;
  ss << f.rdbuf();
  if (f.bad()) throw Error(path + ": read error");
  return ss.str();
}

TransferFunction load_tf(const std::string& path) { return parse_tf(read_text_file(path), path); }

Json tf_to_json(const TransferFunction& tf) {
  Json j = Json::object();
  j.set("unit_distance", Json::number(tf.unit_distance));
  Json op = Json::array();
  for (auto& p : tf.opacity) {
    Json row = Json::array();
    row.push(Json::number(p.s));
    row.push(Json::number(p.a));
    op.push(std::move(row));
  }
  j.set("opacity", std::move(op));
  Json col = Json::array();
  for (auto& p : tf.color) {
    Json row = Json::array();
    for (double v : {p.s, p.r, p.g, p.b}) row.push(Json::number(v));
    col.push(std::move(row));
  }
  j.set("color", std::move(col));
  return j;
}

void save_tf(const TransferFunction& tf, const std::string& path) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot write file");
  f << tf_to_json(tf).dump() << "\n";
  if (!f) throw Error(path + ": write error");
}

// [SECTION] Default transfer function

int otsu_split(const std::vector<uint64_t>& h) {
  const int n = int(h.size());
  double total = 0, sum = 0;
  for (int i = 0; i < n; ++i) total += double(h[size_t(i)]), sum += double(i) * double(h[size_t(i)]);
  int best = n > 1 ? 1 : 0;
  double best_var = -1, w0 = 0, s0 = 0;
  for (int t = 1; t < n; ++t) {
    w0 += double(h[size_t(t - 1)]), s0 += double(t - 1) * double(h[size_t(t - 1)]);
    double w1 = total - w0;
    if (w0 <= 0 || w1 <= 0) continue;
    double m0 = s0 / w0, m1 = (sum - s0) / w1;
    double var = w0 * w1 * (m0 - m1) * (m0 - m1);  // between-class variance (times total^2)
    if (var > best_var) best_var = var, best = t;
  }
  return best;
}

DefaultTfSplit default_tf_split(const Volume& v) {
  DefaultTfSplit d;
  ValueRange r = value_range(v);
  if (!(r.max > r.min)) r.max = r.min + 1;
  d.lo = r.min, d.hi = r.max;
  auto h = histogram(v, r, kDefaultTfBins);
  const double w = (r.max - r.min) / kDefaultTfBins;
  const int t = otsu_split(h);
  d.threshold = r.min + t * w;
  uint64_t below = 0, total = 0;
  for (int i = 0; i < kDefaultTfBins; ++i) (i < t ? below : total) += h[size_t(i)];
  total += below;
  // The background is the larger class: usually the dark one (air, vacuum, padding), which
  // wins ties.
  d.bright_background = below * 5 < total * 2;  // (below 40%: a uniform histogram stays dark)
  // The far end of the structure's ramp: the 99.9th percentile of the structure's voxels, so
  // that a few outliers (metal in CT) do not stretch the ramp over empty values.
  uint64_t structure = d.bright_background ? below : total - below, acc = 0;
  d.far = d.bright_background ? r.min : r.max;
  if (!d.bright_background) {
    for (int i = kDefaultTfBins - 1; i >= t; --i)
      if ((acc += h[size_t(i)]) * 1000 > structure) {
        d.far = r.min + (i + 1) * w;
        break;
      }
  } else {
    for (int i = 0; i < t; ++i)
      if ((acc += h[size_t(i)]) * 1000 > structure) {
        d.far = r.min + i * w;
        break;
      }
  }
  return d;
}

TransferFunction default_tf(const Volume& v) {
  // A built-in designed with its own look (builtin:knot) is shown with its TF.
  if (auto look = builtin_look(v)) return look->tf;
  // Transparent on the background class of Otsu's split (its noise included, so that empty-
  // space skipping removes it from the first view), an opacity ramp over the structure's values:
  // faint at the class boundary (skin, soft tissue, thin branches), opaque at its far end (bone).
  const DefaultTfSplit d = default_tf_split(v);
  const ValueRange r{d.lo, d.hi};
  double s0 = d.threshold, s1 = d.far;
  if (!(std::abs(s1 - s0) > 0)) s1 = d.bright_background ? r.min : r.max;
  if (!(std::abs(s1 - s0) > 0)) s0 = r.min, s1 = r.max;
  const double span = s1 - s0;  // negative for a bright background: the ramp runs downwards
  auto at = [&](double f) { return s0 + f * span; };
  TransferFunction tf;
  tf.opacity = {{s0, 0.0}, {at(0.15), 0.04}, {at(0.5), 0.15}, {s1, 0.5}};
  tf.color = {{s0, 0.23, 0.30, 0.75}, {at(0.25), 0.55, 0.75, 0.95}, {at(0.55), 0.96, 0.80, 0.45}, {s1, 0.95, 0.93, 0.88}};
  if (span < 0) {
    std::reverse(tf.opacity.begin(), tf.opacity.end());
    std::reverse(tf.color.begin(), tf.color.end());
  }
  // Exactly zero over the background class.
  if (span > 0 && s0 > r.min) tf.opacity.insert(tf.opacity.begin(), {r.min, 0.0});
  if (span < 0 && s0 < r.max) tf.opacity.push_back({r.max, 0.0});
  return tf;
}

}  // namespace tauview
