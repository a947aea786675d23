/*
 * test_tables.c — site tables through the SQLite cache: a table built once is
 * found again by the next job (bit for bit), another site misses, and spectra
 * served from stored G lines equal the computed ones.
 */
#include "cache/rv_tables.h"
#include "rv_test.h"

#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static const rv_layer SOFT = {2.0, 3e7, 0.47, 1550, 0.1, 0};

static void t_site_tables_round_trip(rv_test *t)
{
    char path[] = "/tmp/railvib-tables-XXXXXX";
    int fd = mkstemp(path);
    if (!CHECK(t, fd >= 0)) return;
    close(fd);
    unlink(path);
    rv_ground *g, *g2;
    rv_ground_desc gd = {0, NULL, RV_BASE_HALFSPACE, SOFT};
    CHECK_OK(t, rv_ground_create(&gd, &g));
    rv_layer other = SOFT;
    other.loss_factor = 0.11;
    rv_ground_desc gd2 = {0, NULL, RV_BASE_HALFSPACE, other};
    CHECK_OK(t, rv_ground_create(&gd2, &g2));
    rv_cache *cache;
    CHECK_OK(t, rv_cache_open(path, 1 << 28, &cache));
    rv_htable_grid grid;
    CHECK_OK(t, rv_htable_grid_choose(g, 1.35, 4, &grid));
    rv_htable *a = NULL, *b = NULL, *c = NULL;
    int hit = -1;
    CHECK_OK(t, rv_tables_htable(cache, g, 1.35, RV_CONTACT_CENTRE_LINE, &grid, 2, NULL, NULL, &a, &hit));
    CHECK(t, hit == 0);
    CHECK_OK(t, rv_tables_htable(cache, g, 1.35, RV_CONTACT_CENTRE_LINE, &grid, 2, NULL, NULL, &b, &hit));
    CHECK(t, hit == 1);
    size_t na, nb;
    const double *da = rv_htable_data(a, &na), *db = rv_htable_data(b, &nb);
    CHECK(t, na == nb && memcmp(da, db, na * sizeof *da) == 0);
    /* another ground is another key */
    rv_htable_grid grid2;
    CHECK_OK(t, rv_htable_grid_choose(g2, 1.35, 4, &grid2));
    CHECK_OK(t, rv_tables_htable(cache, g2, 1.35, RV_CONTACT_CENTRE_LINE, &grid2, 1, NULL, NULL, &c, &hit));
    CHECK(t, hit == 0);

    /* G lines: the second spectrum job is served from the store, identically */
    rv_beam_props rail = {120, 1.26e7, 0.01};
    rv_spring_props pad = {3.5e8, 0.15};
    rv_bar_props bal = {1200, 3.15e8, 1.0};
    rv_track_desc td;
    rv_track *tr;
    CHECK_OK(t, rv_track_desc_ballasted(&rail, &pad, 490, &bal, NULL, 2.7, &td));
    CHECK_OK(t, rv_track_create(&td, &tr));
    rv_coupling *cp;
    rv_system *s;
    CHECK_OK(t, rv_coupling_create(g, 1.35, NULL, &cp));
    CHECK_OK(t, rv_system_create(tr, cp, &s));
    rv_tables_gstore gs;
    rv_table_store store;
    rv_tables_gstore_init(&gs, cache, g, 1.35, &store);
    CHECK_OK(t, rv_system_use_store(s, &store));
    rv_axle ax[2] = {{0, 1e5}, {-2.6, 1e5}};
    double f[4] = {1, 3, 9, 27};
    rv_receiver rec[2] = {{10, 0}, {25, 0}};
    rv_spectra *s1, *s2;
    CHECK_OK(t, rv_fixed_point_spectra(s, 0, 30, 2, ax, 4, f, 2, rec, 4u, NULL, NULL, &s1));
    CHECK(t, gs.misses == 2 && gs.hits == 0);
    CHECK_OK(t, rv_fixed_point_spectra(s, 0, 30, 2, ax, 4, f, 2, rec, 4u, NULL, NULL, &s2));
    CHECK(t, gs.hits == 2);
    for (size_t i = 0; i < 2 * 3 * 4; i++) CHECK(t, s1->ground[i] == s2->ground[i]);
    rv_spectra_destroy(s1);
    rv_spectra_destroy(s2);
    rv_system_destroy(s);
    rv_coupling_destroy(cp);
    rv_track_destroy(tr);
    rv_htable_destroy(a);
    rv_htable_destroy(b);
    rv_htable_destroy(c);
    rv_cache_close(cache);
    rv_ground_destroy(g);
    rv_ground_destroy(g2);
    unlink(path);
    char wal[64];
    snprintf(wal, sizeof wal, "%s-wal", path);
    unlink(wal);
    snprintf(wal, sizeof wal, "%s-shm", path);
    unlink(wal);
}

