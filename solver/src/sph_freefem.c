#include "sph_freefem.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "sph_error.h"
#include "sph_exact.h"

/* Rewrites a libmatheval expression for FreeFEM: integer literals become reals (1/2 is 0 there). */
static int write_ff_expr(FILE *f, const char *text)
{
  char *ff = sph_exact_ff_expr(text);
  if (!ff)
    return SPH_EINVAL;
  fputs(ff, f);
  free(ff);
  return SPH_OK;
}

int sph_case_write_freefem(const sph_case *c, void *file)
{
  FILE *f = file;
  fprintf(f, "string caseName = \"%s\";\n", c->name);
  fprintf(f, "real caseW = %.17g, caseH = %.17g;\n", c->W, c->H);
  fprintf(f, "int clampBottom = %d, clampRight = %d, clampTop = %d, clampLeft = %d;\n", c->clamped[SPH_EDGE_BOTTOM],
          c->clamped[SPH_EDGE_RIGHT], c->clamped[SPH_EDGE_TOP], c->clamped[SPH_EDGE_LEFT]);
  fprintf(f, "int materialMaxwell = %d;\n", c->model == SPH_MODEL_MAXWELL);
  fprintf(f, "real rho0 = %.17g, mu = %.17g, kappa = %.17g, eta = %.17g;   // eta = 0: no viscosity\n", c->rho0,
          c->mu, c->k, isinf(c->eta) ? 0.0 : c->eta);
  fprintf(f, "real tEnd = %.17g, dtOut = %.17g;\n", c->t_end, c->dt_out);
  fprintf(f, "real probeUX = %.17g, probeUY = %.17g, probeSX = %.17g, probeSY = %.17g;\n", c->probe_u[0],
          c->probe_u[1], c->probe_s[0], c->probe_s[1]);
  const char *names[4] = {"initUx", "initUy", "initVx", "initVy"};
  const char *exprs[4] = {c->ux, c->uy, c->vx, c->vy};
  sph_exact *e = c->exact_modes ? sph_exact_alloc(c) : NULL; /* the manufactured solution, if any */
  char *text = c->exact_modes && !e ? NULL : sph_exact_freefem(e);
  sph_exact_free(e);
  if (!text)
    return sph_error(SPH_EINVAL, "%s: %s", c->path, sph_error_message());
  fputs(text, f);
  free(text);
  if (c->exact_modes) /* u(0), v(0) from u* */
    fprintf(f, "macro initUx(X, Y) (exUx(X, Y, 0.)) //\nmacro initUy(X, Y) (exUy(X, Y, 0.)) //\n"
               "macro initVx(X, Y) (exVx(X, Y, 0.)) //\nmacro initVy(X, Y) (exVy(X, Y, 0.)) //\n");
  for (int i = 0; i < 4 && !c->exact_modes; i++) {
    fprintf(f, "macro %s(X, Y) ", names[i]);
    int rc = write_ff_expr(f, exprs[i]);
    if (rc)
      return rc;
    fprintf(f, " //\n");
  }
  fprintf(f, "int fieldNX = %d;  int fieldNY = %d;  int fieldEvery = %d;   // [fields]; 0 x 0: no field file\n",
          c->fields_nx, c->fields_ny, c->fields_every);
  fprintf(f, "int femSteps = %d;  string femScheme = \"%s\";  real newtonTol = %.17g;  int newtonMax = %d;\n",
          c->steps, c->scheme, c->newton_tol, c->newton_max);
  fprintf(f, "string femSolver = \"%s\";  string femTangent = \"%s\";\n", c->fem_linear_solver, c->fem_tangent);
  return ferror(f) ? sph_error(SPH_EIO, "write error in the FreeFEM include") : SPH_OK;
}
