/*
 * jobs_passby.c — the "passby" job kind: a train at a speed on a site, the
 * vertical ground vibration at receivers as one-third octave band levels and
 * narrow-band spectra, quasi-static and dynamic parts apart, and the dynamic
 * wheel–rail forces (core/response/rv_passby.h; MODEL.md §5–7).
 *
 *   {"kind": "passby", "site": {...},
 *    "train": {"vehicles": [{"preset": "mk3_coach", "count": 2, ...fields}, ...]}
 *           | {"axles": [{"position": m, "load": N}, ...]}   (quasi-static only),
 *    "speed": m/s, "receivers": [{"y": m, "z": m}],
 *    "roughness": R | [R, ...]   (required with vehicles; components add:
 *                                  rail + wheel),
 *       R = {"preset": name} | {"psd": {"wavenumber": [cycle/m], "psd": [m²/(cycle/m)]}}
 *         | {"third_octave_levels": {"wavelength": [m], "level": [dB re 1 µm]}},
 *    "frequency_range": [lo, hi]  (nominal band centres, Hz; default [1, 100]),
 *    "pass_by_time": s            (default: train length / speed),
 *    "tyre": "coned" | "worn"     (Hertz constant; default "coned"),
 *    "nodes_per_band": 2..16 even (default 4)}
 *
 * A vehicle entry is a preset (thesis table 1.1 / 7.1) with any of its
 * numeric fields overridden, or a complete description with "type"; field
 * names are those of thesis_tables.json. The site's H table is built on a
 * miss (a pass-by evaluates H on 10⁵–10⁶ points), the |G|² profiles and the
 * quasi-static G come from the cache when there.
 */
#include "jobs_site.h"

#include "cache/rv_tables.h"
#include "response/rv_bands.h"
#include "response/rv_passby.h"
#include "vehicle/rv_vehicle.h"

#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define MAX_VEHICLES  100
#define MAX_COUNT     50
#define MAX_WHEELSETS 200
#define MAX_AXLES     1000
#define MAX_SPEED     150.0 /* m/s: 540 km/h, past any train on a ballasted track */
#define MAX_RECEIVERS 20
#define MAX_TABLE     10000
#define V_REF         1e-9    /* m/s, ISO 1683 */
#define VDB_REF       2.54e-8 /* m/s, 1 µin/s (FTA) */
#define A_REF         1e-6    /* m/s² */

static const char *const passby_fields[] = {
    "kind",         "notes", "site",           "train",          "speed", "receivers",
    "roughness",    "frequency_range", "pass_by_time", "tyre", "nodes_per_band", NULL};
static const char *const tyre_names[] = {"coned", "worn", NULL};

/* ---- vehicles -------------------------------------------------------------------- */

typedef struct {
    const char *name;
    size_t offset;
} vfield;

#define VF(f) {#f, offsetof(rv_vehicle_desc, f)}
static const vfield vehicle_numbers[] = {
    VF(body_mass),
    VF(body_pitch_inertia),
    VF(bogie_mass),
    VF(bogie_pitch_inertia),
    VF(secondary_stiffness_per_bogie),
    VF(secondary_damping_per_bogie),
    VF(secondary_damper_series_stiffness_per_bogie),
    VF(secondary_loss_factor),
    VF(primary_stiffness_per_axle),
    VF(primary_damping_per_axle),
    VF(primary_damper_series_stiffness_per_axle),
    VF(primary_loss_factor),
    VF(bogie_centre_half_distance),
    VF(bogie_wheelbase_half),
    VF(axle_half_spacing),
    VF(wheelset_mass),
    VF(wheel_diameter),
    VF(length),
    VF(suspended_mass),
    VF(unsprung_mass),
    VF(suspension_stiffness),
    VF(suspension_damping),
    VF(suspension_damper_series_stiffness),
    VF(suspension_loss_factor),
    VF(wheel_radius),
    {NULL, 0},
};
#undef VF

typedef struct {
    rvs_site_run run;
    /* train */
    rv_vehicle_desc *desc; /* one per vehicle of the train (counts expanded) */
    rv_vehicle **veh;
    size_t n_vehicles;
    rv_axle *axles;
    double *hertz;
    size_t n_axles;
    double train_length;
    const char *train_from; /* "vehicles" | "axles" */
    int tyre;
    /* run */
    double speed, f_lo, f_hi, pass_by_time;
    int pass_by_time_given;
    double nodes_per_band;
    rv_receiver *rec;
    size_t nr;
    rv_roughness *rough;
    rv_passby_result *res;
    rv_tables_pstore pstore;
    rv_profile_store profile_store;
    cJSON *warnings;
    size_t n_warnings;
    double seconds;
} passby_job;

