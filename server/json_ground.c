/*
 * json_ground.c — ground documents to rv_ground_desc, and wave speeds back.
 *
 * The mapping is deliberately thin: one JSON member per rv_layer field. What
 * it adds is the checking, done here rather than in the core so that each
 * error names its JSON path and every error of a document is reported at
 * once; rv_ground_check() then runs as the last word (the core's rules win).
 */
#include "json_ground.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LOSS_FACTOR 10.0

static const char *const ground_fields[] = {"layers", "base", "notes", NULL};

static const char *const layer_fields[] = {"thickness",
                                           "youngs_modulus",
                                           "poisson_ratio",
                                           "shear_wave_speed",
                                           "compression_wave_speed",
                                           "density",
                                           "loss_factor",
                                           "damping",
                                           NULL};
/* "thickness" is listed so that it gets its own, clearer, rule below */
static const char *const halfspace_fields[] = {"type",
                                               "thickness",
                                               "youngs_modulus",
                                               "poisson_ratio",
                                               "shear_wave_speed",
                                               "compression_wave_speed",
                                               "density",
                                               "loss_factor",
                                               "damping",
                                               NULL};
static const char *const rigid_fields[] = {"type", NULL};

static int has(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key) != NULL;
}

static const cJSON *item(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key);
}

/* Plausibility: the ranges that every soil, rock or engineered layer lies
 * within, by a wide margin. A valid number outside them (E = 1e300 Pa, a
 * density in g/cm^3, a thickness in mm) is a mistake of units or typing, and
 * the numerics would meet it on their longest paths or overflow to empty
 * results. The one table of them; schemas/ground.schema.json states the
 * same ranges. (Thinner than ~1e-30 m a layer's stiffness overflows and the
 * core answers "singular" at every point, found by the robustness sweep.) */
static const struct {
    const char *key;
    double lo, hi;
    const char *unit;
} plausible[] = {
    {"youngs_modulus", 1e3, 1e12, "Pa"},
    {"density", 100, 20000, "kg/m^3"},
    {"thickness", 1e-3, 1e4, "m"},
    {"shear_wave_speed", 1, 1e5, "m/s"},
    {"compression_wave_speed", 1, 1e5, "m/s"},
};

/* A required number > 0, within its plausible range when it has one. */
static int positive(rvs_ctx *c, const cJSON *obj, const char *key, double *out)
{
    if (rvs_get_number(c, obj, key, 1, out) != RVS_PRESENT) return 0;
    if (!(*out > 0)) {
        rvs_fail_at(c, key, "must be > 0", item(obj, key));
        return 0;
    }
    for (size_t i = 0; i < sizeof plausible / sizeof plausible[0]; i++) {
        if (strcmp(plausible[i].key, key) != 0) continue;
        if (*out >= plausible[i].lo && *out <= plausible[i].hi) return 1;
        char rule[160];
        snprintf(rule, sizeof rule,
                 "must be from %g to %g %s (the plausible range of ground materials: a mistake of "
                 "units?)",
                 plausible[i].lo, plausible[i].hi, plausible[i].unit);
        rvs_fail_at(c, key, rule, item(obj, key));
        return 0;
    }
    return 1;
}

/* The elastic constants, as (E, ν) or as (c_s, c_p). Writes youngs_modulus
 * and poisson_ratio of out (density must already be set when speeds are
 * given). Returns 1 when valid. */
static int read_elastic(rvs_ctx *c, const cJSON *obj, int density_ok, rv_layer *out)
{
    int modulus_pair = has(obj, "youngs_modulus") || has(obj, "poisson_ratio");
    int speed_pair = has(obj, "shear_wave_speed") || has(obj, "compression_wave_speed");

    if (modulus_pair && speed_pair) {
        rvs_fail(c,
                 "give youngs_modulus and poisson_ratio, or shear_wave_speed and "
                 "compression_wave_speed, not both",
                 NULL);
        return 0;
    }
    if (!modulus_pair && !speed_pair) {
        rvs_fail_at(c, "youngs_modulus",
                    "required (or give shear_wave_speed and "
                    "compression_wave_speed instead)",
                    NULL);
        rvs_fail_at(c, "poisson_ratio",
                    "required (or give shear_wave_speed and "
                    "compression_wave_speed instead)",
                    NULL);
        return 0;
    }
    if (modulus_pair) {
        double nu = 0;
        int ok = positive(c, obj, "youngs_modulus", &out->youngs_modulus);
        if (rvs_get_number(c, obj, "poisson_ratio", 1, &nu) == RVS_PRESENT) {
            if (nu < 0.5 && nu > -1) {
                out->poisson_ratio = nu;
            } else {
                rvs_fail_at(c, "poisson_ratio", "must be < 0.5 and > -1",
                            item(obj, "poisson_ratio"));
                ok = 0;
            }
        } else {
            ok = 0;
        }
        return ok;
    }

    double cs = 0, cp = 0;
    int ok = positive(c, obj, "shear_wave_speed", &cs);
    ok &= positive(c, obj, "compression_wave_speed", &cp);
    if (!ok) return 0;
    /* ν = (c_p² − 2c_s²) / (2(c_p² − c_s²)) > −1  ⇔  c_p > c_s·2/√3 */
    if (!(cp * cp * 3.0 > cs * cs * 4.0)) {
        rvs_fail_at(c, "compression_wave_speed",
                    "must exceed shear_wave_speed x 2/sqrt(3), i.e. Poisson's ratio > -1",
                    item(obj, "compression_wave_speed"));
        return 0;
    }
    if (!density_ok) return 0; /* the density error is already reported */
    rv_status s = rv_layer_from_wave_speeds(cs, cp, out->density, out);
    if (s != RV_OK) {
        char rule[160];
        snprintf(rule, sizeof rule, "wave speeds refused by the core: %s", rv_strerror(s));
        rvs_fail(c, rule, NULL);
        return 0;
    }
    return 1;
}

