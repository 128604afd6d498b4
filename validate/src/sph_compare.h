#ifndef SPH_COMPARE_H
#define SPH_COMPARE_H

#include <stddef.h>

#include "sph_case.h"
#include "sph_rows.h"
#include "sph_series.h"

typedef struct {
    const sph_case *c;
    const char *kernel;
    long particles;
    const sph_series *run;
    const sph_series *gold;
    const sph_series *matched;
    const char *matched_label;
    const sph_series *paper;
    const char *paper_label;
} sph_compare_input;

#define SPH_COMPARE_MAX_ROWS 32

/* The gold reference's own errors: over the case's window t <= window (`# est_err_u_window`,
   `# est_err_sigma_window`, valid up to `# est_window_tmax`) and over the full run (`# est_err_u`,
   `# est_err_sigma`). Without a window (NaN) the windowed errors are the full ones. */
typedef struct {
    double window;
    double est_u, est_sigma;
    double est_u_full, est_sigma_full;
} sph_compare_errors;

int sph_compare_ref_errors(const sph_series *gold, double *est_u, double *est_sigma, sph_error *err);
int sph_compare_gold_errors(const sph_series *gold, const sph_case *c, sph_compare_errors *ge, sph_error *err);
int sph_compare_rows(const sph_compare_input *in, sph_row *rows, size_t *n, sph_error *err);
size_t sph_compare_count(const sph_row *rows, size_t n, sph_verdict v);

#endif
