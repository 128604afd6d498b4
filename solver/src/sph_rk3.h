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

#define SPH_RK3_SEGMENTS 4

/* How the threads share the vector updates: the state begins with nseg segments, segment s holding
 * width[s] entries for each of units x per_unit items (particles), and the entries after them are a few
 * scalars. Thread t updates, in every segment, the items of the units a schedule(static) loop over
 * units gives it, so it updates what it wrote in the right-hand side when that loop splits the same
 * units (e.g. lattice rows). Element-wise: any split gives the same numbers. */
typedef struct {
  long units, per_unit;
  int nseg;
  int width[SPH_RK3_SEGMENTS];
  /* 1: the step runs in one parallel region. Every thread of it calls f, whose loops over the units are
   * orphaned schedule(static) worksharing loops ending in a barrier, whose scalars after the segments
   * are written by thread 0, and which returns the same code on every thread; the updates of a thread's
   * units then need no barrier after f, only one before the next f. euler must be NULL. */
  int team;
} sph_rk3_split;

typedef struct {
  size_t n;
  double *k, *y1, *e;
  sph_rk3_split split; /* by default one segment of width 1: n units of one entry */
} sph_rk3_workspace;

sph_rk3_workspace *sph_rk3_alloc(size_t n);
void sph_rk3_free(sph_rk3_workspace *w);
/* The split of the vector updates; SPH_EINVAL (with the message) if the segments do not fit in n. */
int sph_rk3_split_set(sph_rk3_workspace *w, const sph_rk3_split *s);
/* One step of size dt in place; returns the first non-zero code of f. SSP-RK3 is a convex
 * combination of forward-Euler substeps (Shu-Osher form), each done by euler. */
int sph_rk3_step(sph_rk3_workspace *w, sph_rhs_fn f, sph_euler_fn euler, void *params, double t, double dt, double *y);

#endif
