/* One SPH run of a case at one resolution: the physics and loads from the case, the time loop
 * with exact output times, probes, energies, failure checks (NaN, J <= 0). Results are kept in
 * memory; snapshots go to the caller's callback, sph_output writes the rest. */
#ifndef SPH_RUN_H
#define SPH_RUN_H

#include "sph_case.h"
#include "sph_load.h"
#include "sph_model.h"
#include "sph_rk3.h"

/* Columns of a time series; an exact case adds the field errors from SPH_EU_L2 on (sph_load_errors). */
enum sph_col {
  SPH_T, SPH_UX, SPH_UY, SPH_SXX, SPH_SYY, SPH_SXY, SPH_SZZ, SPH_K, SPH_U, SPH_D, SPH_WHG, SPH_E, SPH_HGMAX,
  SPH_HGMED, SPH_UHG, SPH_PX, SPH_PY, SPH_LZ, SPH_WEXT, SPH_EU_L2, SPH_NCOL = SPH_EU_L2 + 12
};
#define SPH_NCOL_BASE SPH_EU_L2
extern const char *const sph_col_names[SPH_NCOL];

typedef struct {
  int nrows, ncol; /* ncol: SPH_NCOL for an exact case, else SPH_NCOL_BASE */
  double *rows;    /* nrows x SPH_NCOL */
  long steps;
  double dt_nominal, dt_min, dt_max, wall;
  int nx, ny, threads;
  char probe_u[128], probe_s[128]; /* how each probe was evaluated */
  sph_timers timers;
  long rebuilds; /* rate and updated forms: Verlet-list builds */
  long reference_updates; /* updated form: moves of the reference */
} sph_series;

/* A snapshot of output time number k at time t; a non-zero return stops the run with that code. */
typedef int (*sph_run_snapshot_fn)(void *ctx, int k, const sph_model *m, const double *y, double t);

typedef struct {
  int progress;                 /* progress lines on stderr */
  sph_run_snapshot_fn snapshot; /* called at output times, NULL: none */
  void *snapshot_ctx;
  int snapshot_every;           /* every k-th output time */
  sph_run_snapshot_fn fields;   /* called at every output time, before the snapshot (the field file), NULL: none */
  void *fields_ctx;
} sph_run_opts;

/* The physics of case c (p->form and p->mat.type from its options). SPH_EINVAL naming the case's
 * keys if they do not go together. */
int sph_run_physics(const sph_case *c, sph_physics *p);
/* y at t = 0: the case's [initial] expressions, or u* of its [exact] solution (l not NULL). */
int sph_run_initial_state(const sph_case *c, const sph_model *m, const sph_load *l, double *y);

/* Guards of a run, checked before anything is allocated: the memory estimate against 80 % of the
 * machine's, and the number of steps (the CFL step at rest, or [time] dt) against SPH_RUN_MAX_STEPS;
 * SPH_ERESOURCE with the figures. In the run, a CFL step below SPH_RUN_DT_FLOOR of the initial one
 * stops it (SPH_EFAIL naming the fastest particle and the time). */
#define SPH_RUN_MAX_STEPS 1000000000L
#define SPH_RUN_DT_FLOOR 1e-6
double sph_run_bytes(const sph_case *c, int nx, int ny);
int sph_run_check(const sph_case *c, int nx, int ny);
/* max |v| over the body of state y (*fastest: the first particle that has it) and a finiteness check of u
 * and v (*bad: the first particle that fails it, -1: none; then SPH_ENAN), by units of per_unit particles
 * of the integrator's split sp on the threads that wrote them (schedule(static), as the right-hand side's
 * loops, above SPH_OMP_MIN particles): the same result as one pass in particle order. */
int sph_run_scan(const sph_model *m, const sph_rk3_split *sp, const double *y, double *vmax, int *fastest, int *bad);
/* Runs c on an nx x ny grid into s (free with sph_series_free). */
int sph_run(const sph_case *c, int nx, int ny, const sph_run_opts *o, sph_series *s);
void sph_series_free(sph_series *s);

#endif
