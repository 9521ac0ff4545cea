// The tests' image readers: PNG through libpng's classic API, and our PFM. They live here, not in
// the renderer's io library, because only tests read images back (the commands only write
// them: renderer/io/image_io.h).
#include "image_read.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "error.h"

namespace tauview {

namespace {

std::vector<uint8_t> read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw Error(path + ": cannot open file");
  std::vector<uint8_t> b((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return b;
}

// libpng's classic reading API, from memory. Its errors longjmp back to decode_into(); the
// message is kept here. (The simplified png_image API misplaces rows of 16-bit interlaced
// images in libpng 1.6.39, so it is used for writing only.)
struct PngReader {
  const std::vector<uint8_t>* bytes = nullptr;
  size_t pos = 0;
  char message[256] = "";
};

void png_read_bytes(png_structp png, png_bytep out, size_t n) {
  auto* r = static_cast<PngReader*>(png_get_io_ptr(png));
  if (n > r->bytes->size() - r->pos) png_error(png, "unexpected end of file");
  std::memcpy(out, r->bytes->data() + r->pos, n);
  r->pos += n;
}

void png_fail(png_structp png, png_const_charp msg) {
  auto* r = static_cast<PngReader*>(png_get_error_ptr(png));
  std::snprintf(r->message, sizeof r->message, "%s", msg);
  png_longjmp(png, 1);
}

void png_ignore_warning(png_structp, png_const_charp) {}

// Fills `out` (sized by `size`, called once the dimensions are known). Returns false with
// r.message set on any error. Everything with a destructor lives outside this function, as
// longjmp skips destructors.
bool decode_into(PngReader& r, Image8& out) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &r, png_fail, png_ignore_warning);
  if (!png) return std::snprintf(r.message, sizeof r.message, "out of memory"), false;
  png_infop info = png_create_info_struct(png);
  png_bytep* volatile rows = nullptr;  // set after setjmp, read after a longjmp
  if (setjmp(png_jmpbuf(png))) {
    std::free(rows);
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  if (!info) png_error(png, "out of memory");
  png_set_read_fn(png, &r, png_read_bytes);
  png_read_info(png, info);
  const png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
  if (w > 65536 || h > 65536) png_error(png, "larger than 65536 pixels per side");
  // Any PNG to 8-bit RGB(A): palette and low bit depths expanded, 16 bits scaled, gray copied
  // to RGB, tRNS made an alpha channel, Adam7 passes merged.
  png_set_expand(png);
  png_set_scale_16(png);
  png_set_gray_to_rgb(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  if (channels != 3 && channels != 4) png_error(png, "unexpected channel count");
  out.width = int(w), out.height = int(h), out.channels = channels;
  out.pixels.resize(size_t(w) * size_t(h) * size_t(channels));
  rows = static_cast<png_bytep*>(std::malloc(sizeof(png_bytep) * h));
  if (!rows) png_error(png, "out of memory");
  for (png_uint_32 y = 0; y < h; ++y) rows[y] = out.pixels.data() + size_t(y) * size_t(w) * size_t(channels);
  png_read_image(png, rows);
  png_read_end(png, nullptr);  // the chunks after the image data, CRCs included
  std::free(rows);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

Image8 decode_png(const std::vector<uint8_t>& b, const std::string& what) {
  PngReader r;
  r.bytes = &b;
  if (b.size() < 8 || png_sig_cmp(b.data(), 0, 8) != 0) throw Error(what + ": not a PNG file");
  Image8 out;
  if (!decode_into(r, out)) throw Error(what + ": corrupt PNG (" + r.message + ")");
  return out;
}

Image8 read_png(const std::string& path) { return decode_png(read_file(path), path); }

ImageF read_pfm(const std::string& path) {
  auto b = read_file(path);
  std::string s(b.begin(), b.end());
  std::istringstream in(s);
  std::string magic;
  int w = 0, h = 0;
  double scale = 0;
  in >> magic >> w >> h >> scale;
  if (magic != "PF" || w <= 0 || h <= 0 || scale >= 0) throw Error(path + ": not a little-endian RGB PFM");
  in.get();
  size_t off = size_t(in.tellg());
  size_t row = size_t(w) * 3;
  if (b.size() < off + row * h * 4) throw Error(path + ": truncated PFM");
  ImageF img;
  img.width = w, img.height = h;
  img.rgb.resize(row * h);
  for (int y = 0; y < h; ++y)
    std::memcpy(&img.rgb[size_t(h - 1 - y) * row], &b[off + size_t(y) * row * 4], row * 4);
  return img;
}

}  // namespace tauview