static int read_damping_density(rvs_ctx *c, const cJSON *obj, rv_layer *out, int *density_ok)
{
    int ok = 1;
    *density_ok = positive(c, obj, "density", &out->density);
    ok &= *density_ok;
    if (rvs_get_number(c, obj, "loss_factor", 1, &out->loss_factor) == RVS_PRESENT) {
        if (out->loss_factor < 0) {
            rvs_fail_at(c, "loss_factor", "must be >= 0", item(obj, "loss_factor"));
            ok = 0;
        } else if (out->loss_factor > MAX_LOSS_FACTOR) {
            rvs_fail_at(c, "loss_factor",
                        "must be <= 10 (a hysteretic loss factor; 0.1 is typical)",
                        item(obj, "loss_factor"));
            ok = 0;
        }
    } else {
        ok = 0;
    }
    /* "damping": how the loss factor enters the modulus (MODEL.md §1);
     * absent means the thesis's hysteretic E(1 + iη sgn ω) */
    const char *model = NULL;
    int got = rvs_get_string(c, obj, "damping", 0, &model);
    if (got == RVS_BAD) {
        ok = 0;
    } else if (got == RVS_PRESENT) {
        if (strcmp(model, "hysteretic") == 0) {
            out->damping = RV_DAMPING_HYSTERETIC;
        } else if (strcmp(model, "causal") == 0) {
            out->damping = RV_DAMPING_CAUSAL;
            if (out->loss_factor > RV_DAMPING_MAX_ETA) {
                rvs_fail_at(c, "loss_factor",
                            "must be <= 0.5 with \"damping\": \"causal\" (a constant-Q fit over "
                            "0.1-1000 Hz; beyond it the relaxed modulus would be below 0.15 E)",
                            item(obj, "loss_factor"));
                ok = 0;
            }
        } else {
            rvs_fail_at(c, "damping", "must be \"hysteretic\" or \"causal\"", item(obj, "damping"));
            ok = 0;
        }
    }
    return ok;
}

static int read_layer(rvs_ctx *c, const cJSON *obj, rv_layer *out)
{
    int density_ok;
    if (!cJSON_IsObject(obj)) {
        rvs_fail(c, "must be an object", obj);
        return 0;
    }
    rvs_check_fields(c, obj, layer_fields);
    int ok = positive(c, obj, "thickness", &out->thickness);
    ok &= read_damping_density(c, obj, out, &density_ok);
    ok &= read_elastic(c, obj, density_ok, out);
    return ok;
}

static int read_base(rvs_ctx *c, const cJSON *obj, rv_ground_desc *desc)
{
    const char *type = NULL;
    int density_ok;
    int got = rvs_get_string(c, obj, "type", 1, &type);
    if (got != RVS_PRESENT) return 0;
    if (strcmp(type, "rigid") == 0) {
        rvs_check_fields(c, obj, rigid_fields);
        desc->base_type = RV_BASE_RIGID;
        return 1;
    }
    if (strcmp(type, "halfspace") != 0) {
        rvs_fail_at(c, "type", "must be \"halfspace\" or \"rigid\"", item(obj, "type"));
        return 0;
    }
    desc->base_type = RV_BASE_HALFSPACE;
    rvs_check_fields(c, obj, halfspace_fields);
    int ok = 1;
    if (has(obj, "thickness")) {
        rvs_fail_at(c, "thickness", "not allowed: a half-space has no thickness",
                    item(obj, "thickness"));
        ok = 0;
    }
    desc->base.thickness = 0;
    ok &= read_damping_density(c, obj, &desc->base, &density_ok);
    ok &= read_elastic(c, obj, density_ok, &desc->base);
    return ok;
}

