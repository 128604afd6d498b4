#include "val_field.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

static const char *const val_field_header[VAL_FC_NCOLS] = {"t",  "X",   "Y",   "ux",  "uy", "vx",
                                                           "vy", "sxx", "syy", "sxy", "szz"};

typedef struct {
    double t;
    size_t row;
} val_field_key;

static int val_field_key_cmp(const void *a, const void *b)
{
    const val_field_key *p = a, *q = b;
    if (p->t != q->t)
        return p->t < q->t ? -1 : 1;
    return p->row < q->row ? -1 : p->row > q->row;
}

static int val_field_header_check(const val_csv *t)
{
    size_t k;
    int same = t->ncols == VAL_FC_NCOLS;
    for (k = 0; same && k < VAL_FC_NCOLS; k++)
        same = !strcmp(t->names[k], val_field_header[k]);
    if (!same)
        return sph_error(SPH_ECOLUMN, "%s:%d: the header of a field file is exactly "
                                      "t,X,Y,ux,uy,vx,vy,sxx,syy,sxy,szz", t->path, t->header_line);
    return SPH_OK;
}

/* every cell a finite number: strtod to the end of the cell */
static int val_field_numbers(val_field_file *f)
{
    const val_csv *t = f->csv;
    size_t r, k;
    for (r = 0; r < t->nrows; r++)
        for (k = 0; k < VAL_FC_NCOLS; k++) {
            const char *s = val_csv_cell(t, r, k);
            char *end;
            double x;
            errno = 0;
            x = strtod(s, &end);
            if (end == s || *end || errno || !isfinite(x))
                return sph_error(SPH_EFORMAT, "%s:%d: column '%s': '%s' is not a finite number", t->path,
                                 t->lines[r], t->names[k], s);
            f->v[r * VAL_FC_NCOLS + k] = x;
        }
    return SPH_OK;
}

/* the distinct times: rows sorted by t, a new time where t exceeds the first of the current one by more
   than 1e-9 of the largest |t| */
static int val_field_index(val_field_file *f)
{
    val_field_key *key = malloc((f->nrows ? f->nrows : 1) * sizeof *key);
    size_t r, k = 0;
    double tol = 0.0;
    f->order = malloc((f->nrows ? f->nrows : 1) * sizeof *f->order);
    f->start = malloc((f->nrows + 1) * sizeof *f->start);
    f->times = malloc((f->nrows ? f->nrows : 1) * sizeof *f->times);
    if (!key || !f->order || !f->start || !f->times) {
        free(key);
        return sph_error(SPH_ENOMEM, "%s: out of memory", f->csv->path);
    }
    for (r = 0; r < f->nrows; r++) {
        key[r].t = f->v[r * VAL_FC_NCOLS + VAL_FC_T];
        key[r].row = r;
        tol = fmax(tol, 1e-9 * fabs(key[r].t));
    }
    qsort(key, f->nrows, sizeof *key, val_field_key_cmp);
    for (r = 0; r < f->nrows; r++) {
        if (r == 0 || key[r].t - f->times[k - 1] > tol) {
            f->start[k] = r;
            f->times[k++] = key[r].t;
        }
        f->order[r] = key[r].row;
    }
    f->start[k] = f->nrows;
    f->ntimes = k;
    free(key);
    return SPH_OK;
}

int val_field_read(const char *path, val_field_file **out)
{
    val_field_file *f = calloc(1, sizeof *f);
    int rc;
    *out = NULL;
    if (!f)
        return sph_error(SPH_ENOMEM, "%s: out of memory", path);
    rc = val_csv_read(path, &f->csv);
    if (!rc)
        rc = val_field_header_check(f->csv);
    if (!rc && f->csv->nrows == 0)
        rc = sph_error(SPH_EEMPTY, "%s: a field file without data rows", path);
    if (!rc) {
        f->nrows = f->csv->nrows;
        f->v = malloc(f->nrows * VAL_FC_NCOLS * sizeof *f->v);
        rc = f->v ? val_field_numbers(f) : sph_error(SPH_ENOMEM, "%s: out of memory", path);
    }
    if (!rc)
        rc = val_field_index(f);
    if (rc) {
        val_field_free(f);
        return rc;
    }
    *out = f;
    return SPH_OK;
}

void val_field_free(val_field_file *f)
{
    if (!f)
        return;
    val_csv_free(f->csv);
    free(f->v);
    free(f->times);
    free(f->order);
    free(f->start);
    free(f);
}

