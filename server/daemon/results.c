/*
 * results.c — what the service reads out of a result document: the cache use
 * it reports, and its spectra and levels as CSV.
 *
 * The CSV is "long": one row per value, series,frequency,value, where series
 * is the JSON Pointer of the array in the result (/receivers/0/third_octave/
 * velocity_level_total, a complex array giving .../re and .../im). Every kind
 * with a "frequency" axis is covered without knowing its layout, and a
 * spreadsheet or pandas pivots it into columns in one step.
 */
#include "daemon.h"

#include "server/jobs_kinds.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

void rvd_result_cache_use(const char *result, long *hits, long *misses)
{
    *hits = *misses = 0;
    if (!result) return;
    const char *p = NULL, *q = result;
    while ((q = strstr(q, "\"cache\":{")) != NULL) p = q++; /* the last one: the top level's */
    if (!p) return;
    cJSON *c = cJSON_ParseWithOpts(p + 8, NULL, 0);
    const char *h = cJSON_GetStringValue(cJSON_GetObjectItemCaseSensitive(c, "h_table"));
    if (h && strcmp(h, "hit") == 0) (*hits)++;
    if (h && strcmp(h, "built") == 0) (*misses)++;
    const cJSON *g = cJSON_GetObjectItemCaseSensitive(c, "g_lines");
    const cJSON *gh = cJSON_GetObjectItemCaseSensitive(g, "hits");
    const cJSON *gm = cJSON_GetObjectItemCaseSensitive(g, "misses");
    if (cJSON_IsNumber(gh)) *hits += (long)gh->valuedouble;
    if (cJSON_IsNumber(gm)) *misses += (long)gm->valuedouble;
    cJSON_Delete(c);
}

static int array_len(const cJSON *a)
{
    return cJSON_IsArray(a) ? cJSON_GetArraySize(a) : -1;
}

static void put_value(FILE *f, const cJSON *v)
{
    if (cJSON_IsNumber(v))
        rvs_put_number(f, v->valuedouble);
    /* null (a non-finite number) stays an empty cell */
}

static void put_series(FILE *f, const char *path, const cJSON *freq, const cJSON *a, int part)
{
    const cJSON *x = freq->child;
    for (const cJSON *e = a->child; e && x; e = e->next, x = x->next) {
        fprintf(f, "%s,", path);
        rvs_put_number(f, x->valuedouble);
        fputc(',', f);
        put_value(f, part < 0 ? e : cJSON_GetArrayItem(e, part));
        fputc('\n', f);
    }
}

static int is_number_array(const cJSON *a)
{
    for (const cJSON *e = a->child; e; e = e->next)
        if (!cJSON_IsNumber(e) && !cJSON_IsNull(e)) return 0;
    return 1;
}

static int is_complex_array(const cJSON *a)
{
    for (const cJSON *e = a->child; e; e = e->next)
        if (array_len(e) != 2 || !is_number_array(e)) return 0;
    return a->child != NULL;
}

/* The frequency axis an object defines: "frequency" or "frequencies". */
static const cJSON *own_axis(const cJSON *obj)
{
    const cJSON *a = cJSON_GetObjectItemCaseSensitive(obj, "frequency");
    if (!a) a = cJSON_GetObjectItemCaseSensitive(obj, "frequencies");
    return array_len(a) > 0 && is_number_array(a) ? a : NULL;
}

/* An array along the axis: numbers or [re, im] pairs, written as series. */
static int put_along(FILE *f, char *path, size_t cap, const cJSON *axis, const cJSON *a)
{
    size_t len = strlen(path);
    if (is_number_array(a)) {
        put_series(f, path, axis, a, -1);
        return 1;
    }
    if (!is_complex_array(a)) return 0;
    snprintf(path + len, cap - len, "/re");
    put_series(f, path, axis, a, 0);
    snprintf(path + len, cap - len, "/im");
    put_series(f, path, axis, a, 1);
    path[len] = '\0';
    return 1;
}

/* Every array along the nearest enclosing frequency axis, depth first. */
static void walk(FILE *f, const cJSON *node, char *path, size_t cap, const cJSON *axis, size_t *rows)
{
    size_t len = strlen(path);
    if (cJSON_IsObject(node) && own_axis(node)) axis = own_axis(node);
    int n = axis ? array_len(axis) : -1;
    int i = 0;
    for (const cJSON *m = node->child; m; m = m->next, i++) {
        if (m == axis || (!cJSON_IsObject(m) && !cJSON_IsArray(m))) continue;
        if (cJSON_IsObject(node))
            snprintf(path + len, cap - len, "/%s", m->string);
        else
            snprintf(path + len, cap - len, "/%d", i);
        if (cJSON_IsArray(m) && array_len(m) == n) {
            /* along the axis; a frequency x something matrix is not a series */
            if (put_along(f, path, cap, axis, m)) (*rows)++;
        } else if (strlen(path) + 16 < cap) {
            walk(f, m, path, cap, axis, rows); /* objects, per-item arrays of arrays */
        }
        path[len] = '\0';
    }
}

char *rvd_result_csv(const char *result, size_t *len)
{
    cJSON *doc = result ? cJSON_Parse(result) : NULL;
    if (!doc) return NULL;
    char *text = NULL;
    FILE *f = open_memstream(&text, len);
    if (!f) {
        cJSON_Delete(doc);
        return NULL;
    }
    char path[2048] = "";
    size_t rows = 0;
    fputs("series,frequency,value\n", f);
    walk(f, doc, path, sizeof path, NULL, &rows);
    cJSON_Delete(doc);
    if (fclose(f) != 0 || rows == 0) {
        free(text);
        return NULL;
    }
    return text;
}
