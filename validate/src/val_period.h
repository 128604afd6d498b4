#ifndef VAL_PERIOD_H
#define VAL_PERIOD_H

#include <stddef.h>

#include "sph_case.h"
#include "val_series.h"

/* The oscillation of one probe component q(t) (SPEC section 7, "Period"). A zero crossing counts once
   q has gone beyond -band and then beyond +band (rising) or the reverse (falling), band =
   VAL_PERIOD_BAND max_t |q|; its time is that of the last sign change before, linear between outputs.
   The periods are the spans between successive crossings of the same direction; the peaks are max |q|
   over the outputs between two successive crossings (of any direction). */
#define VAL_PERIOD_BAND 0.1

typedef struct {
    int n_periods;       /* full periods measured (0: the series does not oscillate) */
    double mean;         /* their mean [time] */
    double spread;       /* max - min of the full periods [time] */
    int n_peaks;         /* half cycles between two crossings */
    double amp_decay;    /* relative amplitude loss per mean period: 1 - exp(-lambda mean) with
                            ln|peak| = c - lambda t by least squares (gsl_fit_linear); NaN below 2 peaks */
} val_period;

/* The period of column `column` of s over t <= tmax. SPH_EMATH only when q is 0 throughout. */
int val_period_measure(const val_series *s, const char *column, double tmax, val_period *p);

/* Linear Euler-Bernoulli theory of the case's first bending mode: a cantilever of length L clamped on one
   edge, thickness H across it, omega^2 = E' H^2 k^4 / (12 rho0), k = 1.875 / L, E' = E / (1 - nu^2) (plane
   strain), E and nu from the case's mu and k (bulk modulus). 2 pi / omega; NaN unless exactly one edge is
   clamped. */
double val_period_theory(const sph_case *c);

#endif
