/*
 * ground.c — transformed Green's functions of a layered ground (MODEL.md §2,
 * thesis ch. 2) by a direct-stiffness method.
 *
 * Design. At β = 0, γ = k the field in a layer is a sum of four P-SV and two SH
 * exponential solutions. Down-going ones are written e^{-αζ} from the top face
 * and up-going ones e^{-α(h-ζ)} from the bottom face, so every basis function
 * has modulus ≤ 1 inside its layer and nothing overflows for thick layers or
 * large k (the Haskell transfer matrix would carry e^{+αh}). Up-going states are
 * mirror images of down-going ones: state_up(z) = M·state_down(h - z) with
 * M = diag(1, -1, -1, 1) on (v, w, τ_zy, τ_zz).
 *
 * The static degeneracy. As ω/(k c_s) → 0 the P and SV solutions (ik, -α₁)e^{-α₁ζ}
 * and (-α₂, -ik)e^{-α₂ζ} become parallel (SV → i·P) and any matrix built from
 * them is singular. We therefore use the basis
 *     b₁ = P,   b₂ = (SV - i·P)/δ,   δ = α₂ - α₁ = (k_p² - k_s²)/(α₁ + α₂),
 * and evaluate b₂ in closed form with D(ζ) = (e^{-α₂ζ} - e^{-α₁ζ})/δ (computed
 * through an expm1-type function when |δζ| is small) and the ratios
 * (k - α₂)/δ, (k - α₁)/δ, which reduce to material constants without any
 * cancellation. At ω = 0 exactly, b₂ is the z·e^{-kz} static solution, so the
 * static case is an ordinary point and needs no switch or threshold.
 *
 * Each layer gives a 4×4 (P-SV) or 2×2 (SH) stiffness mapping the interface
 * displacements to the interface forces. The global block-tridiagonal system is
 * solved by condensing from the bottom up (2×2 blocks), which yields the
 * surface flexibility and, kept per layer, the operators to recover the field
 * at any depth.
 */
#include "rv_ground.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

/* ---- material ------------------------------------------------------------ */

typedef struct layer_consts {
    double mu0, lam0, lam2mu0, rs, rp;
    rv_damping_sls sls; /* the causal fit (RV_DAMPING_CAUSAL only) */
} layer_consts;

struct rv_ground {
    size_t n;              /* layers */
    rv_base_type base_type;
    rv_layer *mat;         /* n + 1 entries; mat[n] is the base */
    double *z_top;         /* n + 1 entries: depth of the top of layer j; z_top[n] = base */
    layer_consts *consts;  /* n + 1 entries */
};

/* Per-(k, ω) quantities of one layer or the half-space. */
typedef struct {
    rv_complex lam, mu, lam2mu;
    rv_complex a1, a2;     /* α₁, α₂ with Re ≥ 0 */
    rv_complex delta;      /* α₂ - α₁, without cancellation */
    rv_complex qv, qw;     /* b₂ = (qv, qw)e^{-α₁ζ} + (-α₂, -ik)D(ζ) */
    rv_complex rho_w2;     /* ρω² */
    rv_complex ct_y, ct_z; /* E1-coefficients of b₂'s tractions */
    double h;
    rv_complex k;          /* radial wavenumber; complex on deformed γ contours */
} layer_state;

struct rv_ground_work {
    size_t n;
    layer_state *ls;          /* n + 1 */
    rv_complex (*dinv)[4][4]; /* n: inverse of the layer displacement matrix */
    rv_complex (*g)[2][2];    /* n: u_{j+1} = g_j·u_j (P-SV) */
    rv_complex *gsh;          /* n: the same for SH */
    rv_complex hs_dinv[2][2];
    rv_complex ksurf[2][2];
    rv_complex ksh_surf;
    double psv_log_scale;     /* log of the positive factors divided out of det K (P-SV) */
    int psv_det_sign_valid;
    rv_complex psv_det_pivots;
    rv_complex sh_det_pivots;
};

static int valid_number(double x) { return isfinite(x); }

static double shear_modulus(const rv_layer *L) { return L->youngs_modulus / (2 * (1 + L->poisson_ratio)); }

static double lame_lambda(const rv_layer *L)
{
    double nu = L->poisson_ratio;
    return L->youngs_modulus * nu / ((1 + nu) * (1 - 2 * nu));
}

/* Real material constants, computed once per layer at creation. */

static rv_status consts_of(const rv_layer *L, layer_consts *c)
{
    if (L->damping == RV_DAMPING_CAUSAL) {
        rv_status s = rv_damping_sls_fit_default(L->loss_factor, &c->sls);
        if (s != RV_OK) return s;
    }
    c->mu0 = shear_modulus(L);
    c->lam0 = lame_lambda(L);
    c->lam2mu0 = c->lam0 + 2 * c->mu0;
    /* k_s²/(k_p² - k_s²) and k_p²/(k_p² - k_s²) are material constants; the
     * loss factor cancels (λ and μ share it). */
    c->rs = -c->lam2mu0 / (c->lam0 + c->mu0);
    c->rp = -c->mu0 / (c->lam0 + c->mu0);
    return RV_OK;
}

/* The one complex factor on E, λ and μ of a material at ω (MODEL.md §1). The
 * hysteretic one is written exactly as it always was (the sign of a zero
 * imaginary part included: it picks the branch of α at ω < 0 when η = 0), and
 * `undamped` (the dispersion functions) gives it for either model. */
static rv_complex modulus_factor(const rv_layer *L, const layer_consts *c, double omega, int undamped)
{
    if (L->damping == RV_DAMPING_CAUSAL && !undamped) return rv_damping_factor(&c->sls, omega);
    double eta = undamped ? 0.0 : L->loss_factor;
    double sg = omega > 0 ? 1.0 : (omega < 0 ? -1.0 : 0.0);
    return CMPLX(1.0, eta * sg);
}


