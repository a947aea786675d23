/*
 * json_track.c — track and site documents to rv_track_desc (json_track.h).
 *
 * Like json_ground.c, the mapping is one JSON member per field of the core's
 * structs, and what it adds is the checking: every error of the document with
 * its JSON path, collected in one pass. The presets go through the core's
 * own builders (rv_track_desc_ballasted, rv_track_desc_slab), and
 * rv_track_check() has the last word, its bad element mapped back to the
 * member it came from (rail, railpad, ... or /elements/i).
 */
#include "json_track.h"

#include "json_ground.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_LOSS_FACTOR 10.0

static const char *const ballasted_fields[] = {
    "type", "contact_width", "contact", "rail", "railpad", "sleeper", "ballast", "embankment", "notes",
    NULL};
static const char *const slab_fields[] = {"type",    "contact_width", "contact", "rail",
                                          "railpad", "slab",          "notes",   NULL};
static const char *const generic_fields[] = {"type",  "contact_width", "contact", "nodes",
                                             "elements", "notes",      NULL};
static const char *const beam_fields[] = {"mass", "bending_stiffness", "loss_factor", "notes",
                                          NULL};
static const char *const spring_fields[] = {"stiffness", "loss_factor", "notes", NULL};
static const char *const sleeper_fields[] = {"mass", "notes", NULL};
static const char *const bar_fields[] = {"mass", "stiffness", "loss_factor", "notes", NULL};
static const char *const embankment_fields[] = {
    "density", "youngs_modulus", "loss_factor", "top_width", "height", "notes", NULL};
static const char *const element_fields[] = {
    "kind", "node", "mass", "bending_stiffness", "stiffness", "loss_factor", "notes", NULL};
static const char *const site_fields[] = {"ground", "track", "notes", NULL};
static const char *const winkler_fields[] = {"type", "stiffness", "loss_factor", "notes", NULL};
static const char *const rigid_fields[] = {"type", "notes", NULL};

/* Paths of the preset elements, in the order the core's builders lay them out. */
static const char *const ballasted_parts[] = {"rail", "railpad", "sleeper", "ballast",
                                              "embankment"};
static const char *const slab_parts[] = {"rail", "railpad", "slab"};

static const cJSON *item(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key);
}

static void notes(rvs_ctx *c, const cJSON *obj)
{
    const char *text;
    rvs_get_string(c, obj, "notes", 0, &text);
}

/* Plausibility: the ranges that every real track lies within, by a wide
 * margin (two to three orders of magnitude past what is built), per kind
 * of part and field, per metre of track with both rails together, as the
 * model takes them. A valid number outside (a mass in tonnes, a stiffness
 * in MN, EI = 1e300) is a mistake of units or typing: the numerics would
 * meet it on their longest paths until --job-budget, or overflow to empty
 * results. The one table of them; schemas/track.schema.json and
 * site.schema.json state the same ranges. A generic beam's or bar's mass
 * and a generic beam's bending stiffness may also be 0 (none). */
static const struct {
    const char *part, *key; /* part: the kind of object the field is in */
    double lo, hi;
    const char *unit, *why;
} plausible[] = {
    {"track", "contact_width", 0.05, 50, "m",
     "the strip the track loads: sleepers are 2.4-2.8 m long, slabs 2.5-4 m wide"},
    {"beam", "mass", 1, 1e5, "kg/m",
     "two rails weigh 60-150 kg/m, a concrete slab 1000-10000 kg/m"},
    {"beam", "bending_stiffness", 1e3, 1e12, "N m^2",
     "two rails have EI of 3e6-1.3e7 N m^2, a slab 1e8-1e10"},
    {"spring", "stiffness", 1e5, 1e12, "N/m per m of track",
     "rail pads and resilient layers are 1e7-3e9 N/m per metre of track"},
    {"sleeper", "mass", 1, 1e5, "kg/m", "sleepers of 100-400 kg every 0.6 m are 170-700 kg/m"},
    {"bar", "mass", 1, 1e6, "kg/m", "ballast beds are 500-5000 kg/m"},
    {"bar", "stiffness", 1e5, 1e12, "N/m per m of track",
     "ballast beds are 1e8-1e9 N/m per metre of track"},
    {"embankment", "density", 100, 20000, "kg/m^3", "the range of ground materials"},
    {"embankment", "youngs_modulus", 1e3, 1e12, "Pa", "the range of ground materials"},
    {"embankment", "top_width", 0.1, 100, "m", "embankments are 3-40 m wide at the top"},
    {"embankment", "height", 0.01, 100, "m", "embankments are 0.5-15 m high"},
    {"winkler", "stiffness", 1e4, 1e12, "N/m per m of track",
     "a Winkler bed under a track is 1e7-1e10 N/m per metre of track"},
};

