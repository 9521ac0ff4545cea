#include "image_read.h"
#include "io/image_io.h"

#include <gtest/gtest.h>
#include <png.h>

#include <cstdio>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "error.h"

namespace tauview {
namespace {

TEST(Png, EncodeDecodeRoundTrip) {
  Image8 img;
  img.width = 7, img.height = 5;
  img.pixels.resize(7 * 5 * 3);
  for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = uint8_t(i * 37);
  Image8 back = decode_png(encode_png(img), "mem");
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.pixels, img.pixels);
}

TEST(Png, RgbaRoundTripKeepsAlpha) {
  Image8 img{3, 2, 4, {}};
  for (int i = 0; i < 24; ++i) img.pixels.push_back(uint8_t(i * 11));
  Image8 back = decode_png(encode_png(img), "mem");
  EXPECT_EQ(back.channels, 4);
  EXPECT_EQ(back.pixels, img.pixels);
}

// A byte of the image data changed without fixing its chunk's CRC (the old decoder read it).
TEST(Png, CorruptedCrcIsAnError) {
  Image8 img{4, 4, 3, std::vector<uint8_t>(48, 0)};
  for (size_t i = 0; i < img.pixels.size(); ++i) img.pixels[i] = uint8_t(i * 5);
  std::vector<uint8_t> b = encode_png(img);
  auto idat = std::search(b.begin(), b.end(), std::begin("IDAT"), std::begin("IDAT") + 4);
  ASSERT_NE(idat, b.end());
  // One copy with a data byte changed (CRC left as it was), one with the CRC itself changed.
  std::vector<uint8_t> data = b, crc = b;
  data[size_t(idat - b.begin()) + 6] ^= 0x01;
  const uint32_t len = uint32_t(b[size_t(idat - b.begin()) - 4]) << 24 | uint32_t(b[size_t(idat - b.begin()) - 3]) << 16 |
                       uint32_t(b[size_t(idat - b.begin()) - 2]) << 8 | b[size_t(idat - b.begin()) - 1];
  crc[size_t(idat - b.begin()) + 4 + len] ^= 0x80;  // first byte of the CRC
  for (const auto& bad : {data, crc}) {
    try {
      decode_png(bad, "bad.png");
      ADD_FAILURE() << "a PNG with a wrong CRC was read";
    } catch (const Error& e) {
      EXPECT_EQ(std::string(e.what()).rfind("bad.png: ", 0), 0u) << e.what();
    }
  }
}

// Writes `pixels` (gray, 16-bit big-endian samples) through libpng, interlaced or not.
std::string write_gray16(const std::string& name, int w, int h, const std::vector<uint16_t>& v, bool interlaced) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  // Everything with a destructor exists before setjmp (libpng's error path longjmps back).
  std::vector<uint8_t> rows(size_t(w) * size_t(h) * 2);
  for (size_t i = 0; i < v.size(); ++i) rows[2 * i] = uint8_t(v[i] >> 8), rows[2 * i + 1] = uint8_t(v[i]);
  std::vector<png_bytep> ptrs;
  for (int y = 0; y < h; ++y) ptrs.push_back(rows.data() + size_t(y) * size_t(w) * 2);
  FILE* f = std::fopen(path.c_str(), "wb");
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    std::fclose(f);
    return "";
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, png_uint_32(w), png_uint_32(h), 16, PNG_COLOR_TYPE_GRAY,
               interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, ptrs.data());  // does the Adam7 passes itself
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  std::fclose(f);
  return path;
}

// 16-bit gray, plain and Adam7-interlaced: read as 8-bit RGB with each sample's high byte
// (rounded), the same pixels either way.
TEST(Png, SixteenBitAndInterlacedRead) {
  const int w = 9, h = 7;
  std::vector<uint16_t> v;
  for (int i = 0; i < w * h; ++i) v.push_back(uint16_t(i * 1000));
  for (bool interlaced : {false, true}) {
    std::string p = write_gray16(interlaced ? "tauview_i16.png" : "tauview_16.png", w, h, v, interlaced);
    ASSERT_FALSE(p.empty());
    Image8 img = read_png(p);
    ASSERT_EQ(img.width, w);
    ASSERT_EQ(img.height, h);
    ASSERT_EQ(img.channels, 3);
    for (int i = 0; i < w * h; ++i) {
      const int want = int(std::lround(v[size_t(i)] / 257.0));
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.pixels[size_t(3 * i + c)], want, 1) << "pixel " << i << " interlaced " << interlaced;
    }
  }
}

TEST(Png, GarbageIsAnError) {
  EXPECT_THROW(decode_png({1, 2, 3}, "x"), Error);
  std::vector<uint8_t> b = encode_png(Image8{2, 2, 3, std::vector<uint8_t>(12, 9)});
  b.resize(b.size() - 20);
  EXPECT_THROW(decode_png(b, "x"), Error);
}

TEST(Pfm, RoundTripKeepsFloatsAndRowOrder) {
  ImageF img;
  img.width = 3, img.height = 2;
  img.rgb = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17.5f};
  auto p = (std::filesystem::temp_directory_path() / "tauview_test.pfm").string();
  write_pfm(p, img);
  ImageF back = read_pfm(p);
  EXPECT_EQ(back.rgb, img.rgb);
  std::filesystem::remove(p);
}

TEST(Composite, OverBackgroundWithoutClamping) {
  Frame f;
  f.resize(1, 1);
  f.rgba = {0.5f, 1.5f, 0, 0.25f};
  ImageF c = composite(f, {1, 0, 0.5f});
  EXPECT_FLOAT_EQ(c.rgb[0], 0.5f + 0.75f);
  EXPECT_FLOAT_EQ(c.rgb[1], 1.5f);
  EXPECT_FLOAT_EQ(c.rgb[2], 0.375f);
  Image8 b = to_8bit(c);
  EXPECT_EQ(b.pixels[0], 255);
  EXPECT_EQ(b.pixels[2], 96);
}

}  // namespace
}  // namespace tauview
