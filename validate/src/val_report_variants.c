#include "val_report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "val_series.h"

/* The variants whose energy history is plotted (the paper's 6.3 and what the pairing does to it):
   kernel, deformation form, force form. Every variant is in the tables. */
static const char *const val_report_main_variants[][3] = {
    {"corrected", "referential", "adjoint"},
    {"corrected", "rate", "adjoint"},
    {"corrected", "referential", "collocation"},
    {"standard", "referential", "adjoint"},
};
#define VAL_REPORT_NMAIN (sizeof val_report_main_variants / sizeof val_report_main_variants[0])

/* a count (steps, rebuilds) in full, "-" when not stated */
static const char *val_report_count(char *buf, size_t cap, double x)
{
    if (isnan(x))
        snprintf(buf, cap, "-");
    else
        snprintf(buf, cap, "%.0f", x);
    return buf;
}

/* "broke down at t = 3.43 (step 2263): J = ... <= 0 at particle 418, ..." or "completed" */
static const char *val_report_outcome(const val_variant *v, char *buf, size_t cap)
{
    char t[32], step[32];
    if (v->status == VAL_VARIANT_OK)
        return "completed";
    val_report_num(t, sizeof t, v->t_break, "unknown");
    if (v->step_break > 0)
        snprintf(step, sizeof step, " (step %ld)", v->step_break);
    else
        step[0] = '\0';
    snprintf(buf, cap, "broke down at t = %s%s: %s", t, step, v->reason);
    return buf;
}

void val_report_variants_md(FILE *f, const val_report *rep)
{
    size_t i;
    char b[8][32], out[700];
    fputs("\n## Variants\n\n", f);
    fputs("Formulation variants (kernel x deformation gradient x force form, the paper's 6.3) at each "
          "resolution, against the gold reference: `e_u`, `e_sigma` as defined in docs/harness.md (over "
          "the case's window t <= window when it sets one, as the pass/fail rows), `drift` = "
          "max |E - E0|/E0 (E = K + U), `balance` = max |E + D + W_hg - E0|/E0, `hg` the hourglass "
          "indicator, the run's own wall time. Reported, not judged; values below the gold reference's own "
          "error (above) are not resolved by it. A variant that broke down before the end time has no "
          "values: the row says when and why.\n\n", f);
    fputs("| case | resolution | kernel | deformation | force | e_u | e_sigma | drift | balance | hg "
          "| wall time (s) | steps | neighbour rebuilds | outcome |\n", f);
    fputs("|---|--:|---|---|---|--:|--:|--:|--:|--:|--:|--:|--:|---|\n", f);
    for (i = 0; i < rep->nvariants; i++) {
        const val_variant *v = &rep->variants[i];
        fprintf(f, "| %s | %ld | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", v->case_name,
                v->particles, v->kernel, v->deformation, v->force, val_report_num(b[0], 32, v->e_u, "-"),
                val_report_num(b[1], 32, v->e_sigma, "-"), val_report_num(b[2], 32, v->drift, "-"),
                val_report_num(b[3], 32, v->balance, "-"), val_report_num(b[4], 32, v->hg, "-"),
                val_report_num(b[5], 32, v->wall_s, "-"), val_report_count(b[6], 32, v->steps),
                val_report_count(b[7], 32, v->rebuilds), val_report_outcome(v, out, sizeof out));
    }
}

json_t *val_report_variants_json(const val_report *rep)
{
    static const char *const names[8] = {"e_u", "e_sigma", "drift", "balance", "hg", "wall_time_s", "steps",
                                         "neighbour_rebuilds"};
    json_t *all = json_array();
    size_t i;
    for (i = 0; i < rep->nvariants; i++) {
        const val_variant *v = &rep->variants[i];
        const double x[8] = {v->e_u, v->e_sigma, v->drift, v->balance, v->hg, v->wall_s, v->steps, v->rebuilds};
        json_t *o = json_pack("{s:s, s:I, s:s, s:s, s:s, s:s}", "case", v->case_name, "resolution",
                              (json_int_t)v->particles, "kernel", v->kernel, "deformation", v->deformation, "force",
                              v->force, "status", v->status == VAL_VARIANT_OK ? "completed" : "broke-down");
        int k;
        for (k = 0; k < 8; k++)
            json_object_set_new(o, names[k], val_report_json_num(x[k]));
        json_object_set_new(o, "breakdown", v->status == VAL_VARIANT_OK ? json_null()
                                : json_pack("{s:o, s:I, s:s}", "t", val_report_json_num(v->t_break), "step",
                                            (json_int_t)v->step_break, "reason", v->reason));
        json_array_append_new(all, o);
    }
    return all;
}

