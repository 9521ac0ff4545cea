// The renderer's pixel lattice (RenderOptions::lattice_*): a compact frame of the pixels
// (x + stride i, y + stride j) of a full camera image. Progressive refinement relies on each
// lattice pixel being the full render's pixel to the bit (ui/refinement.h), so the metric here
// is exact equality of the floats (memcmp), for every ISA this CPU runs, ESS on and off (the
// ESS screen coverage then works in compact blocks), both layouts, perspective and ortho.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <tuple>
#include <string>

#include "error.h"
#include "io/volume_io.h"
#include "render.h"
#include "test_util.h"

namespace tauview {
namespace {

const char* kTf = R"({"unit_distance": 1.0,
  "opacity": [[0, 0.0], [32, 0.0], [52, 0.0], [60, 0.35], [68, 0.0], [110, 0.05], [180, 0.3], [255, 0.6]],
  "color": [[0, 0.0, 0.0, 1.0], [60, 0.1, 0.4, 1.0], [110, 0.1, 0.9, 0.3], [180, 1.0, 0.9, 0.1], [255, 1.0, 0.2, 0.1]]})";

// Number of lattice pixels that differ in any bit from the full render's.
int mismatches(const Frame& full, const Frame& lat, int stride, int ox, int oy) {
  int bad = 0;
  for (int j = 0; j < lat.height; ++j)
    for (int i = 0; i < lat.width; ++i)
      if (std::memcmp(lat.pixel(i, j), full.pixel(ox + stride * i, oy + stride * j), 4 * sizeof(float)) != 0) ++bad;
  return bad;
}

class Lattice : public ::testing::TestWithParam<Isa> {};

TEST_P(Lattice, PixelsAreTheFullRendersToTheBit) {
  const Isa isa = GetParam();
  if (!isa_available(isa)) GTEST_SKIP() << "no " << isa_name(isa) << " kernel on this CPU/build";
  auto vol = std::make_shared<const PreparedVolume>(make_builtin("nested-spheres"));
  const Scene scene = make_scene(vol, parse_tf(kTf, "tf"), Method::preint, 0.7, 32.0);
  Renderer r(2);
  int views = 0;
  for (bool ortho : {false, true})
    for (bool ess : {false, true})
      for (Layout layout : {Layout::plain, Layout::redundant}) {
        OrbitParams o;
        o.azimuth_deg = 30, o.elevation_deg = 20, o.ortho = ortho, o.zoom = 1.6, o.pan_x = 0.1;
        const Camera cam = orbit_camera(o, vol->volume().bounding_radius());
        RenderOptions opts;
        opts.width = 61, opts.height = 47;  // not multiples of any stride or tile
        opts.isa = isa, opts.ess = ess, opts.layout = layout;
        Frame full;
        r.render(scene, cam, opts, full);
        for (int stride : {2, 3, 4, 8})
          for (int oy = 0; oy < stride; oy += stride > 3 ? 3 : 1)
            for (int ox = 0; ox < stride; ox += stride > 3 ? 3 : 1) {
              RenderOptions lo = opts;
              lo.lattice_stride = stride, lo.lattice_x = ox, lo.lattice_y = oy;
              Frame lat;
              r.render(scene, cam, lo, lat);
              SCOPED_TRACE(std::string(ortho ? "ortho" : "persp") + (ess ? " ess " : " no-ess ") +
                           layout_name(layout) + " stride " + std::to_string(stride) + " at " +
                           std::to_string(ox) + "," + std::to_string(oy));
              ASSERT_EQ(lat.width, (61 - ox + stride - 1) / stride);
              ASSERT_EQ(lat.height, (47 - oy + stride - 1) / stride);
              EXPECT_EQ(mismatches(full, lat, stride, ox, oy), 0);
              ++views;
            }
        // Bands (refinement's full-resolution pass, and a band of a lattice): rows of the
        // full render, at a start and length that are not multiples of the tile size.
        for (auto [stride, ox, oy, row0, rows] : {std::tuple{1, 0, 0, 0, 13}, {1, 0, 0, 13, 21}, {1, 0, 0, 34, 0},
                                                  {1, 0, 0, 40, 100}, {2, 1, 1, 5, 7}}) {
          RenderOptions bo = opts;
          bo.lattice_stride = stride, bo.lattice_x = ox, bo.lattice_y = oy;
          bo.lattice_row0 = row0, bo.lattice_rows = rows;
          Frame band;
          r.render(scene, cam, bo, band);
          SCOPED_TRACE(std::string(ortho ? "ortho" : "persp") + (ess ? " ess " : " no-ess ") + layout_name(layout) +
                       " band from " + std::to_string(row0) + " stride " + std::to_string(stride));
          const int all = (47 - oy + stride - 1) / stride - row0;
          ASSERT_EQ(band.width, (61 - ox + stride - 1) / stride);
          ASSERT_EQ(band.height, rows > 0 ? std::min(rows, all) : all);
          EXPECT_EQ(mismatches(full, band, stride, ox, oy + stride * row0), 0);
        }
        double alpha = 0;
        for (size_t i = 3; i < full.rgba.size(); i += 4) alpha += full.rgba[i];
        EXPECT_GT(alpha, 1.0) << "the view shows something";
      }
  EXPECT_GT(views, 0);
}

