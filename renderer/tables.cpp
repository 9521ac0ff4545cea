#include "tables.h"

#include <algorithm>
#include <cmath>
#include <mutex>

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
  if (name == "paper") return Method::preint;  // Knittel's method, by the name the docs give it
  throw Error("unknown method '" + name +
              "' (expected standard, preint or paper, preint-simple, preint-exact, preint-full or reference)");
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

int BakedTables::cell_at(float u) const { return std::clamp(int(std::floor(u)), 0, size - 2); }

bool BakedTables::range_is_empty(float u_lo, float u_hi) const {
  return cell_prefix[size_t(cell_at(u_hi)) + 1] == cell_prefix[size_t(cell_at(u_lo))];
}

namespace {

// [SECTION] Reused storage of the 2D tables
//
// A TF edit bakes new tables while the last ones are still drawn, then drops those. Shaded
// preint-full's three 2D tables are 4 MiB at 256 entries; freed, glibc returns such blocks to
// the system, so the next bake wrote into fresh pages: 1024 page faults, 2-4 ms on this VM,
// more than building the tables. ~BakedTables keeps their vectors here (up to kKeptBytes), and
// bake() takes one of the same size back. Every entry of a reused table is overwritten.
class TableStore {
 public:
  // A vector of n entries: the last kept one of that size (contents unspecified; the last, as
  // its pages are the likeliest to be in cache), else a new one.
  std::vector<Rgba> take(size_t n) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (size_t i = kept_.size(); i-- > 0;)
        if (kept_[i].size() == n) {
          std::vector<Rgba> v = std::move(kept_[i]);
          kept_.erase(kept_.begin() + std::ptrdiff_t(i));
          return v;
        }
    }
    return std::vector<Rgba>(n);
  }
  void give(std::vector<Rgba>& v) {
    const size_t bytes = v.size() * sizeof(Rgba);
    if (bytes < kMinBytes || bytes > kKeptBytes) return;  // small ones: malloc keeps those itself
    std::lock_guard<std::mutex> lock(mutex_);
    kept_.push_back(std::move(v));
    size_t total = 0;
    for (const auto& k : kept_) total += k.size() * sizeof(Rgba);
    while (total > kKeptBytes) {  // the oldest go first
      total -= kept_.front().size() * sizeof(Rgba);
      kept_.erase(kept_.begin());
    }
  }

 private:
  static constexpr size_t kMinBytes = size_t(256) << 10;
  // Two shaded preint-full sets at 256 entries (one being drawn while the next is baked), or
  // one 1024-entry `full`.
  static constexpr size_t kKeptBytes = size_t(16) << 20;
  std::mutex mutex_;
  std::vector<std::vector<Rgba>> kept_;
};

// Never destroyed: tables held by other statics may die after it would.
TableStore& table_store() {
  static TableStore* store = new TableStore;
  return *store;
}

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

void check(const BakeParams& p) {
  if (p.size != 256 && p.size != 1024 && p.size != 4096)
    throw Error("table size must be 256, 1024 or 4096 (got " + std::to_string(p.size) + ")");
  if (!(p.step > 0) || !std::isfinite(p.step)) throw Error("sample distance must be positive");
  if (!(p.window.hi > p.window.lo) || !std::isfinite(p.window.lo) || !std::isfinite(p.window.hi))
    throw Error("data window must have lo < hi");
}

int zero_below_of(const BakeParams& p, double uc) { return p.threshold ? std::clamp(int(std::ceil(uc)), 0, p.size) : 0; }

// The double-precision running integrals d * integral_0^u {c tau, tau} at each entry (4 per
// entry), and which cells [i, i+1] have tau > 0.
std::vector<double> integrate(const TransferFunction& tf, const BakeParams& p, int zero_below,
                              std::vector<bool>* cell_nonzero) {
  const int n = p.size;
  const double w = (p.window.hi - p.window.lo) / (n - 1);
  auto value_at = [&](double u) { return p.window.lo + u * w; };
  const double zb = zero_below;
  auto tau_at = [&](double u) { return u < zb ? 0.0 : tf.tau(value_at(u)); };
  std::vector<double> T(size_t(n) * 4, 0.0);
  if (cell_nonzero) cell_nonzero->assign(size_t(n), false);
  double acc[4] = {0, 0, 0, 0};
  for (int i = 1; i < n; ++i) {
    // Integrate c tau and tau over the cell [i-1, i]; split at the threshold's zero edge.
    double part[4];
    simpson(i - 1, i, 8, [&](double u, double out[4]) {
      double ta = tau_at(u);
      auto c = tf.rgb(value_at(u));
      out[0] = c[0] * ta, out[1] = c[1] * ta, out[2] = c[2] * ta, out[3] = ta;
    }, part);
    // Cells below the threshold's entry are zero as a whole, so T is constant on [0, zb].
    if (i <= zero_below) part[0] = part[1] = part[2] = part[3] = 0;
    for (int k = 0; k < 4; ++k) acc[k] += part[k] * p.step;
    if (cell_nonzero) (*cell_nonzero)[size_t(i - 1)] = part[3] > 0;
    for (int k = 0; k < 4; ++k) T[size_t(i) * 4 + k] = acc[k];
  }
  return T;
}

}  // namespace

std::vector<double> summed_integrals(const TransferFunction& tf, const BakeParams& p) {
  check(p);
  BakedTables t;
  t.size = p.size, t.window = p.window;
  return integrate(tf, p, p.threshold ? zero_below_of(p, t.coord_of(*p.threshold)) : 0, nullptr);
}

BakedTables bake(const TransferFunction& tf, const BakeParams& p) {
  check(p);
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
    t.zero_below = zero_below_of(p, uc);
  }
  // Point tables: entry zero_below itself is zero too, so that standard's lerp below the
  // threshold reads only zeros.
  auto point_tau = [&](int i) { return (p.threshold && i <= t.zero_below) ? 0.0 : tf.tau(value_at(i)); };

  std::vector<bool> cell_nonzero;
  const std::vector<double> T = integrate(tf, p, t.zero_below, &cell_nonzero);
  t.summed.resize(size_t(n));
  t.point.resize(size_t(n));
  t.color_tau.resize(size_t(n));
  for (int i = 0; i < n; ++i) {
    const double* acc = &T[size_t(i) * 4];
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

  // 4096 entries would take 256 MiB and about a second per TF edit (docs/bench.md): not offered.
  if ((p.full_table || p.full_back_table) && n > 1024)
    throw Error("preint-full needs a table size of 256 or 1024 (its 2D table at " + std::to_string(n) +
                " entries takes " + std::to_string(size_t(n) * n * 16 >> 20) + " MiB)");
  const size_t n2 = size_t(n) * size_t(n);
  if (p.full_table) {
    t.full = table_store().take(n2);
    full_table_into(T.data(), n, t.full);
    set_point_diagonal(t.full, t.color_tau, false);
  }
  if (p.full_back_table) {
    t.full_back = table_store().take(n2);
    full_back_table_into(T.data(), n, t.full_back);
    set_point_diagonal(t.full_back, t.color_tau, true);
  }
  if (p.full_table && p.full_back_table) {
    t.full_lit = table_store().take(2 * n2);
    Rgba* dst = t.full_lit.data();
    for (size_t e = 0; e < n2; ++e) dst[2 * e] = t.full[e], dst[2 * e + 1] = t.full_back[e];
  }
  return t;
}

BakedTables::~BakedTables() {
  TableStore& store = table_store();
  store.give(full_lit), store.give(full_back), store.give(full);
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