static int val_report_variants_tex(const val_report *rep, const char *dir)
{
    FILE *f = val_report_tex_open(dir, "variants.tex", "formulation variants against the gold reference",
                                  "lllllrrrrrrl", "case & $N$ & kernel & deformation & force & $e_u$ & $e_\\sigma$ & "
                                  "drift & balance & hg & wall (s) & outcome");
    size_t i;
    char out[700];
    if (!f)
        return SPH_EIO;
    for (i = 0; i < rep->nvariants; i++) {
        const val_variant *v = &rep->variants[i];
        const double x[6] = {v->e_u, v->e_sigma, v->drift, v->balance, v->hg, v->wall_s};
        int k;
        val_report_tex_str(f, v->case_name);
        fprintf(f, " & %ld & ", v->particles);
        val_report_tex_str(f, v->kernel);
        fputs(" & ", f);
        val_report_tex_str(f, v->deformation);
        fputs(" & ", f);
        val_report_tex_str(f, v->force);
        for (k = 0; k < 6; k++) {
            fputs(" & ", f);
            val_report_tex_num(f, x[k], "%.3g", "--");
        }
        fputs(" & ", f);
        if (v->status == VAL_VARIANT_OK)
            fputs("completed", f);
        else {
            char t[32];
            snprintf(out, sizeof out, "broke down at $t = %s$", val_report_num(t, sizeof t, v->t_break, "?"));
            fputs(out, f);
        }
        fputs(" \\\\\n", f);
    }
    return val_report_tex_close(f, dir, "variants.tex");
}

int val_report_variants_write(const val_report *rep, const char *dir)
{
    FILE *f = val_report_open(dir, "variants.csv");
    int rc;
    if (!f)
        return SPH_EIO;
    rc = val_csv_write_records(f, &val_variant_record, rep->variants, rep->nvariants);
    if (val_report_close(f, dir, "variants.csv") || rc)
        return rc ? sph_error(rc, "%s/variants.csv: write error", dir) : SPH_EIO;
    return val_report_variants_tex(rep, dir);
}

/* The variant row of this report for a vsph manifest entry (case, particles, "k/d/f"), or NULL:
   only series whose row is in this report are plotted (never a stale CSV of an earlier run). */
static const val_variant *val_report_variant_of(const val_report *rep, const char *case_name, long particles,
                                                const char *k, const char *d, const char *fo)
{
    size_t i;
    for (i = 0; i < rep->nvariants; i++) {
        const val_variant *v = &rep->variants[i];
        if (!strcmp(v->case_name, case_name) && v->particles == particles && !strcmp(v->kernel, k) &&
            !strcmp(v->deformation, d) && !strcmp(v->force, fo))
            return v;
    }
    return NULL;
}

static const val_manifest_entry *val_report_vsph(const val_report *rep, const char *case_name, long particles,
                                                 const char *kdf)
{
    size_t i;
    for (i = 0; i < rep->ne; i++) {
        const val_manifest_entry *m = &rep->e[i];
        if (!strcmp(m->kind, "vsph") && !strcmp(m->case_name, case_name) && strtol(m->a, NULL, 10) == particles &&
            !strcmp(m->b, kdf))
            return m;
    }
    return NULL;
}

