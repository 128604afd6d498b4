/* Materials: map the plane-strain deformation gradient (and state) to stress and energy.
 * F is stored row-major in-plane, F = {F11, F12, F21, F22}, with F33 = 1 (SPEC section 1).
 * Each material is a type table (like GSL's gsl_odeiv2_step_type), selected once; the model calls
 * it through sph_material_piola, sph_material_update and sph_material_energy. */
#ifndef SPH_MATERIAL_H
#define SPH_MATERIAL_H

#include <stddef.h>

typedef struct sph_material_type sph_material_type;

typedef struct {
  const sph_material_type *type;
  double mu, k;  /* shear and bulk modulus */
  double eta;    /* Maxwell viscosity; HUGE_VAL: no flow */
} sph_material;

#define SPH_MATERIAL_MAXSTATE 4 /* state numbers per particle, at most */

struct sph_material_type {
  const char *name;                      /* as in [material] model */
  int nstate;                            /* state numbers per particle */
  double state0[SPH_MATERIAL_MAXSTATE];  /* the state of the undeformed material */
  /* For each of n gradients F (state: nstate numbers each, NULL if nstate = 0): the first Piola
   * stress P (in-plane, the layout of F) times scale[i] when scale is not NULL, and psi[i] when psi
   * is not NULL. Returns the index + 1 of the first gradient with J <= 0 or non-finite (its P and
   * psi are 0), 0 if none. */
  size_t (*piola)(const sph_material *m, size_t n, const double *F, const double *state, const double *scale,
                  double *P, double *psi);
  /* The state after a step dt ending at F, in place; NULL: no state. */
  void (*update)(const sph_material *m, double dt, const double F[4], double *state);
  /* psi(F, state) per reference volume. */
  double (*energy)(const sph_material *m, const double F[4], const double *state);
  /* Cauchy stress s = {sxx, syy, sxy, szz} (eq. 11, eq. 17) by the material's own formula; returns
   * psi. Derived from piola instead (sigma = P F^T / J) the output's small stress components
   * change by up to 1e-8 relative (rounding, amplified by the cancellation of pressure and
   * deviator), so each material keeps it. */
  double (*cauchy)(const sph_material *m, const double F[4], const double *state, double s[4]);
};

/* Neo-Hooke, eqs. (10)-(12); no state. */
extern const sph_material_type sph_material_neohooke;
/* Maxwell (Simo-Miehe), eqs. (13)-(17). The state is the inelastic Cauchy-Green tensor Ci
 * (symmetric, det Ci = 1); in plane strain it stays block diagonal: {Ci11, Ci12, Ci22, Ci33}. */
extern const sph_material_type sph_material_maxwell;
/* Every material, NULL-terminated. */
extern const sph_material_type *const sph_material_types[];

/* The type named name, NULL if none. */
const sph_material_type *sph_material_type_find(const char *name);

static inline size_t sph_material_piola(const sph_material *m, size_t n, const double *F, const double *state,
                                        const double *scale, double *P, double *psi)
{
  return m->type->piola(m, n, F, state, scale, P, psi);
}
static inline double sph_material_energy(const sph_material *m, const double F[4], const double *state)
{
  return m->type->energy(m, F, state);
}
static inline double sph_material_cauchy(const sph_material *m, const double F[4], const double *state, double s[4])
{
  return m->type->cauchy(m, F, state, s);
}
/* No-op for a material without state. */
static inline void sph_material_update(const sph_material *m, double dt, const double F[4], double *state)
{
  if (m->type->update)
    m->type->update(m, dt, F, state);
}
static inline int sph_material_nstate(const sph_material *m) { return m->type->nstate; }

/* Longitudinal wave speed sqrt((k + 4 mu / 3) / rho0) (SPEC section 9). */
double sph_material_wave_speed(const sph_material *m, double rho0);

/* Young's modulus E = 9 k mu / (3 k + mu), the hourglass stiffness (SPEC section 2). */
double sph_material_young(const sph_material *m);

#endif
