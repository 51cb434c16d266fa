/* strmap.c - the string-to-number hash map of the index files (strmap.h). */
#include <stdlib.h>
#include <string.h>
#include "strmap.h"

/* FNV-1a hash of a NUL-terminated string, for the slot search. */
static uint64_t hash_str(const char *s)
{
    uint64_t h = 1469598103934665603ull;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * 1099511628211ull;
    return h;
}

/* Slot of key: where it is, or the empty slot where it would go. */
static size_t strmap_slot(const struct strmap *m, const char *key)
{
    size_t i = (size_t)hash_str(key) & (m->cap - 1);
    while (m->keys[i] && strcmp(m->keys[i], key) != 0)
        i = (i + 1) & (m->cap - 1);
    return i;
}

/* Find key; returns 1 and sets *val when present. */
int strmap_get(const struct strmap *m, const char *key, uint64_t *val)
{
    if (!m->cap)
        return 0;
    size_t i = strmap_slot(m, key);
    if (!m->keys[i])
        return 0;
    *val = m->vals[i];
    return 1;
}

/* Insert or overwrite key; -1 when out of memory. */
int strmap_put(struct strmap *m, const char *key, uint64_t val)
{
    if ((m->used + 1) * 2 > m->cap) {
        size_t ncap = m->cap ? m->cap * 2 : 64;
        struct strmap n = {ncap, 0, calloc(ncap, sizeof *n.keys), calloc(ncap, sizeof *n.vals)};
        if (!n.keys || !n.vals) {
            free(n.keys);
            free(n.vals);
            return -1;
        }
        for (size_t i = 0; i < m->cap; i++)
            if (m->keys[i]) {
                size_t j = strmap_slot(&n, m->keys[i]);
                n.keys[j] = m->keys[i];
                n.vals[j] = m->vals[i];
                n.used++;
            }
        free(m->keys);
        free(m->vals);
        *m = n;
    }
    size_t i = strmap_slot(m, key);
    if (!m->keys[i])
        m->used++;
    m->keys[i] = key;
    m->vals[i] = val;
    return 0;
}

/* Release the tables; the map is empty again. */
void strmap_free(struct strmap *m)
{
    free(m->keys);
    free(m->vals);
    memset(m, 0, sizeof *m);
}
