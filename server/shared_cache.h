/*
 * shared_cache.h — the second level of the Green's-function table cache
 * (rv_cache.h, "a second level") in the PostgreSQL database of a railvibd
 * job store (--store postgresql://...): the table railvibd_tables, keyed by
 * the same content hash as the local cache.db, so that a site's table built
 * on one machine serves the workers of every other.
 *
 * The build lock is a session advisory lock on the key: a second job that
 * needs the same missing table waits for the first one's build and then
 * reads its table; if the first one's process dies, its connection closes,
 * the lock goes with it and the waiter builds the table itself.
 *
 * The table is created by railvibd's schema migrations (store_pg.c); before
 * that every get is a miss and every put fails quietly. Nothing is evicted
 * here: the tables are those of the sites the team studies (tens of MB each);
 * an administrator may DELETE rows of railvibd_tables by their "used" time.
 *
 * One handle per rv_cache handle (one thread at a time).
 */
#ifndef RVS_SHARED_CACHE_H
#define RVS_SHARED_CACHE_H

#include "cache/rv_cache.h"

#include <stddef.h>

typedef struct rvs_shared_cache rvs_shared_cache;

/* Connects to url; RV_OK with *out and *level (the callbacks, user = *out),
 * else RV_EIO with why[] (the connection's error, never the password). */
rv_status rvs_shared_cache_open(const char *url, rvs_shared_cache **out, rv_cache_level *level,
                                char *why, size_t why_size);
void rvs_shared_cache_close(rvs_shared_cache *c);

#endif
