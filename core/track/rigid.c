/*
 * rigid.c — the rigid-strip contact (MODEL.md §4, issue 15; rv_rigid.h).
 *
 * The track's bottom moves as a rigid body across the strip |y| ≤ b: the
 * vertical displacement is uniform, W(β, ω), and the contact stress σ(y) is
 * what it takes. The stress is approximated by constants σ_j on N sub-strips
 * of half-width h = b/N centred at y_j = −b + (2j + 1)h, and the uniform
 * displacement is imposed in the Galerkin sense: the mean displacement over
 * every sub-strip is W. With F_ij the mean displacement of sub-strip i per
 * unit force per unit length on sub-strip j,
 *
 *   F_ij = (1/π) ∫₀^∞ Q33(√(β²+γ²), ω) · sinc²(γh) · cos(γ(y_i − y_j)) dγ,
 *
 * (the transform of a uniform stress on j is sinc(γh)e^{−iγy_j}, its mean over
 * i takes another sinc(γh)e^{iγy_i}), which depends on i − j only: a
 * symmetric Toeplitz matrix whose N entries are rv_coupling_flex of a coupling
 * of half-width h. The forces q for W = 1 solve F q = 1; the total force per
 * unit displacement is Σq, and H = 1/Σq.
 *
 * Why Galerkin and not collocation (the displacement at the sub-strip
 * centres): F is then the ground's energy form restricted to the
 * piecewise-constant stresses. With F = F_r + iF_i (both real symmetric) and
 * F q = 1, q^H F q = conj(Σq), so Im Σq = −q^H F_i q, and
 *   q^H F_i q = (1/π) ∫₀^∞ Im Q33 · sinc²(γh) · |Σ_j q_j e^{−iγy_j}|² dγ,
 * which has the sign of Im Q33 (−sgn ω on a passive ground): sgn ω · Im H ≤ 0
 * exactly, for every N — the strip mean's passivity (it is N = 1) carried
 * over. And H is the stationary value of a variational principle (the
 * complementary energy), so its error is of the order of the square of the
 * stress's energy-norm error. Collocation would pair a uniform stress with a
 * point displacement: the centre line's defect in miniature, and a
 * non-symmetric matrix. Statically the rigid strip is stiffer than the
 * strip mean (the uniform stress is one admissible trial stress): H_rigid ≤ H̄,
 * and on a half-space at small βb the closed forms give H_rigid < H̄ < H_centre
 * (docs/model.md, "The rigid strip").
 *
 * N. The exact stress has the 1/√(b² − y²) edge singularity of a rigid punch,
 * which uniform sub-strips fit at first order: H converges like 1/N, with an
 * error that is a near-field one, ≈ 0.229/N · A/π in absolute terms (A/π
 * the top material's static constant; tests/core/test_rigid.c measures
 * it). RV_RIGID_STRIPS_DEFAULT = 16 makes that 0.2 % of a static H and
 * 1.5–3.5 % of H at the dynamic points tested — below the contacts' own
 * spread — for 7× the strip mean's time per point (the legs are shared
 * between the N kernels, so N = 32 would cost 1.8× more, not 2×). Not
 * extrapolated in N: Richardson doubled the error where the strip spans
 * wavelengths, and an extrapolated H is no longer a Galerkin value, whose
 * passivity is exact.
 *
 * The field at a receiver is that of the solved stress: through the
 * stress's transform (rv_rigid_weight) in place of sinc(γb) in coupling.c's
 * integrands, with the sub-strips' closed-form tails on the real-axis route,
 * and on the strip's surface (G_w, |y| < 2b) as the sum of the sub-strips'
 * uniform-stress fields (rv_rigid_G_sum). The stress a field needs comes
 * from the rigid strip's H table where one is given (rv_rigid_use_htable:
 * it holds the stress of every point, computed with H anyway), else from a
 * solve at that (β, ω): without a table every new (β, ω) of a receiver's
 * profile would cost an H of its own.
 */
#include "rv_rigid.h"

#include "rv_htable.h"

#include <lapacke.h>
#include <math.h>
#include <stdlib.h>

