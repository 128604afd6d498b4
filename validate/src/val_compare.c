#include "val_compare.h"
#include "val_cli.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "val_metrics.h"

int val_compare_csv_number(const val_csv *t, const char *key, double *x)
{
    const char *v = val_csv_meta_get(t, key);
    char *end;
    *x = NAN;
    if (!v)
        return SPH_OK;
    errno = 0;
    *x = strtod(v, &end);
    if (end == v || *end != '\0' || errno || !isfinite(*x) || *x < 0.0)
        return sph_error(SPH_EFORMAT, "%s: metadata '# %s: %s' is not a non-negative number", t->path, key, v);
    return SPH_OK;
}

int val_compare_meta_number(const val_series *s, const char *key, double *x)
{
    return val_compare_csv_number(s->csv, key, x);
}

int val_compare_ref_errors(const val_series *gold, double *est_u, double *est_sigma)
{
    int rc = val_compare_meta_number(gold, "est_err_u", est_u);
    if (!rc)
        rc = val_compare_meta_number(gold, "est_err_sigma", est_sigma);
    return rc;
}

static int val_compare_window_key(const val_series *gold, const sph_case *c, const char *key, double *x)
{
    int rc = val_compare_meta_number(gold, key, x);
    if (!rc && isnan(*x))
        return sph_error(SPH_EINVAL,
                             "%s: no '# %s:' in the gold reference's header, needed by [thresholds] window = %g "
                             "of %s (the gold's own error over that window)",
                             val_series_path(gold), key, c->window, c->path);
    return rc;
}

int val_compare_gold_errors(const val_series *gold, const sph_case *c, val_compare_errors *ge)
{
    double tmax;
    int rc = val_compare_ref_errors(gold, &ge->est_u_full, &ge->est_sigma_full);
    ge->window = c->window;
    ge->est_u = ge->est_u_full;
    ge->est_sigma = ge->est_sigma_full;
    if (rc || isnan(c->window))
        return rc;
    rc = val_compare_window_key(gold, c, "est_window_tmax", &tmax);
    if (!rc && c->window > tmax)
        return sph_error(SPH_EFORMAT,
                             "%s: [thresholds] window = %g of %s exceeds the gold reference's '# est_window_tmax: %g' "
                             "(it states no error estimate beyond)",
                             val_series_path(gold), c->window, c->path, tmax);
    if (!rc)
        rc = val_compare_window_key(gold, c, "est_err_u_window", &ge->est_u);
    if (!rc)
        rc = val_compare_window_key(gold, c, "est_err_sigma_window", &ge->est_sigma);
    return rc;
}

/* The accuracy metrics against each reference over one window (INFINITY: the full run). */
typedef struct {
    val_accuracy g, m, p, mg, pg;
} val_compare_acc;

static int val_compare_accuracy(const val_compare_input *in, double tmax, val_compare_acc *a)
{
    const sph_case *c = in->c;
    int rc = val_metrics_compare(in->run, in->gold, c->dt_out, c->t_end, tmax, &a->g);
    if (!rc && in->matched) {
        rc = val_metrics_compare(in->run, in->matched, c->dt_out, c->t_end, tmax, &a->m);
        if (!rc)
            rc = val_metrics_compare(in->matched, in->gold, c->dt_out, -1.0, tmax, &a->mg);
    }
    if (!rc && in->paper) {
        rc = val_metrics_compare(in->run, in->paper, c->dt_out, c->t_end, tmax, &a->p);
        if (!rc)
            rc = val_metrics_compare(in->paper, in->gold, c->dt_out, -1.0, tmax, &a->pg);
    }
    return rc;
}

/* metric k of the accuracy rows: e_u, e_u_rms, e_sigma, then the stress components */
static double val_compare_metric(const val_accuracy *a, int k)
{
    return k == 0 ? a->e_u : k == 1 ? a->e_u_rms : k == 2 ? a->e_sigma : a->e_comp[k - 3];
}

