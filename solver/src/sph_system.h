/* The ODE system the integrator advances: the model's dy/dt plus the external loads of an
 * exact case (their power into dW_ext/dt). */
#ifndef SPH_SYSTEM_H
#define SPH_SYSTEM_H

#include "sph_load.h"
#include "sph_model.h"
#include "sph_rk3.h"

typedef struct {
  sph_model *model;
  const sph_load *load; /* NULL: no external loads */
} sph_system;

/* The integrator's callbacks, params = sph_system. */
int sph_system_rhs(double t, const double *y, double *dydt, void *params);
/* NULL: the plain Euler substep y + dt f. */
sph_euler_fn sph_system_euler(const sph_system *s);
/* The integrator's split of the vector updates (sph_rk3_split): the particles of u, v and F as the
 * right-hand side's loops split them, lattice rows on the referential form's lattice path, particles
 * elsewhere; the step in one parallel region (team) on the lattice path without loads above
 * SPH_OMP_MIN particles. */
sph_rk3_split sph_system_split(const sph_system *s);

#endif
