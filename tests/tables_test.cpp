// The baked tables: summed table (eq. 3), point table, threshold folding, ESS ranges, and the
// segment classification's limits.
#include "tables.h"

#include <gtest/gtest.h>

#include <cmath>

#include "error.h"
#include "kernel.h"
#include "test_util.h"

namespace tauview {
namespace {

TransferFunction spike_tf() {
  TransferFunction tf;
  tf.opacity = {{0, 0}, {52, 0}, {60, 0.35}, {68, 0}, {110, 0.05}, {180, 0.3}, {255, 0.6}};
  tf.color = {{0, 0, 0, 1}, {60, 0.1, 0.4, 1}, {255, 1, 0.2, 0.1}};
  return tf;
}

// d * integral_0^u f over the continuous TF, by a fine midpoint rule in double.
double integral(const TransferFunction& tf, double u, double d, int channel) {
  const int n = 20000;
  double h = u / n, acc = 0;
  for (int i = 0; i < n; ++i) {
    double s = (i + 0.5) * h;
    double t = tf.tau(s);
    acc += (channel == 3 ? t : tf.rgb(s)[size_t(channel)] * t) * h;
  }
  return acc * d;
}

TEST(SummedTable, EndpointsMatchTheIntegralOfTheContinuousTf) {
  TransferFunction tf = spike_tf();
  BakeParams p;
  p.step = 0.9;
  BakedTables t = bake(tf, p);
  ASSERT_EQ(t.summed.size(), 256u);
  EXPECT_EQ(t.summed[0].a, 0.0f);
  EXPECT_EQ(t.summed[0].r, 0.0f);
  for (int ch = 0; ch < 4; ++ch) {
    float got = ch == 0 ? t.summed[255].r : ch == 1 ? t.summed[255].g : ch == 2 ? t.summed[255].b : t.summed[255].a;
    double want = integral(tf, 255, 0.9, ch);
    EXPECT_NEAR(got, want, 1e-4 * want) << "channel " << ch;
  }
  // An interior entry too (the thin shell at 60).
  EXPECT_NEAR(t.summed[64].a, integral(tf, 64, 0.9, 3), 1e-5);
}

TEST(SummedTable, IsMonotoneAndScalesWithD) {
  TransferFunction tf = spike_tf();
  BakeParams p;
  p.step = 0.45;
  BakedTables a = bake(tf, p);
  p.step = 0.9;
  BakedTables b = bake(tf, p);
  for (int i = 1; i < 256; ++i) {
    EXPECT_GE(a.summed[size_t(i)].a, a.summed[size_t(i) - 1].a);
    EXPECT_GE(a.summed[size_t(i)].r, a.summed[size_t(i) - 1].r);
    EXPECT_NEAR(b.summed[size_t(i)].a, 2 * a.summed[size_t(i)].a, 1e-5 * b.summed[size_t(i)].a + 1e-12);
  }
}

// Every entry, every channel (a mutation check found a single wrong entry passing when only
// every 17th was checked: docs/testing.md).
TEST(SummedTable, ConstantTauIsALinearRamp) {
  BakeParams p;
  p.step = 0.5;
  BakedTables t = bake(test::constant_tf(0.5), p);
  double tau = std::log(2.0);
  for (int i = 0; i < 256; ++i) {
    const Rgba& e = t.summed[size_t(i)];
    const double T = i * tau * 0.5;
    EXPECT_NEAR(e.a, T, 1e-5 * T + 1e-7) << i;
    EXPECT_NEAR(e.r, 1.0 * T, 1e-5 * T + 1e-7) << i;
    EXPECT_NEAR(e.g, 0.5 * T, 1e-5 * T + 1e-7) << i;
    EXPECT_NEAR(e.b, 0.25 * T, 1e-5 * T + 1e-7) << i;
  }
}

TEST(PointTable, HoldsAlphaForTheStep) {
  BakeParams p;
  p.step = 0.9;
  BakedTables t = bake(test::constant_tf(0.5, 1, 0.5, 0.25), p);
  double alpha = 1 - std::exp(-std::log(2.0) * 0.9);
  for (int i = 0; i < 256; ++i) {  // every entry (docs/testing.md)
    EXPECT_NEAR(t.point[size_t(i)].a, alpha, 1e-6) << i;
    EXPECT_NEAR(t.point[size_t(i)].r, alpha, 1e-6) << i;
    EXPECT_NEAR(t.point[size_t(i)].g, 0.5 * alpha, 1e-6) << i;
    EXPECT_NEAR(t.point[size_t(i)].b, 0.25 * alpha, 1e-6) << i;
  }
}

TEST(Threshold, FoldsZeroIntoTheTablesBelowIt) {
  BakeParams p;
  p.step = 1;
  p.threshold = 40.5;
  BakedTables t = bake(test::constant_tf(0.5), p);
  EXPECT_EQ(t.zero_below, 41);
  EXPECT_FLOAT_EQ(t.threshold_coord, 40.5f);
  for (int i = 0; i <= 41; ++i) {
    EXPECT_EQ(t.summed[size_t(i)].a, 0.0f) << i;
    EXPECT_EQ(t.point[size_t(i)].a, 0.0f) << i;
  }
  EXPECT_GT(t.summed[42].a, 0.0f);
  EXPECT_TRUE(t.range_is_empty(0, 40.9f));
  EXPECT_FALSE(t.range_is_empty(0, 41.5f));
}

TEST(Tables, RejectBadParameters) {
  BakeParams p;
  p.size = 300;
  EXPECT_THROW(bake(spike_tf(), p), Error);
  p.size = 256;
  p.step = 0;
  EXPECT_THROW(bake(spike_tf(), p), Error);
  p.step = 1;
  p.window = {10, 10};
  EXPECT_THROW(bake(spike_tf(), p), Error);
}

TEST(Tables, MethodNamesParseAndPaperIsPreint) {
  for (Method m : kAllMethods) EXPECT_EQ(parse_method(method_name(m)), m);
  EXPECT_EQ(parse_method("paper"), Method::preint);
  EXPECT_THROW(parse_method("best"), Error);
}

TEST(Tables, LargerTablesCoverTheSameWindow) {
  BakeParams p;
  p.step = 1;
  p.size = 4096;
  BakedTables big = bake(spike_tf(), p);
  p.size = 256;
  BakedTables small = bake(spike_tf(), p);
  // Both hold d * integral of tau over the whole window in table units: in data units the
  // larger table's entries are 255/4095 wide, so its integral is scaled by 4095/255.
  EXPECT_NEAR(big.summed[4095].a * 255.0 / 4095.0, small.summed[255].a, 1e-3 * small.summed[255].a);
}

// [SECTION] preint-full's 2D tables

// The construction the fast one replaced (until 2026-12-18, 103 ms for 256 entries), kept as
// the slow reference: each segment cut into m sub-segments, each integrated without
// self-attenuation from the summed table and composited as a homogeneous piece.
std::vector<Rgba> old_full_table(const std::vector<double>& T, int n) {
  auto lookup = [&](double u, double out[4]) {
    int i = std::clamp(int(u), 0, n - 2);
    double f = u - i;
    for (int k = 0; k < 4; ++k) out[k] = T[size_t(i) * 4 + k] + f * (T[size_t(i + 1) * 4 + k] - T[size_t(i) * 4 + k]);
  };
  std::vector<Rgba> full(size_t(n) * size_t(n));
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
        double scale = e[3] > 1e-12 ? alpha / e[3] : 1.0;
        for (int q = 0; q < 3; ++q) C[q] += trans * e[q] * scale;
        trans *= 1 - alpha;
      }
      full[size_t(f) * size_t(n) + size_t(b)] = {float(C[0]), float(C[1]), float(C[2]), float(1 - trans)};
    }
  return full;
}

