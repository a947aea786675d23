/*
 * rv_moving.h — the track–ground system under loads: stationary receptances
 * (c = 0), fields seen from a moving load, and speed sweeps (MODEL.md §5,
 * thesis ch. 5–6).
 *
 * A system couples a track (rv_track.h) to its foundation; on a ground, the
 * coupling (rv_coupling.h) supplies H(β, ω) and G(β, y, z, ω). At wavenumber
 * β a unit load e^{iΩt} moving at speed c sees the frequency ω = Ω − βc
 * (thesis eq 2.59), so every moving-load quantity is a stationary one
 * evaluated there.
 *
 * Moving frame. w(r) = (1/2π)∫ w̃(β) e^{iβr} dβ, r the distance ahead of the
 * load, by FFT on β_n = nΔβ (N points, period 2π/Δβ in r). For a constant
 * load (Ω = 0) on a ground, w̃ has an integrable logarithmic singularity at
 * β = 0 (the 2-D static line load), and wherever ω = Ω − βc = 0 with c > 0 the
 * hysteretic damping's sgn ω jumps: both give fields that fall only like
 * 1/|r|, whose periodic images a plain FFT would keep to O(Δβ). A smooth
 * window around that point is integrated by quadrature instead and the FFT
 * takes the rest (moving.c). The field is real for Ω = 0 and only β ≥ 0 is
 * computed.
 *
 * A system holds workspaces and an FFT plan: one per thread. The track and
 * the coupling are borrowed and must outlive it.
 */
#ifndef RV_MOVING_H
#define RV_MOVING_H

#include "rv_coupling.h"
#include "rv_htable.h"
#include "rv_track.h"

typedef struct rv_system rv_system;

/* coupling may be NULL unless the track's foundation is RV_FOUNDATION_GROUND. */
rv_status rv_system_create(const rv_track *track, rv_coupling *coupling, rv_system **out);
void rv_system_destroy(rv_system *sys);

/* A store for G on the points of a fixed-point spectrum (the front ends
 * provide one backed by the table cache, rv_tables.h). lookup fills G_w and
 * its error estimates for n (β, ω) pairs at receiver (y, z) and returns RV_OK,
 * or RV_ERANGE when it does not have them; store keeps what was computed (its
 * failures are not the computation's: they are ignored). */
typedef struct {
    void *user;
    rv_status (*lookup)(void *user, double y, double z, size_t n, const double *beta,
                        const double *omega, rv_complex *G, double *err);
    rv_status (*store)(void *user, double y, double z, size_t n, const double *beta,
                       const double *omega, const rv_complex *G, const double *err);
} rv_table_store;

/* Attaches a G store (copied; NULL detaches) used by rv_fixed_point_spectra. */
rv_status rv_system_use_store(rv_system *sys, const rv_table_store *store);

/* Attaches a table of H (borrowed; NULL detaches): from then on H is read
 * from it wherever (β, ω) lies inside, and computed directly elsewhere. The
 * table must be of the coupling's ground and contact width. */
rv_status rv_system_use_table(rv_system *sys, const rv_htable *table);

/* The chain's response at one (β, ω) for a unit load on the rail, H included. */
rv_status rv_system_transformed(rv_system *sys, double beta, double omega, rv_track_response *out);

/* The vertical ground displacement at the receiver (y, z) (z ≥ 0; on a ground
 * only) for a unit load on the rail at (β, ω): F̃₃·G_w, or the bottom node
 * under the centre line (y = z = 0). */
rv_status rv_system_ground_transformed(rv_system *sys, double beta, double omega, double y,
                                       double z, rv_complex *w);

/* 1: receptances by the route of core 0.1.4, every integral's H afresh from
 * the coupling (no table of Q33 along ω, none shared between the integrals)
 * and the receivers' β range not cut where their field is evanescent — the
 * reference tests and benches check and race the default against (with the
 * coupling's opts.h_real_axis for H and G's legs). 0: the default. */
rv_status rv_system_use_reference_route(rv_system *sys, int on);

