/*
 * site_tables.c — the table cache as the job kinds use it (site_tables.h).
 */
#include "site_tables.h"

#include <errno.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#define CACHE_MAX_BYTES ((size_t)4 << 30) /* 4 GiB of tables before LRU eviction */

static double now(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

void rvs_site_tables_open(rvs_site_tables *t, const rvs_options *opts, const rv_ground *ground,
                          double b, rv_contact_model contact, rv_system *sys, int build)
{
    memset(t, 0, sizeof *t);
    t->h_table = "off";
    if (!opts || opts->no_cache || !opts->cache_path || !ground || !sys) return;
    t->path = opts->cache_path;
    t->path_hidden = opts->hide_cache_path;
    /* the default lives in var/, which a fresh checkout does not have yet */
    if (strcmp(t->path, RVS_DEFAULT_CACHE) == 0 && mkdir("var", 0777) != 0 && errno != EEXIST) {
        t->h_table = "not used: cannot create var/";
        return;
    }
    if (rv_cache_open(t->path, CACHE_MAX_BYTES, &t->cache) != RV_OK) {
        t->h_table = "not used: the cache file cannot be opened";
        return;
    }
    if (opts->shared_cache) {
        rv_cache_level level;
        char why[256];
        if (rvs_shared_cache_open(opts->shared_cache, &t->shared, &level, why, sizeof why) == RV_OK) {
            rv_cache_set_level(t->cache, &level);
            t->shared_state = "on";
        } else {
            t->shared_state = "not used: the shared cache cannot be reached";
        }
    }
    rv_htable_grid grid;
    if (rv_tables_site_grid(ground, b, &grid) != RV_OK) {
        t->h_table = "not used: the ground is too lightly damped to tabulate (loss factor < 0.01)";
        return;
    }
    /* G lines are kept whatever happens to the H table */
    rv_tables_gstore_init(&t->gstore, t->cache, ground, b, &t->store);
    t->gstore.contact = contact; /* a rigid strip's fields are its own */
    rv_system_use_store(sys, &t->store);
    int hit = 0;
    double t0 = now();
    rv_status st = build ? rv_tables_htable(t->cache, ground, b, contact, &grid, rvs_job_threads(opts),
                                            opts->progress, opts->progress_user, &t->table, &hit)
                         : rv_tables_htable_lookup(t->cache, ground, b, contact, &grid, &t->table);
    t->seconds = now() - t0;
    if (st != RV_OK) {
        t->h_table = "not used: building the table failed";
        return;
    }
    if (!t->table) {
        t->h_table = "not cached";
        return;
    }
    t->h_table = build && !hit ? "built" : hit == 2 ? "hit (shared)" : "hit";
    rv_system_use_table(sys, t->table);
}

void rvs_site_tables_close(rvs_site_tables *t)
{
    rv_htable_destroy(t->table);
    rv_cache_close(t->cache);
    rvs_shared_cache_close(t->shared);
    memset(t, 0, sizeof *t);
}

cJSON *rvs_site_tables_json(const rvs_site_tables *t)
{
    cJSON *o = cJSON_CreateObject();
    if (!o) return NULL;
    if (t->path && !t->path_hidden)
        cJSON_AddStringToObject(o, "path", t->path);
    else if (!t->path)
        cJSON_AddNullToObject(o, "path");
    cJSON_AddStringToObject(o, "h_table", t->h_table ? t->h_table : "off");
    cJSON_AddNumberToObject(o, "seconds", t->seconds);
    if (t->shared_state) cJSON_AddStringToObject(o, "shared", t->shared_state);
    cJSON *g = cJSON_AddObjectToObject(o, "g_lines");
    if (g) {
        cJSON_AddNumberToObject(g, "hits", (double)t->gstore.hits);
        cJSON_AddNumberToObject(g, "misses", (double)t->gstore.misses);
    }
    return o;
}