rv_status rv_ground_check(const rv_ground_desc *desc, long *bad_layer, const char **rule)
{
    long bad = -1;
    const char *why = NULL;
    if (!desc) {
        why = "ground description is missing";
        goto fail;
    }
    if (desc->n_layers > RV_GROUND_MAX_LAYERS) {
        if (bad_layer) *bad_layer = -1;
        if (rule) *rule = "at most 200 layers";
        return RV_ERANGE;
    }
    if (desc->base_type != RV_BASE_HALFSPACE && desc->base_type != RV_BASE_RIGID) {
        bad = (long)desc->n_layers;
        why = "base type must be halfspace or rigid";
        goto fail;
    }
    if (desc->n_layers == 0 && desc->base_type == RV_BASE_RIGID) {
        why = "a rigid base needs at least one layer on it";
        goto fail;
    }
    if (desc->n_layers > 0 && !desc->layers) {
        why = "layers are missing";
        goto fail;
    }
    size_t count = desc->n_layers + (desc->base_type == RV_BASE_HALFSPACE ? 1 : 0);
    for (size_t j = 0; j < count; j++) {
        const rv_layer *L = j < desc->n_layers ? &desc->layers[j] : &desc->base;
        bad = (long)j;
        if (j < desc->n_layers && (!valid_number(L->thickness) || L->thickness <= 0)) {
            why = "thickness must be a finite number > 0";
            goto fail;
        }
        if (!valid_number(L->youngs_modulus) || L->youngs_modulus <= 0) {
            why = "youngs_modulus must be a finite number > 0";
            goto fail;
        }
        if (!valid_number(L->poisson_ratio) || L->poisson_ratio >= 0.5 || L->poisson_ratio <= -1) {
            why = "poisson_ratio must satisfy -1 < poisson_ratio < 0.5";
            goto fail;
        }
        if (!valid_number(L->density) || L->density <= 0) {
            why = "density must be a finite number > 0";
            goto fail;
        }
        if (!valid_number(L->loss_factor) || L->loss_factor < 0 || L->loss_factor > 10) {
            why = "loss_factor must satisfy 0 <= loss_factor <= 10";
            goto fail;
        }
        if (L->damping != RV_DAMPING_HYSTERETIC && L->damping != RV_DAMPING_CAUSAL) {
            why = "damping must be hysteretic or causal";
            goto fail;
        }
        if (L->damping == RV_DAMPING_CAUSAL) {
            rv_damping_sls sls;
            if (L->loss_factor > RV_DAMPING_MAX_ETA) {
                why = "causal damping needs loss_factor <= 0.5";
                goto fail;
            }
            if (rv_damping_sls_fit_default(L->loss_factor, &sls) != RV_OK) {
                why = "causal damping: no passive constant-Q fit for this loss_factor";
                goto fail;
            }
        }
    }
    return RV_OK;
fail:
    if (bad_layer) *bad_layer = bad;
    if (rule) *rule = why;
    return RV_EINVAL;
}

rv_status rv_layer_from_wave_speeds(double cs, double cp, double density, rv_layer *inout)
{
    if (!inout || !valid_number(cs) || !valid_number(cp) || !valid_number(density) || cs <= 0 ||
        density <= 0)
        return RV_EINVAL;
    /* ν > -1 requires c_p² > (4/3) c_s²; ν < 0.5 holds for any finite c_p. */
    if (!(cp * cp > 4.0 / 3.0 * cs * cs)) return RV_EINVAL;
    double mu = density * cs * cs;
    double lam = density * cp * cp - 2 * mu;
    inout->density = density;
    inout->poisson_ratio = lam / (2 * (lam + mu));
    inout->youngs_modulus = mu * (3 * lam + 2 * mu) / (lam + mu);
    return RV_OK;
}

rv_status rv_ground_create(const rv_ground_desc *desc, rv_ground **out)
{
    if (!out) return RV_EINVAL;
    *out = NULL;
    rv_status s = rv_ground_check(desc, NULL, NULL);
    if (s != RV_OK) return s;
    rv_ground *g = calloc(1, sizeof *g);
    if (!g) return RV_ENOMEM;
    g->n = desc->n_layers;
    g->base_type = desc->base_type;
    g->mat = calloc(g->n + 1, sizeof *g->mat);
    g->z_top = calloc(g->n + 1, sizeof *g->z_top);
    g->consts = calloc(g->n + 1, sizeof *g->consts);
    if (!g->mat || !g->z_top || !g->consts) {
        rv_ground_destroy(g);
        return RV_ENOMEM;
    }
    double z = 0;
    for (size_t j = 0; j < g->n; j++) {
        g->mat[j] = desc->layers[j];
        g->z_top[j] = z;
        z += desc->layers[j].thickness;
    }
    g->z_top[g->n] = z;
    if (g->base_type == RV_BASE_HALFSPACE) g->mat[g->n] = desc->base;
    g->mat[g->n].thickness = INFINITY;
    for (size_t j = 0; j <= g->n; j++) {
        if (j == g->n && g->base_type != RV_BASE_HALFSPACE) continue;
        s = consts_of(&g->mat[j], &g->consts[j]);
        if (s != RV_OK) { /* rv_ground_check has run the same fit: not expected */
            rv_ground_destroy(g);
            return s;
        }
    }
    *out = g;
    return RV_OK;
}

void rv_ground_destroy(rv_ground *g)
{
    if (!g) return;
    free(g->mat);
    free(g->z_top);
    free(g->consts);
    free(g);
}

size_t rv_ground_layer_count(const rv_ground *g) { return g ? g->n : 0; }
rv_base_type rv_ground_base_type(const rv_ground *g) { return g ? g->base_type : RV_BASE_HALFSPACE; }

const rv_layer *rv_ground_layer(const rv_ground *g, size_t j)
{
    if (!g || j > g->n) return NULL;
    if (j == g->n && g->base_type == RV_BASE_RIGID) return NULL;
    return &g->mat[j];
}