INSTANTIATE_TEST_SUITE_P(AllIsas, Lattice, ::testing::Values(Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512),
                         [](const auto& p) { return std::string(isa_name(p.param)); });

TEST(LatticeReference, GroundTruthKernelFollowsTheLattice) {
  auto vol = std::make_shared<const PreparedVolume>(make_builtin("nested-spheres"));
  const Scene scene = make_scene(vol, parse_tf(kTf, "tf"), Method::preint, 0.7, 32.0);
  const Camera cam = orbit_camera({}, vol->volume().bounding_radius());
  RenderOptions opts;
  opts.method = Method::reference, opts.width = 19, opts.height = 15, opts.reference_step = 0.25;
  Frame full, lat;
  Renderer r(2);
  r.render(scene, cam, opts, full);
  opts.lattice_stride = 2, opts.lattice_x = 1, opts.lattice_y = 0;
  r.render(scene, cam, opts, lat);
  EXPECT_EQ(mismatches(full, lat, 2, 1, 0), 0);
  opts.lattice_stride = 1, opts.lattice_x = 0, opts.lattice_row0 = 4, opts.lattice_rows = 5;
  r.render(scene, cam, opts, lat);
  ASSERT_EQ(lat.height, 5);
  EXPECT_EQ(mismatches(full, lat, 1, 0, 4), 0);
}

TEST(LatticeShading, ShadedPixelsFollowTheLattice) {
  auto vol = std::make_shared<const PreparedVolume>(make_builtin("nested-spheres"));
  const Scene scene = make_scene(vol, parse_tf(kTf, "tf"), Method::preint, 0.7, 32.0, std::nullopt, 256, true);
  const Camera cam = orbit_camera({}, vol->volume().bounding_radius());
  for (Method m : {Method::preint, Method::reference}) {
    RenderOptions opts;
    opts.method = m, opts.width = 23, opts.height = 17, opts.reference_step = 0.25;
    opts.shading.on = true;
    Frame full, lat;
    Renderer r(2);
    r.render(scene, cam, opts, full);
    opts.lattice_stride = 3, opts.lattice_x = 2, opts.lattice_y = 1;
    r.render(scene, cam, opts, lat);
    EXPECT_EQ(mismatches(full, lat, 3, 2, 1), 0) << method_name(m);
    opts.lattice_stride = 1, opts.lattice_x = 0, opts.lattice_y = 0, opts.lattice_row0 = 6, opts.lattice_rows = 4;
    r.render(scene, cam, opts, lat);
    EXPECT_EQ(mismatches(full, lat, 1, 0, 6), 0) << method_name(m) << " band";
  }
}

TEST(LatticeOptions, BadOffsetsAreRejected) {
  auto vol = std::make_shared<const PreparedVolume>(make_builtin("nested-spheres"));
  const Scene scene = make_scene(vol, parse_tf(kTf, "tf"), Method::preint, 0.7, 32.0);
  const Camera cam = orbit_camera({}, vol->volume().bounding_radius());
  RenderOptions opts;
  opts.width = opts.height = 16;
  Frame f;
  Renderer r(1);
  for (auto [s, x, y] : {std::tuple{0, 0, 0}, {2, 2, 0}, {2, 0, -1}, {4, 3, 3}}) {
    opts.lattice_stride = s, opts.lattice_x = x, opts.lattice_y = y;
    if (s == 4) opts.width = opts.height = 3;  // offset 3 lies outside a 3 x 3 image
    EXPECT_THROW(r.render(scene, cam, opts, f), Error) << s << " " << x << " " << y;
  }
  opts.width = opts.height = 16, opts.lattice_stride = 2, opts.lattice_x = opts.lattice_y = 0;
  for (auto [row0, rows] : {std::pair{8, 0}, {-1, 2}, {0, -1}}) {  // 8 rows at stride 2: row 8 is outside
    opts.lattice_row0 = row0, opts.lattice_rows = rows;
    EXPECT_THROW(r.render(scene, cam, opts, f), Error) << "band " << row0 << " " << rows;
  }
}

}  // namespace
}  // namespace tauview
