// The SIMD kernels' classification helpers: table reads (in quads), the summed-table pair of
// preint_average(), the paper's four-line alpha, the vector exp and preint-full's bilinear 2D
// reads. Included by kernel_impl-inl.h inside its anonymous namespace, after the sampling
// section (it uses lerpv and the vec_<isa>.h wrapper). No include guard on purpose.

// [SECTION] Classification helpers

// Table reads in quads (vec_<isa>.h quad_at, spread, transpose_quads): each lane's entries are
// lerped where they lie, 4 channels per quad register, and one in-lane 4x4 transpose turns the
// results into channel vectors. The same float operations per lane as the scalar table_lerp()
// (a + f (b - a)), so the same bits; until 2026-12-18 the kernels transposed each lane's two
// raw entries first (rows8: an 8x8 transpose, 24 shuffles per table row on AVX2).
template <int l>
__attribute__((always_inline)) inline F quad_lerp(const float* t, const int* ix, int off, F f) {
  return lerpv(quad_at<l>(t, ix, off), quad_at<l>(t, ix, off + 4), spread<l>(f));
}

// table_lerp() at coordinate u for each lane: out = {r, g, b, a}.
__attribute__((always_inline)) inline void table_lerp_v(const float* t, I size2, F u, F out[4]) {
  const I i = imin(trunc_i(u), size2);
  const F f = u - to_f(i);
  alignas(64) int ix[W];
  store_lanes(ix, i);
  out[0] = quad_lerp<0>(t, ix, 0, f), out[1] = quad_lerp<1>(t, ix, 0, f);
  out[2] = quad_lerp<2>(t, ix, 0, f), out[3] = quad_lerp<3>(t, ix, 0, f);
  transpose_quads(out);
}

// One sample's summed-table read, kept for the next segment: every sample is the current end
// of one segment and the previous end of the next, so eq. (1)/(2) need one table row per sample,
// not two per segment. T = table_lerp() at u; D = the slope of u's table cell (entry i + 1 minus
// entry i), which the kMinDelta case takes.
struct SummedRead {
  F T[4], D[4];
};
template <int l>
__attribute__((always_inline)) inline void summed_quad(const float* t, const int* ix, F f, SummedRead& out) {
  const F a = quad_at<l>(t, ix, 0), b = quad_at<l>(t, ix, 4);
  out.D[l] = b - a;
  out.T[l] = a + spread<l>(f) * out.D[l];  // lerpv(a, b, f)
}
__attribute__((always_inline)) inline void summed_read_v(const float* summed, I size2, F u, SummedRead& out) {
  const I i = imin(trunc_i(u), size2);
  const F f = u - to_f(i);
  alignas(64) int ix[W];
  store_lanes(ix, i);
  summed_quad<0>(summed, ix, f, out), summed_quad<1>(summed, ix, f, out);
  summed_quad<2>(summed, ix, f, out), summed_quad<3>(summed, ix, f, out);
  transpose_quads(out.T), transpose_quads(out.D);
}

// preint_average() of kernel.h from the reads of both ends (p: previous sample, c: current): the same
// floats, since s_max's and s_min's lerps are these reads, and for s_max - s_min < kMinDelta the
// limit needs only the slopes of the two ends' cells (D).
inline void preint_pair_v(const SummedRead& p, const SummedRead& c, F s_prev, F s, I size2, F e[4]) {
  const F smax = vmax(s_prev, s), smin = vmin(s_prev, s);
  const F delta = smax - smin;
  const M small = delta < fset(kMinDelta);
  const I ilo = imin(trunc_i(smin), size2), ihi = imin(trunc_i(smax), size2);
  const M same = (ilo <= ihi) & (ihi <= ilo);
  const M cur_hi = s >= s_prev;
  const F inv = fset(1.0f) / delta;
  // The limit's share of the upper cell (lanes in one cell, delta possibly 0, take D alone).
  const F w = vmin((smax - to_f(ihi)) / delta, fset(1.0f));
  for (int ch = 0; ch < 4; ++ch) {
    const F hi = sel(cur_hi, c.T[ch], p.T[ch]), lo = sel(cur_hi, p.T[ch], c.T[ch]);
    const F dhi = sel(cur_hi, c.D[ch], p.D[ch]), dlo = sel(cur_hi, p.D[ch], c.D[ch]);
    e[ch] = sel(small, sel(same, dlo, dlo + (dhi - dlo) * w), (hi - lo) * inv);
  }
}

