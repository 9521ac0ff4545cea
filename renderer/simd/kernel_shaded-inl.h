// The shaded packet loop of the SIMD kernels: kernel_shading.h's scalar reference on W lanes,
// the same float operations in the same order (bit-identical, like the unshaded loop).
// Included by kernel_impl-inl.h inside its anonymous namespace, after the unshaded loop, so it
// shares the packet set-up, the ESS clipping and the table helpers. No include guard on purpose.
//
// [SECTION] Sampling with gradients (the shading layout: value + gradient per voxel)
// [SECTION] The light model (lighting.h light_sample, pow01)
// [SECTION] Shaded packet loop

// [SECTION] Sampling with gradients

// Where a sample's gradient comes from: PreparedVolume::shaded8 / shaded16, or (cell) the
// analytic gradient of the trilinear cell of the plain or redundant samples (the low-memory
// fallback; its layout is a run-time choice inside the noinline sampler, one branch per sample).
enum class GStore { g8, g16, cell };

// A sample: its value and what its gradient is interpolated from. 8-bit: the 8 corner words,
// the gradient left to grad_v() (lit samples only: most samples are never lit, and the
// gradient's decoding and 21 lerps are half a sample's work); 16-bit: the gradient itself;
// cell: the 8 corner values, the gradient left to grad_v() too. Then, when a classified
// segment needs them, its lighting and gradient opacity's factor f.
struct LitV {
  F s, g[3];
  I w[8];
  F cv[8];  // cell: the corner values
  F fx, fy, fz;
  I base;  // precomputed gradients: the cell's first voxel (gradient opacity's magnitudes)
  F D = fset(0.0f), S = fset(0.0f);  // set by light_v() only when a classified segment needs them
  F m = fset(0.0f);                  // |g|, set with them (interpolated segment lighting)
  F f = fset(1.0f);                  // set by go_v() only with gradient opacity
};

inline F trilerp_v(const F c[8], F fx, F fy, F fz) {
  const F c00 = lerpv(c[0], c[1], fx), c10 = lerpv(c[2], c[3], fx);
  const F c01 = lerpv(c[4], c[5], fx), c11 = lerpv(c[6], c[7], fx);
  const F c0 = lerpv(c00, c10, fy), c1 = lerpv(c01, c11, fy);
  return lerpv(c0, c1, fz);
}

// The frame's constants of the gradients and gradient opacity (KernelContext's shading fields).
struct ShadeConsts {
  Store cell_store = Store::plain8;  // cell: the samples' layout
  F grad_scale[3];                   // voxel -> world units (1 / spacing), every gradient
  F value_scale;                     // cell: data units per stored unit
  const uint16_t* gmag = nullptr;    // precomputed: the magnitudes (PreparedVolume::gradient_magnitude16)
  F gmag_scale, go_lo, go_inv;
};

inline ShadeConsts make_shade_consts(const KernelContext& c) {
  ShadeConsts s;
  s.cell_store = c.red8 ? Store::red8 : c.red16 ? Store::red16 : c.data8 ? Store::plain8 : Store::plain16;
  for (int a = 0; a < 3; ++a) s.grad_scale[a] = fset(c.grad_scale[a]);
  s.value_scale = fset(c.value_scale);
  s.gmag = c.gmag16;
  s.gmag_scale = fset(c.gmag_scale), s.go_lo = fset(c.light.go_lo), s.go_inv = fset(c.light.go_inv);
  return s;
}

template <Store St>
inline void cell_corners_v(const Consts& k, I ix, I iy, I iz, F v[8]) {
  I q[8];
  corners_v<St>(k, ix, iy, iz, q);
  for (int c = 0; c < 8; ++c) v[c] = to_f(q[c]);
}

