#include "prepared_volume.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <new>
#include <system_error>
#include <thread>
#include <vector>

#include <sys/mman.h>

#include "error.h"

namespace tauview {

const char* layout_name(Layout l) { return l == Layout::plain ? "plain" : "redundant"; }

Layout parse_layout(const std::string& name) {
  if (name == "plain") return Layout::plain;
  if (name == "redundant") return Layout::redundant;
  throw Error("unknown layout '" + name + "' (expected plain or redundant)");
}

PreparedVolume::PreparedVolume(Volume v) : volume_(std::move(v)) {
  const auto& d = volume_.dims;
  MacrocellGrid& g = macrocells_;
  const int b = g.cell;
  // Macrocells tile the cells of the grid; cell c covers voxels [c b, min((c+1) b, n-1)], the
  // boundary voxels belonging to both neighbours so that any point on a shared face lies in
  // both value ranges.
  g.gx = (d[0] - 1 + b - 1) / b, g.gy = (d[1] - 1 + b - 1) / b, g.gz = (d[2] - 1 + b - 1) / b;
  size_t count = size_t(g.gx) * g.gy * g.gz;
  g.min.assign(count, 65535);
  g.max.assign(count, 0);
  for (int mz = 0; mz < g.gz; ++mz)
    for (int my = 0; my < g.gy; ++my)
      for (int mx = 0; mx < g.gx; ++mx) {
        uint32_t lo = 65535, hi = 0;
        for (int z = mz * b; z <= std::min((mz + 1) * b, d[2] - 1); ++z)
          for (int y = my * b; y <= std::min((my + 1) * b, d[1] - 1); ++y) {
            size_t row = volume_.index(0, y, z);
            for (int x = mx * b; x <= std::min((mx + 1) * b, d[0] - 1); ++x) {
              uint32_t s = volume_.stored(row + size_t(x));
              lo = std::min(lo, s), hi = std::max(hi, s);
            }
          }
        size_t i = g.index(mx, my, mz);
        g.min[i] = uint16_t(lo), g.max[i] = uint16_t(hi);
      }
}

namespace {

// The buffer of a redundant layout, cache-line aligned. From 2 MiB on it is aligned to 2 MiB
// and advised to be backed by transparent huge pages: the rays' gathers through a large volume
// hop between z slices hundreds of KiB apart, and with 4 KiB pages nearly every one of them also
// missed the TLB (the large scene 4% faster).
void* layout_buffer(size_t bytes) {
  constexpr size_t kHuge = size_t(2) << 20, kLine = 64;
  const size_t align = bytes >= kHuge ? kHuge : kLine;
  const size_t rounded = std::max((bytes + align - 1) / align * align, align);
  void* p = std::aligned_alloc(align, rounded);
  if (!p) throw std::bad_alloc();
#ifdef MADV_HUGEPAGE
  if (align == kHuge) madvise(p, rounded, MADV_HUGEPAGE);  // advice only: without THP the pages stay small
#endif
  return p;
}

// fn(part, z0, z1) over `parts` slabs of the z slices [0, nz) side by side, one thread each
// (the calling thread takes the first): the gradients of a 256^3 volume took 0.9 s on one core,
// paid by the first shaded frame, and bonsai's redundant layout 0.1 s, paid by the first view.
// Each voxel's arithmetic is unchanged, so the result is the same.
int slab_parts(const Volume& v) {
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const bool big = v.voxel_count() >= (size_t(1) << 20);  // below, a thread costs more than it saves
  return big ? int(std::min({hw, 8u, unsigned(std::max(1, v.dims[2] - 1))})) : 1;
}
template <class Fn>
void for_each_slab(int nz, int parts, Fn fn) {
  auto run = [&](int p) { fn(p, int(int64_t(nz) * p / parts), int(int64_t(nz) * (p + 1) / parts)); };
  std::vector<std::thread> threads;
  int started = 1;
  try {
    for (; started < parts; ++started) threads.emplace_back(run, started);
  } catch (const std::system_error&) {  // no more threads: this one takes the rest
  }
  for (int p = started; p < parts; ++p) run(p);
  run(0);
  for (std::thread& t : threads) t.join();
}

// emit(cell, corners) for every cell, in slabs of cell slices on several threads (disjoint
// cells): cell (x, y, z) is number (z (ny - 1) + y) (nx - 1) + x.
template <class T, class Out>
void build_redundant(const Volume& v, const std::vector<T>& src, Out emit) {
  const int nx = v.dims[0], ny = v.dims[1], nz = v.dims[2];
  if (nx < 2 || ny < 2 || nz < 2) return;
  for_each_slab(nz - 1, slab_parts(v), [&](int, int z0, int z1) {
    size_t cell = (size_t(z0) * size_t(ny - 1)) * size_t(nx - 1);
    for (int z = z0; z < z1; ++z)
      for (int y = 0; y + 1 < ny; ++y)
        for (int x = 0; x + 1 < nx; ++x) {
          T c[8];
          for (int k = 0; k < 8; ++k) c[k] = src[v.index(x + (k & 1), y + ((k >> 1) & 1), z + (k >> 2))];
          emit(cell++, c);
        }
  });
}

}  // namespace

void PreparedVolume::FreeBytes::operator()(void* p) const { std::free(p); }

const uint64_t* PreparedVolume::redundant8() const {
  TAUVIEW_CHECK(!volume_.is16);
  std::call_once(redundant_once_, [&] {
    red8_.reset(static_cast<uint64_t*>(layout_buffer(redundant_bytes())));
    uint64_t* out = red8_.get();
    build_redundant(volume_, volume_.data8, [&](size_t cell, const uint8_t* c) {
      uint64_t w = 0;
      for (int k = 0; k < 8; ++k) w |= uint64_t(c[k]) << (8 * k);
      out[cell] = w;
    });
  });
  return red8_.get();
}

const uint16_t* PreparedVolume::redundant16() const {
  TAUVIEW_CHECK(volume_.is16);
  std::call_once(redundant_once_, [&] {
    red16_.reset(static_cast<uint16_t*>(layout_buffer(redundant_bytes())));
    uint16_t* out = red16_.get();
    build_redundant(volume_, volume_.data16, [&](size_t cell, const uint16_t* c) { std::copy(c, c + 8, out + 8 * cell); });
  });
  return red16_.get();
}

namespace {

// The central difference at voxel (x, y, z), one-sided on the faces: in stored units per voxel
// (world: false), or per world unit.
template <class T>
void central_gradient(const Volume& v, const std::vector<T>& src, int x, int y, int z, bool world, double g[3]) {
  const int n[3] = {v.dims[0], v.dims[1], v.dims[2]};
  const size_t stride[3] = {1, size_t(n[0]), size_t(n[0]) * size_t(n[1])};
  const double sp[3] = {v.spacing.x, v.spacing.y, v.spacing.z};
  const int p[3] = {x, y, z};
  const size_t i = v.index(x, y, z);
  for (int a = 0; a < 3; ++a) {
    const size_t lo = p[a] > 0 ? i - stride[a] : i, hi = p[a] + 1 < n[a] ? i + stride[a] : i;
    const double span = (p[a] > 0) + (p[a] + 1 < n[a]);
    g[a] = span > 0 ? (double(src[hi]) - double(src[lo])) / span : 0.0;  // 0: one voxel thick
    if (world) g[a] = g[a] * (1.0 / sp[a]);
  }
}

// Every voxel's central difference in the z slices [z0, z1); emit(index, g).
template <class T, class Emit>
void for_each_gradient(const Volume& v, const std::vector<T>& src, int z0, int z1, bool world, Emit emit) {
  for (int z = z0; z < z1; ++z)
    for (int y = 0; y < v.dims[1]; ++y)
      for (int x = 0; x < v.dims[0]; ++x) {
        double g[3];
        central_gradient(v, src, x, y, z, world, g);
        emit(v.index(x, y, z), g);
      }
}

// The largest |component| of the central differences in voxel units over every voxel (faces
// included): its maximum per slab, then the slabs' maximum (the same whatever the number of
// slabs; the differences of integers over 1 or 2 are exact in double).
template <class T>
double max_gradient_component(const Volume& v, const std::vector<T>& src) {
  const int parts = slab_parts(v);
  std::vector<double> tops(size_t(parts), 0.0);
  for_each_slab(v.dims[2], parts, [&](int part, int z0, int z1) {
    double& top = tops[size_t(part)];
    for_each_gradient(v, src, z0, z1, false, [&](size_t, const double g[3]) {
      top = std::max({top, std::abs(g[0]), std::abs(g[1]), std::abs(g[2])});
    });
  });
  return *std::max_element(tops.begin(), tops.end());
}

// The shading layout's scale k (prepared_volume.h gradient_scale()). Central differences of the
// stored integers are multiples of 0.5 per voxel, so k = 2 j (j whole) stores them exactly.
// - 8-bit: j = 1, whatever the data (so pieces of a volume store the whole's gradients); exact
//   up to 63.5 per voxel, and the few larger gradients are shrunk to fit (below).
// - 16-bit: the largest j that fits the largest component m into 32767 (nothing shrunk), or,
//   when even j = 1 would not (m > 16383.75), 32767 / m, within 0.5 / k.
template <class T>
double gradient_scale_for(const Volume& v, const std::vector<T>& src) {
  if (!v.is16) return 2.0;
  const double m = max_gradient_component(v, src);
  if (!(m > 0)) return 2.0;
  const double j = std::floor(32767.0 / (2.0 * m));
  return j >= 1 ? 2.0 * j : 32767.0 / m;
}

// The gradients in voxel units times k, rounded: each stored component within 0.5 of k g. A
// gradient whose largest component k g would exceed q_max (127 or 32767) is first shrunk by
// q_max / that component, which keeps its direction and gives it the largest magnitude that
// fits. emit(index, stored value, qx, qy, qz), from several threads at once (disjoint indices).
//
// Inside the volume and with k = 2 j (j whole: always for 8-bit data, and 16-bit data whose
// gradients fit), k g = j (hi - lo) is an integer, so its rounding is itself: a voxel whose three
// j (hi - lo) fit q_max is stored by integer arithmetic, the value the double path gives, which
// every other voxel (the faces, the shrunk ones) takes. The double path alone cost 0.9 s per
// 256^3 volume on one core, paid by the first lit frame.
template <class T, class Emit>
void build_gradients(const Volume& v, const std::vector<T>& src, double k, int q_max, Emit emit) {
  const double jd = k / 2;
  const int64_t j = jd >= 1 && jd <= q_max && jd == std::floor(jd) ? int64_t(jd) : 0;  // 0: no integer path
  const int nx = v.dims[0], ny = v.dims[1], nz = v.dims[2];
  const size_t sy = size_t(nx), sz = size_t(nx) * size_t(ny);
  for_each_slab(nz, slab_parts(v), [&](int, int z0, int z1) {
    auto generic = [&](int x, int y, int z) {
      double g[3];
      central_gradient(v, src, x, y, z, false, g);
      const double top = std::max({std::abs(g[0]), std::abs(g[1]), std::abs(g[2])}) * k;
      const double f = top > q_max ? k * (q_max / top) : k;
      int q[3];
      for (int a = 0; a < 3; ++a) q[a] = int(std::clamp(std::lround(g[a] * f), -long(q_max), long(q_max)));
      const size_t i = v.index(x, y, z);
      emit(i, src[i], q[0], q[1], q[2]);
    };
    for (int z = z0; z < z1; ++z)
      for (int y = 0; y < ny; ++y) {
        if (!j || z == 0 || z + 1 >= nz || y == 0 || y + 1 >= ny || nx < 3) {
          for (int x = 0; x < nx; ++x) generic(x, y, z);
          continue;
        }
        generic(0, y, z);
        const size_t row = v.index(0, y, z);
        for (int x = 1; x + 1 < nx; ++x) {
          const size_t i = row + size_t(x);
          const int64_t qx = j * (int64_t(src[i + 1]) - int64_t(src[i - 1]));
          const int64_t qy = j * (int64_t(src[i + sy]) - int64_t(src[i - sy]));
          const int64_t qz = j * (int64_t(src[i + sz]) - int64_t(src[i - sz]));
          if (std::max({std::abs(qx), std::abs(qy), std::abs(qz)}) > q_max) generic(x, y, z);
          else emit(i, src[i], int(qx), int(qy), int(qz));
        }
        generic(nx - 1, y, z);
      }
  });
}

// The gradient magnitudes in data units per world unit, quantised to 65535 at their maximum.
template <class T>
void build_magnitudes(const Volume& v, const std::vector<T>& src, uint16_t* out, double& max_out) {
  const double unit = std::abs(v.value_scale);
  auto mag = [&](const double g[3]) { return std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]) * unit; };
  const int parts = slab_parts(v);
  std::vector<double> tops(size_t(parts), 0.0);
  for_each_slab(v.dims[2], parts, [&](int p, int z0, int z1) {
    double& top = tops[size_t(p)];
    for_each_gradient(v, src, z0, z1, true, [&](size_t, const double g[3]) { top = std::max(top, mag(g)); });
  });
  const double top = *std::max_element(tops.begin(), tops.end());
  const double q = top > 0 ? 65535.0 / top : 0.0;
  for_each_slab(v.dims[2], parts, [&](int, int z0, int z1) {
    for_each_gradient(v, src, z0, z1, true,
                      [&](size_t i, const double g[3]) { out[i] = uint16_t(std::lround(mag(g) * q)); });
  });
  max_out = top;
}

}  // namespace