static void t_damping_model_in_the_key(rv_test *t)
{
    /* A causal ground's tables never serve a hysteretic one or back: the same
     * numbers with "damping": "causal" are another key. Through the G store
     * (lookup/store callbacks, no computation): G lines stored for the
     * hysteretic ground are found for it, and for a ground that names the
     * hysteretic model explicitly (the zero of the enum: the same key), but not
     * for its causal twin, whose own lines are then found for it alone. */
    char path[] = "/tmp/railvib-tables-XXXXXX";
    int fd = mkstemp(path);
    if (!CHECK(t, fd >= 0)) return;
    close(fd);
    unlink(path);
    rv_layer causal = SOFT, explicit_h = SOFT;
    causal.damping = RV_DAMPING_CAUSAL;
    explicit_h.damping = RV_DAMPING_HYSTERETIC;
    rv_ground_desc dh = {0, NULL, RV_BASE_HALFSPACE, SOFT}, dc = {0, NULL, RV_BASE_HALFSPACE, causal},
                   de = {0, NULL, RV_BASE_HALFSPACE, explicit_h};
    rv_ground *gh, *gc, *ge;
    CHECK_OK(t, rv_ground_create(&dh, &gh));
    CHECK_OK(t, rv_ground_create(&dc, &gc));
    CHECK_OK(t, rv_ground_create(&de, &ge));
    rv_cache *cache;
    CHECK_OK(t, rv_cache_open(path, 1 << 24, &cache));
    rv_tables_gstore sh, sc, se;
    rv_table_store th, tc, te;
    rv_tables_gstore_init(&sh, cache, gh, 1.35, &th);
    rv_tables_gstore_init(&sc, cache, gc, 1.35, &tc);
    rv_tables_gstore_init(&se, cache, ge, 1.35, &te);
    double beta[2] = {0.1, 0.2}, omega[2] = {6, 12}, err[2] = {1e-9, 1e-9}, e2[2];
    rv_complex G[2] = {CMPLX(1, 2), CMPLX(3, 4)}, G2[2];
    CHECK_OK(t, th.store(th.user, 10, 0, 2, beta, omega, G, err));
    CHECK_OK(t, th.lookup(th.user, 10, 0, 2, beta, omega, G2, e2));
    CHECK(t, G2[0] == G[0] && G2[1] == G[1]);
    CHECK_OK(t, te.lookup(te.user, 10, 0, 2, beta, omega, G2, e2));
    CHECK(t, tc.lookup(tc.user, 10, 0, 2, beta, omega, G2, e2) == RV_ERANGE);
    rv_complex Gc[2] = {CMPLX(5, 6), CMPLX(7, 8)};
    CHECK_OK(t, tc.store(tc.user, 10, 0, 2, beta, omega, Gc, err));
    CHECK_OK(t, tc.lookup(tc.user, 10, 0, 2, beta, omega, G2, e2));
    CHECK(t, G2[0] == Gc[0] && G2[1] == Gc[1]);
    CHECK_OK(t, th.lookup(th.user, 10, 0, 2, beta, omega, G2, e2));
    CHECK(t, G2[0] == G[0] && G2[1] == G[1]);
    rv_cache_close(cache);
    unlink(path);
    char wal[64];
    snprintf(wal, sizeof wal, "%s-wal", path);
    unlink(wal);
    snprintf(wal, sizeof wal, "%s-shm", path);
    unlink(wal);
    rv_ground_destroy(gh);
    rv_ground_destroy(gc);
    rv_ground_destroy(ge);
}