rv_complex rv_ground_modulus_factor(const rv_ground *g, size_t j, double omega)
{
    if (!g || j > g->n || (j == g->n && g->base_type == RV_BASE_RIGID)) return 0;
    return modulus_factor(&g->mat[j], &g->consts[j], omega, 0);
}

double rv_layer_shear_speed(const rv_layer *L) { return sqrt(shear_modulus(L) / L->density); }

double rv_layer_compression_speed(const rv_layer *L)
{
    return sqrt((lame_lambda(L) + 2 * shear_modulus(L)) / L->density);
}

/* Root of the Rayleigh equation (2 - ξ)² = 4√(1 - κ²ξ)√(1 - ξ), ξ = (c/c_s)²,
 * κ = c_s/c_p, on 0 < ξ < 1, where it is unique for every -1 < ν < 0.5. */
double rv_layer_rayleigh_speed(const rv_layer *L)
{
    double cs = rv_layer_shear_speed(L), cp = rv_layer_compression_speed(L);
    double kap2 = (cs * cs) / (cp * cp);
    double lo = 1e-6, hi = 1.0 - 1e-15;
    for (int it = 0; it < 200; it++) {
        double xi = 0.5 * (lo + hi);
        double f = (2 - xi) * (2 - xi) - 4 * sqrt(1 - kap2 * xi) * sqrt(1 - xi);
        /* f > 0 near ξ → 0⁺ (f ≈ 2ξ(1 - κ²)... positive) and f(1) = 1 > 0 with one sign change
         * in between; since f(ξ) ≈ ξ(2κ² - 2)·... < 0 just above 0, f < 0 means below the root. */
        if (f < 0)
            lo = xi;
        else
            hi = xi;
    }
    return cs * sqrt(0.5 * (lo + hi));
}

/* ---- small complex helpers ------------------------------------------------ */

/* (e^x - 1)/x for complex x, accurate for small |x| (expm1 on the modulus, and
 * cos b - 1 = -2 sin²(b/2) for the phase). */
static rv_complex phi1(rv_complex x)
{
    double a = creal(x), b = cimag(x);
    if (a == 0 && b == 0) return 1;
    if (fabs(b) >= 3.0) return (cexp(x) - 1.0) / x; /* far from cancellation */
    double em1 = expm1(a), sb, cb;
    sb = sin(b);
    cb = cos(b);
    /* cos b - 1 = -sin²b/(1 + cos b), exact in form and safe for |b| < 3 */
    rv_complex num = CMPLX(em1 * cb - sb * sb / (1.0 + cb), (em1 + 1.0) * sb);
    return num / x;
}

/* √(arg) on the branch Re ≥ 0; a zero imaginary part takes the sign of ω so
 * that undamped propagating waves radiate (and ω < 0 is the conjugate). */
static rv_complex sqrt_branch(rv_complex arg, double omega)
{
    double x = creal(arg), y = cimag(arg);
    if (y == 0) y = copysign(0.0, omega);
    /* Principal square root via real square roots: hypot's overflow care is not
     * needed for |arg| < 1e300, and this is on the hot path (six per evaluation). */
    double m = fabs(x) + fabs(y);
    if (!(m < 1e300) || m < 1e-300) return csqrt(CMPLX(x, y));
    double r = sqrt(x * x + y * y);
    double t = sqrt(0.5 * (r + fabs(x)));
    if (t == 0) return 0;
    if (x >= 0) return CMPLX(t, y / (2 * t));
    return CMPLX(fabs(y) / (2 * t), copysign(t, y));
}

/* 1/z with one real division; the scaling by |Re| + |Im| keeps |z|² in range. */
static rv_complex recip(rv_complex z)
{
    double s = fabs(creal(z)) + fabs(cimag(z));
    rv_complex zs = z / s;
    return conj(zs) / ((creal(zs) * creal(zs) + cimag(zs) * cimag(zs)) * s);
}

static void inv2(const rv_complex a[2][2], rv_complex out[2][2], rv_complex *det_out)
{
    rv_complex det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    rv_complex r = det == 0 ? INFINITY : recip(det);
    rv_complex t00 = a[1][1] * r, t01 = -a[0][1] * r, t10 = -a[1][0] * r, t11 = a[0][0] * r;
    out[0][0] = t00;
    out[0][1] = t01;
    out[1][0] = t10;
    out[1][1] = t11;
    if (det_out) *det_out = det;
}

/* ---- per-layer P-SV quantities ------------------------------------------- */

static void layer_setup(const rv_layer *L, const layer_consts *c, rv_complex k, double omega,
                        int undamped, layer_state *s)
{
    rv_complex fac = modulus_factor(L, c, omega, undamped), inv_fac;
    if (L->damping == RV_DAMPING_CAUSAL && !undamped) {
        inv_fac = 1.0 / fac;
    } else {
        double eta = undamped ? 0.0 : L->loss_factor;
        double sg = omega > 0 ? 1.0 : (omega < 0 ? -1.0 : 0.0);
        /* 1/(1 + iη sgn ω) without a complex division */
        inv_fac = CMPLX(1.0, -eta * sg) / (1.0 + eta * eta * sg * sg);
    }
    s->mu = c->mu0 * fac;
    s->lam = c->lam0 * fac;
    s->lam2mu = c->lam2mu0 * fac;
    s->h = L->thickness;
    s->k = k;
    s->rho_w2 = L->density * omega * omega;
    rv_complex kp2 = (s->rho_w2 / c->lam2mu0) * inv_fac;
    rv_complex ks2 = (s->rho_w2 / c->mu0) * inv_fac;
    s->a1 = sqrt_branch(k * k - kp2, omega);
    s->a2 = sqrt_branch(k * k - ks2, omega);
    rv_complex sum = s->a1 + s->a2;
    rv_complex kk1 = k + s->a1, kk2 = k + s->a2, rsum = recip(sum * kk1 * kk2);
    s->delta = (kp2 - ks2) * kk1 * kk2 * rsum;
    rv_complex r = sum * sum * rsum;
    s->qv = c->rs * r * kk1;
    s->qw = -I * c->rp * r * kk2;
    s->ct_y = s->mu * (-s->a1 * s->qv + s->a2 + I * k * s->qw);
    s->ct_z = s->lam2mu * (-s->a1 * s->qw + I * k) + s->lam * I * k * s->qv;
}

