/*
 * rv_passby.h — the pass-by prediction: a train of vehicles running at speed
 * c over rough rails on a track on a layered ground; the vertical ground
 * vibration at receivers, quasi-static (axle loads) and dynamic (wheel–rail
 * forces from roughness) parts apart, as narrow-band power spectra and
 * one-third octave band mean squares (MODEL.md §5–7, thesis ch. 7).
 *
 * The dynamic part (thesis eqs 7.21, 7.29–7.31). A roughness harmonic
 * e^{iβ_r x} is seen by wheel l, at a_l + ct, as e^{iβ_r a_l} e^{iΩt},
 * Ω = cβ_r; the contact forces solve (Σ^V + Σ^R + diag(1/k_H)) P = −z
 * (rv_vehicle.h has the signs), P = −C(Ω) z. At the receiver, at frequency
 * f (ω = 2πf), S^λ = (1/c) T(β, ω) Σ_l P_l e^{−iβa_l}, β = (Ω − ω)/c,
 * T = G_w(β, y, z, ω) F̃₃(β, ω). Summing over roughness wavenumbers of both
 * signs is an integral over β: with β_r = β + ω/c,
 *
 *   P_w(f) = (1/2π) ∫ |S^λ(f; ω + cβ)|² P_z(β + ω/c) dβ.
 *
 * Factoring the axle phases. Writing P_l = −Σ_m C_lm e^{iβ_r a_m} gives
 * Σ_l P_l e^{−iβa_l} = −Σ_m E_m D_m with E_m = e^{iωa_m/c} and
 * D_m = Σ_l C_lm(Ω) e^{iβ(a_m − a_l)}, so
 *
 *   P_w(f) = Σ_{m,n} E_m B_mn(f) E_n*,
 *   B_mn(f) = (1/2πc²) ∫ |G_w|² |F̃₃|² D_m D_n* P_z dβ.
 *
 * B is smooth in f (resonance widths, wave speeds): it is computed on a few
 * nodes per band; the fast oscillation of P_w with period c/(a_m − a_n) (a
 * trap: MODEL.md §9) sits entirely in E_m E_n*, which is exact on a dense
 * grid. Likewise the quasi-static part |S⁰|² = A(f) |Σ_l P_l E_l|², P_l the
 * static axle loads, A = |T(−ω/c, ω)|²/c² smooth.
 *
 * What is computed once per site and reused (speed, train and track
 * independent): |G_w(β, y, z, ω)|² on each frequency node for each receiver,
 * as a profile over β ≥ 0 (G_w is even in β) with nodes placed adaptively
 * until log-linear interpolation is within a tolerance. The integral over β
 * uses the union of a uniform grid (fine enough for the wheel spacings that
 * couple through the track), the profile nodes and the points where
 * Ω = ω + cβ lands on the grid on which C(Ω) is tabulated.
 *
 * Units: SI. Spectra are one-sided per Hz of vertical velocity divided by the
 * pass-by time T (G_v = 2(2πf)² P_w / T); band mean squares integrate them.
 */
#ifndef RV_PASSBY_H
#define RV_PASSBY_H

#include "../track/rv_moving.h"
#include "../vehicle/rv_vehicle.h"
#include "rv_roughness.h"

/* Frequency nodes per one-third octave band (even: band edges are nodes). */
#define RV_PASSBY_NODES_PER_BAND 4
/* Relative tolerance of the log-linear interpolation of |G_w|² profiles. */
#define RV_PASSBY_PROFILE_TOL 0.02

/* A store for |G_w|² profiles (the front ends back it with the table cache,
 * rv_tables.h). lookup returns RV_OK with *data malloc'ed (2n doubles: β_j,
 * |G_w|²_j ascending in β; the caller frees it), or RV_ERANGE. store keeps a
 * computed profile; its failures are ignored. Both are called from the
 * calling thread only. */
typedef struct {
    void *user;
    rv_status (*lookup)(void *user, double y, double z, double omega, size_t *n, double **data);
    rv_status (*store)(void *user, double y, double z, double omega, size_t n, const double *data);
} rv_profile_store;

