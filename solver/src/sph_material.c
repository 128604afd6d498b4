#include "sph_material.h"

#include "sph_cbrt.h"

#include <float.h>
#include <math.h>
#include <string.h>

/* The stress loops run over blocks of this many gradients: J and J^(-1/3) for the block first, then
 * the rest in a loop without branches or calls (the compiler vectorises both). */
#define MATERIAL_BLOCK 64

/* the scale of a gradient without one */
static const double material_ones[MATERIAL_BLOCK] = {
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1,
    1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};

static inline int material_admissible(double J) { return (J > 0.0) & (J <= DBL_MAX); } /* J > 0, finite */

/* J = det F of n <= MATERIAL_BLOCK gradients and r = J^(-1/3) (sph_cbrt_inverse); a gradient with J <= 0 or
 * non-finite gets J = 1 (its stress is zeroed afterwards by material_reject). Returns the index + 1 of
 * the first such gradient, 0 if none. */
static size_t material_jacobians(size_t n, const double *F, double *J, double *r)
{
  int ok = 1;
  for (size_t i = 0; i < n; i++) {
    J[i] = F[4 * i] * F[4 * i + 3] - F[4 * i + 1] * F[4 * i + 2];
    ok &= material_admissible(J[i]);
  }
  size_t bad = 0;
  if (!ok)
    for (size_t i = n; i-- > 0;)
      if (!material_admissible(J[i])) {
        bad = i + 1;
        J[i] = 1.0;
      }
  for (size_t i = 0; i < n; i++)
    r[i] = sph_cbrt_inverse(J[i]);
  return bad;
}

/* P = 0 and psi = 0 (psi: NULL, none) for the gradients of the block with J <= 0 or non-finite */
static void material_reject(size_t n, const double *F, double *P, double *psi)
{
  for (size_t i = 0; i < n; i++)
    if (!material_admissible(F[4 * i] * F[4 * i + 3] - F[4 * i + 1] * F[4 * i + 2])) {
      P[4 * i] = P[4 * i + 1] = P[4 * i + 2] = P[4 * i + 3] = 0.0;
      if (psi)
        psi[i] = 0.0;
    }
}

/* eq. (11): tau = mu dev(Bbar) + k/10 (J^5 - J^-5) 1, P = tau F^-T; eq. (12): psi = mu/2 (tr Bbar - 3) + k/50 (J^5 + J^-5 - 2);
 * one block, J and r = J^(-1/3) given (with_psi: a compile-time constant at each call) */
static inline void neohooke_block(const sph_material *m, size_t n, const double *restrict F, const double *restrict J,
                                  const double *restrict r, const double *restrict scale, double *restrict P,
                                  double *restrict psi, const int with_psi)
{
  const double mu = m->mu, k10 = 0.1 * m->k;
  for (size_t i = 0; i < n; i++) {
    const double a = F[4 * i], b = F[4 * i + 1], cc = F[4 * i + 2], d = F[4 * i + 3], Ji = J[i];
    const double j23 = r[i] * r[i]; /* J^(-2/3) */
    const double B11 = a * a + b * b, B22 = cc * cc + d * d, B12 = a * cc + b * d;
    const double tr3 = j23 * (B11 + B22 + 1.0) / 3.0;
    const double J2 = Ji * Ji, J5 = J2 * J2 * Ji, Jm5 = 1.0 / J5;
    const double p = k10 * (J5 - Jm5);
    const double t11 = mu * (j23 * B11 - tr3) + p, t22 = mu * (j23 * B22 - tr3) + p, t12 = mu * j23 * B12;
    const double s = scale[i] / Ji; /* F^-T = (1/J) [[d, -c], [-b, a]] */
    P[4 * i] = s * (t11 * d - t12 * b);
    P[4 * i + 1] = s * (-t11 * cc + t12 * a);
    P[4 * i + 2] = s * (t12 * d - t22 * b);
    P[4 * i + 3] = s * (-t12 * cc + t22 * a);
    if (with_psi)
      psi[i] = 0.5 * mu * (3.0 * tr3 - 3.0) + 0.2 * k10 * (J5 + Jm5 - 2.0);
  }
}

/* one block of gradients, J and r = J^(-1/3) given; state: nstate numbers a gradient */
typedef void material_block_fn(const sph_material *m, size_t n, const double *F, const double *state, const double *J,
                               const double *r, const double *scale, double *P, double *psi);

/* the piola of a material by blocks of MATERIAL_BLOCK gradients: J and J^(-1/3), the block, then
 * the rejected gradients zeroed; returns the index + 1 of the first rejected, 0 if none */
