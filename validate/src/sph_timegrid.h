#ifndef SPH_TIMEGRID_H
#define SPH_TIMEGRID_H

#include <stddef.h>

#include "sph_series.h"

/* Relative tolerance on times, as a fraction of the series' median step. */
#define SPH_TIMEGRID_RTOL 1e-6

double sph_timegrid_median_step(const sph_series *s);
int sph_timegrid_check(const sph_series *s, double dt_out, double t_end, sph_error *err);
int sph_timegrid_same(const sph_series *a, const sph_series *b);
int sph_timegrid_resample(const sph_series *ref, const int *cols, size_t ncols, const sph_series *run,
                          double *out, int *interpolated, sph_error *err);

#endif
