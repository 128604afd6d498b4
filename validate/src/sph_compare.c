#include "sph_compare.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_metrics.h"

static int sph_compare_meta_number(const sph_series *s, const char *key, double *x, sph_error *err)
{
    const char *v = sph_series_meta(s, key);
    char *end;
    *x = NAN;
    if (!v)
        return SPH_OK;
    errno = 0;
    *x = strtod(v, &end);
    if (end == v || *end != '\0' || errno || !isfinite(*x) || *x < 0.0)
        return sph_error_set(err, SPH_EFORMAT, "%s: metadata '# %s: %s' is not a non-negative number",
                             sph_series_path(s), key, v);
    return SPH_OK;
}

int sph_compare_ref_errors(const sph_series *gold, double *est_u, double *est_sigma, sph_error *err)
{
    int rc = sph_compare_meta_number(gold, "est_err_u", est_u, err);
    if (!rc)
        rc = sph_compare_meta_number(gold, "est_err_sigma", est_sigma, err);
    return rc;
}

static int sph_compare_window_key(const sph_series *gold, const sph_case *c, const char *key, double *x,
                                  sph_error *err)
{
    int rc = sph_compare_meta_number(gold, key, x, err);
    if (!rc && isnan(*x))
        return sph_error_set(err, SPH_EKEY,
                             "%s: no '# %s:' in the gold reference's header, needed by [thresholds] window = %g "
                             "of %s (the gold's own error over that window)",
                             sph_series_path(gold), key, c->window, c->path);
    return rc;
}

int sph_compare_gold_errors(const sph_series *gold, const sph_case *c, sph_compare_errors *ge, sph_error *err)
{
    double tmax;
    int rc = sph_compare_ref_errors(gold, &ge->est_u_full, &ge->est_sigma_full, err);
    ge->window = c->window;
    ge->est_u = ge->est_u_full;
    ge->est_sigma = ge->est_sigma_full;
    if (rc || isnan(c->window))
        return rc;
    rc = sph_compare_window_key(gold, c, "est_window_tmax", &tmax, err);
    if (!rc && c->window > tmax)
        return sph_error_set(err, SPH_EFORMAT,
                             "%s: [thresholds] window = %g of %s exceeds the gold reference's '# est_window_tmax: %g' "
                             "(it states no error estimate beyond)",
                             sph_series_path(gold), c->window, c->path, tmax);
    if (!rc)
        rc = sph_compare_window_key(gold, c, "est_err_u_window", &ge->est_u, err);
    if (!rc)
        rc = sph_compare_window_key(gold, c, "est_err_sigma_window", &ge->est_sigma, err);
    return rc;
}

/* The accuracy metrics against each reference over one window (INFINITY: the full run). */
typedef struct {
    sph_accuracy g, m, p, mg, pg;
} sph_compare_acc;

static int sph_compare_accuracy(const sph_compare_input *in, double tmax, sph_compare_acc *a, sph_error *err)
{
    const sph_case *c = in->c;
    int rc = sph_metrics_compare_window(in->run, in->gold, c->dt_out, c->t_end, tmax, &a->g, err);
    if (!rc && in->matched) {
        rc = sph_metrics_compare_window(in->run, in->matched, c->dt_out, c->t_end, tmax, &a->m, err);
        if (!rc)
            rc = sph_metrics_compare_window(in->matched, in->gold, c->dt_out, -1.0, tmax, &a->mg, err);
    }
    if (!rc && in->paper) {
        rc = sph_metrics_compare_window(in->run, in->paper, c->dt_out, c->t_end, tmax, &a->p, err);
        if (!rc)
            rc = sph_metrics_compare_window(in->paper, in->gold, c->dt_out, -1.0, tmax, &a->pg, err);
    }
    return rc;
}

/* metric k of the accuracy rows: e_u, e_u_rms, e_sigma, then the stress components */
static double sph_compare_metric(const sph_accuracy *a, int k)
{
    return k == 0 ? a->e_u : k == 1 ? a->e_u_rms : k == 2 ? a->e_sigma : a->e_comp[k - 3];
}

