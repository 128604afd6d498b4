#include "val_report.h"

#include "sph_file.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "val_compare.h"
#include "val_csv.h"

/* The report's files are written whole or not at all (sph_file). */
static void val_report_path(char *path, size_t cap, const char *dir, const char *name)
{
    snprintf(path, cap, "%s/%s", dir, name);
}

FILE *val_report_open(const char *dir, const char *name)
{
    char path[2048];
    val_report_path(path, sizeof path, dir, name);
    return sph_file_open(path);
}

int val_report_close(FILE *f, const char *dir, const char *name)
{
    char path[2048];
    val_report_path(path, sizeof path, dir, name);
    return sph_file_commit(f, path, 1);
}

const char *val_report_num(char *buf, size_t cap, double x, const char *none)
{
    if (isnan(x))
        snprintf(buf, cap, "%s", none);
    else
        snprintf(buf, cap, "%.3g", x);
    return buf;
}

static void val_report_counts(const val_report *rep, size_t counts[5])
{
    int v;
    for (v = 0; v < 5; v++)
        counts[v] = val_compare_count(rep->rows, rep->nrows, (val_verdict)v);
}

/* Why a case compares over a window: the gold reference is converged only up to its est_window_tmax. */
static void val_report_md_window(FILE *f, const val_report *rep, const sph_case *c, const val_csv *gold)
{
    static const char *const keys[] = {"est_window_tmax", "est_err_u_window", "est_err_sigma_window",
                                       "est_err_u", "est_err_sigma"};
    const char *v[5];
    size_t k;
    if (!c || isnan(c->window))
        return;
    for (k = 0; k < 5; k++) {
        v[k] = val_csv_meta_get(gold, keys[k]);
        if (!v[k])
            v[k] = "(not stated)";
    }
    fprintf(f, "- **Window of `%s`: the accuracy metrics with thresholds (`e_u`, `e_u_rms`, `e_sigma` and the "
               "stress components) are over t <= %g** (`[thresholds] window` of `%s`), because the gold reference "
               "states its error only up to t = %s (`est_window_tmax`): there its error is %s in u and %s in sigma "
               "(`est_err_u_window`, `est_err_sigma_window`), over the full run %s and %s (`est_err_u`, "
               "`est_err_sigma`). The full-run values are the info rows `*_full`; drift, balance and hg are over the "
               "full run.\n",
            c->name, c->window, val_report_rel(rep, c->path), v[0], v[1], v[2], v[3], v[4]);
}

static void val_report_md_gold(FILE *f, const val_report *rep)
{
    static const char *const keys[] = {"mesh", "scheme", "steps", "est_err_u", "est_err_sigma"};
    size_t i, k;
    for (i = 0; i < rep->ne; i++) {
        const val_manifest_entry *m = &rep->e[i];
        val_csv *t;
        if (strcmp(m->kind, "gold"))
            continue;
        fprintf(f, "- Gold reference of `%s`: `%s`", m->case_name, val_report_rel(rep, m->path));
        if (val_csv_read(m->path, &t)) {
            fprintf(f, " (unreadable: %s)\n", sph_error_message());
            continue;
        }
        for (k = 0; k < sizeof keys / sizeof keys[0]; k++) {
            const char *v = val_csv_meta_get(t, keys[k]);
            fprintf(f, "%s %s %s", k ? "," : ":", keys[k], v ? v : "(not stated)");
        }
        fputs(".\n", f);
        val_report_md_window(f, rep, val_report_case(rep, m->case_name), t);
        val_csv_free(t);
    }
    fputc('\n', f);
}

