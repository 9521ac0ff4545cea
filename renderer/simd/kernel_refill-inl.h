// Lane refill: the unshaded packet loop with persistent lanes over a tile's queue of rays.
// Included by kernel_impl-inl.h inside its anonymous namespace (after setup_packet and the table
// helpers). No include guard on purpose.
//
// run_tile() runs each packet until its longest ray ends, so a lane whose ray was clipped short
// by the ESS (or ended by early ray termination) idles. Here every packet of the tile is set up
// first (setup_packet, unchanged) and its live rays go to a queue; W lanes then take rays from
// it, and a lane whose ray ends takes the next one at the next sample, so the loop runs for the
// tile's total samples over W plus one ray's drain at the end. A ray's arithmetic is unchanged
// (the same positions t0 + k d, the same reads, the same compositing order), only the lane and
// the iteration that compute it, so every pixel is run_tile's and the scalar loop's to the bit.
// The partial last segments are parked and done W at a time (one sample_v for W rays, as
// run_tile does per packet).

inline constexpr int kQueueMax = kTileSize * kTileSize;

// The tile's live rays, in packet order (neighbouring pixels stay together in the lanes).
struct RayQueue {
  alignas(64) float ox[kQueueMax], oy[kQueueMax], oz[kQueueMax], dx[kQueueMax], dy[kQueueMax], dz[kQueueMax];
  alignas(64) float t0[kQueueMax], t_tail[kQueueMax], tail[kQueueMax];  // tail 0: no partial segment
  alignas(64) int k0[kQueueMax], k1[kQueueMax], pix[kQueueMax];          // pix: pixel index in `out`
  int n = 0;
};

// The ray each lane holds (vectors reload from here after a refill).
struct LaneRays {
  alignas(64) float ox[W], oy[W], oz[W], dx[W], dy[W], dz[W], t0[W];
  alignas(64) int k[W], kend[W], id[W];
};

inline void take_ray(LaneRays& ln, int l, const RayQueue& q, int r) {
  ln.ox[l] = q.ox[r], ln.oy[l] = q.oy[r], ln.oz[l] = q.oz[r];
  ln.dx[l] = q.dx[r], ln.dy[l] = q.dy[r], ln.dz[l] = q.dz[r];
  ln.t0[l] = q.t0[r], ln.k[l] = q.k0[r], ln.kend[l] = q.k1[r], ln.id[l] = r;
}

// Rays whose regular samples are done and that still owe their partial last segment.
struct Parked {
  alignas(64) float r[W], g[W], b[W], trans[W], s_prev[W];
  int id[W];
  int n = 0;
};

inline void write_pixel(float* out, int pix, float r, float g, float b, float trans) {
  float* p = out + size_t(pix) * 4;
  p[0] = r, p[1] = g, p[2] = b, p[3] = 1.0f - trans;
}

// trace_tail() of run_tile for the parked rays, W at a time.
template <Method Mth, Store S>
void flush_parked(const Consts& k, const KernelContext& c, const KernelTables& kt, const RayQueue& q, Parked& pk,
                  float* out, uint64_t& samples) {
  const F one = fset(1.0f), thr = fset(c.threshold);
  const I size2 = iset(kt.size - 2);
  LaneRays ln;
  alignas(64) float tt_a[W], tail_a[W];
  for (int l = 0; l < W; ++l) {
    const int r = pk.id[l < pk.n ? l : 0];
    take_ray(ln, l, q, r);
    tt_a[l] = q.t_tail[r], tail_a[l] = q.tail[r];
    if (l >= pk.n) pk.r[l] = pk.g[l] = pk.b[l] = 0.0f, pk.trans[l] = 1.0f, pk.s_prev[l] = pk.s_prev[0];
  }
  const M tm = from_bits((1u << pk.n) - 1u);
  F cr = fload(pk.r), cg = fload(pk.g), cb = fload(pk.b), trans = fload(pk.trans);
  const F s_prev = fload(pk.s_prev), tail = fload(tail_a), tt = fload(tt_a);
  auto composite = [&](M m, F er, F eg, F eb, F ea) {
    cr = sel(m, cr + trans * er, cr);
    cg = sel(m, cg + trans * eg, cg);
    cb = sel(m, cb + trans * eb, cb);
    trans = sel(m, trans * (one - ea), trans);
  };
  const F s = sample_v<S>(k, fload(ln.ox) + tt * fload(ln.dx), fload(ln.oy) + tt * fload(ln.dy),
                          fload(ln.oz) + tt * fload(ln.dz));
  samples += unsigned(pk.n);
  if constexpr (Mth == Method::standard) {
    const M m = tm & (s >= thr);
    if (any(m)) {
      F ct[4];
      table_lerp_v(kt.color_tau, size2, s, ct);
      const F alpha = one_minus_exp_neg_v(ct[3] * tail);
      composite(m, ct[0] * alpha, ct[1] * alpha, ct[2] * alpha, alpha);
    }
  } else {
    const M m = tm & (vmax(s_prev, s) >= thr);
    if (any(m)) {
      SummedRead rs_prev, rs;
      summed_read_v(kt.summed, size2, s_prev, rs_prev);
      summed_read_v(kt.summed, size2, s, rs);
      F e[4];
      preint_pair_v(rs_prev, rs, s_prev, s, size2, e);
      composite(m, e[0] * tail, e[1] * tail, e[2] * tail, segment_alpha_v<Mth>(e[3] * tail));
    }
  }
  alignas(64) float rr[W], rg[W], rb[W], rt[W];
  fstore(rr, cr), fstore(rg, cg), fstore(rb, cb), fstore(rt, trans);
  for (int l = 0; l < pk.n; ++l) write_pixel(out, q.pix[pk.id[l]], rr[l], rg[l], rb[l], rt[l]);
  pk.n = 0;
}