// The model's answer written out (O(n^3)): the |b - f| cells from f towards b, each a
// homogeneous piece of d / |b - f| with the cell's average optical depth and colour,
// composited front to back in double; `back` weights each piece's emission by x / d.
Rgba composite_cells(const std::vector<double>& T, int n, int f, int b, bool back) {
  int cells = std::abs(b - f), dir = b > f ? 1 : -1;
  if (cells == 0) cells = 1;
  double C[4] = {0, 0, 0, 0}, trans = 1;
  for (int j = 0; j < cells; ++j) {
    int cell = f == b ? std::min(f, n - 2) : dir > 0 ? f + j : f - 1 - j;
    const double* lo = &T[size_t(cell) * 4];
    const double* hi = lo + 4;
    double t = (hi[3] - lo[3]) / cells;
    // Sub-steps inside the piece, so that the x / d weight is integrated too.
    const int sub = 64;
    for (int k = 0; k < sub; ++k) {
      double x = (j + (k + 0.5) / sub) / cells;  // x / d at the sub-step's midpoint
      double a = -std::expm1(-t / sub);
      double w = back ? x : 1.0;
      for (int q = 0; q < 3; ++q) C[q] += trans * w * (hi[3] > lo[3] ? (hi[q] - lo[q]) / (hi[3] - lo[3]) : 0.0) * a;
      C[3] += trans * w * a;
      trans *= 1 - a;
    }
  }
  return {float(C[0]), float(C[1]), float(C[2]), float(C[3])};
}

