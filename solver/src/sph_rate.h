/* The rate form of the deformation gradient (eq. 9) and the current-configuration force:
 * L_a = sum_b V_b (v_b - v_a) (x) grad W~_b(x_a) with the corrected kernel rebuilt at the current
 * positions and volumes V_b = J_b V_b^0 at every right-hand side, neighbours from a Verlet list
 * rebuilt when a particle has moved more than half the skin, F <- exp(dt L) F in every Euler
 * substep, and f the adjoint of the current gradient applied to sigma (SPEC section 2).
 * State y = [u (2 nb), v (2 nb), F (4 nb), W_hg]. */
#ifndef SPH_RATE_H
#define SPH_RATE_H

#include "sph_model.h"

int sph_rate_alloc(sph_model *m, double skin);
void sph_rate_free(sph_model *m);
int sph_rate_rhs(sph_model *m, const double *y, double *dydt);
/* The Euler substep: u, v, W_hg forward, F <- exp(dt L) F with L of the last right-hand side. */
void sph_rate_euler(double dt, const double *y, const double *k, double *out, void *params);

#endif
