// The SIMD tile kernel, written once and compiled per ISA: kernel_<isa>.cpp includes a vector
// wrapper (vec_<isa>.h: F/I/M types of W lanes, gathers, table quads) and then this file, inside
// namespace tauview::simd_<isa>. No include guard on purpose.
//
// [SECTION] Constants and sampling (kernel.h sample_at, lane-parallel, same float operations)
// [SECTION] Classification helpers (kernel_classify-inl.h: table rows, four-line alpha, vector exp)
// [SECTION] Ray set-up without ESS, W lanes at once
// [SECTION] Packet loop
// [SECTION] Shaded packet loop (kernel_shaded-inl.h)
// [SECTION] Tile entry and dispatch
//
// Semantics are exactly kernel.h's scalar reference: the same sample positions t0 + k d, the
// same trilinear order (x, then y, then z), the same table interpolation and kMinDelta limit,
// the same threshold skip and compositing order, ERT by `trans < ert`, the same partial last
// segment as trace_tail() (alpha.h's 1 - exp(-x) polynomial where an exponential is needed).
// Rays run in packets of W lanes in lockstep (structure of arrays); lane l's k runs from its first span's k0 to its last span's k1 (with
// ESS the segments between spans are exactly zero, so sampling straight through changes no
// pixel and avoids branchy skipping). The next sample position depends only on k, never on the
// compositing state.