/* One block: t, E/E0 - 1 (E = K + U) and (E + D + W_hg)/E0 - 1, signed. */
static int val_report_variant_block(FILE *f, const val_manifest_entry *m, const char *title)
{
    static const char *const cols[] = {"K", "U", "D", "Whg"};
    val_series *s = NULL;
    int c[4];
    size_t i;
    double e0;
    sph_error_clear();
    if (val_series_read(m->path, &s) || val_series_columns(s, cols, c, 4)) {
        fprintf(f, "# skipped %s: %s\n", m->path, sph_error_message());
        val_series_free(s);
        return 0;
    }
    e0 = val_series_get(s, 0, c[0]) + val_series_get(s, 0, c[1]);
    if (!(e0 > 0.0)) {
        fprintf(f, "# skipped %s: E(0) = %g\n", m->path, e0);
        val_series_free(s);
        return 0;
    }
    fprintf(f, "\"%s\" \"E/E0 - 1, %s\" \"(E+D+Whg)/E0 - 1, %s\"\n", title, title, title);
    for (i = 0; i < s->nrows; i++) {
        double e = val_series_get(s, i, c[0]) + val_series_get(s, i, c[1]);
        double r = e + val_series_get(s, i, c[2]) + val_series_get(s, i, c[3]);
        fprintf(f, "%.9e %.9e %.9e\n", val_series_time(s, i), e / e0 - 1.0, r / e0 - 1.0);
    }
    fputs("\n\n", f);
    val_series_free(s);
    return 1;
}

int val_report_variants_plots(const val_report *rep, const sph_case *c, const char *dir, FILE *list)
{
    size_t i, j, k;
    for (i = 0; i < rep->nvariants; i++) {
        long n = rep->variants[i].particles;
        char name[320], stem[256], notes[1024] = "";
        FILE *f;
        int nb = 0, seen = 0;
        if (strcmp(rep->variants[i].case_name, c->name))
            continue;
        for (j = 0; j < i; j++)
            seen |= !strcmp(rep->variants[j].case_name, c->name) && rep->variants[j].particles == n;
        if (seen)
            continue;
        snprintf(stem, sizeof stem, "%s-variants-energy-%ld", c->name, n);
        snprintf(name, sizeof name, "%s.dat", stem);
        f = val_report_open(dir, name);
        if (!f)
            return SPH_EIO;
        fprintf(f, "# case %s, %ld particles: energy of the main formulation variants; columns t E/E0-1 "
                   "(E = K + U) (E+D+Whg)/E0-1\n", c->name, n);
        for (k = 0; k < VAL_REPORT_NMAIN; k++) {
            const char *const *mv = val_report_main_variants[k];
            const val_variant *v = val_report_variant_of(rep, c->name, n, mv[0], mv[1], mv[2]);
            const val_manifest_entry *m;
            char kdf[128], title[128];
            if (!v)
                continue;
            snprintf(kdf, sizeof kdf, "%s/%s/%s", mv[0], mv[1], mv[2]);
            snprintf(title, sizeof title, "%s %s %s", mv[0], mv[1], mv[2]);
            if (v->status == VAL_VARIANT_BROKE) {
                char t[32];
                size_t len = strlen(notes);
                fprintf(f, "# %s: broke down at t = %s: %s\n", title, val_report_num(t, sizeof t, v->t_break, "?"),
                        v->reason);
                snprintf(notes + len, sizeof notes - len, "%s%s broke down at t = %s", len ? "; " : "", title, t);
                continue;
            }
            m = val_report_vsph(rep, c->name, n, kdf);
            if (!m) {
                fprintf(f, "# %s: no series in the manifest\n", title);
                continue;
            }
            nb += val_report_variant_block(f, m, title);
        }
        if (val_report_close(f, dir, name))
            return SPH_EIO;
        if (nb) {
            char title[160];
            snprintf(title, sizeof title, "%s, %ld particles", c->name, n);
            /* notes is gnuplot text in single quotes: none of the solver's reasons contains one */
            for (k = 0; notes[k]; k++)
                if (notes[k] == '\'')
                    notes[k] = '"';
            fprintf(list, "variants-energy.gp\t%s\tdatafile='%s'; plottitle='%s'; nblocks=%d; notes='%s'\n", stem,
                    name, title, nb, notes);
        }
    }
    return SPH_OK;
}