Rgba at(const std::vector<Rgba>& t, int n, int f, int b) { return t[size_t(f) * size_t(n) + size_t(b)]; }

float channel(const Rgba& v, int ch) { return ch == 0 ? v.r : ch == 1 ? v.g : ch == 2 ? v.b : v.a; }

double max_diff(const std::vector<Rgba>& a, const std::vector<Rgba>& b) {
  double m = 0;
  for (size_t i = 0; i < a.size(); ++i)
    for (int ch = 0; ch < 4; ++ch) m = std::max(m, double(std::abs(channel(a[i], ch) - channel(b[i], ch))));
  return m;
}

TEST(FullTable, MatchesTheOldConstruction) {
  // The construction it replaced approximated the same model (sub-segments that straddle a
  // cell taken as homogeneous). At the bench's d (0.45, 0.9) the two agree within 1e-5
  // (measured 2.7e-6 and 3.4e-6); at d = 2 by 1.1e-5, where the old one's sub-segments grow
  // optically thick: there, the entries that differ by more are the fast table's exact
  // composite of the cells (the old one's error).
  for (double d : {0.45, 0.9, 2.0}) {
    BakeParams p;
    p.step = d;
    p.threshold = 32;
    std::vector<double> T = summed_integrals(spike_tf(), p);
    std::vector<Rgba> fast = full_table(T.data(), 256), old = old_full_table(T, 256);
    if (d < 1) {
      EXPECT_LT(max_diff(fast, old), 1e-5) << "d " << d;
    }
    int checked = 0;
    for (int f = 0; f < 256; ++f)
      for (int b = 0; b < 256; ++b) {
        Rgba v = at(fast, 256, f, b), o = at(old, 256, f, b);
        for (int ch = 0; ch < 4; ++ch)
          if (std::abs(channel(v, ch) - channel(o, ch)) > 1e-5 && checked < 50) {
            ++checked;
            EXPECT_NEAR(channel(v, ch), channel(composite_cells(T, 256, f, b, false), ch), 1e-6) << f << " " << b;
          }
      }
  }
}

TEST(FullTable, IsTheExactCompositeOfTheCells) {
  BakeParams p;
  p.step = 0.9;
  std::vector<double> T = summed_integrals(spike_tf(), p);
  std::vector<Rgba> full = full_table(T.data(), 256), back = full_back_table(T.data(), 256);
  for (int f = 0; f < 256; f += 13)
    for (int b = 0; b < 256; b += 11) {
      Rgba want = composite_cells(T, 256, f, b, false), wb = composite_cells(T, 256, f, b, true);
      for (int ch = 0; ch < 4; ++ch) {
        // Float rounding; the reference's 64 midpoint sub-steps per piece err by ~1e-5 in the
        // back weight's product with the attenuation.
        EXPECT_NEAR(channel(at(full, 256, f, b), ch), channel(want, ch), 1e-6) << f << " " << b << " " << ch;
        EXPECT_NEAR(channel(at(back, 256, f, b), ch), channel(wb, ch), 3e-5) << f << " " << b << " " << ch;
      }
    }
}

