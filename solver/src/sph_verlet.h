/* The current gradient operator of the rate form (SPEC section 2, eq. 6): a Verlet list over all
 * lattice points within 2h + skin of each body particle (the particle itself included, with
 * g = 0), rebuilt when a particle has moved more than half the skin, the corrected kernel's
 * gradients at the current positions and volumes, and the workspace of their evaluation,
 * allocated with the list. */
#ifndef SPH_VERLET_H
#define SPH_VERLET_H

#include "sph_correct.h"
#include "sph_lattice.h"
#include "sph_operator.h"

typedef struct sph_verlet sph_verlet;

sph_verlet *sph_verlet_alloc(const sph_lattice *l, enum sph_kernel_mode kernel, double h, double fd_dh, double skin);
void sph_verlet_free(sph_verlet *v);
/* Rebuilds the list if needed (first call, or a particle moved more than skin / 2 since the last
 * build) and evaluates the corrected kernel's gradients at the positions pos and volumes V of all
 * lattice points. SPH_ESING if a moment matrix is singular. */
int sph_verlet_update(sph_verlet *v, const double *pos, const double *V);
const sph_operator *sph_verlet_operator(const sph_verlet *v);
long sph_verlet_builds(const sph_verlet *v);

#endif
