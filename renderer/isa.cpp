// ISA names (render.h): apart from render.cpp so that code which only names an ISA (the session
// format and its fuzz target) does not link the kernels.
#include <string>

#include "error.h"
#include "render.h"

namespace tauview {

const char* isa_name(Isa i) {
  switch (i) {
    case Isa::scalar: return "scalar";
    case Isa::sse4: return "sse4";
    case Isa::avx2: return "avx2";
    case Isa::avx512: return "avx512";
    case Isa::automatic: return "auto";
  }
  return "?";
}

Isa parse_isa(const std::string& name) {
  for (Isa i : {Isa::scalar, Isa::sse4, Isa::avx2, Isa::avx512, Isa::automatic})
    if (name == isa_name(i)) return i;
  throw Error("unknown ISA '" + name + "' (expected scalar, sse4, avx2, avx512 or auto)");
}

}  // namespace tauview
