/* Field files (SPEC section 7, "Field errors"): u, v and sigma at the points of an nx x ny grid of the
 * reference rectangle at each field time; one run's fields against the gold's, points matched by their
 * coordinates and times by value, never by row order. */
#ifndef VAL_FIELD_H
#define VAL_FIELD_H

#include <stddef.h>

#include "val_csv.h"

/* The columns of a field file, in this order (the header row exactly). */
enum { VAL_FC_T, VAL_FC_X, VAL_FC_Y, VAL_FC_UX, VAL_FC_UY, VAL_FC_VX, VAL_FC_VY,
       VAL_FC_SXX, VAL_FC_SYY, VAL_FC_SXY, VAL_FC_SZZ, VAL_FC_NCOLS };
/* The three quantities of the norms: u, v, sigma. */
enum { VAL_FQ_U, VAL_FQ_V, VAL_FQ_SIGMA, VAL_FQ_N };

/* The sample grid: X_i = i W/(nx-1), Y_j = j H/(ny-1); times match within 1e-9 t_end, points within
   1e-9 max(W, H). */
typedef struct {
    int nx, ny;
    double W, H, t_end;
    /* the points within exclude_r of one of the ncorners corners are left out of the norms (the stress
       of a clamped-free corner is singular, SPEC section 7); 0 corners: every point counts */
    double exclude_r, corner[4][2];
    int ncorners;
} val_field_grid;

/* A field file read and indexed: its rows in v (VAL_FC_NCOLS per row), its distinct times ascending,
   the rows of time k at order[start[k] .. start[k + 1]). */
typedef struct {
    val_csv *csv;
    size_t nrows;
    double *v;
    size_t ntimes;
    double *times;
    size_t *order, *start;
} val_field_file;

/* The norms at one gold field time: per quantity the discrete L2 norm (trapezoidal weights on the grid)
   of the error and of the gold, and their maxima over the points. */
typedef struct {
    double t;
    double e_l2[VAL_FQ_N], n_l2[VAL_FQ_N], e_max[VAL_FQ_N], n_max[VAL_FQ_N];
} val_field_norms;

/* The rows of the comparison over the times t <= tmax: max_t e_L2 / max_t n_L2 (l2) and
   max_t e_max / max_t n_max (max) per quantity; ntimes of them. */
typedef struct {
    double l2[VAL_FQ_N], max[VAL_FQ_N];
    size_t ntimes;
} val_field_errors;

/* The corners where a clamped edge meets a free one (clamped[] indexed bottom, right, top, left) of the
   W x H rectangle into g->corner, and g->exclude_r = r. */
void val_field_grid_corners(val_field_grid *g, const int clamped[4], double r);
/* 1 when grid point (i, j) counts in the norms (not within exclude_r of a listed corner). */
int val_field_point_counts(const val_field_grid *g, int i, int j);

/* Reads path: '#' metadata, the header row exactly t,X,Y,ux,uy,vx,vy,sxx,syy,sxy,szz, every cell a finite
   number (errors name the file, line and column); times within 1e-9 of the largest |t| are one time. */
int val_field_read(const char *path, val_field_file **out);
void val_field_free(val_field_file *f);
/* The grid of a gold field file: '# fields_grid: NX x NY', W and H its largest X and Y (its smallest 0),
   t_end its last time. */
int val_field_grid_of(const val_field_file *gold, val_field_grid *g);
/* The rows of time k on the grid into slot[j nx + i] (nx ny of them); a point off the grid is ignored
   (strict 0) or an error (strict 1), two rows at one point are an error; an empty slot is -1. */
int val_field_slots(const val_field_file *f, size_t k, const val_field_grid *g, int strict, long *slot);
/* The norms of run against gold at each gold time (gold->ntimes of them into norms); the run must hold
   every gold point at every gold time (an error names the first missing one), extra points are ignored. */
int val_field_compare(const val_field_file *run, const val_field_file *gold, const val_field_grid *g,
                      val_field_norms *norms);
/* |q_run - q_gold| of each quantity at each grid point at gold time k: err[q][j nx + i]. */
int val_field_errors_at(const val_field_file *run, const val_field_file *gold, const val_field_grid *g, size_t k,
                        double *err[VAL_FQ_N]);
/* The gold time index within tol of t, or -1. */
long val_field_time_index(const val_field_file *f, double t, double tol);
/* The rows over the times t <= tmax + tol. */
void val_field_summary(const val_field_norms *norms, size_t ntimes, double tmax, double tol, val_field_errors *e);
/* A file's field file: A.csv -> A.fields.csv (A.fields.csv when A does not end in .csv); 0, or -1 if it
   does not fit. */
int val_field_path(const char *csv, char *dst, size_t cap);

#endif
