/*
 * qtable.c — Q33(ρ, ω) at the surface on a (log ρ_e, log(ω/(c_ref ρ))) grid,
 * interpolated by 4×4 Lagrange cubics (rv_qtable.h).
 */
#include "rv_qtable.h"

#include "../numeric/rv_interp.h"

#include <math.h>
#include <pthread.h>
#include <stdlib.h>

struct rv_qtable {
    rv_qtable_grid grid;
    double u0, du, dpsi;
    double line_omega; /* > 0: a line at this |ω|, u = log ρ (rv_qtable_build_line); 0: the plane */
    double line_k;     /* the line's |ω|/c_ref: its values are Q33·√(ρ² + line_k²) */
    rv_complex *v;     /* [u][ψ]: Q33·ρ_e */
};

rv_status rv_qtable_grid_choose(const rv_ground *g, double rho_e_min, double rho_e_max, rv_qtable_grid *out)
{
    if (!g || !out || !(rho_e_min > 0) || !(rho_e_max > rho_e_min) || !isfinite(rho_e_max))
        return RV_EINVAL;
    double eta = INFINITY, cs_min = INFINITY, cr_min = INFINITY, cp_max = 0;
    size_t n = rv_ground_layer_count(g);
    for (size_t j = 0; j <= n; j++) {
        const rv_layer *L = rv_ground_layer(g, j);
        if (!L) continue;
        eta = fmin(eta, L->loss_factor);
        cs_min = fmin(cs_min, rv_layer_shear_speed(L));
        cr_min = fmin(cr_min, rv_layer_rayleigh_speed(L));
        cp_max = fmax(cp_max, rv_layer_compression_speed(L));
    }
    if (!(eta >= 0.01)) return RV_ERANGE;
    out->rho_e_min = rho_e_min;
    out->rho_e_max = rho_e_max;
    out->c_ref = cs_min;
    /* Measured on the softer ground and Ledsgård, H from this table against
     * H direct on 1500 points of a site's H table grid: spacings η/20 in
     * both, worst 3.8e-5, mean 9e-7; η/10 along u, worst 3.8e-4 (a mode's
     * phase speed changes fast with frequency near its cut-on, so the
     * features are not quite lines of constant ψ); η/10 in both, 5e-4. */
    out->psi_min = log(1e-2 * cr_min / cs_min);
    out->psi_max = log(10 * cp_max / cs_min);
    out->n_psi = (size_t)ceil((out->psi_max - out->psi_min) / (eta / 20)) + 1;
    out->n_u = (size_t)ceil(log(rho_e_max / rho_e_min) / (eta / 20)) + 1;
    return RV_OK;
}

static int grid_ok(const rv_qtable_grid *gr)
{
    return gr && gr->rho_e_min > 0 && gr->rho_e_max > gr->rho_e_min && isfinite(gr->rho_e_max) && gr->c_ref > 0 &&
           gr->psi_max > gr->psi_min && isfinite(gr->psi_min) && isfinite(gr->psi_max) && gr->n_u >= 4 &&
           gr->n_psi >= 4 && gr->n_u <= 100000 && gr->n_psi <= 100000;
}

typedef struct {
    const rv_ground *g;
    rv_qtable *t;
    size_t next_row;
    pthread_mutex_t lock;
    rv_status status;
} build_ctx;

static void *build_worker(void *arg)
{
    build_ctx *bc = arg;
    rv_qtable *t = bc->t;
    const rv_qtable_grid *gr = &t->grid;
    rv_ground_work *w = NULL;
    rv_status st = rv_ground_work_create(bc->g, &w);
    for (;;) {
        pthread_mutex_lock(&bc->lock);
        if (st != RV_OK && bc->status == RV_OK) bc->status = st;
        size_t row = bc->next_row++;
        int stop = bc->status != RV_OK || row >= gr->n_u;
        pthread_mutex_unlock(&bc->lock);
        if (stop) break;
        double rho_e = exp(t->u0 + (double)row * t->du);
        for (size_t j = 0; j < gr->n_psi && st == RV_OK; j++) {
            double tp = exp(gr->psi_min + (double)j * t->dpsi), rho = rho_e / sqrt(1 + tp * tp);
            rv_ground_radial r;
            st = rv_ground_eval(bc->g, w, rho, gr->c_ref * tp * rho, 0, RV_GROUND_PSV, &r);
            t->v[row * gr->n_psi + j] = r.q33 * rho_e;
        }
    }
    rv_ground_work_destroy(w);
    return NULL;
}

rv_status rv_qtable_build(const rv_ground *g, const rv_qtable_grid *gr, size_t n_threads, rv_qtable **out)
{
    if (!g || !out || !grid_ok(gr) || n_threads < 1) return RV_EINVAL;
    rv_qtable *t = calloc(1, sizeof *t);
    if (!t) return RV_ENOMEM;
    t->grid = *gr;
    t->u0 = log(gr->rho_e_min);
    t->du = (log(gr->rho_e_max) - t->u0) / (double)(gr->n_u - 1);
    t->dpsi = (gr->psi_max - gr->psi_min) / (double)(gr->n_psi - 1);
    t->v = malloc(gr->n_u * gr->n_psi * sizeof *t->v);
    if (!t->v) {
        free(t);
        return RV_ENOMEM;
    }
    build_ctx bc = {g, t, 0, PTHREAD_MUTEX_INITIALIZER, RV_OK};
    if (n_threads > 64) n_threads = 64;
    pthread_t th[64];
    size_t started = 0;
    for (size_t i = 1; i < n_threads; i++)
        if (pthread_create(&th[started], NULL, build_worker, &bc) == 0) started++;
    build_worker(&bc);
    for (size_t i = 0; i < started; i++) pthread_join(th[i], NULL);
    pthread_mutex_destroy(&bc.lock);
    if (bc.status != RV_OK) {
        rv_qtable_destroy(t);
        return bc.status;
    }
    *out = t;
    return RV_OK;
}

