/*
 * rv_qtable.h — the ground's surface flexibility Q33(ρ, ω) tabulated once
 * and interpolated, for the integrals that need it at many (ρ, ω): H(β, ω)
 * takes Q33 along ρ = √(β² + γ²) at fixed ω, and a site's H table needs that
 * at ~10⁵ (β, ω). For a horizontally layered ground Q33 depends on ρ and ω
 * only, so one table serves every β, every γ node and every table point.
 *
 * Why this grid. Q33's features — the poles of the modes and the branch
 * points of the half-space — lie at phase speeds ω/ρ that change slowly
 * along them, with relative widths ≈ η/2 (η the loss factor). So the table is
 * uniform in ψ = log(ω/(c_ref ρ)) (across the features: their width in ψ is
 * η/2 whatever the phase speed) and in u = log ρ_e, ρ_e = √(ρ² + (ω/c_ref)²)
 * (along them), with spacings a fraction of the smallest loss factor.
 * Values are stored as Q33·ρ_e (which removes the 1/ρ decay) and interpolated
 * by tensor-product 4-point Lagrange cubics. ω > 0 is tabulated;
 * Q33(ρ, −ω) = conj Q33(ρ, ω).
 *
 * Outside the grid rv_qtable_eval says so, and the caller evaluates Q33
 * directly (rv_ground_eval): near ρ = 0 at finite ω, and far below the
 * slowest wave speed (the quasi-static corner).
 *
 * The table owns its data and is immutable after building: threads may share it.
 */
#ifndef RV_QTABLE_H
#define RV_QTABLE_H

#include "rv_ground.h"

typedef struct {
    double rho_e_min, rho_e_max; /* rad/m, 0 < min < max */
    double c_ref;                /* m/s */
    double psi_min, psi_max;     /* log(ω/(c_ref ρ)) */
    size_t n_u, n_psi;           /* ≥ 4 each */
} rv_qtable_grid;

typedef struct rv_qtable rv_qtable;

/* The grid the physics asks for, for ρ_e in [rho_e_min, rho_e_max]: c_ref
 * the slowest shear speed; ψ from 1 % of the slowest Rayleigh speed (Q33 is
 * within 1e-4 of its static limit below, and H's integrand takes it directly
 * there) to 10 times the fastest compression speed (ρ below a tenth of
 * every wavenumber: again directly); spacings η_min/20 in ψ and u.
 * RV_ERANGE for an almost undamped ground (η_min < 0.01). */
rv_status rv_qtable_grid_choose(const rv_ground *ground, double rho_e_min, double rho_e_max,
                                rv_qtable_grid *out);

/* A table along one frequency ω ≠ 0, for the jobs that ask Q33 at many ρ but
 * one ω at a time (a receptance: H and G at every β of its integral): Q33 on
 * ρ from ω/(10 c_p,max) (the plane's ψ_max) to rho_max, uniform in log ρ at
 * η_min/160 — an eighth of the plane's ψ spacing (at fixed ω ψ is −log ρ +
 * const), for G far from the track (qtable.c) — interpolated by the same
 * cubics, now in one variable. rv_qtable_eval
 * answers RV_ERANGE at any other |ω|. Its grid reads n_psi = 1, the ρ range
 * in rho_e_min/rho_e_max and ω in c_ref. RV_ERANGE as the plane's. */
rv_status rv_qtable_build_line(const rv_ground *ground, double omega, double rho_max, rv_qtable **out);

/* Builds the table with n_threads threads (≥ 1). */
rv_status rv_qtable_build(const rv_ground *ground, const rv_qtable_grid *grid, size_t n_threads,
                          rv_qtable **out);
void rv_qtable_destroy(rv_qtable *table);

/* Q33 at the surface at (ρ ≥ 0, ω ≠ 0). RV_ERANGE outside the grid (*q33
 * untouched). */
rv_status rv_qtable_eval(const rv_qtable *table, double rho, double omega, rv_complex *q33);

const rv_qtable_grid *rv_qtable_grid_of(const rv_qtable *table);

#endif