/* A vehicle entry into d: the preset (or type) first, then every other member
 * as a field of rv_vehicle_desc. */
static void read_vehicle(rvs_ctx *c, const cJSON *e, rv_vehicle_desc *d, double *count)
{
    const char *preset = NULL, *type = NULL;
    *count = 1;
    memset(d, 0, sizeof *d);
    int hp = rvs_get_string(c, e, "preset", 0, &preset);
    int ht = rvs_get_string(c, e, "type", 0, &type);
    if (hp == RVS_PRESENT && ht == RVS_PRESENT) {
        rvs_fail_at(c, "type", "give either a preset or a type, not both", rvs_item(e, "type"));
        return;
    }
    if (hp == RVS_PRESENT) {
        if (rv_vehicle_preset(preset, d) != RV_OK) {
            char rule[256];
            size_t n = (size_t)snprintf(rule, sizeof rule, "unknown vehicle preset; known:");
            for (size_t i = 0; i < rv_vehicle_preset_count() && n < sizeof rule; i++)
                n += (size_t)snprintf(rule + n, sizeof rule - n, " %s", rv_vehicle_preset_name(i));
            rvs_fail_at(c, "preset", rule, rvs_item(e, "preset"));
            return;
        }
    } else if (ht == RVS_PRESENT) {
        rv_vehicle_type tp;
        if (rv_vehicle_type_parse(type, &tp) != RV_OK || tp == RV_VEHICLE_GENERAL) {
            rvs_fail_at(c, "type", "must be \"I\", \"II\", \"III\", \"IV\" or \"one_axle\"",
                        rvs_item(e, "type"));
            return;
        }
        d->type = tp;
        for (const vfield *f = vehicle_numbers; f->name; f++)
            *(double *)((char *)d + f->offset) = NAN;
    } else {
        if (hp == RVS_ABSENT && ht == RVS_ABSENT)
            rvs_fail(c, "needs a \"preset\" (e.g. \"mk3_coach\") or a \"type\" with its fields", e);
        return;
    }
    for (const cJSON *m = e->child; m; m = m->next) {
        if (!strcmp(m->string, "preset") || !strcmp(m->string, "type") ||
            !strcmp(m->string, "notes"))
            continue;
        if (!strcmp(m->string, "count")) {
            if (rvs_get_number(c, e, "count", 0, count) == RVS_PRESENT &&
                !(*count >= 1 && *count <= MAX_COUNT && *count == floor(*count)))
                rvs_fail_at(c, "count", "must be a whole number from 1 to 50", m);
            continue;
        }
        if (!strcmp(m->string, "axles")) {
            double a;
            if (rvs_get_number(c, e, "axles", 0, &a) == RVS_PRESENT) d->axles = (int)a;
            continue;
        }
        const vfield *f = vehicle_numbers;
        while (f->name && strcmp(f->name, m->string))
            f++;
        if (!f->name) {
            rvs_fail_at(c, m->string, "unknown field", m);
            continue;
        }
        double v;
        if (rvs_get_number(c, e, m->string, 0, &v) == RVS_PRESENT) *(double *)((char *)d + f->offset) = v;
    }
    rv_vehicle_error err = {0, NULL};
    if (rv_vehicle_check(d, &err) != RV_OK)
        rvs_fail_at(c, err.field ? err.field : "type",
                    "missing or out of range for this vehicle type (masses, stiffnesses and "
                    "lengths > 0, damping and loss factors >= 0)",
                    err.field ? rvs_item(e, err.field) : e);
}