static int val_field_int(const char **p, int *x)
{
    char *end;
    long n;
    while (**p == ' ')
        (*p)++;
    if (**p < '0' || **p > '9')
        return -1;
    errno = 0;
    n = strtol(*p, &end, 10);
    if (errno || n < 2 || n > 100000)
        return -1;
    *x = (int)n;
    *p = end;
    while (**p == ' ')
        (*p)++;
    return 0;
}

int val_field_grid_of(const val_field_file *gold, val_field_grid *g)
{
    const char *s = val_csv_meta_get(gold->csv, "fields_grid"), *p = s;
    double xmin = INFINITY, ymin = INFINITY;
    size_t r;
    if (!s)
        return sph_error(SPH_EFORMAT, "%s: no '# fields_grid: NX x NY' in the metadata", gold->csv->path);
    if (val_field_int(&p, &g->nx) || *p++ != 'x' || val_field_int(&p, &g->ny) || *p)
        return sph_error(SPH_EFORMAT, "%s: '# fields_grid: %s': expected NX x NY, each an integer >= 2",
                         gold->csv->path, s);
    g->W = g->H = -INFINITY;
    g->ncorners = 0;
    g->exclude_r = 0.0;
    for (r = 0; r < gold->nrows; r++) {
        const double *v = gold->v + r * VAL_FC_NCOLS;
        xmin = fmin(xmin, v[VAL_FC_X]);
        ymin = fmin(ymin, v[VAL_FC_Y]);
        g->W = fmax(g->W, v[VAL_FC_X]);
        g->H = fmax(g->H, v[VAL_FC_Y]);
    }
    if (!(g->W > 0.0 && g->H > 0.0) || fabs(xmin) > 1e-9 * fmax(g->W, g->H) ||
        fabs(ymin) > 1e-9 * fmax(g->W, g->H))
        return sph_error(SPH_EFORMAT, "%s: the points span [%g, %g] x [%g, %g], not a rectangle [0, W] x [0, H]",
                         gold->csv->path, xmin, g->W, ymin, g->H);
    g->t_end = gold->times[gold->ntimes - 1];
    return SPH_OK;
}

int val_field_slots(const val_field_file *f, size_t k, const val_field_grid *g, int strict, long *slot)
{
    const double tol = 1e-9 * fmax(g->W, g->H), dx = g->W / (g->nx - 1), dy = g->H / (g->ny - 1);
    size_t n = (size_t)g->nx * (size_t)g->ny, r;
    for (r = 0; r < n; r++)
        slot[r] = -1;
    for (r = f->start[k]; r < f->start[k + 1]; r++) {
        const size_t row = f->order[r];
        const double X = f->v[row * VAL_FC_NCOLS + VAL_FC_X], Y = f->v[row * VAL_FC_NCOLS + VAL_FC_Y];
        const double fi = nearbyint(X / dx), fj = nearbyint(Y / dy);
        int on = fi >= 0.0 && fi < g->nx && fj >= 0.0 && fj < g->ny;
        size_t p;
        /* X_i = i W / (nx - 1), Y_j = j H / (ny - 1) */
        on = on && fabs(X - fi * g->W / (g->nx - 1)) <= tol && fabs(Y - fj * g->H / (g->ny - 1)) <= tol;
        if (!on) {
            if (strict)
                return sph_error(SPH_EFORMAT, "%s:%d: point (%.10g, %.10g) is not on the %d x %d grid of [0, %g] x "
                                              "[0, %g]", f->csv->path, f->csv->lines[row], X, Y, g->nx, g->ny, g->W,
                                 g->H);
            continue;
        }
        p = (size_t)fj * (size_t)g->nx + (size_t)fi;
        if (slot[p] >= 0)
            return sph_error(SPH_EFORMAT, "%s:%d: point (%.10g, %.10g) at t = %.10g a second time (line %d)",
                             f->csv->path, f->csv->lines[row], X, Y, f->times[k], f->csv->lines[slot[p]]);
        slot[p] = (long)row;
    }
    return SPH_OK;
}

long val_field_time_index(const val_field_file *f, double t, double tol)
{
    size_t k;
    for (k = 0; k < f->ntimes; k++)
        if (fabs(f->times[k] - t) <= tol)
            return (long)k;
    return -1;
}

