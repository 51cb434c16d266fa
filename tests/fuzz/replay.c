/* replay.c - runs a fuzz harness over files, without libFuzzer, so that
 * every input a fuzzer ever found becomes a regression test of make check
 * (which CI also runs under AddressSanitizer and UBSan).
 * Usage: replay_X FILE...   exit 0 when every file was processed. */
#include <stdio.h>
#include <stdlib.h>
#include <stdint.h>
#include "../unit/check.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int main(int argc, char **argv)
{
    for (int i = 1; i < argc; i++) {
        size_t len;
        unsigned char *data = slurp(argv[i], &len);
        if (!data) {
            perror(argv[i]);
            return 1;
        }
        LLVMFuzzerTestOneInput(data, len);
        free(data);
    }
    printf("replayed %d inputs\n", argc - 1);
    return 0;
}
