#include "val_rows.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "val_csv.h"

static const char *const val_rows_cols[] = {
    "case", "particles", "kernel", "metric", "value", "threshold", "reference", "reference_error", "verdict",
    "matched_value", "matched_reference", "matched_reference_error",
    "paper_value", "paper_reference", "paper_reference_error"};
#define VAL_ROWS_NCOLS 15

void val_rows_init(val_row *r)
{
    memset(r, 0, sizeof *r);
    r->value = r->threshold = r->ref_err = NAN;
    r->matched.value = r->matched.ref_err = NAN;
    r->paper.value = r->paper.ref_err = NAN;
    r->verdict = VAL_VERDICT_INFO;
}

int val_rows_write(FILE *f, const val_row *rows, size_t n)
{
    size_t i, k;
    for (k = 0; k < VAL_ROWS_NCOLS; k++)
        fprintf(f, "%s%s", k ? "," : "", val_rows_cols[k]);
    fputc('\n', f);
    for (i = 0; i < n; i++) {
        const val_row *r = &rows[i];
        fprintf(f, "%s,%ld,%s,%s", r->case_name, r->particles, r->kernel, r->metric);
        val_csv_put_number(f, r->value);
        val_csv_put_number(f, r->threshold);
        fprintf(f, ",%s", r->reference);
        val_csv_put_number(f, r->ref_err);
        fprintf(f, ",%s", val_verdict_name(r->verdict));
        val_csv_put_number(f, r->matched.value);
        fprintf(f, ",%s", r->matched.ref);
        val_csv_put_number(f, r->matched.ref_err);
        val_csv_put_number(f, r->paper.value);
        fprintf(f, ",%s", r->paper.ref);
        val_csv_put_number(f, r->paper.ref_err);
        fputc('\n', f);
    }
    return ferror(f) ? SPH_EIO : SPH_OK;
}

int val_rows_read(const char *path, val_row **rows, size_t *n)
{
    val_csv *t;
    int c[VAL_ROWS_NCOLS], rc;
    size_t r;
    val_row *out;
    void *mem;

    *rows = NULL;
    *n = 0;
    rc = val_csv_read_records(path, val_rows_cols, VAL_ROWS_NCOLS, c, sizeof *out, &t, &mem);
    if (rc)
        return rc;
    out = mem;
    for (r = 0; r < t->nrows && !rc; r++) {
        val_row *w = &out[r];
        double particles = NAN;
        val_rows_init(w);
        rc = val_csv_cell_text(t, r, c[0], w->case_name, sizeof w->case_name);
        if (!rc)
            rc = val_csv_cell_number(t, r, c[1], &particles);
        if (!rc)
            rc = val_csv_cell_text(t, r, c[2], w->kernel, sizeof w->kernel);
        if (!rc)
            rc = val_csv_cell_text(t, r, c[3], w->metric, sizeof w->metric);
        if (!rc)
            rc = val_csv_cell_number(t, r, c[4], &w->value);
        if (!rc)
            rc = val_csv_cell_number(t, r, c[5], &w->threshold);
        if (!rc)
            rc = val_csv_cell_text(t, r, c[6], w->reference, sizeof w->reference);
        if (!rc)
            rc = val_csv_cell_number(t, r, c[7], &w->ref_err);
        if (!rc && !val_verdict_parse(val_csv_cell(t, r, (size_t)c[8]), &w->verdict))
            rc = sph_error(SPH_EFORMAT, "%s:%d: unknown verdict '%s'", path, t->lines[r],
                               val_csv_cell(t, r, (size_t)c[8]));
        if (!rc)
            rc = val_csv_cell_number(t, r, c[9], &w->matched.value);
        if (!rc)
            rc = val_csv_cell_text(t, r, c[10], w->matched.ref, sizeof w->matched.ref);
        if (!rc)
            rc = val_csv_cell_number(t, r, c[11], &w->matched.ref_err);
        if (!rc)
            rc = val_csv_cell_number(t, r, c[12], &w->paper.value);
        if (!rc)
            rc = val_csv_cell_text(t, r, c[13], w->paper.ref, sizeof w->paper.ref);
        if (!rc)
            rc = val_csv_cell_number(t, r, c[14], &w->paper.ref_err);
        w->particles = isnan(particles) ? 0 : (long)particles;
    }
    if (rc) {
        free(out);
        val_csv_free(t);
        return rc;
    }
    *rows = out;
    *n = t->nrows;
    val_csv_free(t);
    return SPH_OK;
}