/* 1 when value (of key in a part) is within its range or has none, else
 * the error naming the range and its reason. */
static int plausible_value(rvs_ctx *c, const cJSON *obj, const char *part, const char *key,
                           double value)
{
    for (size_t i = 0; i < sizeof plausible / sizeof plausible[0]; i++) {
        if (strcmp(plausible[i].part, part) != 0 || strcmp(plausible[i].key, key) != 0) continue;
        if (value >= plausible[i].lo && value <= plausible[i].hi) return 1;
        char rule[320];
        snprintf(rule, sizeof rule,
                 "must be from %g to %g %s (the plausible range: %s; a mistake of units?)",
                 plausible[i].lo, plausible[i].hi, plausible[i].unit, plausible[i].why);
        rvs_fail_at(c, key, rule, item(obj, key));
        return 0;
    }
    return 1;
}

/* A required number > 0 within its plausible range; returns 1 when valid. */
static int positive(rvs_ctx *c, const cJSON *obj, const char *part, const char *key, double *out)
{
    if (rvs_get_number(c, obj, key, 1, out) != RVS_PRESENT) return 0;
    if (*out > 0) return plausible_value(c, obj, part, key, *out);
    rvs_fail_at(c, key, "must be > 0", item(obj, key));
    return 0;
}

/* A required number >= 0: 0, or within its plausible range. */
static int non_negative(rvs_ctx *c, const cJSON *obj, const char *part, const char *key,
                        double *out)
{
    if (rvs_get_number(c, obj, key, 1, out) != RVS_PRESENT) return 0;
    if (*out == 0) return 1;
    if (*out > 0) return plausible_value(c, obj, part, key, *out);
    rvs_fail_at(c, key, "must be >= 0", item(obj, key));
    return 0;
}

/* A required hysteretic loss factor, 0..10. */
static int loss_factor(rvs_ctx *c, const cJSON *obj, const char *key, double *out)
{
    if (rvs_get_number(c, obj, key, 1, out) != RVS_PRESENT) return 0;
    if (*out >= 0 && *out <= MAX_LOSS_FACTOR) return 1;
    rvs_fail_at(c, key, "must be >= 0 and <= 10 (a hysteretic loss factor)", item(obj, key));
    return 0;
}

/* The required object member key; descends into it (the caller pops to
 * *mark) and returns it, or NULL with the error recorded. */
static const cJSON *enter(rvs_ctx *c, const cJSON *obj, const char *key, int required, size_t *mark)
{
    const cJSON *sub;
    if (rvs_get_object(c, obj, key, required, &sub) != RVS_PRESENT) return NULL;
    *mark = rvs_push_key(c, key);
    return sub;
}

/* {"mass", "bending_stiffness", "loss_factor"}: the rail, a slab. */
static int read_beam(rvs_ctx *c, const cJSON *obj, const char *key, rv_beam_props *out)
{
    size_t mark;
    const cJSON *b = enter(c, obj, key, 1, &mark);
    if (!b) return 0;
    rvs_check_fields(c, b, beam_fields);
    notes(c, b);
    int ok = positive(c, b, "beam", "mass", &out->mass);
    ok &= positive(c, b, "beam", "bending_stiffness", &out->bending_stiffness);
    ok &= loss_factor(c, b, "loss_factor", &out->loss_factor);
    rvs_pop(c, mark);
    return ok;
}

static int read_spring(rvs_ctx *c, const cJSON *obj, const char *key, rv_spring_props *out)
{
    size_t mark;
    const cJSON *s = enter(c, obj, key, 1, &mark);
    if (!s) return 0;
    rvs_check_fields(c, s, spring_fields);
    notes(c, s);
    int ok = positive(c, s, "spring", "stiffness", &out->stiffness);
    ok &= loss_factor(c, s, "loss_factor", &out->loss_factor);
    rvs_pop(c, mark);
    return ok;
}

