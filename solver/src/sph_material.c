#include "sph_material.h"

#include <math.h>

/* tau = mu dev(Bbar) + k/10 (J^5 - J^-5) 1, P = tau F^-T, psi = mu/2 (tr Bbar - 3) + k/50 (J^5 + J^-5 - 2) */
size_t sph_material_neohooke_piola(const sph_material *m, size_t n, const double *F, const double *scale,
                                   double *P, double *psi)
{
  const double mu = m->mu, k10 = 0.1 * m->k;
  size_t bad = 0;
  for (size_t i = 0; i < n; i++) {
    const double a = F[4 * i], b = F[4 * i + 1], c = F[4 * i + 2], d = F[4 * i + 3];
    const double J = a * d - b * c;
    if (!(J > 0.0) || !isfinite(J)) {
      if (!bad)
        bad = i + 1;
      P[4 * i] = P[4 * i + 1] = P[4 * i + 2] = P[4 * i + 3] = 0.0;
      if (psi)
        psi[i] = 0.0;
      continue;
    }
    const double r = 1.0 / cbrt(J), j23 = r * r; /* J^(-2/3) */
    const double B11 = a * a + b * b, B22 = c * c + d * d, B12 = a * c + b * d;
    const double tr3 = j23 * (B11 + B22 + 1.0) / 3.0;
    const double J2 = J * J, J5 = J2 * J2 * J, Jm5 = 1.0 / J5;
    const double p = k10 * (J5 - Jm5);
    const double t11 = mu * (j23 * B11 - tr3) + p, t22 = mu * (j23 * B22 - tr3) + p, t12 = mu * j23 * B12;
    const double s = (scale ? scale[i] : 1.0) / J; /* F^-T = (1/J) [[d, -c], [-b, a]] */
    P[4 * i] = s * (t11 * d - t12 * b);
    P[4 * i + 1] = s * (-t11 * c + t12 * a);
    P[4 * i + 2] = s * (t12 * d - t22 * b);
    P[4 * i + 3] = s * (-t12 * c + t22 * a);
    if (psi)
      psi[i] = 0.5 * mu * (3.0 * tr3 - 3.0) + 0.2 * k10 * (J5 + Jm5 - 2.0);
  }
  return bad;
}

double sph_material_neohooke_cauchy(const sph_material *m, const double F[4], double s[4])
{
  const double a = F[0], b = F[1], c = F[2], d = F[3];
  const double J = a * d - b * c;
  const double j23 = pow(J, -2.0 / 3.0);
  const double B11 = a * a + b * b, B22 = c * c + d * d, B12 = a * c + b * d;
  const double tr3 = j23 * (B11 + B22 + 1.0) / 3.0;
  const double p = 0.1 * m->k * (pow(J, 5) - pow(J, -5));
  s[0] = (m->mu * (j23 * B11 - tr3) + p) / J;
  s[1] = (m->mu * (j23 * B22 - tr3) + p) / J;
  s[2] = m->mu * j23 * B12 / J;
  s[3] = (m->mu * (j23 - tr3) + p) / J;
  return 0.5 * m->mu * (3.0 * tr3 - 3.0) + m->k / 50.0 * (pow(J, 5) + pow(J, -5) - 2.0);
}

double sph_material_wave_speed(const sph_material *m, double rho0) { return sqrt((m->k + 4.0 * m->mu / 3.0) / rho0); }

double sph_material_young(const sph_material *m) { return 9.0 * m->k * m->mu / (3.0 * m->k + m->mu); }
