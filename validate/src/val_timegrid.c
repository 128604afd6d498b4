#include "val_timegrid.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_spline.h>
#include <math.h>
#include <stdlib.h>

static int val_timegrid_cmp(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double val_timegrid_median_step(const val_series *s)
{
    size_t i, n = s->nrows;
    double *d, m;
    if (n < 2)
        return 0.0;
    d = malloc((n - 1) * sizeof *d);
    if (!d)
        return val_series_time(s, n - 1) - val_series_time(s, 0);
    for (i = 1; i < n; i++)
        d[i - 1] = val_series_time(s, i) - val_series_time(s, i - 1);
    qsort(d, n - 1, sizeof *d, val_timegrid_cmp);
    m = d[(n - 1) / 2];
    free(d);
    return m;
}

static double val_timegrid_tol(const val_series *s, double dt_out)
{
    double h = dt_out > 0.0 ? dt_out : val_timegrid_median_step(s);
    return VAL_TIMEGRID_RTOL * (h > 0.0 ? h : 1.0);
}

int val_timegrid_check(const val_series *s, double dt_out, double t_end)
{
    const char *path = val_series_path(s);
    double tol = val_timegrid_tol(s, dt_out);
    double gap = dt_out > 0.0 ? dt_out + tol : 1.5 * val_timegrid_median_step(s);
    size_t i, n = s->nrows;

    for (i = 1; i < n; i++) {
        double a = val_series_time(s, i - 1), b = val_series_time(s, i);
        if (b - a > gap)
            return sph_error(SPH_ETIME,
                                 "%s:%d: missing output time(s): t jumps from %.10g (line %d) to %.10g, more than %s %.10g",
                                 path, val_series_line(s, i), a, val_series_line(s, i - 1), b,
                                 dt_out > 0.0 ? "the output interval" : "1.5 x the median step",
                                 dt_out > 0.0 ? dt_out : gap / 1.5);
    }
    if (t_end < 0.0)
        return SPH_OK;
    if (fabs(val_series_time(s, 0)) > tol)
        return sph_error(SPH_ETIME, "%s:%d: first row is at t = %.10g, expected t = 0",
                             path, val_series_line(s, 0), val_series_time(s, 0));
    if (fabs(val_series_time(s, n - 1) - t_end) > tol)
        return sph_error(SPH_ETIME, "%s:%d: last row is at t = %.10g, expected the end time %.10g",
                             path, val_series_line(s, n - 1), val_series_time(s, n - 1), t_end);
    return SPH_OK;
}

int val_timegrid_same(const val_series *a, const val_series *b)
{
    size_t i;
    double tol;
    if (a->nrows != b->nrows)
        return 0;
    tol = val_timegrid_tol(a, 0.0);
    for (i = 0; i < a->nrows; i++)
        if (fabs(val_series_time(a, i) - val_series_time(b, i)) > tol)
            return 0;
    return 1;
}

/* r(t) by the natural cubic spline through the reference rows (gsl_interp_cspline), linear for two rows */
static int val_timegrid_spline(const val_series *ref, int col, const val_series *run, double t0, double t1,
                               double *out)
{
    size_t i, n = ref->nrows;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    const gsl_interp_type *type = n >= 3 ? gsl_interp_cspline : gsl_interp_linear;
    gsl_spline *sp = NULL;
    gsl_interp_accel *acc = NULL;
    int rc = SPH_OK;

    if (!x || !y) {
        rc = sph_error(SPH_ENOMEM, "out of memory");
        goto done;
    }
    for (i = 0; i < n; i++) {
        x[i] = val_series_time(ref, i);
        y[i] = val_series_get(ref, i, col);
    }
    sp = gsl_spline_alloc(type, n);
    acc = gsl_interp_accel_alloc();
    if (!sp || !acc) {
        rc = sph_error(SPH_ENOMEM, "%s: cannot allocate a spline over %zu points",
                           val_series_path(ref), n);
        goto done;
    }
    if (gsl_spline_init(sp, x, y, n) != GSL_SUCCESS) {
        rc = sph_error(SPH_EMATH, "%s: GSL spline initialisation failed", val_series_path(ref));
        goto done;
    }
    for (i = 0; i < run->nrows; i++) {
        double t = val_series_time(run, i);
        t = t < t0 ? t0 : (t > t1 ? t1 : t);
        if (gsl_spline_eval_e(sp, t, acc, &out[i]) != GSL_SUCCESS) {
            rc = sph_error(SPH_EMATH, "%s: spline evaluation at t = %.10g failed",
                               val_series_path(ref), t);
            goto done;
        }
    }
done:
    gsl_spline_free(sp);
    gsl_interp_accel_free(acc);
    free(x);
    free(y);
    return rc;
}

int val_timegrid_resample(const val_series *ref, const int *cols, size_t ncols, const val_series *run,
                          double *out, int *interpolated)
{
    size_t k, i, m = run->nrows, n = ref->nrows;
    double r0 = val_series_time(ref, 0), r1 = val_series_time(ref, n - 1);
    double q0 = val_series_time(run, 0), q1 = val_series_time(run, m - 1);
    double tol = val_timegrid_tol(run, 0.0);

    *interpolated = 0;
    if (val_timegrid_same(run, ref)) {
        for (k = 0; k < ncols; k++)
            for (i = 0; i < m; i++)
                out[k * m + i] = val_series_get(ref, i, cols[k]);
        return SPH_OK;
    }
    if (q1 < r0 - tol || q0 > r1 + tol)
        return sph_error(SPH_ERANGE,
                             "time ranges do not overlap: %s covers t in [%.10g, %.10g] (lines %d-%d), %s covers [%.10g, %.10g] (lines %d-%d)",
                             val_series_path(run), q0, q1, val_series_line(run, 0), val_series_line(run, m - 1),
                             val_series_path(ref), r0, r1, val_series_line(ref, 0), val_series_line(ref, n - 1));
    if (q0 < r0 - tol || q1 > r1 + tol)
        return sph_error(SPH_ERANGE,
                             "%s covers t in [%.10g, %.10g] (lines %d-%d), but %s needs [%.10g, %.10g]",
                             val_series_path(ref), r0, r1, val_series_line(ref, 0), val_series_line(ref, n - 1),
                             val_series_path(run), q0, q1);
    if (n < 2)
        return sph_error(SPH_ERANGE, "%s:%d: one row cannot be interpolated to the times of %s",
                             val_series_path(ref), val_series_line(ref, 0), val_series_path(run));
    for (k = 0; k < ncols; k++) {
        int rc = val_timegrid_spline(ref, cols[k], run, r0, r1, out + k * m);
        if (rc)
            return rc;
    }
    *interpolated = 1;
    return SPH_OK;
}