struct rv_rigid {
    rv_coupling *sub; /* half-width h, strip mean: F and the sub-strips' fields */
    size_t n;
    double b, h;
    rv_complex *F;     /* the Toeplitz row F[0..n) */
    rv_complex *A;     /* n × n, factorised in place */
    rv_complex *q;     /* right-hand side, then the forces for unit displacement */
    rv_complex *p;     /* forces per unit total force */
    rv_complex *ps;    /* their symmetric part, (p_j + p_{n−1−j})/2 */
    rv_complex *fp, *fps; /* the field's stress, p and ps (from the table or the solve) */
    const rv_htable *ht;  /* borrowed: the field's stress from it where it reaches */
    double f_beta, f_omega;
    int f_ok;
    lapack_int *piv;
    double beta, omega, err; /* the last point solved and H's error there */
    rv_complex H;
    int solved;
};

rv_status rv_rigid_create(const rv_ground *g, double b, size_t n, const rv_coupling_opts *sub_opts,
                          rv_rigid **out)
{
    if (!g || !out || !(b > 0) || n < 1 || n > RV_RIGID_STRIPS_MAX) return RV_EINVAL;
    rv_rigid *r = calloc(1, sizeof *r);
    if (!r) return RV_ENOMEM;
    r->n = n;
    r->b = b;
    r->h = b / (double)n;
    rv_coupling_opts o = sub_opts ? *sub_opts : (rv_coupling_opts){0};
    o.contact = RV_CONTACT_STRIP_MEAN;
    o.rigid_strips = 0;
    r->F = malloc(n * sizeof *r->F);
    r->A = malloc(n * n * sizeof *r->A);
    r->q = malloc(n * sizeof *r->q);
    r->p = malloc(n * sizeof *r->p);
    r->ps = malloc(n * sizeof *r->ps);
    r->fp = malloc(n * sizeof *r->fp);
    r->fps = malloc(n * sizeof *r->fps);
    r->piv = malloc(n * sizeof *r->piv);
    rv_status s = r->F && r->A && r->q && r->p && r->ps && r->fp && r->fps && r->piv
                      ? rv_coupling_create(g, r->h, &o, &r->sub)
                                                                  : RV_ENOMEM;
    if (s != RV_OK) {
        rv_rigid_destroy(r);
        return s;
    }
    *out = r;
    return RV_OK;
}

void rv_rigid_destroy(rv_rigid *r)
{
    if (!r) return;
    rv_coupling_destroy(r->sub);
    free(r->F);
    free(r->A);
    free(r->q);
    free(r->p);
    free(r->ps);
    free(r->fp);
    free(r->fps);
    free(r->piv);
    free(r);
}

rv_status rv_rigid_use_qtable(rv_rigid *r, const rv_qtable *table)
{
    if (!r) return RV_EINVAL;
    r->solved = 0;
    r->f_ok = 0;
    return rv_coupling_use_qtable(r->sub, table);
}

rv_status rv_rigid_solve(rv_rigid *r, double beta, double omega)
{
    if (!r) return RV_EINVAL;
    if (r->solved && beta == r->beta && omega == r->omega) return RV_OK;
    r->solved = 0;
    size_t n = r->n;
    double ferr = 0;
    rv_status s = rv_coupling_flex(r->sub, beta, omega, n, r->F, &ferr);
    if (s != RV_OK && s != RV_ENOCONV) return s;
    /* The symmetric Toeplitz matrix in full, by LU with pivoting: at n ≤ 256
     * the symmetric solvers save nothing that matters (and OpenBLAS's zsysv
     * crashed in its zgemv kernel at n = 128 here) */
    for (size_t j = 0; j < n; j++) {
        for (size_t i = 0; i < n; i++) r->A[j * n + i] = r->F[j > i ? j - i : i - j];
        r->q[j] = 1;
    }
    lapack_int info = LAPACKE_zgesv_work(LAPACK_COL_MAJOR, (lapack_int)n, 1, (lapack_complex_double *)r->A,
                                         (lapack_int)n, r->piv, (lapack_complex_double *)r->q, (lapack_int)n);
    if (info != 0) return RV_ESINGULAR;
    rv_complex total = 0;
    for (size_t j = 0; j < n; j++) total += r->q[j];
    if (!(cabs(total) > 0) || !isfinite(cabs(total))) return RV_ESINGULAR;
    r->H = 1 / total;
    double sum_abs = 0;
    for (size_t j = 0; j < n; j++) {
        r->p[j] = r->q[j] * r->H;
        sum_abs += cabs(r->p[j]);
    }
    for (size_t j = 0; j < n; j++) r->ps[j] = 0.5 * (r->p[j] + r->p[n - 1 - j]);
    /* δH = H²·qᵀ δF q = pᵀ δF p: at most (Σ|p|)² times the largest entry's error */
    r->err = sum_abs * sum_abs * ferr;
    r->beta = beta;
    r->omega = omega;
    r->solved = 1;
    return s;
}