static void read_train(rvs_ctx *c, const cJSON *doc, passby_job *job)
{
    const cJSON *train, *list;
    size_t n = 0, i = 0;
    if (rvs_get_object(c, doc, "train", 1, &train) != RVS_PRESENT) return;
    size_t mark = rvs_push_key(c, "train");
    static const char *const train_fields[] = {"vehicles", "axles", "notes", NULL};
    rvs_check_fields(c, train, train_fields);
    int hv = rvs_item(train, "vehicles") != NULL, ha = rvs_item(train, "axles") != NULL;
    if (hv == ha) {
        rvs_fail(c, "give exactly one of \"vehicles\" (a list of vehicles) and \"axles\" (axle "
                    "loads only: no dynamic part)",
                 train);
    } else if (hv && rvs_get_array(c, train, "vehicles", 1, MAX_VEHICLES, &list, &n) == RVS_PRESENT) {
        job->train_from = "vehicles";
        size_t mv = rvs_push_key(c, "vehicles");
        rv_vehicle_desc *tmp = calloc(n, sizeof *tmp);
        double *counts = calloc(n, sizeof *counts);
        size_t total = 0;
        for (const cJSON *e = list->child; tmp && counts && e; e = e->next, i++) {
            size_t m = rvs_push_index(c, i);
            if (!cJSON_IsObject(e)) rvs_fail(c, "must be an object {\"preset\": name, ...}", e);
            else read_vehicle(c, e, &tmp[i], &counts[i]);
            total += (size_t)counts[i];
            rvs_pop(c, m);
        }
        if (!tmp || !counts) rvs_fail(c, "out of memory", NULL);
        else if (rvs_error_count(c) == 0) {
            job->desc = calloc(total, sizeof *job->desc);
            if (!job->desc) rvs_fail(c, "out of memory", NULL);
            for (size_t k = 0; job->desc && k < n; k++)
                for (size_t q = 0; q < (size_t)counts[k]; q++)
                    job->desc[job->n_vehicles++] = tmp[k];
        }
        free(tmp);
        free(counts);
        rvs_pop(c, mv);
        if (job->desc && rvs_error_count(c) == 0) {
            size_t nw = 0;
            for (size_t k = 0; k < job->n_vehicles; k++)
                nw += rv_vehicle_wheelset_count(&job->desc[k]);
            if (nw > MAX_WHEELSETS) {
                rvs_fail_at(c, "vehicles", "at most 200 wheelsets in one train", list);
            } else {
                rv_vehicle_axle *va = calloc(nw, sizeof *va);
                rv_vehicle_train_info info;
                rv_vehicle_error err = {0, NULL};
                job->axles = calloc(nw, sizeof *job->axles);
                if (!va || !job->axles) {
                    rvs_fail(c, "out of memory", NULL);
                } else if (rv_vehicle_train_axles(job->desc, job->n_vehicles, va, nw, &info, &err) !=
                           RV_OK) {
                    size_t mm = rvs_push_key(c, "vehicles");
                    rvs_fail(c,
                             "every vehicle of a train needs a length (m) no shorter than its "
                             "axle span: add \"length\" (thesis table 1.1 gives none for some)",
                             list);
                    rvs_pop(c, mm);
                } else {
                    job->n_axles = nw;
                    job->train_length = info.length;
                    for (size_t l = 0; l < nw; l++)
                        job->axles[l] = (rv_axle){va[l].position, va[l].load};
                }
                free(va);
            }
        }
    } else if (ha && rvs_get_array(c, train, "axles", 1, MAX_AXLES, &list, &n) == RVS_PRESENT) {
        job->train_from = "axles";
        job->axles = calloc(n, sizeof *job->axles);
        if (!job->axles) {
            rvs_fail(c, "out of memory", NULL);
        } else {
            size_t ma = rvs_push_key(c, "axles");
            static const char *const axle_fields[] = {"position", "load", "notes", NULL};
            double lo = INFINITY, hi = -INFINITY;
            for (const cJSON *e = list->child; e; e = e->next, i++) {
                size_t m = rvs_push_index(c, i);
                if (!cJSON_IsObject(e)) {
                    rvs_fail(c, "must be an object {\"position\": m, \"load\": N}", e);
                } else {
                    rvs_check_fields(c, e, axle_fields);
                    rvs_read_bounded(c, e, "position", 1, -5000, 5000, "must be from -5000 to 5000 m",
                                     &job->axles[i].position);
                    rvs_read_bounded(c, e, "load", 1, 0, 1e7, "must be >= 0 and <= 1e7 N",
                                     &job->axles[i].load);
                    lo = fmin(lo, job->axles[i].position);
                    hi = fmax(hi, job->axles[i].position);
                }
                rvs_pop(c, m);
            }
            rvs_pop(c, ma);
            job->n_axles = n;
            job->train_length = hi > lo ? hi - lo : 0;
        }
    }
    rvs_pop(c, mark);
}

/* ---- roughness -------------------------------------------------------------------- */

static void read_table(rvs_ctx *c, const cJSON *obj, const char *key, const char *xk, const char *yk,
                       double **x, double **y, size_t *n)
{
    const cJSON *t, *ax, *ay;
    size_t nx = 0, ny = 0;
    *x = *y = NULL;
    *n = 0;
    if (rvs_get_object(c, obj, key, 1, &t) != RVS_PRESENT) return;
    size_t mark = rvs_push_key(c, key);
    const char *const fields[] = {xk, yk, NULL};
    rvs_check_fields(c, t, fields);
    int okx = rvs_get_array(c, t, xk, 1, MAX_TABLE, &ax, &nx) == RVS_PRESENT;
    int oky = rvs_get_array(c, t, yk, 1, MAX_TABLE, &ay, &ny) == RVS_PRESENT;
    if (okx && oky) {
        if (nx != ny) {
            rvs_fail_at(c, yk, "must have as many entries as the other array", ay);
        } else {
            *x = malloc(nx * sizeof **x);
            *y = malloc(nx * sizeof **y);
            if (*x && *y) {
                rvs_read_numbers(c, xk, ax, 0, 0, *x);
                rvs_read_numbers(c, yk, ay, 0, 0, *y);
                *n = nx;
            }
        }
    }
    rvs_pop(c, mark);
}