TEST(FullTable, BakeBuildsItForEverySizeUpTo1024) {
  BakeParams p;
  p.step = 0.9;
  p.full_table = true;
  for (int n : {256, 1024}) {
    p.size = n;
    BakedTables t = bake(spike_tf(), p);
    ASSERT_EQ(t.full.size(), size_t(n) * size_t(n));
    std::vector<double> T = summed_integrals(spike_tf(), p);
    std::vector<Rgba> want = full_table(T.data(), n);
    set_point_diagonal(want, t.color_tau, false);
    EXPECT_EQ(max_diff(t.full, want), 0.0);
    // Entries 341 and 682 of 1024 hold the data values 85 and 170, entries 85 and 170 of 256:
    // the same segment, resolved 4x finer.
    if (n == 1024) {
      BakeParams q = p;
      q.size = 256;
      BakedTables s = bake(spike_tf(), q);
      for (auto [f, b] : {std::pair{85, 170}, {170, 85}, {60, 255}}) {
        Rgba big = at(t.full, 1024, f * 1023 / 255, b * 1023 / 255), small = at(s.full, 256, f, b);
        EXPECT_NEAR(big.a, small.a, 1e-3) << f << " " << b;
        EXPECT_NEAR(big.r, small.r, 1e-3) << f << " " << b;
      }
    }
  }
  p.size = 4096;
  EXPECT_THROW(bake(spike_tf(), p), Error);
}

TEST(FullTable, ConstantTfIsTheClosedForm) {
  // c (1 - e^{-tau d}) everywhere; back-weighted c (1 - e^{-x} (1 + x)) / x with x = tau d.
  for (double d : {0.3, 0.9, 4.0}) {
    BakeParams p;
    p.step = d;
    std::vector<double> T = summed_integrals(test::constant_tf(0.4, 1, 0.5, 0.25), p);
    std::vector<Rgba> full = full_table(T.data(), 256), back = full_back_table(T.data(), 256);
    double x = -std::log(0.6) * d, alpha = 1 - std::exp(-x), q = (1 - std::exp(-x) * (1 + x)) / x;
    for (int f = 0; f < 256; f += 3)
      for (int b = 0; b < 256; b += 7) {
        Rgba v = at(full, 256, f, b), w = at(back, 256, f, b);
        ASSERT_NEAR(v.a, alpha, 1e-6) << f << " " << b;
        ASSERT_NEAR(v.r, alpha, 1e-6) << f << " " << b;
        ASSERT_NEAR(v.b, 0.25 * alpha, 1e-6) << f << " " << b;
        ASSERT_NEAR(w.a, q, 1e-6) << f << " " << b;
        ASSERT_NEAR(w.g, 0.5 * q, 1e-6) << f << " " << b;
      }
  }
}

TEST(FullTable, LinearTauSegmentIsTheClosedForm) {
  // tau(s) = slope s and a constant colour: alpha = 1 - exp(-d slope (s_f + s_b) / 2) exactly
  // (the summed table integrates a linear tau exactly), colour = c alpha.
  TransferFunction tf;
  tf.opacity = {{0, 0}, {255, 0.9}};
  tf.color = {{0, 0.2, 0.6, 1}, {255, 0.2, 0.6, 1}};
  BakeParams p;
  p.step = 2.0;
  std::vector<double> T = summed_integrals(tf, p);
  std::vector<Rgba> full = full_table(T.data(), 256);
  double slope = -std::log(0.1) / 255;
  for (int f = 0; f < 256; f += 5)
    for (int b = 0; b < 256; b += 3) {
      if (f == b) continue;  // full_table()'s diagonal is the cell to its right (bake() replaces it)
      double alpha = 1 - std::exp(-p.step * slope * (f + b) / 2.0);
      Rgba v = at(full, 256, f, b);
      ASSERT_NEAR(v.a, alpha, 1e-6) << f << " " << b;
      ASSERT_NEAR(v.g, 0.6 * alpha, 1e-6) << f << " " << b;
    }
}