/* The run's and the gold's rows at every grid point at gold time k; every one present. */
static int val_field_pair(const val_field_file *run, const val_field_file *gold, const val_field_grid *g, size_t k,
                          long *sg, long *sr)
{
    const size_t n = (size_t)g->nx * (size_t)g->ny;
    long kr = val_field_time_index(run, gold->times[k], 1e-9 * g->t_end);
    size_t p;
    int rc = val_field_slots(gold, k, g, 1, sg);
    for (p = 0; p < n && !rc; p++)
        if (sg[p] < 0)
            rc = sph_error(SPH_EFORMAT, "%s: no point (%.10g, %.10g) at t = %.10g: a gold field file holds every "
                                        "point of its %d x %d grid", gold->csv->path,
                           (double)(p % (size_t)g->nx) * g->W / (g->nx - 1),
                           (double)(p / (size_t)g->nx) * g->H / (g->ny - 1), gold->times[k], g->nx, g->ny);
    if (!rc && kr < 0)
        rc = sph_error(SPH_EFORMAT, "%s: no fields at t = %.10g (the gold %s has them)", run->csv->path,
                       gold->times[k], gold->csv->path);
    if (!rc)
        rc = val_field_slots(run, (size_t)kr, g, 0, sr);
    for (p = 0; p < n && !rc; p++)
        if (sr[p] < 0)
            rc = sph_error(SPH_EFORMAT, "%s: no point (%.10g, %.10g) at t = %.10g (the gold %s has it, line %d)",
                           run->csv->path, gold->v[sg[p] * VAL_FC_NCOLS + VAL_FC_X],
                           gold->v[sg[p] * VAL_FC_NCOLS + VAL_FC_Y], gold->times[k], gold->csv->path,
                           gold->csv->lines[sg[p]]);
    return rc;
}

/* |q|^2 of the difference a - b (b NULL: of a): |u|^2 = ux^2 + uy^2, |v|^2 likewise,
   |sigma|^2 = sxx^2 + syy^2 + szz^2 + 2 sxy^2 */
static void val_field_sq(const double *a, const double *b, double sq[VAL_FQ_N])
{
    double d[VAL_FC_NCOLS];
    int c;
    for (c = VAL_FC_UX; c < VAL_FC_NCOLS; c++)
        d[c] = a[c] - (b ? b[c] : 0.0);
    sq[VAL_FQ_U] = d[VAL_FC_UX] * d[VAL_FC_UX] + d[VAL_FC_UY] * d[VAL_FC_UY];
    sq[VAL_FQ_V] = d[VAL_FC_VX] * d[VAL_FC_VX] + d[VAL_FC_VY] * d[VAL_FC_VY];
    sq[VAL_FQ_SIGMA] = d[VAL_FC_SXX] * d[VAL_FC_SXX] + d[VAL_FC_SYY] * d[VAL_FC_SYY] +
                       d[VAL_FC_SZZ] * d[VAL_FC_SZZ] + 2.0 * d[VAL_FC_SXY] * d[VAL_FC_SXY];
}

static int val_field_slots_alloc(const val_field_grid *g, long **sg, long **sr)
{
    const size_t n = (size_t)g->nx * (size_t)g->ny;
    *sg = malloc(n * sizeof **sg);
    *sr = malloc(n * sizeof **sr);
    if (*sg && *sr)
        return SPH_OK;
    free(*sg);
    free(*sr);
    return sph_error(SPH_ENOMEM, "out of memory (a %d x %d field grid)", g->nx, g->ny);
}

void val_field_grid_corners(val_field_grid *g, const int clamped[4], double r)
{
    /* (0,0): bottom-left, (W,0): bottom-right, (W,H): top-right, (0,H): top-left */
    static const int edge_a[4] = {0, 0, 2, 2}, edge_b[4] = {3, 1, 1, 3};
    const double cx[4] = {0.0, g->W, g->W, 0.0}, cy[4] = {0.0, 0.0, g->H, g->H};
    int k;
    g->ncorners = 0;
    g->exclude_r = r;
    for (k = 0; k < 4 && r > 0.0; k++)
        if (!clamped[edge_a[k]] != !clamped[edge_b[k]]) {
            g->corner[g->ncorners][0] = cx[k];
            g->corner[g->ncorners][1] = cy[k];
            g->ncorners++;
        }
}

int val_field_point_counts(const val_field_grid *g, int i, int j)
{
    const double x = i * g->W / (g->nx - 1), y = j * g->H / (g->ny - 1), tol = 1e-9 * fmax(g->W, g->H);
    int k;
    for (k = 0; k < g->ncorners; k++)
        if (hypot(x - g->corner[k][0], y - g->corner[k][1]) <= g->exclude_r + tol)
            return 0;
    return 1;
}

