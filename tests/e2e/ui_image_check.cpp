// Small image assertions for the viewer's end-to-end test (tests/e2e/viewer_e2e.sh). Regions are
// x0 y0 x1 y1 in pixels, row 0 at the top, x1/y1 exclusive. Prints the measured figure; exits 0
// when the assertion holds, 1 when it fails, 2 on bad arguments or unreadable files.
//
//   differ A.png B.png x0 y0 x1 y1 MIN   mean |A - B| over the region (0..255 per channel) > MIN
//   same   A.png B.png x0 y0 x1 y1 MAX   mean |A - B| over the region <= MAX
//   lit    A.png x0 y0 x1 y1 LEVEL MINFRAC   fraction of pixels with a channel > LEVEL >= MINFRAC
#include <cstdio>
#include <cstdlib>
#include <string>

#include "image_read.h"
#include "io/image_io.h"

using tauview::Image8;

namespace {

int channel(const Image8& im, int x, int y, int c) {
  return im.pixels[(size_t(y) * im.width + x) * im.channels + (c < im.channels ? c : 0)];
}

bool region(const Image8& im, char** a, int& x0, int& y0, int& x1, int& y1) {
  x0 = std::atoi(a[0]), y0 = std::atoi(a[1]), x1 = std::atoi(a[2]), y1 = std::atoi(a[3]);
  if (x0 < 0 || y0 < 0 || x1 > im.width || y1 > im.height || x0 >= x1 || y0 >= y1) {
    std::fprintf(stderr, "region %d %d %d %d outside the %dx%d image\n", x0, y0, x1, y1, im.width, im.height);
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string cmd = argc > 1 ? argv[1] : "";
    if ((cmd == "differ" || cmd == "same") && argc == 9) {
      Image8 a = tauview::read_png(argv[2]), b = tauview::read_png(argv[3]);
      if (a.width != b.width || a.height != b.height) {
        std::fprintf(stderr, "sizes differ: %dx%d vs %dx%d\n", a.width, a.height, b.width, b.height);
        return 1;
      }
      int x0, y0, x1, y1;
      if (!region(a, argv + 4, x0, y0, x1, y1)) return 2;
      double sum = 0;
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x)
          for (int c = 0; c < 3; ++c) sum += std::abs(channel(a, x, y, c) - channel(b, x, y, c));
      double mean = sum / (3.0 * (x1 - x0) * (y1 - y0));
      double limit = std::atof(argv[8]);
      std::printf("mean abs difference %.4f (%s %.4f)\n", mean, cmd == "differ" ? ">" : "<=", limit);
      return (cmd == "differ" ? mean > limit : mean <= limit) ? 0 : 1;
    }
    if (cmd == "lit" && argc == 9) {
      Image8 a = tauview::read_png(argv[2]);
      int x0, y0, x1, y1;
      if (!region(a, argv + 3, x0, y0, x1, y1)) return 2;
      int level = std::atoi(argv[7]);
      double min_frac = std::atof(argv[8]);
      long lit = 0;
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          bool on = false;
          for (int c = 0; c < 3; ++c) on |= channel(a, x, y, c) > level;
          lit += on;
        }
      double frac = double(lit) / (double(x1 - x0) * (y1 - y0));
      std::printf("lit fraction %.4f (>= %.4f)\n", frac, min_frac);
      return frac >= min_frac ? 0 : 1;
    }
    std::fprintf(stderr, "usage: ui_image_check differ|same A B x0 y0 x1 y1 LIMIT | lit A x0 y0 x1 y1 LEVEL MINFRAC\n");
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ui_image_check: %s\n", e.what());
    return 2;
  }
}
