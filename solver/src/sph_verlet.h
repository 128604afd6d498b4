/* The current gradient operator of the rate form (SPEC section 2, eq. 6): a Verlet list over all
 * lattice points b within S max(h_a, h_b) + skin of each body particle a, S the kernel function's
 * support (symmetric; the particle itself included, with g = 0), rebuilt before a pair not in it can
 * have come within S max(h_a, h_b): when a bound on |d_a - d_b| (d: the displacements since the build)
 * plus S (the largest growth of h_a) exceeds the skin, the bound 2 max |d - c| over all points (c the
 * centre of the d's box) or, where that fails, over the pairs in neighbouring cells of side 2 (S h_max +
 * skin) at the build rho_k + rho_k' + |c_k - c_k'| (each cell's box of d: its centre c_k, half its
 * diagonal rho_k), the pairs farther apart then needing 2 max |d - c| + S h_max <= the cells' side; the
 * corrected kernel's gradients at the current positions and volumes with each row's own smoothing length
 * h_a (gather form), and the workspace of their evaluation, allocated with the list. */
#ifndef SPH_VERLET_H
#define SPH_VERLET_H

#include "sph_correct.h"
#include "sph_lattice.h"
#include "sph_operator.h"

typedef struct sph_verlet sph_verlet;

sph_verlet *sph_verlet_alloc(const sph_lattice *l, enum sph_kernel_mode kernel, const sph_kernel_type *kf, double h,
                             double fd_dh, double skin);
void sph_verlet_free(sph_verlet *v);
/* Rebuilds the list if needed (first call, or the bound above exceeded) and
 * evaluates the kernel's gradients at the positions pos and volumes V of all lattice points, row a
 * with the smoothing length h[a] (h NULL: the h given to sph_verlet_alloc). SPH_ESING if a moment
 * matrix is singular. */
/* With w (2 per body particle), also G_a = sum_b w_b (x) g_ab over the body neighbours (4 per body
 * particle, as sph_pair_gradient; layers at rest), computed while each row is in cache. */
int sph_verlet_update(sph_verlet *v, const double *pos, const double *V, const double *h, const double *w, double *G);
/* sph_verlet_update in parts, for a caller that evaluates the rows as it goes (a row's force once the rows it
 * reads are evaluated): sph_verlet_prepare rebuilds the list if needed and keeps the inputs (which must stay
 * as they are until the rows are evaluated); then sph_verlet_rows evaluates rows lo <= a < hi on the calling
 * thread, inside a parallel region or not (any split of the rows, in any order, gives the numbers of
 * sph_verlet_update), returning the lowest singular row or -1, whose error sph_verlet_singular then sets and
 * returns. sph_verlet_rows only where sph_verlet_rows_apart (not the corrected-fd kernel). The force of row a
 * reads the rows within sph_verlet_reach of a: the largest |b - a| over the rows' body entries b, set at a
 * build. */
int sph_verlet_prepare(sph_verlet *v, const double *pos, const double *V, const double *h, const double *w, double *G);
int sph_verlet_rows_apart(const sph_verlet *v);
int sph_verlet_rows(sph_verlet *v, int lo, int hi);
int sph_verlet_singular(const sph_verlet *v, int a);
int sph_verlet_reach(const sph_verlet *v);
/* G_a = sum_b w_b (x) g_ab by the gradients of the last update (w: 2 per body particle, layers at rest), in
 * each row's order: the G of that update had it been given this w. */
void sph_verlet_gradient(sph_verlet *v, const double *w, double *G);
/* Rows a with skip[a] != 0 (nb flags, kept by the caller; NULL: none) are not evaluated by the next updates:
 * their g, S and G and their transposed entries are 0. */
void sph_verlet_skip(sph_verlet *v, const unsigned char *skip);
/* store 0: the rows' evaluation by lanes (sph_verlet_rows, and sph_verlet_update but with corrected-fd) leaves
 * g_transposed as it is, for a caller that never reads it (sph_force_scatter_rows); 1, the default: stored */
void sph_verlet_transposed(sph_verlet *v, int store);
const sph_operator *sph_verlet_operator(const sph_verlet *v);
long sph_verlet_builds(const sph_verlet *v);

#endif
