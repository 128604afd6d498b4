/* sph_move_jump: how much one move of the reference changes the internal force. Runs a case in the
 * updated form without moves to time T, then moves the reference to the configuration there (as
 * [sph] update_stretch would) and prints the change of the acceleration (internal and hourglass
 * forces over the mass; external loads left out), in all and outside [fields] corner_radius of the
 * corners where a clamped edge meets a free one. A diagnostic: prints figures, asserts nothing. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_case.h"
#include "sph_error.h"
#include "sph_material.h"
#include "sph_model.h"
#include "sph_rk3.h"
#include "sph_run.h"

/* the distance of X to the nearest corner where a clamped edge meets a free one (HUGE_VAL: none) */
static double corner_distance(const sph_case *c, double X, double Y)
{
  const double cx[4] = {0, c->W, c->W, 0}, cy[4] = {0, 0, c->H, c->H};
  double d = HUGE_VAL;
  for (int k = 0; k < 4; k++) { /* corner k joins edge k (bottom, right, top, left) and edge k - 1 */
    const int e1 = k, e0 = (k + 3) % 4;
    if (c->clamped[e0] != c->clamped[e1])
      d = fmin(d, hypot(X - cx[k], Y - cy[k]));
  }
  return d;
}

static int move_jump(const sph_case *c, int n, double T)
{
  int nx, ny, rc = sph_case_grid(c, n, &nx, &ny);
  sph_physics p;
  if (!rc)
    rc = sph_run_physics(c, &p);
  if (rc)
    return rc;
  p.form = &sph_form_updated;
  p.update_stretch = HUGE_VAL; /* no move while running to T */
  sph_model *m = sph_model_alloc(&p, nx, ny);
  if (!m)
    return SPH_ENOMEM;
  const size_t ns = sph_model_state_size(m);
  double *y = calloc(ns, sizeof *y), *a0 = calloc(ns, sizeof *a0), *a1 = calloc(ns, sizeof *a1);
  sph_rk3_workspace *w = sph_rk3_alloc(ns);
  rc = (!y || !a0 || !a1 || !w) ? sph_error(SPH_ENOMEM, "out of memory") : sph_run_initial_state(c, m, NULL, y);
  const double dt = c->cfl * m->h / sph_material_wave_speed(&p.mat, c->rho0);
  const long steps = lround(T / dt);
  for (long k = 0; k < steps && !rc; k++)
    rc = sph_rk3_step(w, sph_model_rhs, NULL, m, k * dt, dt, y);
  double dD;
  if (!rc)
    rc = sph_model_rhs(0, y, a0, m);
  if (!rc) {
    m->p.update_stretch = 0.0; /* the next step's check moves the reference */
    rc = sph_model_update_state(m, y, dt, &dD);
  }
  if (!rc)
    rc = sph_model_rhs(0, y, a1, m);
  if (!rc) {
    const int nb = m->nb;
    double s0 = 0, s1 = 0, o0 = 0, o1 = 0, dmax = 0;
    int amax = 0;
    for (int a = 0; a < nb; a++) {
      const double *A = a0 + 2 * nb + 2 * a, *B = a1 + 2 * nb + 2 * a;
      const double q0 = A[0] * A[0] + A[1] * A[1], q1 = (B[0] - A[0]) * (B[0] - A[0]) + (B[1] - A[1]) * (B[1] - A[1]);
      s0 += q0, s1 += q1;
      if (corner_distance(c, m->lat->X[2 * a], m->lat->X[2 * a + 1]) > c->fields_corner_radius)
        o0 += q0, o1 += q1;
      if (q1 > dmax)
        dmax = q1, amax = a;
    }
    printf("%s %d particles, move at t = %.6g (step %ld), %ld move: rms |a| %.4e, rms |a_after - a_before| %.4e "
           "(%.3g %%), max %.4e at particle %d (%g, %g); outside r = %g of the clamped-free corners %.3g %%\n",
           c->name, nb, steps * dt, steps, m->timers.reference_updates, sqrt(s0 / nb), sqrt(s1 / nb),
           100 * sqrt(s1 / s0), sqrt(dmax), amax, m->lat->X[2 * amax], m->lat->X[2 * amax + 1],
           c->fields_corner_radius, o0 > 0 ? 100 * sqrt(o1 / o0) : 0.0);
  }
  sph_rk3_free(w);
  free(y);
  free(a0);
  free(a1);
  sph_model_free(m);
  return rc;
}

int main(int argc, char **argv)
{
  if (argc < 4 || argv[1][0] == '-') {
    fprintf(stderr, "usage: sph_move_jump CASE.ini PARTICLES TIME [--set section.key=value ...]\n");
    return 1;
  }
  char *end;
  errno = 0;
  const long n = strtol(argv[2], &end, 10);
  if (end == argv[2] || *end || errno || n < 4 || n > 100000000) {
    fprintf(stderr, "sph_move_jump: PARTICLES '%s': expected a whole number in [4, 1e8]\n", argv[2]);
    return 1;
  }
  errno = 0;
  const double T = strtod(argv[3], &end);
  if (end == argv[3] || *end || errno || !isfinite(T) || T < 0) {
    fprintf(stderr, "sph_move_jump: TIME '%s': expected a finite number >= 0\n", argv[3]);
    return 1;
  }
  char *set[32];
  int nset = 0;
  for (int i = 4; i < argc; i++) {
    if (strcmp(argv[i], "--set") || i + 1 >= argc || nset == 32) {
      fprintf(stderr, "sph_move_jump: unexpected argument '%s'\n", argv[i]);
      return 1;
    }
    set[nset++] = argv[++i];
  }
  sph_case c;
  int rc = sph_case_load(&c, argv[1], nset, set);
  if (!rc && T > c.t_end)
    rc = sph_error(SPH_EINVAL, "TIME %g: beyond the case's [time] end = %g", T, c.t_end);
  if (!rc)
    rc = move_jump(&c, (int)n, T);
  if (rc) {
    fprintf(stderr, "sph_move_jump: error: %s\n", sph_error_message());
    return rc == SPH_EINVAL ? 1 : 2;
  }
  return 0;
}
