#include "sph_rk3.h"

#include <stdlib.h>

sph_rk3_workspace *sph_rk3_alloc(size_t n)
{
  sph_rk3_workspace *w = malloc(sizeof *w);
  if (!w)
    return NULL;
  w->n = n;
  w->k = malloc(n * sizeof *w->k);
  w->y1 = malloc(n * sizeof *w->y1);
  w->e = malloc(n * sizeof *w->e);
  if (!w->k || !w->y1 || !w->e) {
    sph_rk3_free(w);
    return NULL;
  }
  return w;
}

void sph_rk3_free(sph_rk3_workspace *w)
{
  if (!w)
    return;
  free(w->k);
  free(w->y1);
  free(w->e);
  free(w);
}

static void rk3_euler(sph_euler_fn euler, void *params, long n, double dt, const double *y, const double *k,
                      double *out)
{
  if (euler) {
    euler(dt, y, k, out, params);
    return;
  }
#pragma omp parallel for schedule(static) if (n >= SPH_OMP_MIN_VECTOR)
  for (long i = 0; i < n; i++)
    out[i] = y[i] + dt * k[i];
}

/* y1 = E(y); y2 = 3/4 y + 1/4 E(y1); y = 1/3 y + 2/3 E(y2), E the forward-Euler substep */
int sph_rk3_step(sph_rk3_workspace *w, sph_rhs_fn f, sph_euler_fn euler, void *params, double t, double dt, double *y)
{
  const long n = (long)w->n;
  double *k = w->k, *y1 = w->y1, *e = w->e;
  int rc = f(t, y, k, params);
  if (rc)
    return rc;
  rk3_euler(euler, params, n, dt, y, k, y1);
  rc = f(t + dt, y1, k, params);
  if (rc)
    return rc;
  rk3_euler(euler, params, n, dt, y1, k, e);
#pragma omp parallel for schedule(static) if (n >= SPH_OMP_MIN_VECTOR)
  for (long i = 0; i < n; i++)
    y1[i] = 0.75 * y[i] + 0.25 * e[i];
  rc = f(t + 0.5 * dt, y1, k, params);
  if (rc)
    return rc;
  rk3_euler(euler, params, n, dt, y1, k, e);
#pragma omp parallel for schedule(static) if (n >= SPH_OMP_MIN_VECTOR)
  for (long i = 0; i < n; i++)
    y[i] = (1.0 / 3.0) * y[i] + (2.0 / 3.0) * e[i];
  return 0;
}