const uint32_t* PreparedVolume::shaded8() const {
  TAUVIEW_CHECK(!volume_.is16);
  std::call_once(shaded_once_, [&] {
    const auto t0 = std::chrono::steady_clock::now();
    shaded8_.reset(static_cast<uint32_t*>(layout_buffer(shaded_bytes())));
    uint32_t* out = shaded8_.get();
    gradient_scale_ = gradient_scale_for(volume_, volume_.data8);
    build_gradients(volume_, volume_.data8, gradient_scale_, 127, [&](size_t i, uint8_t s, int qx, int qy, int qz) {
      out[i] = uint32_t(s) | uint32_t(uint8_t(int8_t(qx))) << 8 | uint32_t(uint8_t(int8_t(qy))) << 16 |
               uint32_t(uint8_t(int8_t(qz))) << 24;
    });
    shaded_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  });
  return shaded8_.get();
}

const uint64_t* PreparedVolume::shaded16() const {
  TAUVIEW_CHECK(volume_.is16);
  std::call_once(shaded_once_, [&] {
    const auto t0 = std::chrono::steady_clock::now();
    shaded16_.reset(static_cast<uint64_t*>(layout_buffer(shaded_bytes())));
    uint64_t* out = shaded16_.get();
    gradient_scale_ = gradient_scale_for(volume_, volume_.data16);
    build_gradients(volume_, volume_.data16, gradient_scale_, 32767, [&](size_t i, uint16_t s, int qx, int qy, int qz) {
      out[i] = uint64_t(s) | uint64_t(uint16_t(int16_t(qx))) << 16 | uint64_t(uint16_t(int16_t(qy))) << 32 |
               uint64_t(uint16_t(int16_t(qz))) << 48;
    });
    shaded_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  });
  return shaded16_.get();
}

