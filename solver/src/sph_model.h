/* The semi-discrete SPH system (SPEC section 2): referential deformation gradient (eq. 8),
 * internal force as the adjoint of the gradient operator, hourglass control, energies.
 * State y = [u (2 nb), v (2 nb), W_hg, W_ext], nb body particles; fixed particles keep u = v = 0. */
#ifndef SPH_MODEL_H
#define SPH_MODEL_H

#include "sph_case.h"
#include "sph_correct.h"
#include "sph_lattice.h"
#include "sph_material.h"

typedef struct {
  double F, stress, force, hg; /* seconds spent per phase of the right-hand side */
  double step;                 /* seconds in the integrator, right-hand sides included */
  long rhs_calls;
} sph_timers;

struct sph_load;

typedef struct {
  sph_lattice *lat;
  int nb;                 /* body particles */
  double h, rho0;
  enum sph_kernel_mode kernel;
  int hourglass;          /* enum sph_hourglass */
  double hg_coeff, E_young;
  sph_material mat;
  double *m;              /* masses rho0 V, nb */
  /* gradient operator over body particles, self excluded (CSR) */
  int *start, *idx;
  int *upper;             /* first entry of a's list with b > a (lists are in index order) */
  double *g;              /* entry a->b: V_b grad W~_b(X_a) */
  double *gT;             /* entry a->b: V_a grad W~_a(X_b), the transposed operator */
  double *S;              /* S_a = sum_{b != a} V_b grad W~_b(X_a), layers included */
  double *kp;             /* g E V_a V_b W_ab / |X_ab|^2, plain reference kernel */
  int *rev;               /* entry a->b: the index of entry b->a */
  double *hs;             /* entry a->b: Ganzenmueller pair scalar (symmetric) */
  /* scratch */
  double *F, *Pi;         /* F_a and Pi_a = V_a P_a (+ dU_hg/dF_a), 4 nb each */
  double *psi, *uhg;      /* per-particle energy densities */
  double *fdir;           /* direct penalty force, 2 nb */
  double *res;            /* hourglass residual per particle (diagnostics) */
  double *x;              /* current positions, 2 nb, set with F */
  int nstate;             /* material state numbers per particle (Maxwell: Ci) */
  double *state, *psi_new;
  /* deformation and force forms (enum sph_deformation, enum sph_force_form) */
  int deformation, force;
  size_t iwhg;            /* index of W_hg in the state; W_ext follows it */
  struct sph_load *load;  /* external loads of an exact case, NULL: none */
  /* rate form: Verlet list over all lattice points, current kernel gradients, L */
  double skin;            /* absolute skin distance */
  int *vl_start, *vl_idx, *vl_tr; /* CSR; vl_tr: index of the reverse entry, -1 for layers */
  size_t vl_cap;
  double *vl_g;           /* entry a->b: V_b grad W~_b(x_a) in the current configuration */
  double *vl_x;           /* positions at the last build, 2 nb */
  double *Scur, *L, *Vcur, *Sig; /* S_a, L_a, V_a = J V0, V_a sigma_a */
  double *pos;            /* all lattice positions, 2 n */
  double fd_dh;
  int rate_exp;           /* 1: F <- exp(dt L) F in every Euler substep; 0: dF/dt = L F in the RK3 */
  long rebuilds;
  int bad_particle;       /* set when J <= 0 */
  sph_timers timers;
} sph_model;

sph_model *sph_model_alloc(const sph_case *c, int nx, int ny);
void sph_model_free(sph_model *m);

size_t sph_model_state_size(const sph_model *m);
/* y from the case's initial expressions. */
int sph_model_init_state(const sph_model *m, const sph_case *c, double *y);

/* dy/dt; the rhs callback of the integrator (params = sph_model). */
int sph_model_rhs(double t, const double *y, double *dydt, void *params);
/* The integrator's Euler substep for this model (NULL: plain y + dt f). */
typedef void (*sph_model_euler_fn)(double dt, const double *y, const double *k, double *out, void *params);
sph_model_euler_fn sph_model_euler(const sph_model *m);

/* The deformation gradient into m->F (and current positions into m->x): eq. (8) in the
 * referential form, the state's F in the rate form. */
void sph_model_deformation(sph_model *m, const double *u);

/* After a step: the material state update (eq. 16) at the new F; dD = the step's dissipation. */
int sph_model_update_state(sph_model *m, const double *y, double dt, double *dD);

typedef struct {
  double K, U, Uhg, Whg, E; /* E = K + U + Uhg */
  double Wext;              /* work of the external loads */
  double hg, hg_median;     /* hourglass indicator: max and median over particles of the local-fit residual */
  double Px, Py, Lz;        /* linear and angular momentum */
} sph_diag;

int sph_model_diagnose(sph_model *m, const double *y, sph_diag *d);
/* Kernel-weighted residual of the local linear fit at particle a (a strain). */
double sph_model_hg_residual(const sph_model *m, const double *u, int a);

#endif
