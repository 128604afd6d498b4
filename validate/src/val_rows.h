#ifndef VAL_ROWS_H
#define VAL_ROWS_H

#include <stddef.h>
#include <stdio.h>

#include "sph_error.h"
#include "val_csv.h"
#include "val_verdict.h"

typedef struct {
    double value;
    char ref[64];
    double ref_err;
} val_rows_against;

typedef struct {
    char case_name[64];
    long particles;
    char kernel[32];
    char metric[32];
    double value;
    double threshold;
    char reference[64];
    double ref_err;
    val_verdict verdict;
    val_rows_against matched;
    val_rows_against paper;
} val_row;

void val_rows_init(val_row *r);
/* The columns of a rows file and of summary.csv (val_csv_read_records, val_csv_write_records). */
extern const val_record val_rows_record;

#endif