/* judged: the rows with a threshold (1) or the info rows (0) */
static void val_report_md_rows(FILE *f, const val_report *rep, int judged)
{
    size_t i;
    char b[8][32];
    fputs("| case | resolution | kernel | metric | value | threshold | reference | reference error | verdict "
          "| vs matched FEM | matched FEM | its error | vs paper FEM | paper FEM | its error |\n", f);
    fputs("|---|--:|---|---|--:|--:|---|--:|---|--:|---|--:|--:|---|--:|\n", f);
    for (i = 0; i < rep->nrows; i++) {
        const val_row *r = &rep->rows[i];
        if (judged == (r->verdict == VAL_VERDICT_INFO))
            continue;
        fprintf(f, "| %s | %ld | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", r->case_name,
                r->particles, r->kernel, r->metric, val_report_num(b[0], 32, r->value, "n/a"),
                val_report_num(b[1], 32, r->threshold, "-"), r->reference,
                val_report_num(b[2], 32, r->ref_err, r->reference[0] == 'g' ? "unknown" : "-"),
                val_verdict_name(r->verdict), val_report_num(b[3], 32, r->matched.value, "-"),
                r->matched.ref[0] ? r->matched.ref : "-", val_report_num(b[4], 32, r->matched.ref_err, "-"),
                val_report_num(b[5], 32, r->paper.value, "-"), r->paper.ref[0] ? r->paper.ref : "-",
                val_report_num(b[6], 32, r->paper.ref_err, "-"));
    }
}

static int val_report_md(const val_report *rep, const char *dir)
{
    FILE *f = val_report_open(dir, "summary.md");
    size_t i, k, c[5];
    char b[8][32], cases[2048];
    if (!f)
        return SPH_EIO;
    val_report_counts(rep, c);
    val_report_case_list(rep, cases, sizeof cases, ", ");
    fputs("# sphsolid validation report\n\n", f);
    fprintf(f, "Cases: %s. Code version `%s`, generated %s. How to read this table: `docs/harness.md`.\n\n",
            cases, rep->code_version, rep->generated);
    fprintf(f, "**%zu rows: %zu PASS, %zu FAIL, %zu inconclusive, %zu expected-fail, %zu info.**%s\n\n",
            rep->nrows, c[VAL_VERDICT_PASS], c[VAL_VERDICT_FAIL], c[VAL_VERDICT_INCONCLUSIVE],
            c[VAL_VERDICT_XFAIL], c[VAL_VERDICT_INFO], rep->nmissing ? " **The report is incomplete.**" : "");
    if (rep->nvariants) {
        size_t nb = 0;
        for (i = 0; i < rep->nvariants; i++)
            nb += rep->variants[i].status == VAL_VARIANT_BROKE;
        fprintf(f, "Variants study: %zu variants, %zu broke down before the end time (section \"Variants\").\n\n",
                rep->nvariants, nb);
    }
    if (rep->nrows) {
        fputs("## Headline: per case, resolution x kernel\n\n", f);
        fputs("Each cell: the value (its threshold, `-` for none) and the verdict. The other metrics are in the "
              "tables below and in `summary.csv`.\n\n", f);
        val_report_headline_md(f, rep);
    }
    val_report_md_gold(f, rep);
    if (rep->nmissing) {
        fputs("## Missing comparisons\n\n", f);
        for (i = 0; i < rep->nmissing; i++)
            fprintf(f, "- %s\n", rep->missing[i]);
        fputc('\n', f);
    }
    if (rep->nrows == 0) {
        fputs("No pass/fail comparison ran in this invocation.\n", f);
        if (rep->nvariants)
            val_report_variants_md(f, rep);
        fputs("\n## Plots\n\nPNG and PDF beside this file, each with its `.dat` data file", f);
        fputs(rep->nvariants ? ": `<case>-variants-energy-<resolution>`.\n" : " (none).\n", f);
        return val_report_close(f, dir, "summary.md");
    }
    fputs("## Pass/fail table (rows with a threshold)\n\n", f);
    val_report_md_rows(f, rep, 1);
    fprintf(f, "\n## Info rows (no threshold)\n\n%zu rows: reported, not judged (also in `summary.csv` and "
               "`metrics.json`).\n\n", c[VAL_VERDICT_INFO]);
    val_report_md_rows(f, rep, 0);
    fputs("\n## Observed orders (against the gold reference)\n\n", f);
    fputs("p = log(e_coarse/e_fine)/log(dx_coarse/dx_fine) for successive resolutions; the least-squares "
          "slope of log e on log dx (with its standard error) where three or more resolutions exist.\n\n", f);
    fputs("| case | kernel | metric | resolutions | e | p (pairs) | LS slope | std. error |\n", f);
    fputs("|---|---|---|---|---|---|--:|--:|\n", f);
    for (i = 0; i < rep->norders; i++) {
        const val_report_order *o = &rep->orders[i];
        if (o->n < 2)
            continue;
        fprintf(f, "| %s | %s | %s | ", o->case_name, o->kernel, o->metric);
        for (k = 0; k < o->n; k++)
            fprintf(f, "%s%ld", k ? ", " : "", o->particles[k]);
        fputs(" | ", f);
        for (k = 0; k < o->n; k++)
            fprintf(f, "%s%.3g", k ? ", " : "", o->e[k]);
        fputs(" | ", f);
        for (k = 1; k < o->n; k++)
            fprintf(f, "%s%s", k > 1 ? ", " : "", val_report_num(b[0], 32, o->pair[k], "n/a"));
        fprintf(f, " | %s | %s |\n", o->n >= 3 && o->have_fit ? val_report_num(b[1], 32, o->fit.slope, "n/a") : "-",
                o->n >= 3 && o->have_fit ? val_report_num(b[2], 32, o->fit.stderr_slope, "n/a") : "-");
    }
    if (rep->nvariants)
        val_report_variants_md(f, rep);
    fputs("\n## Plots\n\nPNG and PDF beside this file: `<case>-corner`, `<case>-displacement`, `<case>-stress` "
          "(drawn from the runs' CSV files, which `plots.list` names), and with its `.dat` data file each of "
          "`<case>-energy-<resolution>`, `<case>-convergence`", f);
    fputs(rep->nvariants ? ", `<case>-variants-energy-<resolution>`" : "", f);
    for (i = 0; i < rep->ncases && !val_report_fields_any(rep, rep->cases[i]); i++)
        ;
    if (i < rep->ncases)
        fputs(", `<case>-fields` (the field errors of u and sigma over time against the gold's field file) and "
              "the error maps `<case>-map-<resolution>-<kernel>-t<time>` (|e_u| and |e_sigma| at the `[fields] maps` "
              "times, SPH beside the matched FEM run)", f);
    fputs(".\n", f);
    return val_report_close(f, dir, "summary.md");
}

