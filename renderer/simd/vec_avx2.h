// AVX2+FMA vector wrapper for kernel_impl-inl.h: 8 float lanes, masks as all-ones lanes.
// Included only by kernel_avx2.cpp, inside an ISA namespace and an anonymous namespace.
// (FMA is enabled for the target but never used: the scalar reference does not fuse.)
#include <immintrin.h>

inline constexpr int W = 8;
inline constexpr int kPacketW = 4, kPacketH = 2;

struct F { __m256 v; };
struct I { __m256i v; };
struct M { __m256 v; };

inline F fset(float x) { return {_mm256_set1_ps(x)}; }
inline I iset(int x) { return {_mm256_set1_epi32(x)}; }
inline F fload(const float* p) { return {_mm256_load_ps(p)}; }
inline I iload(const int* p) { return {_mm256_load_si256(reinterpret_cast<const __m256i*>(p))}; }
inline void fstore(float* p, F a) { _mm256_store_ps(p, a.v); }
inline void istore(int* p, I a) { _mm256_store_si256(reinterpret_cast<__m256i*>(p), a.v); }

inline F operator+(F a, F b) { return {_mm256_add_ps(a.v, b.v)}; }
inline F operator-(F a, F b) { return {_mm256_sub_ps(a.v, b.v)}; }
inline F operator*(F a, F b) { return {_mm256_mul_ps(a.v, b.v)}; }
inline F operator/(F a, F b) { return {_mm256_div_ps(a.v, b.v)}; }
inline F vmin(F a, F b) { return {_mm256_min_ps(a.v, b.v)}; }
inline F vmax(F a, F b) { return {_mm256_max_ps(a.v, b.v)}; }
inline I operator+(I a, I b) { return {_mm256_add_epi32(a.v, b.v)}; }
inline I operator*(I a, I b) { return {_mm256_mullo_epi32(a.v, b.v)}; }
inline I operator&(I a, I b) { return {_mm256_and_si256(a.v, b.v)}; }
inline I imin(I a, I b) { return {_mm256_min_epi32(a.v, b.v)}; }
template <int n> inline I srl(I a) { return {_mm256_srli_epi32(a.v, n)}; }
template <int n> inline I sra(I a) { return {_mm256_srai_epi32(a.v, n)}; }
template <int n> inline I sll(I a) { return {_mm256_slli_epi32(a.v, n)}; }
inline F to_f(I a) { return {_mm256_cvtepi32_ps(a.v)}; }
inline I trunc_i(F a) { return {_mm256_cvttps_epi32(a.v)}; }
inline I as_i(F a) { return {_mm256_castps_si256(a.v)}; }
inline F as_f(I a) { return {_mm256_castsi256_ps(a.v)}; }
inline I shl23(I a) { return {_mm256_slli_epi32(a.v, 23)}; }
inline F round_near(F a) { return {_mm256_round_ps(a.v, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC)}; }
inline F round_down(F a) { return {_mm256_round_ps(a.v, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC)}; }
inline F vsqrt(F a) { return {_mm256_sqrt_ps(a.v)}; }
inline F vabs(F a) { return {_mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v)}; }

inline M operator<(F a, F b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)}; }
inline M operator>=(F a, F b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GE_OQ)}; }
inline M operator<=(I a, I b) {
  return {_mm256_xor_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(a.v, b.v)), _mm256_castsi256_ps(_mm256_set1_epi32(-1)))};
}
inline M operator&(M a, M b) { return {_mm256_and_ps(a.v, b.v)}; }
inline M operator|(M a, M b) { return {_mm256_or_ps(a.v, b.v)}; }
inline M andnot(M a, M b) { return {_mm256_andnot_ps(a.v, b.v)}; }  // !a & b
inline bool any(M a) { return _mm256_movemask_ps(a.v) != 0; }
inline unsigned bits(M a) { return unsigned(_mm256_movemask_ps(a.v)); }
inline M from_bits(unsigned b) {
  const __m256i lane = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
  __m256i x = _mm256_and_si256(_mm256_set1_epi32(int(b)), lane);
  return {_mm256_castsi256_ps(_mm256_cmpeq_epi32(x, lane))};
}
inline F sel(M m, F a, F b) { return {_mm256_blendv_ps(b.v, a.v, m.v)}; }
inline I sel(M m, I a, I b) {
  return {_mm256_castps_si256(_mm256_blendv_ps(_mm256_castsi256_ps(b.v), _mm256_castsi256_ps(a.v), m.v))};
}

template <int Scale> inline I gather32(const void* p, I idx) {
  return {_mm256_i32gather_epi32(static_cast<const int*>(p), idx.v, Scale)};
}

// Stores the lanes of idx for scalar use. The empty asm tells the compiler that ix may have
// changed, so it reads the indices back with plain loads instead of extracting each lane from
// the register (vmovd/vpextrd, shuffle uops).
inline void store_lanes(int (&ix)[W], I idx) {
  istore(ix, idx);
  asm volatile("" : "+m"(ix));
}