template <GStore S>
__attribute__((noinline)) void sample_grad_v(const Consts& k, const ShadeConsts& sk, F x, F y, F z, LitV& o) {
  I ix, iy, iz;
  F fx, fy, fz;
  cell_pos_v(k, x, y, z, ix, iy, iz, fx, fy, fz);
  o.fx = fx, o.fy = fy, o.fz = fz;
  F v[8];
  if constexpr (S == GStore::cell) {
    switch (sk.cell_store) {
      case Store::plain8: cell_corners_v<Store::plain8>(k, ix, iy, iz, o.cv); break;
      case Store::plain16: cell_corners_v<Store::plain16>(k, ix, iy, iz, o.cv); break;
      case Store::red8: cell_corners_v<Store::red8>(k, ix, iy, iz, o.cv); break;
      case Store::red16: cell_corners_v<Store::red16>(k, ix, iy, iz, o.cv); break;
    }
    // kernel_shading.h clamps every cell sample into the table (the identity map's skip holds
    // for it too: a trilinear value lies between its corners).
    const F sv = trilerp_v(o.cv, fx, fy, fz);
    o.s = k.identity ? sv : vmin(vmax(sv * k.scale + k.offset, fset(0.0f)), k.top);
    return;
  }
  const I base = (iz * k.ny + iy) * k.nx + ix;
  o.base = base;
  // The lanes' voxel indices are stored once and every corner row read at a fixed offset from
  // them (a gather per row extracted the same indices once per row: 32 extractions a sample
  // where 8 do; Table 1 shaded 11% faster per frame).
  alignas(64) int lane[W];
  store_lanes(lane, base);
  const size_t sy = size_t(k.sy_s), sz = size_t(k.sz_s);
  if constexpr (S == GStore::g8) {
    // The corners (x, x + 1) of each of the four rows as one 64-bit load per lane: half the
    // gathered elements of a 32-bit gather per corner.
    const uint32_t* p = static_cast<const uint32_t*>(k.data);
    const size_t rows[4] = {0, sy, sz, sz + sy};
    for (int r = 0; r < 4; ++r) pairs32_at(p + rows[r], lane, o.w[2 * r], o.w[2 * r + 1]);
    for (int c = 0; c < 8; ++c) v[c] = to_f(o.w[c] & iset(0xFF));
  } else {
    const uint64_t* p = static_cast<const uint64_t*>(k.data);
    const size_t corner[8] = {0, 1, sy, sy + 1, sz, sz + 1, sz + sy, sz + sy + 1};
    F q[3][8];
    for (int c = 0; c < 8; ++c) {
      const I mask = iset(0xFFFF);
      I lo, hi;
      load64_at<8>(p + corner[c], lane, lo, hi);
      v[c] = to_f(lo & mask);
      q[0][c] = to_f(sra<16>(lo));
      q[1][c] = to_f(sra<16>(sll<16>(hi)));
      q[2][c] = to_f(sra<16>(hi));
    }
    for (int a = 0; a < 3; ++a) o.g[a] = trilerp_v(q[a], fx, fy, fz) * sk.grad_scale[a];  // voxel -> world
  }
  const F sv = trilerp_v(v, fx, fy, fz);
  o.s = k.identity ? sv : vmin(vmax(sv * k.scale + k.offset, fset(0.0f)), k.top);
}

// The gradient of an 8-bit sample from its corner words: the gradient's x, y, z as snorm8 in
// bytes 1-3, each sign-extended by moving it to the top byte and shifting it back arithmetically.
// Cell: kernel_shading.h's cell gradient, per axis the corner differences along it interpolated
// over the other two fractions, in world units.
template <GStore S>
inline void grad_v(const ShadeConsts& sk, LitV& o) {
  if constexpr (S == GStore::g8) {
    F q[3][8];
    for (int c = 0; c < 8; ++c) {
      q[0][c] = to_f(sra<24>(sll<16>(o.w[c])));
      q[1][c] = to_f(sra<24>(sll<8>(o.w[c])));
      q[2][c] = to_f(sra<24>(o.w[c]));
    }
    for (int a = 0; a < 3; ++a) o.g[a] = trilerp_v(q[a], o.fx, o.fy, o.fz) * sk.grad_scale[a];  // voxel -> world
  } else if constexpr (S == GStore::cell) {
    const F* v = o.cv;
    const F dx[4] = {v[1] - v[0], v[3] - v[2], v[5] - v[4], v[7] - v[6]};
    const F dy[4] = {v[2] - v[0], v[3] - v[1], v[6] - v[4], v[7] - v[5]};
    const F dz[4] = {v[4] - v[0], v[5] - v[1], v[6] - v[2], v[7] - v[3]};
    o.g[0] = lerpv(lerpv(dx[0], dx[1], o.fy), lerpv(dx[2], dx[3], o.fy), o.fz) * sk.grad_scale[0];
    o.g[1] = lerpv(lerpv(dy[0], dy[1], o.fx), lerpv(dy[2], dy[3], o.fx), o.fz) * sk.grad_scale[1];
    o.g[2] = lerpv(lerpv(dz[0], dz[1], o.fx), lerpv(dz[2], dz[3], o.fx), o.fy) * sk.grad_scale[2];
  }
}