static int val_report_csv(const val_report *rep, const char *dir)
{
    FILE *f = val_report_open(dir, "summary.csv");
    size_t i, k;
    if (!f)
        return SPH_EIO;
    val_csv_write_records(f, &val_rows_record, rep->rows, rep->nrows);
    if (val_report_close(f, dir, "summary.csv"))
        return SPH_EIO;
    f = val_report_open(dir, "convergence.csv");
    if (!f)
        return SPH_EIO;
    fputs("case,kernel,metric,kind,particles_coarse,particles_fine,dx_coarse,dx_fine,p,stderr\n", f);
    for (i = 0; i < rep->norders; i++) {
        const val_report_order *o = &rep->orders[i];
        for (k = 1; k < o->n; k++) {
            fprintf(f, "%s,%s,%s,pair,%ld,%ld,%.9e,%.9e", o->case_name, o->kernel, o->metric, o->particles[k - 1],
                    o->particles[k], o->dx[k - 1], o->dx[k]);
            val_csv_put_number(f, o->pair[k]);
            fputs(",\n", f);
        }
        if (o->n >= 3 && o->have_fit) {
            fprintf(f, "%s,%s,%s,least-squares,%ld,%ld,%.9e,%.9e", o->case_name, o->kernel, o->metric,
                    o->particles[0], o->particles[o->n - 1], o->dx[0], o->dx[o->n - 1]);
            val_csv_put_number(f, o->fit.slope);
            val_csv_put_number(f, o->fit.stderr_slope);
            fputc('\n', f);
        }
    }
    return val_report_close(f, dir, "convergence.csv");
}

