// AVX-512 (F+BW+DQ+VL) vector wrapper for kernel_impl-inl.h: 16 float lanes, native k-masks.
// Included only by kernel_avx512.cpp, inside an ISA namespace and an anonymous namespace.
#include <immintrin.h>

inline constexpr int W = 16;
inline constexpr int kPacketW = 4, kPacketH = 4;  // 4x4 pixels per packet

struct F { __m512 v; };
struct I { __m512i v; };
struct M { __mmask16 v; };

inline F fset(float x) { return {_mm512_set1_ps(x)}; }
inline I iset(int x) { return {_mm512_set1_epi32(x)}; }
inline F fload(const float* p) { return {_mm512_load_ps(p)}; }
inline I iload(const int* p) { return {_mm512_load_si512(p)}; }
inline void fstore(float* p, F a) { _mm512_store_ps(p, a.v); }
inline void istore(int* p, I a) { _mm512_store_si512(p, a.v); }

inline F operator+(F a, F b) { return {_mm512_add_ps(a.v, b.v)}; }
inline F operator-(F a, F b) { return {_mm512_sub_ps(a.v, b.v)}; }
inline F operator*(F a, F b) { return {_mm512_mul_ps(a.v, b.v)}; }
inline F operator/(F a, F b) { return {_mm512_div_ps(a.v, b.v)}; }
inline F vmin(F a, F b) { return {_mm512_min_ps(a.v, b.v)}; }
inline F vmax(F a, F b) { return {_mm512_max_ps(a.v, b.v)}; }
inline I operator+(I a, I b) { return {_mm512_add_epi32(a.v, b.v)}; }
inline I operator*(I a, I b) { return {_mm512_mullo_epi32(a.v, b.v)}; }
inline I operator&(I a, I b) { return {_mm512_and_si512(a.v, b.v)}; }
inline I imin(I a, I b) { return {_mm512_min_epi32(a.v, b.v)}; }
template <int n> inline I srl(I a) { return {_mm512_srli_epi32(a.v, n)}; }
template <int n> inline I sra(I a) { return {_mm512_srai_epi32(a.v, n)}; }
template <int n> inline I sll(I a) { return {_mm512_slli_epi32(a.v, n)}; }
inline F to_f(I a) { return {_mm512_cvtepi32_ps(a.v)}; }
inline I trunc_i(F a) { return {_mm512_cvttps_epi32(a.v)}; }
inline I as_i(F a) { return {_mm512_castps_si512(a.v)}; }
inline F as_f(I a) { return {_mm512_castsi512_ps(a.v)}; }
inline I shl23(I a) { return {_mm512_slli_epi32(a.v, 23)}; }
inline F round_near(F a) { return {_mm512_roundscale_ps(a.v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)}; }
inline F round_down(F a) { return {_mm512_roundscale_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)}; }
inline F vsqrt(F a) { return {_mm512_sqrt_ps(a.v)}; }
inline F vabs(F a) { return {_mm512_abs_ps(a.v)}; }

inline M operator<(F a, F b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_LT_OQ)}; }
inline M operator>=(F a, F b) { return {_mm512_cmp_ps_mask(a.v, b.v, _CMP_GE_OQ)}; }
inline M operator<=(I a, I b) { return {_mm512_cmple_epi32_mask(a.v, b.v)}; }
inline M operator&(M a, M b) { return {__mmask16(a.v & b.v)}; }
inline M operator|(M a, M b) { return {__mmask16(a.v | b.v)}; }
inline M andnot(M a, M b) { return {__mmask16(~a.v & b.v)}; }  // !a & b
inline bool any(M a) { return a.v != 0; }
inline unsigned bits(M a) { return a.v; }
inline M from_bits(unsigned b) { return {__mmask16(b)}; }
inline F sel(M m, F a, F b) { return {_mm512_mask_blend_ps(m.v, b.v, a.v)}; }  // m ? a : b
inline I sel(M m, I a, I b) { return {_mm512_mask_blend_epi32(m.v, b.v, a.v)}; }

// Stores the lanes of idx for scalar use. The empty asm tells the compiler that ix may have
// changed, so it reads the indices back with plain loads instead of extracting each lane from
// the register (valignd + vmovd + cltq per lane: twice the instructions).
inline void store_lanes(int (&ix)[W], I idx) {
  _mm512_store_si512(ix, idx.v);
  asm volatile("" : "+m"(ix));
}