TEST(FullTable, BakedDiagonalIsTheTfAtTheEntry) {
  // bake()'s diagonal (a segment of one value s = f) is the closed form of a homogeneous
  // segment at the TF's own value: alpha = 1 - exp(-d tau(f)), back-weighted q(d tau(f)). The
  // cell to the right (full_table()'s diagonal) is tau(f + 1/2): up to 0.0049 off here.
  // A bilinear read of a segment shorter than an entry, (s, s) between entries, then follows
  // the TF too (exact for a linear tau, up to the curvature of 1 - e^-x: 1e-5 here), where the
  // cell diagonal read (1 - u^2) tau(f + 1/2) + u^2 tau(f + 3/2), a third of an entry high on
  // average. Below the threshold's entry the diagonal stays 0, as the point table (skipping exact).
  TransferFunction tf;
  tf.opacity = {{0, 0}, {255, 0.9}};
  tf.color = {{0, 0.2, 0.6, 1}, {255, 0.2, 0.6, 1}};
  const double slope = -std::log(0.1) / 255;
  BakeParams p;
  p.step = 2.0;
  p.full_table = p.full_back_table = true;
  p.threshold = 32.5;
  BakedTables t = bake(tf, p);
  auto q = [](double x) { return (1 - std::exp(-x) * (1 + x)) / x; };
  for (int f = 0; f < 256; ++f) {
    Rgba v = at(t.full, 256, f, f), w = at(t.full_back, 256, f, f);
    if (f <= 33) {
      ASSERT_EQ(v.a, 0.0f) << f;
      ASSERT_EQ(w.a, 0.0f) << f;
      continue;
    }
    double x = p.step * slope * f;
    ASSERT_NEAR(v.a, 1 - std::exp(-x), 1e-6) << f;
    ASSERT_NEAR(v.g, 0.6 * (1 - std::exp(-x)), 1e-6) << f;
    ASSERT_NEAR(w.a, q(x), 1e-6) << f;
    ASSERT_NEAR(w.r, 0.2 * q(x), 1e-6) << f;
  }
  for (float s : {40.25f, 100.5f, 180.75f, 254.5f}) {
    Rgba v = full_lookup(t.full.data(), 256, s, s);
    EXPECT_NEAR(v.a, 1 - std::exp(-p.step * slope * s), 1e-5) << s;
  }
}

TEST(FullTable, LitCopyInterleavesBothTablesEntryForEntry) {
  // The SIMD kernels read shaded preint-full's two tables from full_lit: entry 2 e is full[e],
  // 2 e + 1 is full_back[e], bit for bit (a swapped pair or an off-by-one row would light
  // every segment wrongly). Only with both tables; neither alone builds it.
  TransferFunction tf;
  tf.opacity = {{0, 0}, {90, 0.2}, {160, 0.9}, {255, 0.4}};
  tf.color = {{0, 1, 0, 0}, {128, 0.1, 0.9, 0.3}, {255, 0.2, 0.3, 1}};
  BakeParams p;
  p.full_table = p.full_back_table = true;
  p.threshold = 20.0;
  const BakedTables t = bake(tf, p);
  ASSERT_EQ(t.full_lit.size(), 2 * t.full.size());
  for (size_t e = 0; e < t.full.size(); ++e) {
    const Rgba &a = t.full_lit[2 * e], &b = t.full_lit[2 * e + 1];
    ASSERT_TRUE(a.r == t.full[e].r && a.g == t.full[e].g && a.b == t.full[e].b && a.a == t.full[e].a) << e;
    ASSERT_TRUE(b.r == t.full_back[e].r && b.g == t.full_back[e].g && b.b == t.full_back[e].b &&
                b.a == t.full_back[e].a) << e;
  }
  p.full_back_table = false;
  EXPECT_TRUE(bake(tf, p).full_lit.empty());
  p.full_table = false, p.full_back_table = true;
  EXPECT_TRUE(bake(tf, p).full_lit.empty());
}

