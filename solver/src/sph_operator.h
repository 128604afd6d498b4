/* The gradient operators of SPEC section 2 as neighbour lists: the reference operator at the
 * lattice (built once, eq. 8) and the current one over a Verlet list (the rate form, eq. 6),
 * rebuilt when a particle has moved more than half the skin. Each list is in index order, so
 * every sum over neighbours has one fixed order. */
#ifndef SPH_OPERATOR_H
#define SPH_OPERATOR_H

#include <stddef.h>

#include "sph_correct.h"
#include "sph_lattice.h"

/* Rows are the body particles; entry e of row a (start[a] <= e < start[a + 1]) is neighbour idx[e]. */
typedef struct {
  int rows;
  int *start, *idx;
  double *g;      /* entry a->b: V_b grad W~_b(x_a), 2 each */
  double *g_transposed; /* entry a->b: g of the entry b->a, 0 if b is a layer */
  int *reverse;   /* entry a->b: the index of the entry b->a, -1 if b is a layer */
  int *upper;     /* row a: its first entry with b > a (reference operator only, else NULL) */
  double *S;      /* row a: S_a = sum_{b != a} V_b grad W~_b(x_a), layers included, 2 each */
  size_t cap;     /* entries allocated */
} sph_operator;

/* The corrected kernel's gradients at the reference positions: body neighbours b != a within 2h;
 * the layers and body share S_a. NULL with sph_error_message() set. */
sph_operator *sph_operator_reference_alloc(const sph_lattice *l, enum sph_kernel_mode kernel, double h, double fd_dh);
void sph_operator_free(sph_operator *op);

/* The current operator: a Verlet list over all lattice points within 2h + skin (the particle
 * itself included, with g = 0), its gradients at current positions and volumes, and the
 * workspace of their evaluation, allocated with the list. */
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
