#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_file.h"
#include "val_cli.h"
#include "val_compare.h"
#include "val_metrics.h"
#include "sph_version.h"

typedef struct {
    const char *case_path, *run, *gold, *matched, *matched_label, *paper, *paper_label, *kernel, *out, *verdicts;
    const char *series, *against, *tmax; /* the two-series mode */
    long particles;
} val_compare_args;

static void val_compare_usage(FILE *f)
{
    fputs("usage: sph_compare --case CASE.ini --run RUN.csv --gold GOLD.csv --particles N --kernel K\n"
          "                   [--matched FEM.csv [--matched-label L]] [--paper FEM.csv [--paper-label L]]\n"
          "                   [--verdicts judged|info] [-o ROWS.csv]\n"
          "Compares one run with the gold reference (and the matched-mesh and paper FEM runs),\n"
          "prints the pass/fail rows and writes them as CSV. Exit 0: no FAIL row; 1: a row FAILs;\n"
          "2: an input error (message names the file and line). --verdicts info: every row is info\n"
          "(a refinement study measures, the default suite judges).\n"
          "usage: sph_compare --series A.csv --against B.csv [--tmax T]\n"
          "Two series on the same output times (FEM with FEM, any two runs), over t <= T: prints\n"
          "e_u e_sigma drift (SPEC section 7: A against B, the energy drift of A) as %.6e. Exit 2: an error.\n", f);
}

static int val_compare_parse(int argc, char **argv, val_compare_args *o)
{
    memset(o, 0, sizeof *o);
    o->matched_label = "fem matched";
    o->paper_label = "fem paper";
    {
        const val_cli_opt opts[] = {{"--case", &o->case_path},       {"--run", &o->run},
                                    {"--gold", &o->gold},            {"--matched", &o->matched},
                                    {"--matched-label", &o->matched_label}, {"--paper", &o->paper},
                                    {"--paper-label", &o->paper_label}, {"--kernel", &o->kernel},
                                    {"--verdicts", &o->verdicts}, {"-o", &o->out},
                                    {"--series", &o->series}, {"--against", &o->against}, {"--tmax", &o->tmax}};
        if (!val_cli_options(argc, argv, "sph_compare", opts, (int)(sizeof opts / sizeof opts[0]), &o->particles,
                             val_compare_usage))
            return 0;
    }
    if (o->series || o->against || o->tmax) {
        if (o->series && o->against)
            return 1;
        fputs("sph_compare: --series and --against go together (--tmax with them)\n", stderr);
        return 0;
    }
    if (!o->case_path || !o->run || !o->gold || !o->kernel || o->particles <= 0) {
        fputs("sph_compare: --case, --run, --gold, --particles and --kernel are required\n", stderr);
        return 0;
    }
    if (o->verdicts && strcmp(o->verdicts, "judged") && strcmp(o->verdicts, "info")) {
        fprintf(stderr, "sph_compare: --verdicts %s: expected judged or info\n", o->verdicts);
        return 0;
    }
    return 1;
}

static void val_compare_num(FILE *f, double x, int width)
{
    if (isnan(x))
        fprintf(f, " %*s", width, "-");
    else
        fprintf(f, " %*.3e", width, x);
}

static void val_compare_print(FILE *f, const val_row *rows, size_t n)
{
    size_t i;
    fprintf(f, "%-8s %6s %-10s %-8s %10s %10s %-6s %10s %-13s %10s %10s\n", "case", "N", "kernel", "metric",
            "value", "threshold", "ref", "ref.err", "verdict", "vs matched", "vs paper");
    for (i = 0; i < n; i++) {
        const val_row *r = &rows[i];
        fprintf(f, "%-8s %6ld %-10s %-8s", r->case_name, r->particles, r->kernel, r->metric);
        val_compare_num(f, r->value, 10);
        val_compare_num(f, r->threshold, 10);
        fprintf(f, " %-6s", r->reference);
        val_compare_num(f, r->ref_err, 10);
        fprintf(f, " %-13s", val_verdict_name(r->verdict));
        val_compare_num(f, r->matched.value, 10);
        val_compare_num(f, r->paper.value, 10);
        fputc('\n', f);
    }
}

