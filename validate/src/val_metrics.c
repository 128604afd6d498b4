#include "val_metrics.h"

#include <math.h>
#include <stdlib.h>

#include "val_timegrid.h"

const char *const val_metrics_sigma_names[VAL_NSIGMA] = {"sxx", "syy", "sxy", "szz"};

static const char *const val_metrics_probe_cols[] = {"ux", "uy", "sxx", "syy", "sxy", "szz"};
#define VAL_NPROBE 6

/* ||s||_F^2 = sxx^2 + syy^2 + szz^2 + 2 sxy^2 (plane strain, sigma_xz = sigma_yz = 0) */
static double val_metrics_frob2(double xx, double yy, double xy, double zz)
{
    return xx * xx + yy * yy + zz * zz + 2.0 * xy * xy;
}

/* The rows at t <= tmax: an output time within the timegrid tolerance of tmax belongs to the window. */
static size_t val_metrics_window_rows(const val_series *s, double tmax)
{
    double t_last = tmax + VAL_TIMEGRID_RTOL * val_timegrid_median_step(s);
    size_t n = 0;
    while (n < s->nrows && val_series_time(s, n) <= t_last)
        n++;
    return n;
}

int val_metrics_accuracy(const val_series *run, const val_series *ref, double tmax, val_accuracy *acc)
{
    int qc[VAL_NPROBE], rc_[VAL_NPROBE], rc;
    size_t i, k, m = run->nrows, used = val_metrics_window_rows(run, tmax);
    double *r, du_max = 0, u_max = 0, du2 = 0, u2 = 0, ds_max = 0, s_max = 0;
    double dc_max[VAL_NSIGMA] = {0}, c_max[VAL_NSIGMA] = {0};

    rc = val_series_columns(run, val_metrics_probe_cols, qc, VAL_NPROBE);
    if (!rc)
        rc = val_series_columns(ref, val_metrics_probe_cols, rc_, VAL_NPROBE);
    if (rc)
        return rc;
    r = malloc(VAL_NPROBE * m * sizeof *r);
    if (!r)
        return sph_error(SPH_ENOMEM, "out of memory");
    rc = val_timegrid_resample(ref, rc_, VAL_NPROBE, run, r, &acc->interpolated);
    if (rc) {
        free(r);
        return rc;
    }
    for (i = 0; i < used; i++) {
        double q[VAL_NPROBE], p[VAL_NPROBE], d[VAL_NPROBE], du2_i, u2_i;
        for (k = 0; k < VAL_NPROBE; k++) {
            q[k] = val_series_get(run, i, qc[k]);
            p[k] = r[k * m + i];
            d[k] = q[k] - p[k];
        }
        /* e_u = max_t |u - u_ref| / max_t |u_ref|, |.| the Euclidean norm of (ux, uy) */
        du2_i = d[0] * d[0] + d[1] * d[1];
        u2_i = p[0] * p[0] + p[1] * p[1];
        du_max = fmax(du_max, sqrt(du2_i));
        u_max = fmax(u_max, sqrt(u2_i));
        du2 += du2_i;
        u2 += u2_i;
        ds_max = fmax(ds_max, sqrt(val_metrics_frob2(d[2], d[3], d[4], d[5])));
        s_max = fmax(s_max, sqrt(val_metrics_frob2(p[2], p[3], p[4], p[5])));
        for (k = 0; k < VAL_NSIGMA; k++) {
            dc_max[k] = fmax(dc_max[k], fabs(d[2 + k]));
            c_max[k] = fmax(c_max[k], fabs(p[2 + k]));
        }
    }
    free(r);
    if (used == 0)
        return sph_error(SPH_EMATH, "%s: no output time at or before the window t <= %g",
                             val_series_path(run), tmax);
    if (!(u_max > 0.0))
        return sph_error(SPH_EMATH, "%s: max_t |u_ref| = 0: the relative trajectory error is undefined",
                             val_series_path(ref));
    if (!(s_max > 0.0))
        return sph_error(SPH_EMATH, "%s: max_t ||sigma_ref|| = 0: the relative stress error is undefined",
                             val_series_path(ref));
    acc->nrows = used;
    acc->e_u = du_max / u_max;
    /* e_u_rms = sqrt(sum_t |u - u_ref|^2 / sum_t |u_ref|^2) */
    acc->e_u_rms = sqrt(du2 / u2);
    /* e_sigma = max_t ||sigma - sigma_ref||_F / max_t ||sigma_ref||_F */
    acc->e_sigma = ds_max / s_max;
    /* e_ij = max_t |s_ij - s_ij,ref| / max_t |s_ij,ref|, NaN where the reference component vanishes */
    for (k = 0; k < VAL_NSIGMA; k++)
        acc->e_comp[k] = c_max[k] > 0.0 ? dc_max[k] / c_max[k] : NAN;
    return SPH_OK;
}

