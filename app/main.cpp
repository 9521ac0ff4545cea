// tauview: the command-line front end. `tauview [VOLUME]` opens the viewer; subcommands render,
// info and bench run headless. Input errors become one line on stderr and exit code 1.
#include <cstdio>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "commands.h"
#include "error.h"

namespace {

void print_usage() {
  std::printf(
      "usage: tauview [VOLUME] [options]           open the viewer (default: a built-in volume)\n"
      "       tauview render VOLUME -o OUT.png|pfm render one image headless\n"
      "       tauview info VOLUME...               dims, type, spacing, value range, histogram\n"
      "       tauview bench [options]              the paper's Table 1 benchmark\n"
      "       tauview convert IN OUT.nrrd|.mha     save any readable volume\n"
      "VOLUME is a file (raw needs --dims and --type unless named NAME_XxYxZ_TYPE.raw; .gz is read\n"
      "through zlib) or builtin:NAME\n"
      "(builtin:nested-spheres, builtin:marschner-lobb, builtin:ramp, builtin:knot).\n"
      "Run 'tauview COMMAND --help' for the options of a command.\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (!args.empty() && (args[0] == "--help" || args[0] == "-h" || args[0] == "help")) {
      print_usage();
      return 0;
    }
    std::string cmd = args.empty() ? "" : args[0];
    std::vector<std::string> rest(args.begin() + (args.empty() ? 0 : 1), args.end());
    if (cmd == "render") return tauview::cmd_render(rest);
    if (cmd == "info") return tauview::cmd_info(rest);
    if (cmd == "bench") return tauview::cmd_bench(rest);
    if (cmd == "view") return tauview::cmd_view(rest);
    if (cmd == "convert") return tauview::cmd_convert(rest);
    return tauview::cmd_view(args);
  } catch (const tauview::Error& e) {
    std::fprintf(stderr, "tauview: %s\n", e.what());
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "tauview: out of memory\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tauview: %s\n", e.what());
  }
  return 1;
}
