/* fuzz_index.c - libFuzzer harness for the index reader (lib/index/index_read.c).
 * Validates an index image in memory and, when it is accepted, touches
 * every name, label, share and vector as idxquery would. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>
#include "index.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* One input: a whole index file. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct index ix;
    struct diag d;
    if (index_open_memory(&ix, data, size, &d) < 0)
        return 0;
    volatile size_t len = 0;
    volatile double sum = 0;
    for (uint64_t i = 0; i < ix.count; i++) {
        len += strlen(index_name(&ix, i)) + strlen(index_label(&ix, i));
        const double *v = index_vector(&ix, i);
        for (size_t k = 0; k < (size_t)ix.axes * ix.dim; k++)
            sum += v[k];
        if (ix.has_shares)
            for (uint32_t k = 0; k < ix.axes; k++)
                sum += ix.shares[i * ix.axes + k];
    }
    (void)len; /* volatile: the reads happen; clang counts them as unused */
    (void)sum;
    index_close(&ix);
    return 0;
}