val_row *val_compare_row(const val_compare_input *in, val_row *rows, size_t *n, const char *metric)
{
    val_row *r = &rows[(*n)++];
    val_rows_init(r);
    strcpy(r->case_name, in->c->name);
    r->particles = in->particles;
    snprintf(r->kernel, sizeof r->kernel, "%s", in->kernel);
    snprintf(r->metric, sizeof r->metric, "%s", metric);
    return r;
}

static void val_compare_label(char *dst, size_t cap, const char *label)
{
    snprintf(dst, cap, "%s", label ? label : "");
}

int val_compare_case_check(const val_csv *t, const char *name)
{
    const char *c = t ? val_csv_meta_get(t, "case") : NULL;
    if (c && strcmp(c, name) != 0)
        return sph_error(SPH_EFORMAT, "%s: metadata says case %s, the comparison expects %s", t->path, c, name);
    return SPH_OK;
}

static int val_compare_check_case(const val_series *s, const char *name)
{
    return val_compare_case_check(s ? s->csv : NULL, name);
}

static int val_compare_check_meta(const val_compare_input *in)
{
    const char *p = val_series_meta(in->run, "particles"), *k = val_series_meta(in->run, "kernel");
    int rc = val_compare_check_case(in->run, in->c->name);
    if (!rc)
        rc = val_compare_check_case(in->gold, in->c->name);
    if (!rc)
        rc = val_compare_check_case(in->matched, in->c->name);
    if (!rc)
        rc = val_compare_check_case(in->paper, in->c->name);
    if (rc)
        return rc;
    long n = 0;
    if (p && (!in->grade || in->particles > 0) && (val_cli_count(p, &n) || n != in->particles))
        return sph_error(SPH_EFORMAT, "%s: metadata says particles %s, the comparison expects %ld",
                             val_series_path(in->run), p, in->particles);
    if (k && !in->grade && strcmp(k, in->kernel) != 0)
        return sph_error(SPH_EFORMAT, "%s: metadata says kernel %s, the comparison expects %s",
                             val_series_path(in->run), k, in->kernel);
    return SPH_OK;
}

/* The accuracy rows over t <= tmax; judged (thresholds applied) or info rows named <metric><suffix>. */
static void val_compare_acc_rows(const val_compare_input *in, const val_compare_acc *a, int judged,
                                 const char *suffix, const char *reference, double est_u, double est_s,
                                 val_row *rows, size_t *n)
{
    static const char *const names[3 + VAL_NSIGMA] = {"e_u",   "e_u_rms", "e_sigma", "e_sxx",
                                                      "e_syy", "e_sxy",   "e_szz"};
    int k, xf = !in->grade && sph_case_expect_fail(in->c, in->kernel);
    for (k = 0; k < 3 + VAL_NSIGMA; k++) {
        char metric[sizeof rows[0].metric];
        val_row *r;
        snprintf(metric, sizeof metric, "%s%s", names[k], suffix);
        r = val_compare_row(in, rows, n, metric);
        r->value = val_compare_metric(&a->g, k);
        r->threshold = judged && k < 3 ? sph_case_threshold(in->c, names[k], in->particles) : NAN;
        snprintf(r->reference, sizeof r->reference, "%s", reference);
        r->ref_err = k < 2 ? est_u : est_s;
        r->verdict = val_verdict_decide(r->value, r->threshold, r->ref_err, 1, xf);
        if (in->matched) {
            r->matched.value = val_compare_metric(&a->m, k);
            r->matched.ref_err = val_compare_metric(&a->mg, k);
            val_compare_label(r->matched.ref, sizeof r->matched.ref, in->matched_label);
        }
        if (in->paper) {
            r->paper.value = val_compare_metric(&a->p, k);
            r->paper.ref_err = val_compare_metric(&a->pg, k);
            val_compare_label(r->paper.ref, sizeof r->paper.ref, in->paper_label);
        }
    }
}

