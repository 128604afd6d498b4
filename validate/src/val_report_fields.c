/* The report's field plots (SPEC section 7, "Field errors") of a case with [fields] and a gold field file:
   <case>-fields, the relative L2 errors of u and sigma over time of each SPH run and each matched FEM run
   against the gold; <case>-map-<N>-<kernel>-t<time>, the heat maps of |e_u| and |e_sigma| over the
   reference rectangle at each [fields] maps time, the SPH run beside the FEM run of as many nodes. */
#include "val_report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "val_field.h"
#include "val_cli.h"

/* the gold's field file, read, and the case's grid */
typedef struct {
    val_field_file *gold;
    val_field_grid g;
} val_report_gold_fields;

static const val_manifest_entry *val_report_gold_entry(const val_report *rep, const sph_case *c)
{
    size_t i;
    for (i = 0; i < rep->ne; i++)
        if (!strcmp(rep->e[i].kind, "gold") && !strcmp(rep->e[i].case_name, c->name))
            return &rep->e[i];
    return NULL;
}

/* the field file beside m's run file, read (NULL when absent or unreadable: said on note and stderr) */
static val_field_file *val_report_fields_of(const val_manifest_entry *m, FILE *note)
{
    char path[1200];
    val_field_file *f = NULL;
    FILE *t;
    if (val_field_path(m->path, path, sizeof path))
        return NULL;
    t = fopen(path, "r");
    if (!t)
        return NULL;
    fclose(t);
    sph_error_clear();
    if (val_field_read(path, &f)) {
        if (note)
            fprintf(note, "# skipped %s: %s\n", path, sph_error_message());
        fprintf(stderr, "sph_report: the field plots leave out %s: %s\n", path, sph_error_message());
        return NULL;
    }
    return f;
}

int val_report_fields_any(const val_report *rep, const sph_case *c)
{
    const val_manifest_entry *g = val_report_gold_entry(rep, c);
    char path[1200];
    FILE *t;
    if (c->fields_nx <= 0 || !g || val_field_path(g->path, path, sizeof path))
        return 0;
    t = fopen(path, "r");
    if (t)
        fclose(t);
    return t != NULL;
}

/* The FEM run matched to SPH entry m (its rows' matched reference "fem <label>"), or NULL. */
static const val_manifest_entry *val_report_matched_fem(const val_report *rep, const val_manifest_entry *m)
{
    long n;
    size_t i, j;
    if (val_cli_count(m->a, &n))
        return NULL;
    for (i = 0; i < rep->nrows; i++) {
        const val_row *r = &rep->rows[i];
        if (strcmp(r->case_name, m->case_name) || r->particles != n || strcmp(r->kernel, m->b) ||
            strncmp(r->matched.ref, "fem ", 4))
            continue;
        for (j = 0; j < rep->ne; j++)
            if (!strcmp(rep->e[j].kind, "fem") && !strcmp(rep->e[j].case_name, m->case_name) &&
                !strcmp(rep->e[j].a, r->matched.ref + 4))
                return &rep->e[j];
    }
    return NULL;
}

/* An SPH run of the default suite drawn in the report: rows in it, its kernel not expected to fail. */
static int val_report_fields_sph(const val_report *rep, const sph_case *c, const val_manifest_entry *m)
{
    return !strcmp(m->kind, "sph") && !strcmp(m->case_name, c->name) && !sph_case_expect_fail(c, m->b) &&
           val_report_has_rows(rep, m);
}

/* Whether FEM entry m is the matched run of one of the case's SPH runs. */
static int val_report_fields_fem(const val_report *rep, const sph_case *c, const val_manifest_entry *m)
{
    size_t i;
    if (strcmp(m->kind, "fem") || strcmp(m->case_name, c->name))
        return 0;
    for (i = 0; i < rep->ne; i++)
        if (val_report_fields_sph(rep, c, &rep->e[i]) && val_report_matched_fem(rep, &rep->e[i]) == m)
            return 1;
    return 0;
}