void val_report_tex_str(FILE *f, const char *s)
{
    for (; *s; s++) {
        if (strchr("_%&#$", *s))
            fprintf(f, "\\%c", *s);
        else if (*s == '<' || *s == '>') /* text-mode < > are other glyphs in OT1 (the window reference "gold t<=T") */
            fputs(*s == '<' ? "\\textless{}" : "\\textgreater{}", f);
        else
            fputc(*s, f);
    }
}

void val_report_tex_num(FILE *f, double x, const char *fmt, const char *none)
{
    char buf[32], *e;
    if (!isfinite(x)) {
        fputs(none, f);
        return;
    }
    snprintf(buf, sizeof buf, fmt, x);
    e = strchr(buf, 'e');
    if (!e) {
        fprintf(f, "%s", buf);
        return;
    }
    *e = '\0';
    fprintf(f, "$%s\\times10^{%d}$", buf, (int)strtol(e + 1, NULL, 10));
}

FILE *val_report_tex_open(const char *dir, const char *name, const char *what, const char *columns,
                          const char *header)
{
    FILE *f = val_report_open(dir, name);
    if (f)
        fprintf(f, "%% sphsolid %s; needs \\usepackage{booktabs}\n\\begin{tabular}{%s}\n\\toprule\n%s \\\\\n\\midrule\n",
                what, columns, header);
    return f;
}

int val_report_tex_close(FILE *f, const char *dir, const char *name)
{
    fputs("\\bottomrule\n\\end{tabular}\n", f);
    return val_report_close(f, dir, name);
}

static int val_report_tex(const val_report *rep, const char *dir)
{
    FILE *f = val_report_tex_open(dir, "summary.tex", "validation table", "llllrrlrlrr",
                                  "case & $N$ & kernel & metric & value & threshold & reference & ref.\\ error & "
                                  "verdict & vs matched FEM & vs paper FEM");
    size_t i;
    if (!f)
        return SPH_EIO;
    for (i = 0; i < rep->nrows; i++) {
        const val_row *r = &rep->rows[i];
        val_report_tex_str(f, r->case_name);
        fprintf(f, " & %ld & ", r->particles);
        val_report_tex_str(f, r->kernel);
        fputs(" & ", f);
        val_report_tex_str(f, r->metric);
        fputs(" & ", f);
        val_report_tex_num(f, r->value, "%.3g", "n/a");
        fputs(" & ", f);
        val_report_tex_num(f, r->threshold, "%.3g", "--");
        fputs(" & ", f);
        val_report_tex_str(f, r->reference);
        fputs(" & ", f);
        val_report_tex_num(f, r->ref_err, "%.3g", "--");
        fprintf(f, " & %s & ", val_verdict_name(r->verdict));
        val_report_tex_num(f, r->matched.value, "%.3g", "--");
        fputs(" & ", f);
        val_report_tex_num(f, r->paper.value, "%.3g", "--");
        fputs(" \\\\\n", f);
    }
    return val_report_tex_close(f, dir, "summary.tex");
}

/* A number of metrics.json: null for NaN or an infinity (JSON has neither). */
json_t *val_report_json_num(double x)
{
    return isfinite(x) ? json_real(x) : json_null();
}

static json_t *val_report_json_against(const val_rows_against *a)
{
    if (!a->ref[0])
        return json_null();
    return json_pack("{s:o, s:s, s:o}", "value", val_report_json_num(a->value), "reference", a->ref,
                     "reference_error", val_report_json_num(a->ref_err));
}

