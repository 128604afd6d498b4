#include "sph_lattice.h"

#include <math.h>
#include <stdlib.h>

void sph_lattice_free(sph_lattice *l)
{
  if (!l)
    return;
  free(l->X);
  free(l->V);
  free(l->fixed);
  free(l->I);
  free(l);
}

sph_lattice *sph_lattice_alloc(double W, double H, int nx, int ny, const int clamped[4], int layers)
{
  sph_lattice *l = calloc(1, sizeof *l);
  if (!l)
    return NULL;
  const int cb = clamped[0], cr = clamped[1], ct = clamped[2], cl = clamped[3];
  /* the extended grid i in [i0, i1], j in [j0, j1]; body i in [0, nx-1], j in [0, ny-1] */
  const int i0 = cl ? -layers : 0, i1 = nx - 1 + (cr ? layers : 0);
  const int j0 = cb ? -layers : 0, j1 = ny - 1 + (ct ? layers : 0);
  int n = 0;
  for (int j = j0; j <= j1; j++)
    for (int i = i0; i <= i1; i++) {
      const int inx = i >= 0 && i < nx, iny = j >= 0 && j < ny;
      /* a layer particle lies outside a clamped edge and within the band of that edge */
      const int keep = (inx && iny) || (inx && ((j < 0 && cb) || (j >= ny && ct))) ||
                       (iny && ((i < 0 && cl) || (i >= nx && cr))) || (!inx && !iny);
      n += keep;
    }
  l->n = n;
  l->n_body = nx * ny;
  l->nx = nx;
  l->ny = ny;
  l->dx = W / (nx - 1);
  l->X = malloc(2 * (size_t)n * sizeof *l->X);
  l->V = malloc((size_t)n * sizeof *l->V);
  l->fixed = malloc((size_t)n);
  l->I = malloc(2 * (size_t)n * sizeof *l->I);
  if (!l->X || !l->V || !l->fixed || !l->I) {
    sph_lattice_free(l);
    return NULL;
  }
  const double dx = l->dx, dy = H / (ny - 1);
  l->dy = dy;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      const int a = j * nx + i;
      l->X[2 * a] = i == nx - 1 ? W : i * dx;
      l->X[2 * a + 1] = j == ny - 1 ? H : j * dy;
      l->I[2 * a] = i;
      l->I[2 * a + 1] = j;
      /* trapezoid weights: interior dx^2, edge dx^2/2, corner dx^2/4 */
      l->V[a] = dx * dy * ((i == 0 || i == nx - 1) ? 0.5 : 1.0) * ((j == 0 || j == ny - 1) ? 0.5 : 1.0);
      l->fixed[a] = (cb && j == 0) || (ct && j == ny - 1) || (cl && i == 0) || (cr && i == nx - 1);
    }
  int a = l->n_body;
  for (int j = j0; j <= j1; j++)
    for (int i = i0; i <= i1; i++) {
      const int inx = i >= 0 && i < nx, iny = j >= 0 && j < ny;
      if (inx && iny)
        continue;
      /* corner blocks beyond two clamped edges belong to both supports */
      const int keep = (inx && ((j < 0 && cb) || (j >= ny && ct))) || (iny && ((i < 0 && cl) || (i >= nx && cr))) ||
                       (!inx && !iny);
      if (!keep)
        continue;
      l->X[2 * a] = i * dx;
      l->X[2 * a + 1] = j * dy;
      l->I[2 * a] = i;
      l->I[2 * a + 1] = j;
      l->V[a] = dx * dy;
      l->fixed[a] = 1;
      a++;
    }
  return l;
}

int sph_lattice_find(const sph_lattice *l, const double p[2])
{
  const int i = (int)lround(p[0] / l->dx), j = (int)lround(p[1] / l->dx);
  if (i < 0 || i >= l->nx || j < 0 || j >= l->ny)
    return -1;
  const int a = j * l->nx + i;
  if (fabs(l->X[2 * a] - p[0]) > 1e-9 * l->dx || fabs(l->X[2 * a + 1] - p[1]) > 1e-9 * l->dx)
    return -1;
  return a;
}
