/* crc32.c - CRC-32 by carry-less multiplication, with zlib as the fallback.
 *
 * The method is the folding scheme of Gopal et al., "Fast CRC Computation
 * for Generic Polynomials Using PCLMULQDQ Instruction" (Intel, 2009), for
 * the bit-reflected gzip polynomial: four 128-bit lanes are folded forward
 * by 512 bits per 64-byte step (constants x^(512+32) and x^(512-32) mod P),
 * then into one lane (x^(128+32), x^(128-32)), reduced to 64 and 32 bits,
 * and finished by a Barrett reduction.  Every constant is a fixed property
 * of the polynomial; tests/unit/test_crc.c checks the result against zlib
 * for every length and alignment it can think of. */
#include <zlib.h>
#include "crc32.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define HAVE_CLMUL_PATH 1

/* One fold: lane * x^k (its two halves by the two constants) + next. */
__attribute__((target("pclmul,sse4.1")))
static inline __m128i fold(__m128i lane, __m128i k, __m128i next)
{
    __m128i lo = _mm_clmulepi64_si128(lane, k, 0x00);
    __m128i hi = _mm_clmulepi64_si128(lane, k, 0x11);
    return _mm_xor_si128(_mm_xor_si128(lo, hi), next);
}

/* The raw (uninverted) reflected CRC register over len bytes, len >= 64
 * and a multiple of 16. */
__attribute__((target("pclmul,sse4.1")))
static uint32_t crc_clmul(uint32_t crc, const unsigned char *p, uint64_t len)
{
    const __m128i k1k2 = _mm_set_epi64x(0x1c6e41596, 0x154442bd4);
    const __m128i k3k4 = _mm_set_epi64x(0x0ccaa009e, 0x1751997d0);
    const __m128i k5 = _mm_set_epi64x(0, 0x163cd6124);
    const __m128i poly = _mm_set_epi64x(0x1f7011641, 0x1db710641);
    const __m128i mask32 = _mm_set_epi32(0, 0, 0, -1);
    __m128i x1 = _mm_loadu_si128((const __m128i *)p);
    __m128i x2 = _mm_loadu_si128((const __m128i *)(p + 16));
    __m128i x3 = _mm_loadu_si128((const __m128i *)(p + 32));
    __m128i x4 = _mm_loadu_si128((const __m128i *)(p + 48));
    x1 = _mm_xor_si128(x1, _mm_cvtsi32_si128((int)crc));
    p += 64;
    len -= 64;
    while (len >= 64) {
        x1 = fold(x1, k1k2, _mm_loadu_si128((const __m128i *)p));
        x2 = fold(x2, k1k2, _mm_loadu_si128((const __m128i *)(p + 16)));
        x3 = fold(x3, k1k2, _mm_loadu_si128((const __m128i *)(p + 32)));
        x4 = fold(x4, k1k2, _mm_loadu_si128((const __m128i *)(p + 48)));
        p += 64;
        len -= 64;
    }
    x1 = fold(x1, k3k4, x2);
    x1 = fold(x1, k3k4, x3);
    x1 = fold(x1, k3k4, x4);
    while (len >= 16) {
        x1 = fold(x1, k3k4, _mm_loadu_si128((const __m128i *)p));
        p += 16;
        len -= 16;
    }
    /* 128 -> 64 bits: the low half times x^(128-32), plus the high half. */
    x1 = _mm_xor_si128(_mm_srli_si128(x1, 8), _mm_clmulepi64_si128(x1, k3k4, 0x10));
    /* 64 -> 32 bits. */
    __m128i high = _mm_srli_si128(x1, 4);
    x1 = _mm_xor_si128(_mm_clmulepi64_si128(_mm_and_si128(x1, mask32), k5, 0x00), high);
    /* Barrett reduction by the polynomial. */
    __m128i t = _mm_and_si128(_mm_clmulepi64_si128(_mm_and_si128(x1, mask32), poly, 0x10), mask32);
    t = _mm_clmulepi64_si128(t, poly, 0x00);
    return (uint32_t)_mm_extract_epi32(_mm_xor_si128(t, x1), 1);
}
#endif

/* Whether this CPU runs the carry-less multiply path (checked once). */
int crc32_fast_accelerated(void)
{
#ifdef HAVE_CLMUL_PATH
    static int known = -1;
    if (known < 0) {
        __builtin_cpu_init();
        known = __builtin_cpu_supports("pclmul") && __builtin_cpu_supports("sse4.1");
    }
    return known;
#else
    return 0;
#endif
}

/* zlib's crc32 over any length (zlib takes a uInt length). */
static uint32_t crc_zlib(uint32_t crc, const unsigned char *p, uint64_t len)
{
    uLong c = crc;
    while (len > 0) {
        uInt n = len > (1u << 30) ? (1u << 30) : (uInt)len;
        c = crc32(c, p, n);
        p += n;
        len -= n;
    }
    return (uint32_t)c;
}

/* crc32(crc, data, len), folded 64 bytes at a time where the CPU can. */
uint32_t crc32_fast(uint32_t crc, const void *data, uint64_t len)
{
    const unsigned char *p = data;
#ifdef HAVE_CLMUL_PATH
    if (len >= 64 && crc32_fast_accelerated()) {
        uint64_t n = len & ~(uint64_t)15;
        /* zlib's value is the register inverted before and after. */
        crc = ~crc_clmul(~crc, p, n);
        p += n;
        len -= n;
    }
#endif
    return crc_zlib(crc, p, len);
}