static size_t material_piola_blocks(const sph_material *m, size_t n, const double *F, const double *state,
                                    const double *scale, double *P, double *psi, material_block_fn *block)
{
  const size_t ns = (size_t)m->type->nstate;
  size_t bad = 0;
  double J[MATERIAL_BLOCK], r[MATERIAL_BLOCK];
  for (size_t i0 = 0; i0 < n; i0 += MATERIAL_BLOCK) {
    const size_t nk = n - i0 < MATERIAL_BLOCK ? n - i0 : MATERIAL_BLOCK;
    const size_t b = material_jacobians(nk, F + 4 * i0, J, r);
    block(m, nk, F + 4 * i0, state ? state + ns * i0 : NULL, J, r, scale ? scale + i0 : material_ones, P + 4 * i0,
          psi ? psi + i0 : NULL);
    if (b) {
      material_reject(nk, F + 4 * i0, P + 4 * i0, psi ? psi + i0 : NULL);
      if (!bad)
        bad = i0 + b;
    }
  }
  return bad;
}

static void neohooke_blocks(const sph_material *m, size_t n, const double *F, const double *state, const double *J,
                            const double *r, const double *scale, double *P, double *psi)
{
  (void)state;
  if (psi)
    neohooke_block(m, n, F, J, r, scale, P, psi, 1);
  else
    neohooke_block(m, n, F, J, r, scale, P, NULL, 0);
}

static size_t neohooke_piola(const sph_material *m, size_t n, const double *F, const double *state,
                             const double *scale, double *P, double *psi)
{
  return material_piola_blocks(m, n, F, state, scale, P, psi, neohooke_blocks);
}

/* psi of eq. (12), the same operations as neohooke_piola */
static double neohooke_energy(const sph_material *m, const double F[4], const double *state)
{
  (void)state;
  const double a = F[0], b = F[1], c = F[2], d = F[3];
  const double J = a * d - b * c, r = sph_cbrt_inverse(J), j23 = r * r;
  const double B11 = a * a + b * b, B22 = c * c + d * d;
  const double tr3 = j23 * (B11 + B22 + 1.0) / 3.0;
  const double J2 = J * J, J5 = J2 * J2 * J, Jm5 = 1.0 / J5;
  return 0.5 * m->mu * (3.0 * tr3 - 3.0) + 0.2 * (0.1 * m->k) * (J5 + Jm5 - 2.0);
}

