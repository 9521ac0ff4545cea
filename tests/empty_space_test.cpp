// The empty-space map (classify_macrocells): the per-stored-value construction gives exactly the
// map of the per-macrocell one it replaced (kept here as the reference), over random volumes,
// transfer functions, thresholds, windows and table sizes; and a hand-made case with a known map.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "prepared_volume.h"
#include "tables.h"

namespace tauview {
namespace {

// The construction before the per-value tables (stop 13), verbatim: one float map, clamp,
// floor and prefix test per macrocell; the pyramid by a triple loop over the finer level.
EmptySpaceMap reference_classify(const PreparedVolume& v, const BakedTables& t) {
  const MacrocellGrid& g = v.macrocells();
  EmptySpaceMap m;
  m.cell = g.cell, m.gx = g.gx, m.gy = g.gy, m.gz = g.gz;
  m.empty.resize(g.min.size());
  const float top = float(t.size - 1);
  for (size_t i = 0; i < g.min.size(); ++i) {
    float lo = std::clamp(float(g.min[i]) * t.coord_scale + t.coord_offset, 0.0f, top) - 0.5f;
    float hi = std::clamp(float(g.max[i]) * t.coord_scale + t.coord_offset, 0.0f, top) + 0.5f;
    bool e = t.range_is_empty(lo, hi);
    m.empty[i] = e;
    m.empty_count += e;
  }
  int cell = m.cell, gx = m.gx, gy = m.gy, gz = m.gz;
  const uint8_t* fine = m.empty.data();
  while (gx > 1 || gy > 1 || gz > 1) {
    EmptySpaceMap::Level l;
    l.cell = cell * 2, l.gx = (gx + 1) / 2, l.gy = (gy + 1) / 2, l.gz = (gz + 1) / 2;
    l.empty.assign(size_t(l.gx) * l.gy * l.gz, 1);
    for (int z = 0; z < gz; ++z)
      for (int y = 0; y < gy; ++y)
        for (int x = 0; x < gx; ++x)
          if (!fine[(size_t(z) * gy + y) * gx + x]) l.empty[(size_t(z / 2) * l.gy + y / 2) * l.gx + x / 2] = 0;
    l.nonempty = size_t(std::count(l.empty.begin(), l.empty.end(), uint8_t(0)));
    cell = l.cell, gx = l.gx, gy = l.gy, gz = l.gz;
    m.coarse.push_back(std::move(l));
    fine = m.coarse.back().empty.data();
  }
  return m;
}

void expect_same(const EmptySpaceMap& a, const EmptySpaceMap& b, const std::string& what) {
  EXPECT_EQ(a.cell, b.cell) << what;
  EXPECT_EQ(a.gx, b.gx) << what;
  EXPECT_EQ(a.gy, b.gy) << what;
  EXPECT_EQ(a.gz, b.gz) << what;
  EXPECT_EQ(a.empty_count, b.empty_count) << what;
  EXPECT_TRUE(a.empty == b.empty) << what;
  ASSERT_EQ(a.coarse.size(), b.coarse.size()) << what;
  for (size_t l = 0; l < a.coarse.size(); ++l) {
    const auto &x = a.coarse[l], &y = b.coarse[l];
    EXPECT_EQ(x.cell, y.cell) << what << " level " << l;
    EXPECT_EQ(x.gx, y.gx) << what << " level " << l;
    EXPECT_EQ(x.gy, y.gy) << what << " level " << l;
    EXPECT_EQ(x.gz, y.gz) << what << " level " << l;
    EXPECT_EQ(x.nonempty, y.nonempty) << what << " level " << l;
    EXPECT_TRUE(x.empty == y.empty) << what << " level " << l;
  }
}

// Blocks of constant value with a little noise, so that macrocells have narrow and wide ranges.
Volume random_volume(std::mt19937& rng, bool is16, int nx, int ny, int nz) {
  Volume v;
  v.dims = {nx, ny, nz};
  v.is16 = is16;
  v.source_type = is16 ? SampleType::u16 : SampleType::u8;
  const uint32_t top = is16 ? 4095u + uint32_t(rng() % 61440u) : 255u;
  const int block = 2 + int(rng() % 6);
  const int bx = (nx + block - 1) / block, by = (ny + block - 1) / block, bz = (nz + block - 1) / block;
  std::vector<uint32_t> base(size_t(bx) * by * bz);
  for (auto& b : base) b = uint32_t(rng() % (top + 1));
  const uint32_t noise = 1 + uint32_t(rng() % (top / 16 + 1));
  const size_t n = size_t(nx) * ny * nz;
  if (is16) v.data16.resize(n);
  else v.data8.resize(n);
  for (int z = 0; z < nz; ++z)
    for (int y = 0; y < ny; ++y)
      for (int x = 0; x < nx; ++x) {
        const uint32_t b = base[(size_t(z / block) * by + y / block) * bx + x / block];
        const uint32_t q = std::min(top, b + uint32_t(rng() % noise));
        if (is16) v.data16[v.index(x, y, z)] = uint16_t(q);
        else v.data8[v.index(x, y, z)] = uint8_t(q);
      }
  if (is16 && rng() % 2) v.value_offset = -1024;  // a CT's rescale
  if (rng() % 3 == 0) v.value_scale = 0.5 + double(rng() % 100) / 50;
  return v;
}

// Opacity zero over random stretches of the volume's value range, so that some cells are empty.
TransferFunction random_tf(std::mt19937& rng, double lo, double hi) {
  TransferFunction tf;
  const int points = 2 + int(rng() % 8);
  std::vector<double> s(static_cast<size_t>(points));
  for (double& x : s) x = lo + (hi - lo) * double(rng() % 10001) / 10000;
  s.front() = lo, s.back() = hi;
  std::sort(s.begin(), s.end());
  s.erase(std::unique(s.begin(), s.end()), s.end());
  for (double x : s) tf.opacity.push_back({x, rng() % 2 ? 0.0 : double(rng() % 1000) / 1000});
  tf.color = {{lo, 1, 0.5, 0.2}, {hi, 0.1, 0.3, 1}};
  return tf;
}

TEST(EmptySpaceMap, PerValueTablesGiveTheReferenceMapOnRandomVolumes) {
  std::mt19937 rng(20261218);
  const int sizes[] = {256, 1024, 4096};
  int cases = 0, some_empty = 0, some_full = 0;
  for (int volume = 0; volume < 24; ++volume) {
    const bool is16 = volume % 2 == 1;
    // Odd and even edges, edges of one macrocell, a flat slab.
    const int nx = 2 + int(rng() % 70), ny = 2 + int(rng() % 50), nz = volume == 4 ? 2 : 2 + int(rng() % 40);
    const PreparedVolume pv(random_volume(rng, is16, nx, ny, nz));
    const ValueRange r = value_range(pv.volume());
    const DataWindow def = default_window(pv.volume());
    for (int k = 0; k < 6; ++k) {
      BakeParams p;
      p.size = sizes[rng() % 3];
      p.step = 0.25 + double(rng() % 100) / 50;
      // The default window, a narrow one inside the range and one wider than it.
      const double span = def.hi - def.lo;
      if (k % 3 == 0) p.window = def;
      else if (k % 3 == 1) p.window = {def.lo + 0.3 * span, def.lo + 0.6 * span};
      else p.window = {def.lo - 0.5 * span, def.hi + 0.25 * span};
      if (k % 2 == 1) p.threshold = r.min + (r.max - r.min) * double(rng() % 1000) / 1000;
      const TransferFunction tf = random_tf(rng, std::min(r.min, p.window.lo), std::max(r.max, p.window.hi));
      const BakedTables t = bake_for(tf, p, pv.volume());
      const EmptySpaceMap got = classify_macrocells(pv, t);
      const EmptySpaceMap want = reference_classify(pv, t);
      expect_same(got, want,
                  "volume " + std::to_string(volume) + " (" + std::to_string(nx) + "x" + std::to_string(ny) + "x" +
                      std::to_string(nz) + (is16 ? " u16" : " u8") + ") case " + std::to_string(k));
      ++cases;
      some_empty += want.empty_count > 0;
      some_full += want.empty_count < want.empty.size();
    }
  }
  // The cases must exercise both answers, or equality would prove little.
  EXPECT_GT(some_empty, cases / 4);
  EXPECT_GT(some_full, cases / 4);
}

// A known map: two macrocells along x (4^3 voxels each over 9 x 5 x 5 samples: 2 x 1 x 1), one at
// value 10, one at 200; a TF visible only above 100 leaves the first empty, the second not, and the
// single coarse group non-empty.
TEST(EmptySpaceMap, KnownTwoCellMap) {
  Volume v;
  v.dims = {9, 5, 5};
  v.data8.assign(v.voxel_count(), 10);
  for (int z = 0; z < 5; ++z)
    for (int y = 0; y < 5; ++y)
      for (int x = 5; x < 9; ++x) v.data8[v.index(x, y, z)] = 200;
  const PreparedVolume pv(std::move(v));
  TransferFunction tf;
  tf.opacity = {{0, 0}, {100, 0}, {150, 0.5}, {255, 0.5}};
  tf.color = {{0, 1, 1, 1}, {255, 1, 1, 1}};
  BakeParams p;
  const BakedTables t = bake_for(tf, p, pv.volume());
  const EmptySpaceMap m = classify_macrocells(pv, t);
  ASSERT_EQ(m.gx, 2);
  ASSERT_EQ(m.gy, 1);
  ASSERT_EQ(m.gz, 1);
  EXPECT_EQ(m.empty, (std::vector<uint8_t>{1, 0}));
  EXPECT_EQ(m.empty_count, 1u);
  ASSERT_EQ(m.coarse.size(), 1u);
  EXPECT_EQ(m.coarse[0].empty, (std::vector<uint8_t>{0}));
  EXPECT_EQ(m.coarse[0].nonempty, 1u);
}

}  // namespace
}  // namespace tauview
