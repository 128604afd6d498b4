/* The semi-discrete SPH system (SPEC section 2) on the particle lattice: physics parameters in,
 * dy/dt, energies and diagnostics out. The deformation form (sph_form.h) and the material
 * (sph_material.h) are type tables chosen once from the parameters.
 * State y = [u (2 nb), v (2 nb), F (form->nF nb), W_hg, W_ext], nb body particles; fixed particles
 * keep u = v = 0. */
#ifndef SPH_MODEL_H
#define SPH_MODEL_H

#include <stddef.h>

#include "sph_case.h" /* the enums of the [sph] options: enum sph_hourglass, enum sph_force_form */
#include "sph_form.h"
#include "sph_hourglass.h"
#include "sph_lattice.h"
#include "sph_material.h"
#include "sph_operator.h"

/* The physics of a run: body, material, discretisation. */
typedef struct {
  double W, H;
  int clamped[4];   /* indexed by enum sph_edge */
  int clamp_layers; /* fixed rows outside each clamped edge */
  double rho0;
  sph_material mat;
  enum sph_kernel_mode kernel;
  const sph_kernel_type *kernel_function; /* W(q): [sph] kernel_function */
  double kh, fd_dh; /* h = kh dx; corrected-fd: dh / h */
  int hourglass;    /* enum sph_hourglass */
  double hg_coeff;
  const sph_form_type *form;
  int force;        /* enum sph_force_form */
  double skin;      /* rate and updated forms: Verlet skin as a fraction of h */
  double update_stretch; /* updated form: the stretch since the reference that moves it */
  int rate_kernels_step; /* rate form: 1 the current kernels of a step's first right-hand side serve its others */
  int rate_scatter_min; /* rate form: from this many body particles the adjoint force by the rows that hold its
                         * terms (SPH_RATE_SCATTER_MIN; the same numbers either way, so not a case key) */
  int operator_general; /* referential form: 1 forces the general CSR path (no lattice stencil) */
  int smoothing;    /* rate and updated forms: enum sph_smoothing (sph_case.h) */
  double referential_band; /* rate form: rows this near the set (h or length) keep the reference kernels */
  int referential_band_corners; /* 1: the set is the clamped-free corners, 0: the clamped particles */
  int referential_band_length;  /* 1: referential_band is a reference length, 0: in units of h */
} sph_physics;

/* The rate form's adjoint force by the rows that hold its terms (no transposed entries to write at the build
 * or to read after it: 20 bytes a list entry instead of 36) from this many body particles, the force
 * gathered by rows below it: the same numbers bit for bit. Measured (README, "The rate form", "Speed"), band
 * `step`, scattered over gathered: one thread 0.985 at 9801, 1.006 at 12321, 1.10 at 14641, 1.11 at 25921;
 * two threads 0.971 at 12321, 0.984 at 14641, 1.09 at 25921; 0-8 % slower at 1681 and 6561. */
#ifndef SPH_RATE_SCATTER_MIN /* -DSPH_RATE_SCATTER_MIN=N: another threshold, for measuring it */
#define SPH_RATE_SCATTER_MIN 14000
#endif

typedef struct {
  double F, stress, force, hourglass; /* seconds spent per phase of the right-hand side */
  double step;                 /* seconds in the integrator, right-hand sides included */
  long rhs_calls;
  long rebuilds;               /* neighbour-list builds (rate and updated forms) */
  long reference_updates;      /* updated form: moves of the reference configuration */
  long lattice_calls;          /* right-hand sides by the lattice path (referential form, sph_stencil.h) */
  long hg_stencil_calls;       /* rate and updated forms: right-hand sides with the hourglass force by the stencil */
} sph_timers;

typedef struct sph_model {
  sph_physics p;
  sph_lattice *lat;
  int nb;           /* body particles */
  double h;
  double *mass;     /* rho0 V_a */
  sph_operator *ref; /* the reference gradient operator */
  sph_hourglass *hourglass; /* its data; the mode is p.hourglass */
  void *form_data;  /* the deformation form's own data */
  /* per body particle, from the last evaluation */
  double *F, *x;    /* deformation gradient, current position */
  double *Pi;       /* V_a P(F_a) (+ dU_hg/dF_a) */
  double *psi;      /* energy density */
  int nstate;       /* material state numbers per particle */
  double *state, *psi_new;
  size_t whg_index; /* W_hg in the state; W_ext follows it */
  sph_timers timers;
} sph_model;

/* NULL with sph_error_message() set. */
sph_model *sph_model_alloc(const sph_physics *p, int nx, int ny);
void sph_model_free(sph_model *m);

size_t sph_model_state_size(const sph_model *m);
/* The state at rest: u = v = 0, F = 1, W_hg = W_ext = 0. */
void sph_model_init_state(const sph_model *m, double *y);

/* dy/dt without external loads (dW_ext/dt = 0); the rhs callback of the integrator (params = sph_model). */
int sph_model_rhs(double t, const double *y, double *dydt, void *params);
/* The integrator's Euler substep of this model (params = sph_model), NULL: plain y + dt f. */
typedef void (*sph_model_euler_fn)(double dt, const double *y, const double *k, double *out, void *params);
sph_model_euler_fn sph_model_euler(const sph_model *m);

/* The deformation gradient into m->F and the current positions into m->x (the form's rule). */
void sph_model_deformation(sph_model *m, const double *y);
/* Pi_a = V_a P(F_a), and psi_a when psi is not NULL; SPH_EJAC with the first bad particle in *bad. */
int sph_model_stress(sph_model *m, double *psi, int *bad);

/* After a step: the material state update (eq. 16) at the new F, dD = the step's dissipation; then the
 * form's own update (sph_form_type.step). */
int sph_model_update_state(sph_model *m, const double *y, double dt, double *dD);

typedef struct {
  double K, U, Uhg, Whg, E; /* E = K + U + Uhg */
  double Wext;              /* work of the external loads */
  double hg_max, hg_median; /* hourglass indicator: max and median over particles of the local-fit residual */
  double Px, Py, Lz;        /* linear and angular momentum */
} sph_diag;

int sph_model_diagnose(sph_model *m, const double *y, sph_diag *d);
/* The Cauchy stress (xx, yy, xy, zz) of body particle a at m->F and the material state (eqs. 11, 17):
 * what the probes, the field file and the snapshots report. */
static inline void sph_model_cauchy(const sph_model *m, int a, double s[4])
{
  sph_material_cauchy(&m->p.mat, m->F + 4 * a, m->nstate ? m->state + m->nstate * a : NULL, s);
}
/* The hourglass indicator at particle a (sph_hourglass_residual), m->F being that of u. */
double sph_model_hg_residual(const sph_model *m, const double *u, int a);
/* The lattice stencil of the reference operator (sph_stencil_alloc) for a form's lattice sweeps; with the
 * hourglass force, its scalars move to the stencil's per-pair planes (sph_hourglass_use_lattice). NULL with
 * *rc = SPH_OK where no stencil applies; NULL with *rc = SPH_ENOMEM (the message set) when out of memory. */
sph_stencil *sph_model_stencil_alloc(sph_model *m, int *rc);
/* The stencil force rows of the reference operator and their hourglass stiffness released
 * (sph_stencil_release), for a form whose right-hand side reads them by st only, but the rows with keep[a]
 * (NULL: none), which it reads itself. */
int sph_model_stencil_release(sph_model *m, sph_stencil *st, const unsigned char *keep);

#endif