int val_compare_rows(const val_compare_input *in, val_row *rows, size_t *n)
{
    val_compare_acc win, full;
    val_compare_errors ge;
    val_energy en;
    int rc, xf = !in->grade && sph_case_expect_fail(in->c, in->kernel), k, windowed = !isnan(in->c->window);

    *n = 0;
    rc = val_compare_check_meta(in);
    if (!rc)
        rc = val_compare_gold_errors(in->gold, in->c, &ge);
    if (!rc)
        rc = val_compare_accuracy(in, INFINITY, &full);
    if (!rc && windowed)
        rc = val_compare_accuracy(in, in->c->window, &win);
    if (!rc)
        rc = in->grade ? val_metrics_energy_present(in->run, INFINITY, &en)
                       : val_metrics_energy(in->run, INFINITY, &en);
    if (rc)
        return rc;

    if (windowed) {
        char ref[sizeof rows[0].reference];
        snprintf(ref, sizeof ref, "gold t<=%g", in->c->window);
        val_compare_acc_rows(in, &win, 1, "", ref, ge.est_u, ge.est_sigma, rows, n);
        val_compare_acc_rows(in, &full, 0, "_full", "gold", ge.est_u_full, ge.est_sigma_full, rows, n);
    } else {
        val_compare_acc_rows(in, &full, 1, "", "gold", ge.est_u_full, ge.est_sigma_full, rows, n);
    }
    {
        const char *en_names[3] = {"drift", "balance", "hg"};
        double en_val[3] = {en.drift, en.balance, en.hg};
        for (k = 0; k < 3; k++) {
            val_row *r;
            double th = sph_case_threshold(in->c, en_names[k], in->particles);
            if ((k == 0 && !en.has_drift) || (k == 1 && !en.has_balance))
                continue; /* only in grade mode: the run has no K, U (D, Whg) columns */
            if (k == 2 && !en.has_hg) {
                if (!isnan(th) && !in->grade)
                    return sph_error(SPH_ECOLUMN, "%s:%d: missing column 'hg' needed by the hg threshold of %s",
                                         val_series_path(in->run), in->run->csv->header_line, in->c->path);
                continue;
            }
            r = val_compare_row(in, rows, n, en_names[k]);
            r->value = en_val[k];
            r->threshold = th;
            strcpy(r->reference, k < 2 ? "E(0)" : "none");
            r->verdict = val_verdict_decide(r->value, r->threshold, NAN, 0, xf);
        }
    }
    {
        /* an exact case's field errors over all particles or nodes: max_t e(t) / max_t |exact|(t) */
        static const char *const fe[6] = {"eu_l2", "eu_max", "ev_l2", "ev_max", "es_l2", "es_max"};
        for (k = 0; k < 6; k++) {
            char norm[16];
            int ce = val_csv_column(in->run->csv, fe[k]), cn;
            size_t i;
            double em = 0.0, nm = 0.0;
            val_row *r;
            if (ce < 0)
                continue;
            snprintf(norm, sizeof norm, "n%s", fe[k] + 1);
            cn = val_series_column(in->run, norm);
            if (cn < 0)
                return SPH_ECOLUMN;
            for (i = 0; i < in->run->nrows; i++) {
                em = fmax(em, val_series_get(in->run, i, ce));
                nm = fmax(nm, val_series_get(in->run, i, cn));
            }
            r = val_compare_row(in, rows, n, fe[k]);
            r->value = nm > 0.0 ? em / nm : NAN;
            r->threshold = sph_case_threshold(in->c, fe[k], in->particles);
            strcpy(r->reference, "exact u*");
            r->ref_err = 0.0;
            r->verdict = val_verdict_decide(r->value, r->threshold, 0.0, 1, xf);
        }
    }
    if (in->c->free_body && !(in->grade && val_csv_column(in->run->csv, "Px") < 0)) {
        val_momentum mo;
        val_row *r;
        rc = val_metrics_momentum(in->run, &mo);
        if (rc)
            return rc;
        r = val_compare_row(in, rows, n, "momentum");
        r->value = mo.dp;
        strcpy(r->reference, "P(0)");
        r = val_compare_row(in, rows, n, "ang_momentum");
        r->value = mo.dl;
        strcpy(r->reference, "L(0)");
    }
    rc = val_compare_field_rows(in, rows, n);
    return rc ? rc : val_compare_period_rows(in, rows, n);
}

size_t val_compare_count(const val_row *rows, size_t n, val_verdict v)
{
    size_t i, c = 0;
    for (i = 0; i < n; i++)
        c += rows[i].verdict == v;
    return c;
}
