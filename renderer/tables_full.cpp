// preint-full's 2D tables in O(N^2): incremental subrange integration (Lum, Wilson and Ma 2004,
// "High-quality lighting and efficient pre-integration for volume rendering": each row of the
// table built from the previous one), made exact for the model the summed table defines.
//
// The model. Between entries the summed table is linear, so on cell i = [i, i+1] the transfer
// function is its cell average: optical depth t_i = T(i+1) - T(i) (d folded in) and mean colour
// c_i = (K(i+1) - K(i)) / t_i. A segment of length d from s_f to s_b = s_f + n (integer entries,
// n > 0) meets the n cells f .. f+n-1 in order, each for d / n, so
//   C_n(f) = sum_{i=f}^{f+n-1} c_i (1 - e^{-t_i/n}) e^{-(S_i - S_f)/n},   S_i = T(i),
//   alpha  = 1 - e^{-(S_{f+n} - S_f)/n}.
// Along a diagonal (n fixed) the window slides by one cell per row:
//   C_n(f) = w_f + e^{-t_f/n} (C_n(f+1) - w_{f+n} e^{-(S_{f+n} - S_{f+1})/n}),
// w_i = c_i (1 - e^{-t_i/n}), so row f follows from row f+1 with O(1) work per entry. Cells past
// the table are empty (t = 0), which makes C_n(N-1) = 0 the start of every diagonal. The
// subtraction removes a term that the sum holds, so its rounding is relative to the sum (the
// colour, at most 1) and the state is kept in double: the float table is exact to its rounding.
// s_b < s_f is the same construction on the mirrored cells.
//
// The inner loop runs over n (a row's entries), plain C++ that GCC vectorises, with a
// polynomial exp of its own (libm's exp does not vectorise); target_clones compiles it for
// AVX-512, AVX2+FMA and the baseline, chosen at load time.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "error.h"
#include "tables.h"

