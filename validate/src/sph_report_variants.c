#include "sph_report.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_series.h"

/* The variants whose energy history is plotted (the paper's 6.3 and what the pairing does to it):
   kernel, deformation form, force form. Every variant is in the tables. */
static const char *const sph_report_main_variants[][3] = {
    {"corrected", "referential", "adjoint"},
    {"corrected", "rate", "adjoint"},
    {"corrected", "referential", "collocation"},
    {"standard", "referential", "adjoint"},
};
#define SPH_REPORT_NMAIN (sizeof sph_report_main_variants / sizeof sph_report_main_variants[0])

/* a count (steps, rebuilds) in full, "-" when not stated */
static const char *sph_report_count(char *buf, size_t cap, double x)
{
    if (isnan(x))
        snprintf(buf, cap, "-");
    else
        snprintf(buf, cap, "%.0f", x);
    return buf;
}

/* "broke down at t = 3.43 (step 2263): J = ... <= 0 at particle 418, ..." or "completed" */
static const char *sph_report_outcome(const sph_variant *v, char *buf, size_t cap)
{
    char t[32], step[32];
    if (v->status == SPH_VARIANT_OK)
        return "completed";
    sph_report_num(t, sizeof t, v->t_break, "unknown");
    if (v->step_break > 0)
        snprintf(step, sizeof step, " (step %ld)", v->step_break);
    else
        step[0] = '\0';
    snprintf(buf, cap, "broke down at t = %s%s: %s", t, step, v->reason);
    return buf;
}

void sph_report_variants_md(FILE *f, const sph_report *rep)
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
        const sph_variant *v = &rep->variants[i];
        fprintf(f, "| %s | %ld | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", v->case_name,
                v->particles, v->kernel, v->deformation, v->force, sph_report_num(b[0], 32, v->e_u, "-"),
                sph_report_num(b[1], 32, v->e_sigma, "-"), sph_report_num(b[2], 32, v->drift, "-"),
                sph_report_num(b[3], 32, v->balance, "-"), sph_report_num(b[4], 32, v->hg, "-"),
                sph_report_num(b[5], 32, v->wall_s, "-"), sph_report_count(b[6], 32, v->steps),
                sph_report_count(b[7], 32, v->rebuilds), sph_report_outcome(v, out, sizeof out));
    }
}

void sph_report_variants_json(FILE *f, const sph_report *rep)
{
    size_t i;
    fputs(",\n  \"variants\": [\n", f);
    for (i = 0; i < rep->nvariants; i++) {
        const sph_variant *v = &rep->variants[i];
        const double x[8] = {v->e_u, v->e_sigma, v->drift, v->balance, v->hg, v->wall_s, v->steps, v->rebuilds};
        static const char *const names[8] = {"e_u", "e_sigma", "drift", "balance", "hg", "wall_time_s", "steps",
                                             "neighbour_rebuilds"};
        int k;
        fputs("    {\"case\": ", f);
        sph_report_json_str(f, v->case_name);
        fprintf(f, ", \"resolution\": %ld, \"kernel\": ", v->particles);
        sph_report_json_str(f, v->kernel);
        fputs(", \"deformation\": ", f);
        sph_report_json_str(f, v->deformation);
        fputs(", \"force\": ", f);
        sph_report_json_str(f, v->force);
        fputs(", \"status\": ", f);
        sph_report_json_str(f, v->status == SPH_VARIANT_OK ? "completed" : "broke-down");
        for (k = 0; k < 8; k++) {
            fprintf(f, ", \"%s\": ", names[k]);
            sph_report_json_num(f, x[k]);
        }
        fputs(", \"breakdown\": ", f);
        if (v->status == SPH_VARIANT_OK)
            fputs("null", f);
        else {
            fputs("{\"t\": ", f);
            sph_report_json_num(f, v->t_break);
            fprintf(f, ", \"step\": %ld, \"reason\": ", v->step_break);
            sph_report_json_str(f, v->reason);
            fputc('}', f);
        }
        fprintf(f, "}%s\n", i + 1 < rep->nvariants ? "," : "");
    }
    fputs("  ]", f);
}

static int sph_report_variants_tex(const sph_report *rep, const char *dir, sph_error *err)
{
    FILE *f = sph_report_open(dir, "variants.tex", err);
    size_t i;
    char out[700];
    if (!f)
        return err->code;
    fputs("% sphsolid formulation variants against the gold reference; needs \\usepackage{booktabs}\n", f);
    fputs("\\begin{tabular}{lllllrrrrrrl}\n\\toprule\n", f);
    fputs("case & $N$ & kernel & deformation & force & $e_u$ & $e_\\sigma$ & drift & balance & hg & wall (s) & "
          "outcome \\\\\n\\midrule\n", f);
    for (i = 0; i < rep->nvariants; i++) {
        const sph_variant *v = &rep->variants[i];
        const double x[6] = {v->e_u, v->e_sigma, v->drift, v->balance, v->hg, v->wall_s};
        int k;
        sph_report_tex_str(f, v->case_name);
        fprintf(f, " & %ld & ", v->particles);
        sph_report_tex_str(f, v->kernel);
        fputs(" & ", f);
        sph_report_tex_str(f, v->deformation);
        fputs(" & ", f);
        sph_report_tex_str(f, v->force);
        for (k = 0; k < 6; k++) {
            fputs(" & ", f);
            sph_report_tex_num(f, x[k], "--");
        }
        fputs(" & ", f);
        if (v->status == SPH_VARIANT_OK)
            fputs("completed", f);
        else {
            char t[32];
            snprintf(out, sizeof out, "broke down at $t = %s$", sph_report_num(t, sizeof t, v->t_break, "?"));
            fputs(out, f);
        }
        fputs(" \\\\\n", f);
    }
    fputs("\\bottomrule\n\\end{tabular}\n", f);
    return sph_report_close(f, dir, "variants.tex", err);
}