// alpha_four_lines() of alpha.h: the paper's lines for x < 1, the tail fit above.
inline F alpha_four_lines_v(F x) {
  M lt = x < fset(1.0f);
  F a[4];
  for (int l = 0; l < 4; ++l) {
    F m = sel(lt, fset(kPaperLines[l].m), fset(kTailLines[l].m));
    F b = sel(lt, fset(kPaperLines[l].b), fset(kTailLines[l].b));
    a[l] = m * x + b;
  }
  F r = vmin(vmin(a[0], a[1]), vmin(a[2], a[3]));
  return vmin(vmax(r, fset(0.0f)), fset(1.0f));
}

// alpha.h exp_poly6(): e^r by its degree-6 Taylor polynomial, Horner's order.
inline F exp_poly6_v(F r) {
  F p = fset(1.0f / 720.0f);
  p = p * r + fset(1.0f / 120.0f);
  p = p * r + fset(1.0f / 24.0f);
  p = p * r + fset(1.0f / 6.0f);
  p = p * r + fset(0.5f);
  p = p * r + fset(1.0f);
  return p * r + fset(1.0f);
}

// one_minus_exp_neg() of alpha.h on W lanes: the same float operations in the same order.
inline F one_minus_exp_neg_v(F x) {
  F y = vmax(fset(0.0f) - x, fset(-87.0f));
  F n = round_near(y * fset(1.44269504088896341f));
  F r = (y - n * fset(0.693359375f)) - n * fset(-2.12194440e-4f);
  F p = exp_poly6_v(r);
  F two_n = as_f(shl23(trunc_i(n) + iset(127)));
  return fset(1.0f) - p * two_n;
}


// full_lookup() of a 2D table (preint-full's, or its back-weighted companion) for each lane:
// front s_front picks the rows, back s_back the columns, bilinear between them.
struct FullCell {
  I row;
  F fi, fj;
};
inline FullCell full_cell_v(F s_front, F s_back, I size2, I vsize) {
  const I i = imin(trunc_i(s_front), size2), j = imin(trunc_i(s_back), size2);
  return {i * vsize + j, s_front - to_f(i), s_back - to_f(j)};
}
// Bilinear per lane as the scalar full_lookup(): the two rows' lerps by fj, then by fi.
template <int l>
__attribute__((always_inline)) inline F full_quad(const float* t, const int* ix, int row, F fi, F fj) {
  return lerpv(quad_lerp<l>(t, ix, 0, fj), quad_lerp<l>(t, ix, row, fj), spread<l>(fi));
}
__attribute__((always_inline)) inline void full_lerp_v(const float* t, const FullCell& q, int size, F e[4]) {
  alignas(64) int ix[W];
  store_lanes(ix, q.row);
  const int row = 4 * size;  // floats
  e[0] = full_quad<0>(t, ix, row, q.fi, q.fj), e[1] = full_quad<1>(t, ix, row, q.fi, q.fj);
  e[2] = full_quad<2>(t, ix, row, q.fi, q.fj), e[3] = full_quad<3>(t, ix, row, q.fi, q.fj);
  transpose_quads(e);
}

// Both of shaded preint-full's 2D tables from their interleaved copy (BakedTables::full_lit:
// 8 floats per entry, full's then full_back's): the same bilinear reads as two full_lerp_v.
template <int l>
__attribute__((always_inline)) inline void lit_quad(const float* t, const int* ix, int row, F fi, F fj, F e[4],
                                                    F kb[4]) {
  const F si = spread<l>(fi), sj = spread<l>(fj);
  auto bl = [&](int off) {
    const F a = lerpv(quad_at<l>(t, ix, off), quad_at<l>(t, ix, off + 8), sj);
    const F b = lerpv(quad_at<l>(t, ix, row + off), quad_at<l>(t, ix, row + off + 8), sj);
    return lerpv(a, b, si);
  };
  e[l] = bl(0), kb[l] = bl(4);
}
__attribute__((always_inline)) inline void full_lit_lerp_v(const float* t, const FullCell& q, int size, F e[4],
                                                           F kb[4]) {
  alignas(64) int ix[W];
  store_lanes(ix, q.row + q.row);  // quad_at reads 4 ix floats in: entries of 8
  const int row = 8 * size;
  lit_quad<0>(t, ix, row, q.fi, q.fj, e, kb), lit_quad<1>(t, ix, row, q.fi, q.fj, e, kb);
  lit_quad<2>(t, ix, row, q.fi, q.fj, e, kb), lit_quad<3>(t, ix, row, q.fi, q.fj, e, kb);
  transpose_quads(e), transpose_quads(kb);
}

// classify_segment()'s alpha of a pre-integrated segment of optical depth x, by method
// (preint-full reaches it only for its partial last segment).
template <Method Mth>
inline F segment_alpha_v(F x) {
  if constexpr (Mth == Method::preint) return alpha_four_lines_v(x);
  else if constexpr (Mth == Method::preint_simple) return vmin(x, fset(1.0f));
  else return one_minus_exp_neg_v(x);  // preint-exact, preint-full
}