static void read_roughness_one(rvs_ctx *c, const cJSON *e, rv_roughness *r)
{
    static const char *const fields[] = {"preset", "psd", "third_octave_levels", "notes", NULL};
    const char *name, *notes;
    rvs_check_fields(c, e, fields);
    rvs_get_string(c, e, "notes", 0, &notes);
    int forms = (rvs_item(e, "preset") != NULL) + (rvs_item(e, "psd") != NULL) +
                (rvs_item(e, "third_octave_levels") != NULL);
    if (forms != 1) {
        rvs_fail(c, "give exactly one of \"preset\", \"psd\" and \"third_octave_levels\"", e);
        return;
    }
    if (rvs_get_string(c, e, "preset", 0, &name) == RVS_PRESENT) {
        rv_roughness_preset p;
        if (rv_roughness_preset_by_name(name, &p) != RV_OK) {
            char rule[320];
            size_t n = (size_t)snprintf(rule, sizeof rule, "unknown roughness preset; known:");
            for (int i = 0; i < RV_ROUGHNESS_PRESET_COUNT && n < sizeof rule; i++) {
                rv_roughness_preset_info info;
                if (rv_roughness_preset_get((rv_roughness_preset)i, &info) == RV_OK)
                    n += (size_t)snprintf(rule + n, sizeof rule - n, " %s", info.name);
            }
            rvs_fail_at(c, "preset", rule, rvs_item(e, "preset"));
        } else if (rv_roughness_add_preset(r, p) != RV_OK) {
            rvs_fail_at(c, "preset", "could not be set up", rvs_item(e, "preset"));
        }
        return;
    }
    double *x, *y;
    size_t n;
    if (rvs_item(e, "psd")) {
        read_table(c, e, "psd", "wavenumber", "psd", &x, &y, &n);
        if (n && rv_roughness_add_psd(r, n, x, y) != RV_OK)
            rvs_fail_at(c, "psd",
                        "needs >= 2 points with wavenumber (cycle/m) > 0 strictly increasing and "
                        "psd (m^2/(cycle/m)) > 0",
                        rvs_item(e, "psd"));
    } else {
        read_table(c, e, "third_octave_levels", "wavelength", "level", &x, &y, &n);
        if (n && rv_roughness_add_third_octave(r, n, x, y) != RV_OK)
            rvs_fail_at(c, "third_octave_levels",
                        "wavelengths (m) must be one-third octave band centres (e.g. 0.25, "
                        "0.315, ...), each at most once; levels in dB re 1 um",
                        rvs_item(e, "third_octave_levels"));
    }
    free(x);
    free(y);
}

static void read_roughness(rvs_ctx *c, const cJSON *doc, passby_job *job)
{
    const cJSON *r = rvs_item(doc, "roughness");
    int dynamic = job->train_from && !strcmp(job->train_from, "vehicles");
    if (!r) {
        if (dynamic)
            rvs_fail_at(c, "roughness",
                        "required with vehicles: the dynamic wheel-rail forces come from it "
                        "(e.g. {\"preset\": \"fra_class_6\"})",
                        NULL);
        return;
    }
    if (job->train_from && !dynamic) {
        rvs_fail_at(c, "roughness", "an axle list has no vehicle dynamics: give vehicles, or "
                                    "drop roughness", r);
        return;
    }
    if (rv_roughness_create(&job->rough) != RV_OK) {
        rvs_fail_at(c, "roughness", "out of memory", NULL);
        return;
    }
    size_t mark = rvs_push_key(c, "roughness");
    if (cJSON_IsObject(r)) {
        read_roughness_one(c, r, job->rough);
    } else if (cJSON_IsArray(r) && cJSON_GetArraySize(r) >= 1 && cJSON_GetArraySize(r) <= 8) {
        size_t i = 0;
        for (const cJSON *e = r->child; e; e = e->next, i++) {
            size_t m = rvs_push_index(c, i);
            if (cJSON_IsObject(e)) read_roughness_one(c, e, job->rough);
            else rvs_fail(c, "must be an object", e);
            rvs_pop(c, m);
        }
    } else {
        rvs_fail(c, "must be an object, or an array of 1 to 8 objects whose spectra add (rail + wheel)",
                 r);
    }
    rvs_pop(c, mark);
}

