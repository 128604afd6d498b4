#include "sph_load.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sph_error.h"
#include "sph_kernel.h"
#include "sph_parallel.h"

void sph_load_free(sph_load *l)
{
  if (!l)
    return;
  sph_exact_free(l->exact);
  free(l->sp);
  free(l->edge_p);
  free(l->edge_nl);
  free(l);
}

/* The operator's boundary flux: for a constant P the adjoint force at c is P B_c with
 * B_c = V_c S_c - sum_a V_a V_c grad W~_c(X_a) (zero in the interior), so the traction forces
 * -P(F*) B_c balance it exactly (Bonet and Lok 1999's patch test); kept within two kernel
 * radii of a free edge. */
static void traction_operator(sph_load *l, const sph_case *c, const sph_model *m)
{
  const sph_lattice *lat = m->lat;
  const double reach = 2 * m->p.kernel_function->support * m->h; /* B_c != 0 up to two kernel radii from an edge */
  for (int a = 0; a < m->nb; a++) {
    const double X = lat->X[2 * a], Y = lat->X[2 * a + 1];
    const double d[4] = {Y, c->W - X, c->H - Y, X}; /* distance to bottom, right, top, left */
    int near_free = 0;
    for (int e = 0; e < 4; e++)
      near_free |= !c->clamped[e] && d[e] < reach;
    if (lat->fixed[a] || !near_free)
      continue;
    double B0 = lat->V[a] * m->ref->S[2 * a], B1 = lat->V[a] * m->ref->S[2 * a + 1];
    for (int e = m->ref->start[a]; e < m->ref->start[a + 1]; e++) {
      B0 -= lat->V[m->ref->idx[e]] * sph_operator_transposed(m->ref, e, 0);
      B1 -= lat->V[m->ref->idx[e]] * sph_operator_transposed(m->ref, e, 1);
    }
    l->edge_p[l->n_edge] = a;
    l->edge_nl[2 * l->n_edge] = -B0;
    l->edge_nl[2 * l->n_edge + 1] = -B1;
    l->n_edge++;
  }
}

sph_load *sph_load_alloc(const sph_case *c, const sph_model *m)
{
  const sph_lattice *lat = m->lat;
  const int nb = m->nb, nx = lat->nx, ny = lat->ny;
  sph_load *l = calloc(1, sizeof *l);
  if (!l) {
    sph_error(SPH_ENOMEM, "out of memory");
    return NULL;
  }
  l->exact = sph_exact_alloc(c);
  if (!l->exact) {
    sph_load_free(l);
    return NULL;
  }
  l->modes = sph_exact_modes(l->exact);
  const size_t ns = (size_t)SPH_EXACT_NSPACE * l->modes;
  l->sp = malloc((size_t)nb * ns * sizeof *l->sp);
  const size_t cap = c->traction_operator ? (size_t)nb : 2 * (size_t)(nx + ny);
  l->edge_p = malloc(cap * sizeof *l->edge_p);
  l->edge_nl = malloc(2 * cap * sizeof *l->edge_nl);
  if (!l->sp || !l->edge_p || !l->edge_nl) {
    sph_error(SPH_ENOMEM, "out of memory for the loads of %d particles", nb);
    sph_load_free(l);
    return NULL;
  }
  double scale = 0.0;
  for (int a = 0; a < nb; a++) {
    double *sp = l->sp + ns * a;
    sph_exact_space(l->exact, lat->X[2 * a], lat->X[2 * a + 1], sp);
    for (size_t j = 0; j < ns; j++) {
      if (!isfinite(sp[j])) {
        sph_error(SPH_EINVAL, "%s: [exact] u* or its derivatives are not finite at particle %d (%g, %g)", c->path, a,
                  lat->X[2 * a], lat->X[2 * a + 1]);
        sph_load_free(l);
        return NULL;
      }
      if (j % SPH_EXACT_NSPACE < 2)
        scale = fmax(scale, fabs(sp[j]));
    }
  }
  for (int a = 0; a < nb; a++) /* u* = 0 where the body is clamped */
    for (int k = 0; k < l->modes && lat->fixed[a]; k++) {
      const double *p = l->sp + ns * a + SPH_EXACT_NSPACE * k;
      if (fabs(p[0]) + fabs(p[1]) > 1e-12 * fmax(scale, 1e-300)) {
        sph_error(SPH_EINVAL, "%s: [exact] mode %d does not vanish on the clamped edge: phi = (%g, %g) at particle %d (%g, %g)",
                  c->path, c->exact_mode[k] + 1, p[0], p[1], a, lat->X[2 * a], lat->X[2 * a + 1]);
        sph_load_free(l);
        return NULL;
      }
    }
  if (c->traction_operator) {
    traction_operator(l, c, m);
    return l;
  }
  /* free edges: outward normal and the trapezoid share of the edge length (dx, dx/2 at its ends) */
  static const double normal[4][2] = {{0, -1}, {1, 0}, {0, 1}, {-1, 0}}; /* bottom, right, top, left */
  for (int e = 0; e < 4; e++) {
    if (c->clamped[e])
      continue;
    const int len = (e % 2 == 0) ? nx : ny;
    for (int s = 0; s < len; s++) {
      const int i = e == SPH_EDGE_BOTTOM || e == SPH_EDGE_TOP ? s : (e == SPH_EDGE_RIGHT ? nx - 1 : 0);
      const int j = e == SPH_EDGE_LEFT || e == SPH_EDGE_RIGHT ? s : (e == SPH_EDGE_TOP ? ny - 1 : 0);
      const int a = i + nx * j;
      if (lat->fixed[a])
        continue;
      const double share = (s == 0 || s == len - 1) ? 0.5 * lat->dx : lat->dx;
      l->edge_p[l->n_edge] = a;
      l->edge_nl[2 * l->n_edge] = normal[e][0] * share;
      l->edge_nl[2 * l->n_edge + 1] = normal[e][1] * share;
      l->n_edge++;
    }
  }
  return l;
}