// Gradient opacity's factor of a sample (lighting.h gradient_opacity_factor): the magnitude
// interpolated from the precomputed ones (four gathers of corner pairs, as the plain 16-bit
// samples), or the cell gradient's own (grad_v() first).
template <GStore S>
inline void go_v(const Consts& k, const ShadeConsts& sk, LitV& o) {
  F mag;
  if constexpr (S == GStore::cell) {
    mag = vsqrt((o.g[0] * o.g[0] + o.g[1] * o.g[1]) + o.g[2] * o.g[2]) * sk.value_scale;
  } else {
    const I rows[4] = {o.base, o.base + k.sy, o.base + k.sz, o.base + k.sz + k.sy};
    const I mask = iset(0xFFFF);
    F m[8];
    for (int r = 0; r < 4; ++r) {
      const I g = gather32<2>(sk.gmag, rows[r]);
      m[2 * r] = to_f(g & mask), m[2 * r + 1] = to_f(srl<16>(g));
    }
    mag = trilerp_v(m, o.fx, o.fy, o.fz) * sk.gmag_scale;
  }
  o.f = vmin(vmax((mag - sk.go_lo) * sk.go_inv, fset(0.0f)), fset(1.0f));
}

// [SECTION] The light model

struct LightV {
  F l[3], h[3], ka, kd, ks, p;
  int p_int;
};

inline LightV make_light_v(const LightSetup& L) {
  LightV v;
  for (int a = 0; a < 3; ++a) v.l[a] = fset(L.l[a]), v.h[a] = fset(L.h[a]);
  v.ka = fset(L.ka), v.kd = fset(L.kd), v.ks = fset(L.ks), v.p = fset(L.p);
  v.p_int = L.p_int;
  return v;
}

// lighting.h exp2_neg().
inline F exp2_neg_v(F y) {
  y = vmax(y, fset(-126.0f));
  const F n = round_near(y);
  const F r = (y - n) * fset(0.693147180559945f);
  return exp_poly6_v(r) * as_f(shl23(trunc_i(n) + iset(127)));
}

// lighting.h log2_pos().
inline F log2_pos_v(F x) {
  const I b = as_i(x);
  I e = (srl<23>(b) & iset(0xFF)) + iset(-127);
  F m = as_f((b & iset(0x7FFFFF)) + iset(0x3F800000));
  const M big = m >= fset(1.41421356f);
  m = sel(big, m * fset(0.5f), m);
  e = sel(big, e + iset(1), e);
  const F one = fset(1.0f);
  const F t = (m - one) / (m + one), t2 = t * t;
  F s = fset(1.0f / 9.0f);
  s = s * t2 + fset(1.0f / 7.0f);
  s = s * t2 + fset(1.0f / 5.0f);
  s = s * t2 + fset(1.0f / 3.0f);
  s = s * t2 + one;
  return to_f(e) + fset(2.0f * 1.44269504088896341f) * (t * s);
}

// lighting.h pow_int().
inline F pow_int_v(F x, int p) {
  F r = fset(1.0f), b = x;
  for (;;) {
    if (p & 1) r = r * b;
    p >>= 1;
    if (!p) return r;
    b = b * b;
  }
}

// lighting.h light_sample().
inline void light_v(const LightV& L, const F g[3], F& D, F& S, F* mag = nullptr) {
  const F one = fset(1.0f);
  const F g2 = (g[0] * g[0] + g[1] * g[1]) + g[2] * g[2];
  const M has = fset(kMinGradient2) < g2;
  const F inv = one / vsqrt(g2);
  if (mag) *mag = sel(has, g2 * inv, fset(0.0f));
  const F nl = vabs(((g[0] * L.l[0] + g[1] * L.l[1]) + g[2] * L.l[2]) * inv);
  const F nh = vmin(vabs(((g[0] * L.h[0] + g[1] * L.h[1]) + g[2] * L.h[2]) * inv), one);
  D = sel(has, L.ka + L.kd * nl, L.ka);
  // pow01(): exactly 0 below the smallest normal float.
  const F pw = L.p_int ? pow_int_v(nh, L.p_int)
                       : sel(nh < fset(1.17549435e-38f), fset(0.0f), exp2_neg_v(L.p * log2_pos_v(nh)));
  S = sel(has, L.ks * pw, fset(0.0f));
}

