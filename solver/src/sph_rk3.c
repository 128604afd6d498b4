#include "sph_rk3.h"

#include <stdlib.h>

#include "sph_error.h"

#ifdef _OPENMP
#include <omp.h>
#endif

sph_rk3_workspace *sph_rk3_alloc(size_t n)
{
  sph_rk3_workspace *w = malloc(sizeof *w);
  if (!w)
    return NULL;
  w->n = n;
  w->split = (sph_rk3_split){.units = (long)n, .per_unit = 1, .nseg = 1, .width = {1}};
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

int sph_rk3_split_set(sph_rk3_workspace *w, const sph_rk3_split *s)
{
  if (s->units < 1 || s->per_unit < 1 || s->nseg < 1 || s->nseg > SPH_RK3_SEGMENTS)
    return sph_error(SPH_EINVAL, "integrator split: %ld units of %ld items in %d segments", s->units, s->per_unit,
                     s->nseg);
  size_t covered = 0;
  for (int g = 0; g < s->nseg; g++) {
    if (s->width[g] < 1)
      return sph_error(SPH_EINVAL, "integrator split: segment %d has width %d", g, s->width[g]);
    covered += (size_t)s->width[g] * (size_t)s->units * (size_t)s->per_unit;
  }
  if (covered > w->n)
    return sph_error(SPH_EINVAL, "integrator split: %zu entries in the segments, %zu in the state", covered, w->n);
  w->split = *s;
  return SPH_OK;
}

/* out[i] = a y[i] + b z[i] on [i0, i1) (out may be y or z); with k, z[i] replaced by the Euler substep
 * z[i] + dt k[i] without storing it (the same operations, so the numbers of the substep stored first) */
static inline void rk3_combine_range(long i0, long i1, double a, const double *y, double b, const double *z,
                                     double dt, const double *k, double *out)
{
  if (k)
    for (long i = i0; i < i1; i++)
      out[i] = a * y[i] + b * (z[i] + dt * k[i]);
  else
    for (long i = i0; i < i1; i++)
      out[i] = a * y[i] + b * z[i];
}

/* rk3_combine_range on the entries of thread id of nt: the units schedule(static) gives it (libgomp: one
 * contiguous range, the first units % nt threads one unit more) in every segment, the scalars after the
 * segments on thread `last` */
static void rk3_combine_part(const sph_rk3_workspace *w, long nt, long id, long last, double a, const double *y,
                             double b, const double *z, double dt, const double *k, double *out)
{
  const sph_rk3_split *s = &w->split;
  const long n = (long)w->n;
  const long q = s->units / nt, r = s->units % nt;
  const long u0 = id * q + (id < r ? id : r), u1 = u0 + q + (id < r);
  long base = 0;
  for (int g = 0; g < s->nseg; g++) {
    const long per = (long)s->width[g] * s->per_unit, end = base + per * s->units;
    rk3_combine_range(base + per * u0, base + per * u1, a, y, b, z, dt, k, out);
    base = end;
  }
  if (id == last)
    rk3_combine_range(base, n, a, y, b, z, dt, k, out);
}

/* the same over all entries, the threads of a parallel region of its own; the scalars on the last thread */
static void rk3_combine(const sph_rk3_workspace *w, double a, const double *y, double b, const double *z, double dt,
                        const double *k, double *out)
{
#pragma omp parallel if ((long)w->n >= SPH_OMP_MIN_VECTOR)
  {
#ifdef _OPENMP
    const long nt = omp_get_num_threads(), id = omp_get_thread_num();
#else
    const long nt = 1, id = 0;
#endif
    rk3_combine_part(w, nt, id, nt - 1, a, y, b, z, dt, k, out);
  }
}

static void rk3_euler(const sph_rk3_workspace *w, sph_euler_fn euler, void *params, double dt, const double *y,
                      const double *k, double *out)
{
  if (euler)
    euler(dt, y, k, out, params);
  else /* y + dt k: 1 y is y exactly */
    rk3_combine(w, 1.0, y, dt, k, 0.0, NULL, out);
}

/* out = a y + b E(z), E the forward-Euler substep (k = f(z)); without euler in one pass, E(z) not stored */
static void rk3_substep_combine(sph_rk3_workspace *w, sph_euler_fn euler, void *params, double dt, double a,
                                const double *y, double b, const double *z, const double *k, double *out)
{
  if (!euler) {
    rk3_combine(w, a, y, b, z, dt, k, out);
    return;
  }
  euler(dt, z, k, w->e, params);
  rk3_combine(w, a, y, b, w->e, 0.0, NULL, out);
}

/* The step of sph_rk3_step in one parallel region (split.team): every thread calls f and updates the
 * entries it wrote in f (thread 0 the scalars, which f writes on thread 0); a barrier before each f,
 * which reads its neighbours' entries. The same element-wise operations: the same numbers. */
static int rk3_step_team(sph_rk3_workspace *w, sph_rhs_fn f, void *params, double t, double dt, double *y)
{
  double *k = w->k, *y1 = w->y1;
  int status = 0;
#pragma omp parallel
  {
#ifdef _OPENMP
    const long nt = omp_get_num_threads(), id = omp_get_thread_num();
#else
    const long nt = 1, id = 0;
#endif
    int rc = f(t, y, k, params);
    if (!rc) {
      rk3_combine_part(w, nt, id, 0, 1.0, y, dt, k, 0.0, NULL, y1);
#pragma omp barrier
      rc = f(t + dt, y1, k, params);
    }
    if (!rc) {
      rk3_combine_part(w, nt, id, 0, 0.75, y, 0.25, y1, dt, k, y1);
#pragma omp barrier
      rc = f(t + 0.5 * dt, y1, k, params);
    }
    if (!rc)
      rk3_combine_part(w, nt, id, 0, 1.0 / 3.0, y, 2.0 / 3.0, y1, dt, k, y);
    if (id == 0) /* f returns the same code on every thread */
      status = rc;
  }
  return status;
}

/* y1 = E(y); y2 = 3/4 y + 1/4 E(y1); y = 1/3 y + 2/3 E(y2), E the forward-Euler substep */
int sph_rk3_step(sph_rk3_workspace *w, sph_rhs_fn f, sph_euler_fn euler, void *params, double t, double dt, double *y)
{
  if (w->split.team && !euler)
    return rk3_step_team(w, f, params, t, dt, y);
  double *k = w->k, *y1 = w->y1;
  int rc = f(t, y, k, params);
  if (rc)
    return rc;
  rk3_euler(w, euler, params, dt, y, k, y1);
  rc = f(t + dt, y1, k, params);
  if (rc)
    return rc;
  rk3_substep_combine(w, euler, params, dt, 0.75, y, 0.25, y1, k, y1);
  rc = f(t + 0.5 * dt, y1, k, params);
  if (rc)
    return rc;
  rk3_substep_combine(w, euler, params, dt, 1.0 / 3.0, y, 2.0 / 3.0, y1, k, y);
  return 0;
}
