/* export.c - rows whose inner product is the index's similarity
 * (export.h; idxexport). */
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include "export.h"

/* Prepare the space (export.h): refuse what no inner product equals. */
int export_init(struct export_space *x, const struct index *ix, int sim, struct diag *d)
{
    memset(x, 0, sizeof *x);
    x->ix = ix;
    x->learned = sim < 0 && ix->learned;
    enum index_sim s = sim < 0 ? ix->sim : (enum index_sim)sim;
    if (!x->learned && s != INDEX_SIM_ZCOS)
        return diag_set(d, 0, "The similarity %s is not an inner product of fixed vectors: %s, so "
                        "no export ranks as idxquery does; only zcos and the learned similarity "
                        "export.", index_sim_name(s),
                        s == INDEX_SIM_FIRST
                            ? "it is |cos| of the first axes, and an axis's sign is arbitrary, "
                              "so an engine would have to rank by the absolute value of the "
                              "inner product"
                            : s == INDEX_SIM_KWAS
                                  ? "it sums |cos| of the axes weighted by both motions' "
                                    "variance shares"
                                  : "it sums |cos| of the axes (absolute values, not one inner "
                                    "product)");
    if ((x->learned ? query_sim_init_learned(&x->qs, ix, d)
                    : query_sim_init(&x->qs, ix, INDEX_SIM_ZCOS, d)) < 0)
        return -1;
    x->dim = x->learned ? ix->learn.out_dim : x->qs.rows.values;
    if (!(x->scratch = malloc((size_t)x->qs.rows.values * sizeof *x->scratch)))
        return diag_set(d, 0, "Out of memory for one exported row.");
    return 0;
}

/* v / |v| as floats (a zero vector stays zero, as learn_cosine makes its
 * cosine 0). */
static void unit_floats(const double *v, uint32_t n, float *row)
{
    double ss = 0;
    for (uint32_t i = 0; i < n; i++)
        ss += v[i] * v[i];
    double f = ss > 0 ? 1.0 / sqrt(ss) : 0.0;
    for (uint32_t i = 0; i < n; i++)
        row[i] = (float)(v[i] * f);
}

/* Entry i's row. */
void export_entry(const struct export_space *x, uint64_t i, float *row)
{
    if (x->learned) {
        unit_floats(x->ix->learn.projected + i * x->dim, x->dim, row);
        return;
    }
    query_embed(&x->qs, index_vector(x->ix, i), x->scratch);
    for (uint32_t j = 0; j < x->dim; j++)
        row[j] = (float)x->scratch[j];
}

/* A query's row. */
void export_query(const struct export_space *x, const struct query *q, float *row)
{
    if (x->learned) {
        unit_floats(query_learned_project(&x->qs, q->axes), x->dim, row);
        return;
    }
    query_embed(&x->qs, q->axes, x->scratch);
    for (uint32_t j = 0; j < x->dim; j++)
        row[j] = (float)x->scratch[j];
}

void export_free(struct export_space *x)
{
    query_sim_free(&x->qs);
    free(x->scratch);
    x->scratch = NULL;
}

/* Length of the UTF-8 sequence at s (1 to 4), or 0 when it is not a
 * valid one (overlong forms, surrogates and values past U+10FFFF
 * included). */
static size_t utf8_length(const unsigned char *s)
{
    unsigned c = s[0];
    if (c < 0x80)
        return 1;
    size_t n = c >= 0xf0 ? 4 : c >= 0xe0 ? 3 : c >= 0xc2 ? 2 : 0;
    if (n == 0 || c > 0xf4)
        return 0;
    for (size_t i = 1; i < n; i++)
        if ((s[i] & 0xc0) != 0x80)
            return 0;
    if ((c == 0xe0 && s[1] < 0xa0) || (c == 0xed && s[1] >= 0xa0) ||
        (c == 0xf0 && s[1] < 0x90) || (c == 0xf4 && s[1] >= 0x90))
        return 0;
    return n;
}

/* Is s valid UTF-8 (export.h)? */
int export_check_utf8(const char *s, const char *what, struct diag *d)
{
    const unsigned char *p = (const unsigned char *)s;
    for (size_t i = 0; p[i];) {
        size_t n = utf8_length(p + i);
        if (n == 0) {
            char q[DIAG_QUOTE_MAX];
            return diag_set(d, 0, "The %s %s is not valid UTF-8 (byte %zu), which JSON text "
                            "must be.", what, diag_quote(q, s, strlen(s)), i + 1);
        }
        i += n;
    }
    return 0;
}

/* A JSON string (export.h). */
void export_json_string(FILE *fp, const char *s)
{
    putc('"', fp);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        if (*p == '"' || *p == '\\')
            fprintf(fp, "\\%c", *p);
        else if (*p < 0x20 || *p == 0x7f)
            fprintf(fp, "\\u%04x", *p);
        else
            putc(*p, fp);
    }
    putc('"', fp);
}