/* sigma = tau / J of eq. (11): s = {sxx, syy, sxy, szz}; returns psi (eq. 12) */
static double neohooke_cauchy(const sph_material *m, const double F[4], const double *state, double s[4])
{
  (void)state;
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

/* eqs. (13)-(14): P = F T~, T~ = mu C^-1 (Cbar Ci^-1)^D + k/10 (J^5 - J^-5) C^-1,
 * psi = mu/2 (tr(Cbar Ci^-1) - 3) + k/50 (J^5 + J^-5 - 2), with
 * C^-1 (Cbar Ci^-1)^D = J^(-2/3) [Ci^-1 - tr(C Ci^-1)/3 C^-1] on the in-plane block and the 33 entry;
 * one block, J and r = J^(-1/3) given (with_psi: a compile-time constant at each call) */
static inline void maxwell_block(const sph_material *m, size_t n, const double *restrict F, const double *restrict Ci,
                                 const double *restrict J, const double *restrict r, const double *restrict scale,
                                 double *restrict P, double *restrict psi, const int with_psi)
{
  const double mu = m->mu, k10 = 0.1 * m->k;
  for (size_t i = 0; i < n; i++) {
    const double a = F[4 * i], b = F[4 * i + 1], cc = F[4 * i + 2], d = F[4 * i + 3], Ji = J[i];
    const double j23 = r[i] * r[i];
    const double C11 = a * a + cc * cc, C12 = a * b + cc * d, C22 = b * b + d * d; /* C = F^T F */
    const double *q = Ci + 4 * i; /* {Ci11, Ci12, Ci22, Ci33} */
    const double dq = q[0] * q[2] - q[1] * q[1];
    const double i11 = q[2] / dq, i12 = -q[1] / dq, i22 = q[0] / dq, i33 = 1.0 / q[3]; /* Ci^-1 */
    const double tr3 = (C11 * i11 + 2.0 * C12 * i12 + C22 * i22 + i33) / 3.0;          /* tr(C Ci^-1)/3 */
    const double J2 = Ji * Ji, J5 = J2 * J2 * Ji, Jm5 = 1.0 / J5;
    const double p = k10 * (J5 - Jm5), iJ2 = 1.0 / J2;
    const double c11 = C22 * iJ2, c12 = -C12 * iJ2, c22 = C11 * iJ2; /* C^-1, det C = J^2 */
    const double s = scale[i];
    const double T11 = mu * j23 * (i11 - tr3 * c11) + p * c11;
    const double T12 = mu * j23 * (i12 - tr3 * c12) + p * c12;
    const double T22 = mu * j23 * (i22 - tr3 * c22) + p * c22;
    P[4 * i] = s * (a * T11 + b * T12); /* P = F T~ */
    P[4 * i + 1] = s * (a * T12 + b * T22);
    P[4 * i + 2] = s * (cc * T11 + d * T12);
    P[4 * i + 3] = s * (cc * T12 + d * T22);
    if (with_psi)
      psi[i] = 0.5 * mu * (3.0 * j23 * tr3 - 3.0) + 0.2 * k10 * (J5 + Jm5 - 2.0);
  }
}

static void maxwell_blocks(const sph_material *m, size_t n, const double *F, const double *Ci, const double *J,
                           const double *r, const double *scale, double *P, double *psi)
{
  if (psi)
    maxwell_block(m, n, F, Ci, J, r, scale, P, psi, 1);
  else
    maxwell_block(m, n, F, Ci, J, r, scale, P, NULL, 0);
}

static size_t maxwell_piola(const sph_material *m, size_t n, const double *F, const double *Ci,
                            const double *scale, double *P, double *psi)
{
  return material_piola_blocks(m, n, F, Ci, scale, P, psi, maxwell_blocks);
}

/* psi of eq. (14), the same operations as maxwell_piola */
static double maxwell_energy(const sph_material *m, const double F[4], const double *q)
{
  const double a = F[0], b = F[1], c = F[2], d = F[3];
  const double J = a * d - b * c, r = sph_cbrt_inverse(J), j23 = r * r;
  const double C11 = a * a + c * c, C12 = a * b + c * d, C22 = b * b + d * d;
  const double dq = q[0] * q[2] - q[1] * q[1];
  const double i11 = q[2] / dq, i12 = -q[1] / dq, i22 = q[0] / dq, i33 = 1.0 / q[3];
  const double tr3 = (C11 * i11 + 2.0 * C12 * i12 + C22 * i22 + i33) / 3.0;
  const double J2 = J * J, J5 = J2 * J2 * J, Jm5 = 1.0 / J5;
  return 0.5 * m->mu * (3.0 * j23 * tr3 - 3.0) + 0.2 * (0.1 * m->k) * (J5 + Jm5 - 2.0);
}

/* sigma = F T~ F^T / J (eq. 17), s = {sxx, syy, sxy, szz}; returns psi */
static double maxwell_cauchy(const sph_material *m, const double F[4], const double *Ci, double s[4])
{
  double P[4], psi;
  maxwell_piola(m, 1, F, Ci, NULL, P, &psi);
  const double J = F[0] * F[3] - F[1] * F[2];
  s[0] = (P[0] * F[0] + P[1] * F[1]) / J; /* sigma = P F^T / J */
  s[1] = (P[2] * F[2] + P[3] * F[3]) / J;
  s[2] = (P[0] * F[2] + P[1] * F[3]) / J;
  const double j23 = pow(J, -2.0 / 3.0);
  const double a = F[0], b = F[1], c = F[2], d = F[3], dq = Ci[0] * Ci[2] - Ci[1] * Ci[1];
  const double tr3 = ((a * a + c * c) * Ci[2] / dq - 2.0 * (a * b + c * d) * Ci[1] / dq + (b * b + d * d) * Ci[0] / dq +
                      1.0 / Ci[3]) / 3.0;
  s[3] = (m->mu * j23 * (1.0 / Ci[3] - tr3) + 0.1 * m->k * (pow(J, 5) - pow(J, -5))) / J; /* T33, F33 = 1 */
  return psi;
}

/* eq. (16), iteration-free: Ci(n+1) = det(A)^(-1/3) A, A = Ci(n) + dt mu / eta Cbar(n+1) */
static void maxwell_update(const sph_material *m, double dt, const double F[4], double *Ci)
{
  const double a = F[0], b = F[1], c = F[2], d = F[3];
  const double J = a * d - b * c, w = dt * m->mu / m->eta * pow(J, -2.0 / 3.0);
  double A[4] = {Ci[0] + w * (a * a + c * c), Ci[1] + w * (a * b + c * d), Ci[2] + w * (b * b + d * d), Ci[3] + w};
  const double f = sph_cbrt_inverse((A[0] * A[2] - A[1] * A[1]) * A[3]);
  for (int i = 0; i < 4; i++)
    Ci[i] = f * A[i];
}

const sph_material_type sph_material_neohooke = {
    .name = "neo-hooke", .nstate = 0, .piola = neohooke_piola, .update = NULL, .energy = neohooke_energy,
    .cauchy = neohooke_cauchy};

const sph_material_type sph_material_maxwell = {
    .name = "maxwell", .nstate = 4, .state0 = {1.0, 0.0, 1.0, 1.0}, .piola = maxwell_piola, .update = maxwell_update,
    .energy = maxwell_energy, .cauchy = maxwell_cauchy};

const sph_material_type *const sph_material_types[] = {&sph_material_neohooke, &sph_material_maxwell, NULL};

const sph_material_type *sph_material_type_find(const char *name)
{
  for (int i = 0; sph_material_types[i]; i++)
    if (!strcmp(sph_material_types[i]->name, name))
      return sph_material_types[i];
  return NULL;
}

double sph_material_wave_speed(const sph_material *m, double rho0) { return sqrt((m->k + 4.0 * m->mu / 3.0) / rho0); }

double sph_material_young(const sph_material *m) { return 9.0 * m->k * m->mu / (3.0 * m->k + m->mu); }
