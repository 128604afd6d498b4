/* The referential form (SPEC section 2): F from u by the reference operator (eq. 8), the
 * internal force its adjoint (eq. 5) or the collocation form. */
#include <stdlib.h>

#include "sph_clock.h"
#include "sph_error.h"
#include "sph_force.h"
#include "sph_model.h"
#include "sph_pair.h"
#include "sph_parallel.h"

static int referential_alloc(sph_model *m)
{
  m->form_data = NULL;
  return SPH_OK;
}

static void referential_free(void *data) { (void)data; }

/* F_a = 1 + sum_b V_b (u_b - u_a) (x) grad W~_b(X_a)  (eq. 8) */
static void referential_deformation(sph_model *m, const double *u)
{
  const int nb = m->nb;
  const sph_operator *op = m->ref;
#pragma omp parallel for schedule(static) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++) {
    double G[4] = {0, 0, 0, 0};
    for (int e = op->start[a]; e < op->start[a + 1]; e++) {
      const int b = op->idx[e];
      sph_pair_gradient(u[2 * b], u[2 * b + 1], op->g[2 * e], op->g[2 * e + 1], G);
    }
    const double ua0 = u[2 * a], ua1 = u[2 * a + 1], s0 = op->S[2 * a], s1 = op->S[2 * a + 1];
    m->x[2 * a] = m->lat->X[2 * a] + ua0;
    m->x[2 * a + 1] = m->lat->X[2 * a + 1] + ua1;
    m->F[4 * a] = 1.0 + G[0] - ua0 * s0;
    m->F[4 * a + 1] = G[1] - ua0 * s1;
    m->F[4 * a + 2] = G[2] - ua1 * s0;
    m->F[4 * a + 3] = 1.0 + G[3] - ua1 * s1;
  }
}

static int referential_rhs(sph_model *m, const double *y, double *dydt)
{
  const int nb = m->nb;
  const double *u = y, *v = y + 2 * nb;
  double t0 = sph_clock();
  referential_deformation(m, u);
  double t1 = sph_clock();
  m->timers.F += t1 - t0;
  int rc = sph_model_stress(m, NULL, NULL);
  if (rc)
    return rc;
  double t2 = sph_clock();
  m->timers.stress += t2 - t1;
  const int mode = m->p.hourglass;
  if (mode == SPH_HG_PENALTY)
    sph_hourglass_penalty(m->hourglass, m->lat, m->ref, m->F, u, m->Pi);
  else if (mode == SPH_HG_FORCE)
    sph_hourglass_scalars(m->hourglass, m->lat, m->ref, m->F, m->x);
  double t3 = sph_clock();
  m->timers.hourglass += t3 - t2;
  const sph_force_terms terms = {.nb = nb,
                                 .op = m->ref,
                                 .T = m->Pi,
                                 .V = m->lat->V,
                                 .ref = m->ref,
                                 .hg_scalar = mode == SPH_HG_FORCE ? m->hourglass->scalar : NULL,
                                 .penalty = mode == SPH_HG_PENALTY ? m->hourglass->penalty_force : NULL,
                                 .x = m->x,
                                 .mass = m->mass,
                                 .fixed = m->lat->fixed};
  dydt[m->whg_index] = m->p.force == SPH_FORCE_COLLOCATION ? sph_force_collocation(&terms, 1, v, dydt)
                                                            : sph_force_adjoint(&terms, v, dydt);
  m->timers.force += sph_clock() - t3;
  m->timers.rhs_calls++;
  return SPH_OK;
}

const sph_form_type sph_form_referential = {.name = "referential",
                                            .nF = 0,
                                            .alloc = referential_alloc,
                                            .free = referential_free,
                                            .deformation = referential_deformation,
                                            .rhs = referential_rhs,
                                            .euler = NULL};
