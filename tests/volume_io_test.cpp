#include "io/volume_io.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "error.h"
#include "test_util.h"

namespace tauview {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("tauview_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  std::string file(const std::string& name, const std::string& bytes) const {
    std::string p = (path / name).string();
    std::ofstream(p, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    return p;
  }
  std::string gz(const std::string& name, const std::string& bytes) const {
    std::string p = (path / name).string();
    gzFile f = gzopen(p.c_str(), "wb");
    gzwrite(f, bytes.data(), unsigned(bytes.size()));
    gzclose(f);
    return p;
  }
};

RawOptions raw(int64_t x, int64_t y, int64_t z, SampleType t = SampleType::u8) {
  RawOptions o;
  o.dims = std::array<int64_t, 3>{x, y, z};
  o.type = t;
  return o;
}

std::string message(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(RawReader, ReadsUint8WithXFastest) {
  TempDir d;
  std::string bytes;
  for (int i = 0; i < 2 * 3 * 4; ++i) bytes += char(i);
  Volume v = read_raw(d.file("v.raw", bytes), raw(2, 3, 4));
  EXPECT_EQ(v.dims, (std::array<int, 3>{2, 3, 4}));
  EXPECT_EQ(v.stored(v.index(1, 0, 0)), 1u);
  EXPECT_EQ(v.stored(v.index(0, 1, 0)), 2u);
  EXPECT_EQ(v.stored(v.index(0, 0, 1)), 6u);
  EXPECT_EQ(v.name, "v.raw");
}

TEST(RawReader, ReadsUint16InBothByteOrders) {
  TempDir d;
  std::string le, be;
  for (int i = 0; i < 8; ++i) {
    uint16_t val = uint16_t(1000 * i + 7);
    le += char(val & 0xFF), le += char(val >> 8);
    be += char(val >> 8), be += char(val & 0xFF);
  }
  RawOptions o = raw(2, 2, 2, SampleType::u16);
  Volume a = read_raw(d.file("le.raw", le), o);
  o.big_endian = true;
  Volume b = read_raw(d.file("be.raw", be), o);
  ASSERT_TRUE(a.is16);
  EXPECT_EQ(a.data16, b.data16);
  EXPECT_EQ(a.stored(7), 7007u);
}

TEST(RawReader, Int16AndFloat32KeepTheirDataValues) {
  TempDir d;
  std::string i16, f32;
  int16_t iv[8] = {-1000, -1, 0, 1, 2, 3, 500, 32767};
  float fv[8] = {-1.5f, 0, 0.25f, 1, 2, 3, 4, 10.5f};
  i16.assign(reinterpret_cast<const char*>(iv), sizeof iv);
  f32.assign(reinterpret_cast<const char*>(fv), sizeof fv);
  Volume a = read_raw(d.file("a.raw", i16), raw(2, 2, 2, SampleType::i16));
  for (int i = 0; i < 8; ++i) EXPECT_EQ(a.value(size_t(i)), iv[i]);
  Volume b = read_raw(d.file("b.raw", f32), raw(2, 2, 2, SampleType::f32));
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(b.value(size_t(i)), fv[i], 12.0 / 65535);
  float bad[8] = {0, 1, 2, NAN, 4, 5, 6, 7};
  std::string nan(reinterpret_cast<const char*>(bad), sizeof bad);
  std::string m = message([&] { read_raw(d.file("n.raw", nan), raw(2, 2, 2, SampleType::f32)); });
  EXPECT_NE(m.find("(1, 1, 0) is NaN"), std::string::npos) << m;
  bad[3] = 4, bad[6] = -INFINITY;
  std::string inf(reinterpret_cast<const char*>(bad), sizeof bad);
  m = message([&] { read_raw(d.file("i.raw", inf), raw(2, 2, 2, SampleType::f32)); });
  EXPECT_NE(m.find("(0, 1, 1) is infinite"), std::string::npos) << m;
}

TEST(RawReader, ReadsGzipThroughZlib) {
  TempDir d;
  std::string bytes(4 * 4 * 4, '\0');
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = char(i * 3);
  Volume a = read_raw(d.file("v.raw", bytes), raw(4, 4, 4));
  Volume b = read_raw(d.gz("v.raw.gz", bytes), raw(4, 4, 4));
  EXPECT_EQ(a.data8, b.data8);
}

TEST(RawReader, SizeMismatchSaysExpectedAndActualBytes) {
  TempDir d;
  std::string p = d.file("v.raw", std::string(100, 'x'));
  EXPECT_EQ(message([&] { read_raw(p, raw(4, 4, 4)); }),
            p + ": size mismatch: 4x4x4 uint8 expects 64 bytes, the file has 100");
  EXPECT_NE(message([&] { read_raw(p, raw(8, 8, 8, SampleType::u16)); }).find("expects 1024 bytes, the file has 100"),
            std::string::npos);
}

TEST(RawReader, TruncatedAndOversizedGzipAreErrors) {
  TempDir d;
  std::string p = d.gz("short.raw.gz", std::string(50, 'x'));
  EXPECT_NE(message([&] { read_raw(p, raw(4, 4, 4)); }).find("truncated"), std::string::npos);
  std::string q = d.gz("long.raw.gz", std::string(80, 'x'));
  EXPECT_NE(message([&] { read_raw(q, raw(4, 4, 4)); }).find("more than"), std::string::npos);
  std::string garbage = d.file("bad.raw.gz", "\x1f\x8b\x08\x00garbage-garbage-garbage");
  EXPECT_NE(message([&] { read_raw(garbage, raw(4, 4, 4)); }), "<no error>");
}

TEST(RawReader, AbsurdDimsAreErrorsNotAllocations) {
  TempDir d;
  std::string p = d.file("v.raw", std::string(64, 'x'));
  EXPECT_NE(message([&] { read_raw(p, raw(100000, 100000, 100000)); }).find("needs more memory"), std::string::npos);
  EXPECT_NE(message([&] { read_raw(p, raw(int64_t(1) << 40, 2, 2)); }).find("absurdly large"), std::string::npos);
  EXPECT_NE(message([&] { read_raw(p, raw(1, 8, 8)); }).find("at least 2"), std::string::npos);
  EXPECT_NE(message([&] { read_raw(p, raw(0, 8, 8)); }).find("at least 2"), std::string::npos);
  RawOptions none;
  EXPECT_NE(message([&] { read_raw(p, none); }).find("--dims"), std::string::npos);
}

TEST(RawReader, MissingFileAndDirectory) {
  EXPECT_EQ(message([] { read_raw("/nonexistent/v.raw", raw(2, 2, 2)); }), "/nonexistent/v.raw: no such file");
  TempDir d;
  EXPECT_NE(message([&] { read_raw(d.path.string(), raw(2, 2, 2)); }).find("is a directory"), std::string::npos);
  // Devices and FIFOs would never end (or block in gzopen until a writer comes): refused.
  EXPECT_EQ(message([] { read_raw("/dev/zero", raw(2, 2, 2)); }), "/dev/zero: not a regular file");
  const std::string fifo = (d.path / "v.raw.gz").string();
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_EQ(message([&] { read_raw(fifo, raw(2, 2, 2)); }), fifo + ": not a regular file");
}

TEST(Builtins, AreKnownAndWellFormed) {
  for (const std::string& n : builtin_names()) {
    Volume v = load_volume("builtin:" + n, {});
    EXPECT_NO_THROW(validate(v, n));
    ValueRange r = value_range(v);
    EXPECT_LT(r.min, r.max) << n;
  }
  EXPECT_NE(message([] { load_volume("builtin:nope", {}); }).find("known: nested-spheres, marschner-lobb, ramp, knot"), std::string::npos);
  Volume ml = make_builtin("marschner-lobb");
  EXPECT_EQ(ml.dims, (std::array<int, 3>{64, 64, 64}));
}

TEST(Builtins, MarschnerLobbMatchesItsFormula) {
  // rho(0, 0, 0) = (1 - 0 + 0.25 (1 + cos(2 pi 6 cos 0))) / 2.5 = 0.6 -> the centre voxel is
  // near (63 is odd, so no voxel sits exactly at 0: check a corner, x = y = z = -1).
  Volume v = make_builtin("marschner-lobb");
  // At (-1, -1, -1): r = sqrt 2, sin(-pi/2) = -1, rho_r = cos(12 pi cos(pi sqrt2 / 2)).
  const double pi = 3.14159265358979323846;
  double rho = (1 + 1 + 0.25 * (1 + std::cos(12 * pi * std::cos(pi * std::sqrt(2.0) / 2)))) / 2.5;
  EXPECT_NEAR(v.stored(v.index(0, 0, 0)), std::clamp(rho, 0.0, 1.0) * 255, 0.51);
}

TEST(SharedData, NeghipReads) {
  std::string p;
  if (!test::shared_file("data/neghip_64x64x64_uint8.raw", p)) GTEST_SKIP() << "no ../shared/data";
  Volume v = read_raw(p, raw(64, 64, 64));
  ValueRange r = value_range(v);
  EXPECT_EQ(r.min, 0);
  EXPECT_GT(r.max, 200);
}

}  // namespace
}  // namespace tauview
