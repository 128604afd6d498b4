#include "sph_cells.h"

#include <math.h>
#include <stdlib.h>

struct sph_cells {
  size_t n;
  const double *x;
  double R, x0, y0;
  int nx, ny;
  int *start; /* nx*ny + 1 */
  int *item;  /* point indices sorted by cell */
};

static int cell_of(const sph_cells *c, double v, double v0, int nmax)
{
  int i = (int)floor((v - v0) / c->R);
  return i < 0 ? 0 : i >= nmax ? nmax - 1 : i;
}

sph_cells *sph_cells_alloc(size_t n, const double *x, double R)
{
  sph_cells *c = calloc(1, sizeof *c);
  if (!c)
    return NULL;
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (size_t i = 0; i < n; i++) {
    xmin = fmin(xmin, x[2 * i]);
    xmax = fmax(xmax, x[2 * i]);
    ymin = fmin(ymin, x[2 * i + 1]);
    ymax = fmax(ymax, x[2 * i + 1]);
  }
  c->n = n;
  c->x = x;
  c->R = R;
  c->x0 = xmin;
  c->y0 = ymin;
  c->nx = (int)((xmax - xmin) / R) + 1;
  c->ny = (int)((ymax - ymin) / R) + 1;
  const size_t nc = (size_t)c->nx * (size_t)c->ny;
  c->start = calloc(nc + 1, sizeof *c->start);
  c->item = malloc((n ? n : 1) * sizeof *c->item);
  if (!c->start || !c->item) {
    sph_cells_free(c);
    return NULL;
  }
  for (size_t i = 0; i < n; i++)
    c->start[cell_of(c, x[2 * i + 1], ymin, c->ny) * c->nx + cell_of(c, x[2 * i], xmin, c->nx) + 1]++;
  for (size_t k = 0; k < nc; k++)
    c->start[k + 1] += c->start[k];
  int *fill = malloc(nc * sizeof *fill);
  if (!fill) {
    sph_cells_free(c);
    return NULL;
  }
  for (size_t k = 0; k < nc; k++)
    fill[k] = c->start[k];
  for (size_t i = 0; i < n; i++)
    c->item[fill[cell_of(c, x[2 * i + 1], ymin, c->ny) * c->nx + cell_of(c, x[2 * i], xmin, c->nx)]++] = (int)i;
  free(fill);
  return c;
}

void sph_cells_free(sph_cells *c)
{
  if (!c)
    return;
  free(c->start);
  free(c->item);
  free(c);
}

size_t sph_cells_query(const sph_cells *c, const double p[2], size_t max, int *out)
{
  return sph_cells_query_within(c, p, c->R, max, out);
}

size_t sph_cells_query_within(const sph_cells *c, const double p[2], double r, size_t max, int *out)
{
  const int ci = cell_of(c, p[0], c->x0, c->nx), cj = cell_of(c, p[1], c->y0, c->ny);
  size_t cnt = 0;
  for (int j = cj - 1; j <= cj + 1; j++) {
    if (j < 0 || j >= c->ny)
      continue;
    for (int i = ci - 1; i <= ci + 1; i++) {
      if (i < 0 || i >= c->nx)
        continue;
      const int k = j * c->nx + i;
      for (int s = c->start[k]; s < c->start[k + 1]; s++) {
        const int q = c->item[s];
        const double dx = c->x[2 * q] - p[0], dy = c->x[2 * q + 1] - p[1];
        if (dx * dx + dy * dy < r * r) {
          if (cnt < max)
            out[cnt] = q;
          cnt++;
        }
      }
    }
  }
  return cnt;
}
