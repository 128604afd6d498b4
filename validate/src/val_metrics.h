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
    int has_drift;   /* K and U present (val_metrics_energy_present) */
    int has_balance; /* D and Whg present too */
} val_energy;

typedef struct {
    double dp;
    double dl;
} val_momentum;

extern const char *const val_metrics_sigma_names[VAL_NSIGMA];

/* SPEC section 7 of run against ref over the run's output times t <= tmax (INFINITY: every time), the
   reference interpolated in time where the grids differ. */
int val_metrics_accuracy(const val_series *run, const val_series *ref, double tmax, val_accuracy *acc);
/* The energy drift, balance residual and hourglass indicator over t <= tmax. */
int val_metrics_energy(const val_series *run, double tmax, val_energy *en);
/* The same for a series from another code (sph-grade): the drift only with K and U, the balance only
   with D and Whg too (has_drift, has_balance); a missing column is no error and never read as 0. */
int val_metrics_energy_present(const val_series *run, double tmax, val_energy *en);
int val_metrics_momentum(const val_series *run, val_momentum *mo);
/* val_metrics_accuracy after the time grid checks: the run from t = 0 to t_end (t_end < 0: any span)
   without a gap wider than dt_out, the reference without such a gap (the grids are checked over the
   whole run, the accuracy over t <= tmax). */
int val_metrics_compare(const val_series *run, const val_series *ref, double dt_out, double t_end, double tmax,
                        val_accuracy *acc);
/* Two series on the same output times (FEM with FEM, any two runs), over t <= tmax: the accuracy of a
   against b and the energy metrics of a; SPH_ETIME when the times differ. */
int val_metrics_diff(const val_series *a, const val_series *b, double tmax, val_accuracy *acc, val_energy *en);

#endif
