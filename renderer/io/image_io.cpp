#include "image_io.h"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "../error.h"

namespace tauview {

ImageF composite(const Frame& f, std::array<float, 3> bg) {
  ImageF img;
  img.width = f.width, img.height = f.height;
  img.rgb.resize(size_t(f.width) * f.height * 3);
  for (size_t i = 0; i < size_t(f.width) * f.height; ++i) {
    const float* p = &f.rgba[i * 4];
    float t = 1.0f - p[3];
    for (int c = 0; c < 3; ++c) img.rgb[i * 3 + size_t(c)] = p[c] + t * bg[size_t(c)];
  }
  return img;
}

Image8 to_8bit(const ImageF& img) {
  Image8 out;
  out.width = img.width, out.height = img.height, out.channels = 3;
  out.pixels.resize(img.rgb.size());
  for (size_t i = 0; i < img.rgb.size(); ++i) {
    float v = img.rgb[i];
    if (!(v > 0)) v = 0;  // also NaN
    out.pixels[i] = uint8_t(std::lround(std::min(v, 1.0f) * 255.0f));
  }
  return out;
}

namespace {

void write_file(const std::string& path, const void* data, size_t n) {
  std::ofstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot write file");
  f.write(static_cast<const char*>(data), std::streamsize(n));
  if (!f) throw Error(path + ": write error");
}

// libpng's simplified API for writing: 8-bit RGB or RGBA as given, no conversion.
struct PngImage {
  png_image img{};
  PngImage() { img.version = PNG_IMAGE_VERSION; }
  ~PngImage() { png_image_free(&img); }
  PngImage(const PngImage&) = delete;
  PngImage& operator=(const PngImage&) = delete;
};

}  // namespace

std::vector<uint8_t> encode_png(const Image8& img) {
  if (img.width < 1 || img.height < 1 || (img.channels != 3 && img.channels != 4) ||
      img.pixels.size() != size_t(img.width) * size_t(img.height) * size_t(img.channels))
    throw Error("encode_png: bad image");
  PngImage p;
  p.img.width = png_uint_32(img.width);
  p.img.height = png_uint_32(img.height);
  p.img.format = img.channels == 4 ? PNG_FORMAT_RGBA : PNG_FORMAT_RGB;
  png_alloc_size_t size = 0;
  if (!png_image_write_get_memory_size(p.img, size, 0, img.pixels.data(), 0, nullptr))
    throw Error(std::string("encode_png: ") + p.img.message);
  std::vector<uint8_t> out(size);
  if (!png_image_write_to_memory(&p.img, out.data(), &size, 0, img.pixels.data(), 0, nullptr))
    throw Error(std::string("encode_png: ") + p.img.message);
  out.resize(size);
  return out;
}

void write_png(const std::string& path, const Image8& img) {
  auto b = encode_png(img);
  write_file(path, b.data(), b.size());
}


void write_pfm(const std::string& path, const ImageF& img) {
  // PFM rows run bottom to top; -1.0 marks little-endian floats.
  std::string header = "PF\n" + std::to_string(img.width) + " " + std::to_string(img.height) + "\n-1.0\n";
  std::vector<float> rows(img.rgb.size());
  const size_t row = size_t(img.width) * 3;
  for (int y = 0; y < img.height; ++y)
    std::copy_n(&img.rgb[size_t(img.height - 1 - y) * row], row, &rows[size_t(y) * row]);
  std::string out = header;
  out.append(reinterpret_cast<const char*>(rows.data()), rows.size() * sizeof(float));
  write_file(path, out.data(), out.size());
}


}  // namespace tauview