static int read_bar(rvs_ctx *c, const cJSON *obj, const char *key, rv_bar_props *out)
{
    size_t mark;
    const cJSON *b = enter(c, obj, key, 1, &mark);
    if (!b) return 0;
    rvs_check_fields(c, b, bar_fields);
    notes(c, b);
    int ok = positive(c, b, "bar", "mass", &out->mass);
    ok &= positive(c, b, "bar", "stiffness", &out->stiffness);
    ok &= loss_factor(c, b, "loss_factor", &out->loss_factor);
    rvs_pop(c, mark);
    return ok;
}

static int read_sleeper(rvs_ctx *c, const cJSON *obj, double *mass)
{
    size_t mark;
    const cJSON *s = enter(c, obj, "sleeper", 1, &mark);
    if (!s) return 0;
    rvs_check_fields(c, s, sleeper_fields);
    notes(c, s);
    int ok = positive(c, s, "sleeper", "mass", mass);
    rvs_pop(c, mark);
    return ok;
}

/* Optional; returns 1 when absent or valid, *present says which. */
static int read_embankment(rvs_ctx *c, const cJSON *obj, rv_embankment_props *out, int *present)
{
    size_t mark;
    *present = 0;
    if (!item(obj, "embankment")) return 1;
    const cJSON *e = enter(c, obj, "embankment", 0, &mark);
    if (!e) return 0;
    rvs_check_fields(c, e, embankment_fields);
    notes(c, e);
    int ok = positive(c, e, "embankment", "density", &out->density);
    ok &= positive(c, e, "embankment", "youngs_modulus", &out->youngs_modulus);
    ok &= loss_factor(c, e, "loss_factor", &out->loss_factor);
    ok &= positive(c, e, "embankment", "top_width", &out->top_width);
    ok &= positive(c, e, "embankment", "height", &out->height);
    rvs_pop(c, mark);
    *present = ok;
    return ok;
}

/* rv_track_check's verdict, at the member the bad element came from. */
static int core_check(rvs_ctx *c, const rv_track_desc *desc, const char *const *parts,
                      size_t n_parts)
{
    long bad = -1;
    const char *rule = NULL;
    rv_status s = rv_track_check(desc, &bad, &rule);
    if (s == RV_OK) return 1;
    size_t mark = c->len;
    if (bad >= 0 && parts && (size_t)bad < n_parts) {
        rvs_push_key(c, parts[bad]);
    } else if (bad >= 0 && !parts) {
        rvs_push_key(c, "elements");
        rvs_push_index(c, (size_t)bad);
    }
    rvs_fail(c, rule ? rule : rv_strerror(s), NULL);
    rvs_pop(c, mark);
    return 0;
}

static int read_ballasted(rvs_ctx *c, const cJSON *t, double width, int width_ok,
                          rv_track_desc *desc, int *has_embankment)
{
    rv_beam_props rail;
    rv_spring_props pad;
    rv_bar_props ballast;
    rv_embankment_props emb;
    double sleeper_mass = 0;
    rvs_check_fields(c, t, ballasted_fields);
    int ok = read_beam(c, t, "rail", &rail);
    ok &= read_spring(c, t, "railpad", &pad);
    ok &= read_sleeper(c, t, &sleeper_mass);
    ok &= read_bar(c, t, "ballast", &ballast);
    ok &= read_embankment(c, t, &emb, has_embankment);
    if (!ok || !width_ok) return 0;
    rv_status s = rv_track_desc_ballasted(&rail, &pad, sleeper_mass, &ballast,
                                          *has_embankment ? &emb : NULL, width, desc);
    if (s == RV_OK) return 1;
    return core_check(c, desc, ballasted_parts, 5);
}

static int read_slab(rvs_ctx *c, const cJSON *t, double width, int width_ok, rv_track_desc *desc)
{
    rv_beam_props rail, slab;
    rv_spring_props pad;
    rvs_check_fields(c, t, slab_fields);
    int ok = read_beam(c, t, "rail", &rail);
    ok &= read_spring(c, t, "railpad", &pad);
    ok &= read_beam(c, t, "slab", &slab);
    if (!ok || !width_ok) return 0;
    rv_status s = rv_track_desc_slab(&rail, &pad, &slab, width, desc);
    if (s == RV_OK) return 1;
    return core_check(c, desc, slab_parts, 3);
}

/* A field that the element's kind does not have. */
static int refuse(rvs_ctx *c, const cJSON *e, const char *key, const char *why)
{
    if (!item(e, key)) return 1;
    rvs_fail_at(c, key, why, NULL);
    return 0;
}