/* One block of <case>-fields.dat: t, e_L2(u)(t) / max_t n_L2(u), e_L2(sigma)(t) / max_t n_L2(sigma). */
static int val_report_fields_block(FILE *f, const val_manifest_entry *m, const val_report_gold_fields *gf)
{
    val_field_file *run = val_report_fields_of(m, f);
    val_field_norms *nm;
    double nu = 0.0, ns = 0.0;
    size_t k;
    int ok;
    if (!run)
        return 0;
    nm = malloc(gf->gold->ntimes * sizeof *nm);
    sph_error_clear();
    ok = nm && val_field_compare(run, gf->gold, &gf->g, nm) == SPH_OK;
    if (!ok) {
        const char *why = nm ? sph_error_message() : "out of memory";
        fprintf(f, "# skipped %s: %s\n", run->csv->path, why);
        fprintf(stderr, "sph_report: the field plot leaves out %s: %s\n", run->csv->path, why);
    } else {
        for (k = 0; k < gf->gold->ntimes; k++) {
            nu = fmax(nu, nm[k].n_l2[VAL_FQ_U]);
            ns = fmax(ns, nm[k].n_l2[VAL_FQ_SIGMA]);
        }
        if (!strcmp(m->kind, "sph"))
            fprintf(f, "\"SPH %s %s\" eu es\n", m->a, m->b);
        else
            fprintf(f, "\"FEM %s\" eu es\n", m->a);
        for (k = 0; k < gf->gold->ntimes; k++)
            fprintf(f, "%.9e %.9e %.9e\n", nm[k].t, nu > 0.0 ? nm[k].e_l2[VAL_FQ_U] / nu : NAN,
                    ns > 0.0 ? nm[k].e_l2[VAL_FQ_SIGMA] / ns : NAN);
        fputs("\n\n", f);
    }
    free(nm);
    val_field_free(run);
    return ok;
}

static int val_report_fields_time_plot(const val_report *rep, const sph_case *c, const val_report_gold_fields *gf,
                                       const char *dir, FILE *list)
{
    char name[320], stem[256];
    FILE *f;
    size_t i;
    int nb = 0, pass;
    snprintf(stem, sizeof stem, "%s-fields", c->name);
    snprintf(name, sizeof name, "%s.dat", stem);
    f = val_report_open(dir, name);
    if (!f)
        return SPH_EIO;
    fprintf(f, "# case %s: field errors against the gold %s on its %d x %d grid, relative to max_t of the gold's "
               "L2 norm (SPEC section 7, Field errors); columns t eu es\n",
            c->name, gf->gold->csv->path, gf->g.nx, gf->g.ny);
    for (pass = 0; pass < 2; pass++)
        for (i = 0; i < rep->ne; i++)
            if (pass == 0 ? val_report_fields_sph(rep, c, &rep->e[i]) : val_report_fields_fem(rep, c, &rep->e[i]))
                nb += val_report_fields_block(f, &rep->e[i], gf);
    if (val_report_close(f, dir, name))
        return SPH_EIO;
    if (nb)
        val_report_plot_line(list, "fields.gp", stem, name, c->name, nb, "");
    return SPH_OK;
}

/* The errors of run m at gold time k into err; 0 when m is NULL or has no usable field file. */
static int val_report_map_errors(const val_manifest_entry *m, const val_report_gold_fields *gf, size_t k,
                                 double *err[VAL_FQ_N], FILE *note)
{
    val_field_file *run = m ? val_report_fields_of(m, note) : NULL;
    int ok;
    if (!run)
        return 0;
    sph_error_clear();
    ok = val_field_errors_at(run, gf->gold, &gf->g, k, err) == SPH_OK;
    if (!ok && note)
        fprintf(note, "# skipped %s: %s\n", run->csv->path, sph_error_message());
    if (!ok)
        fprintf(stderr, "sph_report: the error map leaves out %s: %s\n", run->csv->path, sph_error_message());
    val_field_free(run);
    return ok;
}

/* <case>-map-<N>-<kernel>-t<time>.dat: X Y |e_u| |e_sigma| of the SPH run, then of the FEM run (NaN
   without one), one line per grid point, a blank line after each row of the grid (gnuplot's grid format). */
