#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "val_cli.h"
#include "val_table.h"
#include "sph_version.h"

typedef struct {
    const char *rows, *prefix, *title, *expected;
} val_table_cli;

static void val_table_usage(FILE *f)
{
    fputs("usage: sph_table --rows ROWS.csv --out-prefix DIR/convergence [--title \"...\"]\n"
          "                 [--expected metric=order,...]\n"
          "Writes the convergence tables of the ladder rows (case,method,resolution,h,metric,value,wall_s)\n"
          "into PREFIX.md, PREFIX.csv and PREFIX.tex: per (case, metric) the methods side by side, with\n"
          "the error, the observed order against the next coarser level and the wall time, and below\n"
          "each table the least-squares slope of log e on log h with its standard error.\n"
          "Exit 0: written; 1: bad input or command line (the message names the file and line);\n"
          "3: an I/O error.\n", f);
}

static int val_table_cli_parse(int argc, char **argv, val_table_cli *o)
{
    long particles = 0;
    memset(o, 0, sizeof *o);
    o->title = "Convergence tables";
    {
        const val_cli_opt opts[] = {{"--rows", &o->rows},
                                    {"--out-prefix", &o->prefix},
                                    {"--title", &o->title},
                                    {"--expected", &o->expected}};
        if (!val_cli_options(argc, argv, "sph_table", opts, (int)(sizeof opts / sizeof opts[0]), &particles,
                             val_table_usage))
            return 0;
    }
    if (particles) {
        fputs("sph_table: unknown option --particles\n", stderr);
        return 0;
    }
    if (!o->rows || !o->prefix) {
        fputs("sph_table: --rows and --out-prefix are required\n", stderr);
        return 0;
    }
    return 1;
}

/* 3: the files (or memory) failed us; 1: the input or the command line is wrong */
static int val_table_exit_status(int rc)
{
    return rc == SPH_EIO || rc == SPH_ENOMEM ? 3 : 1;
}

static void val_table_warn_expected(const val_table *t, const val_table_expected *ex, const char *rows)
{
    size_t k;
    for (k = 0; k < ex->n; k++)
        if (!val_table_has_metric(t, ex->metric[k]))
            fprintf(stderr, "sph_table: warning: --expected names metric '%s', which %s does not have\n",
                    ex->metric[k], rows);
}

int main(int argc, char **argv)
{
    val_table_cli o;
    val_table_expected ex;
    val_table_info info;
    val_table *t = NULL;
    char generated[32];
    time_t now = time(NULL);
    int rc;

    gsl_set_error_handler_off();
    sph_error_clear();
    if (!val_table_cli_parse(argc, argv, &o)) {
        val_table_usage(stderr);
        return 1;
    }
    strftime(generated, sizeof generated, "%Y-%m-%dT%H:%M:%SZ", gmtime(&now));
    rc = val_table_expected_parse(o.expected, &ex);
    if (!rc)
        rc = val_table_read(o.rows, &t);
    if (!rc) {
        val_table_warn_expected(t, &ex, o.rows);
        info.title = o.title;
        info.generated = generated;
        info.code_version = SPH_CODE_VERSION;
        info.expected = &ex;
        rc = val_table_write(t, o.prefix, &info);
    }
    if (rc) {
        fprintf(stderr, "sph_table: error (%s): %s\n", sph_error_name(rc), sph_error_message());
        val_table_free(t);
        return val_table_exit_status(rc);
    }
    printf("sph_table: %zu tables (case x metric), %zu methods x metrics, %zu levels -> %s.md, %s.csv, %s.tex\n",
           t->ngroups, t->nseries, t->nrows, o.prefix, o.prefix, o.prefix);
    val_table_free(t);
    return 0;
}
