#include "sph_output.h"
#include "sph_exact.h"

#include <errno.h>
#include <gsl/gsl_version.h>
#include <stdlib.h>
#include <string.h>

#include "sph_error.h"
#include "sph_file.h"
#include "sph_version.h"

void sph_output_versions(FILE *f)
{
  fprintf(f, "# code_version: %s\n", SPH_CODE_VERSION);
#ifdef __VERSION__
  fprintf(f, "# compiler: gcc-compatible %s\n", __VERSION__);
#endif
#if defined(__AVX2__) && !defined(__FMA__)
  fprintf(f, "# instruction_set: x86-64-v3 (AVX2), no FMA\n");
#elif defined(__AVX2__)
  fprintf(f, "# instruction_set: x86-64-v3 (AVX2) with FMA\n");
#elif defined(__SSE4_2__)
  fprintf(f, "# instruction_set: x86-64-v2 (SSE4.2)\n");
#else
  fprintf(f, "# instruction_set: baseline\n");
#endif
  fprintf(f, "# gsl: %s\n# freefem: %s\n# gmsh: %s\n", GSL_VERSION, SPH_FREEFEM_VERSION, SPH_GMSH_VERSION);
}

/* Legacy VTK polydata with u, v, F, sigma, J per body particle (ParaView reads it). */
int sph_output_vtk(const char *prefix, int k, const sph_model *m, const double *y, double t)
{
  char path[4096];
  snprintf(path, sizeof path, "%s_%04d.vtk", prefix, k);
  FILE *f = sph_file_open(path);
  if (!f)
    return SPH_EIO;
  const int nb = m->nb;
  const double *X = m->lat->X, *u = y, *v = y + 2 * nb;
  fprintf(f, "# vtk DataFile Version 3.0\nsphsolid %s t=%.17g\nASCII\nDATASET POLYDATA\nPOINTS %d double\n",
          SPH_CODE_VERSION, t, nb);
  for (int a = 0; a < nb; a++)
    fprintf(f, "%.17g %.17g 0\n", X[2 * a] + u[2 * a], X[2 * a + 1] + u[2 * a + 1]);
  fprintf(f, "VERTICES %d %d\n", nb, 2 * nb);
  for (int a = 0; a < nb; a++)
    fprintf(f, "1 %d\n", a);
  fprintf(f, "POINT_DATA %d\nVECTORS u double\n", nb);
  for (int a = 0; a < nb; a++)
    fprintf(f, "%.17g %.17g 0\n", u[2 * a], u[2 * a + 1]);
  fprintf(f, "VECTORS v double\n");
  for (int a = 0; a < nb; a++)
    fprintf(f, "%.17g %.17g 0\n", v[2 * a], v[2 * a + 1]);
  fprintf(f, "TENSORS F double\n");
  for (int a = 0; a < nb; a++) {
    const double *F = m->F + 4 * a;
    fprintf(f, "%.17g %.17g 0\n%.17g %.17g 0\n0 0 1\n", F[0], F[1], F[2], F[3]);
  }
  fprintf(f, "TENSORS sigma double\n");
  for (int a = 0; a < nb; a++) {
    double s[4];
    sph_model_cauchy(m, a, s);
    fprintf(f, "%.17g %.17g 0\n%.17g %.17g 0\n0 0 %.17g\n", s[0], s[2], s[2], s[1], s[3]);
  }
  fprintf(f, "SCALARS J double 1\nLOOKUP_TABLE default\n");
  for (int a = 0; a < nb; a++) {
    const double *F = m->F + 4 * a;
    fprintf(f, "%.17g\n", F[0] * F[3] - F[1] * F[2]);
  }
  fprintf(f, "SCALARS hg double 1\nLOOKUP_TABLE default\n");
  for (int a = 0; a < nb; a++)
    fprintf(f, "%.17g\n", sph_model_hg_residual(m, u, a));
  return sph_file_commit(f, path, 1);
}

void sph_output_head(FILE *f, const char *title, const char *method, const char *cmdline, const sph_case *c)
{
  fprintf(f, "# %s\n# method: %s\n", title, method);
  sph_output_versions(f);
  fprintf(f, "# command: %s\n", cmdline ? cmdline : "");
  sph_case_print(c, f);
}

int sph_output_series(const char *path, const sph_case *c, const sph_series *s, const char *cmdline)
{
  FILE *f = sph_file_open(path);
  if (!f)
    return SPH_EIO;
  sph_output_head(f, "sphsolid time series (SPEC section 8)", "sph", cmdline, c);
  fprintf(f, "# particles: %d\n# nx: %d\n# ny: %d\n# dx: %.17g\n", s->nx * s->ny, s->nx, s->ny, c->W / (s->nx - 1));
  fprintf(f, "# probe_u: %s\n# probe_s: %s\n", s->probe_u, s->probe_s);
  fprintf(f, "# dt: %.17g\n# dt_min: %.17g\n# dt_max: %.17g\n# steps: %ld\n", s->dt_nominal, s->dt_min, s->dt_max,
          s->steps);
  fprintf(f, "# threads: %d\n# wall_time_s: %.3f\n# neighbour_rebuilds: %ld\n# reference_updates: %ld\n", s->threads,
          s->wall, s->rebuilds, s->reference_updates);
  if (s->ncol == SPH_NCOL)
    fprintf(f, "# exact: 1\n# load: body force V_a b(X_a, t) and the traction P(F*) N as nodal forces ([sph] traction)\n");
  for (int j = 0; j < s->ncol; j++)
    fprintf(f, "%s%s", j ? "," : "", sph_col_names[j]);
  fputc('\n', f);
  for (int i = 0; i < s->nrows; i++)
    for (int j = 0; j < s->ncol; j++)
      fprintf(f, "%.16e%c", s->rows[(size_t)i * SPH_NCOL + j], j + 1 < s->ncol ? ',' : '\n');
  return sph_file_commit(f, path, 1);
}

int sph_output_exact(const char *path, const sph_case *c, const double *rows, int nrows, const double jrange[2], int nq,
                     const char *cmdline)
{
  FILE *f = sph_file_open(path);
  if (!f)
    return SPH_EIO;
  sph_output_head(f, "sphsolid exact solution of a manufactured case (SPEC section 8 columns)", "exact", cmdline, c);
  fprintf(f, "# probe_u: u*(%.17g, %.17g)\n# probe_s: sigma(F*(%.17g, %.17g))\n", c->probe_u[0], c->probe_u[1],
          c->probe_s[0], c->probe_s[1]);
  fprintf(f, "# energy_quadrature: Gauss-Legendre %d x %d (GSL glfixed)\n# J_min: %.17g\n# J_max: %.17g\n", nq, nq,
          jrange[0], jrange[1]);
  fprintf(f, "# est_err_u: 0\n# est_err_sigma: 0\n# est_err_u_window: 0\n# est_err_sigma_window: 0\n");
  fprintf(f, "t,ux,uy,sxx,syy,sxy,szz,K,U,D,Whg,E,Wext\n");
  for (int i = 0; i < nrows; i++) {
    const double *r = rows + (size_t)i * SPH_EXACT_NCOL;
    fprintf(f, "%.16e,%.16e,%.16e,%.16e,%.16e,%.16e,%.16e,%.16e,%.16e,0,0,%.16e,%.16e\n", r[0], r[1], r[2], r[3], r[4],
            r[5], r[6], r[7], r[8], r[9], r[10]);
  }
  return sph_file_commit(f, path, 1);
}