/* ---- validation ------------------------------------------------------------------ */

static void validate_passby(rvs_ctx *c, const cJSON *doc, passby_job *job)
{
    const char *text;
    const cJSON *site, *range;
    size_t n;
    rvs_check_fields(c, doc, passby_fields);
    rvs_get_string(c, doc, "notes", 0, &text);
    if (rvs_get_object(c, doc, "site", 1, &site) == RVS_PRESENT)
        rvs_site_from_json(c, "site", site, &job->run.site);
    rvs_read_bounded(c, doc, "speed", 1, 0, MAX_SPEED, "must be > 0 and <= 150 m/s", &job->speed);
    if (rvs_item(doc, "speed") && !(job->speed > 0))
        rvs_fail_at(c, "speed", "must be > 0 and <= 150 m/s (a pass-by needs a moving train)",
                    rvs_item(doc, "speed"));
    read_train(c, doc, job);
    read_roughness(c, doc, job);
    rvs_read_receivers(c, doc, &job->run.site, &job->rec, &job->nr);
    if (job->nr > MAX_RECEIVERS)
        rvs_fail_at(c, "receivers", "at most 20 receivers in one pass-by job", rvs_item(doc, "receivers"));
    if (job->nr == 0 && job->run.site.foundation_ok && job->run.site.layered)
        rvs_fail_at(c, "receivers", "required: at least one receiver {\"y\": m}", NULL);
    job->f_lo = 1;
    job->f_hi = 100; /* the documented default */
    if (rvs_get_array(c, doc, "frequency_range", 0, 2, &range, &n) == RVS_PRESENT) {
        double v[2] = {0, 0};
        int k1, k2;
        if (n != 2 || rvs_read_numbers(c, "frequency_range", range, 0, 0, v) != 0 ||
            rv_band_range(v[0], v[1], &k1, &k2) != RV_OK || v[0] < 0.5 || v[1] > 400)
            rvs_fail_at(c, "frequency_range",
                        "must be [lo, hi]: two one-third octave band centres (nominal, Hz), "
                        "0.5 <= lo <= hi <= 400",
                        range);
        else {
            job->f_lo = v[0];
            job->f_hi = v[1];
        }
    }
    if (rvs_get_number(c, doc, "pass_by_time", 0, &job->pass_by_time) == RVS_PRESENT) {
        job->pass_by_time_given = 1;
        if (!(job->pass_by_time > 0 && job->pass_by_time <= 3600))
            rvs_fail_at(c, "pass_by_time", "must be > 0 and <= 3600 s", rvs_item(doc, "pass_by_time"));
    }
    job->nodes_per_band = RV_PASSBY_NODES_PER_BAND;
    if (rvs_get_number(c, doc, "nodes_per_band", 0, &job->nodes_per_band) == RVS_PRESENT &&
        !(job->nodes_per_band >= 2 && job->nodes_per_band <= 16 &&
          fmod(job->nodes_per_band, 2) == 0))
        rvs_fail_at(c, "nodes_per_band", "must be an even whole number from 2 to 16",
                    rvs_item(doc, "nodes_per_band"));
    job->tyre = 0;
    if (rvs_get_string(c, doc, "tyre", 0, &text) == RVS_PRESENT) {
        if (!strcmp(text, "worn")) job->tyre = 1;
        else if (strcmp(text, "coned"))
            rvs_fail_at(c, "tyre", "must be \"coned\" or \"worn\" (the Hertz constant)",
                        rvs_item(doc, "tyre"));
    }
    (void)tyre_names;
}

/* ---- compute --------------------------------------------------------------------- */

static size_t online_cpus(void)
{
    long n = sysconf(_SC_NPROCESSORS_ONLN);
    return n > 0 ? (size_t)n : 1;
}

/* A Gaussian dynamic force of rms σ exceeds the static load Q — the wheel
 * lifts off — 0.13 % of the time when σ = Q/3, and ever more often above:
 * past that the linear contact the model rests on is no longer the physics. */
#define CONTACT_RMS_LIMIT (1.0 / 3.0)

