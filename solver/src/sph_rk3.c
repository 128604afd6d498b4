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
  if (!w->k || !w->y1) {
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
  free(w);
}

/* y1 = y + dt f(y); y2 = 3/4 y + 1/4 (y1 + dt f(y1)); y = 1/3 y + 2/3 (y2 + dt f(y2)) */
int sph_rk3_step(sph_rk3_workspace *w, sph_rhs_fn f, void *params, double t, double dt, double *y)
{
  const long n = (long)w->n;
  double *k = w->k, *y1 = w->y1;
  int rc = f(t, y, k, params);
  if (rc)
    return rc;
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; i++)
    y1[i] = y[i] + dt * k[i];
  rc = f(t + dt, y1, k, params);
  if (rc)
    return rc;
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; i++)
    y1[i] = 0.75 * y[i] + 0.25 * (y1[i] + dt * k[i]);
  rc = f(t + 0.5 * dt, y1, k, params);
  if (rc)
    return rc;
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; i++)
    y[i] = (1.0 / 3.0) * y[i] + (2.0 / 3.0) * (y1[i] + dt * k[i]);
  return 0;
}
