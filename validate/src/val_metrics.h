#ifndef VAL_METRICS_H
#define VAL_METRICS_H

#include <stddef.h>

#include "val_series.h"

enum { VAL_SXX, VAL_SYY, VAL_SXY, VAL_SZZ, VAL_NSIGMA };

typedef struct {
    double e_u;
    double e_u_rms;
    double e_sigma;
    double e_comp[VAL_NSIGMA];
    int interpolated;
    size_t nrows;
} val_accuracy;

typedef struct {
    double e0;
    double drift;
    double balance;
    double hg;
    int has_hg;
} val_energy;

typedef struct {
    double dp;
    double dl;
} val_momentum;

extern const char *const val_metrics_sigma_names[VAL_NSIGMA];

int val_metrics_accuracy(const val_series *run, const val_series *ref, val_accuracy *acc);
/* The same over the run's output times t <= tmax only (INFINITY: every time). */
int val_metrics_accuracy_window(const val_series *run, const val_series *ref, double tmax, val_accuracy *acc);
int val_metrics_energy(const val_series *run, val_energy *en);
int val_metrics_momentum(const val_series *run, val_momentum *mo);
int val_metrics_compare(const val_series *run, const val_series *ref, double dt_out, double t_end,
                        val_accuracy *acc);
/* val_metrics_compare with the accuracy metrics over t <= tmax (the time grids are still checked
   over the whole run). */
int val_metrics_compare_window(const val_series *run, const val_series *ref, double dt_out, double t_end,
                               double tmax, val_accuracy *acc);

#endif