TEST(FullTable, ReusedStorageGivesTheTablesOfAFreshConstruction) {
  // bake() takes the 2D tables' storage of dropped tables back (tables.cpp: their pages are
  // already mapped). Whatever the storage held, the tables are those of a fresh construction,
  // bit for bit.
  TransferFunction a, b;
  a.opacity = {{0, 0.9}, {255, 0.9}};
  a.color = {{0, 1, 1, 1}, {255, 1, 1, 1}};
  b.opacity = {{0, 0}, {90, 0.2}, {160, 0.9}, {255, 0.4}};
  b.color = {{0, 1, 0, 0}, {128, 0.1, 0.9, 0.3}, {255, 0.2, 0.3, 1}};
  BakeParams p;
  p.full_table = p.full_back_table = true;
  p.step = 0.9;
  const Rgba* old_lit = nullptr;
  {
    const BakedTables first = bake(a, p);
    old_lit = first.full_lit.data();
  }
  const BakedTables t = bake(b, p);
  EXPECT_EQ(t.full_lit.data(), old_lit);  // the last dropped storage of that size comes back
  const BakedTables u = bake(b, p);       // and a table baked while the others live is new
  const std::vector<double> T = summed_integrals(b, p);
  std::vector<Rgba> full = full_table(T.data(), 256), back = full_back_table(T.data(), 256);
  set_point_diagonal(full, t.color_tau, false), set_point_diagonal(back, t.color_tau, true);
  for (const BakedTables* x : {&t, &u}) {
    ASSERT_EQ(x->full.size(), full.size());
    ASSERT_EQ(x->full_back.size(), back.size());
    EXPECT_EQ(max_diff(x->full, full), 0.0);
    EXPECT_EQ(max_diff(x->full_back, back), 0.0);
    ASSERT_EQ(x->full_lit.size(), 2 * full.size());
    std::vector<Rgba> even(full.size()), odd(full.size());
    for (size_t e = 0; e < full.size(); ++e) even[e] = x->full_lit[2 * e], odd[e] = x->full_lit[2 * e + 1];
    EXPECT_EQ(max_diff(even, full), 0.0);
    EXPECT_EQ(max_diff(odd, back), 0.0);
  }
}

TEST(FullTable, LinearColourSegmentIsTheClosedFormWithinTheCellAverage) {
  // Constant tau, colour c(s) = g s: along the segment s = s_f + (s_b - s_f) x / d, so
  //   C = c(s_f) (1 - e^{-tau d}) + g (s_b - s_f) (1 - e^{-tau d} (1 + tau d)) / (tau d).
  // The table takes each cell's mean colour over the piece of d / n it covers, which weights
  // the front of the piece too little: at most g tau d / (12 n) per unit of alpha.
  TransferFunction tf;
  tf.opacity = {{0, 0.3}, {255, 0.3}};
  tf.color = {{0, 0, 0, 0}, {255, 1, 0.5, 0}};
  const double g = 1.0 / 255;
  for (double d : {0.9, 3.0}) {
    BakeParams p;
    p.step = d;
    std::vector<double> T = summed_integrals(tf, p);
    std::vector<Rgba> full = full_table(T.data(), 256);
    double x = -std::log(0.7) * d, alpha = 1 - std::exp(-x), q = (1 - std::exp(-x) * (1 + x)) / x;
    for (int f = 0; f < 256; f += 7)
      for (int b = 0; b < 256; b += 5) {
        if (f == b) continue;
        int n = std::abs(b - f);
        double want = g * f * alpha + g * (b - f) * q;
        double tol = g * x / (12.0 * n) + 1e-6;
        Rgba v = at(full, 256, f, b);
        ASSERT_NEAR(v.r, want, tol) << f << " " << b;
        ASSERT_NEAR(v.g, 0.5 * want, tol) << f << " " << b;
      }
  }
}