// lighting.h scale_alpha(): 1 - (1 - alpha)^f, 0 where f <= 0, 1 where 1 - alpha is below the
// smallest normal float.
inline F scale_alpha_v(F alpha, F f) {
  const F one = fset(1.0f), zero = fset(0.0f);
  const F t = one - alpha;
  const F a = sel(t < fset(1.17549435e-38f), one, one - exp2_neg_v(f * log2_pos_v(t)));
  return sel(zero < f, a, zero);
}

// kernel_shading.h scale_segment(): the extinction of a self-attenuated segment {e, alpha}
// scaled by fo, the colour keeping its ratio to the opacity.
inline void scale_segment_v(F& r, F& g, F& b, F& alpha, F fo) {
  const F zero = fset(0.0f);
  const F a = scale_alpha_v(alpha, fo);
  const F k = sel(zero < alpha, a / alpha, zero);
  r = r * k, g = g * k, b = b * k, alpha = a;
}

// [SECTION] Shaded packet loop

// kernel_shading.h magnitude_ratio(): the interpolated lighting's r of a segment (total weight
// a, back weight ab, end magnitudes gf, gb).
inline F magnitude_ratio_v(F a, F ab, F gf, F gb) {
  const F zero = fset(0.0f);
  const F den = (a - ab) * gf + ab * gb;
  return sel((zero < den) & (zero < vmin(gf, gb)), a * gb / den, fset(1.0f));
}

// classify_segment_shaded() of a pre-integrated segment from its unlit average e = A (eq. 1/2,
// from preint_pair_v) and alpha: the lit colour, frac = the segment's fraction of a step
// (nullptr: 1, no multiplication, as x * 1 = x); gm = the ends' |g| (interpolated), nullptr for
// the constant lighting.
inline void lit_preint_v(const F A[4], const F mf[4], const F mb[4], F sf, F sb, F alpha, F Df, F Db, F Sf, F Sb,
                         const F* frac, const F* gm, F out[3]) {
  const F zero = fset(0.0f), half = fset(0.5f);
  const F delta = sb - sf;
  const M small = vabs(delta) < fset(kMinMomentDelta);
  const F inv = fset(1.0f) / delta;
  F B[4];
  for (int ch = 0; ch < 4; ++ch) {
    const F b = vmin(vmax(((mb[ch] - mf[ch]) * inv - sf * A[ch]) * inv, zero), A[ch]);
    B[ch] = sel(small, A[ch] * half, b);
  }
  if (gm) {
    const F r = magnitude_ratio_v(A[3], B[3], gm[0], gm[1]);
    for (int ch = 0; ch < 4; ++ch) B[ch] = vmin(B[ch] * r, A[ch]);
  }
  const F w = sel(zero < A[3], B[3] / A[3], half);
  const F spec = alpha * (Sf + w * (Sb - Sf));
  for (int ch = 0; ch < 3; ++ch) {
    F c = (A[ch] - B[ch]) * Df + B[ch] * Db;
    if (frac) c = c * *frac;
    out[ch] = c + spec;
  }
}

