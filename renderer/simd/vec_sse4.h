// SSE4.1/4.2 vector wrapper for kernel_impl-inl.h: 4 float lanes (the paper's SSE width).
// SSE has no gathers: lanes are loaded one by one. Included only by kernel_sse4.cpp.
#include <smmintrin.h>

inline constexpr int W = 4;
inline constexpr int kPacketW = 2, kPacketH = 2;

struct F { __m128 v; };
struct I { __m128i v; };
struct M { __m128 v; };

inline F fset(float x) { return {_mm_set1_ps(x)}; }
inline I iset(int x) { return {_mm_set1_epi32(x)}; }
inline F fload(const float* p) { return {_mm_load_ps(p)}; }
inline I iload(const int* p) { return {_mm_load_si128(reinterpret_cast<const __m128i*>(p))}; }
inline void fstore(float* p, F a) { _mm_store_ps(p, a.v); }
inline void istore(int* p, I a) { _mm_store_si128(reinterpret_cast<__m128i*>(p), a.v); }

inline F operator+(F a, F b) { return {_mm_add_ps(a.v, b.v)}; }
inline F operator-(F a, F b) { return {_mm_sub_ps(a.v, b.v)}; }
inline F operator*(F a, F b) { return {_mm_mul_ps(a.v, b.v)}; }
inline F operator/(F a, F b) { return {_mm_div_ps(a.v, b.v)}; }
inline F vmin(F a, F b) { return {_mm_min_ps(a.v, b.v)}; }
inline F vmax(F a, F b) { return {_mm_max_ps(a.v, b.v)}; }
inline I operator+(I a, I b) { return {_mm_add_epi32(a.v, b.v)}; }
inline I operator*(I a, I b) { return {_mm_mullo_epi32(a.v, b.v)}; }
inline I operator&(I a, I b) { return {_mm_and_si128(a.v, b.v)}; }
inline I imin(I a, I b) { return {_mm_min_epi32(a.v, b.v)}; }
template <int n> inline I srl(I a) { return {_mm_srli_epi32(a.v, n)}; }
template <int n> inline I sra(I a) { return {_mm_srai_epi32(a.v, n)}; }
template <int n> inline I sll(I a) { return {_mm_slli_epi32(a.v, n)}; }
inline F to_f(I a) { return {_mm_cvtepi32_ps(a.v)}; }
inline I trunc_i(F a) { return {_mm_cvttps_epi32(a.v)}; }
inline I as_i(F a) { return {_mm_castps_si128(a.v)}; }
inline F as_f(I a) { return {_mm_castsi128_ps(a.v)}; }
inline I shl23(I a) { return {_mm_slli_epi32(a.v, 23)}; }
inline F round_near(F a) { return {_mm_round_ps(a.v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)}; }
inline F round_down(F a) { return {_mm_round_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)}; }
inline F vsqrt(F a) { return {_mm_sqrt_ps(a.v)}; }
inline F vabs(F a) { return {_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)}; }

inline M operator<(F a, F b) { return {_mm_cmplt_ps(a.v, b.v)}; }
inline M operator>=(F a, F b) { return {_mm_cmpge_ps(a.v, b.v)}; }
inline M operator<=(I a, I b) {
  return {_mm_xor_ps(_mm_castsi128_ps(_mm_cmpgt_epi32(a.v, b.v)), _mm_castsi128_ps(_mm_set1_epi32(-1)))};
}
inline M operator&(M a, M b) { return {_mm_and_ps(a.v, b.v)}; }
inline M operator|(M a, M b) { return {_mm_or_ps(a.v, b.v)}; }
inline M andnot(M a, M b) { return {_mm_andnot_ps(a.v, b.v)}; }  // !a & b
inline bool any(M a) { return _mm_movemask_ps(a.v) != 0; }
inline unsigned bits(M a) { return unsigned(_mm_movemask_ps(a.v)); }
inline M from_bits(unsigned b) {
  const __m128i lane = _mm_setr_epi32(1, 2, 4, 8);
  __m128i x = _mm_and_si128(_mm_set1_epi32(int(b)), lane);
  return {_mm_castsi128_ps(_mm_cmpeq_epi32(x, lane))};
}
inline F sel(M m, F a, F b) { return {_mm_blendv_ps(b.v, a.v, m.v)}; }
inline I sel(M m, I a, I b) {
  return {_mm_castps_si128(_mm_blendv_ps(_mm_castsi128_ps(b.v), _mm_castsi128_ps(a.v), m.v))};
}