rv_status rv_rigid_H(rv_rigid *r, double beta, double omega, rv_complex *H, double *err)
{
    rv_status s = rv_rigid_solve(r, beta, omega);
    if (s != RV_OK && s != RV_ENOCONV) return s;
    *H = r->H;
    if (err) *err = r->err;
    return s;
}

static rv_complex csinc(rv_complex x) { return cabs(x) < 1e-4 ? 1 - x * x / 6 : csin(x) / x; }

rv_status rv_rigid_use_htable(rv_rigid *r, const rv_htable *table)
{
    if (!r) return RV_EINVAL;
    if (table && (rv_htable_contact(table) != RV_CONTACT_RIGID || r->n != RV_RIGID_STRIPS_DEFAULT ||
                  fabs(rv_htable_half_width(table) - r->b) > 1e-12 * r->b))
        return RV_EINVAL;
    r->ht = table;
    r->f_ok = 0;
    return RV_OK;
}

rv_status rv_rigid_field_stress(rv_rigid *r, double beta, double omega)
{
    if (!r) return RV_EINVAL;
    if (r->f_ok && beta == r->f_beta && omega == r->f_omega) return RV_OK;
    r->f_ok = 0;
    size_t n = r->n, m = (n + 1) / 2;
    /* the table holds the symmetric part, which is all of a symmetric stress */
    if (r->ht && rv_htable_eval_stress(r->ht, beta, omega, m, r->fps) == RV_OK) {
        for (size_t j = 0; j < m; j++) r->fps[n - 1 - j] = r->fps[j];
        for (size_t j = 0; j < n; j++) r->fp[j] = r->fps[j];
    } else {
        rv_status s = rv_rigid_solve(r, beta, omega);
        if (s != RV_OK && s != RV_ENOCONV) return s;
        for (size_t j = 0; j < n; j++) {
            r->fp[j] = r->p[j];
            r->fps[j] = r->ps[j];
        }
    }
    r->f_beta = beta;
    r->f_omega = omega;
    r->f_ok = 1;
    return RV_OK;
}

rv_complex rv_rigid_weight(const rv_rigid *r, rv_complex gamma)
{
    /* pairs ±y_j of the symmetric part; an odd N's middle sub-strip sits at y = 0 */
    size_t n = r->n;
    rv_complex acc = 0;
    for (size_t j = 0; j < n / 2; j++) {
        double y = -r->b + (double)(2 * j + 1) * r->h;
        acc += 2 * r->fps[j] * ccos(gamma * y);
    }
    if (n % 2) acc += r->fps[n / 2];
    return acc * csinc(gamma * r->h);
}

rv_status rv_rigid_G_sum(rv_rigid *r, int comp, double beta, double omega, double y, double z, rv_complex *G,
                         double *err)
{
    if (!r->f_ok || beta != r->f_beta || omega != r->f_omega) return RV_EINVAL;
    rv_status worst = RV_OK;
    rv_complex acc = 0;
    double e_acc = 0;
    for (size_t j = 0; j < r->n; j++) {
        double yj = -r->b + (double)(2 * j + 1) * r->h, e = 0;
        rv_complex g[3] = {0, 0, 0};
        rv_status s = rv_coupling_G(r->sub, beta, omega, y - yj, z, 1u << (comp - 1), g, &e);
        if (s != RV_OK && s != RV_ENOCONV) return s;
        if (s == RV_ENOCONV) worst = s;
        acc += r->fp[j] * g[comp - 1];
        e_acc += cabs(r->fp[j]) * e;
    }
    *G = acc;
    if (err) *err = e_acc;
    return worst;
}

const rv_complex *rv_rigid_field_forces(const rv_rigid *r, size_t *n, double *h)
{
    if (!r || !r->f_ok) {
        if (n) *n = 0;
        return NULL;
    }
    if (n) *n = r->n;
    if (h) *h = r->h;
    return r->fp;
}

const rv_complex *rv_rigid_forces(const rv_rigid *r, size_t *n)
{
    if (!r || !r->solved) return NULL;
    if (n) *n = r->n;
    return r->p;
}
