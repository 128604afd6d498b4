#include "sph_kernel.h"

#include <math.h>

#define SPH_KERNEL_NORM (10.0 / (7.0 * M_PI)) /* sigma_2 of the 2D cubic spline */

/* W(h,q) = 10/(7 pi h^2) {1 - 3/2 q^2 + 3/4 q^3; 1/4 (2-q)^3; 0} (paper, section 2) */
double sph_kernel_w(double h, double r)
{
  const double q = r / h, s = SPH_KERNEL_NORM / (h * h);
  if (q < 1.0)
    return s * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
  if (q < 2.0) {
    const double t = 2.0 - q;
    return s * 0.25 * t * t * t;
  }
  return 0.0;
}

/* dW/dr = 10/(7 pi h^3) {-3 q + 9/4 q^2; -3/4 (2-q)^2; 0} */
double sph_kernel_dw(double h, double r)
{
  const double q = r / h, s = SPH_KERNEL_NORM / (h * h * h);
  if (q < 1.0)
    return s * (-3.0 * q + 2.25 * q * q);
  if (q < 2.0) {
    const double t = 2.0 - q;
    return -s * 0.75 * t * t;
  }
  return 0.0;
}

void sph_kernel_grad(double h, const double d[2], double g[2])
{
  const double r = hypot(d[0], d[1]);
  if (r == 0.0) {
    g[0] = g[1] = 0.0;
    return;
  }
  const double f = sph_kernel_dw(h, r) / r;
  g[0] = f * d[0];
  g[1] = f * d[1];
}