template <Method Mth, GStore S>
void run_tile_shaded(const KernelContext& c, const KernelTables& kt, const Tile& tile, float* out, TileStats& stats) {
  Consts k = make_consts(c);
  if constexpr (S == GStore::g8) k.data = c.shaded8;
  else if constexpr (S == GStore::g16) k.data = c.shaded16;
  const ShadeConsts sk = make_shade_consts(c);
  const LightV L = make_light_v(c.light);
  const bool constant = c.opts.shading.segments == SegmentLighting::constant;
  const bool go = c.light.go;
  const F step = fset(c.step), ert = fset(c.ert), thr = fset(kt.threshold);
  const F half = fset(0.5f);
  const I size2 = iset(kt.size - 2), vsize = iset(kt.size), ione = iset(1);
  for_each_packet(c, kt, tile, out, stats, [&](const PacketSetup& ps, const PacketRays& ray, uint64_t& samples) {
    const unsigned live = ray.live;
    PacketAccum acc;
    I kk = ray.k0;
    M act = from_bits(live);
    // Samples get their gradient (grad_v), gradient opacity's factor (go_v) and their
    // lighting (light_v) only when a segment they end is classified: most samples of a frame
    // lie in segments the threshold skips.
    auto sample_at = [&](F x, F y, F z, LitV& o) { sample_grad_v<S>(k, sk, x, y, z, o); };
    auto sample_k = [&](I ki, LitV& o) {
      const F t = ray.t0 + to_f(ki) * step;
      sample_at(ray.ox + t * ray.dx, ray.oy + t * ray.dy, ray.oz + t * ray.dz, o);
    };
    auto ready = [&](LitV& o) {  // gradient and gradient opacity
      grad_v<S>(sk, o);
      if (go) go_v<S>(k, sk, o);
    };
    auto light = [&](LitV& o) {
      ready(o);
      light_v(L, o.g, o.D, o.S, &o.m);
    };
    // The segment's end lighting: per sample (interpolated; f is lit unless f_done, b is
    // lit here), or from the gradient sum (f has its gradient when f_done).
    auto ends = [&](LitV& f, bool f_done, LitV& b, F& Df, F& Db, F& Sf, F& Sb) {
      if (constant) {
        if (!f_done) ready(f);
        ready(b);
        const F g[3] = {f.g[0] + b.g[0], f.g[1] + b.g[1], f.g[2] + b.g[2]};
        light_v(L, g, Df, Sf);
        Db = Df, Sb = Sf;
      } else {
        if (!f_done) light(f);
        light(b);
        Df = f.D, Db = b.D, Sf = f.S, Sb = b.S;
      }
    };
    // A self-attenuated segment {r, g, b, a} (a point sample, preint-full's table), with
    // gradient opacity's extinction scale fo when it is on.
    auto add_scaled = [&](M m, F r, F g, F b, F a, F fo) {
      if (go) scale_segment_v(r, g, b, a, fo);
      acc.add(m, r, g, b, a);
    };
    // Three samples in rotation (previous, current, next), never copied: a sample is a
    // dozen vectors.
    LitV buf[3];
    LitV *pp = &buf[0], *pc = &buf[1], *pn = &buf[2];
    sample_k(kk, *pc);
    samples += unsigned(__builtin_popcount(live));
    SummedRead rp;  // summed-table read of prev.s, when prev_read
    F mp[4];        // its moment-table read
    bool prev_read = false;
    bool prev_done = false;  // prev has its gradient (and, interpolated, its lighting)
    sample_k(kk + ione, *pn);  // pipelined by one sample, as the unshaded loop
    for (;;) {
      kk = kk + ione;
      act = act & (kk <= ray.kend);
      if (!any(act)) break;
      LitV* const spent = pp;
      pp = pc, pc = pn, pn = spent;  // the active lanes' previous sample is the last current one
      LitV &prev = *pp, &cur = *pc;
      sample_k(kk + ione, *pn);
      samples += unsigned(__builtin_popcount(bits(act)));
      const F s = cur.s;
      if constexpr (Mth == Method::standard) {
        const M m = act & (s >= thr);
        if (any(m)) {
          light(cur);
          F e[4];
          table_lerp_v(kt.point, size2, s, e);
          add_scaled(m, e[0] * cur.D + e[3] * cur.S, e[1] * cur.D + e[3] * cur.S, e[2] * cur.D + e[3] * cur.S, e[3],
                     cur.f);
        }
      } else {
        const F smax = vmax(prev.s, s);
        const M m = act & (smax >= thr);
        if (any(m)) {
          F Df, Db, Sf, Sb;
          ends(prev, prev_done, cur, Df, Db, Sf, Sb);
          prev_done = true;
          // Gradient opacity: the mean of both ends' factors (exactly 1 when it is off).
          const F fo = (prev.f + cur.f) * half;
          if constexpr (Mth == Method::preint_full) {
            const FullCell cell = full_cell_v(prev.s, s, size2, vsize);
            F e[4];
            if (kt.full_back) {
              F kb[4];
              if (kt.full_lit) full_lit_lerp_v(kt.full_lit, cell, kt.size, e, kb);
              else full_lerp_v(kt.full, cell, kt.size, e), full_lerp_v(kt.full_back, cell, kt.size, kb);
              if (!constant) {  // kernel_shading.h: the back weights times r
                const F r = magnitude_ratio_v(e[3], kb[3], prev.m, cur.m);
                for (int ch = 0; ch < 4; ++ch) kb[ch] = vmin(kb[ch] * r, e[ch]);
              }
              const F spec = Sf * (e[3] - kb[3]) + Sb * kb[3];
              add_scaled(m, (e[0] - kb[0]) * Df + kb[0] * Db + spec, (e[1] - kb[1]) * Df + kb[1] * Db + spec,
                         (e[2] - kb[2]) * Df + kb[2] * Db + spec, e[3], fo);
            } else {
              full_lerp_v(kt.full, cell, kt.size, e);
              const F D = (Df + Db) * half, Sm = (Sf + Sb) * half;
              add_scaled(m, e[0] * D + e[3] * Sm, e[1] * D + e[3] * Sm, e[2] * D + e[3] * Sm, e[3], fo);
            }
          } else {
            if (!prev_read) {
              summed_read_v(kt.summed, size2, prev.s, rp);
              table_lerp_v(kt.moment, size2, prev.s, mp);
            }
            SummedRead rc;
            F mc[4];
            summed_read_v(kt.summed, size2, s, rc);
            table_lerp_v(kt.moment, size2, s, mc);
            F A[4];
            preint_pair_v(rp, rc, prev.s, s, size2, A);
            // Gradient opacity scales A's extinction and colour by fo (kernel_shading.h).
            const F alpha = segment_alpha_v<Mth>(go ? A[3] * fo : A[3]);
            F o[3];
            const F gm[2] = {prev.m, cur.m};
            lit_preint_v(A, mp, mc, prev.s, s, alpha, Df, Db, Sf, Sb, go ? &fo : nullptr, constant ? nullptr : gm, o);
            rp = rc, prev_read = true;
            for (int ch = 0; ch < 4; ++ch) mp[ch] = mc[ch];
            acc.add(m, o[0], o[1], o[2], alpha);
          }
        } else {
          prev_read = false, prev_done = false;
        }
      }
      act = andnot(acc.trans < ert, act);
    }
    {
      // trace_tail_shaded().
      const F tail = fload(ps.tail);
      const M tm = tail_lanes(ps, ray, acc.trans, ert);
      if (any(tm)) {
        const F tt = fload(ps.t_tail);
        LitV b, prev;
        sample_at(ray.ox + tt * ray.dx, ray.oy + tt * ray.dy, ray.oz + tt * ray.dz, b);
        // The segment's front, the lanes' last sample k_full (= kend): sampled again, since
        // the loop's rotation reused its buffer once the lane stopped.
        if constexpr (Mth != Method::standard) sample_k(ray.kend, prev);
        samples += unsigned(__builtin_popcount(bits(tm)));
        if constexpr (Mth == Method::standard) {
          const M m = tm & (b.s >= thr);
          if (any(m)) {
            light(b);
            F ct[4];
            table_lerp_v(kt.color_tau, size2, b.s, ct);
            const F alpha = one_minus_exp_neg_v(ct[3] * tail);
            const F er = ct[0] * alpha, eg = ct[1] * alpha, eb = ct[2] * alpha;
            add_scaled(m, er * b.D + alpha * b.S, eg * b.D + alpha * b.S, eb * b.D + alpha * b.S, alpha, b.f);
          }
        } else {
          const M m = tm & (vmax(prev.s, b.s) >= thr);
          if (any(m)) {
            SummedRead r0, r1;
            summed_read_v(kt.summed, size2, prev.s, r0);
            summed_read_v(kt.summed, size2, b.s, r1);
            F m0[4], m1[4], A[4];
            table_lerp_v(kt.moment, size2, prev.s, m0);
            table_lerp_v(kt.moment, size2, b.s, m1);
            preint_pair_v(r0, r1, prev.s, b.s, size2, A);
            F Df, Db, Sf, Sb;
            ends(prev, false, b, Df, Db, Sf, Sb);  // prev's lanes may have stopped before its lighting
            // frac = tail, times gradient opacity's fo: kernel_shading.h's (A.a frac) fo.
            const F scale = go ? tail * ((prev.f + b.f) * half) : tail;
            const F alpha = segment_alpha_v<Mth>(go ? (A[3] * tail) * ((prev.f + b.f) * half) : A[3] * tail);
            F o[3];
            const F gm[2] = {prev.m, b.m};
            lit_preint_v(A, m0, m1, prev.s, b.s, alpha, Df, Db, Sf, Sb, &scale, constant ? nullptr : gm, o);
            acc.add(m, o[0], o[1], o[2], alpha);
          }
        }
      }
    }
    return acc;
  });
}

template <Method Mth>
void run_tile_shaded_store(const KernelContext& c, const KernelTables& kt, const Tile& t, float* out, TileStats& st) {
  if (c.shaded8) run_tile_shaded<Mth, GStore::g8>(c, kt, t, out, st);
  else if (c.shaded16) run_tile_shaded<Mth, GStore::g16>(c, kt, t, out, st);
  else run_tile_shaded<Mth, GStore::cell>(c, kt, t, out, st);  // the cell-gradient fallback
}