const uint16_t* PreparedVolume::gradient_magnitude16() const {
  std::call_once(magnitude_once_, [&] {
    magnitude16_.reset(static_cast<uint16_t*>(layout_buffer(gradient_magnitude_bytes())));
    if (volume_.is16) build_magnitudes(volume_, volume_.data16, magnitude16_.get(), magnitude_max_);
    else build_magnitudes(volume_, volume_.data8, magnitude16_.get(), magnitude_max_);
  });
  return magnitude16_.get();
}

double PreparedVolume::gradient_scale() const {
  if (volume_.is16) shaded16();
  else shaded8();
  return gradient_scale_;
}

double PreparedVolume::gradient_magnitude_max() const {
  gradient_magnitude16();
  return magnitude_max_;
}

size_t PreparedVolume::redundant_bytes() const {
  const auto& d = volume_.dims;
  return size_t(d[0] - 1) * (d[1] - 1) * (d[2] - 1) * 8 * (volume_.is16 ? 2 : 1);
}

namespace {

// Level `l` of the pyramid from the level below it (`fine`, gx x gy x gz): a group is empty when
// every cell it holds is (the groups on an odd edge hold one cell there). Row by row, so that the
// fine rows are read in order.
EmptySpaceMap::Level coarsen(const uint8_t* fine, int cell, int gx, int gy, int gz) {
  EmptySpaceMap::Level l;
  l.cell = cell * 2, l.gx = (gx + 1) / 2, l.gy = (gy + 1) / 2, l.gz = (gz + 1) / 2;
  l.empty.assign(size_t(l.gx) * l.gy * l.gz, 1);
  const int pairs = gx / 2;
  for (int cz = 0; cz < l.gz; ++cz)
    for (int cy = 0; cy < l.gy; ++cy) {
      uint8_t* out = l.empty.data() + (size_t(cz) * l.gy + cy) * l.gx;
      for (int z = 2 * cz; z < std::min(2 * cz + 2, gz); ++z)
        for (int y = 2 * cy; y < std::min(2 * cy + 2, gy); ++y) {
          const uint8_t* row = fine + (size_t(z) * gy + y) * gx;
          // The maps hold 0 or 1: & is the logical and, without branches.
          for (int x = 0; x < pairs; ++x) out[x] &= uint8_t(row[2 * x] & row[2 * x + 1]);
          if (gx & 1) out[pairs] &= row[gx - 1];
        }
    }
  l.nonempty = size_t(std::count(l.empty.begin(), l.empty.end(), uint8_t(0)));
  return l;
}

// Marks cell i empty when no non-zero table cell lies between the first one its min can read
// and the last one its max can; returns the count. A function of its own, on restrict pointers:
// inlined into its caller the loop ran out of registers and reloaded a pointer per cell.
size_t mark_empty(const uint16_t* __restrict mn, const uint16_t* __restrict mx, size_t n,
                  const uint32_t* __restrict lo_prefix, const uint32_t* __restrict hi_prefix,
                  uint8_t* __restrict empty) {
  size_t count = 0;
  for (size_t i = 0; i < n; ++i) {
    const uint8_t e = hi_prefix[mx[i]] == lo_prefix[mn[i]];
    empty[i] = e;
    count += e;
  }
  return count;
}

}  // namespace

