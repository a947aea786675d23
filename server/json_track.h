/*
 * json_track.h — the JSON track and site documents ↔ rv_track_desc
 * (schemas/track.schema.json, schemas/site.schema.json).
 *
 * Track, all per unit length of track, SI:
 *
 *   {"type": "ballasted", "contact_width": 2.7,
 *    "rail": {"mass": 120, "bending_stiffness": 1.26e7, "loss_factor": 0.01},
 *    "railpad": {"stiffness": 3.5e8, "loss_factor": 0.15},
 *    "sleeper": {"mass": 490},
 *    "ballast": {"mass": 1200, "stiffness": 3.15e8, "loss_factor": 1.0},
 *    "embankment": {"density": 1800, "youngs_modulus": 2.95e8, "loss_factor": 0.3,
 *                   "top_width": 2.7, "height": 0.9}}          (embankment optional)
 *   {"type": "slab", "contact_width": 2.7, "rail": {...}, "railpad": {...},
 *    "slab": {"mass": 1500, "bending_stiffness": 1.11e8, "loss_factor": 0.03}}
 *   {"type": "generic", "contact_width": 2.7, "nodes": 3,
 *    "elements": [{"kind": "beam", "node": 0, "mass": 120, "bending_stiffness": 1.26e7,
 *                  "loss_factor": 0.01},
 *                 {"kind": "spring", "node": 0, "stiffness": 3.5e8, "loss_factor": 0.15},
 *                 {"kind": "bar", "node": 1, "mass": 1200, "stiffness": 3.15e8,
 *                  "loss_factor": 1.0}, ...]}
 *
 * Generic elements: a beam (at "node") needs mass, bending_stiffness (0 for a
 * layer of sleepers) and loss_factor; a spring (between "node" and node + 1)
 * stiffness and loss_factor and has no mass; a bar (between "node" and
 * node + 1) mass, stiffness and loss_factor. Node 0 is the rail, where the
 * load acts: it must carry a beam with bending_stiffness > 0 (a point load on
 * a layer without bending stiffness would have an infinite displacement).
 *
 * contact_width (2b, m) is required for every track type, whatever the
 * ground: the same track document can then sit on any site. On a Winkler or
 * rigid foundation it is not used by the foundation, only by an embankment
 * (whose mean width is that of its top and of the contact strip).
 *
 * Site: {"ground": G, "track": T}, G either a layered ground
 * (json_ground.h) or {"type": "winkler", "stiffness": k (N/m per m of track),
 * "loss_factor": η} or {"type": "rigid"}. Every number is required; "notes"
 * (a string) is allowed on every object and ignored.
 */
#ifndef RVS_JSON_TRACK_H
#define RVS_JSON_TRACK_H

#include "validate.h"

#include "ground/rv_ground.h"
#include "track/rv_coupling.h"
#include "track/rv_track.h"

/* What a validated site document holds. */
typedef struct {
    rv_track_desc track;    /* foundation set from the ground */
    int layered;            /* 1: a layered ground (ground, layers valid) */
    rv_ground_desc ground;  /* layered ground only */
    rv_layer *layers;       /* malloc'ed, ground.layers points to it */
    const char *track_type; /* "ballasted", "slab" or "generic" (points into the document) */
    int has_embankment;     /* ballasted only */
    int foundation_ok;      /* the ground member was valid, even if the track was not */
    rv_foundation_type foundation;
    rv_contact_model contact; /* layered ground only: track.contact */
} rvs_site;

/* Validates the track object json at member key of the node at c's current
 * path and fills desc with foundation RV_FOUNDATION_GROUND (the caller sets
 * the foundation it sits on). *type receives the track type. Returns 0 when
 * valid; otherwise the errors are in c. */
int rvs_track_from_json(rvs_ctx *c, const char *key, const cJSON *json, rv_track_desc *desc,
                        const char **type, int *has_embankment);

/* Validates the site object json at member key and fills site (free it with
 * rvs_site_free whatever the outcome). Returns 0 when valid. */
int rvs_site_from_json(rvs_ctx *c, const char *key, const cJSON *json, rvs_site *site);
void rvs_site_free(rvs_site *site);

/* Names of the chain's nodes, top down ("rail", "sleeper", "ballast_bottom",
 * "embankment_bottom"; "rail", "slab"; "node_0", "node_1", ... for a generic
 * chain) as a new cJSON array. */
cJSON *rvs_track_node_names(const rvs_site *site);

#endif
