/* test_quad.c — the adaptive Gauss–Kronrod rule on integrals with known values. */
#include "numeric/rv_quad.h"
#include "rv_test.h"

#include <math.h>

static int f_lorentz(void *user, size_t n, const double *x, rv_complex *out)
{
    double eps = *(double *)user;
    for (size_t i = 0; i < n; i++) out[i] = 1.0 / (x[i] - 1.0 + I * eps);
    return 0;
}

static int f_osc(void *user, size_t n, const double *x, rv_complex *out)
{
    (void)user;
    for (size_t i = 0; i < n; i++) out[i] = cexp(I * 40.0 * x[i]) * sqrt(x[i]);
    return 0;
}

static void t_known_integrals(rv_test *t)
{
    rv_quad_work *w;
    CHECK_OK(t, rv_quad_work_create(2000, &w));
    /* ∫₀³ dx/(x - 1 + iε) = log((2 + iε)/(-1 + iε)): a near-pole, the shape of a
     * lightly damped mode. */
    double eps = 1e-3, br[2] = {0, 3};
    rv_quad_opts o = {0, 1e-10, 2000};
    rv_complex r, exact = clog((2.0 + I * eps) / (-1.0 + I * eps));
    double err;
    CHECK_OK(t, rv_quad_integrate(f_lorentz, &eps, 2, br, &o, w, &r, &err));
    CHECK_CCLOSE(t, "near-pole", r, exact, 1e-9, 0, "asked 1e-10; the estimate is pessimistic");
    /* ∫₀¹ √x e^{40ix} dx: an endpoint singularity in the derivative, oscillating. */
    double b2[3] = {0, 0.5, 1};
    CHECK_OK(t, rv_quad_integrate(f_osc, NULL, 3, b2, &o, w, &r, &err));
    /* reference: the same integral with a 1e-12 request and 20000 intervals
     * (1e-13 is below its rounding floor, 50ε∫|f| ≈ 3e-13 of the value) */
    rv_quad_work *w2;
    CHECK_OK(t, rv_quad_work_create(20000, &w2));
    rv_quad_opts o2 = {0, 1e-12, 20000};
    rv_complex ref;
    CHECK_OK(t, rv_quad_integrate(f_osc, NULL, 3, b2, &o2, w2, &ref, NULL));
    CHECK_CCLOSE(t, "oscillatory", r, ref, 1e-9, 0, "asked 1e-10");
    /* a budget too small is reported, not hidden */
    rv_quad_opts tiny = {0, 1e-14, 2};
    CHECK(t, rv_quad_integrate(f_lorentz, &eps, 2, br, &tiny, w, &r, &err) == RV_ENOCONV);
    rv_quad_work_destroy(w2);
    rv_quad_work_destroy(w);
}

typedef struct {
    double scale, eps;
} scaled;

static int f_scaled_lorentz(void *user, size_t n, const double *x, rv_complex *out)
{
    const scaled *p = user;
    for (size_t i = 0; i < n; i++) out[i] = p->scale / (x[i] - 1.0 + I * p->eps);
    return 0;
}

/* The rule cannot know the integrand's units: a ground displacement of 1e-10
 * m/N and the same shape in other units need the same intervals, the same
 * relative error and estimates in proportion. Until 2026-12-21 the estimate's
 * 1.5 power acted on |K − G| itself, so at 1e-12 the estimate was 10⁹ times
 * too small and the rule stopped before it met the request. */
static void t_scale_invariance(rv_test *t)
{
    rv_quad_work *w;
    CHECK_OK(t, rv_quad_work_create(4000, &w));
    double br[2] = {0, 3}, err1 = 0;
    rv_complex r1 = 0;
    const double scales[] = {1, 1e-12, 1e-20, 1e12};
    for (int i = 0; i < 4; i++) {
        scaled p = {scales[i], 1e-3};
        rv_quad_opts o = {0, 1e-8, 4000};
        rv_complex r, exact = scales[i] * clog((2.0 + I * p.eps) / (-1.0 + I * p.eps));
        double err;
        CHECK_OK(t, rv_quad_integrate(f_scaled_lorentz, &p, 2, br, &o, w, &r, &err));
        /* the request, met at every scale */
        CHECK_CCLOSE(t, "scaled near-pole", r, exact, 1e-8, 0, "asked 1e-8");
        /* and the estimate is an upper bound of the error */
        CHECK(t, cabs(r - exact) <= err);
        if (i == 0) {
            r1 = r;
            err1 = err;
        } else {
            /* the same bisections: the results and estimates scale exactly
             * up to rounding (1e-12) */
            CHECK_CCLOSE(t, "result in proportion", r, scales[i] * r1, 1e-12, 0, "rounding");
            CHECK_CLOSE(t, "estimate in proportion", err, scales[i] * err1, 1e-6, 0, "rounding of the 1.5 power");
        }
    }
    rv_quad_work_destroy(w);
}

/* An integral that cancels to far below its integrand's size cannot be had to
 * a relative accuracy finer than the rounding of the sum: the rule says so
 * (RV_ENOCONV, its estimate at least 50ε∫|f|) without spending its budget. */