typedef struct {
    /* the site: everything borrowed, must outlive the call */
    const rv_track *track;
    const rv_ground *ground;  /* required when the track's foundation is a ground, else NULL */
    const rv_htable *table;   /* H of the ground and the contact half-width; NULL: direct (slow) */
    const rv_table_store *gline_store;     /* G on the quasi-static points; may be NULL */
    const rv_profile_store *profile_store; /* may be NULL */
    rv_coupling_opts coupling_opts;        /* for G and H computed directly */

    /* the train, front first: n_axles wheelsets at positions a_l (t = 0) with
     * static loads; when n_vehicles > 0 the axles are the vehicles'
     * wheelsets in order (Σ n_w = n_axles) and hertz[l] (N/m, > 0) the contact
     * stiffness of each (NULL: a rigid contact) */
    size_t n_axles;
    const rv_axle *axles;
    size_t n_vehicles; /* 0: axle loads only — no dynamic part */
    const rv_vehicle *const *vehicles;
    const double *hertz;

    double speed;                   /* m/s, > 0 */
    const rv_roughness *roughness;  /* combined rail + wheel; NULL: no dynamic part */
    size_t n_receivers;
    const rv_receiver *receivers;   /* (y, z), x = 0 */
    int first_band, last_band;      /* one-third octave band numbers (rv_bands.h) */
    double pass_by_time;            /* T, s > 0 */
    unsigned nodes_per_band;        /* even ≥ 2; 0: RV_PASSBY_NODES_PER_BAND */
    double profile_tol;             /* 0: RV_PASSBY_PROFILE_TOL */
    size_t n_threads;               /* 0: 1 */
    rv_progress_fn progress;        /* may be NULL; nonzero return cancels */
    void *progress_user;
} rv_passby_input;

typedef struct {
    size_t n_bands;
    int first_band;
    size_t n_receivers;
    /* band mean squares of vertical velocity over T (m²/s²): [r·n_bands + b] */
    double *band_ms_quasi_static, *band_ms_dynamic;
    /* the same for vertical acceleration ((m/s²)²) */
    double *band_ms_acc_quasi_static, *band_ms_acc_dynamic;

    /* narrow band: the intervals between frequency nodes, at their geometric
     * centres, each value the interval's average one-sided velocity PSD
     * ((m/s)²/Hz): [r·n_narrow + j] */
    size_t n_narrow;
    double *narrow_frequency;
    double *narrow_quasi_static, *narrow_dynamic;
    /* the same for displacement (m²/Hz) and acceleration ((m/s²)²/Hz): each the
     * interval's average of that PSD, not the velocity average converted */
    double *narrow_disp_quasi_static, *narrow_disp_dynamic;
    double *narrow_acc_quasi_static, *narrow_acc_dynamic;

    /* the same at the frequency nodes themselves, exact there (no interpolation
     * in f): [r·n_nodes + i] */
    double *node_frequency;
    double *node_quasi_static, *node_dynamic;

    /* wheel–rail forces versus excitation frequency Ω/2π (Hz) on the grid C(Ω)
     * is tabulated on within the bands' range: per unit roughness |P_l| (N/m)
     * and the one-sided force PSD |P_l|² G_z(Ω/2πc)/c (N²/Hz): [l·n_force + k] */
    size_t n_force, n_wheels;
    double *force_frequency;
    double *force_per_roughness, *force_psd;
    /* the rms dynamic force of each wheelset over that range (N, trapezoid
     * over the grid): against its static load it tells whether the linear
     * contact, which never lets go, is tenable (rms above a third of the load:
     * the wheel would lift off now and then, and the dynamic part is overstated) */
    double *force_rms;
    /* the wheel's and the rail's displacement at each contact per unit
     * roughness amplitude (m/m, on the same grid, [l·n_force + k]): the wheel
     * −Σᵛ P, the rail the wheel less the roughness and the contact spring's
     * compression, so that wheel − rail = z + P/k_H closes the contact */
    double *wheel_per_roughness, *rail_per_roughness;

    /* how it was computed */
    size_t n_nodes;           /* frequency nodes */
    size_t beta_points;       /* most β points of one node's integral */
    double dbeta;             /* spacing of the uniform part (rad/m) */
    double coupling_distance; /* m: largest wheel distance resolved by dbeta */
    size_t n_omega;           /* points of the C(Ω) grid */
    size_t profile_nodes_max; /* most nodes of one |G|² profile */
    unsigned long profile_hits, profile_misses;
    int profile_truncated;    /* a profile hit its node budget (warning) */
    /* a convergence estimate of the frequency integration, per receiver: the
     * largest change of a band's total level (dB) when the smooth factors
     * interpolated between frequency nodes (ln A, ln tr B) go from cubic to
     * linear in ln f: of the order of the change from doubling the nodes
     * (test passby/scalings_and_convergence); [r] */
    double *interp_change_db;
} rv_passby_result;

/* Runs the prediction. RV_EINVAL for inconsistent input (e.g. receivers
 * without a ground, axles not matching the vehicles), RV_ECANCELLED when the
 * progress callback asked to stop, RV_ENOMEM, or a core failure. */
rv_status rv_passby_compute(const rv_passby_input *in, rv_passby_result **out);
void rv_passby_result_destroy(rv_passby_result *r);

/* The |G_w(β, y, z, ω)|² profile over β ≥ 0 as the pass-by uses it: *data is
 * malloc'ed, 2n doubles (β_j, value_j). Exposed for tests and the cache. */
rv_status rv_passby_profile(rv_coupling *coupling, const rv_ground *ground, double y, double z,
                            double omega, double tol, size_t *n, double **data, int *truncated);

/* Log-linear interpolation of a profile at |β|; 0 beyond its last node. */
double rv_passby_profile_eval(size_t n, const double *data, double beta);

#endif