EmptySpaceMap classify_macrocells(const PreparedVolume& v, const BakedTables& t) {
  const MacrocellGrid& g = v.macrocells();
  EmptySpaceMap m;
  m.cell = g.cell, m.gx = g.gx, m.gy = g.gy, m.gz = g.gz;
  const size_t n = g.min.size();
  m.empty.resize(n);
  // A cell's answer depends on its min only through the first table cell it can read and on its
  // max only through the last, so both are computed once per stored value (the values present:
  // up to 256 for 8-bit data) instead of once per macrocell; the same float expressions as
  // before give the same cells.
  uint16_t vmax = 0;  // a cell's min is at most its max
  for (size_t i = 0; i < n; ++i) vmax = std::max(vmax, g.max[i]);
  const size_t values = size_t(vmax) + 1;
  std::vector<uint32_t> lo_prefix(values), hi_prefix(values);
  const float top = float(t.size - 1);
  for (size_t q = 0; q < values; ++q) {
    // The same float map as the kernel's, widened by half a table entry on each side so that
    // rounding in the interpolated sample position can never reach an unclassified cell.
    const float u = std::clamp(float(q) * t.coord_scale + t.coord_offset, 0.0f, top);
    lo_prefix[q] = t.cell_prefix[size_t(t.cell_at(u - 0.5f))];
    hi_prefix[q] = t.cell_prefix[size_t(t.cell_at(u + 0.5f)) + 1];
  }
  m.empty_count = mark_empty(g.min.data(), g.max.data(), n, lo_prefix.data(), hi_prefix.data(), m.empty.data());
  // Halve the grid until one group is left.
  int cell = m.cell, gx = m.gx, gy = m.gy, gz = m.gz;
  const uint8_t* fine = m.empty.data();
  while (gx > 1 || gy > 1 || gz > 1) {
    m.coarse.push_back(coarsen(fine, cell, gx, gy, gz));
    const EmptySpaceMap::Level& l = m.coarse.back();
    cell = l.cell, gx = l.gx, gy = l.gy, gz = l.gz;
    fine = l.empty.data();
  }
  return m;
}

}  // namespace tauview
