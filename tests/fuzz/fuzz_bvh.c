/* fuzz_bvh.c - libFuzzer harness for the BVH parser (lib/bvh/bvh.c).
 * Parses the hierarchy and the motion as bvh2ang does, with every rotation
 * column, then converts to a rotation representation chosen by the input's
 * length so every converter is exercised. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include "bvh.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

/* One input: a whole BVH file. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    struct input in;
    struct bvh b;
    struct diag d;
    struct bvh_column *cols = NULL;
    size_t ncols = 0;
    struct matrix m = {0, 0, NULL};
    input_open_memory(&in, data, size, "fuzz");
    bvh_init(&b);
    if (bvh_read_header(&in, &b, &d) == 0 &&
        bvh_rotation_columns(&b, (int)(size & 1), NULL, 0, &cols, &ncols, &d) == 0 &&
        bvh_read_motion(&in, &b, cols, ncols, 1 + (size >> 1) % 3, (int)(size >> 2) & 1, &m, &d) == 0) {
        char **names = NULL;
        size_t nnames = 0;
        if (bvh_convert(&b, cols, ncols, (int)(size % 5), (int)(size >> 3) & 1, &m,
                        &names, &nnames, &d) == 0)
            bvh_free_names(names, nnames);
    }
    matrix_free(&m);
    free(cols);
    bvh_free(&b);
    input_close(&in);
    return 0;
}