static void t_rigid_fields_keyed_apart(rv_test *t)
{
    /* The centre line and the strip mean load the ground with the same
     * uniform stress, so their G lines and |G|² profiles are one (and keep
     * the key they had); the rigid strip's solved stress makes other fields,
     * which must never be served for them or back. Through the stores'
     * callbacks, as damping_model_in_the_key. */
    char path[] = "/tmp/railvib-tables-XXXXXX";
    int fd = mkstemp(path);
    if (!CHECK(t, fd >= 0)) return;
    close(fd);
    unlink(path);
    rv_ground_desc d = {0, NULL, RV_BASE_HALFSPACE, SOFT};
    rv_ground *g;
    CHECK_OK(t, rv_ground_create(&d, &g));
    rv_cache *cache;
    CHECK_OK(t, rv_cache_open(path, 1 << 24, &cache));
    rv_tables_gstore su, sr;
    rv_table_store tu, tr;
    rv_tables_gstore_init(&su, cache, g, 1.35, &tu);
    rv_tables_gstore_init(&sr, cache, g, 1.35, &tr);
    sr.contact = RV_CONTACT_RIGID;
    double beta[2] = {0.1, 0.2}, omega[2] = {6, 12}, err[2] = {1e-9, 1e-9}, e2[2];
    rv_complex G[2] = {CMPLX(1, 2), CMPLX(3, 4)}, G2[2];
    CHECK_OK(t, tu.store(tu.user, 10, 0, 2, beta, omega, G, err));
    CHECK(t, tr.lookup(tr.user, 10, 0, 2, beta, omega, G2, e2) == RV_ERANGE);
    su.contact = RV_CONTACT_STRIP_MEAN; /* the same uniform stress: the same line */
    CHECK_OK(t, tu.lookup(tu.user, 10, 0, 2, beta, omega, G2, e2));
    CHECK(t, G2[0] == G[0] && G2[1] == G[1]);
    rv_tables_pstore pu, pr;
    rv_profile_store qu, qr;
    rv_tables_pstore_init(&pu, cache, g, 1.35, 0.02, &qu);
    rv_tables_pstore_init(&pr, cache, g, 1.35, 0.02, &qr);
    pr.contact = RV_CONTACT_RIGID;
    double prof[4] = {0.1, 1, 0.2, 2}, *back = NULL;
    size_t n = 0;
    CHECK_OK(t, qu.store(qu.user, 10, 0, 6, 2, prof));
    CHECK(t, qr.lookup(qr.user, 10, 0, 6, &n, &back) == RV_ERANGE);
    free(back);
    back = NULL;
    CHECK_OK(t, qu.lookup(qu.user, 10, 0, 6, &n, &back));
    CHECK(t, n == 2 && back && back[3] == 2);
    free(back);
    rv_cache_close(cache);
    unlink(path);
    char wal[64];
    snprintf(wal, sizeof wal, "%s-wal", path);
    unlink(wal);
    snprintf(wal, sizeof wal, "%s-shm", path);
    unlink(wal);
    rv_ground_destroy(g);
}

const rv_test_case rv_suite_tables[] = {
    {"site_tables_round_trip", t_site_tables_round_trip},
    {"damping_model_in_the_key", t_damping_model_in_the_key},
    {"rigid_fields_keyed_apart", t_rigid_fields_keyed_apart},
    {NULL, NULL},
};
