/* Output files (SPEC section 8): the time-series CSV with its metadata, VTK particle snapshots.
 * Every file is written to a temporary name and renamed when complete. */
#ifndef SPH_OUTPUT_H
#define SPH_OUTPUT_H

#include <stdio.h>

#include "sph_case.h"
#include "sph_model.h"
#include "sph_run.h"

/* "# key: value" lines: code version, compiler and library versions. */
void sph_output_versions(FILE *f);

/* The metadata every output file opens with: what it is, the method, the versions, the command
 * line and every case parameter. */
void sph_output_head(FILE *f, const char *title, const char *method, const char *cmdline, const sph_case *c);
/* The run's CSV: metadata (versions, every case parameter, resolution, dt, wall time, command
 * line), the header and one row per output time. */
int sph_output_series(const char *path, const sph_case *c, const sph_series *s, const char *cmdline);
/* The exact solution's time series (sph_exact_series, nrows x SPH_EXACT_NCOL) in the same format,
 * usable as a gold reference (its estimated errors are the quadrature's: 0 to the digits shown). */
int sph_output_exact(const char *path, const sph_case *c, const double *rows, int nrows, const double jrange[2], int nq,
                     const char *cmdline);

/* PREFIX_kkkk.vtk: legacy VTK polydata of the body particles (u, v, F, sigma, J, the hourglass
 * indicator) at time t, m->F being that of y. */
int sph_output_vtk(const char *prefix, int k, const sph_model *m, const double *y, double t);

#endif