static sph_row *sph_compare_row(const sph_compare_input *in, sph_row *rows, size_t *n, const char *metric)
{
    sph_row *r = &rows[(*n)++];
    sph_rows_init(r);
    strcpy(r->case_name, in->c->name);
    r->particles = in->particles;
    sph_error_copy(r->kernel, sizeof r->kernel, in->kernel);
    sph_error_copy(r->metric, sizeof r->metric, metric);
    return r;
}

static void sph_compare_label(char *dst, size_t cap, const char *label)
{
    sph_error_copy(dst, cap, label ? label : "");
}

static int sph_compare_check_case(const sph_series *s, const char *name, sph_error *err)
{
    const char *c = s ? sph_series_meta(s, "case") : NULL;
    if (c && strcmp(c, name) != 0)
        return sph_error_set(err, SPH_EFORMAT, "%s: metadata says case %s, the comparison expects %s",
                             sph_series_path(s), c, name);
    return SPH_OK;
}

static int sph_compare_check_meta(const sph_compare_input *in, sph_error *err)
{
    const char *p = sph_series_meta(in->run, "particles"), *k = sph_series_meta(in->run, "kernel");
    int rc = sph_compare_check_case(in->run, in->c->name, err);
    if (!rc)
        rc = sph_compare_check_case(in->gold, in->c->name, err);
    if (!rc)
        rc = sph_compare_check_case(in->matched, in->c->name, err);
    if (!rc)
        rc = sph_compare_check_case(in->paper, in->c->name, err);
    if (rc)
        return rc;
    if (p && strtol(p, NULL, 10) != in->particles)
        return sph_error_set(err, SPH_EFORMAT, "%s: metadata says particles %s, the comparison expects %ld",
                             sph_series_path(in->run), p, in->particles);
    if (k && strcmp(k, in->kernel) != 0)
        return sph_error_set(err, SPH_EFORMAT, "%s: metadata says kernel %s, the comparison expects %s",
                             sph_series_path(in->run), k, in->kernel);
    return SPH_OK;
}

/* The accuracy rows over t <= tmax; judged (thresholds applied) or info rows named <metric><suffix>. */
static void sph_compare_acc_rows(const sph_compare_input *in, const sph_compare_acc *a, int judged,
                                 const char *suffix, const char *reference, double est_u, double est_s,
                                 sph_row *rows, size_t *n)
{
    static const char *const names[3 + SPH_NSIGMA] = {"e_u",   "e_u_rms", "e_sigma", "e_sxx",
                                                      "e_syy", "e_sxy",   "e_szz"};
    int k, xf = sph_case_expect_fail(in->c, in->kernel);
    for (k = 0; k < 3 + SPH_NSIGMA; k++) {
        char metric[sizeof rows[0].metric];
        sph_row *r;
        snprintf(metric, sizeof metric, "%s%s", names[k], suffix);
        r = sph_compare_row(in, rows, n, metric);
        r->value = sph_compare_metric(&a->g, k);
        r->threshold = judged && k < 3 ? sph_case_threshold(in->c, names[k], in->particles) : NAN;
        sph_error_copy(r->reference, sizeof r->reference, reference);
        r->ref_err = k < 2 ? est_u : est_s;
        r->verdict = sph_verdict_decide(r->value, r->threshold, r->ref_err, 1, xf);
        if (in->matched) {
            r->matched.value = sph_compare_metric(&a->m, k);
            r->matched.ref_err = sph_compare_metric(&a->mg, k);
            sph_compare_label(r->matched.ref, sizeof r->matched.ref, in->matched_label);
        }
        if (in->paper) {
            r->paper.value = sph_compare_metric(&a->p, k);
            r->paper.ref_err = sph_compare_metric(&a->pg, k);
            sph_compare_label(r->paper.ref, sizeof r->paper.ref, in->paper_label);
        }
    }
}