static json_t *val_report_json_orders(const val_report *rep)
{
    json_t *orders = json_array();
    size_t i, k;
    for (i = 0; i < rep->norders; i++) {
        const val_report_order *o = &rep->orders[i];
        json_t *res = json_array(), *dx = json_array(), *e = json_array(), *pairs = json_array();
        int fit = o->n >= 3 && o->have_fit;
        for (k = 0; k < o->n; k++) {
            json_array_append_new(res, json_integer(o->particles[k]));
            json_array_append_new(dx, val_report_json_num(o->dx[k]));
            json_array_append_new(e, val_report_json_num(o->e[k]));
            if (k)
                json_array_append_new(pairs, val_report_json_num(o->pair[k]));
        }
        json_array_append_new(orders, json_pack("{s:s, s:s, s:s, s:o, s:o, s:o, s:o, s:o, s:o}", "case", o->case_name,
                                                "kernel", o->kernel, "metric", o->metric, "resolutions", res,
                                                "dx", dx, "e", e, "p_pairs", pairs, "ls_slope",
                                                val_report_json_num(fit ? o->fit.slope : NAN), "ls_stderr",
                                                val_report_json_num(fit ? o->fit.stderr_slope : NAN)));
    }
    return orders;
}

/* metrics.json: the report in one object (jansson; numbers to 9 significant digits). */
static int val_report_json(const val_report *rep, const char *dir)
{
    json_t *root, *missing = json_array(), *rows = json_array();
    size_t i, c[5];
    FILE *f;
    int rc;
    char cases[2048];
    val_report_counts(rep, c);
    val_report_case_list(rep, cases, sizeof cases, " "); /* every case, in the manifest's order */
    for (i = 0; i < rep->nmissing; i++)
        json_array_append_new(missing, json_string(rep->missing[i]));
    for (i = 0; i < rep->nrows; i++) {
        const val_row *r = &rep->rows[i];
        json_array_append_new(rows, json_pack("{s:s, s:I, s:s, s:s, s:o, s:o, s:s, s:o, s:s, s:o, s:o}",
                                              "case", r->case_name, "resolution", (json_int_t)r->particles,
                                              "kernel", r->kernel, "metric", r->metric,
                                              "value", val_report_json_num(r->value),
                                              "threshold", val_report_json_num(r->threshold),
                                              "reference", r->reference,
                                              "reference_error", val_report_json_num(r->ref_err),
                                              "verdict", val_verdict_name(r->verdict),
                                              "matched", val_report_json_against(&r->matched),
                                              "paper", val_report_json_against(&r->paper)));
    }
    root = json_pack("{s:s, s:s, s:s, s:b, s:{s:I, s:I, s:I, s:I, s:I}, s:o, s:o, s:o, s:o}", "cases", cases,
                     "code_version", rep->code_version, "generated", rep->generated, "complete", !rep->nmissing,
                     "counts", "PASS", (json_int_t)c[VAL_VERDICT_PASS], "FAIL", (json_int_t)c[VAL_VERDICT_FAIL],
                     "inconclusive", (json_int_t)c[VAL_VERDICT_INCONCLUSIVE], "expected-fail",
                     (json_int_t)c[VAL_VERDICT_XFAIL], "info", (json_int_t)c[VAL_VERDICT_INFO], "missing", missing,
                     "rows", rows, "orders", val_report_json_orders(rep), "variants", val_report_variants_json(rep));
    if (!root)
        return sph_error(SPH_ENOMEM, "%s/metrics.json: cannot build the JSON object", dir);
    f = val_report_open(dir, "metrics.json");
    if (!f) {
        json_decref(root);
        return SPH_EIO;
    }
    rc = json_dumpf(root, f, JSON_INDENT(2) | JSON_REAL_PRECISION(9));
    fputc('\n', f);
    json_decref(root);
    return rc ? sph_error(SPH_EIO, "%s/metrics.json: write error", dir) : val_report_close(f, dir, "metrics.json");
}

int val_report_tables_write(const val_report *rep, const char *dir)
{
    int rc = val_report_md(rep, dir);
    if (!rc)
        rc = val_report_csv(rep, dir);
    if (!rc)
        rc = val_report_tex(rep, dir);
    if (!rc)
        rc = val_report_json(rep, dir);
    if (!rc && rep->nvariants)
        rc = val_report_variants_write(rep, dir);
    return rc;
}
