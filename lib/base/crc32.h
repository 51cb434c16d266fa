/* crc32.h - CRC-32 (zlib's, the gzip polynomial) at memory speed.
 *
 * The index's vector block is tens of megabytes, and checking its CRC was
 * most of what opening an index cost.  crc32_fast gives exactly zlib's
 * crc32() value; on x86-64 CPUs with carry-less multiplication (PCLMULQDQ,
 * checked at run time, no -march needed) it folds 64 bytes per step, else
 * it calls zlib. */
#ifndef MOCAPIDX_CRC32_H
#define MOCAPIDX_CRC32_H

#include <stdint.h>

/* Continue the CRC-32 crc (0 to start) over len bytes: crc32(crc, data, len). */
uint32_t crc32_fast(uint32_t crc, const void *data, uint64_t len);

/* 1 when crc32_fast uses the carry-less multiply path on this CPU. */
int crc32_fast_accelerated(void);

#endif