void sph_load_init_state(const sph_load *l, const sph_model *m, double *y)
{
  const int nb = m->nb;
  double st[3 * SPH_EXACT_MODES];
  sph_exact_time(l->exact, 0.0, st);
  for (int a = 0; a < nb; a++) {
    if (m->lat->fixed[a])
      continue;
    sph_exact_fields f;
    sph_exact_combine(l->modes, l->sp + (size_t)SPH_EXACT_NSPACE * l->modes * a, st, &f);
    y[2 * a] = f.u[0];
    y[2 * a + 1] = f.u[1];
    y[2 * nb + 2 * a] = f.v[0];
    y[2 * nb + 2 * a + 1] = f.v[1];
  }
}

int sph_load_apply(const sph_load *l, const sph_model *m, double t, const double *v, double *dydt, double *power)
{
  const int nb = m->nb;
  const size_t ns = (size_t)SPH_EXACT_NSPACE * l->modes;
  double st[3 * SPH_EXACT_MODES];
  sph_exact_time(l->exact, t, st);
  double pw = 0.0;
  int bad = -1;
#pragma omp parallel for schedule(static) reduction(+ : pw) if (nb >= SPH_OMP_MIN)
  for (int a = 0; a < nb; a++) {
    if (m->lat->fixed[a])
      continue;
    sph_exact_fields f;
    double b[2];
    sph_exact_combine(l->modes, l->sp + ns * a, st, &f);
    if (sph_exact_body_force(&m->p.mat, m->p.rho0, &f, b)) {
#pragma omp critical
      bad = a;
      continue;
    }
    const double V = m->lat->V[a]; /* f = V_a b(X_a, t) */
    dydt[2 * nb + 2 * a] += V * b[0] / m->mass[a];
    dydt[2 * nb + 2 * a + 1] += V * b[1] / m->mass[a];
    pw += V * (b[0] * v[2 * a] + b[1] * v[2 * a + 1]);
  }
  for (int e = 0; e < l->n_edge && bad < 0; e++) { /* f = L_a P(F*) N */
    const int a = l->edge_p[e];
    sph_exact_fields f;
    double tr[2];
    sph_exact_combine(l->modes, l->sp + ns * a, st, &f);
    if (sph_exact_traction(&m->p.mat, f.F, l->edge_nl + 2 * e, tr)) {
      bad = a;
      break;
    }
    dydt[2 * nb + 2 * a] += tr[0] / m->mass[a];
    dydt[2 * nb + 2 * a + 1] += tr[1] / m->mass[a];
    pw += tr[0] * v[2 * a] + tr[1] * v[2 * a + 1];
  }
  if (bad >= 0)
    return sph_error(SPH_EINVAL, "[exact] P(F*) undefined (J* <= 0) at particle %d (%g, %g), t = %g", bad,
                     m->lat->X[2 * bad], m->lat->X[2 * bad + 1], t);
  *power = pw;
  return SPH_OK;
}

void sph_load_errors(const sph_load *l, const sph_model *m, const double *y, double t, double err[SPH_LOAD_NERR])
{
  const int nb = m->nb;
  const size_t ns = (size_t)SPH_EXACT_NSPACE * l->modes;
  double st[3 * SPH_EXACT_MODES];
  sph_exact_time(l->exact, t, st);
  double s2[6] = {0}, mx[6] = {0}; /* eu ev es nu nv ns: sums of V |.|^2 and maxima of |.| */
  for (int a = 0; a < nb; a++) {
    sph_exact_fields f;
    sph_exact_combine(l->modes, l->sp + ns * a, st, &f);
    double sh[4], se[4];
    sph_material_cauchy(&m->p.mat, m->F + 4 * a, NULL, sh);
    sph_material_cauchy(&m->p.mat, f.F, NULL, se);
    const double *u = y + 2 * a, *v = y + 2 * nb + 2 * a;
    const double du[2] = {u[0] - f.u[0], u[1] - f.u[1]}, dv[2] = {v[0] - f.v[0], v[1] - f.v[1]};
    const double ds[4] = {sh[0] - se[0], sh[1] - se[1], sh[2] - se[2], sh[3] - se[3]};
    const double q[6] = {du[0] * du[0] + du[1] * du[1],
                         dv[0] * dv[0] + dv[1] * dv[1],
                         ds[0] * ds[0] + ds[1] * ds[1] + ds[3] * ds[3] + 2 * ds[2] * ds[2],
                         f.u[0] * f.u[0] + f.u[1] * f.u[1],
                         f.v[0] * f.v[0] + f.v[1] * f.v[1],
                         se[0] * se[0] + se[1] * se[1] + se[3] * se[3] + 2 * se[2] * se[2]};
    for (int i = 0; i < 6; i++) {
      s2[i] += m->lat->V[a] * q[i];
      mx[i] = fmax(mx[i], sqrt(q[i]));
    }
  }
  for (int i = 0; i < 6; i++) {
    err[2 * i] = sqrt(s2[i]);
    err[2 * i + 1] = mx[i];
  }
}