static int val_compare_write(const char *path, const val_compare_args *o, const val_row *rows, size_t n)
{
    FILE *f = sph_file_open(path);
    if (!f)
        return SPH_EIO;
    fprintf(f, "# comparator: sph_compare %s\n# case_file: %s\n# run: %s\n# gold: %s\n# matched: %s\n# paper: %s\n",
            SPH_CODE_VERSION, o->case_path, o->run, o->gold, o->matched ? o->matched : "",
            o->paper ? o->paper : "");
    return val_cli_commit(f, path, val_csv_write_records(f, &val_rows_record, rows, n));
}

/* The two-series mode: A against B over t <= --tmax. */
static int val_compare_series(const val_compare_args *o)
{
    val_series *a = NULL, *b = NULL;
    val_accuracy acc;
    val_energy en;
    double tmax = INFINITY;
    char *end;
    int rc = SPH_OK;
    if (o->tmax) {
        tmax = strtod(o->tmax, &end);
        if (end == o->tmax || *end || isnan(tmax))
            rc = sph_error(SPH_EUSAGE, "--tmax %s: not a number", o->tmax);
    }
    if (!rc)
        rc = val_series_read(o->series, &a);
    if (!rc)
        rc = val_series_read(o->against, &b);
    if (!rc)
        rc = val_metrics_diff(a, b, tmax, &acc, &en);
    val_series_free(a);
    val_series_free(b);
    if (val_cli_finish("sph_compare", NULL, rc))
        return 2;
    printf("%.6e %.6e %.6e\n", acc.e_u, acc.e_sigma, en.drift);
    return 0;
}

int main(int argc, char **argv)
{
    val_compare_args o;
    sph_case *c = NULL;
    val_series *run = NULL, *gold = NULL, *matched = NULL, *paper = NULL;
    val_row rows[VAL_COMPARE_MAX_ROWS];
    val_compare_input in;
    size_t n = 0, nfail;
    int rc;

    gsl_set_error_handler_off();
    sph_error_clear();
    if (!val_compare_parse(argc, argv, &o)) {
        val_compare_usage(stderr);
        return 2;
    }
    if (o.series)
        return val_compare_series(&o);
    rc = sph_case_read(o.case_path, &c);
    if (!rc)
        rc = val_series_read(o.run, &run);
    if (!rc) {
        FILE *g = fopen(o.gold, "r");
        if (!g)
            rc = sph_error(SPH_EIO, "%s: the gold reference is missing: produce it (make reference) "
                                              "and commit it, see docs/harness.md", o.gold);
        else
            fclose(g);
    }
    if (!rc)
        rc = val_series_read(o.gold, &gold);
    if (!rc && o.matched)
        rc = val_series_read(o.matched, &matched);
    if (!rc && o.paper)
        rc = val_series_read(o.paper, &paper);
    if (!rc) {
        in.c = c;
        in.kernel = o.kernel;
        in.particles = o.particles;
        in.run = run;
        in.gold = gold;
        in.matched = matched;
        in.matched_label = o.matched_label;
        in.paper = paper;
        in.paper_label = o.paper_label;
        rc = val_compare_rows(&in, rows, &n);
    }
    if (!rc && o.verdicts && !strcmp(o.verdicts, "info"))
        for (size_t i = 0; i < n; i++)
            rows[i].verdict = VAL_VERDICT_INFO;
    if (!rc && o.out)
        rc = val_compare_write(o.out, &o, rows, n);
    val_series_free(run);
    val_series_free(gold);
    val_series_free(matched);
    val_series_free(paper);
    sph_case_free(c);
    if (val_cli_finish("sph_compare", o.out, rc))
        return 2;
    val_compare_print(stdout, rows, n);
    nfail = val_compare_count(rows, n, VAL_VERDICT_FAIL);
    printf("%zu rows: %zu PASS, %zu FAIL, %zu inconclusive, %zu expected-fail, %zu info\n", n,
           val_compare_count(rows, n, VAL_VERDICT_PASS), nfail,
           val_compare_count(rows, n, VAL_VERDICT_INCONCLUSIVE), val_compare_count(rows, n, VAL_VERDICT_XFAIL),
           val_compare_count(rows, n, VAL_VERDICT_INFO));
    return nfail ? 1 : 0;
}
