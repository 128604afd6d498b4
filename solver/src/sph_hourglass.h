/* Ganzenmueller (2015) hourglass force of one pair, shared by both deformation forms. */
#ifndef SPH_HOURGLASS_H
#define SPH_HOURGLASS_H

/* The force on c from neighbour a is s x_ca with s = -1/2 kp delta / |x_ca|,
 * delta = ((F_c + F_a) X_ca - 2 x_ca) . x_ca / |x_ca|; s is symmetric in (c, a). */
static inline double sph_hourglass_scalar(double kp, const double Fc[4], const double Fa[4], double X0, double X1,
                                          double x0, double x1)
{
  const double p0 = (Fc[0] + Fa[0]) * X0 + (Fc[1] + Fa[1]) * X1 - 2.0 * x0;
  const double p1 = (Fc[2] + Fa[2]) * X0 + (Fc[3] + Fa[3]) * X1 - 2.0 * x1;
  return -0.5 * kp * (p0 * x0 + p1 * x1) / (x0 * x0 + x1 * x1);
}

#endif
