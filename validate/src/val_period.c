#include "val_period.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <math.h>
#include <stdlib.h>

/* The rows at t <= tmax */
static size_t val_period_rows(const val_series *s, double tmax)
{
    size_t n = 0;
    while (n < s->nrows && val_series_time(s, n) <= tmax)
        n++;
    return n;
}

/* The time where q crosses 0 between rows i - 1 and i (q linear between outputs) */
static double val_period_zero(const val_series *s, int col, size_t i)
{
    const double t0 = val_series_time(s, i - 1), t1 = val_series_time(s, i);
    const double q0 = val_series_get(s, i - 1, col), q1 = val_series_get(s, i, col);
    return q1 == q0 ? t1 : t0 + (t1 - t0) * q0 / (q0 - q1);
}

int val_period_measure(const val_series *s, const char *column, double tmax, val_period *p)
{
    const int col = val_series_column(s, column);
    const size_t n = val_period_rows(s, tmax);
    double qmax = 0.0, band, last_change[2] = {NAN, NAN}, last_cross[2] = {NAN, NAN}, tmin_p = INFINITY;
    double tmax_p = -INFINITY, sum = 0.0, *pt, *pl, c0, c1, cov00, cov01, cov11, sumsq;
    size_t i, cross_row = 0;
    int side = 0, crossings = 0, rc;

    p->n_periods = p->n_peaks = 0;
    p->mean = p->spread = p->amp_decay = NAN;
    if (col < 0)
        return SPH_ECOLUMN;
    for (i = 0; i < n; i++)
        qmax = fmax(qmax, fabs(val_series_get(s, i, col)));
    if (!(qmax > 0.0))
        return sph_error(SPH_EMATH, "%s: column %s is 0 at every output time t <= %g: no oscillation to measure",
                         val_series_path(s), column, tmax);
    band = VAL_PERIOD_BAND * qmax;
    pt = malloc(2 * (n + 1) * sizeof *pt);
    if (!pt)
        return sph_error(SPH_ENOMEM, "out of memory");
    pl = pt + n + 1;
    for (i = 1; i < n; i++) {
        const double q0 = val_series_get(s, i - 1, col), q = val_series_get(s, i, col);
        /* a sign change: rising (index 1) or falling (index 0) */
        if ((q0 < 0.0 && q >= 0.0) || (q0 > 0.0 && q <= 0.0))
            last_change[q > q0] = val_period_zero(s, col, i);
        if ((q > band && side < 0) || (q < -band && side > 0)) {
            const int dir = q > 0.0;
            const double t = last_change[dir];
            if (crossings > 0) { /* the peak of the half cycle since the previous crossing */
                size_t j, jm = cross_row;
                for (j = cross_row; j < i; j++)
                    if (fabs(val_series_get(s, j, col)) > fabs(val_series_get(s, jm, col)))
                        jm = j;
                pt[p->n_peaks] = val_series_time(s, jm);
                pl[p->n_peaks++] = log(fabs(val_series_get(s, jm, col)));
            }
            if (!isnan(last_cross[dir])) {
                const double T = t - last_cross[dir];
                sum += T;
                tmin_p = fmin(tmin_p, T);
                tmax_p = fmax(tmax_p, T);
                p->n_periods++;
            }
            last_cross[dir] = t;
            crossings++;
            /* the next half cycle starts at the first output after the crossing */
            cross_row = i;
            while (cross_row > 0 && val_series_time(s, cross_row - 1) > t)
                cross_row--;
        }
        if (q > band)
            side = 1;
        else if (q < -band)
            side = -1;
    }
    /* the last half cycle is complete only if a crossing ends it: it is not counted */
    if (p->n_periods > 0) {
        p->mean = sum / p->n_periods;
        p->spread = tmax_p - tmin_p;
    }
    rc = SPH_OK;
    if (p->n_peaks >= 2 && p->n_periods > 0) {
        /* ln|peak_j| = c0 + c1 t_j: lambda = -c1 */
        rc = gsl_fit_linear(pt, 1, pl, 1, (size_t)p->n_peaks, &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
        if (rc)
            rc = sph_error(SPH_EMATH, "%s: gsl_fit_linear on the peaks of %s failed: %s", val_series_path(s), column,
                           gsl_strerror(rc));
        else
            p->amp_decay = 1.0 - exp(c1 * p->mean);
    }
    free(pt);
    return rc;
}

double val_period_theory(const sph_case *c)
{
    int e, clamped = 0, edge = -1;
    double L, H, E, nu, k;
    for (e = 0; e < 4; e++)
        if (c->clamped[e]) {
            clamped++;
            edge = e;
        }
    if (clamped != 1)
        return NAN;
    /* clamped left or right: length W, thickness H; bottom or top: the reverse */
    L = edge == SPH_EDGE_LEFT || edge == SPH_EDGE_RIGHT ? c->W : c->H;
    H = edge == SPH_EDGE_LEFT || edge == SPH_EDGE_RIGHT ? c->H : c->W;
    E = 9.0 * c->k * c->mu / (3.0 * c->k + c->mu);
    nu = (3.0 * c->k - 2.0 * c->mu) / (2.0 * (3.0 * c->k + c->mu));
    k = 1.875 / L;
    return 2.0 * M_PI / sqrt(E * H * H * k * k * k * k / (12.0 * c->rho0 * (1.0 - nu * nu)));
}
