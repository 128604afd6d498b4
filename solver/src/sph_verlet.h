/* The current gradient operator of the rate form (SPEC section 2, eq. 6): a Verlet list over all
 * lattice points b within S max(h_a, h_b) + skin of each body particle a, S the kernel function's
 * support (symmetric; the particle itself included, with g = 0), rebuilt when 2 (the largest
 * displacement) + S (the largest growth of h_a) since the last build exceeds the skin, the corrected kernel's gradients at the current positions and volumes
 * with each row's own smoothing length h_a (gather form), and the workspace of their evaluation,
 * allocated with the list. */
#ifndef SPH_VERLET_H
#define SPH_VERLET_H

#include "sph_correct.h"
#include "sph_lattice.h"
#include "sph_operator.h"

typedef struct sph_verlet sph_verlet;

sph_verlet *sph_verlet_alloc(const sph_lattice *l, enum sph_kernel_mode kernel, const sph_kernel_type *kf, double h,
                             double fd_dh, double skin);
void sph_verlet_free(sph_verlet *v);
/* Rebuilds the list if needed (first call, or 2 moved + S grown > skin since the last build) and
 * evaluates the kernel's gradients at the positions pos and volumes V of all lattice points, row a
 * with the smoothing length h[a] (h NULL: the h given to sph_verlet_alloc). SPH_ESING if a moment
 * matrix is singular. */
/* With w (2 per body particle), also G_a = sum_b w_b (x) g_ab over the body neighbours (4 per body
 * particle, as sph_pair_gradient; layers at rest), computed while each row is in cache. */
int sph_verlet_update(sph_verlet *v, const double *pos, const double *V, const double *h, const double *w, double *G);
/* G_a = sum_b w_b (x) g_ab by the gradients of the last update (w: 2 per body particle, layers at rest), in
 * each row's order: the G of that update had it been given this w. */
void sph_verlet_gradient(sph_verlet *v, const double *w, double *G);
/* Rows a with skip[a] != 0 (nb flags, kept by the caller; NULL: none) are not evaluated by the next updates:
 * their g, S and G and their transposed entries are 0. */
void sph_verlet_skip(sph_verlet *v, const unsigned char *skip);
const sph_operator *sph_verlet_operator(const sph_verlet *v);
long sph_verlet_builds(const sph_verlet *v);

#endif
