/* The case schema (SPEC section 6): one parser of the INI case files for the solver, sph_bench and
 * the harness (its [thresholds] and [ladder] too), every key validated with file and line. */
#ifndef SPH_CASE_H
#define SPH_CASE_H

#include <stddef.h>
#include <stdio.h>

#define SPH_CASE_STR 256
#define SPH_CASE_LIST 16
#define SPH_EXACT_MODES 4 /* [exact] modes ux.k, uy.k, s.k, k = 1..4 */
#define SPH_CASE_NKEYS 128 /* at least the number of keys of the schema */
#define SPH_CASE_THRESHOLDS 64
#define SPH_CASE_MAX_OUTPUTS 10000000 /* output times of a run: the series is kept in memory */

enum sph_edge { SPH_EDGE_BOTTOM = 0, SPH_EDGE_RIGHT = 1, SPH_EDGE_TOP = 2, SPH_EDGE_LEFT = 3 };
enum sph_model_kind { SPH_MODEL_NEOHOOKE = 0, SPH_MODEL_MAXWELL = 1 };
enum sph_hourglass { SPH_HG_OFF = 0, SPH_HG_FORCE = 1, SPH_HG_PENALTY = 2 };
enum sph_deformation { SPH_DEFORMATION_REFERENTIAL = 0, SPH_DEFORMATION_RATE = 1, SPH_DEFORMATION_UPDATED = 2 };
/* rate form: h fixed, or h_a = h sqrt(J_a) (the current volume), or h_a = h lambda_max(F_a) */
enum sph_smoothing { SPH_SMOOTHING_FIXED = 0, SPH_SMOOTHING_VOLUME = 1, SPH_SMOOTHING_STRETCH = 2 };
enum sph_force_form { SPH_FORCE_ADJOINT = 0, SPH_FORCE_COLLOCATION = 1 };

/* [thresholds] <metric>[.<particles>] = bound; particles 0: every resolution */
typedef struct {
  char metric[32];
  long particles;
  double bound;
} sph_case_threshold_entry;

typedef struct {
  char path[SPH_CASE_STR];
  /* [case] */
  char name[64]; /* one word */
  char description[SPH_CASE_STR], suites[SPH_CASE_STR];
  /* [geometry] */
  double W, H;
  char clamped_str[SPH_CASE_STR];
  int clamped[4]; /* indexed by enum sph_edge */
  int free_body;  /* no edge clamped */
  /* [material] */
  int model;
  char model_str[SPH_CASE_STR];
  double rho0, mu, k, eta; /* eta = inf (the default): no viscosity, neo-Hooke */
  /* [initial]: expressions in X and Y */
  char ux[SPH_CASE_STR], uy[SPH_CASE_STR], vx[SPH_CASE_STR], vy[SPH_CASE_STR];
  /* [time] */
  double t_end, dt_out, cfl, dt_fixed; /* dt_fixed > 0 replaces the CFL rule */
  /* [probes] */
  double probe_u[2], probe_s[2];
  /* [sph] */
  int particles[SPH_CASE_LIST], n_particles;
  char kernels[SPH_CASE_STR], kernel_str[SPH_CASE_STR], hourglass_str[SPH_CASE_STR];
  int kernel; /* enum sph_kernel_mode of sph_correct.h: the index in standard|corrected|corrected-fd */
  char kernel_function[SPH_CASE_STR]; /* W(q): a sph_kernel_type of sph_kernel.h by name */
  int hourglass;
  double kh, fd_dh, hg_coeff;
  int clamp_layers;
  char deformation_str[SPH_CASE_STR], force_str[SPH_CASE_STR];
  int deformation, force; /* enum sph_deformation, enum sph_force_form */
  double skin;            /* rate and updated forms: Verlet skin as a fraction of h */
  double update_stretch;  /* updated form: the stretch since the reference that moves it */
  char rate_update_str[SPH_CASE_STR];
  char rate_kernels_str[SPH_CASE_STR];
  int rate_kernels_step;  /* rate form: 1 the current kernels of a step's first right-hand side serve its others */
  char operator_str[SPH_CASE_STR]; /* referential form: auto (the lattice stencil where it applies) | general (CSR rows) */
  int operator_general;            /* 1: the general CSR operator everywhere */
  char smoothing_str[SPH_CASE_STR];
  int smoothing;          /* enum sph_smoothing */
  double referential_band; /* rate form: rows this near the set (h or length) keep the reference kernels */
  char referential_band_set_str[SPH_CASE_STR];
  int referential_band_corners; /* 1: the set is the clamped-free corners, 0: the clamped particles */
  char referential_band_unit_str[SPH_CASE_STR];
  int referential_band_length; /* 1: referential_band is a reference length, 0: in units of h */
  char traction_str[SPH_CASE_STR]; /* exact cases: how the traction becomes nodal forces */
  int traction_operator;           /* 1: operator (the gradient's own boundary flux), 0: trapezoid */
  /* the variants study (harness, label paper): lists of kernels, deformation and force forms */
  char variants_kernels[SPH_CASE_STR], variants_deformation[SPH_CASE_STR], variants_force[SPH_CASE_STR];
  double variants_band; /* the referential band of the variants <form>-band */
  char variants_band_unit_str[SPH_CASE_STR]; /* its unit: h or length */
  int rate_exp;           /* rate form: F <- exp(dt L) F in each Euler substep (first order in RK3) */
  /* [exact]: a manufactured solution u*(X, t) = sum_k s_k(t) phi_k(X), phi_k = (ux.k, uy.k) in X and Y,
   * s.k in t; an empty mode is unused. exact_modes = 0: no [exact] section. */
  char ex_ux[SPH_EXACT_MODES][SPH_CASE_STR], ex_uy[SPH_EXACT_MODES][SPH_CASE_STR], ex_s[SPH_EXACT_MODES][SPH_CASE_STR];
  int exact_modes, exact_mode[SPH_EXACT_MODES]; /* the modes in use, by index into ex_* */
  /* [fem] */
  int meshes[SPH_CASE_LIST], n_meshes, paper_mesh, paper_steps, steps, newton_max;
  char scheme[SPH_CASE_STR];
  char fem_gold[SPH_CASE_STR]; /* how make reference makes the gold: study | two-level */
  char fem_gold_levels[SPH_CASE_STR]; /* study: its levels "m:N m:N ..." ("": the recipe in reference/CMakeLists.txt) */
  char fem_gold_quad[SPH_CASE_STR];   /* study: the quadrature of stress, energy and tangent, 2, 5 or s (selective) */
  char fem_gold_graded_levels[SPH_CASE_STR]; /* study: a graded ladder's levels "m:N ..." ("": none) */
  double fem_gold_grading;             /* study: that ladder's largest/smallest cell ratio */
  int fem_gold_graded_corners;         /* study: the corners it is graded towards (run-fem --corners) */
  char fem_linear_solver[SPH_CASE_STR]; /* Newton's linear solver: cg | umfpack */
  char fem_tangent[SPH_CASE_STR];     /* Newton's tangent: step (at each predictor) | keep (across steps) */
  double newton_tol;
  /* [ladder]: refinement levels of the harness (labels nightly, paper) */
  int ladder_particles[SPH_CASE_LIST], n_ladder_particles, ladder_long[SPH_CASE_LIST], n_ladder_long;
  int ladder_meshes[SPH_CASE_LIST], n_ladder_meshes, ladder_steps[SPH_CASE_LIST], n_ladder_steps;
  char ladder_kernels[SPH_CASE_STR], ladder_grading[SPH_CASE_STR];
  char ladder_expected[SPH_CASE_STR], ladder_fem_expected[SPH_CASE_STR]; /* "metric=order, ..." */
  int ladder_fit_from;
  /* [period]: the oscillation rows of the harness (SPEC section 7) */
  char period_component[SPH_CASE_STR]; /* none | ux | uy: the probe displacement component */
  char period_theory[SPH_CASE_STR];    /* none | euler-bernoulli: a second reference, the linear cantilever */
  /* [fields]: the field comparison on the grid X_i = i W/(nx-1), Y_j = j H/(ny-1) (0 x 0: none), at every
   * fields_every-th output time; fields_maps: the times of the error maps (field times) */
  int fields_nx, fields_ny, fields_every;
  double fields_maps[SPH_CASE_LIST];
  int n_fields_maps;
  double fields_corner_radius; /* grid points this close to a clamped-free corner are left out of the norms */
  /* [thresholds] */
  double window; /* accuracy metrics over t <= window; NaN: the full run */
  int n_thresholds;
  sph_case_threshold_entry thresholds[SPH_CASE_THRESHOLDS];
  char expect_fail[SPH_CASE_STR]; /* kernels whose failures are expected */
  /* where each key of the schema came from: its line, -1 the command line, 0 the default */
  int key_line[SPH_CASE_NKEYS];
} sph_case;

