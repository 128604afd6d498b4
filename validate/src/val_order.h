/* Observed orders of convergence (SPEC section 7), e = C dx^p over a refinement ladder: the order of each
 * pair of successive levels and the least-squares slope of log e on log dx with its standard error.
 * Used by the report (sph_report's convergence.csv) and the ladder tables (sph_table, sph-ladder). */
#ifndef VAL_ORDER_H
#define VAL_ORDER_H

#include <stddef.h>

#include "sph_error.h"

typedef struct {
    double slope;
    double stderr_slope;
    double intercept;
    size_t n;
} val_order_fit;

/* p = log(e_coarse / e_fine) / log(dx_coarse / dx_fine); NaN unless all four are > 0 and the dx differ. */
double val_order_pair(double e_coarse, double e_fine, double dx_coarse, double dx_fine);
/* Levels 0..n-1 from coarse to fine: pair[i] the order of level i against the previous usable level
   (dx and e finite and > 0), prev[i] that level's index; NaN and n for the first usable level and for an
   unusable one. */
void val_order_pairs(const double *dx, const double *e, size_t n, double *pair, size_t *prev);
/* log e = intercept + slope log dx by least squares (gsl_fit_linear) over all n levels, which must be > 0:
   SPH_EMATH otherwise, with fewer than two or when GSL fails (equal dx); stderr_slope NaN for two levels. */
int val_order_fit_loglog(const double *dx, const double *e, size_t n, val_order_fit *fit);
/* The same over the usable levels only: SPH_OK with fit->n the levels used, slope and intercept NaN if
   fewer than two; SPH_EMATH if GSL fails. */
int val_order_fit_levels(const double *dx, const double *e, size_t n, val_order_fit *fit);
/* The particle spacing of a W x H body with N particles on a grid (nx x ny, W = (nx - 1) dx, H = (ny - 1) dx). */
double val_order_dx(double w, double h, double particles);

#endif