/* One generic element; n_nodes is 0 when "nodes" itself was bad (the node
 * range is then not checked). */
static int read_element(rvs_ctx *c, const cJSON *e, size_t n_nodes, rv_track_element *out)
{
    static const char *const kinds[] = {"beam", "spring", "bar"};
    const char *kind = NULL;
    double node = 0;
    int ok = 1;
    if (!cJSON_IsObject(e)) {
        rvs_fail(c, "must be an object", e);
        return 0;
    }
    rvs_check_fields(c, e, element_fields);
    notes(c, e);
    memset(out, 0, sizeof *out);

    int k = -1;
    if (rvs_get_string(c, e, "kind", 1, &kind) == RVS_PRESENT) {
        for (int i = 0; i < 3 && k < 0; i++)
            if (strcmp(kind, kinds[i]) == 0) k = i;
        if (k < 0)
            rvs_fail_at(c, "kind", "must be \"beam\", \"spring\" or \"bar\"", item(e, "kind"));
    }
    ok &= k >= 0;

    if (rvs_get_number(c, e, "node", 1, &node) == RVS_PRESENT) {
        if (node != floor(node) || node < 0 || node >= RV_TRACK_MAX_NODES) {
            rvs_fail_at(c, "node", "must be an integer from 0 to 15", item(e, "node"));
            ok = 0;
        } else if (n_nodes > 0 && k == RV_TRACK_BEAM && node >= (double)n_nodes) {
            char rule[96];
            snprintf(rule, sizeof rule, "must be < nodes (%zu): a beam sits at a node", n_nodes);
            rvs_fail_at(c, "node", rule, item(e, "node"));
            ok = 0;
        } else if (n_nodes > 0 && k > 0 && node + 1 >= (double)n_nodes) {
            char rule[128];
            snprintf(rule, sizeof rule, "must be < nodes - 1 (%zu): a %s joins node and node + 1",
                     n_nodes - 1, kinds[k]);
            rvs_fail_at(c, "node", rule, item(e, "node"));
            ok = 0;
        }
        out->node = (size_t)(node >= 0 && node < RV_TRACK_MAX_NODES ? node : 0);
    } else {
        ok = 0;
    }

    switch (k) {
    case RV_TRACK_BEAM:
        out->kind = RV_TRACK_BEAM;
        ok &= non_negative(c, e, "beam", "mass", &out->mass);
        ok &= non_negative(c, e, "beam", "bending_stiffness", &out->bending_stiffness);
        ok &= loss_factor(c, e, "loss_factor", &out->loss_factor);
        ok &= refuse(c, e, "stiffness",
                     "not allowed for a beam (bending_stiffness is its stiffness; a spring or "
                     "bar joins two nodes)");
        break;
    case RV_TRACK_SPRING:
        out->kind = RV_TRACK_SPRING;
        ok &= positive(c, e, "spring", "stiffness", &out->stiffness);
        ok &= loss_factor(c, e, "loss_factor", &out->loss_factor);
        ok &= refuse(c, e, "mass", "not allowed for a spring, which is massless (use a bar)");
        ok &= refuse(c, e, "bending_stiffness", "not allowed for a spring (only a beam bends)");
        break;
    case RV_TRACK_BAR:
        out->kind = RV_TRACK_BAR;
        ok &= non_negative(c, e, "bar", "mass", &out->mass);
        ok &= positive(c, e, "bar", "stiffness", &out->stiffness);
        ok &= loss_factor(c, e, "loss_factor", &out->loss_factor);
        ok &= refuse(c, e, "bending_stiffness", "not allowed for a bar (only a beam bends)");
        break;
    default: break;
    }
    return ok;
}