/* The metrics a threshold may name, NULL-terminated. */
extern const char *const sph_case_metrics[];

/* Reads and validates path, then applies overrides ("section.key=value", n_set of them).
 * On error returns non-zero with sph_error_message() naming file, line and key. */
int sph_case_load(sph_case *c, const char *path, int n_set, char *const *set);
/* The same from an open stream; path names it in the messages. */
int sph_case_load_stream(sph_case *c, FILE *f, const char *path, int n_set, char *const *set);

/* Particle grid nx x ny with equal spacing for a total of n particles on the W x H rectangle. */
int sph_case_grid(const sph_case *c, int n, int *nx, int *ny);

/* Writes every parameter as "# key: value" lines (the run's metadata). */
void sph_case_print(const sph_case *c, void *file);

/* 1 when [section] key was given in the file or with --set (not a default). */
int sph_case_given(const sph_case *c, const char *section, const char *key);
/* Where [section] key came from, into buf: "FILE:LINE", "FILE (set on the command line)" or "FILE (default)". */
const char *sph_case_where(const sph_case *c, const char *section, const char *key, char *buf, size_t len);

/* The bound of [thresholds] metric.particles, else metric, else NaN. */
double sph_case_threshold(const sph_case *c, const char *metric, long particles);
/* 1 when kernel is listed in [thresholds] expect_fail. */
int sph_case_expect_fail(const sph_case *c, const char *kernel);
/* NULL if the solver takes [sph] deformation, force and hourglass (their names as in a case file) with a referential
 * band (band: referential_band > 0) or without, else the rule they break ("[sph] ... needs ..."): sphsolid refuses
 * what this refuses, and the harness asks for nothing else */
const char *sph_case_refusal(const char *deformation, const char *force, int band, const char *hourglass);

/* sph_case_load into a new case without overrides; free with sph_case_free. */
int sph_case_read(const char *path, sph_case **out);
void sph_case_free(sph_case *c);

/* Evaluates an [initial] expression at (X, Y); the text must have been validated by sph_case_load. */
typedef struct sph_expr sph_expr;
sph_expr *sph_expr_alloc(const char *text);
double sph_expr_eval(const sph_expr *e, double X, double Y);
void sph_expr_free(sph_expr *e);

#endif
