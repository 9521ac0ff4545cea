// SIMD kernels by ISA, and the baseline-ISA helpers they share (see simd_internal.h).
#include <algorithm>
#include <limits>

#include "simd_internal.h"

namespace tauview {

namespace simd {

KernelTables kernel_tables(const KernelContext& c) {
  const BakedTables& t = *c.tables;
  KernelTables k;
  k.size = t.size;
  k.summed = t.summed.empty() ? nullptr : &t.summed[0].r;
  k.point = t.point.empty() ? nullptr : &t.point[0].r;
  k.color_tau = t.color_tau.empty() ? nullptr : &t.color_tau[0].r;
  k.full = t.full.empty() ? nullptr : &t.full[0].r;
  k.moment = t.moment.empty() ? nullptr : &t.moment[0].r;
  k.full_back = t.full_back.empty() ? nullptr : &t.full_back[0].r;
  k.full_lit = t.full_lit.empty() ? nullptr : &t.full_lit[0].r;
  k.empty = c.ess && !c.ess->empty.empty() ? c.ess->empty.data() : nullptr;
  k.threshold = c.threshold;
  if (c.threshold >= 0 && t.cell_prefix.size() == size_t(t.size) + 1) {
    // The first cell i with cell_prefix[i + 1] > 0 (none: every segment is empty).
    const auto first = std::upper_bound(t.cell_prefix.begin() + 1, t.cell_prefix.end(), 0u);
    const float lo = first == t.cell_prefix.end() ? float(t.size) : float(first - t.cell_prefix.begin() - 1);
    k.threshold = std::max(k.threshold, lo);
  }
  return k;
}

bool indices_fit(const KernelContext& c) {
  // Largest index a gather forms, in its own units (bytes for plain uint8, elements for plain
  // uint16, 64-bit words for redundant uint8, 32-bit words for redundant uint16), plus slack.
  const uint64_t voxels = uint64_t(c.nx) * uint64_t(c.ny) * uint64_t(c.nz);
  const uint64_t cells = uint64_t(c.nx - 1) * uint64_t(c.ny - 1) * uint64_t(c.nz - 1);
  uint64_t top = c.red16 ? cells * 4 : c.red8 ? cells : voxels;
  // Table rows: preint-full indexes size^2 entries of 4 floats.
  uint64_t table = uint64_t(c.tables->size) * uint64_t(c.tables->size) * 4;
  return top + 16 < uint64_t(std::numeric_limits<int32_t>::max()) &&
         table < uint64_t(std::numeric_limits<int32_t>::max());
}

}  // namespace simd

TileKernel simd_kernel(Isa isa) {
  switch (isa) {
#ifdef TAUVIEW_HAVE_SSE4
    case Isa::sse4: return simd_sse4::tile;
#endif
#ifdef TAUVIEW_HAVE_AVX2
    case Isa::avx2: return simd_avx2::tile;
#endif
#ifdef TAUVIEW_HAVE_AVX512
    case Isa::avx512: return simd_avx512::tile;
#endif
    default: return nullptr;
  }
}

}  // namespace tauview