// 32-bit gathers: p + idx * Scale bytes.
template <int Scale> inline I gather32(const void* p, I idx) { return {_mm512_i32gather_epi32(idx.v, p, Scale)}; }
// The same from indices already stored (store_lanes): still one hardware gather here (AVX2
// and SSE4 load the lanes one by one; this kernel is not measured on this VM).
template <int Scale> inline I load32_at(const void* p, const int* ix) {
  return {_mm512_i32gather_epi32(_mm512_load_si512(ix), p, Scale)};
}

// One 64-bit word per lane at byte offset Scale * idx from p: lo = bits 0-31 of each lane's
// word, hi = bits 32-63. Sixteen scalar loads and inserts, not two vpgatherdq: AMD's gathers are
// microcoded, and the loads measured 7% faster for the whole redundant-layout frame (Table 1
// scene, preint d=0.9).
template <int Scale>
inline void load64_at(const void* p, const int* ix, I& lo, I& hi) {
  const unsigned char* base = static_cast<const unsigned char*>(p);
  auto w = [&](int l) {
    int64_t v;
    __builtin_memcpy(&v, base + ptrdiff_t(ix[l]) * Scale, 8);
    return v;
  };
  auto pair = [&](int l) { return _mm_insert_epi64(_mm_cvtsi64_si128(w(l)), w(l + 1), 1); };
  auto quad = [&](int l) { return _mm256_inserti128_si256(_mm256_castsi128_si256(pair(l)), pair(l + 2), 1); };
  __m512i a = _mm512_inserti64x4(_mm512_castsi256_si512(quad(0)), quad(4), 1);
  __m512i b = _mm512_inserti64x4(_mm512_castsi256_si512(quad(8)), quad(12), 1);
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  const __m512i odd = _mm512_setr_epi32(1, 3, 5, 7, 9, 11, 13, 15, 17, 19, 21, 23, 25, 27, 29, 31);
  lo.v = _mm512_permutex2var_epi32(a, even, b);
  hi.v = _mm512_permutex2var_epi32(a, odd, b);
}
// load64_at from the lanes of idx (load64_at takes indices already stored, so that several
// loads at fixed offsets from the same lanes' indices extract them once).
template <int Scale>
inline void load64_lanes(const void* p, I idx, I& lo, I& hi) {
  alignas(64) int ix[16];
  store_lanes(ix, idx);
  load64_at<Scale>(p, ix, lo, hi);
}

// p[idx] per lane, split into lo and hi.
inline void gather64(const uint64_t* p, I idx, I& lo, I& hi) { load64_lanes<8>(p, idx, lo, hi); }

// Two adjacent 32-bit words per lane from stored indices (store_lanes): lo = p[ix], hi = p[ix + 1].
inline void pairs32_at(const uint32_t* p, const int* ix, I& lo, I& hi) { load64_at<4>(p, ix, lo, hi); }

// Table rows in quads (see vec_avx2.h): quad register l holds lanes l, l + 4, l + 8 and l + 12,
// one 128-bit chunk each; spread and the 4x4 transposes work within the chunks.
template <int l> __attribute__((always_inline)) inline F quad_at(const float* t, const int* ix, int off) {
  const __m256 lo = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(t + 4 * ix[l] + off)),
                                         _mm_loadu_ps(t + 4 * ix[l + 4] + off), 1);
  const __m256 hi = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(t + 4 * ix[l + 8] + off)),
                                         _mm_loadu_ps(t + 4 * ix[l + 12] + off), 1);
  return {_mm512_insertf32x8(_mm512_castps256_ps512(lo), hi, 1)};
}
template <int l> __attribute__((always_inline)) inline F spread(F f) { return {_mm512_permute_ps(f.v, l * 0x55)}; }
__attribute__((always_inline)) inline void transpose_quads(F r[4]) {
  const __m512 t0 = _mm512_unpacklo_ps(r[0].v, r[1].v), t1 = _mm512_unpackhi_ps(r[0].v, r[1].v);
  const __m512 t2 = _mm512_unpacklo_ps(r[2].v, r[3].v), t3 = _mm512_unpackhi_ps(r[2].v, r[3].v);
  r[0].v = _mm512_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
  r[1].v = _mm512_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
  r[2].v = _mm512_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
  r[3].v = _mm512_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
}
