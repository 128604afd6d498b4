/* A benchmark case read from an INI file (SPEC section 6), validated key by key.
 * I/O edge: nothing else in the library reads files. */
#ifndef SPH_CASE_H
#define SPH_CASE_H

#include <stddef.h>

#include "sph_correct.h"

#define SPH_CASE_STR 256
#define SPH_CASE_LIST 16
#define SPH_EXACT_MODES 4 /* [exact] modes ux.k, uy.k, s.k, k = 1..4 */

enum sph_edge { SPH_EDGE_BOTTOM = 0, SPH_EDGE_RIGHT = 1, SPH_EDGE_TOP = 2, SPH_EDGE_LEFT = 3 };
enum sph_model_kind { SPH_MODEL_NEOHOOKE = 0, SPH_MODEL_MAXWELL = 1 };
enum sph_hourglass { SPH_HG_OFF = 0, SPH_HG_FORCE = 1, SPH_HG_PENALTY = 2 };
enum sph_deformation { SPH_DEFORMATION_REFERENTIAL = 0, SPH_DEFORMATION_RATE = 1 };
enum sph_force_form { SPH_FORCE_ADJOINT = 0, SPH_FORCE_COLLOCATION = 1 };

typedef struct {
  char path[SPH_CASE_STR];
  /* [case] */
  char name[SPH_CASE_STR], description[SPH_CASE_STR], suites[SPH_CASE_STR];
  /* [geometry] */
  double W, H;
  char clamped_str[SPH_CASE_STR];
  int clamped[4]; /* indexed by enum sph_edge */
  /* [material] */
  int model;
  char model_str[SPH_CASE_STR];
  double rho0, mu, k, eta; /* eta = 0: no viscosity */
  /* [initial]: expressions in X and Y */
  char ux[SPH_CASE_STR], uy[SPH_CASE_STR], vx[SPH_CASE_STR], vy[SPH_CASE_STR];
  /* [time] */
  double t_end, dt_out, cfl, dt_fixed; /* dt_fixed > 0 replaces the CFL rule */
  /* [probes] */
  double probe_u[2], probe_s[2];
  /* [sph] */
  int particles[SPH_CASE_LIST], n_particles;
  char kernels[SPH_CASE_STR], kernel_str[SPH_CASE_STR], hourglass_str[SPH_CASE_STR];
  enum sph_kernel_mode kernel;
  int hourglass;
  double kh, fd_dh, hg_coeff;
  int clamp_layers;
  char deformation_str[SPH_CASE_STR], force_str[SPH_CASE_STR];
  int deformation, force; /* enum sph_deformation, enum sph_force_form */
  double skin;            /* rate form: Verlet skin as a fraction of h */
  char rate_update_str[SPH_CASE_STR];
  char traction_str[SPH_CASE_STR]; /* exact cases: how the traction becomes nodal forces */
  int traction_operator;           /* 1: operator (the gradient's own boundary flux), 0: trapezoid */
  /* the variants study (harness, label paper): lists of kernels, deformation and force forms */
  char variants_kernels[SPH_CASE_STR], variants_deformation[SPH_CASE_STR], variants_force[SPH_CASE_STR];
  int rate_exp;           /* rate form: F <- exp(dt L) F in each Euler substep (first order in RK3) */
  /* [exact]: a manufactured solution u*(X, t) = sum_k s_k(t) phi_k(X), phi_k = (ux.k, uy.k) in X and Y,
   * s.k in t; an empty mode is unused. exact_modes = 0: no [exact] section. */
  char ex_ux[SPH_EXACT_MODES][SPH_CASE_STR], ex_uy[SPH_EXACT_MODES][SPH_CASE_STR], ex_s[SPH_EXACT_MODES][SPH_CASE_STR];
  int exact_modes, exact_mode[SPH_EXACT_MODES]; /* the modes in use, by index into ex_* */
  /* [fem] */
  int meshes[SPH_CASE_LIST], n_meshes, paper_mesh, paper_steps, steps, newton_max;
  char scheme[SPH_CASE_STR];
  double newton_tol;
} sph_case;

/* Reads and validates path, then applies overrides ("section.key=value", n_set of them).
 * On error returns non-zero with sph_error_message() naming file, line and key. */
int sph_case_load(sph_case *c, const char *path, int n_set, char *const *set);

/* Particle grid nx x ny with equal spacing for a total of n particles on the W x H rectangle. */
int sph_case_grid(const sph_case *c, int n, int *nx, int *ny);

/* Writes every parameter as "# key: value" lines (the run's metadata). */
void sph_case_print(const sph_case *c, void *file);

/* Writes the FreeFEM include of the case (reference/ reads it). */
int sph_case_write_freefem(const sph_case *c, void *file);

/* Evaluates an [initial] expression at (X, Y); expr must have been validated by sph_case_load. */
typedef struct sph_expr sph_expr;
sph_expr *sph_expr_alloc(const char *text);
double sph_expr_eval(const sph_expr *e, double X, double Y);
void sph_expr_free(sph_expr *e);

#endif
