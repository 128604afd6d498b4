/* One SPH run of a case at one resolution: the time loop with exact output times, probes,
 * energies, failure checks (NaN, J <= 0). Results are kept in memory; sph_output writes them. */
#ifndef SPH_RUN_H
#define SPH_RUN_H

#include "sph_case.h"
#include "sph_model.h"

/* Columns of a time series; an exact case adds the field errors from SPH_EU_L2 on (sph_load_errors). */
enum sph_col {
  SPH_T, SPH_UX, SPH_UY, SPH_SXX, SPH_SYY, SPH_SXY, SPH_SZZ, SPH_K, SPH_U, SPH_D, SPH_WHG, SPH_E, SPH_HGI,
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
  long rebuilds; /* rate form: Verlet-list builds */
} sph_series;

typedef struct {
  int progress;            /* progress lines on stderr */
  const char *vtk_prefix;  /* particle snapshots at output times, NULL: none */
  int vtk_every;           /* every k-th output time */
} sph_run_opts;

/* Runs c on an nx x ny grid into s (free with sph_series_free). */
int sph_run(const sph_case *c, int nx, int ny, const sph_run_opts *o, sph_series *s);
void sph_series_free(sph_series *s);

#endif
