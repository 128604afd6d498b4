#include "sph_fields.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_error.h"
#include "sph_file.h"
#include "sph_output.h"

struct sph_fields {
  const sph_case *c;
  const char *cmdline;
  char *path;
  FILE *f;  /* PATH.tmp, open from output time 0 on */
  int *idx; /* the sample particles, nx ny */
};

/* grid point i of n over [0, L] */
static double grid_point(int i, int n, double L) { return i * L / (n - 1); }

/* the refusal of a grid the lattice lnx x lny does not contain; (X, Y) a grid point that is no particle */
static int not_contained(const sph_case *c, int lnx, int lny, double X, double Y)
{
  char where[SPH_CASE_STR + 64];
  return sph_error(SPH_EINVAL, "the particle lattice %dx%d of %ld particles does not contain the field grid %d x %d "
                   "of [fields] (%s): no particle at grid point (%.10g, %.10g)", lnx, lny, (long)lnx * lny,
                   c->fields_nx, c->fields_ny, sph_case_where(c, "fields", "nx", where, sizeof where), X, Y);
}

int sph_fields_select(const sph_case *c, const sph_lattice *l, int *idx)
{
  const int nx = c->fields_nx, ny = c->fields_ny;
  const double tol = 1e-9 * fmax(c->W, c->H);
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      const double X = grid_point(i, nx, c->W), Y = grid_point(j, ny, c->H);
      const long li = lround(X / l->dx), lj = lround(Y / l->dy);
      const long a = lj * l->nx + li;
      if (li < 0 || li >= l->nx || lj < 0 || lj >= l->ny || fabs(l->X[2 * a] - X) > tol ||
          fabs(l->X[2 * a + 1] - Y) > tol)
        return not_contained(c, l->nx, l->ny, X, Y);
      idx[i + j * nx] = (int)a;
    }
  return SPH_OK;
}

int sph_fields_alloc(const sph_case *c, int nx, int ny, const char *path, const char *cmdline, sph_fields **out)
{
  *out = NULL;
  if (!c->fields_nx)
    return sph_error(SPH_EINVAL, "%s: a field file needs a [fields] grid (nx, ny >= 2) in the case", c->path);
  if (c->fields_nx > nx || c->fields_ny > ny) { /* more points than particles in a row or column */
    const int i = c->fields_nx > nx, j = !i;
    return not_contained(c, nx, ny, grid_point(i, c->fields_nx, c->W), grid_point(j, c->fields_ny, c->H));
  }
  sph_fields *f = calloc(1, sizeof *f);
  if (f) {
    f->idx = malloc((size_t)c->fields_nx * c->fields_ny * sizeof *f->idx);
    f->path = malloc(strlen(path) + 1);
  }
  if (!f || !f->idx || !f->path) {
    sph_fields_close(f, 0);
    return sph_error(SPH_ENOMEM, "out of memory");
  }
  strcpy(f->path, path);
  f->c = c;
  f->cmdline = cmdline;
  *out = f;
  return SPH_OK;
}

/* the metadata (as the time series has; the case's lines give [fields]) and the header row */
static void fields_head(const sph_fields *w, const sph_lattice *l)
{
  const sph_case *c = w->c;
  FILE *f = w->f;
  sph_output_head(f, "sphsolid particle fields at the [fields] grid (SPEC section 7, field errors)", "sph",
                  w->cmdline, c);
  fprintf(f, "# particles: %d\n# nx: %d\n# ny: %d\n# dx: %.17g\n", l->n_body, l->nx, l->ny, l->dx);
  fprintf(f, "# fields_points: the body particles at the grid points (reference positions within 1e-9 max(W, H)); "
             "u = x - X, v, the particle's Cauchy stress\n%s\n", SPH_FIELDS_HEADER);
}

int sph_fields_snapshot(void *ctx, int k, const sph_model *m, const double *y, double t)
{
  sph_fields *w = ctx;
  const sph_case *c = w->c;
  const int nx = c->fields_nx, ny = c->fields_ny;
  if (k == 0) {
    int rc = sph_fields_select(c, m->lat, w->idx);
    if (rc)
      return rc;
    if (!(w->f = sph_file_open(w->path)))
      return SPH_EIO;
    fields_head(w, m->lat);
  }
  if (!w->f)
    return sph_error(SPH_EFAIL, "%s: the field file was not opened at output time 0", w->path);
  if (k % c->fields_every)
    return SPH_OK;
  const double *u = y, *v = y + 2 * m->nb;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      const int a = w->idx[i + j * nx];
      double s[4];
      sph_model_cauchy(m, a, s);
      fprintf(w->f, "%.10g,%.10g,%.10g,%.10e,%.10e,%.10e,%.10e,%.10e,%.10e,%.10e,%.10e\n", t,
              grid_point(i, nx, c->W), grid_point(j, ny, c->H), u[2 * a], u[2 * a + 1], v[2 * a], v[2 * a + 1],
              s[0], s[1], s[2], s[3]);
    }
  return ferror(w->f) ? sph_error(SPH_EIO, "%s.tmp: write error at t = %g", w->path, t) : SPH_OK;
}

int sph_fields_close(sph_fields *f, int ok)
{
  if (!f)
    return SPH_OK;
  int rc = SPH_OK;
  if (f->f)
    rc = sph_file_commit(f->f, f->path, ok);
  else if (ok)
    rc = sph_error(SPH_EFAIL, "%s: no output time reached the field file", f->path);
  free(f->idx);
  free(f->path);
  free(f);
  return rc;
}
