/*
 * rv_rigid.h — the rigid-strip contact (RV_CONTACT_RIGID, rv_coupling.h) as
 * coupling.c uses it: internal to the track module, not part of the library's
 * interface (callers go through rv_coupling_H, rv_coupling_G and
 * rv_coupling_rigid_stress).
 *
 * The strip |y| ≤ b moves as a rigid body across its width; the contact
 * stress is unknown, piecewise constant on N sub-strips of half-width
 * h = b/N, and found by Galerkin (rigid.c explains the choice): with F the
 * Toeplitz matrix of the sub-strips' mutual flexibilities (rv_coupling_flex)
 * and q = F⁻¹·1 the sub-strip forces for a unit displacement, the coupling
 * function is H = 1/Σq and the forces per unit total force are p = H·q.
 *
 * An rv_rigid holds a coupling of half-width h (the sub-strips', strip mean),
 * the matrix and LAPACK workspaces, and the last (β, ω) it solved: one per
 * coupling, so one per thread.
 */
#ifndef RV_RIGID_H
#define RV_RIGID_H

#include "rv_coupling.h"

typedef struct rv_rigid rv_rigid;

/* n sub-strips over the half-width b; sub_opts are the sub-strips'
 * coupling's options (their contact is made the strip mean). */
rv_status rv_rigid_create(const rv_ground *ground, double b, size_t n, const rv_coupling_opts *sub_opts,
                          rv_rigid **out);
void rv_rigid_destroy(rv_rigid *r);
rv_status rv_rigid_use_qtable(rv_rigid *r, const rv_qtable *table);

/* Solves at (β, ω) unless that is the last point solved. */
rv_status rv_rigid_solve(rv_rigid *r, double beta, double omega);

/* The stress for a field at (β, ω): from the table (rv_rigid_use_htable)
 * where it reaches, else solved. rv_rigid_weight and rv_rigid_G_sum use it. */
rv_status rv_rigid_field_stress(rv_rigid *r, double beta, double omega);
/* The H table to take the field's stress from (NULL: none). */
rv_status rv_rigid_use_htable(rv_rigid *r, const struct rv_htable *table);

/* H = 1/(total force per unit displacement) at (β, ω); *err_est (may be
 * NULL) the flexibilities' quadrature error carried through the solve. */
rv_status rv_rigid_H(rv_rigid *r, double beta, double omega, rv_complex *H, double *err_est);

/* The field's stress's transform per unit total force at (complex) γ:
 * Σ_j p_j · sinc(γh) · cos(γ y_j), which is 1 at γ = 0 and stands where the
 * uniform stress has sinc(γb). The stress is symmetric in y, so the sum is
 * over cosines (of its symmetric part). */
rv_complex rv_rigid_weight(const rv_rigid *r, rv_complex gamma);

/* Component comp (1: u, 2: v, 3: w) of the field of the field's stress
 * at (y, z) as the sum of its sub-strips' uniform-stress fields. */
rv_status rv_rigid_G_sum(rv_rigid *r, int comp, double beta, double omega, double y, double z, rv_complex *G,
                         double *err_est);

/* The field's forces per unit total force (from y = −b up), N and h. */
const rv_complex *rv_rigid_field_forces(const rv_rigid *r, size_t *n, double *h);

/* The solved forces per unit total force (from y = −b up) and N. */
const rv_complex *rv_rigid_forces(const rv_rigid *r, size_t *n);

#endif