static int read_generic(rvs_ctx *c, const cJSON *t, double width, int width_ok, rv_track_desc *desc)
{
    double nodes = 0;
    size_t n_nodes = 0, n_elements = 0;
    const cJSON *list;
    int ok = 1;
    rvs_check_fields(c, t, generic_fields);
    memset(desc, 0, sizeof *desc);

    if (rvs_get_number(c, t, "nodes", 1, &nodes) == RVS_PRESENT) {
        if (nodes != floor(nodes) || nodes < 1 || nodes > RV_TRACK_MAX_NODES) {
            rvs_fail_at(c, "nodes", "must be an integer from 1 to 16", item(t, "nodes"));
            ok = 0;
        } else {
            n_nodes = (size_t)nodes;
        }
    } else {
        ok = 0;
    }

    if (rvs_get_array(c, t, "elements", 1, RV_TRACK_MAX_ELEMENTS, &list, &n_elements) !=
        RVS_PRESENT)
        return 0;
    size_t mark = rvs_push_key(c, "elements"), i = 0;
    for (const cJSON *e = list->child; e; e = e->next, i++) {
        size_t m = rvs_push_index(c, i);
        ok &= read_element(c, e, n_nodes, &desc->elements[i]);
        rvs_pop(c, m);
    }
    rvs_pop(c, mark);
    if (!ok) return 0;

    /* The rules that hold for the chain as a whole, with clearer words than
     * the core's: every node tied to the next, and a bending rail on top. */
    int tied[RV_TRACK_MAX_NODES] = {0}, rail = 0;
    for (i = 0; i < n_elements; i++) {
        const rv_track_element *e = &desc->elements[i];
        if (e->kind != RV_TRACK_BEAM) tied[e->node] = 1;
        if (e->kind == RV_TRACK_BEAM && e->node == 0 && e->bending_stiffness > 0 && e->mass > 0)
            rail = 1;
    }
    for (size_t j = 0; j + 1 < n_nodes; j++) {
        if (tied[j]) continue;
        char rule[160];
        snprintf(rule, sizeof rule,
                 "node %zu is not joined to node %zu by a spring or bar: every node must be "
                 "joined to the node below it",
                 j, j + 1);
        rvs_fail_at(c, "elements", rule, NULL);
        ok = 0;
    }
    if (!rail) {
        rvs_fail_at(c, "elements",
                    "node 0 (the rail, where the load acts) needs a beam with mass > 0 and "
                    "bending_stiffness > 0: a point load on a layer that does not bend has an "
                    "infinite displacement",
                    NULL);
        ok = 0;
    }
    if (!ok || !width_ok) return 0;
    desc->n_nodes = n_nodes;
    desc->n_elements = n_elements;
    desc->contact_width = width;
    desc->foundation = RV_FOUNDATION_GROUND;
    return core_check(c, desc, NULL, 0);
}

int rvs_track_from_json(rvs_ctx *c, const char *key, const cJSON *json, rv_track_desc *desc,
                        const char **type_out, int *has_embankment)
{
    size_t errors_before = rvs_error_count(c);
    size_t mark = rvs_push_key(c, key);
    const char *type = NULL;
    double width = 0;

    memset(desc, 0, sizeof *desc);
    *type_out = NULL;
    *has_embankment = 0;
    notes(c, json);
    int width_ok = positive(c, json, "track", "contact_width", &width);
    if (rvs_get_string(c, json, "type", 1, &type) == RVS_PRESENT) {
        if (strcmp(type, "ballasted") == 0) {
            read_ballasted(c, json, width, width_ok, desc, has_embankment);
        } else if (strcmp(type, "slab") == 0) {
            read_slab(c, json, width, width_ok, desc);
        } else if (strcmp(type, "generic") == 0) {
            read_generic(c, json, width, width_ok, desc);
        } else {
            rvs_fail_at(c, "type", "must be \"ballasted\", \"slab\" or \"generic\"",
                        item(json, "type"));
        }
        *type_out = type;
    }
    rvs_pop(c, mark);
    return rvs_error_count(c) == errors_before ? 0 : -1;
}

/* {"type": "winkler" | "rigid", ...}: the track's foundation. */
static int read_foundation(rvs_ctx *c, const cJSON *g, rv_track_desc *desc)
{
    const char *type = NULL;
    size_t mark = rvs_push_key(c, "ground");
    int ok = 0;
    if (rvs_get_string(c, g, "type", 1, &type) == RVS_PRESENT) {
        if (strcmp(type, "rigid") == 0) {
            rvs_check_fields(c, g, rigid_fields);
            desc->foundation = RV_FOUNDATION_RIGID;
            ok = 1;
        } else if (strcmp(type, "winkler") == 0) {
            rvs_check_fields(c, g, winkler_fields);
            desc->foundation = RV_FOUNDATION_WINKLER;
            ok = positive(c, g, "winkler", "stiffness", &desc->winkler_stiffness);
            ok &= loss_factor(c, g, "loss_factor", &desc->winkler_loss_factor);
        } else {
            rvs_fail_at(c, "type",
                        "must be \"winkler\" or \"rigid\" (a layered ground has no type: it "
                        "gives layers and base)",
                        item(g, "type"));
        }
        notes(c, g);
    }
    rvs_pop(c, mark);
    return ok;
}