/* The down-going states at their own face (ζ = 0), without exponentials. */
static void psv_down0(const layer_state *s, rv_complex S[4][2])
{
    rv_complex k = s->k;
    S[0][0] = I * k;
    S[1][0] = -s->a1;
    S[2][0] = -2.0 * I * k * s->mu * s->a1;
    S[3][0] = 2.0 * s->mu * k * k - s->rho_w2;
    S[0][1] = s->qv;
    S[1][1] = s->qw;
    S[2][1] = s->ct_y;
    S[3][1] = s->ct_z;
}

/* States (v, w, τ_zy, τ_zz) of the two down-going basis functions at depth ζ
 * below the face they start from: S[row][basis]. */
static void psv_down(const layer_state *s, double zeta, rv_complex S[4][2])
{
    rv_complex k = s->k;
    rv_complex e1 = cexp(-s->a1 * zeta);
    rv_complex x = -s->delta * zeta, d;
    if (fabs(creal(x)) + fabs(cimag(x)) <= 1.0)
        d = -zeta * phi1(x) * e1;
    else
        d = (cexp(-s->a2 * zeta) - e1) / s->delta;
    S[0][0] = I * k * e1;
    S[1][0] = -s->a1 * e1;
    S[2][0] = -2.0 * I * k * s->mu * s->a1 * e1;
    S[3][0] = (2.0 * s->mu * k * k - s->rho_w2) * e1;
    S[0][1] = s->qv * e1 - s->a2 * d;
    S[1][1] = s->qw * e1 - I * k * d;
    S[2][1] = s->ct_y * e1 + s->mu * (s->a2 * s->a2 + k * k) * d;
    S[3][1] = s->ct_z * e1 + 2.0 * I * s->mu * k * s->a2 * d;
}

static const double mirror[4] = {1, -1, -1, 1};

static void mul2(const rv_complex a[2][2], const rv_complex b[2][2], rv_complex out[2][2])
{
    rv_complex t00 = a[0][0] * b[0][0] + a[0][1] * b[1][0];
    rv_complex t01 = a[0][0] * b[0][1] + a[0][1] * b[1][1];
    rv_complex t10 = a[1][0] * b[0][0] + a[1][1] * b[1][0];
    rv_complex t11 = a[1][0] * b[0][1] + a[1][1] * b[1][1];
    out[0][0] = t00;
    out[0][1] = t01;
    out[1][0] = t10;
    out[1][1] = t11;
}

/* Layer stiffness K (interface forces per interface displacements, dofs
 * v_top, w_top, v_bot, w_bot) and the inverse of the layer's displacement
 * matrix D (basis amplitudes → interface displacements).
 *
 * With X, X' the displacement and traction rows of the down-going basis at its
 * own face and Y, Y' those at the far face, the mirror symmetry gives
 * D = [[X, mY], [Y, mX]] and the force matrix F = [[-X', mY'], [Y', -mX']],
 * m = diag(1, -1). Both are block-symmetric after P = diag(I, m), so they
 * diagonalise into the layer's symmetric and antisymmetric parts, with
 * A = X + Z, B = X - Z, Z = mY, Z' = mY':
 *   K_s = (Z' - X')A⁻¹,  K_a = -(X' + Z')B⁻¹,
 *   K = ½ [[K_s + K_a, (K_s - K_a)m], [m(K_s - K_a), m(K_s + K_a)m]].
 * K_s - K_a couples the two faces and is tiny for a thick layer; written as a
 * difference it would lose all its digits (and with them the field at depth),
 * so it is expanded with A⁻¹ - B⁻¹ = -2B⁻¹ZA⁻¹ into terms that are each O(Z):
 *   S = A⁻¹ + B⁻¹,  W = B⁻¹ZA⁻¹,
 *   ½(K_s + K_a) = -½X'S - Z'W,   ½(K_s - K_a) = X'W + ½Z'S,
 *   D⁻¹ = [[½S, -Wm], [-W, ½Sm]].
 * Two 2×2 inverses instead of a 4×4 one. */
static int psv_layer(const layer_state *s, rv_complex K[4][4], rv_complex Dinv[4][4])
{
    rv_complex S0[4][2], Sh[4][2];
    psv_down0(s, S0);
    psv_down(s, s->h, Sh);
    rv_complex x[2][2], xt[2][2], z[2][2], zt[2][2], a[2][2], b[2][2];
    for (int j = 0; j < 2; j++) {
        x[0][j] = S0[0][j];
        x[1][j] = S0[1][j];
        xt[0][j] = S0[2][j];
        xt[1][j] = S0[3][j];
        z[0][j] = Sh[0][j]; /* Z = mY, Z' = mY' */
        z[1][j] = -Sh[1][j];
        zt[0][j] = Sh[2][j];
        zt[1][j] = -Sh[3][j];
        for (int i = 0; i < 2; i++) {
            a[i][j] = x[i][j] + z[i][j];
            b[i][j] = x[i][j] - z[i][j];
        }
    }
    rv_complex ai[2][2], bi[2][2], det_a, det_b;
    inv2(a, ai, &det_a);
    inv2(b, bi, &det_b);
    if (det_a == 0 || det_b == 0) return -1;
    rv_complex sum[2][2], w[2][2], t[2][2];
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) sum[i][j] = ai[i][j] + bi[i][j];
    mul2(z, ai, t);
    mul2(bi, t, w);
    rv_complex xs[2][2], zw[2][2], xw[2][2], zs[2][2];
    mul2(xt, sum, xs);
    mul2(zt, w, zw);
    mul2(xt, w, xw);
    mul2(zt, sum, zs);
    static const double m[2] = {1, -1};
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < 2; j++) {
            rv_complex diag = -0.5 * xs[i][j] - zw[i][j], off = xw[i][j] + 0.5 * zs[i][j];
            K[i][j] = diag;
            K[i][j + 2] = off * m[j];
            K[i + 2][j] = m[i] * off;
            K[i + 2][j + 2] = m[i] * diag * m[j];
            Dinv[i][j] = 0.5 * sum[i][j];
            Dinv[i][j + 2] = -w[i][j] * m[j];
            Dinv[i + 2][j] = -w[i][j];
            Dinv[i + 2][j + 2] = 0.5 * sum[i][j] * m[j];
        }
    return 0;
}