rv_status rv_qtable_build_line(const rv_ground *g, double omega, double rho_max, rv_qtable **out)
{
    if (!g || !out || !isfinite(omega) || omega == 0 || !isfinite(rho_max)) return RV_EINVAL;
    rv_qtable_grid plane;
    rv_status st = rv_qtable_grid_choose(g, 1, 2, &plane);
    if (st != RV_OK) return st;
    double aw = fabs(omega), rho_min = aw / (plane.c_ref * exp(plane.psi_max));
    rho_max = fmax(rho_max, 4 * rho_min);
    /* an eighth of the plane's spacing: G at a receiver away from the track
     * is a cancelling integral of Q33 (a thousandfold at 20 m and 100 Hz),
     * and the cubic's error falls as the spacing⁴ — Ledsgård's receptance at
     * 10 m moved by 2.4e-4 with η/20, 1.6e-5 with η/40, 1e-6 with η/80
     * against the direct route; the Mk3 pass-by's profile at 20 m, 108 Hz
     * still chased the η/80 line's error to its node budget, at η/160 not.
     * A line is 8–40 k evaluations of the ground, a few ms */
    double dpsi = (plane.psi_max - plane.psi_min) / (double)(plane.n_psi - 1) / 8;
    size_t n = (size_t)ceil(log(rho_max / rho_min) / dpsi) + 1;
    if (n < 4) n = 4;
    if (n > 1000000) return RV_ERANGE;
    rv_qtable *t = calloc(1, sizeof *t);
    if (!t) return RV_ENOMEM;
    t->grid = (rv_qtable_grid){rho_min, rho_max, aw, 0, 0, n, 1};
    t->line_omega = aw;
    t->u0 = log(rho_min);
    t->du = log(rho_max / rho_min) / (double)(n - 1);
    t->v = malloc(n * sizeof *t->v);
    rv_ground_work *w = NULL;
    st = t->v ? rv_ground_work_create(g, &w) : RV_ENOMEM;
    double k = aw / plane.c_ref;
    for (size_t i = 0; i < n && st == RV_OK; i++) {
        double rho = exp(t->u0 + (double)i * t->du);
        rv_ground_radial r;
        st = rv_ground_eval(g, w, rho, aw, 0, RV_GROUND_PSV, &r);
        t->v[i] = r.q33 * sqrt(rho * rho + k * k);
    }
    rv_ground_work_destroy(w);
    if (st != RV_OK) {
        rv_qtable_destroy(t);
        return st;
    }
    t->line_k = k;
    *out = t;
    return RV_OK;
}

void rv_qtable_destroy(rv_qtable *t)
{
    if (!t) return;
    free(t->v);
    free(t);
}

const rv_qtable_grid *rv_qtable_grid_of(const rv_qtable *t) { return t ? &t->grid : NULL; }

rv_status rv_qtable_eval(const rv_qtable *t, double rho, double omega, rv_complex *q33)
{
    if (!t || !q33 || !(rho > 0) || omega == 0 || !isfinite(rho) || !isfinite(omega)) return RV_ERANGE;
    const rv_qtable_grid *gr = &t->grid;
    if (t->line_omega > 0) {
        if (fabs(omega) != t->line_omega) return RV_ERANGE;
        double su = (log(rho) - t->u0) / t->du;
        if (!(su >= 1 && su < (double)gr->n_u - 2)) return RV_ERANGE;
        size_t iu = (size_t)su;
        double wu[4];
        rv_lagrange4_weights(su - (double)iu + 1, wu);
        const rv_complex *v = t->v + (iu - 1);
        rv_complex acc = (wu[0] * v[0] + wu[1] * v[1] + wu[2] * v[2] + wu[3] * v[3]) /
                         sqrt(rho * rho + t->line_k * t->line_k);
        *q33 = omega > 0 ? acc : conj(acc);
        return RV_OK;
    }
    double aw = fabs(omega), k = aw / gr->c_ref, rho_e2 = rho * rho + k * k;
    double su = (0.5 * log(rho_e2) - t->u0) / t->du, sp = (log(k / rho) - gr->psi_min) / t->dpsi;
    if (!(su >= 1 && su < (double)gr->n_u - 2 && sp >= 1 && sp < (double)gr->n_psi - 2)) return RV_ERANGE;
    size_t iu = (size_t)su, jp = (size_t)sp;
    double wu[4], wp[4];
    /* the stencil starts one node below: positions 1 ≤ x < 2 */
    rv_lagrange4_weights(su - (double)iu + 1, wu);
    rv_lagrange4_weights(sp - (double)jp + 1, wp);
    rv_complex acc = 0;
    const rv_complex *row = t->v + (iu - 1) * gr->n_psi + (jp - 1);
    for (int a = 0; a < 4; a++, row += gr->n_psi) {
        rv_complex s = wp[0] * row[0] + wp[1] * row[1] + wp[2] * row[2] + wp[3] * row[3];
        acc += wu[a] * s;
    }
    acc /= sqrt(rho_e2);
    *q33 = omega > 0 ? acc : conj(acc);
    return RV_OK;
}