int sph_compare_rows(const sph_compare_input *in, sph_row *rows, size_t *n, sph_error *err)
{
    sph_compare_acc win, full;
    sph_compare_errors ge;
    sph_energy en;
    int rc, xf = sph_case_expect_fail(in->c, in->kernel), k, windowed = !isnan(in->c->window);

    *n = 0;
    rc = sph_compare_check_meta(in, err);
    if (!rc)
        rc = sph_compare_gold_errors(in->gold, in->c, &ge, err);
    if (!rc)
        rc = sph_compare_accuracy(in, INFINITY, &full, err);
    if (!rc && windowed)
        rc = sph_compare_accuracy(in, in->c->window, &win, err);
    if (!rc)
        rc = sph_metrics_energy(in->run, &en, err);
    if (rc)
        return rc;

    if (windowed) {
        char ref[sizeof rows[0].reference];
        snprintf(ref, sizeof ref, "gold t<=%g", in->c->window);
        sph_compare_acc_rows(in, &win, 1, "", ref, ge.est_u, ge.est_sigma, rows, n);
        sph_compare_acc_rows(in, &full, 0, "_full", "gold", ge.est_u_full, ge.est_sigma_full, rows, n);
    } else {
        sph_compare_acc_rows(in, &full, 1, "", "gold", ge.est_u_full, ge.est_sigma_full, rows, n);
    }
    {
        const char *en_names[3] = {"drift", "balance", "hg"};
        double en_val[3] = {en.drift, en.balance, en.hg};
        for (k = 0; k < 3; k++) {
            sph_row *r;
            double th = sph_case_threshold(in->c, en_names[k], in->particles);
            if (k == 2 && !en.has_hg) {
                if (!isnan(th))
                    return sph_error_set(err, SPH_ECOLUMN, "%s:%d: missing column 'hg' needed by the hg threshold of %s",
                                         sph_series_path(in->run), in->run->csv->header_line, in->c->path);
                continue;
            }
            r = sph_compare_row(in, rows, n, en_names[k]);
            r->value = en_val[k];
            r->threshold = th;
            strcpy(r->reference, k < 2 ? "E(0)" : "none");
            r->verdict = sph_verdict_decide(r->value, r->threshold, NAN, 0, xf);
        }
    }
    {
        /* an exact case's field errors over all particles or nodes: max_t e(t) / max_t |exact|(t) */
        static const char *const fe[6] = {"eu_l2", "eu_max", "ev_l2", "ev_max", "es_l2", "es_max"};
        for (k = 0; k < 6; k++) {
            char norm[16];
            int ce = sph_csv_column(in->run->csv, fe[k]), cn;
            size_t i;
            double em = 0.0, nm = 0.0;
            sph_row *r;
            if (ce < 0)
                continue;
            snprintf(norm, sizeof norm, "n%s", fe[k] + 1);
            cn = sph_series_column(in->run, norm, err);
            if (cn < 0)
                return SPH_ECOLUMN;
            for (i = 0; i < in->run->nrows; i++) {
                em = fmax(em, sph_series_get(in->run, i, ce));
                nm = fmax(nm, sph_series_get(in->run, i, cn));
            }
            r = sph_compare_row(in, rows, n, fe[k]);
            r->value = nm > 0.0 ? em / nm : NAN;
            r->threshold = sph_case_threshold(in->c, fe[k], in->particles);
            strcpy(r->reference, "exact u*");
            r->ref_err = 0.0;
            r->verdict = sph_verdict_decide(r->value, r->threshold, 0.0, 1, xf);
        }
    }
    if (in->c->free_body) {
        sph_momentum mo;
        sph_row *r;
        rc = sph_metrics_momentum(in->run, &mo, err);
        if (rc)
            return rc;
        r = sph_compare_row(in, rows, n, "momentum");
        r->value = mo.dp;
        strcpy(r->reference, "P(0)");
        r = sph_compare_row(in, rows, n, "ang_momentum");
        r->value = mo.dl;
        strcpy(r->reference, "L(0)");
    }
    return SPH_OK;
}

size_t sph_compare_count(const sph_row *rows, size_t n, sph_verdict v)
{
    size_t i, c = 0;
    for (i = 0; i < n; i++)
        c += rows[i].verdict == v;
    return c;
}
