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

template <int Scale> inline I gather32(const void* p, I idx) {
  alignas(16) int ix[4];
  istore(ix, idx);
  const unsigned char* b = static_cast<const unsigned char*>(p);
  int v[4];
  for (int l = 0; l < 4; ++l) __builtin_memcpy(&v[l], b + ptrdiff_t(ix[l]) * Scale, 4);
  return {_mm_setr_epi32(v[0], v[1], v[2], v[3])};
}

inline void gather64(const uint64_t* p, I idx, I& lo, I& hi) {
  alignas(16) int ix[4];
  istore(ix, idx);
  uint64_t w0 = p[ix[0]], w1 = p[ix[1]], w2 = p[ix[2]], w3 = p[ix[3]];
  lo.v = _mm_setr_epi32(int(uint32_t(w0)), int(uint32_t(w1)), int(uint32_t(w2)), int(uint32_t(w3)));
  hi.v = _mm_setr_epi32(int(uint32_t(w0 >> 32)), int(uint32_t(w1 >> 32)), int(uint32_t(w2 >> 32)),
                        int(uint32_t(w3 >> 32)));
}

// Two adjacent 32-bit words per lane: lo = p[idx], hi = p[idx + 1].
inline void gather_pairs32(const uint32_t* p, I idx, I& lo, I& hi) {
  alignas(16) int ix[4];
  istore(ix, idx);
  const uint32_t *p0 = p + ix[0], *p1 = p + ix[1], *p2 = p + ix[2], *p3 = p + ix[3];
  lo.v = _mm_setr_epi32(int(p0[0]), int(p1[0]), int(p2[0]), int(p3[0]));
  hi.v = _mm_setr_epi32(int(p0[1]), int(p1[1]), int(p2[1]), int(p3[1]));
}

// out[c][lane] = t[4 idx[lane] + c], c < 8: two 16-byte loads per lane and two 4x4 transposes.
// Always inlined: a call (GCC stopped inlining it once run_tile grew) cost 10% of a frame.
__attribute__((always_inline)) inline void rows8(const float* t, I idx, F out[8]) {
  alignas(16) int ix[4];
  istore(ix, idx);
  __m128 a0 = _mm_loadu_ps(t + 4 * ix[0]), b0 = _mm_loadu_ps(t + 4 * ix[0] + 4);
  __m128 a1 = _mm_loadu_ps(t + 4 * ix[1]), b1 = _mm_loadu_ps(t + 4 * ix[1] + 4);
  __m128 a2 = _mm_loadu_ps(t + 4 * ix[2]), b2 = _mm_loadu_ps(t + 4 * ix[2] + 4);
  __m128 a3 = _mm_loadu_ps(t + 4 * ix[3]), b3 = _mm_loadu_ps(t + 4 * ix[3] + 4);
  _MM_TRANSPOSE4_PS(a0, a1, a2, a3);
  _MM_TRANSPOSE4_PS(b0, b1, b2, b3);
  out[0].v = a0, out[1].v = a1, out[2].v = a2, out[3].v = a3;
  out[4].v = b0, out[5].v = b1, out[6].v = b2, out[7].v = b3;
}