// The continuous TF integrated along the segment from s_f to s_b (length d) with fine steps:
// {C, alpha} with self-attenuation, independent of any table.
Rgba direct_integral(const TransferFunction& tf, double sf, double sb, double d) {
  const int steps = 4000;
  double C[3] = {0, 0, 0}, trans = 1, h = d / steps;
  for (int k = 0; k < steps; ++k) {
    double s = sf + (sb - sf) * (k + 0.5) / steps;
    double a = -std::expm1(-tf.tau(s) * h);
    auto c = tf.rgb(s);
    for (int q = 0; q < 3; ++q) C[q] += trans * c[size_t(q)] * a;
    trans *= 1 - a;
  }
  return {float(C[0]), float(C[1]), float(C[2]), float(1 - trans)};
}

TEST(FullTable, OffTheDiagonalMatchesADirectIntegral) {
  // The spike TF (a tent 16 wide at 60 beside ramps), d = 0.9 and 2: every entry at least 4
  // apart against the direct integral of the continuous TF. The table's model (each cell's
  // average, exact in tau) differs from the continuous TF only inside cells, by the variation
  // of colour and tau across one entry: measured 4e-5 at most here.
  for (double d : {0.9, 2.0}) {
    BakeParams p;
    p.step = d;
    std::vector<double> T = summed_integrals(spike_tf(), p);
    std::vector<Rgba> full = full_table(T.data(), 256);
    for (int f = 2; f < 256; f += 23)
      for (int b = 1; b < 256; b += 17) {
        if (std::abs(b - f) < 4) continue;
        Rgba want = direct_integral(spike_tf(), f, b, d), got = at(full, 256, f, b);
        for (int ch = 0; ch < 4; ++ch)
          EXPECT_NEAR(channel(got, ch), channel(want, ch), 2e-4) << f << " " << b << " ch " << ch << " d " << d;
      }
  }
}

// [SECTION] Segment classification limits

KernelContext context_for(const BakedTables& t) {
  KernelContext c;
  c.tables = &t;
  c.table_top = float(t.size - 1);
  c.threshold = t.threshold_coord;
  return c;
}

TEST(Segment, EqualEndpointsTakeTheLimitNotADivisionByZero) {
  BakeParams p;
  p.step = 0.9;
  BakedTables t = bake(test::constant_tf(0.4), p);
  KernelContext c = context_for(t);
  double x = -std::log(0.6) * 0.9;
  for (Method m : {Method::preint, Method::preint_simple, Method::preint_exact}) {
    c.opts.method = m;
    Rgba out;
    ASSERT_TRUE(classify_segment(c, m, 100.0f, 100.0f, 1.0f, out));
    EXPECT_TRUE(std::isfinite(out.a) && std::isfinite(out.r)) << method_name(m);
    double want = m == Method::preint_simple ? x : 1 - std::exp(-x);
    EXPECT_NEAR(out.a, want, m == Method::preint ? 0.003 : 1e-5) << method_name(m);
    // A tiny difference gives the same answer as equal endpoints.
    Rgba near;
    classify_segment(c, m, 100.0f, 100.001f, 1.0f, near);
    EXPECT_NEAR(near.a, out.a, 1e-5);
    // Colour without self-attenuation: K difference / s difference = c tau d.
    EXPECT_NEAR(out.r, 1.0 * x, 1e-5);
  }
}