namespace {

using simd::KernelTables;

enum class Store { plain8, plain16, red8, red16 };

// [SECTION] Constants and sampling

struct Consts {
  F nx1, ny1, nz1;       // n - 1 (positions clamp into [0, n - 1])
  I nx2, ny2, nz2;       // n - 2 (cells)
  I nx, ny;              // plain strides
  I sy, sz;              // plain byte/element strides of +y and +z
  I cx, cy;              // redundant: nx - 1, ny - 1
  int sy_s = 0, sz_s = 0;  // sy, sz as scalars (row offsets from lanes' stored indices)
  F scale, offset, top;  // storage -> table coordinate
  // The map is the identity (8-bit data, 256-entry table, full window): a trilinear value lies
  // between its corners, in [0, 255], so s * 1 + 0 clamped to [0, 255] is s and the four
  // operations at the end of every sample's latency chain are skipped.
  bool identity = false;
  const void* data = nullptr;
};

inline Consts make_consts(const KernelContext& c) {
  Consts k;
  k.nx1 = fset(float(c.nx - 1)), k.ny1 = fset(float(c.ny - 1)), k.nz1 = fset(float(c.nz - 1));
  k.nx2 = iset(c.nx - 2), k.ny2 = iset(c.ny - 2), k.nz2 = iset(c.nz - 2);
  k.nx = iset(c.nx), k.ny = iset(c.ny);
  k.sy = iset(c.nx), k.sz = iset(c.nx * c.ny);
  k.cx = iset(c.nx - 1), k.cy = iset(c.ny - 1);
  k.sy_s = c.nx, k.sz_s = c.nx * c.ny;
  k.scale = fset(c.coord_scale), k.offset = fset(c.coord_offset), k.top = fset(c.table_top);
  k.identity = (c.data8 || c.red8) && c.coord_scale == 1.0f && c.coord_offset == 0.0f && c.table_top >= 255.0f;
  k.data = c.red8 ? static_cast<const void*>(c.red8)
           : c.red16 ? static_cast<const void*>(c.red16)
           : c.data8 ? static_cast<const void*>(c.data8)
                     : static_cast<const void*>(c.data16);
  return k;
}

inline F lerpv(F a, F b, F f) { return a + f * (b - a); }

// cell_coord(): clamp into [0, n - 1], cell = min(int(p), n - 2), fraction = p - cell.
inline void cell_coord_v(F p, F n1, I n2, I& i, F& f) {
  p = vmin(vmax(p, fset(0.0f)), n1);
  i = imin(trunc_i(p), n2);
  f = p - to_f(i);
}

// The cell of a position and the fractions within it, per axis.
inline void cell_pos_v(const Consts& k, F x, F y, F z, I& ix, I& iy, I& iz, F& fx, F& fy, F& fz) {
  cell_coord_v(x, k.nx1, k.nx2, ix, fx);
  cell_coord_v(y, k.ny1, k.ny2, iy, fy);
  cell_coord_v(z, k.nz1, k.nz2, iz, fz);
}

// The 8 trilinear corners of cell (ix, iy, iz), in kernel.h's corner order, as integers.
template <Store S>
__attribute__((always_inline)) inline void corners_v(const Consts& k, I ix, I iy, I iz, I q[8]) {
  if constexpr (S == Store::plain8) {
    // 32-bit loads of byte pairs (x, x+1). The two +z rows are read 2 bytes early so that no
    // load reads past the last voxel. The lanes' indices are stored once and the rows loaded at
    // fixed offsets from them (load32_at: scalar loads on AVX2, 8% faster per frame than four
    // vpgatherdd, which extracted the indices again per row).
    const I ff = iset(0xFF);
    alignas(64) int lane[W];
    store_lanes(lane, (iz * k.ny + iy) * k.nx + ix);
    const char* b = static_cast<const char*>(k.data);
    const size_t sy = size_t(k.sy_s), szm2 = size_t(k.sz_s) - 2;
    I g0 = load32_at<1>(b, lane), g1 = load32_at<1>(b + sy, lane);
    I g2 = load32_at<1>(b + szm2, lane), g3 = load32_at<1>(b + sy + szm2, lane);
    q[0] = g0 & ff, q[1] = srl<8>(g0) & ff, q[2] = g1 & ff, q[3] = srl<8>(g1) & ff;
    q[4] = srl<16>(g2) & ff, q[5] = srl<24>(g2), q[6] = srl<16>(g3) & ff, q[7] = srl<24>(g3);
  } else if constexpr (S == Store::plain16) {
    const I mask = iset(0xFFFF);
    alignas(64) int lane[W];
    store_lanes(lane, (iz * k.ny + iy) * k.nx + ix);
    const uint16_t* b = static_cast<const uint16_t*>(k.data);
    const size_t sy = size_t(k.sy_s), sz = size_t(k.sz_s);
    I g0 = load32_at<2>(b, lane), g1 = load32_at<2>(b + sy, lane);
    I g2 = load32_at<2>(b + sz, lane), g3 = load32_at<2>(b + sy + sz, lane);
    q[0] = g0 & mask, q[1] = srl<16>(g0), q[2] = g1 & mask, q[3] = srl<16>(g1);
    q[4] = g2 & mask, q[5] = srl<16>(g2), q[6] = g3 & mask, q[7] = srl<16>(g3);
  } else if constexpr (S == Store::red8) {
    // The paper's redundant layout: one 64-bit load per lane fetches all 8 corners.
    const I ff = iset(0xFF);
    I cell = (iz * k.cy + iy) * k.cx + ix;
    I lo, hi;
    gather64(static_cast<const uint64_t*>(k.data), cell, lo, hi);
    q[0] = lo & ff, q[1] = srl<8>(lo) & ff, q[2] = srl<16>(lo) & ff, q[3] = srl<24>(lo);
    q[4] = hi & ff, q[5] = srl<8>(hi) & ff, q[6] = srl<16>(hi) & ff, q[7] = srl<24>(hi);
  } else {
    // Redundant uint16: 16 bytes per cell, two 64-bit loads per lane (corners 0-3, 4-7) from
    // the lanes' cell indices stored once, instead of four 32-bit gathers of corner pairs.
    const I mask = iset(0xFFFF);
    alignas(64) int lane[W];
    store_lanes(lane, (iz * k.cy + iy) * k.cx + ix);
    const char* b = static_cast<const char*>(k.data);
    for (int h = 0; h < 2; ++h) {
      I lo, hi;
      load64_at<16>(b + 8 * h, lane, lo, hi);
      q[4 * h] = lo & mask, q[4 * h + 1] = srl<16>(lo), q[4 * h + 2] = hi & mask, q[4 * h + 3] = srl<16>(hi);
    }
  }
}

template <Store S>
__attribute__((noinline)) F sample_v(const Consts& k, F x, F y, F z) {
  I ix, iy, iz;
  F fx, fy, fz;
  cell_pos_v(k, x, y, z, ix, iy, iz, fx, fy, fz);
  I q[8];
  corners_v<S>(k, ix, iy, iz, q);
  F c00 = lerpv(to_f(q[0]), to_f(q[1]), fx), c10 = lerpv(to_f(q[2]), to_f(q[3]), fx);
  F c01 = lerpv(to_f(q[4]), to_f(q[5]), fx), c11 = lerpv(to_f(q[6]), to_f(q[7]), fx);
  F c0 = lerpv(c00, c10, fy), c1 = lerpv(c01, c11, fy);
  F s = lerpv(c0, c1, fz);
  if (k.identity) return s;
  return vmin(vmax(s * k.scale + k.offset, fset(0.0f)), k.top);
}

// The element index sample_v<S> gathers from first (plain: the voxel; redundant: the cell).
template <Store S>
inline I cell_index_v(const Consts& k, F x, F y, F z) {
  I ix, iy, iz;
  F fx, fy, fz;
  cell_pos_v(k, x, y, z, ix, iy, iz, fx, fy, fz);
  if constexpr (S == Store::plain8 || S == Store::plain16) return (iz * k.ny + iy) * k.nx + ix;
  else return (iz * k.cy + iy) * k.cx + ix;
}
template <Store S>
inline constexpr size_t kCellBytes = S == Store::plain8 ? 1 : S == Store::plain16 ? 2 : S == Store::red8 ? 8 : 16;
inline constexpr int kPrefetchAhead = 6;                 // samples
inline constexpr uint64_t kPrefetchBytes = 8ull << 20;  // redundant volumes above this prefetch

// [SECTION] Classification helpers (kernel_classify-inl.h)

#include "kernel_classify-inl.h"

// [SECTION] Ray set-up without ESS, W lanes at once

// setup_ray() for a packet: the float operations of kernel.h's RayFrame and setup_ray in the
// same order, so every lane's ray is bit-identical to the scalar one.
// Each lane's pixel offset within its packet.
struct LaneOffsets {
  alignas(64) float v[W];
};
constexpr LaneOffsets lane_offsets(bool y) {
  LaneOffsets o{};
  for (int l = 0; l < W; ++l) o.v[l] = float(y ? l / kPacketW : l % kPacketW);
  return o;
}
inline constexpr LaneOffsets kLaneDx = lane_offsets(false), kLaneDy = lane_offsets(true);

struct PacketSetup {
  alignas(64) float ox[W], oy[W], oz[W], dx[W], dy[W], dz[W], t0[W], t_tail[W], tail[W], nominal[W];
  alignas(64) int k0[W], k1[W], k_full[W];
  unsigned live = 0;
};

// [SECTION] Empty-space walk on W float lanes

// The macrocell DDA of ess_spans() (Amanatides & Woo) on the packet's float rays (the very
// origins, directions and t0 its samples use), stopping each lane at its first non-empty cell;
// t_first = where that cell is entered. Returns the lanes that met one. Float rather than the
// scalar code's double, and multiplications by 1 / d rather than divisions: the walk only bounds
// where a ray may meet data, and a crossing off by rounding moves a span end by far less than the
// classification's half-voxel margin and the spans' padding by a whole sample absorb (a cell
// clipped at a corner by less than that is covered by its neighbours' margins).
inline unsigned nonempty_lanes(const uint8_t* empty, I cell, unsigned act) {
  alignas(64) int ix[W];
  istore(ix, cell);
  unsigned found = 0;
  for (int l = 0; l < W; ++l)
    if ((act >> l & 1u) && !empty[ix[l]]) found |= 1u << l;
  return found;
}

inline unsigned walk_first(const EmptySpaceMap& m, const uint8_t* empty, const F o[3], const F d[3], const F inv_d[3],
                           F t_in, F t_out, unsigned live, F& t_first) {
  const F zero = fset(0.0f), inf = fset(__builtin_inff()), tiny = fset(1e-30f), neg_tiny = fset(-1e-30f);
  const F bF = fset(float(m.cell)), inv_b = fset(1.0f / float(m.cell));
  const I g_hi[3] = {iset(m.gx - 1), iset(m.gy - 1), iset(m.gz - 1)};
  const I izero = iset(0), ione = iset(1), gx = iset(m.gx), gy = iset(m.gy);
  I cell[3], stepv[3];
  F t_max[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    const F p = o[a] + d[a] * t_in;
    const I ce = imin(trunc_i(vmax(p * inv_b, zero)), g_hi[a]);
    cell[a] = ce;
    const M pos = tiny < d[a], neg = d[a] < neg_tiny;
    stepv[a] = sel(pos, ione, sel(neg, iset(-1), izero));
    const F edge = to_f(sel(pos, ce + ione, ce)) * bF;
    t_max[a] = sel(pos | neg, t_in + (edge - p) * inv_d[a], inf);
    const F delta = bF * inv_d[a];
    t_delta[a] = sel(pos, delta, sel(neg, zero - delta, inf));
  }
  F t = t_in;
  t_first = zero;
  M active = from_bits(live) & (t_in < t_out);
  unsigned found = 0;
  while (any(active)) {
    const unsigned hit = nonempty_lanes(empty, (cell[2] * gy + cell[1]) * gx + cell[0], bits(active));
    const M hm = from_bits(hit);
    t_first = sel(hm, t, t_first);
    found |= hit;
    active = andnot(hm, active);
    const M c01 = t_max[0] < t_max[1], c02 = t_max[0] < t_max[2], c12 = t_max[1] < t_max[2];
    const M a0 = c01 & c02, a1 = andnot(c01, c12);  // else axis 2
    const F tm = sel(a0, t_max[0], sel(a1, t_max[1], t_max[2]));
    t = sel(active, sel(t_out < tm, t_out, tm), t);
    const M masks[3] = {a0 & active, a1 & active, andnot(a0 | a1, active)};
    M out_of_grid = zero < zero;  // none
    for (int a = 0; a < 3; ++a) {
      cell[a] = sel(masks[a], cell[a] + stepv[a], cell[a]);
      t_max[a] = sel(masks[a], t_max[a] + t_delta[a], t_max[a]);
      out_of_grid = out_of_grid | andnot(izero <= cell[a], masks[a]) | andnot(cell[a] <= g_hi[a], masks[a]);
    }
    active = andnot(out_of_grid, active) & (t < t_out);
  }
  return found;
}

// Per lane: where the first non-empty macrocell is entered (t_first) and where the last one is
// left (t_last): forwards from the entry, then the reversed ray (s = -t) from the exit point,
// whose first non-empty cell is entered at -t_last. A ray so costs the empty cells in front of
// and behind its data, not a walk through all of it. A lane the backward walk misses (a cell
// touched at a single point) keeps the ray's exit: conservative.
inline unsigned ess_walk(const EmptySpaceMap& m, const uint8_t* empty, const PacketSetup& ps, unsigned live,
                         float t_lo, float t_hi, float* t_first_out, float* t_last_out) {
  const F zero = fset(0.0f), one = fset(1.0f);
  F o[3] = {fload(ps.ox), fload(ps.oy), fload(ps.oz)}, d[3] = {fload(ps.dx), fload(ps.dy), fload(ps.dz)}, inv[3];
  for (int a = 0; a < 3; ++a) inv[a] = one / d[a];  // inf for d = 0: those lanes never step
  // The part of the ray inside the box that the screen coverage leaves (t_lo, t_hi: all of it
  // without coverage).
  const F t_in = vmax(fload(ps.t0), fset(t_lo)), t_out = vmin(fload(ps.t_tail), fset(t_hi));
  F t_first, t_back;
  const unsigned found = walk_first(m, empty, o, d, inv, t_in, t_out, live, t_first);
  fstore(t_first_out, t_first);
  if (!found) {
    fstore(t_last_out, t_out);
    return 0;
  }
  for (int a = 0; a < 3; ++a) d[a] = zero - d[a], inv[a] = zero - inv[a];
  const unsigned back = walk_first(m, empty, o, d, inv, zero - t_out, zero - t_in, found, t_back);
  fstore(t_last_out, sel(from_bits(back), zero - t_back, t_out));
  return found;
}

// The ESS coverage range of the block holding the packet at (px0, py0): the union of the parts.
// Empty (lo > hi) when no non-empty cell reaches it.
inline void coverage_of(const KernelContext& c, int px0, int py0, float& lo, float& hi) {
  const float* e = c.coverage + size_t((py0 / kCoverageBlock) * c.coverage_w + px0 / kCoverageBlock) * 2;
  lo = e[0], hi = e[1];
  for (int p = 1; p < c.coverage_parts; ++p) {
    e += c.coverage_stride;
    lo = std::min(lo, e[0]), hi = std::max(hi, e[1]);
  }
}

// Whether the ESS coverage clears the packet's block: none of its rays meets a non-empty cell.
inline bool block_is_clear(const KernelContext& c, int px0, int py0) {
  if (!c.coverage) return false;
  float lo, hi;
  coverage_of(c, px0, py0, lo, hi);
  return !(lo <= hi);
}

// kernel.h's piece_range(), all lanes at once with the same float operations: the slab test
// against [lo, hi] (true where the ray meets the box).
inline M slab_v(const F o[3], const F d[3], const float lo[3], const float hi[3], F& t_in, F& t_out) {
  const F zero = fset(0.0f), one = fset(1.0f);
  t_in = zero, t_out = fset(__builtin_inff());
  M miss = zero < zero;
  for (int a = 0; a < 3; ++a) {
    const F lo_a = fset(lo[a]), hi_a = fset(hi[a]);
    const M flat = vabs(d[a]) < fset(1e-30f);
    const F inv = one / d[a];
    const F t1 = (lo_a - o[a]) * inv, t2 = (hi_a - o[a]) * inv;
    const M swap = t2 < t1;
    const F l = sel(swap, t2, t1), h = sel(swap, t1, t2);
    miss = miss | (flat & ((o[a] < lo_a) | (hi_a < o[a])));
    const F ni = sel(t_in < l, l, t_in), no = sel(h < t_out, h, t_out);
    t_in = sel(flat, t_in, ni), t_out = sel(flat, t_out, no);
  }
  return andnot(miss, t_in < t_out);
}

// The piece's samples of each lane (t0, k_full, tail, t_tail); false lanes have none.
inline M piece_range_v(const RayFrame& f, const F o[3], const F d[3], float step_s, F& t0, F& k_full, F& tail,
                       F& t_tail) {
  const F zero = fset(0.0f), one = fset(1.0f), step = fset(step_s);
  F g_in, g_out, o_in, o_out;
  const M hit = slab_v(o, d, f.whole_lo, f.whole_hi, g_in, g_out) & slab_v(o, d, f.own_lo, f.own_hi, o_in, o_out);
  const F steps = (g_out - g_in) / step;
  const F kf = round_down(steps);
  tail = steps - kf;
  tail = sel(tail < fset(1e-4f), zero, tail);
  const F k_lo = vmax(one, zero - round_down(zero - (o_in - g_in) / step));
  const F k_hi = vmin(kf, (zero - round_down(zero - (o_out - g_in) / step)) - one);
  const M owns_tail = (zero < tail) & (g_out >= o_in) & (g_out < o_out);
  const F n = vmax(zero, (k_hi - k_lo) + one);
  tail = sel(owns_tail, tail, zero);
  t0 = g_in + (k_lo - one) * step;
  k_full = n;
  t_tail = g_out;
  return hit & ((zero < n) | owns_tail);
}

// With ESS (empty != null) it also clips each lane to its first and last non-empty stretch (from
// the block's coverage range, or ess_walk within it): the kernel samples straight through
// between them (the segments in between are exactly zero, so the image is the scalar one).
template <bool Ortho>
void setup_packet(const KernelContext& c, const uint8_t* empty, int px0, int py0, const Tile& tile,
                  PacketSetup& ps) {
  const RayFrame& f = c.rays;
  const F zero = fset(0.0f), one = fset(1.0f);
  // Pixel coordinates from constant lane offsets: building them with scalar stores and one
  // vector load stalled on store forwarding.
  // With the pixel lattice, the camera pixel lat_x + lat_s (px0 + lane): integers, exact in
  // float, so the rays below are the full render's to the bit.
  const F ls = fset(float(c.lat_s));
  const F px = fset(float(c.lat_x + c.lat_s * px0)) + fload(kLaneDx.v) * ls;
  const F py = fset(float(c.lat_y + c.lat_s * py0)) + fload(kLaneDy.v) * ls;
  F o[3], d[3];
  if constexpr (Ortho) {
    for (int a = 0; a < 3; ++a) o[a] = (fset(f.a[a]) + px * fset(f.b[a])) + py * fset(f.c[a]), d[a] = fset(f.dir[a]);
  } else {
    F v[3];
    for (int a = 0; a < 3; ++a) v[a] = (fset(f.a[a]) + px * fset(f.b[a])) + py * fset(f.c[a]);
    const F inv_len = one / vsqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (int a = 0; a < 3; ++a) o[a] = fset(f.o[a]), d[a] = v[a] * inv_len * fset(f.inv_spacing[a]);
  }
  // The slab test against [0, n - 1].
  F t_in = zero, t_out = fset(__builtin_inff());
  M miss = zero < zero;  // none
  for (int a = 0; a < 3; ++a) {
    const F hi_a = fset(f.hi[a]);
    const M flat = vabs(d[a]) < fset(1e-30f);
    const F inv = one / d[a];
    const F t1 = (zero - o[a]) * inv, t2 = (hi_a - o[a]) * inv;
    const M swap = t2 < t1;
    const F lo = sel(swap, t2, t1), hi = sel(swap, t1, t2);
    miss = miss | (flat & ((o[a] < zero) | (hi_a < o[a])));
    const F ni = sel(t_in < lo, lo, t_in), no = sel(hi < t_out, hi, t_out);
    t_in = sel(flat, t_in, ni), t_out = sel(flat, t_out, no);
  }
  // Lanes outside the tile do not exist.
  unsigned inside = 0;
  for (int l = 0; l < W; ++l)
    inside |= (px0 + l % kPacketW < tile.x1 && py0 + l / kPacketW < tile.y1) ? 1u << l : 0u;
  M hit = andnot(miss, t_in < t_out);
  F k_full, tail, steps;
  if (f.piece) {
    F t_tail;
    hit = hit & piece_range_v(f, o, d, c.step, t_in, k_full, tail, t_tail);
    t_out = t_tail;
    steps = k_full + tail;
  } else {
    steps = (t_out - t_in) / fset(c.step);
    k_full = round_down(steps);
    // The partial last segment, dropped below 1e-4 of a step.
    tail = steps - k_full;
    tail = sel(tail < fset(1e-4f), zero, tail);
  }
  ps.live = bits(hit) & inside;
  const M live = from_bits(ps.live);
  fstore(ps.ox, o[0]), fstore(ps.oy, o[1]), fstore(ps.oz, o[2]);
  fstore(ps.dx, d[0]), fstore(ps.dy, d[1]), fstore(ps.dz, d[2]);
  fstore(ps.t0, t_in), fstore(ps.t_tail, t_out);
  fstore(ps.nominal, sel(live, steps, zero));
  fstore(ps.tail, tail);
  const I kfull = sel(live, trunc_i(k_full), iset(0));
  istore(ps.k_full, kfull);
  istore(ps.k0, iset(0));
  istore(ps.k1, sel(live, kfull, iset(-1)));
  if (!empty || !ps.live) return;
  // The ESS coverage bounds where this packet's rays can meet a non-empty macrocell: packets it
  // clears take no samples, the others sample (or walk, see coverage_walk) only that range of t.
  float t_lo = -__builtin_inff(), t_hi = __builtin_inff();
  if (c.coverage) {
    coverage_of(c, px0, py0, t_lo, t_hi);
    if (!(t_lo <= t_hi)) {
      ps.live = 0;
      return;
    }
  }
  F first, last;  // where each lane's data may start and end (t_in: where its ray enters the box)
  unsigned found_bits = ps.live;
  if (c.coverage && !c.coverage_walk) {
    // The block's range comes from the map's own cells: sample all of it. Walking each ray
    // would shorten some rays' stretches, but measured, the walk cost more than it saved.
    first = vmax(fset(t_lo), t_in), last = vmin(fset(t_hi), fload(ps.t_tail));
  } else {
    alignas(64) float t_first[W], t_last[W];
    found_bits = ess_walk(*c.ess, empty, ps, ps.live, t_lo, t_hi, t_first, t_last);
    first = fload(t_first), last = fload(t_last);
  }
  // add_span() for the first and the last non-empty stretch, all lanes at once:
  // k0 = max(floor((ta - t_in) / d) - 1, 0), k1 = min(ceil((tb - t_in) / d) + 1, k_full). A lane
  // whose stretch is empty keeps only the partial last segment when its start lies at or past
  // k_full, and is dead otherwise (as is a lane whose walk met no non-empty cell).
  const F step = fset(c.step);
  const I izero = iset(0), kf = iload(ps.k_full);
  I k0 = trunc_i(round_down((first - t_in) / step) - one);
  k0 = sel(k0 <= izero, izero, k0);
  const I k1 = imin(trunc_i((zero - round_down(zero - (last - t_in) / step)) + one), kf);
  const M no_span = k1 <= k0;
  const M tail_only = no_span & (kf <= k0) & (zero < fload(ps.tail));
  const M keep = andnot(andnot(tail_only, no_span), from_bits(ps.live & found_bits));
  ps.live = bits(keep);
  istore(ps.k0, sel(keep, sel(tail_only, kf, k0), izero));
  istore(ps.k1, sel(keep, sel(tail_only, kf, k1), iset(-1)));
}

// [SECTION] Packet loop

// The frame both packet loops share (run_tile, run_tile_shaded): the packets of a tile, the
// rays of one as vectors, its compositing state and the lanes of its partial last segment.

// Front-to-back compositing state of a packet's lanes (RayState on W lanes).
struct PacketAccum {
  F r = fset(0.0f), g = fset(0.0f), b = fset(0.0f), trans = fset(1.0f);
  void add(M m, F er, F eg, F eb, F ea) {
    r = sel(m, r + trans * er, r);
    g = sel(m, g + trans * eg, g);
    b = sel(m, b + trans * eb, b);
    trans = sel(m, trans * (fset(1.0f) - ea), trans);
  }
};

// A set-up packet's rays: origins, directions, t0 and sample range k0..kend per lane.
struct PacketRays {
  unsigned live;
  F ox, oy, oz, dx, dy, dz, t0;
  I k0, kend;
  explicit PacketRays(const PacketSetup& ps)
      : live(ps.live), ox(fload(ps.ox)), oy(fload(ps.oy)), oz(fload(ps.oz)), dx(fload(ps.dx)), dy(fload(ps.dy)),
        dz(fload(ps.dz)), t0(fload(ps.t0)), k0(iload(ps.k0)), kend(iload(ps.k1)) {}
  // The point at parameter t of each lane's ray.
  void at(F t, F& x, F& y, F& z) const { x = ox + t * dx, y = oy + t * dy, z = oz + t * dz; }
};

// trace_tail()'s lanes: live and not terminated, whose span reaches k_full, with a partial last
// segment.
inline M tail_lanes(const PacketSetup& ps, const PacketRays& ray, F trans, F ert) {
  const I k_full = iload(ps.k_full);
  return andnot(trans < ert, from_bits(ray.live) & (ray.kend <= k_full) & (k_full <= ray.kend) &
                                 (fset(0.0f) < fload(ps.tail)));
}

// Every packet of the tile: set up (not at all when the ESS coverage clears its block), its live
// lanes traced by trace(ps, ray, samples) -> PacketAccum, its pixels written (premultiplied
// colour, opacity 1 - translucency).
template <class Trace>
inline void for_each_packet(const KernelContext& c, const KernelTables& kt, const Tile& tile, float* out,
                            TileStats& stats, Trace&& trace) {
  PacketSetup ps;
  alignas(64) float res_r[W], res_g[W], res_b[W], res_t[W];
  uint64_t samples = 0;
  double nominal = 0;
  for (int py0 = tile.y0; py0 < tile.y1; py0 += kPacketH)
    for (int px0 = tile.x0; px0 < tile.x1; px0 += kPacketW) {
      if (!c.opts.nominal && block_is_clear(c, px0, py0)) ps.live = 0;  // no ray needs setting up
      else if (c.camera.ortho) setup_packet<true>(c, kt.empty, px0, py0, tile, ps);
      else setup_packet<false>(c, kt.empty, px0, py0, tile, ps);
      if (c.opts.nominal)
        for (int l = 0; l < W; ++l) nominal += ps.nominal[l];
      const PacketAccum acc = ps.live ? trace(ps, PacketRays(ps), samples) : PacketAccum{};
      fstore(res_r, acc.r), fstore(res_g, acc.g), fstore(res_b, acc.b), fstore(res_t, acc.trans);
      for (int l = 0; l < W; ++l) {
        const int px = px0 + l % kPacketW, py = py0 + l / kPacketW;
        if (px >= tile.x1 || py >= tile.y1) continue;
        float* p = out + (size_t(py) * size_t(c.out_w) + size_t(px)) * 4;
        p[0] = res_r[l], p[1] = res_g[l], p[2] = res_b[l], p[3] = 1.0f - res_t[l];
      }
    }
  stats.samples += samples;
  stats.nominal += nominal;
}

template <Method Mth, Store S>
void run_tile(const KernelContext& c, const KernelTables& kt, const Tile& tile, float* out, TileStats& stats) {
  const Consts k = make_consts(c);
  const F step = fset(c.step), ert = fset(c.ert), thr = fset(kt.threshold);
  const F zero = fset(0.0f);
  const I size2 = iset(kt.size - 2), vsize = iset(kt.size), ione = iset(1);
  // Only the redundant layouts (8x or 16x the plain bytes) gained from it when measured; for
  // plain volumes the four corner rows would need four prefetches per lane, which cost more.
  const bool prefetch = (S == Store::red8 || S == Store::red16) &&
                        uint64_t(c.nx) * uint64_t(c.ny) * uint64_t(c.nz) * kCellBytes<S> > kPrefetchBytes;

  for_each_packet(c, kt, tile, out, stats, [&](const PacketSetup& ps, const PacketRays& ray, uint64_t& samples) {
    const unsigned live = ray.live;
    PacketAccum acc;
    I kk = ray.k0;
    M act = from_bits(live);
    F s_prev = zero;
    auto sample_k = [&](I ki) {
      F t = ray.t0 + to_f(ki) * step;
      return sample_v<S>(k, ray.ox + t * ray.dx, ray.oy + t * ray.dy, ray.oz + t * ray.dz);
    };
    // Redundant volumes far larger than the caches: the gathers wait on memory, so touch
    // each lane's cell a few samples ahead (x86 has no prefetching gather).
    auto prefetch_ahead = [&](I ki) {
      const F t = ray.t0 + to_f(ki) * step;
      alignas(64) int ix[W];
      istore(ix, cell_index_v<S>(k, ray.ox + t * ray.dx, ray.oy + t * ray.dy, ray.oz + t * ray.dz));
      const char* base = static_cast<const char*>(k.data);
      // Every lane, without a test per lane: a finished lane's position is clamped into the
      // volume, so its prefetch is harmless, and the eight tests (mispredicted as lanes end)
      // cost more than it (the bonsai still 3-4% faster).
      for (int l = 0; l < W; ++l) __builtin_prefetch(base + size_t(ix[l]) * kCellBytes<S>);
    };
    s_prev = sample_k(kk);
    samples += unsigned(__builtin_popcount(live));
    SummedRead rp;  // the summed-table read of s_prev, when prev_read
    bool prev_read = false;
    // Software-pipelined by one sample: the gathers of sample k + 1 are issued before
    // segment k is classified and composited, so their latency overlaps that work (the
    // positions depend only on k; lanes past their end read clamped, unused positions).
    F s_next = sample_k(kk + ione);
    bool prefetch_now = false;
    for (;;) {
      kk = kk + ione;
      act = act & (kk <= ray.kend);
      if (!any(act)) break;
      // Every other sample: at d <= 1 a lane's cell (and cache line) mostly changes every
      // few samples, and half the prefetches made the large scene 4% faster.
      prefetch_now = !prefetch_now;
      if (prefetch && prefetch_now) prefetch_ahead(kk + iset(kPrefetchAhead));
      const F s = s_next;
      s_next = sample_k(kk + ione);
      samples += unsigned(__builtin_popcount(bits(act)));
      if constexpr (Mth == Method::standard) {
        const M m = act & (s >= thr);
        if (any(m)) {
          F e[4];
          table_lerp_v(kt.point, size2, s, e);
          acc.add(m, e[0], e[1], e[2], e[3]);
        }
      } else {
        const F smax = vmax(s_prev, s), smin = vmin(s_prev, s);
        const M m = act & (smax >= thr);
        if (any(m)) {
          if constexpr (Mth == Method::preint_full) {
            // full_lookup(): front = previous sample (rows), back = current (columns).
            F e[4];
            full_lerp_v(kt.full, full_cell_v(s_prev, s, size2, vsize), kt.size, e);
            acc.add(m, e[0], e[1], e[2], e[3]);
          } else {
            if (!prev_read) summed_read_v(kt.summed, size2, s_prev, rp);
            SummedRead rc;
            summed_read_v(kt.summed, size2, s, rc);
            F e[4];
            preint_pair_v(rp, rc, s_prev, s, size2, e);
            rp = rc, prev_read = true;
            acc.add(m, e[0], e[1], e[2], segment_alpha_v<Mth>(e[3]));
          }
        } else {
          prev_read = false;  // the table work was skipped: s has no read to carry
        }
      }
      s_prev = sel(act, s, s_prev);
      act = andnot(acc.trans < ert, act);
    }
    {
      // trace_tail(): the partial last segment (fraction `tail` of a step, ending at the exit
      // point) of the lanes whose span reaches k_full and that are not terminated.
      const F tail = fload(ps.tail);
      const M tm = tail_lanes(ps, ray, acc.trans, ert);
      if (any(tm)) {
        const F tt = fload(ps.t_tail);
        const F s = sample_v<S>(k, ray.ox + tt * ray.dx, ray.oy + tt * ray.dy, ray.oz + tt * ray.dz);
        samples += unsigned(__builtin_popcount(bits(tm)));
        if constexpr (Mth == Method::standard) {
          const M m = tm & (s >= thr);
          if (any(m)) {
            F ct[4];
            table_lerp_v(kt.color_tau, size2, s, ct);
            const F alpha = one_minus_exp_neg_v(ct[3] * tail);
            acc.add(m, ct[0] * alpha, ct[1] * alpha, ct[2] * alpha, alpha);
          }
        } else {
          const F smax = vmax(s_prev, s);
          const M m = tm & (smax >= thr);
          if (any(m)) {
            SummedRead rs_prev, rs;
            summed_read_v(kt.summed, size2, s_prev, rs_prev);
            summed_read_v(kt.summed, size2, s, rs);
            F e[4];
            preint_pair_v(rs_prev, rs, s_prev, s, size2, e);
            acc.add(m, e[0] * tail, e[1] * tail, e[2] * tail, segment_alpha_v<Mth>(e[3] * tail));
          }
        }
      }
    }
    return acc;
  });
}

template <Method Mth>
void run_tile_store(const KernelContext& c, const KernelTables& kt, const Tile& t, float* out, TileStats& st) {
  if (c.red8) run_tile<Mth, Store::red8>(c, kt, t, out, st);
  else if (c.red16) run_tile<Mth, Store::red16>(c, kt, t, out, st);
  else if (c.data8) run_tile<Mth, Store::plain8>(c, kt, t, out, st);
  else run_tile<Mth, Store::plain16>(c, kt, t, out, st);
}

#include "kernel_shaded-inl.h"

}  // namespace

