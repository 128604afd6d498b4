#include "sph_rows.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sph_csv.h"

static const char *const sph_rows_cols[] = {
    "case", "particles", "kernel", "metric", "value", "threshold", "reference", "reference_error", "verdict",
    "matched_value", "matched_reference", "matched_reference_error",
    "paper_value", "paper_reference", "paper_reference_error"};
#define SPH_ROWS_NCOLS 15

void sph_rows_init(sph_row *r)
{
    memset(r, 0, sizeof *r);
    r->value = r->threshold = r->ref_err = NAN;
    r->matched.value = r->matched.ref_err = NAN;
    r->paper.value = r->paper.ref_err = NAN;
    r->verdict = SPH_VERDICT_INFO;
}

static void sph_rows_num(FILE *f, double x)
{
    if (isnan(x))
        fputs(",", f);
    else
        fprintf(f, ",%.9e", x);
}

int sph_rows_write(FILE *f, const sph_row *rows, size_t n)
{
    size_t i, k;
    for (k = 0; k < SPH_ROWS_NCOLS; k++)
        fprintf(f, "%s%s", k ? "," : "", sph_rows_cols[k]);
    fputc('\n', f);
    for (i = 0; i < n; i++) {
        const sph_row *r = &rows[i];
        fprintf(f, "%s,%ld,%s,%s", r->case_name, r->particles, r->kernel, r->metric);
        sph_rows_num(f, r->value);
        sph_rows_num(f, r->threshold);
        fprintf(f, ",%s", r->reference);
        sph_rows_num(f, r->ref_err);
        fprintf(f, ",%s", sph_verdict_name(r->verdict));
        sph_rows_num(f, r->matched.value);
        fprintf(f, ",%s", r->matched.ref);
        sph_rows_num(f, r->matched.ref_err);
        sph_rows_num(f, r->paper.value);
        fprintf(f, ",%s", r->paper.ref);
        sph_rows_num(f, r->paper.ref_err);
        fputc('\n', f);
    }
    return ferror(f) ? SPH_EIO : SPH_OK;
}

int sph_rows_read(const char *path, sph_row **rows, size_t *n, sph_error *err)
{
    sph_csv *t;
    int c[SPH_ROWS_NCOLS], rc;
    size_t r;
    sph_row *out;
    void *mem;

    *rows = NULL;
    *n = 0;
    rc = sph_csv_read_records(path, sph_rows_cols, SPH_ROWS_NCOLS, c, sizeof *out, &t, &mem, err);
    if (rc)
        return rc;
    out = mem;
    for (r = 0; r < t->nrows && !rc; r++) {
        sph_row *w = &out[r];
        double particles = NAN;
        sph_rows_init(w);
        rc = sph_csv_cell_text(t, r, c[0], w->case_name, sizeof w->case_name, err);
        if (!rc)
            rc = sph_csv_cell_number(t, r, c[1], &particles, err);
        if (!rc)
            rc = sph_csv_cell_text(t, r, c[2], w->kernel, sizeof w->kernel, err);
        if (!rc)
            rc = sph_csv_cell_text(t, r, c[3], w->metric, sizeof w->metric, err);
        if (!rc)
            rc = sph_csv_cell_number(t, r, c[4], &w->value, err);
        if (!rc)
            rc = sph_csv_cell_number(t, r, c[5], &w->threshold, err);
        if (!rc)
            rc = sph_csv_cell_text(t, r, c[6], w->reference, sizeof w->reference, err);
        if (!rc)
            rc = sph_csv_cell_number(t, r, c[7], &w->ref_err, err);
        if (!rc && !sph_verdict_parse(sph_csv_cell(t, r, (size_t)c[8]), &w->verdict))
            rc = sph_error_set(err, SPH_EFORMAT, "%s:%d: unknown verdict '%s'", path, t->lines[r],
                               sph_csv_cell(t, r, (size_t)c[8]));
        if (!rc)
            rc = sph_csv_cell_number(t, r, c[9], &w->matched.value, err);
        if (!rc)
            rc = sph_csv_cell_text(t, r, c[10], w->matched.ref, sizeof w->matched.ref, err);
        if (!rc)
            rc = sph_csv_cell_number(t, r, c[11], &w->matched.ref_err, err);
        if (!rc)
            rc = sph_csv_cell_number(t, r, c[12], &w->paper.value, err);
        if (!rc)
            rc = sph_csv_cell_text(t, r, c[13], w->paper.ref, sizeof w->paper.ref, err);
        if (!rc)
            rc = sph_csv_cell_number(t, r, c[14], &w->paper.ref_err, err);
        w->particles = isnan(particles) ? 0 : (long)particles;
    }
    if (rc) {
        free(out);
        sph_csv_free(t);
        return rc;
    }
    *rows = out;
    *n = t->nrows;
    sph_csv_free(t);
    return SPH_OK;
}
