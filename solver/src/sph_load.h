/* External loads of an exact case on the SPH model: the body force V_a b(X_a, t) per
 * particle and the traction P(F*) N as consistent nodal forces (each free-edge particle's share of
 * the edge length, the trapezoid rule of the volumes), their work W_ext, and the errors of the
 * particle fields against the exact solution. */
#ifndef SPH_LOAD_H
#define SPH_LOAD_H

#include "sph_case.h"
#include "sph_exact.h"
#include "sph_model.h"

typedef struct sph_load {
  sph_exact *exact;
  int modes;
  double *sp;       /* spatial data of u* per body particle, SPH_EXACT_NSPACE * modes each */
  int n_edge;       /* traction entries: a particle on a free edge (a corner has two) */
  int *edge_p;      /* its particle */
  double *edge_nl;  /* outward normal times the length share, 2 each */
} sph_load;

/* The loads of c on m (c->exact_modes > 0); checks that u* vanishes at the fixed particles. */
sph_load *sph_load_alloc(const sph_case *c, const sph_model *m);
void sph_load_free(sph_load *l);

/* u(0), v(0) from u* into the state y (fixed particles keep 0). */
void sph_load_init_state(const sph_load *l, const sph_model *m, double *y);

/* Adds f_ext / m_a to the accelerations in dydt (state layout of sph_model) at time t;
 * returns the power sum_a f_ext,a . v_a in *power. SPH_EINVAL (with particle) if P(F*) fails. */
int sph_load_apply(const sph_load *l, const sph_model *m, double t, const double *v, double *dydt, double *power);

/* Errors of the particle fields at time t, m->F being that of y (after sph_model_diagnose):
 * err = {eu_l2, eu_max, ev_l2, ev_max, es_l2, es_max, nu_l2, nu_max, nv_l2, nv_max, ns_l2, ns_max},
 * l2 = sqrt(sum_a V_a |e_a|^2), max over body particles, stress in the Frobenius norm (xx, yy, zz,
 * xy twice), n* the same norms of the exact fields. */
#define SPH_LOAD_NERR 12
void sph_load_errors(const sph_load *l, const sph_model *m, const double *y, double t, double err[SPH_LOAD_NERR]);

#endif