/* ---- work ------------------------------------------------------------------ */

rv_status rv_ground_work_create(const rv_ground *g, rv_ground_work **out)
{
    if (!g || !out) return RV_EINVAL;
    rv_ground_work *w = calloc(1, sizeof *w);
    if (!w) return RV_ENOMEM;
    w->n = g->n;
    w->ls = calloc(g->n + 1, sizeof *w->ls);
    w->dinv = calloc(g->n + 1, sizeof *w->dinv);
    w->g = calloc(g->n + 1, sizeof *w->g);
    w->gsh = calloc(g->n + 1, sizeof *w->gsh);
    if (!w->ls || !w->dinv || !w->g || !w->gsh) {
        rv_ground_work_destroy(w);
        return RV_ENOMEM;
    }
    *out = w;
    return RV_OK;
}

void rv_ground_work_destroy(rv_ground_work *w)
{
    if (!w) return;
    free(w->ls);
    free(w->dinv);
    free(w->g);
    free(w->gsh);
    free(w);
}

/* ---- P-SV solve -------------------------------------------------------------- */

/* Fills w->ls, w->dinv, w->g and w->ksurf for (k, ω). Also accumulates the
 * product of the condensation pivots' determinants, each divided by the
 * positive scale (|μ_j| k)² so that it stays representable. */
static int psv_solve(const rv_ground *g, rv_ground_work *w, rv_complex k, double omega, int undamped)
{
    size_t n = g->n;
    rv_complex kb[2][2];
    int fixed = g->base_type == RV_BASE_RIGID;
    double log_scale = 0;
    rv_complex piv = 1;
    if (!fixed) {
        layer_state *hs = &w->ls[n];
        layer_setup(&g->mat[n], &g->consts[n], k, omega, undamped, hs);
        rv_complex S0[4][2], disp[2][2], tr[2][2];
        psv_down0(hs, S0);
        for (int r = 0; r < 2; r++)
            for (int b = 0; b < 2; b++) {
                disp[r][b] = S0[r][b];
                tr[r][b] = S0[r + 2][b];
            }
        inv2(disp, w->hs_dinv, NULL);
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                kb[i][j] = -(tr[i][0] * w->hs_dinv[0][j] + tr[i][1] * w->hs_dinv[1][j]);
    }
    for (size_t jj = n; jj-- > 0;) {
        layer_state *s = &w->ls[jj];
        rv_complex K[4][4];
        layer_setup(&g->mat[jj], &g->consts[jj], k, omega, undamped, s);
        if (psv_layer(s, K, w->dinv[jj]) != 0) return -1;
        if (fixed) {
            for (int i = 0; i < 2; i++)
                for (int j = 0; j < 2; j++) {
                    kb[i][j] = K[i][j];
                    w->g[jj][i][j] = 0;
                }
            fixed = 0;
            continue;
        }
        rv_complex P[2][2], Pinv[2][2], det;
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++) P[i][j] = K[i + 2][j + 2] + kb[i][j];
        inv2(P, Pinv, &det);
        if (undamped) {
            /* Only the dispersion function needs det K: track it scaled. */
            double sc = g->consts[jj].mu0 * (cabs(k) > 0 ? cabs(k) : 1.0);
            piv *= det / (sc * sc);
            log_scale += 2 * log(sc);
        }
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                w->g[jj][i][j] = -(Pinv[i][0] * K[2][j] + Pinv[i][1] * K[3][j]);
        for (int i = 0; i < 2; i++)
            for (int j = 0; j < 2; j++)
                kb[i][j] = K[i][j] + K[i][2] * w->g[jj][0][j] + K[i][3] * w->g[jj][1][j];
    }
    memcpy(w->ksurf, kb, sizeof kb);
    w->psv_det_pivots = piv;
    w->psv_log_scale = log_scale;
    return 0;
}

/* ---- SH solve ---------------------------------------------------------------- */

typedef struct {
    rv_complex mu, a2;
    double h;
} sh_state;

static void sh_setup(const rv_layer *L, const layer_consts *c, rv_complex k, double omega,
                     int undamped, sh_state *s)
{
    s->mu = shear_modulus(L) * modulus_factor(L, c, omega, undamped);
    s->a2 = sqrt_branch(k * k - L->density * omega * omega / s->mu, omega);
    s->h = L->thickness;
}

/* SH layer stiffness μα/(1 - E²)·[[1 + E², -2E], [-2E, 1 + E²]], E = e^{-αh};
 * α/(1 - E²) = 1/(2h φ₁(-2αh)) stays finite as α → 0. */
static void sh_layer(const sh_state *s, rv_complex *kdiag, rv_complex *koff, rv_complex *E)
{
    rv_complex e = cexp(-s->a2 * s->h);
    rv_complex c = s->mu / (2.0 * s->h * phi1(-2.0 * s->a2 * s->h));
    *kdiag = c * (1.0 + e * e);
    *koff = -2.0 * c * e;
    *E = e;
}

