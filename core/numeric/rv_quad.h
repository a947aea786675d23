/*
 * rv_quad.h — adaptive quadrature of complex integrands over finite intervals.
 *
 * Global adaptive Gauss–Kronrod (7/15 points), as QUADPACK's QAG: the interval
 * with the largest error estimate is bisected until the summed estimate meets
 * max(abs_tol, rel_tol·|I|) or the interval budget is spent. Breakpoints split
 * the range where the integrand has kinks or peaks (branch points, the
 * wavenumbers of the modes), so that no interval has to find them itself.
 * The integrand is called on 15 abscissae at a time, so it can reuse
 * per-frequency work.
 *
 * Ownership: a workspace holds the interval heap; one per thread.
 */
#ifndef RV_QUAD_H
#define RV_QUAD_H

#include "../rv_common.h"

/* Writes f(x[i]) to out[i] for i < n; returns 0, or non-zero to abort. */
typedef int (*rv_quad_fn)(void *user, size_t n, const double *x, rv_complex *out);

typedef struct {
    double abs_tol;       /* absolute error target (≥ 0) */
    double rel_tol;       /* relative error target (≥ 0) */
    size_t max_intervals; /* bisection budget, ≥ number of breakpoint intervals */
} rv_quad_opts;

typedef struct rv_quad_work rv_quad_work;

rv_status rv_quad_work_create(size_t max_intervals, rv_quad_work **out);
void rv_quad_work_destroy(rv_quad_work *work);

/* ∫ f over [breaks[0], breaks[n_breaks-1]], split at the (ascending)
 * breakpoints. Returns RV_OK when the tolerance was met, RV_ENOCONV when the
 * budget ran out or the request is below the sum's rounding (50ε∫|f|; result
 * and *err_est are still the best estimate), RV_EINVAL
 * for bad arguments, RV_ECANCELLED if f aborted. err_est may be NULL. */
rv_status rv_quad_integrate(rv_quad_fn f, void *user, size_t n_breaks, const double *breaks,
                            const rv_quad_opts *opts, rv_quad_work *work, rv_complex *result,
                            double *err_est);

/* Several integrals of one variable on one partition, for integrands that
 * share their costly part (rv_coupling_flex: one Q33 for N kernels). f writes
 * f_k(x[i]) to out[i·dim + k] for i < n, k < dim; returns 0, or non-zero to
 * abort. An interval's error is the largest of its components' (each
 * estimated as rv_quad_integrate's), the target max(abs_tol, rel_tol ·
 * max_k |I_k|): the components are meant to be of one scale. */
typedef int (*rv_quad_vec_fn)(void *user, size_t n, const double *x, size_t dim, rv_complex *out);

typedef struct rv_quad_vec_work rv_quad_vec_work;

/* A workspace for up to max_intervals intervals of dim components; one per thread. */
rv_status rv_quad_vec_work_create(size_t max_intervals, size_t dim, rv_quad_vec_work **out);
void rv_quad_vec_work_destroy(rv_quad_vec_work *work);

/* result[0..dim) and the summed error estimate; statuses as rv_quad_integrate
 * (RV_EINVAL also for dim beyond the workspace's). */
rv_status rv_quad_integrate_vec(rv_quad_vec_fn f, void *user, size_t dim, size_t n_breaks, const double *breaks,
                                const rv_quad_opts *opts, rv_quad_vec_work *work, rv_complex *result,
                                double *err_est);

/* The n-point Gauss–Legendre nodes x[0..n) (ascending) and weights w on
 * [−1, 1], by Newton's method on P_n: for fixed-order panels. */
void rv_gauss_legendre(int n, double *x, double *w);

/* The n-point Gauss–Laguerre nodes x[0..n) (ascending) and weights w:
 * ∫₀^∞ e^{−x} f(x) dx ≈ Σ w_i f(x_i), for integrands that decay
 * exponentially and are smooth on the decay's scale. */
void rv_gauss_laguerre(int n, double *x, double *w);

#endif
