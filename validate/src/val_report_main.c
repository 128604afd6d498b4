#include <gsl/gsl_errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "val_compare.h"
#include "val_report.h"
#include "sph_version.h"

static void val_report_usage(FILE *f)
{
    fputs("usage: sph_report --manifest MANIFEST.tsv --out DIR [--root REPO]\n"
          "       sph_report --nightly LIST.tsv --out DIR\n"
          "Collects the comparison rows named in the manifest into DIR/summary.{md,csv,tex}, metrics.json,\n"
          "convergence.csv, index.html, and the plot data files with DIR/plots.list for the gnuplot driver;\n"
          "paths below REPO are shown relative to it. --nightly: DIR/index.html, the nightly overview of LIST.\n"
          "Exit 0: report complete; 3: comparisons missing (report written, marked incomplete); 2: error.\n", f);
}

int main(int argc, char **argv)
{
    const char *manifest = NULL, *out = NULL, *root = "", *nightly = NULL;
    static val_report rep;
    time_t now = time(NULL);
    int i, rc;
    size_t k;

    gsl_set_error_handler_off();
    for (i = 1; i + 1 < argc; i += 2) {
        if (!strcmp(argv[i], "--manifest"))
            manifest = argv[i + 1];
        else if (!strcmp(argv[i], "--out"))
            out = argv[i + 1];
        else if (!strcmp(argv[i], "--root"))
            root = argv[i + 1];
        else if (!strcmp(argv[i], "--nightly"))
            nightly = argv[i + 1];
        else
            break;
    }
    if (!out || i != argc || !manifest == !nightly || strlen(root) >= sizeof rep.root) {
        val_report_usage(stderr);
        return 2;
    }
    sph_error_clear();
    if (nightly) {
        rc = val_report_nightly_write(nightly, out);
        if (rc) {
            fprintf(stderr, "sph_report: error (%s): %s\n", sph_error_name(rc), sph_error_message());
            return 2;
        }
        printf("sph_report: %s/index.html\n", out);
        return 0;
    }
    strcpy(rep.root, root);
    strcpy(rep.suite, "default");
    snprintf(rep.code_version, sizeof rep.code_version, "%s", SPH_CODE_VERSION);
    strftime(rep.generated, sizeof rep.generated, "%Y-%m-%dT%H:%M:%SZ", gmtime(&now));
    rc = val_report_manifest_read(manifest, &rep);
    if (!rc)
        rc = val_report_orders(&rep);
    if (!rc)
        rc = val_report_tables_write(&rep, out);
    if (!rc)
        rc = val_report_plots_write(&rep, out);
    if (!rc)
        rc = val_report_html_write(&rep, out);
    for (k = 0; k < rep.ncases; k++)
        sph_case_free(rep.cases[k]);
    free(rep.e);
    free(rep.variants);
    if (rc) {
        fprintf(stderr, "sph_report: error (%s): %s\n", sph_error_name(rc), sph_error_message());
        free(rep.rows);
        return 2;
    }
    printf("sph_report: %zu rows, %zu FAIL, %zu variants, %zu missing comparisons -> %s\n", rep.nrows,
           val_compare_count(rep.rows, rep.nrows, VAL_VERDICT_FAIL), rep.nvariants, rep.nmissing, out);
    for (k = 0; k < rep.nmissing; k++)
        printf("sph_report: missing: %s\n", rep.missing[k]);
    free(rep.rows);
    return rep.nmissing ? 3 : 0;
}
