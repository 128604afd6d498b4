#include "val_rows.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "val_csv.h"

/* The columns of a rows file and of summary.csv. */
static const val_field val_rows_fields[] = {
    VAL_FIELD("case", VAL_FIELD_TEXT, val_row, case_name),
    VAL_FIELD("particles", VAL_FIELD_LONG, val_row, particles),
    VAL_FIELD("kernel", VAL_FIELD_TEXT, val_row, kernel),
    VAL_FIELD("metric", VAL_FIELD_TEXT, val_row, metric),
    VAL_FIELD("value", VAL_FIELD_REAL, val_row, value),
    VAL_FIELD("threshold", VAL_FIELD_REAL, val_row, threshold),
    VAL_FIELD("reference", VAL_FIELD_TEXT, val_row, reference),
    VAL_FIELD("reference_error", VAL_FIELD_REAL, val_row, ref_err),
    VAL_FIELD_ENUM("verdict", val_row, verdict, val_verdict_names),
    VAL_FIELD("matched_value", VAL_FIELD_REAL, val_row, matched.value),
    VAL_FIELD("matched_reference", VAL_FIELD_TEXT, val_row, matched.ref),
    VAL_FIELD("matched_reference_error", VAL_FIELD_REAL, val_row, matched.ref_err),
    VAL_FIELD("paper_value", VAL_FIELD_REAL, val_row, paper.value),
    VAL_FIELD("paper_reference", VAL_FIELD_TEXT, val_row, paper.ref),
    VAL_FIELD("paper_reference_error", VAL_FIELD_REAL, val_row, paper.ref_err)};
void val_rows_init(val_row *r)
{
    memset(r, 0, sizeof *r);
    r->value = r->threshold = r->ref_err = NAN;
    r->matched.value = r->matched.ref_err = NAN;
    r->paper.value = r->paper.ref_err = NAN;
    r->verdict = VAL_VERDICT_INFO;
}

const val_record val_rows_record = {val_rows_fields, sizeof val_rows_fields / sizeof val_rows_fields[0],
                                    sizeof(val_row)};