// One 64-bit word per lane at byte offset Scale * idx from p: lo = bits 0-31 of each lane's
// word, hi = bits 32-63. Eight scalar loads, paired into the 128-bit halves [w0 w1 | w4 w5] and
// [w2 w3 | w6 w7] so that two in-lane shuffles split them (no lane-crossing permutes).
// load64_at: the same from indices already stored (store_lanes), so that several loads at
// fixed offsets from the same lanes' indices extract them once.
template <int Scale>
inline void load64_at(const void* p, const int* ix, I& lo, I& hi) {
  const char* b = static_cast<const char*>(p);
  auto w = [&](int l) {
    long long v;
    __builtin_memcpy(&v, b + size_t(unsigned(ix[l])) * Scale, 8);
    return v;
  };
  auto two = [&](int l0, int l1) { return _mm_insert_epi64(_mm_cvtsi64_si128(w(l0)), w(l1), 1); };
  const __m256 a = _mm256_castsi256_ps(_mm256_inserti128_si256(_mm256_castsi128_si256(two(0, 1)), two(4, 5), 1));
  const __m256 c = _mm256_castsi256_ps(_mm256_inserti128_si256(_mm256_castsi128_si256(two(2, 3)), two(6, 7), 1));
  lo.v = _mm256_castps_si256(_mm256_shuffle_ps(a, c, _MM_SHUFFLE(2, 0, 2, 0)));
  hi.v = _mm256_castps_si256(_mm256_shuffle_ps(a, c, _MM_SHUFFLE(3, 1, 3, 1)));
}
template <int Scale>
inline void load64_lanes(const void* p, I idx, I& lo, I& hi) {
  alignas(32) int ix[8];
  store_lanes(ix, idx);
  load64_at<Scale>(p, ix, lo, hi);
}

// One 32-bit word per lane at byte offset Scale * ix[lane] from p (indices already stored).
template <int Scale>
inline I load32_at(const void* p, const int* ix) {
  const char* b = static_cast<const char*>(p);
  auto w = [&](int l) {
    int v;
    __builtin_memcpy(&v, b + size_t(unsigned(ix[l])) * Scale, 4);
    return v;
  };
  __m128i lo = _mm_cvtsi32_si128(w(0)), hi = _mm_cvtsi32_si128(w(4));
  lo = _mm_insert_epi32(lo, w(1), 1), hi = _mm_insert_epi32(hi, w(5), 1);
  lo = _mm_insert_epi32(lo, w(2), 2), hi = _mm_insert_epi32(hi, w(6), 2);
  lo = _mm_insert_epi32(lo, w(3), 3), hi = _mm_insert_epi32(hi, w(7), 3);
  return {_mm256_inserti128_si256(_mm256_castsi128_si256(lo), hi, 1)};
}

// Scalar loads rather than two vpgatherdq (AMD's gathers are microcoded, as AVX-512's
// gather64 found): Table 1 preint-full d = 0.9 on the redundant layout 10% faster per frame.
inline void gather64(const uint64_t* p, I idx, I& lo, I& hi) { load64_lanes<8>(p, idx, lo, hi); }

// Two adjacent 32-bit words per lane from stored indices: lo = p[ix], hi = p[ix + 1].
inline void pairs32_at(const uint32_t* p, const int* ix, I& lo, I& hi) { load64_at<4>(p, ix, lo, hi); }

// Table rows in quads (kernel_impl-inl.h, table_lerp_v and friends): quad register l holds the
// 4 floats of lanes l and l + 4 (one 128-bit half each), at t + 4 ix[lane] + off; spread<l>
// gives each half its lane's value of f; transpose_quads turns the 4 quad registers (lanes'
// entries, channels in order) into the 4 channels' W-lane vectors. Lerping table entries per
// lane before one in-lane 4x4 transpose takes 8 shuffles where rows8's 8x8 transpose took 24.
template <int l> __attribute__((always_inline)) inline F quad_at(const float* t, const int* ix, int off) {
  return {_mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(t + 4 * ix[l] + off)),
                               _mm_loadu_ps(t + 4 * ix[l + 4] + off), 1)};
}
template <int l> __attribute__((always_inline)) inline F spread(F f) { return {_mm256_permute_ps(f.v, l * 0x55)}; }
__attribute__((always_inline)) inline void transpose_quads(F r[4]) {
  const __m256 t0 = _mm256_unpacklo_ps(r[0].v, r[1].v), t1 = _mm256_unpackhi_ps(r[0].v, r[1].v);
  const __m256 t2 = _mm256_unpacklo_ps(r[2].v, r[3].v), t3 = _mm256_unpackhi_ps(r[2].v, r[3].v);
  r[0].v = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(1, 0, 1, 0));
  r[1].v = _mm256_shuffle_ps(t0, t2, _MM_SHUFFLE(3, 2, 3, 2));
  r[2].v = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(1, 0, 1, 0));
  r[3].v = _mm256_shuffle_ps(t1, t3, _MM_SHUFFLE(3, 2, 3, 2));
}
