/* passby_site.c — see passby_site.h. */
#include "passby_site.h"

#include <unistd.h>

size_t pb_site_threads(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (size_t)n : 1;
}

int pb_site_make(rv_test *t, pb_site *s)
{
    static const rv_layer HALF = {0, 1.2e8, 0.35, 1800, 0.3, 0};
    static const rv_beam_props RAIL = {120, 1.26e7, 0.01};
    static const rv_spring_props PAD = {3.5e8, 0.15};
    static const rv_bar_props LIGHT = {1200, 3.15e8, 1.0};
    rv_ground_desc gd = {0, NULL, RV_BASE_HALFSPACE, HALF};
    rv_track_desc td;
    rv_htable_grid grid;
    rv_vehicle_error ve;
    rv_vehicle_axle va[2];
    rv_vehicle_train_info info;
    double radius;
    CHECK_OK(t, rv_ground_create(&gd, &s->g));
    CHECK_OK(t, rv_track_desc_ballasted(&RAIL, &PAD, 490, &LIGHT, NULL, 2.7, &td));
    CHECK_OK(t, rv_track_create(&td, &s->tr));
    CHECK_OK(t, rv_htable_grid_choose(s->g, 1.35, 40, &grid));
    CHECK_OK(t, rv_htable_build(s->g, 1.35, RV_CONTACT_CENTRE_LINE, &grid, pb_site_threads(), NULL, NULL, &s->tab));
    CHECK_OK(t, rv_vehicle_preset("haa_wagon", &s->vd));
    if (!(s->vd.length > 0)) s->vd.length = 12; /* not needed but for T */
    CHECK_OK(t, rv_vehicle_create(&s->vd, &s->veh, &ve));
    CHECK_OK(t, rv_vehicle_train_axles(&s->vd, 1, va, 2, &info, &ve));
    CHECK_OK(t, rv_vehicle_wheel_radius(&s->vd, &radius, &ve));
    for (int l = 0; l < 2; l++) {
        s->ax[l] = (rv_axle){va[l].position, va[l].load};
        CHECK_OK(t,
                 rv_vehicle_hertz_stiffness(radius, va[l].load, RV_VEHICLE_TYRE_CONED, &s->kh[l]));
    }
    s->length = info.length;
    /* a power law G_z = 1e-8 n^-3 m²/(cycle/m) over 0.01–20 cycle/m */
    double n[2] = {0.01, 20}, psd[2] = {1e-8 * 1e6, 1e-8 / 8000.0};
    CHECK_OK(t, rv_roughness_create(&s->rough));
    CHECK_OK(t, rv_roughness_add_psd(s->rough, 2, n, psd));
    CHECK_OK(t, rv_coupling_create(s->g, 1.35, NULL, &s->cp));
    CHECK_OK(t, rv_system_create(s->tr, s->cp, &s->sys));
    CHECK_OK(t, rv_system_use_table(s->sys, s->tab));
    return t->failures == 0;
}

void pb_site_drop(pb_site *s)
{
    rv_system_destroy(s->sys);
    rv_coupling_destroy(s->cp);
    rv_roughness_destroy(s->rough);
    rv_vehicle_destroy(s->veh);
    rv_htable_destroy(s->tab);
    rv_track_destroy(s->tr);
    rv_ground_destroy(s->g);
}
