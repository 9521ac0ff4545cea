// ITK reads leave the process's stderr alone: another thread's messages written while ITK reads
// (good and bad files of every ITK format) all arrive, and ITK's own diagnostics do not (our
// contract is one line per error, printed by the caller). The ITK reader once pointed fd 2 at
// /dev/null during each read, which swallowed the viewer's other threads' errors.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <fstream>
#include <string>
#include <thread>

#include "error.h"
#include "io/itk_reader.h"
#include "io/volume_io.h"
#include "io_test_util.h"

namespace tauview {
namespace {

// A 4 x 3 x 2 ASCII NRRD and files that make each ITK reader fail (and, before, print).
std::vector<std::string> fixtures(const iotest::TempDir& dir) {
  std::string values;
  for (int i = 0; i < 24; ++i) values += std::to_string(i * 10) + " ";
  return {dir.file("good.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3 2\nencoding: ascii\n\n" + values + "\n"),
          dir.file("good.mha", "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementType = MET_UCHAR\n"
                               "ElementDataFile = LOCAL\n" + std::string(24, '\x07')),
          dir.file("garbage.mha", "ObjectType = Image\nNDims = 3\n"),
          dir.file("garbage.nii", "not a nifti file at all"),
          dir.file("bad.nrrd", "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 4 3\nencoding: ascii\n\n1 2 3\n"),
          dir.file("bad.vtk", "# vtk DataFile Version 3.0\nx\nBINARY\nDATASET STRUCTURED_POINTS\nDIMENSIONS 4 3\n"),
          dir.file("bad.dcm", std::string(128, '\0') + "DICM" + std::string(64, '\x01'))};
}

TEST(ItkStderr, OtherThreadsMessagesDuringReadsArriveAndItkPrintsNothing) {
  if (!itk_available()) GTEST_SKIP() << "tauview was built without ITK";
  iotest::TempDir dir;
  const std::vector<std::string> files = fixtures(dir);
  const std::string log = dir.name("stderr.txt");
  std::fflush(stderr);
  const int saved = dup(2);
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  ASSERT_GE(saved, 0);
  ASSERT_GE(fd, 0);
  dup2(fd, 2);
  close(fd);

  constexpr int kLines = 400;
  std::atomic<bool> started{false}, done{false};
  std::thread writer([&] {
    started = true;
    for (int i = 0; i < kLines; ++i) {
      std::fprintf(stderr, "other thread %d\n", i);
      std::fflush(stderr);
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    done = true;
  });
  while (!started) std::this_thread::yield();
  int reads = 0, failures = 0;
  while (!done || reads < 2 * int(files.size())) {
    const std::string& f = files[size_t(reads) % files.size()];
    try {
      load_volume(f, RawOptions{});
    } catch (const Error&) {
      ++failures;
    }
    ++reads;
  }
  writer.join();
  std::fflush(stderr);
  dup2(saved, 2);
  close(saved);

  // Every line of the other thread, in order, and nothing else (a short message on failure).
  std::ifstream in(log);
  std::string line, foreign;
  int next = 0;
  while (std::getline(in, line)) {
    if (line == "other thread " + std::to_string(next)) ++next;
    else if (foreign.empty()) foreign = line;
  }
  EXPECT_EQ(next, kLines) << "lines of the other thread lost (" << reads << " reads)";
  EXPECT_EQ(foreign, "") << "ITK printed on stderr";
  EXPECT_GT(failures, 0);
  EXPECT_LT(failures, reads) << "the good files must read";
}

}  // namespace
}  // namespace tauview
