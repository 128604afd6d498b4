#include "sph_compare.h"

#include <errno.h>
#include <math.h>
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

static int sph_compare_against(const sph_compare_input *in, const sph_series *ref, sph_accuracy *acc,
                               sph_error *err)
{
    return sph_metrics_compare(in->run, ref, in->c->dt_out, in->c->t_end, acc, err);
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

int sph_compare_rows(const sph_compare_input *in, sph_row *rows, size_t *n, sph_error *err)
{
    sph_accuracy g, m, p, mg, pg;
    sph_energy en;
    double est_u, est_s;
    int rc, xf = sph_case_expect_fail(in->c, in->kernel), k;
    const char *names[3 + SPH_NSIGMA] = {"e_u", "e_u_rms", "e_sigma", "e_sxx", "e_syy", "e_sxy", "e_szz"};

    *n = 0;
    rc = sph_compare_check_meta(in, err);
    if (!rc)
        rc = sph_compare_ref_errors(in->gold, &est_u, &est_s, err);
    if (!rc)
        rc = sph_compare_against(in, in->gold, &g, err);
    if (!rc && in->matched) {
        rc = sph_compare_against(in, in->matched, &m, err);
        if (!rc)
            rc = sph_metrics_compare(in->matched, in->gold, in->c->dt_out, -1.0, &mg, err);
    }
    if (!rc && in->paper) {
        rc = sph_compare_against(in, in->paper, &p, err);
        if (!rc)
            rc = sph_metrics_compare(in->paper, in->gold, in->c->dt_out, -1.0, &pg, err);
    }
    if (!rc)
        rc = sph_metrics_energy(in->run, &en, err);
    if (rc)
        return rc;

    for (k = 0; k < 3 + SPH_NSIGMA; k++) {
        sph_row *r = sph_compare_row(in, rows, n, names[k]);
        int is_u = k < 2;
        double gv = k == 0 ? g.e_u : k == 1 ? g.e_u_rms : k == 2 ? g.e_sigma : g.e_comp[k - 3];
        r->value = gv;
        r->threshold = k < 3 ? sph_case_threshold(in->c, names[k], in->particles) : NAN;
        strcpy(r->reference, "gold");
        r->ref_err = is_u ? est_u : est_s;
        r->verdict = sph_verdict_decide(r->value, r->threshold, r->ref_err, 1, xf);
        if (in->matched) {
            r->matched.value = k == 0 ? m.e_u : k == 1 ? m.e_u_rms : k == 2 ? m.e_sigma : m.e_comp[k - 3];
            r->matched.ref_err = k == 0 ? mg.e_u : k == 1 ? mg.e_u_rms : k == 2 ? mg.e_sigma : mg.e_comp[k - 3];
            sph_compare_label(r->matched.ref, sizeof r->matched.ref, in->matched_label);
        }
        if (in->paper) {
            r->paper.value = k == 0 ? p.e_u : k == 1 ? p.e_u_rms : k == 2 ? p.e_sigma : p.e_comp[k - 3];
            r->paper.ref_err = k == 0 ? pg.e_u : k == 1 ? pg.e_u_rms : k == 2 ? pg.e_sigma : pg.e_comp[k - 3];
            sph_compare_label(r->paper.ref, sizeof r->paper.ref, in->paper_label);
        }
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
