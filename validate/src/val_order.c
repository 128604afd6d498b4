#include "val_order.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_fit.h>
#include <math.h>
#include <stdlib.h>

/* p = log(e_c / e_f) / log(dx_c / dx_f) */
double val_order_pair(double e_coarse, double e_fine, double dx_coarse, double dx_fine)
{
    if (!(e_coarse > 0.0) || !(e_fine > 0.0) || !(dx_coarse > 0.0) || !(dx_fine > 0.0) || dx_coarse == dx_fine)
        return NAN;
    return log(e_coarse / e_fine) / log(dx_coarse / dx_fine);
}

/* log e = c0 + p log dx by least squares (gsl_fit_linear); stderr(p) = sqrt(cov11), NaN for n = 2 */
int val_order_fit_loglog(const double *dx, const double *e, size_t n, val_order_fit *fit)
{
    double *x, *y, c0, c1, cov00, cov01, cov11, sumsq;
    size_t i;
    int rc;

    if (n < 2)
        return sph_error(SPH_EMATH, "an order needs at least two resolutions, got %zu", n);
    for (i = 0; i < n; i++)
        if (!(dx[i] > 0.0) || !(e[i] > 0.0))
            return sph_error(SPH_EMATH, "level %zu: dx = %g, e = %g: log-log fit needs positive values",
                                 i, dx[i], e[i]);
    x = malloc(n * sizeof *x);
    y = malloc(n * sizeof *y);
    if (!x || !y) {
        free(x);
        free(y);
        return sph_error(SPH_ENOMEM, "out of memory");
    }
    for (i = 0; i < n; i++) {
        x[i] = log(dx[i]);
        y[i] = log(e[i]);
    }
    rc = gsl_fit_linear(x, 1, y, 1, n, &c0, &c1, &cov00, &cov01, &cov11, &sumsq);
    free(x);
    free(y);
    if (rc != GSL_SUCCESS || !isfinite(c1))
        return sph_error(SPH_EMATH, "gsl_fit_linear failed: %s (are the dx distinct?)", gsl_strerror(rc));
    fit->slope = c1;
    fit->intercept = c0;
    fit->stderr_slope = n > 2 ? sqrt(cov11) : NAN;
    fit->n = n;
    return SPH_OK;
}

static int val_order_usable(double dx, double e)
{
    return isfinite(dx) && dx > 0.0 && isfinite(e) && e > 0.0;
}

void val_order_pairs(const double *dx, const double *e, size_t n, double *pair, size_t *prev)
{
    size_t i, last = n;
    for (i = 0; i < n; i++) {
        pair[i] = NAN;
        prev[i] = n;
        if (!val_order_usable(dx[i], e[i]))
            continue;
        if (last < n) {
            pair[i] = val_order_pair(e[last], e[i], dx[last], dx[i]);
            prev[i] = last;
        }
        last = i;
    }
}

int val_order_fit_levels(const double *dx, const double *e, size_t n, val_order_fit *fit)
{
    double *x, *y;
    size_t i, m = 0;
    int rc;

    fit->slope = fit->stderr_slope = fit->intercept = NAN;
    for (i = 0; i < n; i++)
        m += (size_t)val_order_usable(dx[i], e[i]);
    fit->n = m;
    if (m < 2)
        return SPH_OK;
    x = malloc(m * sizeof *x);
    y = malloc(m * sizeof *y);
    if (!x || !y) {
        free(x);
        free(y);
        return sph_error(SPH_ENOMEM, "out of memory");
    }
    for (i = 0, m = 0; i < n; i++)
        if (val_order_usable(dx[i], e[i])) {
            x[m] = dx[i];
            y[m++] = e[i];
        }
    rc = val_order_fit_loglog(x, y, m, fit);
    free(x);
    free(y);
    return rc;
}

/* Grid nx x ny with W = (nx-1) dx, H = (ny-1) dx: (W/dx + 1)(H/dx + 1) = N, solved for 1/dx */
double val_order_dx(double w, double h, double particles)
{
    double a = w * h, b = w + h, c = 1.0 - particles, s;
    if (!(a > 0.0) || !(particles > 1.0))
        return NAN;
    s = (-b + sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
    return 1.0 / s;
}