static void contact_warning(passby_job *job)
{
    const rv_passby_result *r = job->res;
    size_t worst = 0;
    double ratio = 0;
    for (size_t l = 0; l < r->n_wheels; l++) {
        double q = r->force_rms[l] / job->axles[l].load;
        if (q > ratio) {
            ratio = q;
            worst = l;
        }
    }
    if (!(ratio > CONTACT_RMS_LIMIT)) return;
    size_t n_over = 0, kmax = 0;
    for (size_t l = 0; l < r->n_wheels; l++)
        if (r->force_rms[l] > CONTACT_RMS_LIMIT * job->axles[l].load) n_over++;
    const double *p = r->force_per_roughness + worst * r->n_force;
    for (size_t k = 1; k < r->n_force; k++)
        if (p[k] > p[kmax]) kmax = k;
    /* the share of the time a Gaussian force of that rms exceeds the load */
    double lift = 0.5 * erfc(1 / (ratio * sqrt(2.0)));
    char text[640];
    snprintf(text, sizeof text,
             "the rms dynamic wheel-rail force reaches %.3g times the static load (wheelset %zu, "
             "front = 1: %.3g kN rms on %.3g kN; %zu of %zu wheelsets above a third of their "
             "load; largest force per unit roughness %.3g N/m at %.3g Hz): a Gaussian force of "
             "that rms exceeds the load %.2g %% of the time, when the wheel would leave the rail, "
             "which the linear contact cannot, so the dynamic part is overstated, most near "
             "that frequency",
             ratio, worst + 1, r->force_rms[worst] / 1e3, job->axles[worst].load / 1e3, n_over,
             r->n_wheels, p[kmax], r->force_frequency[kmax], 100 * lift);
    rvs_warning_add(job->warnings, &job->n_warnings, text);
}

static rv_status passby_compute(void *p, const char **what)
{
    passby_job *job = p;
    rv_status s = rvs_site_open(&job->run, what);
    if (s != RV_OK) return s;
    job->warnings = cJSON_CreateArray();
    if (!job->warnings) return RV_ENOMEM;
    if (!job->pass_by_time_given) {
        job->pass_by_time = job->train_length / job->speed;
        if (!(job->pass_by_time > 0)) {
            *what = "the pass-by time: a single axle has no length; give \"pass_by_time\"";
            return RV_EINVAL;
        }
    }
    int dynamic = job->n_vehicles > 0;
    if (dynamic) {
        *what = "creating the vehicles";
        job->veh = calloc(job->n_vehicles, sizeof *job->veh);
        job->hertz = calloc(job->n_axles, sizeof *job->hertz);
        if (!job->veh || !job->hertz) return RV_ENOMEM;
        size_t l = 0;
        for (size_t k = 0; k < job->n_vehicles; k++) {
            rv_vehicle_error err;
            double radius;
            s = rv_vehicle_create(&job->desc[k], &job->veh[k], &err);
            if (s == RV_OK) s = rv_vehicle_wheel_radius(&job->desc[k], &radius, &err);
            if (s != RV_OK) return s;
            for (size_t q = 0; q < rv_vehicle_wheelsets(job->veh[k]); q++, l++) {
                s = rv_vehicle_hertz_stiffness(radius, job->axles[l].load,
                                               job->tyre ? RV_VEHICLE_TYRE_WORN : RV_VEHICLE_TYRE_CONED,
                                               &job->hertz[l]);
                if (s != RV_OK) return s;
            }
        }
    }
    rv_passby_input in = {0};
    in.track = job->run.track;
    in.ground = job->run.ground;
    in.table = job->run.tables.table;
    in.gline_store = job->run.tables.cache ? &job->run.tables.store : NULL;
    if (job->run.ground && job->run.tables.cache) {
        rv_tables_pstore_init(&job->pstore, job->run.tables.cache, job->run.ground,
                              0.5 * job->run.site.track.contact_width, RV_PASSBY_PROFILE_TOL,
                              &job->profile_store);
        in.profile_store = &job->profile_store;
    }
    in.n_axles = job->n_axles;
    in.axles = job->axles;
    in.n_vehicles = job->n_vehicles;
    in.vehicles = (const rv_vehicle *const *)job->veh;
    in.hertz = job->hertz;
    in.speed = job->speed;
    in.roughness = job->rough;
    in.n_receivers = job->nr;
    in.receivers = job->rec;
    rv_band_range(job->f_lo, job->f_hi, &in.first_band, &in.last_band);
    in.pass_by_time = job->pass_by_time;
    in.nodes_per_band = (unsigned)job->nodes_per_band;
    in.profile_tol = RV_PASSBY_PROFILE_TOL;
    in.n_threads = online_cpus();
    in.progress = job->run.opts->progress;
    in.progress_user = job->run.opts->progress_user;
    *what = "computing the pass-by";
    s = rv_passby_compute(&in, &job->res);
    if (s != RV_OK) return s;
    if (job->res->profile_truncated)
        rvs_warning_add(job->warnings, &job->n_warnings,
                        "a |G|^2 profile reached its node budget before meeting its tolerance: "
                        "the dynamic part may be off by a few tenths of a dB");
    contact_warning(job);
    if (!job->run.tables.table && job->run.ground)
        rvs_warning_add(job->warnings, &job->n_warnings,
                        "no H table (cache off or unavailable): H was computed directly, which is "
                        "correct but slow");
    rvs_warnings_finish(job->warnings, job->n_warnings);
    return RV_OK;
}