/* Stationary receptances at frequency f (Hz, > 0): rail displacement at the
 * load per unit force (m/N) and the vertical ground displacement at the
 * receivers (y[i], z[i]) (x = 0, the section of the load). ground may be NULL
 * when n_receivers is 0. *err_est (may be NULL): the summed quadrature error
 * estimates, relative to |rail|. On a ground the γ integrals take Q33 from
 * a table along f (rv_qtable_build_line; spacing η/160, so that a far
 * receiver's cancelling integrand keeps 1e-6), the integrals share H at
 * their common β nodes, H comes from the site's table where it has one
 * (rv_system_use_table), and each receiver's β range ends where its field is
 * evanescent below 1e-12 of the field under the strip
 * (rv_coupling_evanescent_beta). */
rv_status rv_system_receptance(rv_system *sys, double f, size_t n_receivers, const double *y,
                               const double *z, rv_complex *rail, rv_complex *ground,
                               double *err_est);

/* Grid of a moving-frame FFT: n a power of two (≥ 64), dbeta > 0 (rad/m). */
typedef struct {
    size_t n;
    double dbeta;
} rv_moving_grid;

/* A grid chosen from the physics for a load of frequency Omega (rad/s) at speed
 * c: β_max resolves the track's free-wave and the ground's wavenumbers, and
 * the period 2π/Δβ covers the decay of the most lightly damped wave seen. */
rv_status rv_moving_grid_choose(const rv_system *sys, double Omega, double c, rv_moving_grid *out);

/* Field of a unit load e^{iΩt} moving at speed c ≥ 0, at r = r[i] (m, the
 * distance ahead of the load, ascending over (-π/Δβ, π/Δβ]), for every chain
 * node and F₃: node[j][i] = w_j(r_i), f3[i]. For c = 0 and Ω > 0 it is the
 * stationary harmonic response along the track. */
typedef struct {
    size_t n, n_nodes;
    double *r;
    rv_complex *node[RV_TRACK_MAX_NODES];
    rv_complex *f3;
    rv_complex *ground; /* vertical ground displacement at the receiver, or NULL */
    double y, z;        /* that receiver (rv_moving_field_compute_at) */
    /* Convergence estimates, each the largest over the components relative to
     * the component's peak: err_period the change within |r| ≤ period/4 when
     * every other sample is dropped (twice the Δβ: an upper bound for the
     * wrap-round of this grid), err_band the field of the samples with
     * |β| ≥ 3β_max/4 alone (1.4× the truncation error at β_max when the
     * spectrum falls like β⁻⁴, as a beam's does). */
    double err_period, err_band;
    /* The share of the rail's input-power spectrum, Σ_β |ω|·|Im w̃₀(β)|, that
     * has the wrong sign (sgn ω · Im w̃₀ > 0: the track returns energy to the
     * load at that β). 0 for a passive system; the centre-line contact makes
     * it positive where the ground's surface waves are shorter than the strip
     * (rv_coupling.h), and a field with it can carry waves that never decay. */
    double active_share;
} rv_moving_field;

rv_status rv_moving_field_compute(rv_system *sys, double Omega, double c, const rv_moving_grid *grid,
                                  rv_progress_fn progress, void *user, rv_moving_field **out);

/* The same, plus the vertical ground displacement along the line (y, z)
 * parallel to the track (thesis fig 8.10): F̃₃(β)·G_w(β, y, z, Ω − βc). */
rv_status rv_moving_field_compute_at(rv_system *sys, double Omega, double c,
                                     const rv_moving_grid *grid, double y, double z,
                                     rv_progress_fn progress, void *user, rv_moving_field **out);
void rv_moving_field_destroy(rv_moving_field *field);

/* The rail's displacement (node 0) under the same unit moving load at the nd
 * distances d[i] ahead of it: rv_moving_field_compute's field, interpolated
 * there by cubics in r (0 beyond the grid), with the window integral near
 * ω = 0 summed at the d[i] alone and no other component. For the
 * receptances between the wheels of a train, where the field at every r of
 * every component cost most of a warm pass-by. No estimates: a caller that
 * needs them computes the field. */
rv_status rv_moving_rail_at(rv_system *sys, double Omega, double c, const rv_moving_grid *grid,
                            size_t nd, const double *d, rv_complex *out);

