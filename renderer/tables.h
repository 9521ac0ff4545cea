// Baking a transfer function into the kernel's tables (STYLE: kernel inputs are plain structs,
// baked once per change; the per-sample code never sees a std::vector or a virtual call).
//
// Table coordinates: entry i of an N-entry table holds data value lo + i (hi - lo) / (N - 1)
// for the data window [lo, hi]. A stored sample q maps to u = q * coord_scale + coord_offset,
// clamped to [0, N - 1]. For uint8 data the default window is [0, 255], so with N = 256 the table
// index is the data value itself, as in the paper; other types default to their value range.
//
// Between entries every table is read by linear interpolation (never by rounding u, which
// moves thin features: see PERFORMANCE.md).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "transfer_function.h"

namespace tauview {

struct Volume;

struct Rgba {
  float r = 0, g = 0, b = 0, a = 0;
};

enum class Method { standard, preint, preint_simple, preint_exact, preint_full, reference };
const char* method_name(Method m);
// Throws Error for an unknown name.
Method parse_method(const std::string& name);
inline constexpr Method kAllMethods[] = {Method::standard,     Method::preint,
                                         Method::preint_simple, Method::preint_exact,
                                         Method::preint_full,  Method::reference};

struct DataWindow {
  double lo = 0, hi = 255;
  bool operator==(const DataWindow&) const = default;
};
// Default window: [0, 255] for 8-bit storage of uint8 data, else the value range.
DataWindow default_window(const Volume& v);

// What bake() builds. Application code gets these only from bake_params() (render.h), which
// the settings model's bake_params_for() (app/settings/settings.h) calls, so the method ->
// tables and shading -> moment-table rules live in one place; tests set fields by hand to probe
// one table at a time.
struct BakeParams {
  int size = 256;                    // 256, 1024 or 4096 (preint-full's 2D tables: 256 or 1024)
  double step = 1.0;                 // sample distance d in world units
  std::optional<double> threshold;   // data value; segments with s_max below it are skipped
  DataWindow window;
  bool full_table = false;           // build the 2D self-attenuating table (preint-full)
  bool full_back_table = false;      // and its back-weighted companion (full_back, for lighting)
  bool moments = false;              // build the first-moment table (shading: lighting.h)
};

struct BakedTables {
  BakedTables() = default;
  BakedTables(const BakedTables&) = default;
  BakedTables(BakedTables&&) = default;
  BakedTables& operator=(const BakedTables&) = default;
  BakedTables& operator=(BakedTables&&) = default;
  // Hands the 2D tables' storage (full, full_back, full_lit) to the next bake() of the same
  // size (tables.cpp: a TF edit bakes while the previous tables are still drawn, and baking
  // shaded preint-full into 4 MiB of fresh pages cost 2-4 ms of page faults per edit).
  ~BakedTables();

  int size = 0;
  float step = 0;
  DataWindow window;
  // Set by bake_for(volume): u = stored * coord_scale + coord_offset.
  float coord_scale = 1, coord_offset = 0;
  // Segments whose s_max (table coordinate) is below this are skipped; -1 when off.
  float threshold_coord = -1;
  // tau is treated as zero for u < zero_below (the threshold, rounded up to a table entry), so
  // that skipping by s_max is exact.
  int zero_below = 0;

