#include "sph_metrics.h"

#include <math.h>
#include <stdlib.h>

#include "sph_timegrid.h"

const char *const sph_metrics_sigma_names[SPH_NSIGMA] = {"sxx", "syy", "sxy", "szz"};

static const char *const sph_metrics_probe_cols[] = {"ux", "uy", "sxx", "syy", "sxy", "szz"};
#define SPH_NPROBE 6

/* ||s||_F^2 = sxx^2 + syy^2 + szz^2 + 2 sxy^2 (plane strain, sigma_xz = sigma_yz = 0) */
static double sph_metrics_frob2(double xx, double yy, double xy, double zz)
{
    return xx * xx + yy * yy + zz * zz + 2.0 * xy * xy;
}

int sph_metrics_accuracy(const sph_series *run, const sph_series *ref, sph_accuracy *acc, sph_error *err)
{
    return sph_metrics_accuracy_window(run, ref, INFINITY, acc, err);
}

int sph_metrics_accuracy_window(const sph_series *run, const sph_series *ref, double tmax, sph_accuracy *acc,
                                sph_error *err)
{
    int qc[SPH_NPROBE], rc_[SPH_NPROBE], rc;
    size_t i, k, m = run->nrows, used = 0;
    /* an output time within the timegrid tolerance of tmax belongs to the window */
    double t_last = tmax + SPH_TIMEGRID_RTOL * sph_timegrid_median_step(run);
    double *r, du_max = 0, u_max = 0, du2 = 0, u2 = 0, ds_max = 0, s_max = 0;
    double dc_max[SPH_NSIGMA] = {0}, c_max[SPH_NSIGMA] = {0};

    rc = sph_series_columns(run, sph_metrics_probe_cols, qc, SPH_NPROBE, err);
    if (!rc)
        rc = sph_series_columns(ref, sph_metrics_probe_cols, rc_, SPH_NPROBE, err);
    if (rc)
        return rc;
    r = malloc(SPH_NPROBE * m * sizeof *r);
    if (!r)
        return sph_error_set(err, SPH_ENOMEM, "out of memory");
    rc = sph_timegrid_resample(ref, rc_, SPH_NPROBE, run, r, &acc->interpolated, err);
    if (rc) {
        free(r);
        return rc;
    }
    for (i = 0; i < m; i++) {
        double q[SPH_NPROBE], p[SPH_NPROBE], d[SPH_NPROBE], du2_i, u2_i;
        if (sph_series_time(run, i) > t_last)
            break;
        used++;
        for (k = 0; k < SPH_NPROBE; k++) {
            q[k] = sph_series_get(run, i, qc[k]);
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
        ds_max = fmax(ds_max, sqrt(sph_metrics_frob2(d[2], d[3], d[4], d[5])));
        s_max = fmax(s_max, sqrt(sph_metrics_frob2(p[2], p[3], p[4], p[5])));
        for (k = 0; k < SPH_NSIGMA; k++) {
            dc_max[k] = fmax(dc_max[k], fabs(d[2 + k]));
            c_max[k] = fmax(c_max[k], fabs(p[2 + k]));
        }
    }
    free(r);
    if (used == 0)
        return sph_error_set(err, SPH_EMATH, "%s: no output time at or before the window t <= %g",
                             sph_series_path(run), tmax);
    if (!(u_max > 0.0))
        return sph_error_set(err, SPH_EMATH, "%s: max_t |u_ref| = 0: the relative trajectory error is undefined",
                             sph_series_path(ref));
    if (!(s_max > 0.0))
        return sph_error_set(err, SPH_EMATH, "%s: max_t ||sigma_ref|| = 0: the relative stress error is undefined",
                             sph_series_path(ref));
    acc->nrows = used;
    acc->e_u = du_max / u_max;
    /* e_u_rms = sqrt(sum_t |u - u_ref|^2 / sum_t |u_ref|^2) */
    acc->e_u_rms = sqrt(du2 / u2);
    /* e_sigma = max_t ||sigma - sigma_ref||_F / max_t ||sigma_ref||_F */
    acc->e_sigma = ds_max / s_max;
    /* e_ij = max_t |s_ij - s_ij,ref| / max_t |s_ij,ref|, NaN where the reference component vanishes */
    for (k = 0; k < SPH_NSIGMA; k++)
        acc->e_comp[k] = c_max[k] > 0.0 ? dc_max[k] / c_max[k] : NAN;
    return SPH_OK;
}

int sph_metrics_energy(const sph_series *run, sph_energy *en, sph_error *err)
{
    static const char *const cols[] = {"K", "U", "D", "Whg"};
    int c[4], hg, wext, rc;
    size_t i;
    double e0, scale;

    rc = sph_series_columns(run, cols, c, 4, err);
    if (rc)
        return rc;
    hg = sph_csv_column(run->csv, "hg");
    wext = sph_csv_column(run->csv, "Wext"); /* external work of a loaded (exact) case */
    e0 = sph_series_get(run, 0, c[0]) + sph_series_get(run, 0, c[1]);
    if (!(e0 > 0.0))
        return sph_error_set(err, SPH_EMATH, "%s:%d: E(0) = K + U = %.6g: the relative energy error is undefined",
                             sph_series_path(run), sph_series_line(run, 0), e0);
    en->e0 = e0;
    en->drift = 0.0;
    en->balance = 0.0;
    en->hg = 0.0;
    en->has_hg = hg >= 0;
    /* a loaded body's energy scale is max_t E, not E(0) (a W_ext column of zeros: not loaded) */
    scale = e0;
    for (i = 0; i < run->nrows && wext >= 0; i++)
        if (sph_series_get(run, i, wext) != 0.0)
            break;
    if (wext >= 0 && i == run->nrows)
        wext = -1;
    for (i = 0; i < run->nrows && wext >= 0; i++)
        scale = fmax(scale, sph_series_get(run, i, c[0]) + sph_series_get(run, i, c[1]));
    for (i = 0; i < run->nrows; i++) {
        double e = sph_series_get(run, i, c[0]) + sph_series_get(run, i, c[1]);
        double d = sph_series_get(run, i, c[2]), w = sph_series_get(run, i, c[3]);
        double we = wext >= 0 ? sph_series_get(run, i, wext) : 0.0;
        /* d_E = max_t |E - E0| / E0, E = K + U */
        en->drift = fmax(en->drift, fabs(e - e0) / e0);
        /* balance = max_t |E + D + W_hg - W_ext - E0| / E0 (loaded: / max_t E) */
        en->balance = fmax(en->balance, fabs(e + d + w - we - e0) / scale);
        if (hg >= 0)
            en->hg = fmax(en->hg, sph_series_get(run, i, hg));
    }
    return SPH_OK;
}

int sph_metrics_momentum(const sph_series *run, sph_momentum *mo, sph_error *err)
{
    static const char *const cols[] = {"Px", "Py", "Lz"};
    int c[3], rc;
    size_t i;
    rc = sph_series_columns(run, cols, c, 3, err);
    if (rc)
        return rc;
    mo->dp = 0.0;
    mo->dl = 0.0;
    for (i = 0; i < run->nrows; i++) {
        double px = sph_series_get(run, i, c[0]) - sph_series_get(run, 0, c[0]);
        double py = sph_series_get(run, i, c[1]) - sph_series_get(run, 0, c[1]);
        /* dP = max_t |P(t) - P(0)|, dL = max_t |L_z(t) - L_z(0)| (absolute: P(0) may vanish) */
        mo->dp = fmax(mo->dp, sqrt(px * px + py * py));
        mo->dl = fmax(mo->dl, fabs(sph_series_get(run, i, c[2]) - sph_series_get(run, 0, c[2])));
    }
    return SPH_OK;
}

int sph_metrics_compare(const sph_series *run, const sph_series *ref, double dt_out, double t_end,
                        sph_accuracy *acc, sph_error *err)
{
    return sph_metrics_compare_window(run, ref, dt_out, t_end, INFINITY, acc, err);
}

int sph_metrics_compare_window(const sph_series *run, const sph_series *ref, double dt_out, double t_end,
                               double tmax, sph_accuracy *acc, sph_error *err)
{
    int rc = sph_timegrid_check(run, dt_out, t_end, err);
    if (!rc)
        rc = sph_timegrid_check(ref, dt_out, -1.0, err);
    if (!rc)
        rc = sph_metrics_accuracy_window(run, ref, tmax, acc, err);
    return rc;
}