int sph_report_variants_write(const sph_report *rep, const char *dir, sph_error *err)
{
    FILE *f = sph_report_open(dir, "variants.csv", err);
    int rc;
    if (!f)
        return err->code;
    rc = sph_variant_write(f, rep->variants, rep->nvariants);
    if (sph_report_close(f, dir, "variants.csv", err) || rc)
        return rc ? sph_error_set(err, rc, "%s/variants.csv: write error", dir) : err->code;
    return sph_report_variants_tex(rep, dir, err);
}

/* The variant row of this report for a vsph manifest entry (case, particles, "k/d/f"), or NULL:
   only series whose row is in this report are plotted (never a stale CSV of an earlier run). */
static const sph_variant *sph_report_variant_of(const sph_report *rep, const char *case_name, long particles,
                                                const char *k, const char *d, const char *fo)
{
    size_t i;
    for (i = 0; i < rep->nvariants; i++) {
        const sph_variant *v = &rep->variants[i];
        if (!strcmp(v->case_name, case_name) && v->particles == particles && !strcmp(v->kernel, k) &&
            !strcmp(v->deformation, d) && !strcmp(v->force, fo))
            return v;
    }
    return NULL;
}

static const sph_manifest_entry *sph_report_vsph(const sph_report *rep, const char *case_name, long particles,
                                                 const char *kdf)
{
    size_t i;
    for (i = 0; i < rep->ne; i++) {
        const sph_manifest_entry *m = &rep->e[i];
        if (!strcmp(m->kind, "vsph") && !strcmp(m->case_name, case_name) && strtol(m->a, NULL, 10) == particles &&
            !strcmp(m->b, kdf))
            return m;
    }
    return NULL;
}

/* One block: t, E/E0 - 1 (E = K + U) and (E + D + W_hg)/E0 - 1, signed. */
static int sph_report_variant_block(FILE *f, const sph_manifest_entry *m, const char *title)
{
    static const char *const cols[] = {"K", "U", "D", "Whg"};
    sph_series *s = NULL;
    sph_error e2;
    int c[4];
    size_t i;
    double e0;
    sph_error_clear(&e2);
    if (sph_series_read(m->path, &s, &e2) || sph_series_columns(s, cols, c, 4, &e2)) {
        fprintf(f, "# skipped %s: %s\n", m->path, e2.msg);
        sph_series_free(s);
        return 0;
    }
    e0 = sph_series_get(s, 0, c[0]) + sph_series_get(s, 0, c[1]);
    if (!(e0 > 0.0)) {
        fprintf(f, "# skipped %s: E(0) = %g\n", m->path, e0);
        sph_series_free(s);
        return 0;
    }
    fprintf(f, "\"%s\" \"E/E0 - 1, %s\" \"(E+D+Whg)/E0 - 1, %s\"\n", title, title, title);
    for (i = 0; i < s->nrows; i++) {
        double e = sph_series_get(s, i, c[0]) + sph_series_get(s, i, c[1]);
        double r = e + sph_series_get(s, i, c[2]) + sph_series_get(s, i, c[3]);
        fprintf(f, "%.9e %.9e %.9e\n", sph_series_time(s, i), e / e0 - 1.0, r / e0 - 1.0);
    }
    fputs("\n\n", f);
    sph_series_free(s);
    return 1;
}

int sph_report_variants_plots(const sph_report *rep, const sph_case *c, const char *dir, FILE *list,
                              sph_error *err)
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
        f = sph_report_open(dir, name, err);
        if (!f)
            return err->code;
        fprintf(f, "# case %s, %ld particles: energy of the main formulation variants; columns t E/E0-1 "
                   "(E = K + U) (E+D+Whg)/E0-1\n", c->name, n);
        for (k = 0; k < SPH_REPORT_NMAIN; k++) {
            const char *const *mv = sph_report_main_variants[k];
            const sph_variant *v = sph_report_variant_of(rep, c->name, n, mv[0], mv[1], mv[2]);
            const sph_manifest_entry *m;
            char kdf[128], title[128];
            if (!v)
                continue;
            snprintf(kdf, sizeof kdf, "%s/%s/%s", mv[0], mv[1], mv[2]);
            snprintf(title, sizeof title, "%s %s %s", mv[0], mv[1], mv[2]);
            if (v->status == SPH_VARIANT_BROKE) {
                char t[32];
                size_t len = strlen(notes);
                fprintf(f, "# %s: broke down at t = %s: %s\n", title, sph_report_num(t, sizeof t, v->t_break, "?"),
                        v->reason);
                snprintf(notes + len, sizeof notes - len, "%s%s broke down at t = %s", len ? "; " : "", title, t);
                continue;
            }
            m = sph_report_vsph(rep, c->name, n, kdf);
            if (!m) {
                fprintf(f, "# %s: no series in the manifest\n", title);
                continue;
            }
            nb += sph_report_variant_block(f, m, title);
        }
        fclose(f);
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
