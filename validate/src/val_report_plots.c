#include "val_report.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "val_series.h"

typedef struct {
    const val_manifest_entry *m;
    val_series *s;
} val_report_series;

static int val_report_series_load(const val_manifest_entry *m, val_report_series *out, FILE *note)
{
    sph_error_clear();
    out->m = m;
    out->s = NULL;
    if (val_series_read(m->path, &out->s)) {
        fprintf(note, "# skipped %s: %s\n", m->path, sph_error_message());
        return 0;
    }
    return 1;
}

static void val_report_title(const val_manifest_entry *m, char *buf, size_t cap)
{
    if (!strcmp(m->kind, "sph"))
        snprintf(buf, cap, "SPH %s %s", m->a, m->b);
    else if (!strcmp(m->kind, "graded"))
        snprintf(buf, cap, "%s (graded)", m->b);
    else if (!strcmp(m->kind, "fem"))
        snprintf(buf, cap, "FEM %s", m->a);
    else
        snprintf(buf, cap, "gold reference");
}

/* Only runs whose comparison rows are in this report are drawn (never a stale CSV of a run that was
   not selected in this invocation). */
int val_report_has_rows(const val_report *rep, const val_manifest_entry *m)
{
    size_t i;
    long n = strtol(m->a, NULL, 10);
    int any_n = !strcmp(m->kind, "graded"); /* another code's run: its rows carry the count it states */
    for (i = 0; i < rep->nrows; i++)
        if (!strcmp(rep->rows[i].case_name, m->case_name) && (any_n || rep->rows[i].particles == n) &&
            !strcmp(rep->rows[i].kernel, m->b))
            return 1;
    return 0;
}

/* name='s' into buf at *len (cap bytes): a gnuplot string in single quotes, each ' of s doubled; *len past cap
   when it does not fit (the caller's test) */
static void val_report_gp_assign(char *buf, size_t cap, size_t *len, const char *name, const char *s)
{
    if (*len < cap)
        *len += (size_t)snprintf(buf + *len, cap - *len, "%s='", name);
    for (; *s && *len < cap; s++) {
        if (*s == '\'' && *len + 1 < cap)
            buf[(*len)++] = '\'';
        buf[(*len)++] = *s;
    }
    if (*len < cap)
        *len += (size_t)snprintf(buf + *len, cap - *len, "'");
    if (*len < cap)
        buf[*len] = '\0';
}

void val_report_plot_line(FILE *list, const char *script, const char *stem, const char *dat,
                                 const char *title, int nblocks, const char *extra)
{
    char vars[16384]; /* a path of PATH_MAX (4096) with every character a quote, and a title */
    size_t len = 0;
    if (dat) {
        val_report_gp_assign(vars, sizeof vars, &len, "datafile", dat);
        len += len < sizeof vars ? (size_t)snprintf(vars + len, sizeof vars - len, "; ") : 0;
    }
    val_report_gp_assign(vars, sizeof vars, &len, "plottitle", title);
    if (len >= sizeof vars) /* not for a path that can be opened */
        snprintf(vars, sizeof vars, "plottitle='(title too long)'");
    fprintf(list, "%s\t%s\t%s; nblocks=%d%s\n", script, stem, vars, nblocks, extra);
}

/* The corner and stress plots read the run CSVs themselves (columns by name): plots.list names them as
   fileI and titleI, I = 1..nblocks: SPH (kernels not expected to fail), other codes' graded runs, FEM, gold. */
static int val_report_series_plots(const val_report *rep, const sph_case *c, FILE *list)
{
    static const char *const cols[] = {"t", "ux", "uy", "sxx", "syy", "sxy", "szz"};
    char vars[8192] = "", stem[256];
    size_t i, len = 0;
    int nb = 0, nsph = 0, pass, idx[7];
    for (i = 0; i < rep->ne; i++)
        nsph += !strcmp(rep->e[i].kind, "sph") && !strcmp(rep->e[i].case_name, c->name) &&
                val_report_has_rows(rep, &rep->e[i]);
    if (nsph == 0)
        return SPH_OK;
    for (pass = 0; pass < 4; pass++)
        for (i = 0; i < rep->ne; i++) {
            const val_manifest_entry *m = &rep->e[i];
            const char *kind = pass == 0 ? "sph" : pass == 1 ? "graded" : pass == 2 ? "fem" : "gold";
            char title[160], file_var[24], title_var[24];
            val_series *s;
            int ok;
            if (strcmp(m->kind, kind) || strcmp(m->case_name, c->name))
                continue;
            if ((pass == 0 && sph_case_expect_fail(c, m->b)) || (pass < 2 && !val_report_has_rows(rep, m)))
                continue;
            ok = val_series_read(m->path, &s) == SPH_OK && val_series_columns(s, cols, idx, 7) == SPH_OK;
            val_series_free(s);
            if (!ok) {
                fprintf(stderr, "sph_report: the plots of %s leave out %s: %s\n", c->name, m->path,
                        sph_error_message());
                continue;
            }
            val_report_title(m, title, sizeof title);
            snprintf(file_var, sizeof file_var, "; file%d", nb + 1);
            snprintf(title_var, sizeof title_var, "; title%d", nb + 1);
            val_report_gp_assign(vars, sizeof vars, &len, file_var, m->path);
            val_report_gp_assign(vars, sizeof vars, &len, title_var, title);
            if (len >= sizeof vars)
                return sph_error(SPH_ENOMEM, "%s: too many runs for one plot", c->name);
            nb++;
        }
    if (nb == 0)
        return SPH_OK;
    snprintf(stem, sizeof stem, "%s-corner", c->name);
    val_report_plot_line(list, "corner.gp", stem, NULL, c->name, nb, vars);
    /* the time plots mark the case's comparison window (0: none) */
    snprintf(vars + len, sizeof vars - len, "; window=%.17g", isnan(c->window) ? 0.0 : c->window);
    snprintf(stem, sizeof stem, "%s-displacement", c->name);
    val_report_plot_line(list, "displacement.gp", stem, NULL, c->name, nb, vars);
    snprintf(stem, sizeof stem, "%s-stress", c->name);
    val_report_plot_line(list, "stress.gp", stem, NULL, c->name, nb, vars);
    return SPH_OK;
}

