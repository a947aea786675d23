/*
 * rv_tables.h — the site tables kept in the cache (rv_cache.h): what is
 * computed once per ground and contact width and then reused by every job on
 * that site, whatever its track, train or speed.
 *
 *   H table   rv_htable of H(β, ω) over the (β, ω) plane (rv_htable.h); its key
 *             hashes the ground (every layer's and the base's numbers), the
 *             contact half-width and the table grid.
 *   G lines   G_w(β_j, y, z, ω_j) on the points of a fixed-point spectrum, per
 *             receiver: the key adds the receiver and the points, so another
 *             train or track at the same speed and frequencies reuses them;
 *             another speed asks for other points and computes them once.
 *   |G|² profiles  the pass-by's |G_w(β, y, z, ω)|² over β (rv_passby.h) per
 *             receiver and frequency node: the key adds the receiver, ω and
 *             the profile tolerance — no speed, track or train, so every
 *             pass-by on the site reuses them.
 *
 * cache may be NULL everywhere: the tables are then computed and not kept.
 */
#ifndef RV_TABLES_H
#define RV_TABLES_H

#include "../response/rv_passby.h"
#include "../track/rv_moving.h"
#include "rv_cache.h"

/* The one grid a site's H table is built on, whatever the job, so that every
 * job on the site finds the same table: the physics grid of rv_htable.h out
 * to ρ_max = max(80 rad/m, 2π·500 Hz / c_s,min). In the moving frame a wheel
 * at Ω sees ω = Ω − βc, so a fast train's rail receptances reach twice the
 * top of the one-third octave range (250 Hz): with 250 Hz and 40 rad/m the
 * Ledsgård X2000 at 200 km/h spent 94 % of a warm job on points beyond the
 * table (4.7 s; 1.3 s now), for ~10 % more rings (log-spaced) to build. */
rv_status rv_tables_site_grid(const rv_ground *ground, double b, rv_htable_grid *grid);

/* The H table for the ground, half-width b and contact model on grid: from
 * the cache when it is there (*hit = 1 from the file, 2 from the cache's
 * second level), else built with n_threads threads and stored (*hit = 0; a
 * failed store is not an error — the table is still returned). With a
 * second level that locks, only one caller anywhere builds a missing table;
 * the others wait for it and then read the table it stored. */
rv_status rv_tables_htable(rv_cache *cache, const rv_ground *ground, double b,
                           rv_contact_model contact, const rv_htable_grid *grid, size_t n_threads, rv_progress_fn progress,
                           void *user, rv_htable **out, int *hit);

/* The H table if the cache has it (*out = NULL on a miss); never builds. */
rv_status rv_tables_htable_lookup(rv_cache *cache, const rv_ground *ground, double b,
                                  rv_contact_model contact, const rv_htable_grid *grid,
                                  rv_htable **out);

/* A G store backed by the cache for the ground and half-width b (the ground
 * is borrowed). Counts its hits and misses. The fields are those of the
 * contact stress: the centre line and the strip mean share the uniform
 * stress's (and its keys, which predate the choice); set contact to
 * RV_CONTACT_RIGID after init for a rigid strip's, which are keyed apart. */
typedef struct {
    rv_cache *cache;
    const rv_ground *ground;
    double b;
    unsigned long hits, misses;
    rv_contact_model contact; /* init: RV_CONTACT_CENTRE_LINE (a uniform stress) */
} rv_tables_gstore;

/* Fills *out with callbacks that use *state (which must outlive the system). */
void rv_tables_gstore_init(rv_tables_gstore *state, rv_cache *cache, const rv_ground *ground,
                           double b, rv_table_store *out);

/* A |G|² profile store backed by the cache, for the ground, b and the
 * profile tolerance tol the pass-by will use. Counts its hits and misses. */
typedef struct {
    rv_cache *cache;
    const rv_ground *ground;
    double b, tol;
    unsigned long hits, misses;
    rv_contact_model contact; /* as rv_tables_gstore's */
} rv_tables_pstore;

void rv_tables_pstore_init(rv_tables_pstore *state, rv_cache *cache, const rv_ground *ground,
                           double b, double tol, rv_profile_store *out);

#endif