static int val_report_map(const val_report *rep, const val_manifest_entry *m, const val_report_gold_fields *gf,
                          double tm, const char *dir, FILE *list, double *buf)
{
    const sph_case *c = val_report_case(rep, m->case_name);
    const size_t np = (size_t)gf->g.nx * (size_t)gf->g.ny;
    const val_manifest_entry *fem = val_report_matched_fem(rep, m);
    double *es[VAL_FQ_N] = {buf, buf + np, buf + 2 * np}, *ef[VAL_FQ_N] = {buf + 3 * np, buf + 4 * np, buf + 5 * np};
    double umax = 0.0, smax = 0.0;
    long k = val_field_time_index(gf->gold, tm, 1e-9 * c->t_end);
    char name[400], stem[320], title[400], vars[160];
    FILE *f;
    size_t p;
    int has_sph, has_fem;
    if (k < 0) {
        fprintf(stderr, "sph_report: %s: no map at t = %g: the gold %s has no fields at that time\n", c->path, tm,
                gf->gold->csv->path);
        return SPH_OK;
    }
    has_sph = val_report_map_errors(m, gf, (size_t)k, es, NULL);
    if (!has_sph)
        return SPH_OK;
    has_fem = val_report_map_errors(fem, gf, (size_t)k, ef, NULL);
    snprintf(stem, sizeof stem, "%s-map-%s-%s-t%g", c->name, m->a, m->b, tm);
    snprintf(name, sizeof name, "%s.dat", stem);
    f = val_report_open(dir, name);
    if (!f)
        return SPH_EIO;
    fprintf(f, "# case %s, t = %.10g: |e_u| and |e_sigma| against the gold %s at its %d x %d grid points; "
               "columns X Y eu_sph es_sph eu_fem es_fem (SPH %s %s; FEM %s)\n",
            c->name, gf->gold->times[k], gf->gold->csv->path, gf->g.nx, gf->g.ny, m->a, m->b,
            has_fem ? fem->a : "none");
    for (p = 0; p < np; p++) {
        const int i = (int)(p % (size_t)gf->g.nx), j = (int)(p / (size_t)gf->g.nx);
        if (val_field_point_counts(&gf->g, i, j)) { /* the scale of the points the norms count */
            umax = fmax(umax, fmax(es[VAL_FQ_U][p], has_fem ? ef[VAL_FQ_U][p] : 0.0));
            smax = fmax(smax, fmax(es[VAL_FQ_SIGMA][p], has_fem ? ef[VAL_FQ_SIGMA][p] : 0.0));
        }
        fprintf(f, "%.10g %.10g %.9e %.9e %.9e %.9e\n", i * gf->g.W / (gf->g.nx - 1), j * gf->g.H / (gf->g.ny - 1),
                es[VAL_FQ_U][p], es[VAL_FQ_SIGMA][p], has_fem ? ef[VAL_FQ_U][p] : NAN,
                has_fem ? ef[VAL_FQ_SIGMA][p] : NAN);
        if (i == gf->g.nx - 1)
            fputc('\n', f);
    }
    if (val_report_close(f, dir, name))
        return SPH_EIO;
    snprintf(title, sizeof title, "%s, t = %g: SPH %s %s%s%s", c->name, gf->gold->times[k], m->a, m->b,
             has_fem ? " | FEM " : "", has_fem ? fem->a : "");
    /* one colour scale per row: the larger of the two runs' maxima over the points the norms count (the
       points near a clamped-free corner above it show in the top colour; a zero map: 1) */
    snprintf(vars, sizeof vars, "; hasfem=%d; umax=%.9e; smax=%.9e", has_fem, umax > 0.0 ? umax : 1.0,
             smax > 0.0 ? smax : 1.0);
    val_report_plot_line(list, "fieldmap.gp", stem, name, title, 1, vars);
    return SPH_OK;
}

int val_report_fields_plots(const val_report *rep, const sph_case *c, const char *dir, FILE *list)
{
    val_report_gold_fields gf;
    double *buf;
    char path[1200];
    size_t i;
    int j, rc;
    if (!val_report_fields_any(rep, c))
        return SPH_OK;
    val_field_path(val_report_gold_entry(rep, c)->path, path, sizeof path);
    sph_error_clear();
    if (val_field_read(path, &gf.gold)) {
        fprintf(stderr, "sph_report: no field plots of %s: %s\n", c->name, sph_error_message());
        return SPH_OK;
    }
    gf.g.nx = c->fields_nx;
    gf.g.ny = c->fields_ny;
    gf.g.W = c->W;
    gf.g.H = c->H;
    gf.g.t_end = c->t_end;
    val_field_grid_corners(&gf.g, c->clamped, c->fields_corner_radius);
    rc = val_report_fields_time_plot(rep, c, &gf, dir, list);
    buf = malloc(2 * VAL_FQ_N * (size_t)gf.g.nx * (size_t)gf.g.ny * sizeof *buf);
    if (!rc && !buf)
        rc = sph_error(SPH_ENOMEM, "out of memory (the maps of %s)", c->name);
    for (j = 0; j < c->n_fields_maps && !rc; j++)
        for (i = 0; i < rep->ne && !rc; i++)
            if (val_report_fields_sph(rep, c, &rep->e[i]))
                rc = val_report_map(rep, &rep->e[i], &gf, c->fields_maps[j], dir, list, buf);
    free(buf);
    val_field_free(gf.gold);
    return rc;
}
