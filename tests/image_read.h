// Reading images back, for tests only (tests/image_read.cpp; the commands write images through
// renderer/io/image_io.h and never read them).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "io/image_io.h"

namespace tauview {

// Reads any PNG (gray, palette, RGB, with or without alpha, 1 to 16 bits, interlaced or not;
// every chunk CRC checked) into 8-bit RGB, or RGBA when it has alpha. Throw Error("<path>: ...").
Image8 read_png(const std::string& path);
Image8 decode_png(const std::vector<uint8_t>& bytes, const std::string& what);
// A little-endian RGB PFM as write_pfm writes it.
ImageF read_pfm(const std::string& path);

}  // namespace tauview