// One 32-bit word per lane at byte offset Scale * ix[lane] from p (indices already stored).
template <int Scale> inline I load32_at(const void* p, const int* ix) {
  const unsigned char* b = static_cast<const unsigned char*>(p);
  int v[4];
  for (int l = 0; l < 4; ++l) __builtin_memcpy(&v[l], b + ptrdiff_t(ix[l]) * Scale, 4);
  return {_mm_setr_epi32(v[0], v[1], v[2], v[3])};
}
template <int Scale> inline I gather32(const void* p, I idx) {
  alignas(16) int ix[4];
  istore(ix, idx);
  return load32_at<Scale>(p, ix);
}

// One 64-bit word per lane at byte offset Scale * ix[lane] from p (indices already stored).
template <int Scale>
inline void load64_at(const void* p, const int* ix, I& lo, I& hi) {
  const char* b = static_cast<const char*>(p);
  uint64_t w[4];
  for (int l = 0; l < 4; ++l) __builtin_memcpy(&w[l], b + size_t(unsigned(ix[l])) * Scale, 8);
  lo.v = _mm_setr_epi32(int(uint32_t(w[0])), int(uint32_t(w[1])), int(uint32_t(w[2])), int(uint32_t(w[3])));
  hi.v = _mm_setr_epi32(int(uint32_t(w[0] >> 32)), int(uint32_t(w[1] >> 32)), int(uint32_t(w[2] >> 32)),
                        int(uint32_t(w[3] >> 32)));
}

inline void gather64(const uint64_t* p, I idx, I& lo, I& hi) {
  alignas(16) int ix[4];
  istore(ix, idx);
  uint64_t w0 = p[ix[0]], w1 = p[ix[1]], w2 = p[ix[2]], w3 = p[ix[3]];
  lo.v = _mm_setr_epi32(int(uint32_t(w0)), int(uint32_t(w1)), int(uint32_t(w2)), int(uint32_t(w3)));
  hi.v = _mm_setr_epi32(int(uint32_t(w0 >> 32)), int(uint32_t(w1 >> 32)), int(uint32_t(w2 >> 32)),
                        int(uint32_t(w3 >> 32)));
}

// Two adjacent 32-bit words per lane from stored indices (store_lanes): lo = p[ix], hi = p[ix + 1].
inline void pairs32_at(const uint32_t* p, const int* ix, I& lo, I& hi) {
  const uint32_t *p0 = p + ix[0], *p1 = p + ix[1], *p2 = p + ix[2], *p3 = p + ix[3];
  lo.v = _mm_setr_epi32(int(p0[0]), int(p1[0]), int(p2[0]), int(p3[0]));
  hi.v = _mm_setr_epi32(int(p0[1]), int(p1[1]), int(p2[1]), int(p3[1]));
}

inline void store_lanes(int (&ix)[W], I idx) {
  istore(ix, idx);
  asm volatile("" : "+m"(ix));
}

// Table rows in quads (see vec_avx2.h): quad register l is lane l's 4 floats at
// t + 4 ix[l] + off.
template <int l> __attribute__((always_inline)) inline F quad_at(const float* t, const int* ix, int off) {
  return {_mm_loadu_ps(t + 4 * ix[l] + off)};
}
template <int l> __attribute__((always_inline)) inline F spread(F f) { return {_mm_shuffle_ps(f.v, f.v, l * 0x55)}; }
__attribute__((always_inline)) inline void transpose_quads(F r[4]) {
  _MM_TRANSPOSE4_PS(r[0].v, r[1].v, r[2].v, r[3].v);
}