static int sh_solve(const rv_ground *g, rv_ground_work *w, rv_complex k, double omega, int undamped,
                    rv_complex *ksurf)
{
    size_t n = g->n;
    int fixed = g->base_type == RV_BASE_RIGID;
    rv_complex kb = 0, piv = 1;
    if (!fixed) {
        sh_state hs;
        sh_setup(&g->mat[n], &g->consts[n], k, omega, undamped, &hs);
        kb = hs.mu * hs.a2;
    }
    for (size_t jj = n; jj-- > 0;) {
        sh_state s;
        rv_complex kd, ko, e;
        sh_setup(&g->mat[jj], &g->consts[jj], k, omega, undamped, &s);
        sh_layer(&s, &kd, &ko, &e);
        if (fixed) {
            kb = kd;
            w->gsh[jj] = 0;
            fixed = 0;
            continue;
        }
        rv_complex p = kd + kb;
        double sc = cabs(s.mu) * (cabs(k) > 0 ? cabs(k) : 1.0);
        piv *= p / sc;
        w->gsh[jj] = -ko / p;
        kb = kd + ko * w->gsh[jj];
    }
    *ksurf = kb;
    w->sh_det_pivots = piv;
    return 0;
}

/* ---- field at depth ------------------------------------------------------------ */

/* Locates depth z: layer index (n for the base) and local depth. */
static size_t locate(const rv_ground *g, double z, double *zeta)
{
    for (size_t j = 0; j < g->n; j++) {
        if (z < g->z_top[j + 1]) {
            *zeta = z - g->z_top[j];
            return j;
        }
    }
    *zeta = z - g->z_top[g->n];
    return g->n;
}

/* P-SV states at depth z for the two surface load cases (columns: y-load,
 * z-load), given the surface displacements u0 (rows v, w). */
static void psv_state_at(const rv_ground *g, rv_ground_work *w, double z, rv_complex u0[2][2],
                         rv_complex st[4][2])
{
    double zeta;
    size_t j = locate(g, z, &zeta);
    if (j == g->n && g->base_type == RV_BASE_RIGID) {
        memset(st, 0, sizeof(rv_complex) * 8);
        if (zeta > 0 || g->n == 0) return; /* inside the rigid base nothing moves */
        /* at the base itself: the bottom of the last layer, for its stresses */
        j = g->n - 1;
        zeta = g->mat[j].thickness;
    }
    rv_complex u[2][2];
    memcpy(u, u0, sizeof u);
    for (size_t i = 0; i < j && i < g->n; i++) {
        rv_complex t[2][2];
        for (int r = 0; r < 2; r++)
            for (int c = 0; c < 2; c++) t[r][c] = w->g[i][r][0] * u[0][c] + w->g[i][r][1] * u[1][c];
        memcpy(u, t, sizeof u);
    }
    if (j == g->n) {
        const layer_state *s = &w->ls[g->n];
        rv_complex amp[2][2], Sd[4][2];
        for (int r = 0; r < 2; r++)
            for (int c = 0; c < 2; c++)
                amp[r][c] = w->hs_dinv[r][0] * u[0][c] + w->hs_dinv[r][1] * u[1][c];
        psv_down(s, zeta, Sd);
        for (int r = 0; r < 4; r++)
            for (int c = 0; c < 2; c++) st[r][c] = Sd[r][0] * amp[0][c] + Sd[r][1] * amp[1][c];
        return;
    }
    rv_complex ub[2][2];
    for (int r = 0; r < 2; r++)
        for (int c = 0; c < 2; c++) ub[r][c] = w->g[j][r][0] * u[0][c] + w->g[j][r][1] * u[1][c];
    const layer_state *s = &w->ls[j];
    rv_complex amp[4][2], Sd[4][2], Su[4][2];
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 2; c++)
            amp[r][c] = w->dinv[j][r][0] * u[0][c] + w->dinv[j][r][1] * u[1][c] +
                        w->dinv[j][r][2] * ub[0][c] + w->dinv[j][r][3] * ub[1][c];
    psv_down(s, zeta, Sd);
    psv_down(s, s->h - zeta, Su);
    for (int r = 0; r < 4; r++)
        for (int c = 0; c < 2; c++)
            st[r][c] = Sd[r][0] * amp[0][c] + Sd[r][1] * amp[1][c] +
                       mirror[r] * (Su[r][0] * amp[2][c] + Su[r][1] * amp[3][c]);
}

/* SH displacement and τ_zx at depth z for the surface displacement u0. */
static void sh_state_at(const rv_ground *g, rv_ground_work *w, rv_complex k, double omega,
                        int undamped, double z, rv_complex u0, rv_complex *u_out,
                        rv_complex *tau_out)
{
    double zeta;
    size_t j = locate(g, z, &zeta);
    if (j == g->n && g->base_type == RV_BASE_RIGID) {
        *u_out = 0;
        *tau_out = 0;
        if (zeta > 0 || g->n == 0) return; /* inside the rigid base nothing moves */
        /* at the base itself: the bottom of the last layer, for its stress */
        j = g->n - 1;
        zeta = g->mat[j].thickness;
    }
    rv_complex u = u0;
    for (size_t i = 0; i < j && i < g->n; i++) u *= w->gsh[i];
    if (j == g->n) {
        sh_state s;
        sh_setup(&g->mat[g->n], &g->consts[g->n], k, omega, undamped, &s);
        rv_complex e = cexp(-s.a2 * zeta);
        *u_out = u * e;
        *tau_out = -s.mu * s.a2 * u * e;
        return;
    }
    sh_state s;
    sh_setup(&g->mat[j], &g->consts[j], k, omega, undamped, &s);
    rv_complex ub = u * w->gsh[j];
    rv_complex E = cexp(-s.a2 * s.h);
    rv_complex one_m_e2 = 2.0 * s.a2 * s.h * phi1(-2.0 * s.a2 * s.h);
    rv_complex c1 = (u - E * ub) / one_m_e2, c2 = (ub - E * u) / one_m_e2;
    rv_complex ed = cexp(-s.a2 * zeta), eu = cexp(-s.a2 * (s.h - zeta));
    *u_out = c1 * ed + c2 * eu;
    *tau_out = s.mu * s.a2 * (-c1 * ed + c2 * eu);
}