  // eq. (3) with d multiplied in: {K_r, K_g, K_b, T}(u) = d * integral_0^u {c tau, tau}.
  std::vector<Rgba> summed;
  // Post-classification: {c alpha, alpha} with alpha = 1 - exp(-tau d) at each entry.
  std::vector<Rgba> point;
  // {c, tau d} at each entry: for the exact partial last segment of a ray.
  std::vector<Rgba> color_tau;
  // preint-full: Engel et al.'s table, [front * size + back] -> {C, alpha} for length d, with
  // self-attenuation (full_table() below). size^2 entries of 16 bytes: 1 MiB at 256 entries,
  // 16 MiB at 1024, 256 MiB at 4096.
  std::vector<Rgba> full;
  // Interpolated pre-integrated lighting (Lum, Wilson and Ma 2004), beside `full` when
  // BakeParams::full_back_table: [front * size + back] -> {C_back, alpha_back}, the integrals
  // of `full` with the emission weighted by x / d (x the distance from the front sample):
  //   C_back = integral_0^d (x/d) c tau e^{-integral_0^x tau} dx,
  //   alpha_back = integral_0^d (x/d) tau e^{-integral_0^x tau} dx.
  // With the lighting factor I(x) linear from I_f at the front sample to I_b at the back one,
  // the lit segment is
  //   C_lit = I_f (C - C_back) + I_b C_back      (colour: full.rgb, full_back.rgb)
  // and a term added uncoloured (specular) weights the opacity the same way:
  //   S_lit = S_f (alpha - alpha_back) + S_b alpha_back.
  // Same memory as `full`; a constant I gives back `full` exactly.
  std::vector<Rgba> full_back;
  // The two interleaved for the SIMD kernels, beside them when both are built: entry
  // [2 (front * size + back)] is full's, the next one full_back's, so that a shaded segment's
  // four bilinear corners of both tables lie in two runs of 64 bytes instead of four of 32 (2x
  // the memory of `full`).
  std::vector<Rgba> full_lit;
  // Shading (interpolated pre-integrated lighting, Lum et al. 2004): the first moment of the
  // summed table, {M_r, M_g, M_b, M_T}(u) = d * integral_0^u s {c tau, tau}(s) ds, with the
  // threshold's zeros as in `summed`. Empty unless BakeParams::moments.
  std::vector<Rgba> moment;
  // cell_prefix[i] = number of cells [j, j+1], j < i, on which any table is non-zero; an ESS
  // value range [a, b] is empty when no cell it reads is non-zero.
  std::vector<uint32_t> cell_prefix;

  // The table cell a lookup at table coordinate u reads (both its endpoints): min(floor(u),
  // size - 2), clamped at 0.
  int cell_at(float u) const;
  // Table cells a segment with values in [u_lo, u_hi] (table coordinates) can read.
  bool range_is_empty(float u_lo, float u_hi) const;
  // Table coordinate of a data value (unclamped).
  double coord_of(double value) const;
};

// Throws Error when the size is not 256/1024/4096, the step not positive, or the window empty.
BakedTables bake(const TransferFunction& tf, const BakeParams& p);
// Fills t.moment for t (built by bake() from the same tf and p).
void bake_moments(const TransferFunction& tf, const BakeParams& p, BakedTables& t);
// bake() plus the storage-to-table map of this volume (and the moments when p.moments).
BakedTables bake_for(const TransferFunction& tf, const BakeParams& p, const Volume& v);

// [SECTION] preint-full's 2D tables (tables_full.cpp)

// The double-precision running integrals behind BakedTables::summed: 4 per entry
// {K_r, K_g, K_b, T}(i) = d * integral_0^i {c tau, tau}, the threshold folded in.
std::vector<double> summed_integrals(const TransferFunction& tf, const BakeParams& p);
// From those integrals (n entries, T[4 i + channel]): the self-attenuated table `full` and the
// back-weighted `full_back`, in O(n^2) (incremental subrange integration, rows from the
// previous row; tables_full.cpp has the derivation). Between entries the TF is taken as the
// summed table's cell average, so a segment between entries f and b crosses |b - f| homogeneous
// pieces of d / |b - f| each, composited exactly; f == b takes the cell [f, f+1] (the last
// entry the last cell). One core, AVX2 clone, on the shared 2-core VM (2026-12-18): full_table
// 0.5-0.6 ms for 256 entries, 20-27 ms for 1024, 0.85 s for 4096 (which bake() refuses: 256
// MiB); full_back_table about 2.5x that. docs/bench.md has the bench's figures.
std::vector<Rgba> full_table(const double* T, int n);
std::vector<Rgba> full_back_table(const double* T, int n);
// The same into table (n^2 entries; every one is written, whatever it held).
void full_table_into(const double* T, int n, std::vector<Rgba>& table);
void full_back_table_into(const double* T, int n, std::vector<Rgba>& table);
// bake() then replaces the diagonal (f == b, a segment of one value) by the TF's own value at
// the entry, {c, x = tau d} from color_tau: {c (1 - e^-x), 1 - e^-x}, or back-weighted
// {c q(x), q(x)}, q(x) = (1 - e^-x (1 + x)) / x. The cell to the right, which full_table()
// puts there, is the TF half an entry up: read bilinearly, every segment shorter than an entry
// (most of them as d shrinks) took the TF about a third of an entry too high on average, a bias
// that does not shrink with d (the preint-full error floor on bonsai, docs/lighting.md). With
// the point diagonal the bilinear read of a short segment is exact for a linear TF.
void set_point_diagonal(std::vector<Rgba>& table, const std::vector<Rgba>& color_tau, bool back);

}  // namespace tauview
