/* Explicit SSP-RK3 (Shu and Osher 1988) for dy/dt = f(t, y). Knows nothing about the physics.
 * GSL's odeiv2 has no strong-stability-preserving third-order method, hence this small module. */
#ifndef SPH_RK3_H
#define SPH_RK3_H

#include <stddef.h>

#include "sph_parallel.h"

typedef int (*sph_rhs_fn)(double t, const double *y, double *dydt, void *params);
/* The forward-Euler substep out = y + dt f(y), given k = f(y) just computed at y; NULL means exactly
 * that. A system may advance part of its state differently (e.g. F <- exp(dt L) F). */
typedef void (*sph_euler_fn)(double dt, const double *y, const double *k, double *out, void *params);

typedef struct {
  size_t n;
  double *k, *y1, *e;
} sph_rk3_workspace;

sph_rk3_workspace *sph_rk3_alloc(size_t n);
void sph_rk3_free(sph_rk3_workspace *w);
/* One step of size dt in place; returns the first non-zero code of f. SSP-RK3 is a convex
 * combination of forward-Euler substeps (Shu-Osher form), each done by euler. */
int sph_rk3_step(sph_rk3_workspace *w, sph_rhs_fn f, sph_euler_fn euler, void *params, double t, double dt, double *y);

#endif