/* ---- public evaluation ----------------------------------------------------------- */

static void material_at(const rv_ground *g, double z, rv_complex *lam, rv_complex *mu, double omega)
{
    double zeta;
    size_t j = locate(g, z, &zeta);
    if (j == g->n && g->base_type == RV_BASE_RIGID) j = g->n - 1;
    const rv_layer *L = &g->mat[j];
    rv_complex fac = modulus_factor(L, &g->consts[j], omega, 0);
    *lam = lame_lambda(L) * fac;
    *mu = shear_modulus(L) * fac;
}

static rv_status eval_at(const rv_ground *g, rv_ground_work *w, rv_complex k, double omega, double z,
                         unsigned parts, rv_ground_radial *out)
{
    int stress = (parts & RV_GROUND_STRESS) != 0;
    rv_complex lam = 0, mu = 0;
    if (stress) material_at(g, z, &lam, &mu, omega);
    if (parts & RV_GROUND_PSV) {
        if (psv_solve(g, w, k, omega, 0) != 0) return RV_ESINGULAR;
        rv_complex f[2][2], det;
        inv2(w->ksurf, f, &det);
        if (det == 0) return RV_ESINGULAR;
        rv_complex st[4][2];
        if (z == 0 && !stress) {
            for (int r = 0; r < 2; r++)
                for (int c = 0; c < 2; c++) st[r][c] = f[r][c];
        } else {
            psv_state_at(g, w, z, f, st);
        }
        out->q22 = st[0][0];
        out->q32 = st[1][0];
        out->q23 = st[0][1];
        out->q33 = st[1][1];
        if (stress) {
            for (int c = 0; c < 2; c++) {
                rv_complex v = st[0][c], tzy = st[2][c], tzz = st[3][c];
                rv_complex dvdy = I * k * v;
                rv_complex dwdz = (tzz - lam * dvdy) / (lam + 2.0 * mu);
                rv_complex sxx = lam * (dvdy + dwdz), syy = sxx + 2.0 * mu * dvdy;
                if (c == 0) {
                    out->s_yz_2 = tzy;
                    out->s_zz_2 = tzz;
                    out->s_yy_2 = syy;
                    out->s_xx_2 = sxx;
                } else {
                    out->s_yz_3 = tzy;
                    out->s_zz_3 = tzz;
                    out->s_yy_3 = syy;
                    out->s_xx_3 = sxx;
                }
            }
        }
    }
    if (parts & RV_GROUND_SH) {
        rv_complex ks;
        sh_solve(g, w, k, omega, 0, &ks);
        if (ks == 0) return RV_ESINGULAR;
        rv_complex u0 = 1.0 / ks, u, tau;
        if (z == 0 && !stress) {
            u = u0;
            tau = -1.0;
        } else {
            sh_state_at(g, w, k, omega, 0, z, u0, &u, &tau);
        }
        out->q11 = u;
        if (stress) {
            out->s_xz_1 = tau;
            out->s_xy_1 = mu * I * k * u;
        }
    }
    return RV_OK;
}

rv_status rv_ground_eval(const rv_ground *g, rv_ground_work *w, double rho, double omega, double z,
                         unsigned parts, rv_ground_radial *out)
{
    if (!g || !w || !out || w->n != g->n) return RV_EINVAL;
    if (!isfinite(rho) || !isfinite(omega) || !isfinite(z) || rho < 0 || z < 0) return RV_EINVAL;
    if (rho == 0 && omega == 0) return RV_ESINGULAR;
    return eval_at(g, w, rho, omega, z, parts, out);
}

rv_status rv_ground_eval_complex(const rv_ground *g, rv_ground_work *w, rv_complex rho2, double omega,
                                 double z, unsigned parts, rv_ground_radial *out)
{
    if (!g || !w || !out || w->n != g->n) return RV_EINVAL;
    if (!isfinite(creal(rho2)) || !isfinite(cimag(rho2)) || !isfinite(omega) || !isfinite(z) || z < 0)
        return RV_EINVAL;
    if (rho2 == 0 && omega == 0) return RV_ESINGULAR;
    /* q11, q22, q33 are even in ρ and q23, q32 odd: any root of ρ² serves, the
     * principal one keeps Re ρ ≥ 0 like the real case. */
    return eval_at(g, w, csqrt(rho2), omega, z, parts, out);
}

rv_status rv_ground_eval_n(const rv_ground *g, rv_ground_work *w, size_t n, const double *rho,
                           double omega, double z, unsigned parts, rv_ground_radial *out)
{
    if (n > 0 && (!rho || !out)) return RV_EINVAL;
    for (size_t i = 0; i < n; i++) {
        rv_status s = rv_ground_eval(g, w, rho[i], omega, z, parts, &out[i]);
        if (s != RV_OK) return s;
    }
    return RV_OK;
}

void rv_ground_rotate(const rv_ground_radial *r, double beta, double gamma, rv_complex q[3][3])
{
    double rho = hypot(beta, gamma);
    double c = rho > 0 ? beta / rho : 0.0, s = rho > 0 ? gamma / rho : 1.0;
    q[2][2] = r->q33;
    q[0][2] = r->q23 * c;
    q[1][2] = r->q23 * s;
    q[2][0] = r->q32 * c;
    q[2][1] = r->q32 * s;
    q[0][0] = r->q11 * s * s + r->q22 * c * c;
    q[1][1] = r->q11 * c * c + r->q22 * s * s;
    q[0][1] = q[1][0] = (r->q22 - r->q11) * s * c;
}

