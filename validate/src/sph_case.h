#ifndef SPH_CASE_H
#define SPH_CASE_H

#include <stddef.h>

#include "sph_error.h"

#define SPH_CASE_MAX_THRESHOLDS 64
#define SPH_CASE_MAX_KERNELS 8

typedef struct {
    char metric[16];
    long particles;
    double bound;
} sph_threshold;

typedef struct {
    char path[1024];
    char name[64];
    double w, h;
    double t_end, dt_out;
    int free_body;
    double window; /* [thresholds] window: accuracy metrics over t <= window; NaN: the full run */
    size_t nth;
    sph_threshold th[SPH_CASE_MAX_THRESHOLDS];
    size_t nxfail;
    char xfail[SPH_CASE_MAX_KERNELS][32];
} sph_case;

extern const char *const sph_case_metrics[];

int sph_case_read(const char *path, sph_case **out);
void sph_case_free(sph_case *c);
double sph_case_threshold(const sph_case *c, const char *metric, long particles);
int sph_case_expect_fail(const sph_case *c, const char *kernel);

#endif
