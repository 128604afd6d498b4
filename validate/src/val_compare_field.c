/* The field rows (SPEC section 7, "Field errors"): the run's u, v and sigma against the gold's on the gold's
   grid at every gold field time; eu_field = max_t e_L2 / max_t n_L2 of u, eu_field_max = max_t e_max /
   max_t n_max, likewise ev and esigma; with a case window over t <= window, and _full over the whole run. */
#include "val_compare.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *const val_compare_field_names[VAL_FQ_N] = {"eu_field", "ev_field", "esigma_field"};
static const char *const val_compare_field_keys[VAL_FQ_N] = {"est_err_field_u", "est_err_field_v",
                                                            "est_err_field_sigma"};

/* The gold's own error of row metric: '# est_err_field_<q>[_max][_window]:', NaN when absent. */
static int val_compare_field_est(const val_field_file *gold, int q, int max, int window, double *x)
{
    char key[64];
    snprintf(key, sizeof key, "%s%s%s", val_compare_field_keys[q], max ? "_max" : "", window ? "_window" : "");
    return val_compare_csv_number(gold->csv, key, x);
}

/* The errors over t <= tmax: of the run against the gold (g), and with a matched FEM field file of the run
   against it (m) and of it against the gold (mg). */
typedef struct {
    val_field_errors g, m, mg;
} val_compare_field_acc;

/* The six rows over t <= tmax: judged (thresholds) or info, named <metric><suffix>. */
static int val_compare_field_set(const val_compare_input *in, const val_field_grid *g,
                                 const val_compare_field_acc *a, int judged, int window, const char *suffix,
                                 val_row *rows, size_t *n)
{
    const val_field_errors *e = &a->g;
    int xf = !in->grade && sph_case_expect_fail(in->c, in->kernel), q, max, rc = SPH_OK, i, j;
    size_t npts = 0;
    for (j = 0; j < g->ny; j++)
        for (i = 0; i < g->nx; i++)
            npts += (size_t)val_field_point_counts(g, i, j);
    for (max = 0; max < 2 && !rc; max++)
        for (q = 0; q < VAL_FQ_N && !rc; q++) {
            char metric[sizeof rows[0].metric], base[sizeof rows[0].metric];
            val_row *r;
            snprintf(base, sizeof base, "%s%s", val_compare_field_names[q], max ? "_max" : "");
            snprintf(metric, sizeof metric, "%s%s", base, suffix);
            r = val_compare_row(in, rows, n, metric);
            r->value = max ? e->max[q] : e->l2[q];
            r->threshold = judged ? sph_case_threshold(in->c, base, in->particles) : NAN;
            if (g->ncorners)
                snprintf(r->reference, sizeof r->reference, "gold fields (%zu points, r > %g)", npts, g->exclude_r);
            else
                snprintf(r->reference, sizeof r->reference, "gold fields (%zu points)", npts);
            rc = val_compare_field_est(in->gold_fields, q, max, window, &r->ref_err);
            r->verdict = val_verdict_decide(r->value, r->threshold, r->ref_err, 1, xf);
            if (in->matched_fields) {
                r->matched.value = max ? a->m.max[q] : a->m.l2[q];
                r->matched.ref_err = max ? a->mg.max[q] : a->mg.l2[q];
                snprintf(r->matched.ref, sizeof r->matched.ref, "%s", in->matched_label ? in->matched_label : "");
            }
        }
    return rc;
}

/* The errors of every pair over t <= tmax from the per-time norms (nm: run-gold, mm: run-matched, mg:
   matched-gold; each over the times of its reference). */
static void val_compare_field_window(const val_compare_input *in, val_field_norms *const nm[3], double tmax,
                                     val_compare_field_acc *a)
{
    const double tol = 1e-9 * in->c->t_end;
    val_field_summary(nm[0], in->gold_fields->ntimes, tmax, tol, &a->g);
    if (in->matched_fields) {
        val_field_summary(nm[1], in->matched_fields->ntimes, tmax, tol, &a->m);
        val_field_summary(nm[2], in->gold_fields->ntimes, tmax, tol, &a->mg);
    }
}

int val_compare_field_rows(const val_compare_input *in, val_row *rows, size_t *n)
{
    const sph_case *c = in->c;
    val_field_grid g = {0};
    val_compare_field_acc win, full;
    val_field_norms *work = NULL, *nm[3] = {in->field_norms, NULL, NULL};
    int rc;
    if (!in->run_fields || !in->gold_fields)
        return SPH_OK;
    if (*n + 4 * VAL_FQ_N > VAL_COMPARE_MAX_ROWS)
        return sph_error(SPH_EINVAL, "%s: more than %d comparison rows", c->path, VAL_COMPARE_MAX_ROWS);
    g.nx = c->fields_nx;
    g.ny = c->fields_ny;
    g.W = c->W;
    g.H = c->H;
    g.t_end = c->t_end;
    val_field_grid_corners(&g, c->clamped, c->fields_corner_radius);
    rc = val_compare_case_check(in->run_fields->csv, c->name);
    if (!rc)
        rc = val_compare_case_check(in->gold_fields->csv, c->name);
    if (!rc)
        rc = val_compare_case_check(in->matched_fields ? in->matched_fields->csv : NULL, c->name);
    if (!rc)
        rc = val_field_compare(in->run_fields, in->gold_fields, &g, nm[0]);
    if (!rc && in->matched_fields) {
        work = malloc((in->matched_fields->ntimes + in->gold_fields->ntimes) * sizeof *work);
        if (!work)
            return sph_error(SPH_ENOMEM, "out of memory");
        nm[1] = work;
        nm[2] = work + in->matched_fields->ntimes;
        rc = val_field_compare(in->run_fields, in->matched_fields, &g, nm[1]);
        if (!rc)
            rc = val_field_compare(in->matched_fields, in->gold_fields, &g, nm[2]);
    }
    if (!rc) {
        val_compare_field_window(in, nm, INFINITY, &full);
        if (isnan(c->window))
            rc = val_compare_field_set(in, &g, &full, 1, 0, "", rows, n);
        else {
            val_compare_field_window(in, nm, c->window, &win);
            rc = val_compare_field_set(in, &g, &win, 1, 1, "", rows, n);
            if (!rc)
                rc = val_compare_field_set(in, &g, &full, 0, 0, "_full", rows, n);
        }
    }
    free(work);
    return rc;
}
