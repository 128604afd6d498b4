/* A gradient operator of SPEC section 2 as neighbour lists (CSR), and the reference operator:
 * the corrected kernel's gradients at the lattice, built once (eq. 8). The current operator of
 * the rate form is sph_verlet.h. Each list is in index order, so every sum over neighbours has
 * one fixed order. */
#ifndef SPH_OPERATOR_H
#define SPH_OPERATOR_H

#include <stddef.h>

#include "sph_correct.h"
#include "sph_lattice.h"
#include "sph_pair.h"

struct sph_stencil;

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
  const struct sph_stencil *stencil; /* non-NULL: its stencil force rows are released, empty (sph_stencil.h) */
} sph_operator;

/* The kernel's gradients (mode kernel, kernel function kf) at the reference positions: body
 * neighbours b != a within the support kf->support h; the layers and body share S_a; transposed: 0 leaves
 * g_transposed NULL (sph_operator_transpose stores it; sph_operator_transposed reads it from g and
 * reverse meanwhile), which a path that needs it for a few rows only spares. NULL with
 * sph_error_message() set. */
sph_operator *sph_operator_reference_alloc(const sph_lattice *l, enum sph_kernel_mode kernel, const sph_kernel_type *kf,
                                           double h, double fd_dh, int transposed);
/* g_transposed stored if it is not (reverse needed). SPH_ENOMEM with the message set. */
int sph_operator_transpose(sph_operator *op);
void sph_operator_free(sph_operator *op);

/* Helpers of the operators' builders (sph_verlet too). */
/* Sorts a row into index order: contiguous memory access, and the pairs b > a at its end. */
void sph_operator_sort_row(int *row, size_t len);
/* Room for at least entries entries (idx, g, g_transposed, reverse; their contents are lost). */
int sph_operator_reserve(sph_operator *op, size_t entries);
/* g_transposed from g and reverse. */
void sph_operator_fill_transposed(sph_operator *op);
/* reverse[e] of every entry e = a->b of rows sorted in index order: the entry b->a, -1 if b is a layer
 * (b >= nb); cursor: a workspace of nb ints. SPH_EINVAL if a body pair is listed one way only. */
int sph_operator_reverse(sph_operator *op, int nb, int *cursor);

/* The neighbour buffers of one kernel evaluation: positions, volumes, W~, grad W~, indices. */
typedef struct {
  size_t cap;
  double *xb, *Vb, *Wt, *gW;
  int *nbr;
} sph_operator_buffers;
int sph_operator_buffers_reserve(sph_operator_buffers *b, size_t cap);
void sph_operator_buffers_free(sph_operator_buffers *b);

/* Component k of entry e's transposed gradient, g of the entry b->a (0 if b is a layer), from g and reverse:
 * the number g_transposed holds */
static inline double sph_operator_transposed(const sph_operator *op, int e, int k)
{
  const int f = op->reverse[e];
  return f >= 0 ? op->g[2 * f + k] : 0.0;
}

/* The end of row a's body entries in idx: a list is in index order, so its layer entries (b >= nb) are its
 * tail (none in the reference operator) */
static inline const int *sph_operator_body_end(const sph_operator *op, int a, int nb)
{
  const int *begin = op->idx + op->start[a], *end = op->idx + op->start[a + 1];
  while (end > begin && end[-1] >= nb)
    end--;
  return end;
}

/* G = sum_b w_b (x) g_ab over row a of op, in the row's order (w: 2 numbers a particle); the entries by
 * pointers that step with them, the sums in registers (G may alias w for the compiler) */
static inline void sph_operator_row_gradient(const sph_operator *op, const double *w, int a, double G[4])
{
  sph_pair_lanes Gl = sph_pair_lanes_set(0.0, 0.0, 0.0, 0.0);
  const size_t e0 = (size_t)op->start[a];
  const double *g = op->g + 2 * e0;
  for (const int *idx = op->idx + e0, *end = op->idx + op->start[a + 1]; idx < end; idx++, g += 2)
    Gl = sph_pair_lanes_gradient(Gl, w + 2 * (size_t)*idx, g);
  for (int k = 0; k < 4; k++)
    G[k] = sph_pair_lanes_get(Gl, k);
}

#endif
