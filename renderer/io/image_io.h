// Writing images: 8-bit RGB(A) PNG through libpng, and float RGB PFM (ours).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "../render.h"

namespace tauview {

struct Image8 {
  int width = 0, height = 0, channels = 3;  // 3 = RGB, 4 = RGBA
  std::vector<uint8_t> pixels;              // row 0 at the top
};

struct ImageF {
  int width = 0, height = 0;
  std::vector<float> rgb;  // row 0 at the top
};

// Composites a frame over a background: C + (1 - alpha) * background, no clamping.
ImageF composite(const Frame& f, std::array<float, 3> background);
// Rounds to 8 bits with clamping to [0, 1].
Image8 to_8bit(const ImageF& img);

// Throw Error("<path>: ...") on failure.
void write_png(const std::string& path, const Image8& img);
std::vector<uint8_t> encode_png(const Image8& img);
void write_pfm(const std::string& path, const ImageF& img);
// (Reading images back is for tests only: tests/image_read.h.)

}  // namespace tauview