TEST(Segment, StraddlingAnEntryIsContinuousAcrossTheLimitCutOff) {
  // A TF whose tau and colour change at entry 100 (cells 99 and 100 differ by 3x in tau): a
  // segment straddling 100 with |s_max - s_min| just below kMinDelta takes the limit branch,
  // just above it eq. (1)/(2). Both must give the exact average of the piecewise-linear summed
  // table, (D_99 (100 - s_min) + D_100 (s_max - 100)) / delta (D a cell's slope), so the two
  // branches meet. Tolerance: eq. (1)'s float rounding at the cut-off, |T| 2^-24 / kMinDelta
  // (about 1.3e-5 here); the limit branch alone is exact to float rounding.
  TransferFunction tf;
  tf.opacity = {{0, 0}, {99, 0.3}, {100, 0.6}, {101, 0.1}, {255, 0.2}};
  tf.color = {{0, 0, 0, 1}, {100, 1, 0, 0}, {101, 0, 1, 0}, {255, 0, 0, 1}};
  BakeParams p;
  p.step = 0.9;
  BakedTables t = bake(tf, p);
  KernelContext c = context_for(t);
  auto slope = [&](int i, int ch) { return double(channel(t.summed[size_t(i) + 1], ch)) - channel(t.summed[size_t(i)], ch); };
  for (Method m : {Method::preint_exact, Method::preint_simple, Method::preint}) {
    for (double share : {0.1, 0.5, 0.9}) {   // the part of the segment above the entry
      for (double delta : {kMinDelta * (1 - 1e-3), kMinDelta * (1 + 1e-3)}) {
        float smin = float(100 - (1 - share) * delta), smax = float(100 + share * delta);
        double dd = double(smax) - double(smin), above = double(smax) - 100;
        for (bool flip : {false, true}) {
          Rgba out;
          ASSERT_TRUE(classify_segment(c, m, flip ? smax : smin, flip ? smin : smax, 1.0f, out));
          for (int ch = 0; ch < 3; ++ch) {
            double want = (slope(99, ch) * (dd - above) + slope(100, ch) * above) / dd;
            EXPECT_NEAR(channel(out, ch), want, 2e-5) << method_name(m) << " share " << share << " delta " << delta << " ch " << ch;
          }
          if (m == Method::preint_exact) {
            double x = (slope(99, 3) * (dd - above) + slope(100, 3) * above) / dd;
            EXPECT_NEAR(out.a, 1 - std::exp(-x), 2e-5) << "share " << share << " delta " << delta;
          }
        }
      }
    }
  }
}

TEST(Segment, LinearRampIsIntegratedAlmostExactly) {
  // Over a segment from s0 to s1 the scalar varies linearly; the summed-table answer must be
  // the mean of d tau over [s0, s1] (eq. 1), here for a tau ramp where it has a closed form.
  TransferFunction tf;
  tf.opacity = {{0, 0}, {255, 0.9}};
  tf.color = {{0, 1, 1, 1}, {255, 1, 1, 1}};
  BakeParams p;
  p.step = 0.9;
  BakedTables t = bake(tf, p);
  KernelContext c = context_for(t);
  double slope = -std::log(0.1) / 255;  // tau(s) = slope * s
  for (auto [s0, s1] : {std::pair{10.3f, 40.7f}, {200.f, 120.25f}, {0.f, 255.f}, {77.7f, 78.1f}}) {
    Rgba out;
    classify_segment(c, Method::preint_exact, s0, s1, 1.0f, out);
    double x = 0.9 * slope * (double(s0) + double(s1)) / 2;
    // Between entries the summed table is linear, i.e. tau is its cell average there: a segment
    // shorter than an entry straddling one errs by up to half an entry of slope in x.
    double tol = std::abs(s1 - s0) >= 8 ? 2e-5 : 0.9 * slope / 2 * std::exp(-x);
    EXPECT_NEAR(out.a, 1 - std::exp(-x), tol) << s0 << " " << s1;
  }
}

TEST(Segment, ThresholdSkipsOnlyWhenSmaxIsBelow) {
  BakeParams p;
  p.step = 1;
  p.threshold = 32;
  BakedTables t = bake(test::constant_tf(0.4), p);
  KernelContext c = context_for(t);
  Rgba out;
  EXPECT_FALSE(classify_segment(c, Method::preint, 10, 31.9f, 1, out));
  // s_min below, s_max above: processed, and only the part above the threshold counts.
  ASSERT_TRUE(classify_segment(c, Method::preint_exact, 10, 42, 1, out));
  double tau = -std::log(0.6);
  double frac_above = (42.0 - 32.0) / 32.0;  // tau is zero below the threshold's entry, 32
  EXPECT_NEAR(out.a, 1 - std::exp(-tau * frac_above), 1e-4);
  EXPECT_GT(out.a, 0.0f);
}

}  // namespace
}  // namespace tauview