static int val_report_energy_block(FILE *f, const val_report_series *rs)
{
    static const char *const cols[] = {"t", "K", "U", "D", "Whg"};
    int c[5], cw;
    size_t i;
    double e0;
    const char *wl;
    if (val_series_columns(rs->s, cols, c, 5)) {
        fprintf(f, "# skipped %s: %s\n", rs->m->path, sph_error_message());
        return 0;
    }
    cw = val_csv_column(rs->s->csv, "Wext"); /* a loaded (exact) case: the loads' work enters the balance */
    wl = cw >= 0 ? "-Wext" : "";
    e0 = val_series_get(rs->s, 0, c[1]) + val_series_get(rs->s, 0, c[2]);
    fprintf(f, "\"%s\" \"K, %s\" \"U, %s\" \"E = K + U, %s\" \"|E+D+Whg%s-E0|/E0, %s\" \"|E-E0|/E0, %s\" "
               "\"D, %s\" \"E + D + Whg%s, %s\"\n",
            rs->m->b, rs->m->b, rs->m->b, rs->m->b, wl, rs->m->b, rs->m->b, rs->m->b, wl, rs->m->b);
    for (i = 0; i < rs->s->nrows; i++) {
        double k = val_series_get(rs->s, i, c[1]), u = val_series_get(rs->s, i, c[2]);
        double d = val_series_get(rs->s, i, c[3]);
        double w = val_series_get(rs->s, i, c[4]) - (cw >= 0 ? val_series_get(rs->s, i, cw) : 0.0);
        /* balance residual |E + D + W_hg - E0| / E0 and drift |E - E0| / E0, E = K + U */
        fprintf(f, "%.9e %.9e %.9e %.9e %.9e %.9e %.9e %.9e\n", val_series_time(rs->s, i), k, u, k + u,
                fabs(k + u + d + w - e0) / e0, fabs(k + u - e0) / e0, d, k + u + d + w);
    }
    fputs("\n\n", f);
    return 1;
}

static int val_report_energy_plots(const val_report *rep, const sph_case *c, const char *dir, FILE *list)
{
    size_t i, j;
    for (i = 0; i < rep->ne; i++) {
        const val_manifest_entry *m = &rep->e[i];
        char name[320], stem[256], title[160];
        FILE *f;
        int nb = 0, seen = 0;
        if (strcmp(m->kind, "sph") || strcmp(m->case_name, c->name) || !val_report_has_rows(rep, m))
            continue;
        for (j = 0; j < i; j++)
            seen |= !strcmp(rep->e[j].kind, "sph") && !strcmp(rep->e[j].case_name, c->name) &&
                    !strcmp(rep->e[j].a, m->a) && val_report_has_rows(rep, &rep->e[j]);
        if (seen)
            continue;
        snprintf(stem, sizeof stem, "%s-energy-%s", c->name, m->a);
        snprintf(name, sizeof name, "%s.dat", stem);
        f = val_report_open(dir, name);
        if (!f)
            return SPH_EIO;
        fprintf(f, "# case %s, %s particles: energies per kernel; columns t K U E=K+U "
                   "|E+D+Whg-E0|/E0 |E-E0|/E0 D E+D+Whg\n", c->name, m->a);
        for (j = i; j < rep->ne; j++) {
            const val_manifest_entry *q = &rep->e[j];
            val_report_series rs;
            if (strcmp(q->kind, "sph") || strcmp(q->case_name, c->name) || strcmp(q->a, m->a) ||
                !val_report_has_rows(rep, q))
                continue;
            if (!val_report_series_load(q, &rs, f))
                continue;
            nb += val_report_energy_block(f, &rs);
            val_series_free(rs.s);
        }
        if (val_report_close(f, dir, name))
            return SPH_EIO;
        snprintf(title, sizeof title, "%s, %s particles", c->name, m->a);
        if (nb)
            val_report_plot_line(list, "energy.gp", stem, name, title, nb, "");
    }
    return SPH_OK;
}

