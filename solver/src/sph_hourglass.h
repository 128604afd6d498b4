/* Hourglass control over the reference neighbour lists (SPEC section 2): the Ganzenmueller (2015)
 * force (pair scalars, computed once per pair), the energy-consistent penalty, and the indicator
 * of zero-energy modes (the residual of the local linear fit). */
#ifndef SPH_HOURGLASS_H
#define SPH_HOURGLASS_H

#include "sph_kernel.h"
#include "sph_lattice.h"
#include "sph_operator.h"
#include "sph_stencil.h"

typedef struct {
  double *stiffness;     /* per reference entry a->b: g E V_a V_b W_ab / |X_ab|^2 */
  double *scalar;        /* per reference entry: the Ganzenmueller pair scalar (symmetric); NULL on the lattice path */
  double *half_scalar;   /* lattice path: the scalar of the pair (a, a + d), d > 0, at q nb + a, q = the
                          * half-stencil entry of d (sph_stencil.h): Kh planes of nb, a plane per entry */
  double *penalty_force; /* per body particle: the penalty's direct force -dU_hg/dx_a, 2 each */
  double *energy;        /* per body particle: its share of U_hg */
  double *residual;      /* per body particle: the indicator */
  int nb;                /* body particles */
} sph_hourglass;

/* gE: the coefficient times Young's modulus; kf the kernel function, h the smoothing length. */
sph_hourglass *sph_hourglass_alloc(const sph_lattice *l, const sph_operator *ref, const sph_kernel_type *kf, double h,
                                   double gE);
void sph_hourglass_free(sph_hourglass *hg);

/* The pair scalars at the deformation F and positions x (both per body particle). */
void sph_hourglass_scalars(sph_hourglass *hg, const sph_lattice *l, const sph_operator *ref, const double *F,
                           const double *x);
/* The lattice path: the per-entry scalars replaced by Kh per particle (half as many, no scatter). */
int sph_hourglass_use_lattice(sph_hourglass *hg, int Kh);
/* The pair scalars into half_scalar, each pair once from its lower index: stencil rows by the stencil
 * (F and x read from P, 6 planes of nb: F, then x, component q of particle a at q nb + a), the others
 * by their reference rows; the same numbers as sph_hourglass_scalars. Called by every thread of a
 * parallel region (or outside one): each thread the lattice rows of a schedule(static) loop
 * (sph_parallel_static), a barrier at the end. */
void sph_hourglass_scalars_lattice(sph_hourglass *hg, const sph_stencil *st, const sph_lattice *l,
                                   const sph_operator *ref, const double *F, const double *x, const double *P);
/* The penalty U_hg = 1/2 sum_pairs k |e_ab|^2: adds dU_hg/dF_a to Pi_a, sets penalty_force and energy. */
void sph_hourglass_penalty(sph_hourglass *hg, const sph_lattice *l, const sph_operator *ref, const double *F,
                           const double *u, double *Pi);
/* sqrt(sum_b W_ab |e_ab|^2 / |X_ab|^2 / sum_b W_ab) at particle a (a strain): zero for affine motion,
 * O(dx^2) for smooth fields, O(amplitude / dx) for a zero-energy mode. */
double sph_hourglass_residual(const sph_lattice *l, const sph_operator *ref, const sph_kernel_type *kf, double h,
                              const double *F, const double *u, int a);

#endif