/* rv_moving_field_compute_at (y NaN: no receiver) on *grid, then, while the
 * field's estimates exceed tol (relative to the peaks), again with the period
 * doubled (err_period) and β_max doubled (err_band), as long as the grid stays
 * within max_n points. *grid is the starting grid on entry and the one used on
 * return; the field's estimates tell whether tol was met (RV_OK either way). */
/* The tolerance chosen grids are refined to (relative to the peak: MODEL.md §9)
 * and how many times its points a chosen grid may grow to meet it. */
#define RV_MOVING_TOL    1e-3
#define RV_MOVING_GROWTH 8
/* An active_share above which a job warns. A passive system's is rounding;
 * the sweep's active ones are 1e-2 and more (docs/model.md, "The contact"). */
#define RV_ACTIVE_SHARE_WARN 1e-4

rv_status rv_moving_field_converge(rv_system *sys, double Omega, double c, double y, double z,
                                   double tol, size_t max_n, rv_progress_fn progress, void *user,
                                   rv_moving_grid *grid, rv_moving_field **out);

/* Maximum |displacement| of the rail and of the ground surface under the
 * track centre line (the bottom node) for a unit constant load at each speed,
 * and the speed of the largest ground maximum, refined between the sampled
 * speeds by golden-section search (thesis figs 6.16–6.22). grid NULL: chosen
 * per speed and refined until the field's estimates meet RV_MOVING_TOL
 * (rv_moving_field_converge, up to RV_MOVING_GROWTH× its points). */
typedef struct {
    double err_period, err_band, active_share; /* of the field at one speed (rv_moving_field) */
} rv_moving_estimates;

/* est (may be NULL): the n sampled speeds' field estimates. */
rv_status rv_moving_speed_sweep(rv_system *sys, size_t n, const double *speeds,
                                const rv_moving_grid *grid, double *max_rail, double *max_ground,
                                double *peak_speed, rv_moving_estimates *est,
                                rv_progress_fn progress, void *user);

/* ---- fixed-point spectra of moving axle loads (MODEL.md §5, thesis 5.55–5.59) ---- */

typedef struct {
    double position; /* a_l at t = 0 (m); the train moves towards +x */
    double load;     /* P_l (N) */
} rv_axle;

typedef struct {
    double y, z; /* m; x = 0 */
} rv_receiver;

/* Spectra S(f) = ∫ s(t) e^{-i2πft} dt (m·s, i.e. m/Hz) at a fixed point x = 0
 * of the displacement due to axle loads P_l e^{iΩt} moving at c > 0:
 *   S(y, z, f) = (1/c) · G(β, y, z, 2πf) · F̃₃⁰(β, 2πf) · L(β),  β = (Ω − 2πf)/c,
 * with the load spectrum L(β) = Σ_l P_l e^{-iβa_l}; |S| does not depend on x.
 * Velocity is i2πf·S, acceleration −(2πf)²·S. */
typedef struct {
    size_t nf, nr;
    double *frequency;          /* nf, Hz */
    rv_complex *load_spectrum;  /* nf: L(β(f)) in N */
    rv_complex *rail;           /* nf: rail displacement spectrum */
    rv_complex *ground;         /* [(i·3 + comp)·nf + j]: receiver i, u/v/w, frequency j */
    double *error;              /* [i·nf + j]: absolute error estimate of the w spectrum */
} rv_spectra;

/* components: bit 0 u, 1 v, 2 w (w is always computed). Frequencies with
 * β = ω = 0 (f = 0 for a constant load: the integral of a quasi-static
 * displacement over time diverges logarithmically) are refused (RV_EINVAL). */
rv_status rv_fixed_point_spectra(rv_system *sys, double Omega, double c, size_t n_axles,
                                 const rv_axle *axles, size_t nf, const double *f, size_t nr,
                                 const rv_receiver *receivers, unsigned components,
                                 rv_progress_fn progress, void *user, rv_spectra **out);
void rv_spectra_destroy(rv_spectra *spectra);

/* L(β) = Σ P_l e^{-iβ a_l}. */
rv_complex rv_load_spectrum(size_t n_axles, const rv_axle *axles, double beta);

#endif