/* ---- dispersion support ------------------------------------------------------------ */

/* sinh(x)/x for complex x, with a series near 0. */
static rv_complex shc(rv_complex x)
{
    if (cabs(x) < 0.1) {
        rv_complex x2 = x * x;
        return 1.0 + x2 / 6.0 * (1.0 + x2 / 20.0 * (1.0 + x2 / 42.0 * (1.0 + x2 / 72.0)));
    }
    return csinh(x) / x;
}

/* The clamped-layer P-SV determinant of Kausel & Roësset,
 *   D = 2(1 - C_p C_s) + (k²/(α₁α₂) + α₁α₂/k²) S_p S_s,
 * times the positive factor e^{-(Re α₁ + Re α₂)h}. It is real for real k in
 * the undamped case and vanishes where the layer with both faces fixed
 * resonates — exactly where the layer stiffness (and so det K) has its poles.
 * Multiplying by it makes the dispersion function pole-free. */
static double psv_clamped_det(const layer_state *s)
{
    double h = s->h;
    rv_complex k = s->k;
    rv_complex a1 = s->a1, a2 = s->a2;
    double r1 = creal(a1) * h, r2 = creal(a2) * h;
    rv_complex ph1 = cexp(I * cimag(a1) * h), ph2 = cexp(I * cimag(a2) * h);
    rv_complex m1 = cexp(-a1 * h - r1), m2 = cexp(-a2 * h - r2);
    rv_complex c1 = 0.5 * (ph1 + m1), c2 = 0.5 * (ph2 + m2);
    rv_complex s1 = 0.5 * (ph1 - m1), s2 = 0.5 * (ph2 - m2);
    rv_complex s1_a = h * shc(a1 * h) * exp(-r1), s2_a = h * shc(a2 * h) * exp(-r2);
    double nrm = exp(-r1 - r2);
    rv_complex d = 2.0 * (nrm - c1 * c2) + k * k * s1_a * s2_a + a1 * s1 * a2 * s2 / (k * k);
    return creal(d);
}

static double sh_clamped_det(const sh_state *s)
{
    double r = creal(s->a2) * s->h;
    return creal(s->h * shc(s->a2 * s->h)) * exp(-r);
}

rv_status rv_ground_dispersion_function(const rv_ground *g, rv_ground_work *w, unsigned type,
                                        double k, double omega, double *value)
{
    if (!g || !w || !value || !(k > 0) || !(omega > 0) || !isfinite(k) || !isfinite(omega))
        return RV_EINVAL;
    if (type == RV_GROUND_PSV) {
        if (psv_solve(g, w, k, omega, 1) != 0) {
            *value = 0;
            return RV_OK;
        }
        double sc = cabs(w->ls[0].mu) * k;
        rv_complex dsurf = (w->ksurf[0][0] * w->ksurf[1][1] - w->ksurf[0][1] * w->ksurf[1][0]) /
                           (sc * sc);
        double v = creal(dsurf * w->psv_det_pivots);
        for (size_t j = 0; j < g->n; j++) v *= psv_clamped_det(&w->ls[j]);
        *value = v;
        return RV_OK;
    }
    if (type == RV_GROUND_SH) {
        rv_complex ks;
        sh_solve(g, w, k, omega, 1, &ks);
        double sc = shear_modulus(&g->mat[0]) * k;
        double v = creal(ks / sc * w->sh_det_pivots);
        for (size_t j = 0; j < g->n; j++) {
            sh_state s;
            sh_setup(&g->mat[j], &g->consts[j], k, omega, 1, &s);
            v *= sh_clamped_det(&s) / s.h;
        }
        *value = v;
        return RV_OK;
    }
    return RV_EINVAL;
}

rv_status rv_ground_mode_shape(const rv_ground *g, rv_ground_work *w, unsigned type, double k,
                               double omega, size_t n, const double *z, rv_complex *u)
{
    if (!g || !w || (n > 0 && (!z || !u)) || !(k > 0) || !(omega > 0)) return RV_EINVAL;
    for (size_t i = 0; i < n; i++)
        if (!isfinite(z[i]) || z[i] < 0) return RV_EINVAL;
    double maxmod = 0;
    if (type == RV_GROUND_PSV) {
        if (psv_solve(g, w, k, omega, 1) != 0) return RV_ESINGULAR;
        /* Null vector of the (numerically) singular 2×2 surface stiffness. */
        rv_complex a = w->ksurf[0][0], b = w->ksurf[0][1], c = w->ksurf[1][0], d = w->ksurf[1][1];
        rv_complex nv0, nv1;
        if (cabs(a) + cabs(b) >= cabs(c) + cabs(d)) {
            nv0 = -b;
            nv1 = a;
        } else {
            nv0 = d;
            nv1 = -c;
        }
        rv_complex u0[2][2] = {{nv0, 0}, {nv1, 0}};
        for (size_t i = 0; i < n; i++) {
            rv_complex st[4][2];
            psv_state_at(g, w, z[i], u0, st);
            u[2 * i] = st[0][0];
            u[2 * i + 1] = st[1][0];
            maxmod = fmax(maxmod, fmax(cabs(st[0][0]), cabs(st[1][0])));
        }
        if (maxmod > 0)
            for (size_t i = 0; i < 2 * n; i++) u[i] /= maxmod;
        return RV_OK;
    }
    if (type == RV_GROUND_SH) {
        rv_complex ks;
        sh_solve(g, w, k, omega, 1, &ks);
        for (size_t i = 0; i < n; i++) {
            rv_complex tau;
            sh_state_at(g, w, k, omega, 1, z[i], 1.0, &u[i], &tau);
            maxmod = fmax(maxmod, cabs(u[i]));
        }
        if (maxmod > 0)
            for (size_t i = 0; i < n; i++) u[i] /= maxmod;
        return RV_OK;
    }
    return RV_EINVAL;
}
