/* fuzz_npy.c - libFuzzer harness for the .npy reader (lib/base/npy.c).
 * Reads every array of a stream held in memory, as programs read pipes. */
#include <stddef.h>
#include <stdint.h>
#include "npy.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* One input: a whole .npy stream. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct input in;
    struct matrix m;
    struct diag d;
    input_open_memory(&in, data, size, "fuzz");
    for (int i = 0; i < 64 && npy_read(&in, &m, &d) == 1; i++) {
        volatile double sum = 0;
        for (size_t k = 0; k < m.rows * m.cols; k++)
            sum += m.data[k];
        (void)sum; /* volatile: the reads happen; clang counts them as unused */
        matrix_free(&m);
    }
    input_close(&in);
    return 0;
}
