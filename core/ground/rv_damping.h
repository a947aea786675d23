/*
 * rv_damping.h — a causal, band-limited constant-Q modulus (MODEL.md §1).
 *
 * The hysteretic modulus E(1 + iη sgn ω) has a loss factor independent of
 * frequency and a real part that is not: no causal material does that (its
 * Kramers–Kronig partner diverges at ω = 0). The causal alternative is a
 * generalised standard linear solid: n Zener mechanisms in parallel,
 *
 *   M(ω) = M_R [1 + Σ_l a_l iω/(ω_l + iω)],    a_l ≥ 0,
 *
 * with relaxation frequencies ω_l spread log-uniformly over a band
 * [f_lo, f_hi] widened by a factor 2 at each end (so that the loss factor
 * does not sag at the band's edges). For the time factor e^{iωt} each term has its pole at
 * ω = iω_l, in the upper half plane, so M is analytic in the lower one: the
 * response is causal. M(−ω) = conj M(ω) (real coefficients), the relaxed
 * modulus M(0) = M_R > 0 is finite (static loads keep working) and
 * M(∞) = M_R(1 + Σ a_l) is the unrelaxed one.
 *
 * The weights make Im M = η Re M over the band. With x_l = ω/ω_l that
 * condition is linear in the a_l,
 *
 *   Σ_l a_l (x_l − η x_l²)/(1 + x_l²) = η,
 *
 * so they are fitted by linear least squares at log-uniform points of the
 * band, each row weighted by 1/Re M (twice re-weighted from the previous
 * fit), which minimises the error of the loss factor itself. Then M_R is set
 * so that Re M(2π f_ref) = E: at the reference frequency the causal modulus
 * has the hysteretic one's real part.
 *
 * Pure functions on a small value type: no allocation, no global state.
 */
#ifndef RV_DAMPING_H
#define RV_DAMPING_H

#include "../rv_common.h"

/* The band the ground uses for every causal material, and why (docs/model.md,
 * "Causal damping"): fixed, so that one material has one modulus in every job
 * (a job's band would make the same soil stiffer in one job than another, and
 * moving loads see ω = Ω − βc from 0 up whatever the job's frequencies), wide
 * enough for railway vibration (1–250 Hz) and for the moving-frame spectra of
 * slow loads below it. The reference frequency is the band's geometric
 * centre, inside the 1–100 Hz where site data usually come from. */
#define RV_DAMPING_F_LO  0.1    /* Hz */
#define RV_DAMPING_F_HI  1000.0 /* Hz */
#define RV_DAMPING_F_REF 10.0   /* Hz */
/* 8 mechanisms (1.7 a decade): the loss factor within 0.9 % of η over the band
 * for η ≤ 0.1, 2.4 % at η = 0.5 (6 would give 4.5 %). */
#define RV_DAMPING_MECHANISMS 8
/* The largest loss factor a causal material may have: beyond it the fit over
 * four decades needs negative strengths (η ≈ 0.6–1 depending on n), and the
 * relaxed modulus is already 0.15 E at 0.5. */
#define RV_DAMPING_MAX_ETA 0.5

#define RV_DAMPING_MAX_MECHANISMS 12

/* A fitted modulus, as a factor of the given E: M(ω) = E · rv_damping_factor(m, ω). */
typedef struct {
    size_t n;                                  /* mechanisms, 0 when η = 0 (elastic) */
    double omega_l[RV_DAMPING_MAX_MECHANISMS]; /* relaxation frequencies, rad/s */
    double a[RV_DAMPING_MAX_MECHANISMS];       /* strengths, ≥ 0 */
    double relaxed;                            /* M_R / E, > 0 */
    double eta;                                /* the loss factor fitted */
} rv_damping_sls;

/* Fits n mechanisms (1 ≤ n ≤ RV_DAMPING_MAX_MECHANISMS) on [f_lo, f_hi] Hz
 * (0 < f_lo < f_hi) to the loss factor eta (0 ≤ η ≤ 10), normalised at f_ref
 * Hz (> 0). Returns RV_EINVAL for an argument outside those rules, RV_ERANGE
 * when the fit needs a negative strength (the model would not be passive: a
 * loss factor too large for n mechanisms over that band). */
rv_status rv_damping_sls_fit(double eta, double f_lo, double f_hi, double f_ref, size_t n,
                             rv_damping_sls *out);

/* The ground's fit: rv_damping_sls_fit on the band and reference above. */
rv_status rv_damping_sls_fit_default(double eta, rv_damping_sls *out);

/* M(ω)/E at omega rad/s (any sign; omega = 0 gives the relaxed factor). */
rv_complex rv_damping_factor(const rv_damping_sls *m, double omega);

/* The largest |Im M/Re M − η| / η over n_points log-uniform frequencies of
 * [f_lo, f_hi] Hz (0 when η = 0): how well the fit holds the loss factor. */
double rv_damping_max_deviation(const rv_damping_sls *m, double f_lo, double f_hi, size_t n_points);

#endif
