/*
 * passby_site.h — the small site of the pass-by and time-history tests: a
 * homogeneous, heavily damped half-space (c_s ≈ 157 m/s, η = 0.3), whose H
 * table builds in seconds; the lighter ballasted track of thesis table 1.8;
 * the HAA wagon (two axles) of table 1.1 with its Hertz springs; a power-law
 * roughness G_z = 1e-8 n^-3 m²/(cycle/m) over 0.01–20 cycle/m.
 */
#ifndef RV_TEST_PASSBY_SITE_H
#define RV_TEST_PASSBY_SITE_H

#include "response/rv_roughness.h"
#include "rv_test.h"
#include "track/rv_moving.h"
#include "vehicle/rv_vehicle.h"

#include <stddef.h>

typedef struct {
    rv_ground *g;
    rv_track *tr;
    rv_htable *tab;
    rv_vehicle *veh;
    rv_vehicle_desc vd;
    rv_axle ax[2];
    double kh[2];
    double length;
    rv_roughness *rough;
    rv_coupling *cp;
    rv_system *sys;
} pb_site;

/* The online CPUs (for the table build and the pass-by's threads). */
size_t pb_site_threads(void);
/* Builds everything; nonzero when it all worked (failures are checks of t). */
int pb_site_make(rv_test *t, pb_site *s);
void pb_site_drop(pb_site *s);

#endif
