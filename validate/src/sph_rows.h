#ifndef SPH_ROWS_H
#define SPH_ROWS_H

#include <stddef.h>
#include <stdio.h>

#include "sph_error.h"
#include "sph_verdict.h"

typedef struct {
    double value;
    char ref[64];
    double ref_err;
} sph_rows_against;

typedef struct {
    char case_name[64];
    long particles;
    char kernel[32];
    char metric[16];
    double value;
    double threshold;
    char reference[64];
    double ref_err;
    sph_verdict verdict;
    sph_rows_against matched;
    sph_rows_against paper;
} sph_row;

void sph_rows_init(sph_row *r);
int sph_rows_write(FILE *f, const sph_row *rows, size_t n);
int sph_rows_read(const char *path, sph_row **rows, size_t *n, sph_error *err);

#endif
