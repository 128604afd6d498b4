/* Cubic-spline kernel in 2D (paper section 2). Pure maths, no state. */
#ifndef SPH_KERNEL_H
#define SPH_KERNEL_H

#include <math.h>

#define SPH_KERNEL_SUPPORT 2.0 /* W vanishes for q >= 2 */

/* W(h, q) with q = r / h. */
double sph_kernel_w(double h, double r);
/* dW/dr. */
double sph_kernel_dw(double h, double r);
/* grad_x W(|x - xb|) = dW/dr (x - xb)/r, zero at r = 0. */
void sph_kernel_grad(double h, const double d[2], double g[2]);

/* W(h, r) and (dW/dr) / r of the same cubic spline in one evaluation from hinv = 1 / h (no division
 * inside r < h), finite at r = 0 (grad W = (dW/dr / r) d); both 0 for r >= 2h. Inline: the rate form
 * builds its kernels at every right-hand side. */
static inline void sph_kernel_w_dwr(double hinv, double r, double *w, double *dwr)
{
  const double q = r * hinv, s = (10.0 / (7.0 * M_PI)) * hinv * hinv;
  if (q < 1.0) {
    *w = s * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    *dwr = s * hinv * hinv * (-3.0 + 2.25 * q); /* (-3 q + 9/4 q^2) / (h q) */
  } else if (q < 2.0) {
    const double t = 2.0 - q;
    *w = s * 0.25 * t * t * t;
    *dwr = -s * hinv * 0.75 * t * t / r;
  } else
    *w = *dwr = 0.0;
}

#endif
