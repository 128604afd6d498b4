/* The oscillation rows of a case with [period] component (SPEC section 7, "Period"): the run's mean
   period against the gold's (reference fem) and against linear theory ([period] theory), its spread,
   and its amplitude decay per period against the same two references. */
#include "val_compare.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "val_period.h"

/* |a - b| / |b|; a run that does not oscillate (NaN) is infinitely far from any reference */
static double val_compare_period_rel(double a, double b)
{
    return isnan(a) ? INFINITY : fabs(a - b) / fabs(b);
}

static double val_compare_period_abs(double a, double b)
{
    return isnan(a) ? INFINITY : fabs(a - b);
}

/* The row of metric against the gold (reference fem, judged against [thresholds] metric, with the
   matched-mesh and paper columns: the run against each, and each one's own distance from the gold) and,
   where theory is a number, its info row <metric>_th against theory. v: the run's, gold's, matched and paper values. */
static void val_compare_period_pair(const val_compare_input *in, val_row *rows, size_t *n, const char *metric,
                                    const double v[4], double est, double theory, int xf,
                                    double (*diff)(double, double))
{
    val_row *r = val_compare_row(in, rows, n, metric);
    r->value = diff(v[0], v[1]);
    r->threshold = sph_case_threshold(in->c, metric, in->particles);
    strcpy(r->reference, "fem");
    r->ref_err = est;
    r->verdict = val_verdict_decide(r->value, r->threshold, r->ref_err, 1, xf);
    if (in->matched) {
        r->matched.value = diff(v[0], v[2]);
        r->matched.ref_err = diff(v[2], v[1]);
        snprintf(r->matched.ref, sizeof r->matched.ref, "%s", in->matched_label ? in->matched_label : "");
    }
    if (in->paper) {
        r->paper.value = diff(v[0], v[3]);
        r->paper.ref_err = diff(v[3], v[1]);
        snprintf(r->paper.ref, sizeof r->paper.ref, "%s", in->paper_label ? in->paper_label : "");
    }
    if (!isnan(theory)) { /* its own metric name <metric>_th: a row is found by case, N, kernel and metric */
        char th[sizeof r->metric];
        snprintf(th, sizeof th, "%s_th", metric);
        r = val_compare_row(in, rows, n, th);
        r->value = diff(v[0], theory);
        strcpy(r->reference, "theory");
    }
}

static int val_compare_period_of(const val_series *s, const char *col, double tmax, val_period *p, int need)
{
    int rc = val_period_measure(s, col, tmax, p);
    if (!rc && need && (p->n_periods == 0 || isnan(p->amp_decay)))
        return sph_error(SPH_EMATH, "%s: %s shows %d full periods and %d half cycles over t <= %g; a reference "
                                    "needs one period and two half cycles", val_series_path(s), col, p->n_periods,
                         p->n_peaks, tmax);
    return rc;
}

int val_compare_period_rows(const val_compare_input *in, val_row *rows, size_t *n)
{
    const sph_case *c = in->c;
    const char *col = c->period_component;
    const double tmax = isnan(c->window) ? INFINITY : c->window, theory = val_period_theory(c);
    const int xf = !in->grade && sph_case_expect_fail(c, in->kernel);
    const int with_theory = !strcmp(c->period_theory, "euler-bernoulli");
    val_period run, gold, matched = {0}, paper = {0};
    double est_period, est_decay;
    val_row *r;
    int rc;

    if (!strcmp(col, "none"))
        return SPH_OK;
    if (with_theory && isnan(theory))
        return sph_error(SPH_EINVAL, "%s: [period] theory = euler-bernoulli needs exactly one clamped edge (a "
                                     "cantilever)", c->path);
    rc = val_compare_period_of(in->run, col, tmax, &run, 0);
    if (!rc)
        rc = val_compare_period_of(in->gold, col, tmax, &gold, 1);
    if (!rc && in->matched)
        rc = val_compare_period_of(in->matched, col, tmax, &matched, 1);
    if (!rc && in->paper)
        rc = val_compare_period_of(in->paper, col, tmax, &paper, 1);
    if (!rc)
        rc = val_compare_meta_number(in->gold, "est_err_period", &est_period);
    if (!rc)
        rc = val_compare_meta_number(in->gold, "est_err_amp_decay", &est_decay);
    if (rc)
        return rc;

    /* period: the relative difference of the mean periods */
    {
        const double v[4] = {run.mean, gold.mean, matched.mean, paper.mean};
        val_compare_period_pair(in, rows, n, "period", v, est_period, with_theory ? theory : NAN, xf,
                                val_compare_period_rel);
    }
    /* the run's own mean period [time] and the spread of its full periods, relative to the mean */
    r = val_compare_row(in, rows, n, "period_mean");
    r->value = run.n_periods ? run.mean : NAN;
    strcpy(r->reference, "run");
    r = val_compare_row(in, rows, n, "period_spread");
    r->value = run.n_periods ? run.spread / run.mean : INFINITY;
    r->threshold = sph_case_threshold(c, "period_spread", in->particles);
    strcpy(r->reference, "run");
    r->verdict = val_verdict_decide(r->value, r->threshold, NAN, 0, xf);
    /* amplitude decay per period: the difference to the gold's; linear undamped theory has none */
    {
        const double v[4] = {run.amp_decay, gold.amp_decay, matched.amp_decay, paper.amp_decay};
        val_compare_period_pair(in, rows, n, "amp_decay", v, est_decay, with_theory ? 0.0 : NAN, xf,
                                val_compare_period_abs);
    }
    return SPH_OK;
}