/* track.contact: what the track's bottom node moves with (rv_coupling.h).
 * Absent: the strip mean, passive by construction (MODEL.md §4, the decision
 * of 2026-12-21); the thesis's centre line, or the rigid strip (stress
 * solved for, rigid.c), on request. A result names the one it used. */
static void read_contact(rvs_ctx *c, const cJSON *track, rvs_site *site)
{
    const char *s = NULL;
    size_t mark = rvs_push_key(c, "track");
    site->contact = RV_CONTACT_STRIP_MEAN;
    if (rvs_get_string(c, track, "contact", 0, &s) == RVS_PRESENT) {
        int known = strcmp(s, "strip_mean") == 0 || strcmp(s, "centre_line") == 0 || strcmp(s, "rigid") == 0;
        if (strcmp(s, "centre_line") == 0) site->contact = RV_CONTACT_CENTRE_LINE;
        if (strcmp(s, "rigid") == 0) site->contact = RV_CONTACT_RIGID;
        if (!known)
            rvs_fail_at(c, "contact",
                        "must be \"strip_mean\" (the default), \"centre_line\" (thesis eq 5.35) or \"rigid\"",
                        item(track, "contact"));
        else if (site->foundation_ok && !site->layered)
            rvs_fail_at(c, "contact", "applies to a track on a layered ground only (a Winkler or rigid "
                        "foundation has no strip to average over)", item(track, "contact"));
    }
    rvs_pop(c, mark);
}

int rvs_site_from_json(rvs_ctx *c, const char *key, const cJSON *json, rvs_site *site)
{
    size_t errors_before = rvs_error_count(c);
    size_t mark = rvs_push_key(c, key);
    const cJSON *ground = NULL, *track = NULL;
    rv_track_desc foundation;

    memset(site, 0, sizeof *site);
    memset(&foundation, 0, sizeof foundation);
    foundation.foundation = RV_FOUNDATION_GROUND;
    rvs_check_fields(c, json, site_fields);
    notes(c, json);

    if (rvs_get_object(c, json, "ground", 1, &ground) == RVS_PRESENT) {
        if (item(ground, "type")) {
            site->foundation_ok = read_foundation(c, ground, &foundation);
        } else if (rvs_ground_from_json(c, "ground", ground, &site->ground, &site->layers) == 0) {
            site->layered = 1;
            site->foundation_ok = 1;
        }
        site->foundation = foundation.foundation;
    }
    if (rvs_get_object(c, json, "track", 1, &track) == RVS_PRESENT) {
        rvs_track_from_json(c, "track", track, &site->track, &site->track_type,
                            &site->has_embankment);
        read_contact(c, track, site);
    }

    if (rvs_error_count(c) == errors_before) {
        site->track.foundation = foundation.foundation;
        site->track.winkler_stiffness = foundation.winkler_stiffness;
        site->track.winkler_loss_factor = foundation.winkler_loss_factor;
        long bad;
        const char *rule = NULL;
        if (rv_track_check(&site->track, &bad, &rule) != RV_OK)
            rvs_fail(c, rule ? rule : "the core refused the site", NULL);
    }
    rvs_pop(c, mark);
    return rvs_error_count(c) == errors_before ? 0 : -1;
}

void rvs_site_free(rvs_site *site)
{
    free(site->layers);
    site->layers = NULL;
    site->ground.layers = NULL;
}

cJSON *rvs_track_node_names(const rvs_site *site)
{
    static const char *const ballasted[] = {"rail", "sleeper", "ballast_bottom",
                                            "embankment_bottom"};
    static const char *const slab[] = {"rail", "slab"};
    cJSON *names = cJSON_CreateArray();
    if (!names) return NULL;
    const char *type = site->track_type ? site->track_type : "generic";
    for (size_t j = 0; j < site->track.n_nodes; j++) {
        char name[32];
        if (strcmp(type, "ballasted") == 0 && j < 4)
            snprintf(name, sizeof name, "%s", ballasted[j]);
        else if (strcmp(type, "slab") == 0 && j < 2)
            snprintf(name, sizeof name, "%s", slab[j]);
        else
            snprintf(name, sizeof name, "node_%zu", j);
        cJSON_AddItemToArray(names, cJSON_CreateString(name));
    }
    return names;
}
