/*
 * rv_interp.h — the 4-point Lagrange cubic on uniform nodes, the interpolation
 * the tables (rv_htable.h, rv_qtable.h) and the moving-frame field at chosen
 * distances (rv_moving.h) share. Inline: it sits on their hottest paths.
 */
#ifndef RV_INTERP_H
#define RV_INTERP_H

/* The weights w[0..3] of the nodes 0, 1, 2, 3 at position x (0 ≤ x ≤ 3 for
 * interpolation): f(x) ≈ Σ w[i] f(i). */
static inline void rv_lagrange4_weights(double x, double w[4])
{
    double a = x, b = x - 1, c = x - 2, d = x - 3;
    w[0] = -b * c * d / 6;
    w[1] = a * c * d / 2;
    w[2] = -a * b * d / 2;
    w[3] = a * b * c / 6;
}

#endif