/* The core's own check, as the last word; its verdict is mapped to a path. */
static int core_check(rvs_ctx *c, const rv_ground_desc *desc)
{
    long bad = -1;
    const char *rule = NULL;
    rv_status s = rv_ground_check(desc, &bad, &rule);
    if (s == RV_OK) return 1;
    size_t mark = c->len;
    if (bad >= 0 && (size_t)bad < desc->n_layers) {
        rvs_push_key(c, "layers");
        rvs_push_index(c, (size_t)bad);
    } else if (bad >= 0) {
        rvs_push_key(c, "base");
    }
    rvs_fail(c, rule ? rule : rv_strerror(s), NULL);
    rvs_pop(c, mark);
    return 0;
}

int rvs_ground_from_json(rvs_ctx *c, const char *key, const cJSON *json, rv_ground_desc *desc,
                         rv_layer **layers)
{
    size_t errors_before = rvs_error_count(c);
    size_t mark = rvs_push_key(c, key);
    const cJSON *list = NULL, *base = NULL, *e;
    size_t n = 0, i = 0;
    rv_layer *out = NULL;

    memset(desc, 0, sizeof *desc);
    *layers = NULL;
    rvs_check_fields(c, json, ground_fields);
    const char *notes;
    rvs_get_string(c, json, "notes", 0, &notes);

    /* "layers" is required but may be [] (a homogeneous half-space) */
    const cJSON *layers_json = item(json, "layers");
    if (!layers_json) {
        rvs_fail_at(c, "layers", "required (use [] for a homogeneous half-space)", NULL);
    } else if (!cJSON_IsArray(layers_json)) {
        rvs_fail_at(c, "layers", "must be an array", layers_json);
    } else if ((n = (size_t)cJSON_GetArraySize(layers_json)) > RV_GROUND_MAX_LAYERS) {
        char rule[64];
        snprintf(rule, sizeof rule, "at most %d layers (got %zu)", RV_GROUND_MAX_LAYERS, n);
        rvs_fail_at(c, "layers", rule, NULL);
        n = 0;
    } else {
        list = layers_json;
    }

    if (list && n > 0) {
        out = calloc(n, sizeof *out);
        if (!out) {
            rvs_fail_at(c, "layers", "out of memory", NULL);
            list = NULL;
        }
    }
    if (list) {
        size_t lmark = rvs_push_key(c, "layers");
        for (e = list->child; e; e = e->next, i++) {
            size_t m = rvs_push_index(c, i);
            read_layer(c, e, &out[i]);
            rvs_pop(c, m);
        }
        rvs_pop(c, lmark);
    }

    if (rvs_get_object(c, json, "base", 1, &base) == RVS_PRESENT) {
        size_t bmark = rvs_push_key(c, "base");
        read_base(c, base, desc);
        rvs_pop(c, bmark);
        if (list && n == 0 && desc->base_type == RV_BASE_RIGID)
            rvs_fail_at(c, "layers", "a rigid base needs at least one layer above it", NULL);
    }

    desc->n_layers = list ? n : 0;
    desc->layers = out;
    if (rvs_error_count(c) == errors_before) core_check(c, desc);
    rvs_pop(c, mark);
    if (rvs_error_count(c) != errors_before) {
        free(out);
        memset(desc, 0, sizeof *desc);
        return -1;
    }
    *layers = out;
    return 0;
}

static cJSON *speeds_json(const rv_layer *layer)
{
    cJSON *o = cJSON_CreateObject();
    if (!o) return NULL;
    cJSON_AddNumberToObject(o, "shear", rv_layer_shear_speed(layer));
    cJSON_AddNumberToObject(o, "compression", rv_layer_compression_speed(layer));
    cJSON_AddNumberToObject(o, "rayleigh", rv_layer_rayleigh_speed(layer));
    /* a causal material says so: its speeds are those of E, the modulus at
     * the reference frequency (a hysteretic one adds nothing, as before) */
    if (layer->damping == RV_DAMPING_CAUSAL) cJSON_AddStringToObject(o, "damping", "causal");
    return o;
}

cJSON *rvs_wave_speeds_json(const rv_ground *ground)
{
    size_t n = rv_ground_layer_count(ground);
    cJSON *doc = cJSON_CreateObject();
    cJSON *layers = cJSON_AddArrayToObject(doc, "layers");
    if (!doc || !layers) {
        cJSON_Delete(doc);
        return NULL;
    }
    for (size_t j = 0; j < n; j++)
        cJSON_AddItemToArray(layers, speeds_json(rv_ground_layer(ground, j)));
    if (rv_ground_base_type(ground) == RV_BASE_HALFSPACE)
        cJSON_AddItemToObject(doc, "base", speeds_json(rv_ground_layer(ground, n)));
    else
        cJSON_AddNullToObject(doc, "base");
    return doc;
}

double rvs_ground_depth(const rv_ground_desc *desc)
{
    double h = 0;
    for (size_t j = 0; j < desc->n_layers; j++)
        h += desc->layers[j].thickness;
    return h;
}