template <Method Mth, Store S>
void run_tile_refill(const KernelContext& c, const KernelTables& kt, const Tile& tile, float* out,
                     TileStats& stats) {
  const Consts k = make_consts(c);
  const F step = fset(c.step), ert = fset(c.ert), thr = fset(c.threshold);
  const F one = fset(1.0f), zero = fset(0.0f);
  const I size2 = iset(kt.size - 2), vsize = iset(kt.size), ione = iset(1);
  uint64_t samples = 0;
  double nominal = 0;
  const int width = c.out_w;
  const bool prefetch = (S == Store::red8 || S == Store::red16) &&
                        uint64_t(c.nx) * uint64_t(c.ny) * uint64_t(c.nz) * kCellBytes<S> > kPrefetchBytes;

  // Set-up: every packet of the tile; pixels without a live ray are written now.
  RayQueue q;
  {
    PacketSetup ps;
    for (int py0 = tile.y0; py0 < tile.y1; py0 += kPacketH)
      for (int px0 = tile.x0; px0 < tile.x1; px0 += kPacketW) {
        if (!c.opts.nominal && block_is_clear(c, px0, py0)) ps.live = 0;
        else if (c.camera.ortho) setup_packet<true>(c, kt.empty, px0, py0, tile, ps);
        else setup_packet<false>(c, kt.empty, px0, py0, tile, ps);
        if (c.opts.nominal)
          for (int l = 0; l < W; ++l) nominal += ps.nominal[l];
        for (int l = 0; l < W; ++l) {
          const int px = px0 + l % kPacketW, py = py0 + l / kPacketW;
          if (px >= tile.x1 || py >= tile.y1) continue;
          const int pix = py * width + px;
          if (!(ps.live >> l & 1u)) {
            write_pixel(out, pix, 0.0f, 0.0f, 0.0f, 1.0f);
            continue;
          }
          const int r = q.n++;
          q.ox[r] = ps.ox[l], q.oy[r] = ps.oy[l], q.oz[r] = ps.oz[l];
          q.dx[r] = ps.dx[l], q.dy[r] = ps.dy[l], q.dz[r] = ps.dz[l];
          q.t0[r] = ps.t0[l], q.t_tail[r] = ps.t_tail[l];
          q.k0[r] = ps.k0[l], q.k1[r] = ps.k1[l], q.pix[r] = pix;
          // run_tile's trace_tail() condition (ERT is checked when the ray ends).
          q.tail[r] = (ps.k1[l] == ps.k_full[l] && 0.0f < ps.tail[l]) ? ps.tail[l] : 0.0f;
        }
      }
  }
  stats.nominal += nominal;
  if (!q.n) return;

  // Persistent lanes. Per lane: `first` (s is its ray's first sample: no segment yet), `dead`
  // (its ray was terminated last iteration and is written; s is a spare sample of it).
  LaneRays ln;
  int next = 0;
  unsigned valid = 0;
  for (int l = 0; l < W; ++l) {
    if (next < q.n) take_ray(ln, l, q, next++), valid |= 1u << l;
    else take_ray(ln, l, q, 0);  // idle: harmless positions
  }
  F vo[3] = {fload(ln.ox), fload(ln.oy), fload(ln.oz)}, vd[3] = {fload(ln.dx), fload(ln.dy), fload(ln.dz)};
  F vt0 = fload(ln.t0);
  I kend = iload(ln.kend), kk = iload(ln.k);
  auto sample_k = [&](I ki) {
    const F t = vt0 + to_f(ki) * step;
    return sample_v<S>(k, vo[0] + t * vd[0], vo[1] + t * vd[1], vo[2] + t * vd[2]);
  };
  auto prefetch_ahead = [&](I ki, unsigned lanes) {
    const F t = vt0 + to_f(ki) * step;
    alignas(64) int ix[W];
    istore(ix, cell_index_v<S>(k, vo[0] + t * vd[0], vo[1] + t * vd[1], vo[2] + t * vd[2]));
    const char* base = static_cast<const char*>(k.data);
    for (int l = 0; l < W; ++l)
      if (lanes >> l & 1u) __builtin_prefetch(base + size_t(ix[l]) * kCellBytes<S>);
  };
  F cr = zero, cg = zero, cb = zero, trans = one, s_prev = zero;
  auto composite = [&](M m, F er, F eg, F eb, F ea) {
    cr = sel(m, cr + trans * er, cr);
    cg = sel(m, cg + trans * eg, cg);
    cb = sel(m, cb + trans * eb, cb);
    trans = sel(m, trans * (one - ea), trans);
  };
  F s_next = sample_k(kk);
  unsigned first = valid, dead = 0;
  SummedRead rp;  // the summed-table read of s_prev (every lane), when prev_read
  bool prev_read = false;
  bool prefetch_now = false;
  Parked pk;
  alignas(64) int old_id[W];
  alignas(64) float res_r[W], res_g[W], res_b[W], res_t[W], res_s[W];
  while (valid) {
    const F s = s_next;
    samples += unsigned(__builtin_popcount(valid & ~dead));
    const unsigned seg = valid & ~first & ~dead;
    // Lanes whose ray ends with this sample (or was terminated): the next sample is a new ray's.
    const unsigned last = ((bits(from_bits(valid) & (kend <= kk))) | dead) & valid;
    I kn = kk + ione;
    if (last) {
      istore(ln.k, kn);
      for (unsigned b = last; b; b &= b - 1) {
        const int l = __builtin_ctz(b);
        old_id[l] = ln.id[l];
        if (next < q.n) take_ray(ln, l, q, next++);
        else valid &= ~(1u << l);
      }
      vo[0] = fload(ln.ox), vo[1] = fload(ln.oy), vo[2] = fload(ln.oz);
      vd[0] = fload(ln.dx), vd[1] = fload(ln.dy), vd[2] = fload(ln.dz);
      vt0 = fload(ln.t0), kend = iload(ln.kend), kn = iload(ln.k);
    }
    kk = kn;
    prefetch_now = !prefetch_now;
    if (prefetch && prefetch_now) prefetch_ahead(kk + iset(kPrefetchAhead), valid);
    s_next = sample_k(kk);
    const M act = from_bits(seg);
    if constexpr (Mth == Method::standard) {
      const M m = act & (s >= thr);
      if (any(m)) {
        F e[4];
        table_lerp_v(kt.point, size2, s, e);
        composite(m, e[0], e[1], e[2], e[3]);
      }
    } else {
      const F smax = vmax(s_prev, s);
      const M m = act & (smax >= thr);
      if (any(m)) {
        if constexpr (Mth == Method::preint_full) {
          I i = imin(trunc_i(s_prev), size2), j = imin(trunc_i(s), size2);
          F fi = s_prev - to_f(i), fj = s - to_f(j);
          I row = i * vsize + j;
          F r0[8], r1[8];
          rows8(kt.full, row, r0);
          rows8(kt.full, row + vsize, r1);
          F e[4];
          for (int ch = 0; ch < 4; ++ch)
            e[ch] = lerpv(lerpv(r0[ch], r0[ch + 4], fj), lerpv(r1[ch], r1[ch + 4], fj), fi);
          composite(m, e[0], e[1], e[2], e[3]);
        } else {
          if (!prev_read) summed_read_v(kt.summed, size2, s_prev, rp);
          SummedRead rc;
          summed_read_v(kt.summed, size2, s, rc);
          F e[4];
          preint_pair_v(rp, rc, s_prev, s, size2, e);
          rp = rc, prev_read = true;
          composite(m, e[0], e[1], e[2], segment_alpha_v<Mth>(e[3]));
        }
      } else {
        prev_read = false;
      }
    }
    s_prev = s;  // every lane that has a segment next iteration sampled its ray this one
    const unsigned ert_bits = bits(trans < ert) & seg;
    const unsigned fin = (last & ~dead) | ert_bits;  // rays whose compositing is over
    if (fin) {
      fstore(res_r, cr), fstore(res_g, cg), fstore(res_b, cb), fstore(res_t, trans), fstore(res_s, s);
      for (unsigned b = fin; b; b &= b - 1) {
        const int l = __builtin_ctz(b);
        const bool ended = last >> l & 1u, terminated = ert_bits >> l & 1u;
        const int id = ended ? old_id[l] : ln.id[l];
        if (ended && !terminated && q.tail[id] > 0.0f) {
          pk.r[pk.n] = res_r[l], pk.g[pk.n] = res_g[l], pk.b[pk.n] = res_b[l], pk.trans[pk.n] = res_t[l];
          pk.s_prev[pk.n] = res_s[l], pk.id[pk.n] = id;
          if (++pk.n == W) flush_parked<Mth, S>(k, c, kt, q, pk, out, samples);
        } else {
          write_pixel(out, q.pix[id], res_r[l], res_g[l], res_b[l], res_t[l]);
        }
      }
    }
    if (last) {
      const M fresh = from_bits(last);
      cr = sel(fresh, zero, cr), cg = sel(fresh, zero, cg), cb = sel(fresh, zero, cb);
      trans = sel(fresh, one, trans);
    }
    first = last & valid;
    dead = ert_bits & ~last;
  }
  if (pk.n) flush_parked<Mth, S>(k, c, kt, q, pk, out, samples);
  stats.samples += samples;
}
