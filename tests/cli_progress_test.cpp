// The console progress bar the CLI draws while loading (render, info, convert): nothing for
// quick loads, one redrawn line, cleared at the end so an error that follows stays one line.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <string>

#include "cli.h"
#include "error.h"

using tauview::cli::ConsoleProgress;

namespace {

// Runs f with a ConsoleProgress drawing into a temporary file; returns what was written.
template <class F>
std::string drawn(const std::string& label, double delay_s, F&& f) {
  std::FILE* out = std::tmpfile();
  EXPECT_NE(out, nullptr);
  {
    ConsoleProgress bar(label, out, delay_s);
    f(bar.callback());
  }
  std::string text;
  std::rewind(out);
  for (int c; (c = std::fgetc(out)) != EOF;) text += char(c);
  std::fclose(out);
  return text;
}

bool ends_with(const std::string& s, const std::string& e) {
  return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
}

// The X,Y,Z option values (app/cli.h).
TEST(Parse, DimsAndVectors) {
  EXPECT_EQ(tauview::cli::parse_dims("64,32,16", "--dims"), (std::array<int64_t, 3>{64, 32, 16}));
  EXPECT_THROW(tauview::cli::parse_dims("64,32", "--dims"), tauview::Error);
  EXPECT_THROW(tauview::cli::parse_dims("64,32,16,8", "--dims"), tauview::Error);
  EXPECT_THROW(tauview::cli::parse_dims("64,x,16", "--dims"), tauview::Error);
  EXPECT_THROW(tauview::cli::parse_dims("64,-1,16", "--dims"), tauview::Error);
  EXPECT_THROW(tauview::cli::parse_dims("99999999999999999999,1,1", "--dims"), tauview::Error);
  tauview::Vec3 s = tauview::cli::parse_vec3("1,0.5,2e0", "--spacing");
  EXPECT_EQ(s.y, 0.5);
  EXPECT_THROW(tauview::cli::parse_vec3("1,nan,2", "--spacing"), tauview::Error);
}

}  // namespace

TEST(ConsoleProgress, QuickLoadsDrawNothing) {
  EXPECT_EQ(drawn("loading v.raw", 1000,
                  [](const tauview::Progress& p) {
                    p(0.5);
                    p(1.0);
                  }),
            "");
}

TEST(ConsoleProgress, DrawsABarAndClearsTheLineAtTheEnd) {
  std::string t = drawn("loading v.raw", 0, [](const tauview::Progress& p) {
    p(0.5);
    p(1.0);  // always drawn, however soon after the last update
  });
  const std::string half =
      "\rloading v.raw [" + std::string(15, '#') + std::string(15, ' ') + "]  50%";
  const std::string full = "\rloading v.raw [" + std::string(30, '#') + "] 100%";
  EXPECT_EQ(t.rfind(half, 0), 0u) << t;
  EXPECT_TRUE(ends_with(t, full + "\r\033[K")) << t;
  EXPECT_EQ(t.find('\n'), std::string::npos);
}

TEST(ConsoleProgress, LongLabelsKeepTheirEnd) {
  const std::string label =
      "loading /a/very/long/path/to/some/folder/with/a/volume_512x512x512_uint16.raw";
  std::string t = drawn(label, 0, [](const tauview::Progress& p) { p(1.0); });
  const std::string shown = "..." + label.substr(label.size() - 37);
  EXPECT_EQ(t.rfind("\r" + shown + " [", 0), 0u) << t;
}

TEST(ConsoleProgress, OffWhenStderrIsNotATerminal) {
  if (isatty(2)) GTEST_SKIP() << "stderr is a terminal here";
  ConsoleProgress bar("loading v.raw");
  EXPECT_FALSE(bar.callback());
}