// [SECTION] Tile entry and dispatch

void tile(const KernelContext& c, const Tile& t, float* out, TileStats& st) {
  const KernelTables kt = simd::kernel_tables(c);
  const bool tables_ok = c.opts.method == Method::standard ? kt.point != nullptr && kt.color_tau != nullptr
                         : c.opts.method == Method::preint_full ? kt.full != nullptr && kt.summed != nullptr
                                                               : kt.summed != nullptr;
  // Shaded frames need, for the pre-integrated methods, the moment table, and with gradient
  // opacity over precomputed gradients, their magnitudes.
  const bool shade_ok = !c.shade || ((c.opts.method == Method::standard || kt.moment) &&
                                     (!c.light.go || c.gmag16 || !(c.shaded8 || c.shaded16)));
  if (!tables_ok || kt.size < 2 || !simd::indices_fit(c) || !shade_ok) {
    tile_scalar(c, t, out, st);
    return;
  }
  if (c.shade) {
    switch (c.opts.method) {
      case Method::standard: run_tile_shaded_store<Method::standard>(c, kt, t, out, st); break;
      case Method::preint: run_tile_shaded_store<Method::preint>(c, kt, t, out, st); break;
      case Method::preint_simple: run_tile_shaded_store<Method::preint_simple>(c, kt, t, out, st); break;
      case Method::preint_exact: run_tile_shaded_store<Method::preint_exact>(c, kt, t, out, st); break;
      case Method::preint_full: run_tile_shaded_store<Method::preint_full>(c, kt, t, out, st); break;
      default: tile_scalar(c, t, out, st); break;
    }
    return;
  }
  switch (c.opts.method) {
    case Method::standard: run_tile_store<Method::standard>(c, kt, t, out, st); break;
    case Method::preint: run_tile_store<Method::preint>(c, kt, t, out, st); break;
    case Method::preint_simple: run_tile_store<Method::preint_simple>(c, kt, t, out, st); break;
    case Method::preint_exact: run_tile_store<Method::preint_exact>(c, kt, t, out, st); break;
    case Method::preint_full: run_tile_store<Method::preint_full>(c, kt, t, out, st); break;
    default: tile_scalar(c, t, out, st); break;  // reference never reaches a SIMD kernel
  }
}
