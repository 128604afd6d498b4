#ifndef VAL_TIMEGRID_H
#define VAL_TIMEGRID_H

#include <stddef.h>

#include "val_series.h"

/* Relative tolerance on times, as a fraction of the series' median step. */
#define VAL_TIMEGRID_RTOL 1e-6

double val_timegrid_median_step(const val_series *s);
int val_timegrid_check(const val_series *s, double dt_out, double t_end);
int val_timegrid_same(const val_series *a, const val_series *b);
int val_timegrid_resample(const val_series *ref, const int *cols, size_t ncols, const val_series *run,
                          double *out, int *interpolated);

#endif