/* ---- output ---------------------------------------------------------------------- */

static void put_levels(FILE *out, const char *key, const double *ms_a, const double *ms_b, size_t n,
                       double ref)
{
    fprintf(out, ",\"%s\":[", key);
    for (size_t k = 0; k < n; k++) {
        double ms = ms_a[k] + (ms_b ? ms_b[k] : 0);
        if (k) fputc(',', out);
        rvs_put_number(out, ms > 0 ? 10 * log10(ms / (ref * ref)) : -INFINITY);
    }
    fputc(']', out);
}

static void passby_write(FILE *out, const void *p)
{
    const passby_job *job = p;
    const rv_passby_result *r = job->res;
    size_t nb = r->n_bands;
    cJSON *units = cJSON_CreateObject();
    cJSON_AddStringToObject(units, "speed", "m/s");
    cJSON_AddStringToObject(units, "pass_by_time", "s");
    cJSON_AddStringToObject(units, "frequency", "Hz");
    cJSON_AddStringToObject(units, "velocity_level", "dB re 1e-9 m/s");
    cJSON_AddStringToObject(units, "vdb", "VdB re 1 uin/s (2.54e-8 m/s)");
    cJSON_AddStringToObject(units, "acceleration_level", "dB re 1e-6 m/s^2");
    cJSON_AddStringToObject(units, "velocity_ms", "(m/s)^2, band mean square over the pass-by time");
    cJSON_AddStringToObject(units, "velocity_psd", "(m/s)^2/Hz, one-sided, over the pass-by time");
    cJSON_AddStringToObject(units, "force_per_roughness", "N/m (force amplitude per unit roughness amplitude)");
    cJSON_AddStringToObject(units, "force_psd", "N^2/Hz, one-sided, versus excitation frequency");
    cJSON_AddStringToObject(units, "force_rms", "N, rms dynamic force per wheelset over the listed frequencies");
    fprintf(out, "{\"kind\":\"passby\",\"core_version\":\"%s\"", RV_CORE_VERSION);
    rvs_put_json(out, "units", units);
    cJSON_Delete(units);
    cJSON *cache = rvs_site_tables_json(&job->run.tables);
    if (cache && job->run.tables.cache) {
        cJSON *pr = cJSON_CreateObject();
        cJSON_AddNumberToObject(pr, "hits", (double)r->profile_hits);
        cJSON_AddNumberToObject(pr, "misses", (double)r->profile_misses);
        cJSON_AddItemToObject(cache, "g_profiles", pr);
    }
    rvs_put_json(out, "cache", cache);
    cJSON_Delete(cache);
    fprintf(out, ",\"foundation\":\"%s\"", rvs_foundation_name(job->run.site.track.foundation));
    fputs(",\"speed\":", out);
    rvs_put_number(out, job->speed);
    fputs(",\"pass_by_time\":", out);
    rvs_put_number(out, job->pass_by_time);
    fprintf(out, ",\"pass_by_time_from\":\"%s\"", job->pass_by_time_given ? "request" : "train length / speed");
    fprintf(out, ",\"train\":{\"from\":\"%s\",\"length\":", job->train_from);
    rvs_put_number(out, job->train_length);
    fputs(",\"axle_positions\":[", out);
    for (size_t l = 0; l < job->n_axles; l++) {
        if (l) fputc(',', out);
        rvs_put_number(out, job->axles[l].position);
    }
    fputs("],\"axle_loads\":[", out);
    for (size_t l = 0; l < job->n_axles; l++) {
        if (l) fputc(',', out);
        rvs_put_number(out, job->axles[l].load);
    }
    fputs("]", out);
    if (job->hertz) {
        fputs(",\"hertz_stiffness\":", out);
        rvs_put_numbers(out, job->hertz, job->n_axles);
    }
    fputs("}", out);
    double *centre = malloc((nb ? nb : 1) * sizeof *centre);
    for (size_t k = 0; centre && k < nb; k++)
        centre[k] = rv_band_nominal_centre(r->first_band + (int)k);
    fputs(",\"receivers\":[", out);
    for (size_t i = 0; i < r->n_receivers; i++) {
        const double *q = r->band_ms_quasi_static + i * nb, *d = r->band_ms_dynamic + i * nb;
        const double *aq = r->band_ms_acc_quasi_static + i * nb, *ad = r->band_ms_acc_dynamic + i * nb;
        fputs(i ? ",{\"y\":" : "{\"y\":", out);
        rvs_put_number(out, job->rec[i].y);
        fputs(",\"z\":", out);
        rvs_put_number(out, job->rec[i].z);
        fputs(",\"third_octave\":{\"frequency\":", out);
        rvs_put_numbers(out, centre, centre ? nb : 0);
        put_levels(out, "velocity_level_quasi_static", q, NULL, nb, V_REF);
        put_levels(out, "velocity_level_dynamic", d, NULL, nb, V_REF);
        put_levels(out, "velocity_level_total", q, d, nb, V_REF);
        put_levels(out, "vdb_quasi_static", q, NULL, nb, VDB_REF);
        put_levels(out, "vdb_dynamic", d, NULL, nb, VDB_REF);
        put_levels(out, "vdb_total", q, d, nb, VDB_REF);
        put_levels(out, "acceleration_level_quasi_static", aq, NULL, nb, A_REF);
        put_levels(out, "acceleration_level_dynamic", ad, NULL, nb, A_REF);
        put_levels(out, "acceleration_level_total", aq, ad, nb, A_REF);
        fputs(",\"velocity_ms_quasi_static\":", out);
        rvs_put_numbers(out, q, nb);
        fputs(",\"velocity_ms_dynamic\":", out);
        rvs_put_numbers(out, d, nb);
        fputs("},\"spectra\":{\"frequency\":", out);
        rvs_put_numbers(out, r->narrow_frequency, r->n_narrow);
        fputs(",\"velocity_psd_quasi_static\":", out);
        rvs_put_numbers(out, r->narrow_quasi_static + i * r->n_narrow, r->n_narrow);
        fputs(",\"velocity_psd_dynamic\":", out);
        rvs_put_numbers(out, r->narrow_dynamic + i * r->n_narrow, r->n_narrow);
        fputs("}}", out);
    }
    free(centre);
    fputc(']', out);
    fputs(",\"wheel_rail_forces\":{\"frequency\":", out);
    rvs_put_numbers(out, r->force_frequency, r->n_force);
    fputs(",\"force_per_roughness\":[", out);
    for (size_t l = 0; l < r->n_wheels; l++) {
        if (l) fputc(',', out);
        rvs_put_numbers(out, r->force_per_roughness + l * r->n_force, r->n_force);
    }
    fputs("],\"force_psd\":[", out);
    for (size_t l = 0; l < r->n_wheels; l++) {
        if (l) fputc(',', out);
        rvs_put_numbers(out, r->force_psd + l * r->n_force, r->n_force);
    }
    fputs("],\"force_rms\":", out);
    rvs_put_numbers(out, r->force_rms, r->n_wheels);
    fputs("}", out);
    fputs(",\"computation\":{\"frequency_nodes\":", out);
    rvs_put_number(out, (double)r->n_nodes);
    fputs(",\"nodes_per_band\":", out);
    rvs_put_number(out, job->nodes_per_band);
    fputs(",\"beta_points_max\":", out);
    rvs_put_number(out, (double)r->beta_points);
    fputs(",\"dbeta\":", out);
    rvs_put_number(out, r->dbeta);
    fputs(",\"coupling_distance\":", out);
    rvs_put_number(out, r->coupling_distance);
    fputs(",\"omega_points\":", out);
    rvs_put_number(out, (double)r->n_omega);
    fputs(",\"profile_nodes_max\":", out);
    rvs_put_number(out, (double)r->profile_nodes_max);
    fputs(",\"profile_tolerance\":", out);
    rvs_put_number(out, RV_PASSBY_PROFILE_TOL);
    fputc('}', out);
    rvs_put_json(out, "warnings", job->warnings);
    fputc('}', out);
}

int rvs_job_passby(rvs_ctx *c, const cJSON *doc, const rvs_options *opts, FILE *out)
{
    passby_job job;
    memset(&job, 0, sizeof job);
    job.run.opts = opts;
    job.run.want_tables = RVS_TABLES_BUILD;
    validate_passby(c, doc, &job);
    int status = rvs_validate_only(opts) && rvs_error_count(c) == 0
                     ? rvs_job_emit_valid(out)
                     : rvs_job_conclude(c, out, passby_compute, passby_write, &job);
    rv_passby_result_destroy(job.res);
    rvs_site_close(&job.run);
    for (size_t k = 0; job.veh && k < job.n_vehicles; k++)
        rv_vehicle_destroy(job.veh[k]);
    free(job.veh);
    free(job.desc);
    free(job.axles);
    free(job.hertz);
    free(job.rec);
    rv_roughness_destroy(job.rough);
    cJSON_Delete(job.warnings);
    return status;
}