namespace tauview {

namespace {

// Not under the sanitizers: their run-time starts after the ifunc resolvers run.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__) && \
    !defined(__SANITIZE_ADDRESS__)
#define TAUVIEW_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define TAUVIEW_CLONES
#endif

// e^{-y} for y >= 0, relative error below 3e-13 (Cody-Waite reduction, degree-10 Taylor: the
// table needs 1e-10, see the header);
// y beyond 708 gives e^-708 ~ 3e-308 (not 0, never a denormal, inf or NaN).
inline double exp_neg(double y) {
  double x = -(y < 708.0 ? y : 708.0);
  constexpr double kLog2e = 1.4426950408889634, kMagic = 6755399441055744.0;  // 1.5 * 2^52
  constexpr double kLn2Hi = 0.693147180369123816490, kLn2Lo = 1.90821492927058770002e-10;
  double kd = x * kLog2e + kMagic;  // round to nearest: k sits in the low mantissa bits
  int64_t k = std::bit_cast<int64_t>(kd) - std::bit_cast<int64_t>(kMagic);
  kd -= kMagic;
  double r = (x - kd * kLn2Hi) - kd * kLn2Lo;  // |r| <= ln2 / 2
  double p = 1.0 / 3628800;
  p = p * r + 1.0 / 362880;
  p = p * r + 1.0 / 40320;
  p = p * r + 1.0 / 5040;
  p = p * r + 1.0 / 720;
  p = p * r + 1.0 / 120;
  p = p * r + 1.0 / 24;
  p = p * r + 1.0 / 6;
  p = p * r + 0.5;
  p = p * r + 1.0;
  p = p * r + 1.0;
  return p * std::bit_cast<double>(uint64_t(k + 1023) << 52);
}

// q(x) = (1 - e^{-x} (1 + x)) / x = (1/x) integral_0^x y e^{-y} dy: the back-weighted share of a
// homogeneous piece of optical depth x (series below 1/8, where the closed form cancels).
inline double back_share(double x, double e) {
  double series = x * (1.0 / 2 - x * (1.0 / 3 - x * (1.0 / 8 - x * (1.0 / 30 - x * (1.0 / 144 - x * (1.0 / 840 - x * (1.0 / 5760)))))));
  double closed = (1.0 - e * (1.0 + x)) / (x > 0.125 ? x : 1.0);
  return x > 0.125 ? closed : series;
}

// The cells of one direction, padded with N empty cells so that every window that runs past
// the table reads zeros.
struct Cells {
  int n = 0;
  std::vector<double> t, S, c[3];  // t_i, S_i, mean colour c_i
  double cmax[3] = {0, 0, 0};      // the largest c_i per channel
};

Cells make_cells(const double* T, int n, bool mirrored) {
  Cells c;
  c.n = n;
  const size_t len = size_t(2 * n + 1);
  c.t.assign(len, 0.0), c.S.assign(len, 0.0);
  for (auto& ch : c.c) ch.assign(len, 0.0);
  auto at = [&](int e, int ch) { return T[size_t(e) * 4 + size_t(ch)]; };
  for (int i = 0; i + 1 < n; ++i) {
    int lo = mirrored ? n - 2 - i : i;  // the original cell
    double t = at(lo + 1, 3) - at(lo, 3);
    c.t[size_t(i)] = t > 0 ? t : 0;
    for (int ch = 0; ch < 3; ++ch) {
      double k = at(lo + 1, ch) - at(lo, ch);
      // A mean of the TF's colours; a ratio of roundings when t is at the rounding of T.
      c.c[ch][size_t(i)] = t > 0 ? std::clamp(k / t, 0.0, 1e3) : 0.0;
      c.cmax[ch] = std::max(c.cmax[ch], c.c[ch][size_t(i)]);
    }
  }
  double total = 0;
  for (int i = 0; i < n; ++i) {
    c.S[size_t(i)] = total;
    total += c.t[size_t(i)];
  }
  for (size_t i = size_t(n); i < len; ++i) c.S[i] = total;
  return c;
}

// Running sums of one direction, indexed by n (the lanes of the inner loop).
struct Diagonals {
  std::vector<double> inv_n, C[3], Tr;  // colour and transmittance of the segments (f, f + n)
  std::vector<double> Q[4], R[4];      // back-weighted: sum of (i - f) v E and of c q E (alpha: c = 1)
  std::vector<double> B[4];            // back-weighted: the row's output
};

// Row f of one direction from row f + 1: C[ch][k] and Tr[k] become those of the segments from
// f to f + k; entries k > last (windows that reach past the table) keep their running sums for
// the rows below. The arrays never overlap (restrict on locals is not enough for GCC's alias
// analysis, hence ivdep).
TAUVIEW_CLONES
void step_row(const Cells& cells, Diagonals& d, int f, int last) {
  const int n = cells.n;
  const double tf = cells.t[size_t(f)], sf1 = cells.S[size_t(f) + 1];
  const double cf0 = cells.c[0][size_t(f)], cf1 = cells.c[1][size_t(f)], cf2 = cells.c[2][size_t(f)];
  const double m0 = cells.cmax[0], m1 = cells.cmax[1], m2 = cells.cmax[2];
  const double* inv = d.inv_n.data();
  const double* cr = cells.c[0].data() + f;
  const double* cg = cells.c[1].data() + f;
  const double* cb = cells.c[2].data() + f;
  const double* Sr = cells.S.data() + f;
  double* Cr = d.C[0].data();
  double* Cg = d.C[1].data();
  double* Cb = d.C[2].data();
  double* Tr = d.Tr.data();
#pragma GCC ivdep
  for (int k = 1; k <= last; ++k) {
    const double ik = inv[k];
    const double ef = exp_neg(tf * ik), af = 1.0 - ef;  // the new front cell f
    const double E = exp_neg((Sr[k] - sf1) * ik);       // row f+1's attenuation of its last cell
    // That cell's term in row f + 1: c (1 - e^{-t/k}) E = c (E - Tr(f+1)).
    const double are = E - Tr[k];
    const double tr = E * ef, a = 1.0 - tr;
    // The sum is a mean of colours times alpha: 0 <= C <= cmax (1 - Tr). Clamping there removes
    // the subtraction's rounding, so a window of empty cells (Tr = 1 exactly) gives exactly 0
    // (the threshold and ESS skip such segments and must see zeros).
    Cr[k] = std::clamp(cf0 * af + ef * (Cr[k] - cr[k] * are), 0.0, m0 * a);
    Cg[k] = std::clamp(cf1 * af + ef * (Cg[k] - cg[k] * are), 0.0, m1 * a);
    Cb[k] = std::clamp(cf2 * af + ef * (Cb[k] - cb[k] * are), 0.0, m2 * a);
    Tr[k] = tr;
  }
  // Windows past the table: the cell leaving them is empty.
#pragma GCC ivdep
  for (int k = last + 1; k < n; ++k) {
    const double ef = exp_neg(tf * inv[k]), af = 1.0 - ef;
    Cr[k] = cf0 * af + ef * Cr[k];
    Cg[k] = cf1 * af + ef * Cg[k];
    Cb[k] = cf2 * af + ef * Cb[k];
    Tr[k] = ef * Tr[k];
  }
}

// The back-weighted table: sum over the window's cells, at position j = i - f, of
// c_i [(j/k) a_i + q(t_i/k)/k] e^{-(S_i - S_f)/k}. Q = sum j v E (v = c a) slides as
// Q(f) = e_f (Q(f+1) + P(f+1) - k v_{f+k} E), with P the plain sum (the previous C); R, the
// sum of c q E, slides as C does. Channel 3 is the same with c = 1 (P = 1 - Tr).
TAUVIEW_CLONES
void step_row_back(const Cells& cells, Diagonals& d, int f) {
  const int n = cells.n;
  const double tf = cells.t[size_t(f)], sf1 = cells.S[size_t(f) + 1];
  const double cf[3] = {cells.c[0][size_t(f)], cells.c[1][size_t(f)], cells.c[2][size_t(f)]};
  const double m[3] = {cells.cmax[0], cells.cmax[1], cells.cmax[2]};
  const double* inv = d.inv_n.data();
  const double* cr = cells.c[0].data() + f;
  const double* cg = cells.c[1].data() + f;
  const double* cb = cells.c[2].data() + f;
  const double* tc = cells.t.data() + f;
  const double* Sr = cells.S.data() + f;
  double* Cr = d.C[0].data();
  double* Cg = d.C[1].data();
  double* Cb = d.C[2].data();
  double* Tr = d.Tr.data();
  double *Q0 = d.Q[0].data(), *Q1 = d.Q[1].data(), *Q2 = d.Q[2].data(), *Q3 = d.Q[3].data();
  double *R0 = d.R[0].data(), *R1 = d.R[1].data(), *R2 = d.R[2].data(), *R3 = d.R[3].data();
  double *B0 = d.B[0].data(), *B1 = d.B[1].data(), *B2 = d.B[2].data(), *B3 = d.B[3].data();
#pragma GCC ivdep
  for (int k = 1; k < n; ++k) {
    const double ik = inv[k], kn = double(k);
    const double xf = tf * ik, ef = exp_neg(xf), af = 1.0 - ef, qf = back_share(xf, ef);
    const double xr = tc[k] * ik, er = exp_neg(xr), ar = 1.0 - er, qr = back_share(xr, er);
    const double E = exp_neg((Sr[k] - sf1) * ik);
    const double are = ar * E, vrE = are * kn, qrE = qr * E;
    const double pr = Cr[k], pg = Cg[k], pb = Cb[k], pa = 1.0 - Tr[k];
    Q0[k] = ef * (Q0[k] + pr - cr[k] * vrE);
    Q1[k] = ef * (Q1[k] + pg - cg[k] * vrE);
    Q2[k] = ef * (Q2[k] + pb - cb[k] * vrE);
    Q3[k] = ef * (Q3[k] + pa - vrE);
    R0[k] = cf[0] * qf + ef * (R0[k] - cr[k] * qrE);
    R1[k] = cf[1] * qf + ef * (R1[k] - cg[k] * qrE);
    R2[k] = cf[2] * qf + ef * (R2[k] - cb[k] * qrE);
    R3[k] = qf + ef * (R3[k] - qrE);
    const double tr = E * ef, a = 1.0 - tr;
    Cr[k] = std::clamp(cf[0] * af + ef * (pr - cr[k] * are), 0.0, m[0] * a);
    Cg[k] = std::clamp(cf[1] * af + ef * (pg - cg[k] * are), 0.0, m[1] * a);
    Cb[k] = std::clamp(cf[2] * af + ef * (pb - cb[k] * are), 0.0, m[2] * a);
    Tr[k] = tr;
    // The back weight is at most 1: the same bounds (and zeros for empty windows).
    B0[k] = std::clamp((Q0[k] + R0[k]) * ik, 0.0, Cr[k]), B1[k] = std::clamp((Q1[k] + R1[k]) * ik, 0.0, Cg[k]);
    B2[k] = std::clamp((Q2[k] + R2[k]) * ik, 0.0, Cb[k]), B3[k] = std::clamp((Q3[k] + R3[k]) * ik, 0.0, a);
  }
}

// One row's entries k = 1 .. last as {r, g, b, alpha} floats at dst[4 k], from 4 double arrays.
TAUVIEW_CLONES
void store_row(float* dst, const double* o0, const double* o1, const double* o2, const double* o3,
               bool alpha_from_trans, int last) {
#pragma GCC ivdep
  for (int k = 1; k <= last; ++k) {
    float* e = dst + 4 * k;
    e[0] = float(o0[k]), e[1] = float(o1[k]), e[2] = float(o2[k]);
    e[3] = float(alpha_from_trans ? 1.0 - o3[k] : o3[k]);
  }
}

// Fills the off-diagonal entries of one direction into table (ascending: b > f; mirrored:
// b < f, the same construction on the reversed cells).
void build_direction(const double* T, int n, bool mirrored, bool back, std::vector<Rgba>& table) {
  Cells cells = make_cells(T, n, mirrored);
  Diagonals d;
  d.inv_n.assign(size_t(n), 0.0);
  for (int k = 1; k < n; ++k) d.inv_n[size_t(k)] = 1.0 / k;
  for (auto& v : d.C) v.assign(size_t(n), 0.0);
  d.Tr.assign(size_t(n), 1.0);
  if (back)
    for (int ch = 0; ch < 4; ++ch)
      d.Q[ch].assign(size_t(n), 0.0), d.R[ch].assign(size_t(n), 0.0), d.B[ch].assign(size_t(n), 0.0);
  const double* o[4] = {d.C[0].data(), d.C[1].data(), d.C[2].data(), d.Tr.data()};
  if (back) o[0] = d.B[0].data(), o[1] = d.B[1].data(), o[2] = d.B[2].data(), o[3] = d.B[3].data();
  const size_t N = size_t(n);
  std::vector<Rgba> row(mirrored ? N : 0);
  for (int f = n - 2; f >= 0; --f) {
    const int last = n - 1 - f;  // entries k = 1 .. last lie in the table
    if (back)
      step_row_back(cells, d, f);
    else
      step_row(cells, d, f, last);
    // Ascending: entry (f, f + k). Mirrored: (f, f + k) is the original (n-1-f, n-1-f-k), a
    // row written backwards (through a buffer: the conversion vectorises forwards only).
    if (!mirrored) {
      store_row(&table[size_t(f) * (N + 1)].r, o[0], o[1], o[2], o[3], !back, last);
    } else {
      store_row(&row[0].r, o[0], o[1], o[2], o[3], !back, last);
      Rgba* dst = &table[(N - 1 - size_t(f)) * (N + 1)];
      for (int k = 1; k <= last; ++k) dst[-k] = row[size_t(k)];
    }
  }
}

void build(const double* T, int n, bool back, std::vector<Rgba>& table) {
  if (n < 2) throw Error("preint-full needs at least 2 table entries");
  if (table.size() != size_t(n) * size_t(n)) throw Error("preint-full: the 2D table's storage has the wrong size");
  // The diagonal: a segment of one value, homogeneous over d, with the cell to its right (the
  // last entry takes the last cell): what T alone defines. bake() replaces it by the TF's value
  // at the entry (set_point_diagonal; tables.h has why).
  for (int f = 0; f < n; ++f) {
    int c = std::min(f, n - 2);
    const double* a = T + size_t(c) * 4;
    const double* b = a + 4;
    double t = std::max(b[3] - a[3], 0.0);
    double e = std::exp(-t), alpha = -std::expm1(-t);
    double w = back ? back_share(t, e) : alpha;
    Rgba v;
    float* out = &v.r;
    for (int ch = 0; ch < 3; ++ch) out[ch] = t > 0 ? float(std::clamp((b[ch] - a[ch]) / t, 0.0, 1e3) * w) : 0.0f;
    out[3] = float(w);
    table[size_t(f) * size_t(n) + size_t(f)] = v;
  }
  build_direction(T, n, false, back, table);
  build_direction(T, n, true, back, table);
}

std::vector<Rgba> build_new(const double* T, int n, bool back) {
  std::vector<Rgba> table(size_t(std::max(n, 0)) * size_t(std::max(n, 0)));
  build(T, n, back, table);
  return table;
}

}  // namespace

std::vector<Rgba> full_table(const double* T, int n) { return build_new(T, n, false); }
std::vector<Rgba> full_back_table(const double* T, int n) { return build_new(T, n, true); }
void full_table_into(const double* T, int n, std::vector<Rgba>& table) { build(T, n, false, table); }
void full_back_table_into(const double* T, int n, std::vector<Rgba>& table) { build(T, n, true, table); }

void set_point_diagonal(std::vector<Rgba>& table, const std::vector<Rgba>& color_tau, bool back) {
  const size_t n = color_tau.size();
  if (table.size() != n * n) throw Error("preint-full: the 2D table and the point table differ in size");
  for (size_t i = 0; i < n; ++i) {
    const Rgba& p = color_tau[i];
    const double x = p.a, e = std::exp(-x);
    const double w = back ? back_share(x, e) : -std::expm1(-x);
    table[i * n + i] = {float(p.r * w), float(p.g * w), float(p.b * w), float(w)};
  }
}

}  // namespace tauview
