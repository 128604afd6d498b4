/* Materials: map the plane-strain deformation gradient (and state) to stress and energy.
 * F is stored row-major in-plane, F = {F11, F12, F21, F22}, with F33 = 1 (SPEC section 1). */
#ifndef SPH_MATERIAL_H
#define SPH_MATERIAL_H

#include <stddef.h>

enum sph_material_kind { SPH_MAT_NEOHOOKE = 0, SPH_MAT_MAXWELL = 1 };

typedef struct {
  enum sph_material_kind kind;
  double mu, k;  /* shear and bulk modulus */
  double eta;    /* Maxwell viscosity; HUGE_VAL: no flow */
} sph_material;

/* Maxwell state per particle: the inelastic Cauchy-Green tensor Ci (symmetric, det Ci = 1). In plane
 * strain it stays block diagonal, so four numbers hold all of it: {Ci11, Ci12, Ci22, Ci33}. */
#define SPH_MAXWELL_NSTATE 4

/* Neo-Hooke, eqs. (10)-(12). For each of n gradients: first Piola P (in-plane, same layout),
 * multiplied by scale[i] when scale is not NULL, and psi[i] when psi is not NULL.
 * Returns the index + 1 of the first gradient with J <= 0 or non-finite, 0 if none. */
size_t sph_material_neohooke_piola(const sph_material *m, size_t n, const double *F, const double *scale,
                                   double *P, double *psi);

/* Cauchy stress sigma = tau / J of eq. (11): s = {sxx, syy, sxy, szz}; returns psi (eq. 12). */
double sph_material_neohooke_cauchy(const sph_material *m, const double F[4], double s[4]);

/* Maxwell (Simo-Miehe), eqs. (13)-(14): P = F T~ with
 * T~ = mu C^-1 (Cbar Ci^-1)^D + k/10 (J^5 - J^-5) C^-1, psi = mu/2 (tr(Cbar Ci^-1) - 3) + k/50 (J^5 + J^-5 - 2).
 * Ci: SPH_MAXWELL_NSTATE numbers per gradient. Same conventions and return value as neo-Hooke. */
size_t sph_material_maxwell_piola(const sph_material *m, size_t n, const double *F, const double *Ci,
                                  const double *scale, double *P, double *psi);
/* sigma = F T~ F^T / J (eq. 17), s = {sxx, syy, sxy, szz}; returns psi. */
double sph_material_maxwell_cauchy(const sph_material *m, const double F[4], const double Ci[4], double s[4]);
/* Iteration-free update of eq. (16): Ci <- unimodular(Ci + dt mu / eta Cbar(F)), at the new F. */
void sph_material_maxwell_update(const sph_material *m, double dt, const double F[4], double Ci[4]);

/* Dispatch on m->kind; state is NULL for neo-Hooke. */
size_t sph_material_piola(const sph_material *m, size_t n, const double *F, const double *state,
                          const double *scale, double *P, double *psi);
double sph_material_cauchy(const sph_material *m, const double F[4], const double *state, double s[4]);
/* Numbers of state per particle (0 for neo-Hooke). */
int sph_material_nstate(const sph_material *m);

/* Longitudinal wave speed sqrt((k + 4 mu / 3) / rho0) (SPEC section 9). */
double sph_material_wave_speed(const sph_material *m, double rho0);

/* Young's modulus E = 9 k mu / (3 k + mu), the hourglass stiffness (SPEC section 2). */
double sph_material_young(const sph_material *m);

#endif