/* need_all: K, U, D and Whg required (an error when one is missing); else the rows of what is present. */
static int val_metrics_energy_cols(const val_series *run, double tmax, val_energy *en, int need_all)
{
    static const char *const cols[] = {"K", "U", "D", "Whg"};
    int c[4], hg, wext, rc, k;
    size_t i, m = val_metrics_window_rows(run, tmax);
    double e0, scale;

    en->drift = en->balance = en->hg = NAN;
    en->has_drift = en->has_balance = en->has_hg = 0;
    if (need_all) {
        rc = val_series_columns(run, cols, c, 4);
        if (rc)
            return rc;
    } else {
        for (k = 0; k < 4; k++)
            c[k] = val_csv_column(run->csv, cols[k]);
        if (c[0] < 0 || c[1] < 0)
            return SPH_OK;
    }
    en->has_drift = 1;
    en->has_balance = c[2] >= 0 && c[3] >= 0;
    hg = val_csv_column(run->csv, "hg");
    wext = val_csv_column(run->csv, "Wext"); /* external work of a loaded (exact) case */
    e0 = val_series_get(run, 0, c[0]) + val_series_get(run, 0, c[1]);
    if (!(e0 > 0.0))
        return sph_error(SPH_EMATH, "%s:%d: E(0) = K + U = %.6g: the relative energy error is undefined",
                             val_series_path(run), val_series_line(run, 0), e0);
    en->e0 = e0;
    en->drift = 0.0;
    en->balance = en->has_balance ? 0.0 : NAN;
    en->hg = 0.0;
    en->has_hg = hg >= 0;
    /* a loaded body's energy scale is max_t E, not E(0) (a W_ext column of zeros: not loaded) */
    scale = e0;
    for (i = 0; i < m && wext >= 0; i++)
        if (val_series_get(run, i, wext) != 0.0)
            break;
    if (wext >= 0 && i == m)
        wext = -1;
    for (i = 0; i < m && wext >= 0; i++)
        scale = fmax(scale, val_series_get(run, i, c[0]) + val_series_get(run, i, c[1]));
    for (i = 0; i < m; i++) {
        double e = val_series_get(run, i, c[0]) + val_series_get(run, i, c[1]);
        double d = en->has_balance ? val_series_get(run, i, c[2]) : 0.0;
        double w = en->has_balance ? val_series_get(run, i, c[3]) : 0.0;
        double we = wext >= 0 ? val_series_get(run, i, wext) : 0.0;
        /* d_E = max_t |E - E0| / E0, E = K + U */
        en->drift = fmax(en->drift, fabs(e - e0) / e0);
        /* balance = max_t |E + D + W_hg - W_ext - E0| / E0 (loaded: / max_t E) */
        if (en->has_balance)
            en->balance = fmax(en->balance, fabs(e + d + w - we - e0) / scale);
        if (hg >= 0)
            en->hg = fmax(en->hg, val_series_get(run, i, hg));
    }
    return SPH_OK;
}

int val_metrics_energy(const val_series *run, double tmax, val_energy *en)
{
    return val_metrics_energy_cols(run, tmax, en, 1);
}

int val_metrics_energy_present(const val_series *run, double tmax, val_energy *en)
{
    return val_metrics_energy_cols(run, tmax, en, 0);
}

int val_metrics_momentum(const val_series *run, val_momentum *mo)
{
    static const char *const cols[] = {"Px", "Py", "Lz"};
    int c[3], rc;
    size_t i;
    rc = val_series_columns(run, cols, c, 3);
    if (rc)
        return rc;
    mo->dp = 0.0;
    mo->dl = 0.0;
    for (i = 0; i < run->nrows; i++) {
        double px = val_series_get(run, i, c[0]) - val_series_get(run, 0, c[0]);
        double py = val_series_get(run, i, c[1]) - val_series_get(run, 0, c[1]);
        /* dP = max_t |P(t) - P(0)|, dL = max_t |L_z(t) - L_z(0)| (absolute: P(0) may vanish) */
        mo->dp = fmax(mo->dp, sqrt(px * px + py * py));
        mo->dl = fmax(mo->dl, fabs(val_series_get(run, i, c[2]) - val_series_get(run, 0, c[2])));
    }
    return SPH_OK;
}

int val_metrics_compare(const val_series *run, const val_series *ref, double dt_out, double t_end,
                               double tmax, val_accuracy *acc)
{
    int rc = val_timegrid_check(run, dt_out, t_end);
    if (!rc)
        rc = val_timegrid_check(ref, dt_out, -1.0);
    if (!rc)
        rc = val_metrics_accuracy(run, ref, tmax, acc);
    return rc;
}

int val_metrics_diff(const val_series *a, const val_series *b, double tmax, val_accuracy *acc, val_energy *en)
{
    int rc;
    if (!val_timegrid_same(a, b))
        return sph_error(SPH_ETIME, "%s (%zu rows) and %s (%zu rows): the output times differ", val_series_path(a),
                         a->nrows, val_series_path(b), b->nrows);
    rc = val_metrics_accuracy(a, b, tmax, acc);
    return rc ? rc : val_metrics_energy(a, tmax, en);
}
