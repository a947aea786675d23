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

static void walk(FILE *f, const cJSON *node, char *path, size_t len, size_t cap, size_t *rows)
{
    if (cJSON_IsObject(node)) {
        const cJSON *freq = cJSON_GetObjectItemCaseSensitive(node, "frequency");
        int n = array_len(freq);
        if (n > 0 && is_number_array(freq)) {
            for (const cJSON *m = node->child; m; m = m->next) {
                if (m == freq || array_len(m) != n) continue;
                snprintf(path + len, cap - len, "/%s", m->string);
                size_t l2 = strlen(path);
                if (is_number_array(m)) {
                    put_series(f, path, freq, m, -1);
                    (*rows)++;
                } else if (is_complex_array(m)) {
                    snprintf(path + l2, cap - l2, "/re");
                    put_series(f, path, freq, m, 0);
                    snprintf(path + l2, cap - l2, "/im");
                    put_series(f, path, freq, m, 1);
                    (*rows)++;
                }
                path[len] = '\0';
            }
        }
        for (const cJSON *m = node->child; m; m = m->next) {
            if (!cJSON_IsObject(m) && !cJSON_IsArray(m)) continue;
            snprintf(path + len, cap - len, "/%s", m->string);
            walk(f, m, path, strlen(path), cap, rows);
            path[len] = '\0';
        }
    } else if (cJSON_IsArray(node)) {
        /* arrays along a frequency axis one level up (per wheelset, say) */
        int i = 0;
        for (const cJSON *e = node->child; e; e = e->next, i++) {
            if (!cJSON_IsObject(e) && !cJSON_IsArray(e)) continue;
            snprintf(path + len, cap - len, "/%d", i);
            walk(f, e, path, strlen(path), cap, rows);
            path[len] = '\0';
        }
    }
}

/* Arrays of per-item arrays along the axis: {"frequency": [...], "force_psd": [[...], [...]]}. */
static void walk_nested(FILE *f, const cJSON *node, char *path, size_t len, size_t cap, size_t *rows)
{
    if (cJSON_IsObject(node)) {
        const cJSON *freq = cJSON_GetObjectItemCaseSensitive(node, "frequency");
        int n = array_len(freq);
        if (n > 0 && is_number_array(freq)) {
            for (const cJSON *m = node->child; m; m = m->next) {
                if (!cJSON_IsArray(m) || array_len(m) == n || !m->child) continue;
                int i = 0;
                for (const cJSON *e = m->child; e; e = e->next, i++) {
                    if (array_len(e) != n || !is_number_array(e)) continue;
                    snprintf(path + len, cap - len, "/%s/%d", m->string, i);
                    put_series(f, path, freq, e, -1);
                    (*rows)++;
                    path[len] = '\0';
                }
            }
        }
        for (const cJSON *m = node->child; m; m = m->next) {
            if (!cJSON_IsObject(m) && !cJSON_IsArray(m)) continue;
            snprintf(path + len, cap - len, "/%s", m->string);
            walk_nested(f, m, path, strlen(path), cap, rows);
            path[len] = '\0';
        }
    } else if (cJSON_IsArray(node)) {
        int i = 0;
        for (const cJSON *e = node->child; e; e = e->next, i++) {
            if (!cJSON_IsObject(e)) continue;
            snprintf(path + len, cap - len, "/%d", i);
            walk_nested(f, e, path, strlen(path), cap, rows);
            path[len] = '\0';
        }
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
    walk(f, doc, path, 0, sizeof path, &rows);
    walk_nested(f, doc, path, 0, sizeof path, &rows);
    cJSON_Delete(doc);
    if (fclose(f) != 0 || rows == 0) {
        free(text);
        return NULL;
    }
    return text;
}
