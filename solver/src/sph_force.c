#include "sph_force.h"

#include "sph_pair.h"
#include "sph_parallel.h"

/* h = sum_a s_ca x_ca over the reference list of c: the Ganzenmueller force */
static inline void force_hourglass(const sph_force_terms *t, int c, double h[2])
{
  const sph_operator *ref = t->ref;
  const double *x = t->x;
  for (int e = ref->start[c]; e < ref->start[c + 1]; e++) {
    const int a = ref->idx[e];
    h[0] += t->hg_scalar[e] * (x[2 * a] - x[2 * c]);
    h[1] += t->hg_scalar[e] * (x[2 * a + 1] - x[2 * c + 1]);
  }
}

/* f += the penalty's direct force; then du/dt = v, dv/dt = (f + f_hg) / m at particle c, or 0 for a
 * fixed particle; returns v . f_hg (0 when fixed) */
static inline double force_finish(const sph_force_terms *t, int c, double f[2], const double h[2],
                                  const double *v, double *dydt)
{
  const int nb = t->nb;
  if (t->penalty) {
    f[0] += t->penalty[2 * c];
    f[1] += t->penalty[2 * c + 1];
  }
  if (t->fixed[c]) {
    dydt[2 * c] = dydt[2 * c + 1] = 0.0;
    dydt[2 * nb + 2 * c] = dydt[2 * nb + 2 * c + 1] = 0.0;
    return 0.0;
  }
  dydt[2 * c] = v[2 * c];
  dydt[2 * c + 1] = v[2 * c + 1];
  dydt[2 * nb + 2 * c] = (f[0] + h[0]) / t->mass[c];
  dydt[2 * nb + 2 * c + 1] = (f[1] + h[1]) / t->mass[c];
  return v[2 * c] * h[0] + v[2 * c + 1] * h[1];
}

/* ganz: with the hourglass force; fused: the operator's lists are the reference lists, so one pass
 * gathers both (compile-time constants at each call: the loop is specialised) */
static inline double force_adjoint(const sph_force_terms *t, const double *v, double *dydt, const int ganz,
                                   const int fused)
{
  const int nb = t->nb;
  const sph_operator *op = t->op;
  const double *T = t->T, *x = t->x;
  double whg = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : whg) if (nb >= SPH_OMP_MIN)
  for (int c = 0; c < nb; c++) {
    double f[2] = {0, 0}, h[2] = {0, 0};
    for (int e = op->start[c]; e < op->start[c + 1]; e++) {
      const int a = op->idx[e];
      if (a >= nb) /* a fixed layer: at rest, no stress */
        continue;
      sph_pair_force(T + 4 * a, op->g_transposed[2 * e], op->g_transposed[2 * e + 1], f);
      if (ganz && fused) {
        h[0] += t->hg_scalar[e] * (x[2 * a] - x[2 * c]);
        h[1] += t->hg_scalar[e] * (x[2 * a + 1] - x[2 * c + 1]);
      }
    }
    double s[2];
    sph_pair_apply(T + 4 * c, op->S[2 * c], op->S[2 * c + 1], s);
    f[0] += s[0];
    f[1] += s[1];
    if (ganz && !fused)
      force_hourglass(t, c, h);
    whg -= force_finish(t, c, f, h, v, dydt); /* dW_hg/dt = -sum v . f_hg */
  }
  return whg;
}

double sph_force_adjoint(const sph_force_terms *t, const double *v, double *dydt)
{
  const int fused = t->op == t->ref;
  if (!t->hg_scalar)
    return force_adjoint(t, v, dydt, 0, 0);
  return fused ? force_adjoint(t, v, dydt, 1, 1) : force_adjoint(t, v, dydt, 1, 0);
}

double sph_force_collocation(const sph_force_terms *t, int ratio_in_sum, const double *v, double *dydt)
{
  const int nb = t->nb;
  const sph_operator *op = t->op;
  const double *T = t->T, *V = t->V;
  double whg = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : whg) if (nb >= SPH_OMP_MIN)
  for (int c = 0; c < nb; c++) {
    double f[2] = {0, 0}, h[2] = {0, 0}, sg[2] = {0, 0}; /* sg: sum of g_ca over body neighbours */
    for (int e = op->start[c]; e < op->start[c + 1]; e++) {
      const int a = op->idx[e];
      if (a >= nb)
        continue;
      const double g0 = op->g[2 * e], g1 = op->g[2 * e + 1];
      double r[2];
      sph_pair_apply(T + 4 * a, g0, g1, r);
      if (ratio_in_sum) {
        const double q = V[c] / V[a];
        f[0] += q * r[0];
        f[1] += q * r[1];
      } else {
        f[0] += r[0] / V[a];
        f[1] += r[1] / V[a];
      }
      sg[0] += g0;
      sg[1] += g1;
    }
    if (!ratio_in_sum) {
      f[0] = V[c] * f[0];
      f[1] = V[c] * f[1];
    }
    double s[2];
    sph_pair_apply(T + 4 * c, sg[0], sg[1], s);
    f[0] -= s[0];
    f[1] -= s[1];
    if (t->hg_scalar)
      force_hourglass(t, c, h);
    whg -= force_finish(t, c, f, h, v, dydt);
  }
  return whg;
}
