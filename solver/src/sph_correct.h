/* Kernel modes at one evaluation point: the plain kernel function (sph_kernel.h), the fully
 * corrected kernel of eqs. (1)-(3) with its analytic gradient, or with the forward-difference
 * gradient of eq. (4). Pure maths: the caller supplies the neighbour set. */
#ifndef SPH_CORRECT_H
#define SPH_CORRECT_H

#include <stddef.h>

#include "sph_kernel.h"

enum sph_kernel_mode { SPH_KERNEL_STANDARD = 0, SPH_KERNEL_CORRECTED = 1, SPH_KERNEL_CORRECTED_FD = 2 };

/* For each neighbour b (positions xb[2b..2b+1], volumes Vb[b]) the kernel value Wt[b] = W~_b(x)
 * and its gradient with respect to x, gWt[2b..2b+1], of the kernel function kf with smoothing
 * length h. fd_dh is dh/h for the FD mode.
 * Returns SPH_ESING if the moment matrix of eq. (2) is singular (too few neighbours). */
int sph_correct_eval(enum sph_kernel_mode mode, const sph_kernel_type *kf, double h, double fd_dh,
                     const double x[2], size_t nb, const double *xb, const double *Vb, double *Wt, double *gWt);

/* The correction of eqs. (1)-(3) with its analytic gradient when the caller has evaluated the kernel:
 * Wt[b] = W(|x - x_b|) and gWt[2b..2b+1] = grad_x W on input (any smoothing length, e.g. the
 * particle's own), W~_b(x) and grad W~_b(x) on output; SPH_ESING as sph_correct_eval. */
int sph_correct_given(const double x[2], size_t nb, const double *xb, const double *Vb, double *Wt, double *gWt);

/* The same for SPH_CORRECT_LANES evaluation points at once (the first rows of them used, at x + 2 l),
 * entry i of lane l at SPH_CORRECT_LANES i + l: r = x_l - x_b (r0, r1), Vb, W_b in Wt and grad W_b in
 * (g0, g1) on input, W~_b and grad W~_b on output; a lane with fewer than K neighbours is padded with
 * Vb = 0 (and finite r, W, g). Each lane's sums run over its entries in order, so the numbers are those
 * of sph_correct_given on each lane's entries bit for bit (the padding adds exact zeros); the loops over
 * the lanes vectorise. SPH_ESING with bad[l] = 1 for each singular lane (nothing written then). */
#define SPH_CORRECT_LANES 4
int sph_correct_given_lanes(int rows, const double *x, size_t K, const double *r0, const double *r1, const double *Vb,
                            double *Wt, double *g0, double *g1, int bad[SPH_CORRECT_LANES]);

#endif
