/* Cubic-spline kernel in 2D (paper section 2). Pure maths, no state. */
#ifndef SPH_KERNEL_H
#define SPH_KERNEL_H

#define SPH_KERNEL_SUPPORT 2.0 /* W vanishes for q >= 2 */

/* W(h, q) with q = r / h. */
double sph_kernel_w(double h, double r);
/* dW/dr. */
double sph_kernel_dw(double h, double r);
/* grad_x W(|x - xb|) = dW/dr (x - xb)/r, zero at r = 0. */
void sph_kernel_grad(double h, const double d[2], double g[2]);

#endif