static int f_cancelling(void *user, size_t n, const double *x, rv_complex *out)
{
    (void)user;
    for (size_t i = 0; i < n; i++) out[i] = cexp(I * 200.0 * x[i]) * exp(-x[i] * x[i]);
    return 0;
}

static void t_rounding_floor(rv_test *t)
{
    rv_quad_work *w;
    CHECK_OK(t, rv_quad_work_create(20000, &w));
    /* ∫ e^{200ix − x²} over [−8, 8] = √π e^{−10⁴}: 0 in double precision */
    double br[2] = {-8, 8}, err;
    rv_quad_opts o = {0, 1e-10, 20000};
    rv_complex r;
    CHECK(t, rv_quad_integrate(f_cancelling, NULL, 2, br, &o, w, &r, &err) == RV_ENOCONV);
    /* ∫|f| = √π; the floor is 50ε of it, and the result is within the estimate */
    CHECK(t, err >= 50 * 2.220446049250313e-16 * 1.7724538509055159 * 0.99);
    CHECK(t, cabs(r) <= err);
    rv_quad_work_destroy(w);
}

static void t_gauss_laguerre(rv_test *t)
{
    /* The n-point rule integrates e^{-x}·x^k exactly for k < 2n: k! for k up
     * to 2n − 1 (to rounding: the weights span 1e-16..1 and the sum keeps
     * about 1e-13 of k! at the top), and e^{-x}·cos x, = 1/2, to its
     * truncation error, which falls fast with n: measured 2.6e-4 for 6
     * nodes, 1.5e-8 for 12; the bounds are three times those, and 1e-13 for
     * 24. */
    const int ns[3] = {6, 12, 24};
    const double cos_tol[3] = {8e-4, 5e-8, 1e-13};
    for (int q = 0; q < 3; q++) {
        int n = ns[q];
        double x[24], w[24];
        rv_gauss_laguerre(n, x, w);
        for (int i = 1; i < n; i++) CHECK(t, x[i] > x[i - 1] && w[i] > 0);
        double fact = 1;
        for (int k = 0; k < 2 * n; k++) {
            if (k > 0) fact *= k;
            double sum = 0;
            for (int i = 0; i < n; i++) sum += w[i] * pow(x[i], k);
            CHECK_CLOSE(t, "sum w x^k = k!", sum, fact, 1e-11, 0, "exact for k < 2n, to rounding");
        }
        double c = 0;
        for (int i = 0; i < n; i++) c += w[i] * cos(x[i]);
        CHECK_CLOSE(t, "int e^-x cos x = 1/2", c, 0.5, 0, cos_tol[q], "the rule's truncation at n nodes");
    }
}

/* ∫₀^X e^{−x} cos(kx) dx for k = 0 … dim − 1 on one partition, and a
 * Lorentzian peak in component 1 that only it needs refining for. */
static int f_vec(void *user, size_t n, const double *x, size_t dim, rv_complex *out)
{
    (void)user;
    for (size_t i = 0; i < n; i++)
        for (size_t k = 0; k < dim; k++)
            out[i * dim + k] = k == 1 ? 1.0 / (x[i] - 1.0 + I * 1e-3) : exp(-x[i]) * cos((double)k * x[i]);
    return 0;
}

static void t_vector_integrals(rv_test *t)
{
    /* Each component to the rule's tolerance on the shared partition: the
     * exact values (1 − e^{−X}(cos kX − k sin kX))/(1 + k²) and, for the
     * peak, log|(X − 1 + iε)/(−1 + iε)| + i[atan2 …]; tolerance 1e-10 relative
     * to the largest component, as asked, with 10× margin for the estimate. */
    rv_quad_vec_work *w;
    CHECK_OK(t, rv_quad_vec_work_create(2000, 8, &w));
    const double X = 4, br[3] = {0, 2, X};
    rv_quad_opts o = {0, 1e-11, 2000};
    rv_complex r[8];
    double err;
    CHECK_OK(t, rv_quad_integrate_vec(f_vec, NULL, 8, 3, br, &o, w, r, &err));
    double scale = 0;
    for (int k = 0; k < 8; k++) scale = fmax(scale, cabs(r[k]));
    for (int k = 0; k < 8; k++) {
        rv_complex exact;
        if (k == 1) {
            rv_complex a = X - 1.0 + I * 1e-3, b0 = -1.0 + I * 1e-3;
            exact = clog(a) - clog(b0);
        } else {
            exact = (1 - exp(-X) * (cos(k * X) - k * sin(k * X))) / (1.0 + k * k);
        }
        CHECK_CCLOSE(t, "vector component", r[k], exact, 0, 1e-10 * scale, "the shared rule's 1e-11, x10");
    }
    CHECK(t, err < 1e-10 * scale);
    CHECK(t, rv_quad_integrate_vec(f_vec, NULL, 9, 3, br, &o, w, r, NULL) == RV_EINVAL); /* beyond the workspace */
    rv_quad_vec_work_destroy(w);
}

const rv_test_case rv_suite_quad[] = {
    {"gauss_laguerre", t_gauss_laguerre},
    {"known_integrals", t_known_integrals},
    {"scale_invariance", t_scale_invariance},
    {"rounding_floor", t_rounding_floor},
    {"vector_integrals", t_vector_integrals},
    {NULL, NULL},
};
