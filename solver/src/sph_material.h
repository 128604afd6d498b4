/* Materials: map the plane-strain deformation gradient (and state) to stress and energy.
 * F is stored row-major in-plane, F = {F11, F12, F21, F22}, with F33 = 1 (SPEC section 1). */
#ifndef SPH_MATERIAL_H
#define SPH_MATERIAL_H

#include <stddef.h>

typedef struct {
  double mu, k;  /* shear and bulk modulus */
  double eta;    /* Maxwell viscosity; HUGE_VAL: elastic */
} sph_material;

/* Neo-Hooke, eqs. (10)-(12). For each of n gradients: first Piola P (in-plane, same layout),
 * multiplied by scale[i] when scale is not NULL, and psi[i] when psi is not NULL.
 * Returns the index + 1 of the first gradient with J <= 0 or non-finite, 0 if none. */
size_t sph_material_neohooke_piola(const sph_material *m, size_t n, const double *F, const double *scale,
                                   double *P, double *psi);

/* Cauchy stress sigma = tau / J of eq. (11): s = {sxx, syy, sxy, szz}; returns psi (eq. 12). */
double sph_material_neohooke_cauchy(const sph_material *m, const double F[4], double s[4]);

/* Longitudinal wave speed sqrt((k + 4 mu / 3) / rho0) (SPEC section 9). */
double sph_material_wave_speed(const sph_material *m, double rho0);

/* Young's modulus E = 9 k mu / (3 k + mu), the hourglass stiffness (SPEC section 2). */
double sph_material_young(const sph_material *m);

#endif
