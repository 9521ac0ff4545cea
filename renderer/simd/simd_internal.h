// Shared between simd_dispatch.cpp (compiled for the baseline ISA) and the per-ISA kernels.
//
// The per-ISA translation units are compiled with -mavx2/-mavx512f..., so they must not emit
// out-of-line copies of inline functions that baseline code also uses (the linker could keep
// the AVX-512 copy for everyone). They therefore call the scalar helpers of kernel.h only
// through the non-inline wrappers below, and keep their own code in anonymous namespaces.
#pragma once

#include <cstdint>

#include "../kernel.h"

namespace tauview::simd {

// Raw table pointers (float views of the Rgba arrays; null when a table is absent).
struct KernelTables {
  const float* summed = nullptr;
  const float* point = nullptr;
  const float* color_tau = nullptr;
  const float* full = nullptr;
  const float* moment = nullptr;     // shading's first-moment table
  const float* full_back = nullptr;  // shaded preint-full's back-weighted 2D table
  const float* full_lit = nullptr;   // full and full_back interleaved (BakedTables::full_lit)
  int size = 0;
  const uint8_t* empty = nullptr;  // ESS map (c.ess->empty), null when ESS is off
  // The threshold rule's table coordinate (c.threshold, -1 when off), raised to the first table
  // cell on which any table is non-zero: a segment whose values lie below it reads only empty
  // cells, whose entries are exactly 0 (BakedTables::cell_prefix, the guarantee the ESS map
  // rests on), so skipping it changes no pixel. table1.json: opacity 0 from the threshold 32 to
  // 52, a third of the segments the rule classified.
  float threshold = -1;
};
KernelTables kernel_tables(const KernelContext& c);

// Whether every voxel/cell index of this volume fits the 32-bit gather indices (else the
// kernels fall back to the scalar loop).
bool indices_fit(const KernelContext& c);

}  // namespace tauview::simd

namespace tauview::simd_sse4 {
void tile(const KernelContext& c, const Tile& tile, float* out, TileStats& stats);
}
namespace tauview::simd_avx2 {
void tile(const KernelContext& c, const Tile& tile, float* out, TileStats& stats);
}
namespace tauview::simd_avx512 {
void tile(const KernelContext& c, const Tile& tile, float* out, TileStats& stats);
}