int val_field_compare(const val_field_file *run, const val_field_file *gold, const val_field_grid *g,
                      val_field_norms *norms)
{
    const double dx = g->W / (g->nx - 1), dy = g->H / (g->ny - 1);
    long *sg, *sr;
    size_t k;
    int rc = val_field_slots_alloc(g, &sg, &sr);
    for (k = 0; k < gold->ntimes && !rc; k++) {
        val_field_norms *nm = &norms[k];
        double e2[VAL_FQ_N] = {0.0}, n2[VAL_FQ_N] = {0.0};
        int i, j, q;
        rc = val_field_pair(run, gold, g, k, sg, sr);
        if (rc)
            break;
        nm->t = gold->times[k];
        for (q = 0; q < VAL_FQ_N; q++)
            nm->e_max[q] = nm->n_max[q] = 0.0;
        for (j = 0; j < g->ny; j++)
            for (i = 0; i < g->nx; i++) {
                const size_t p = (size_t)j * (size_t)g->nx + (size_t)i;
                const double *a = run->v + sr[p] * VAL_FC_NCOLS, *b = gold->v + sg[p] * VAL_FC_NCOLS;
                if (!val_field_point_counts(g, i, j))
                    continue;
                /* trapezoidal weight dX dY c_i c_j, c = 1/2 on an edge index */
                const double w = dx * dy * (i == 0 || i == g->nx - 1 ? 0.5 : 1.0) *
                                 (j == 0 || j == g->ny - 1 ? 0.5 : 1.0);
                double se[VAL_FQ_N], sn[VAL_FQ_N];
                val_field_sq(a, b, se);
                val_field_sq(b, NULL, sn);
                for (q = 0; q < VAL_FQ_N; q++) {
                    e2[q] += w * se[q];
                    n2[q] += w * sn[q];
                    nm->e_max[q] = fmax(nm->e_max[q], sqrt(se[q]));
                    nm->n_max[q] = fmax(nm->n_max[q], sqrt(sn[q]));
                }
            }
        for (q = 0; q < VAL_FQ_N; q++) {
            nm->e_l2[q] = sqrt(e2[q]);
            nm->n_l2[q] = sqrt(n2[q]);
        }
    }
    free(sg);
    free(sr);
    return rc;
}

int val_field_errors_at(const val_field_file *run, const val_field_file *gold, const val_field_grid *g, size_t k,
                        double *err[VAL_FQ_N])
{
    const size_t n = (size_t)g->nx * (size_t)g->ny;
    long *sg, *sr;
    size_t p;
    int q, rc = val_field_slots_alloc(g, &sg, &sr);
    if (!rc)
        rc = val_field_pair(run, gold, g, k, sg, sr);
    for (p = 0; p < n && !rc; p++) {
        double se[VAL_FQ_N];
        val_field_sq(run->v + sr[p] * VAL_FC_NCOLS, gold->v + sg[p] * VAL_FC_NCOLS, se);
        for (q = 0; q < VAL_FQ_N; q++)
            err[q][p] = sqrt(se[q]);
    }
    free(sg);
    free(sr);
    return rc;
}

void val_field_summary(const val_field_norms *norms, size_t ntimes, double tmax, double tol, val_field_errors *e)
{
    double em[2][VAL_FQ_N] = {{0.0}}, nm[2][VAL_FQ_N] = {{0.0}};
    size_t k;
    int q;
    e->ntimes = 0;
    for (k = 0; k < ntimes; k++) {
        if (norms[k].t > tmax + tol)
            continue;
        e->ntimes++;
        for (q = 0; q < VAL_FQ_N; q++) {
            em[0][q] = fmax(em[0][q], norms[k].e_l2[q]);
            nm[0][q] = fmax(nm[0][q], norms[k].n_l2[q]);
            em[1][q] = fmax(em[1][q], norms[k].e_max[q]);
            nm[1][q] = fmax(nm[1][q], norms[k].n_max[q]);
        }
    }
    /* max_t e / max_t n; NaN when the gold is zero over the window */
    for (q = 0; q < VAL_FQ_N; q++) {
        e->l2[q] = nm[0][q] > 0.0 ? em[0][q] / nm[0][q] : NAN;
        e->max[q] = nm[1][q] > 0.0 ? em[1][q] / nm[1][q] : NAN;
    }
}

int val_field_path(const char *csv, char *dst, size_t cap)
{
    size_t n = strlen(csv);
    if (n >= 4 && !strcmp(csv + n - 4, ".csv"))
        n -= 4;
    return snprintf(dst, cap, "%.*s.fields.csv", (int)n, csv) < (int)cap ? 0 : -1;
}
