/* strmap.h - private to the index files: an open-addressing hash map from
 * a string to a number, for duplicate names (the builder) and shared labels
 * (the writer).  Keys are borrowed, not copied; a zeroed struct is empty.
 */
#ifndef MOCAPIDX_STRMAP_H
#define MOCAPIDX_STRMAP_H

#include <stddef.h>
#include <stdint.h>

struct strmap {
    size_t cap, used;
    const char **keys;
    uint64_t *vals;
};

/* Find key; returns 1 and sets *val when present, 0 otherwise. */
int strmap_get(const struct strmap *m, const char *key, uint64_t *val);

/* Insert or overwrite key; -1 when out of memory (the map is unchanged). */
int strmap_put(struct strmap *m, const char *key, uint64_t val);

/* Release the map's tables (not the keys) and empty it. */
void strmap_free(struct strmap *m);

#endif
