#ifndef SPH_METRICS_H
#define SPH_METRICS_H

#include <stddef.h>

#include "sph_series.h"

enum { SPH_SXX, SPH_SYY, SPH_SXY, SPH_SZZ, SPH_NSIGMA };

typedef struct {
    double e_u;
    double e_u_rms;
    double e_sigma;
    double e_comp[SPH_NSIGMA];
    int interpolated;
    size_t nrows;
} sph_accuracy;

typedef struct {
    double e0;
    double drift;
    double balance;
    double hg;
    int has_hg;
} sph_energy;

typedef struct {
    double dp;
    double dl;
} sph_momentum;

extern const char *const sph_metrics_sigma_names[SPH_NSIGMA];

int sph_metrics_accuracy(const sph_series *run, const sph_series *ref, sph_accuracy *acc, sph_error *err);
/* The same over the run's output times t <= tmax only (INFINITY: every time). */
int sph_metrics_accuracy_window(const sph_series *run, const sph_series *ref, double tmax, sph_accuracy *acc,
                                sph_error *err);
int sph_metrics_energy(const sph_series *run, sph_energy *en, sph_error *err);
int sph_metrics_momentum(const sph_series *run, sph_momentum *mo, sph_error *err);
int sph_metrics_compare(const sph_series *run, const sph_series *ref, double dt_out, double t_end,
                        sph_accuracy *acc, sph_error *err);
/* sph_metrics_compare with the accuracy metrics over t <= tmax (the time grids are still checked
   over the whole run). */
int sph_metrics_compare_window(const sph_series *run, const sph_series *ref, double dt_out, double t_end,
                               double tmax, sph_accuracy *acc, sph_error *err);

#endif
