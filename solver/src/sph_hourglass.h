/* Ganzenmueller (2015) hourglass force of one pair, shared by both deformation forms. */
#ifndef SPH_HOURGLASS_H
#define SPH_HOURGLASS_H

/* Force on c from neighbour a: -1/2 kp delta x_ca / |x_ca|, delta = ((F_c + F_a) X_ca - 2 x_ca) . x_ca / |x_ca| */
static inline void sph_hourglass_pair(double kp, const double Fc[4], const double Fa[4], double X0, double X1,
                                      double x0, double x1, double *h0, double *h1)
{
  const double p0 = (Fc[0] + Fa[0]) * X0 + (Fc[1] + Fa[1]) * X1 - 2.0 * x0;
  const double p1 = (Fc[2] + Fa[2]) * X0 + (Fc[3] + Fa[3]) * X1 - 2.0 * x1;
  const double s = -0.5 * kp * (p0 * x0 + p1 * x1) / (x0 * x0 + x1 * x1);
  *h0 += s * x0;
  *h1 += s * x1;
}

#endif
