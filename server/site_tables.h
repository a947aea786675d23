/*
 * site_tables.h — the front ends' side of the table cache: open the cache the
 * options name, get the site's H table from it (building and storing it on a
 * miss) and attach it to the job's track–ground system; report what happened.
 *
 * The cache is an accelerator, never a dependency: a cache that cannot be
 * opened or written leaves the job computing directly, with the reason in the
 * result's "cache" member. With opts->shared_cache the file has a second
 * level shared by every machine (shared_cache.h); "h_table" is then "hit
 * (shared)" when the table came from there, and "shared" says whether the
 * level could be used.
 */
#ifndef RVS_SITE_TABLES_H
#define RVS_SITE_TABLES_H

#include "jobs.h"

#include "cache/rv_tables.h"
#include "shared_cache.h"

#include <cjson/cJSON.h>

typedef struct {
    rv_cache *cache;
    rvs_shared_cache *shared; /* the second level, or NULL */
    const char *shared_state; /* NULL: none asked for; "on", or why not */
    rv_htable *table;
    rv_tables_gstore gstore;
    rv_table_store store;
    const char *path;
    int path_hidden;     /* opts->hide_cache_path: the result does not name the file */
    const char *h_table; /* "hit", "built", "off", "not cached", or why not */
    double seconds;      /* getting the table */
} rvs_site_tables;

/* Attaches the site's tables to sys (the ground and the coupling's b). With
 * build = 0 the H table is used only if the cache already has it (a job that
 * evaluates H on a few points must not pay a minute for the table). */
void rvs_site_tables_open(rvs_site_tables *t, const rvs_options *opts, const rv_ground *ground,
                          double b, rv_contact_model contact, rv_system *sys, int build);
void rvs_site_tables_close(rvs_site_tables *t);

/* {"path": ..., "h_table": ..., "seconds": ..., "g_lines": {"hits", "misses"}}
 * and "shared" with a second level */
cJSON *rvs_site_tables_json(const rvs_site_tables *t);

#endif
