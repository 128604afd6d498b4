#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_cli.h"
#include "sph_compare.h"
#include "sph_version.h"

typedef struct {
    const char *case_path, *run, *gold, *matched, *matched_label, *paper, *paper_label, *kernel, *out, *verdicts;
    long particles;
} sph_cli;

static void sph_cli_usage(FILE *f)
{
    fputs("usage: sph_compare --case CASE.ini --run RUN.csv --gold GOLD.csv --particles N --kernel K\n"
          "                   [--matched FEM.csv [--matched-label L]] [--paper FEM.csv [--paper-label L]]\n"
          "                   [--verdicts judged|info] [-o ROWS.csv]\n"
          "Compares one run with the gold reference (and the matched-mesh and paper FEM runs),\n"
          "prints the pass/fail rows and writes them as CSV. Exit 0: no FAIL row; 1: a row FAILs;\n"
          "2: an input error (message names the file and line). --verdicts info: every row is info\n"
          "(a refinement study measures, the default suite judges).\n", f);
}

static int sph_cli_parse(int argc, char **argv, sph_cli *o)
{
    memset(o, 0, sizeof *o);
    o->matched_label = "fem matched";
    o->paper_label = "fem paper";
    {
        const sph_cli_opt opts[] = {{"--case", &o->case_path},       {"--run", &o->run},
                                    {"--gold", &o->gold},            {"--matched", &o->matched},
                                    {"--matched-label", &o->matched_label}, {"--paper", &o->paper},
                                    {"--paper-label", &o->paper_label}, {"--kernel", &o->kernel},
                                    {"--verdicts", &o->verdicts}, {"-o", &o->out}};
        if (!sph_cli_options(argc, argv, "sph_compare", opts, (int)(sizeof opts / sizeof opts[0]), &o->particles,
                             sph_cli_usage))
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

static void sph_cli_num(FILE *f, double x, int width)
{
    if (isnan(x))
        fprintf(f, " %*s", width, "-");
    else
        fprintf(f, " %*.3e", width, x);
}

static void sph_cli_print(FILE *f, const sph_row *rows, size_t n)
{
    size_t i;
    fprintf(f, "%-8s %6s %-10s %-8s %10s %10s %-6s %10s %-13s %10s %10s\n", "case", "N", "kernel", "metric",
            "value", "threshold", "ref", "ref.err", "verdict", "vs matched", "vs paper");
    for (i = 0; i < n; i++) {
        const sph_row *r = &rows[i];
        fprintf(f, "%-8s %6ld %-10s %-8s", r->case_name, r->particles, r->kernel, r->metric);
        sph_cli_num(f, r->value, 10);
        sph_cli_num(f, r->threshold, 10);
        fprintf(f, " %-6s", r->reference);
        sph_cli_num(f, r->ref_err, 10);
        fprintf(f, " %-13s", sph_verdict_name(r->verdict));
        sph_cli_num(f, r->matched.value, 10);
        sph_cli_num(f, r->paper.value, 10);
        fputc('\n', f);
    }
}

static int sph_cli_write(const char *path, const sph_cli *o, const sph_row *rows, size_t n)
{
    char tmp[4096];
    FILE *f = sph_cli_open_tmp(path, tmp, sizeof tmp);
    if (!f)
        return SPH_EIO;
    fprintf(f, "# comparator: sph_compare %s\n# case_file: %s\n# run: %s\n# gold: %s\n# matched: %s\n# paper: %s\n",
            SPH_CODE_VERSION, o->case_path, o->run, o->gold, o->matched ? o->matched : "",
            o->paper ? o->paper : "");
    return sph_cli_commit(f, tmp, path, sph_rows_write(f, rows, n) == SPH_OK);
}

int main(int argc, char **argv)
{
    sph_cli o;
    sph_error err;
    sph_case *c = NULL;
    sph_series *run = NULL, *gold = NULL, *matched = NULL, *paper = NULL;
    sph_row rows[SPH_COMPARE_MAX_ROWS];
    sph_compare_input in;
    size_t n = 0, nfail;
    int rc;

    gsl_set_error_handler_off();
    sph_error_clear(&err);
    if (!sph_cli_parse(argc, argv, &o)) {
        sph_cli_usage(stderr);
        return 2;
    }
    rc = sph_case_read(o.case_path, &c, &err);
    if (!rc)
        rc = sph_series_read(o.run, &run, &err);
    if (!rc) {
        FILE *g = fopen(o.gold, "r");
        if (!g)
            rc = sph_error_set(&err, SPH_EIO, "%s: the gold reference is missing: produce it (make reference) "
                                              "and commit it, see docs/harness.md", o.gold);
        else
            fclose(g);
    }
    if (!rc)
        rc = sph_series_read(o.gold, &gold, &err);
    if (!rc && o.matched)
        rc = sph_series_read(o.matched, &matched, &err);
    if (!rc && o.paper)
        rc = sph_series_read(o.paper, &paper, &err);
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
        rc = sph_compare_rows(&in, rows, &n, &err);
    }
    if (!rc && o.verdicts && !strcmp(o.verdicts, "info"))
        for (size_t i = 0; i < n; i++)
            rows[i].verdict = SPH_VERDICT_INFO;
    if (!rc && o.out && sph_cli_write(o.out, &o, rows, n) != SPH_OK)
        rc = sph_error_set(&err, SPH_EIO, "%s: cannot write the rows file", o.out);
    sph_series_free(run);
    sph_series_free(gold);
    sph_series_free(matched);
    sph_series_free(paper);
    sph_case_free(c);
    sph_cli_error_file(o.out, rc ? err.msg : NULL);
    if (rc) {
        fprintf(stderr, "sph_compare: error (%s): %s\n", sph_error_name(rc), err.msg);
        return 2;
    }
    sph_cli_print(stdout, rows, n);
    nfail = sph_compare_count(rows, n, SPH_VERDICT_FAIL);
    printf("%zu rows: %zu PASS, %zu FAIL, %zu inconclusive, %zu expected-fail, %zu info\n", n,
           sph_compare_count(rows, n, SPH_VERDICT_PASS), nfail,
           sph_compare_count(rows, n, SPH_VERDICT_INCONCLUSIVE), sph_compare_count(rows, n, SPH_VERDICT_XFAIL),
           sph_compare_count(rows, n, SPH_VERDICT_INFO));
    return nfail ? 1 : 0;
}