static int val_report_convergence_plot(const val_report *rep, const sph_case *c, const char *dir, FILE *list)
{
    char name[320], stem[256];
    FILE *f;
    size_t i, k;
    int nb = 0, any = 0;
    for (i = 0; i < rep->norders; i++)
        any |= !strcmp(rep->orders[i].case_name, c->name) && rep->orders[i].n >= 2 && rep->orders[i].have_fit;
    if (!any)
        return SPH_OK;
    snprintf(stem, sizeof stem, "%s-convergence", c->name);
    snprintf(name, sizeof name, "%s.dat", stem);
    f = val_report_open(dir, name);
    if (!f)
        return SPH_EIO;
    fprintf(f, "# case %s: errors against the gold reference; columns dx e e_fit, "
               "e_fit = exp(c0 + p log dx) the least-squares line (gsl_fit_linear)\n", c->name);
    for (i = 0; i < rep->norders; i++) {
        const val_report_order *o = &rep->orders[i];
        if (strcmp(o->case_name, c->name) || o->n < 2 || !o->have_fit ||
            (strcmp(o->metric, "e_u") && strcmp(o->metric, "e_sigma")))
            continue;
        fprintf(f, "\"%s %s, p = %.2f\" e e_fit\n", o->kernel, o->metric, o->fit.slope);
        for (k = 0; k < o->n; k++)
            fprintf(f, "%.9e %.9e %.9e\n", o->dx[k], o->e[k], exp(o->fit.intercept + o->fit.slope * log(o->dx[k])));
        fputs("\n\n", f);
        nb++;
    }
    if (val_report_close(f, dir, name))
        return SPH_EIO;
    if (nb)
        val_report_plot_line(list, "convergence.gp", stem, name, c->name, nb, "");
    return SPH_OK;
}

/* The corner's ux(t) of every case on one figure (the paper's 6.4: the elastic case and the Maxwell
   cases' decay): per case the finest SPH run of a kernel not expected to fail. */
static int val_report_decay_plot(const val_report *rep, const char *dir, FILE *list)
{
    static const char *const cols[] = {"t", "ux"};
    FILE *f = NULL;
    size_t i, j;
    int nb = 0;
    if (rep->ncases < 2)
        return SPH_OK;
    for (i = 0; i < rep->ncases; i++) {
        const sph_case *c = rep->cases[i];
        const val_manifest_entry *best = NULL;
        val_report_series rs;
        for (j = 0; j < rep->ne; j++) {
            const val_manifest_entry *m = &rep->e[j];
            if (strcmp(m->kind, "sph") || strcmp(m->case_name, c->name) || sph_case_expect_fail(c, m->b) ||
                !val_report_has_rows(rep, m))
                continue;
            if (!best || strtol(m->a, NULL, 10) > strtol(best->a, NULL, 10))
                best = m;
        }
        if (!best)
            continue;
        if (!f) {
            f = val_report_open(dir, "decay.dat");
            if (!f)
                return SPH_EIO;
            fputs("# the corner's ux(t) per case, the finest SPH run of each; columns t ux\n", f);
        }
        if (!val_report_series_load(best, &rs, f))
            continue;
        {
            int cc[2];
            size_t r;
            if (val_series_columns(rs.s, cols, cc, 2)) {
                fprintf(f, "# skipped %s: %s\n", best->path, sph_error_message());
            } else {
                fprintf(f, "\"%s, SPH %s %s\" ux\n", c->name, best->a, best->b);
                for (r = 0; r < rs.s->nrows; r++)
                    fprintf(f, "%.9e %.9e\n", val_series_get(rs.s, r, cc[0]), val_series_get(rs.s, r, cc[1]));
                fputs("\n\n", f);
                nb++;
            }
        }
        val_series_free(rs.s);
    }
    if (f && val_report_close(f, dir, "decay.dat"))
        return SPH_EIO;
    if (nb >= 2)
        val_report_plot_line(list, "decay.gp", "decay", "decay.dat", "all cases", nb, "");
    return SPH_OK;
}

int val_report_plots_write(const val_report *rep, const char *dir)
{
    FILE *list = val_report_open(dir, "plots.list");
    size_t i;
    int rc = SPH_OK;
    if (!list)
        return SPH_EIO;
    for (i = 0; i < rep->ncases && !rc; i++) {
        rc = val_report_series_plots(rep, rep->cases[i], list);
        if (!rc)
            rc = val_report_energy_plots(rep, rep->cases[i], dir, list);
        if (!rc)
            rc = val_report_convergence_plot(rep, rep->cases[i], dir, list);
        if (!rc)
            rc = val_report_variants_plots(rep, rep->cases[i], dir, list);
        if (!rc)
            rc = val_report_fields_plots(rep, rep->cases[i], dir, list);
    }
    if (!rc)
        rc = val_report_decay_plot(rep, dir, list);
    {
        int rc2 = val_report_close(list, dir, "plots.list");
        return rc ? rc : rc2;
    }
}
