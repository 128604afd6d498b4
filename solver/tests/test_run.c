/* Short runs of the swing configuration: energy bookkeeping, RK3 order, hourglass control. */
#include "test_util.h"

#include <math.h>
#include <stdlib.h>

#include "sph_kernel.h"
#include "sph_model.h"
#include "sph_rk3.h"
#include "sph_run.h"

static double col(const sph_series *s, int row, int c) { return s->rows[(size_t)row * SPH_NCOL + c]; }

static void run(const char *const *set, int nx, sph_series *s)
{
  sph_case c;
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  const sph_run_opts o = {0};
  if (sph_run(&c, nx, nx, &o, s))
    fail_msg("run failed: %s", sph_error_message());
  for (int i = 0; i < s->nrows; i++)
    for (int j = 0; j < SPH_NCOL; j++)
      assert_true(isfinite(col(s, i, j)));
}

static void test_swing_energy(void **state)
{
  (void)state;
  sph_series s;
  /* without stabilisation the semi-discrete system conserves K + U exactly; RK3 at CFL 0.2 over
   * 3300 steps leaves a drift of O(dt^3 T) ~ 1e-6 (measured 1.1e-6): bound 1e-5 */
  const char *off[] = {"sph.hourglass=off", NULL};
  run(off, 21, &s);
  const double E0 = col(&s, 0, SPH_E);
  double drift = 0;
  for (int i = 0; i < s.nrows; i++)
    drift = fmax(drift, fabs(col(&s, i, SPH_E) - E0) / E0);
  print_message("swing 441, hourglass off: max |E - E0| / E0 = %.3e\n", drift);
  assert_true(drift <= 1e-5);
  assert_int_equal(s.nrows, 101);
  assert_true(col(&s, 100, SPH_T) == 5.0);
  sph_series_free(&s);
  /* with the Ganzenmueller force W_hg is integrated with the state: E + W_hg closes to the same
   * integrator error, while K + U alone moves by the force's work */
  const char *on[] = {"sph.hourglass=force", NULL};
  run(on, 21, &s);
  double bal = 0, kud = 0, wmin = 0, wmax = 0;
  for (int i = 0; i < s.nrows; i++) {
    bal = fmax(bal, fabs(col(&s, i, SPH_E) + col(&s, i, SPH_WHG) - E0) / E0);
    kud = fmax(kud, fabs(col(&s, i, SPH_E) - E0) / E0);
    wmin = fmin(wmin, col(&s, i, SPH_WHG) / E0);
    wmax = fmax(wmax, col(&s, i, SPH_WHG) / E0);
  }
  print_message("swing 441, force: balance %.3e, K+U drift %.3e, W_hg(T)/E0 = %.3e, range [%.3e, %.3e]\n", bal, kud,
                col(&s, 100, SPH_WHG) / E0, wmin, wmax);
  assert_true(bal <= 1e-5);
  assert_true(kud > 10 * bal); /* the balance really uses W_hg */
  sph_series_free(&s);
  /* the penalty is derived from a potential counted in U: K + U itself is conserved */
  const char *pen[] = {"sph.hourglass=penalty", NULL};
  run(pen, 21, &s);
  double dp = 0;
  for (int i = 0; i < s.nrows; i++)
    dp = fmax(dp, fabs(col(&s, i, SPH_E) - E0) / E0);
  print_message("swing 441, penalty: max |E - E0| / E0 = %.3e\n", dp);
  assert_true(dp <= 1e-5);
  assert_true(col(&s, 100, SPH_WHG) == 0.0);
  sph_series_free(&s);
}

static void test_kernel_functions_energy(void **state)
{
  (void)state;
  /* every other kernel function in the default configuration (Ganzenmueller force): E + W_hg closes
   * to the integrator's error as with the cubic spline above, O(dt^3 T) ~ 1e-6: bound 1e-5 */
  for (int k = 1; sph_kernel_types[k]; k++) {
    char kf[64];
    snprintf(kf, sizeof kf, "sph.kernel_function=%s", sph_kernel_types[k]->name);
    const char *set[] = {"sph.hourglass=force", kf, NULL};
    sph_series s;
    run(set, 21, &s);
    const double E0 = col(&s, 0, SPH_E);
    double bal = 0, kud = 0;
    for (int i = 0; i < s.nrows; i++) {
      bal = fmax(bal, fabs(col(&s, i, SPH_E) + col(&s, i, SPH_WHG) - E0) / E0);
      kud = fmax(kud, fabs(col(&s, i, SPH_E) - E0) / E0);
    }
    print_message("swing 441, %s, force: balance %.3e, K+U drift %.3e\n", sph_kernel_types[k]->name, bal, kud);
    assert_true(bal <= 1e-5);
    assert_true(kud > 10 * bal);
    assert_true(col(&s, s.nrows - 1, SPH_T) == 5.0);
    sph_series_free(&s);
  }
}

static void test_rk3_order(void **state)
{
  (void)state;
  /* fixed steps dt, dt/2, dt/4: differences of successive solutions fall by 2^3 = 8 for a
   * third-order method (accepted 6.5..9.5; the probes are smooth functions of the state) */
  const char *dts[] = {"time.dt=0.002", "time.dt=0.001", "time.dt=0.0005"};
  sph_series s[3];
  for (int k = 0; k < 3; k++) {
    const char *set[] = {dts[k], "time.end=0.2", "time.output=0.1", NULL};
    run(set, 21, &s[k]);
  }
  /* the corner displacement and the centre stress as vectors, at both output times */
  const int groups[2][4] = {{SPH_UX, SPH_UY, -1, -1}, {SPH_SXX, SPH_SYY, SPH_SXY, SPH_SZZ}};
  for (int g = 0; g < 2; g++) {
    double d1 = 0, d2 = 0;
    for (int r = 1; r <= 2; r++)
      for (int j = 0; j < 4 && groups[g][j] >= 0; j++) {
        const int cj = groups[g][j];
        d1 += pow(col(&s[0], r, cj) - col(&s[1], r, cj), 2);
        d2 += pow(col(&s[1], r, cj) - col(&s[2], r, cj), 2);
      }
    d1 = sqrt(d1);
    d2 = sqrt(d2);
    print_message("RK3 %s: differences %.3e, %.3e, ratio %.2f\n", g ? "centre stress" : "corner u", d1, d2, d1 / d2);
    assert_true(d1 / d2 > 6.5 && d1 / d2 < 9.5);
  }
  for (int k = 0; k < 3; k++)
    sph_series_free(&s[k]);
}

static void test_hourglass_control(void **state)
{
  (void)state;
  /* 6561 particles to T = 1: the median over particles of the pair-midpoint residual is
   * O(dx^2 |grad^3 u|) for a smooth field (measured 1.3e-3 at dx = 1/40, 3.5e-4 at 1/80) and
   * O(amplitude / dx) for a zero-energy mode. Bound with control: 1.5e-3 (4x the smooth value);
   * without control the modes must show: at least 10x larger than that bound */
  double med[2] = {0, 0};
  const char *modes[] = {"sph.hourglass=force", "sph.hourglass=off"};
  for (int k = 0; k < 2; k++) {
    const char *set[] = {modes[k], "time.end=1", NULL};
    sph_series s;
    run(set, 81, &s);
    for (int i = 0; i < s.nrows; i++)
      med[k] = fmax(med[k], col(&s, i, SPH_HGMED));
    sph_series_free(&s);
  }
  print_message("hourglass indicator (median over particles, max over t): control %.3e, none %.3e\n", med[0], med[1]);
  assert_true(med[0] <= 1.5e-3);
  assert_true(med[1] >= 1.5e-2);
}

static void test_failure_reported(void **state)
{
  (void)state;
  /* a violent initial velocity inverts particles: J <= 0 (or NaN) with particle and step named */
  sph_case c;
  const char *set[] = {"initial.vx=200*sin(40*Y)", "sph.hourglass=off", "time.end=1", NULL};
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  sph_series s;
  const sph_run_opts o = {0};
  const int rc = sph_run(&c, 21, 21, &o, &s);
  assert_true(rc == SPH_EJAC || rc == SPH_ENAN);
  assert_non_null(strstr(sph_error_message(), "particle"));
  assert_non_null(strstr(sph_error_message(), "step"));
  sph_series_free(&s);
}

/* The state scan on one and two threads, by lattice rows, by particles and by 8 units of 100 (the last one
 * to the end), at 41 x 41 (above SPH_OMP_MIN):
 * |v| = 5 at particles 200 and 1500 (the first is named), NaN in v at 1100 and in u at 1600 (the first is
 * named); at rest, particle 0 and |v| = 0. The answers of one pass in particle order, exactly. */
static void test_state_scan(void **state)
{
  (void)state;
  sph_case c;
  assert_int_equal(test_load(&c, test_base_case, NULL), 0);
  sph_model *m = test_model_alloc(&c, 41, 41);
  assert_non_null(m);
  const int nb = m->nb;
  assert_int_equal(nb, 1681);
  double *y = calloc(sph_model_state_size(m), sizeof *y);
  assert_non_null(y);
  /* by lattice rows, by particles, and a split that covers fewer particles (the last unit takes the rest) */
  const sph_rk3_split splits[3] = {{.units = 41, .per_unit = 41, .nseg = 2, .width = {2, 2}},
                                   {.units = nb, .per_unit = 1, .nseg = 2, .width = {2, 2}},
                                   {.units = 8, .per_unit = 100, .nseg = 2, .width = {2, 2}}};
  const int threads = test_set_threads(1);
  for (int nt = 1; nt <= 2; nt++) {
    test_set_threads(nt);
    for (int k = 0; k < 3; k++) {
      double vmax = -1.0;
      int fastest = -1, bad = 0;
      for (size_t i = 0; i < sph_model_state_size(m); i++)
        y[i] = 0.0;
      assert_int_equal(sph_run_scan(m, &splits[k], y, &vmax, &fastest, &bad), SPH_OK);
      assert_true(vmax == 0.0 && fastest == 0 && bad == -1);
      double *v = y + 2 * nb;
      v[2 * 200 + 1] = 5.0;
      v[2 * 1500] = 3.0, v[2 * 1500 + 1] = 4.0;
      v[2 * 900] = 4.0;
      assert_int_equal(sph_run_scan(m, &splits[k], y, &vmax, &fastest, &bad), SPH_OK);
      assert_true(vmax == 5.0 && fastest == 200 && bad == -1);
      y[2 * 1600] = NAN;
      v[2 * 1100 + 1] = INFINITY;
      assert_int_equal(sph_run_scan(m, &splits[k], y, &vmax, &fastest, &bad), SPH_ENAN);
      assert_int_equal(bad, 1100);
    }
  }
  test_set_threads(threads);
  free(y);
  sph_model_free(m);
}

static void test_maxwell_run(void **state)
{
  (void)state;
  /* swing with eta = 1/5 to T = 1: dD >= 0 on every step (the update moves Ci toward Cbar, which
   * lowers psi at fixed F), and E + D + W_hg closes like the elastic balance (1e-5) */
  sph_case c;
  const char *set[] = {"material.model=maxwell", "material.eta=0.2", "time.end=1", NULL};
  assert_int_equal(test_load(&c, test_base_case, set), 0);
  sph_model *m = test_model_alloc(&c, 21, 21);
  assert_non_null(m);
  const size_t n = sph_model_state_size(m);
  double *y = malloc(n * sizeof *y);
  sph_rk3_workspace *w = sph_rk3_alloc(n);
  assert_int_equal(sph_run_initial_state(&c, m, NULL, y), 0);
  sph_diag d0, d1;
  assert_int_equal(sph_model_diagnose(m, y, &d0), 0);
  const double dt = 0.0015;
  double D = 0, bal = 0;
  for (int k = 0; k < 666; k++) {
    assert_int_equal(sph_rk3_step(w, sph_model_rhs, sph_model_euler(m), m, k * dt, dt, y), 0);
    double dD;
    assert_int_equal(sph_model_update_state(m, y, dt, &dD), 0);
    assert_true(dD >= 0.0);
    D += dD;
    if (k % 37 == 0) {
      assert_int_equal(sph_model_diagnose(m, y, &d1), 0);
      bal = fmax(bal, fabs(d1.E + D + d1.Whg - d0.E) / d0.E);
    }
  }
  print_message("Maxwell eta = 0.2, T = 1: D/E0 = %.3f, balance %.2e\n", D / d0.E, bal);
  assert_true(D > 0.05 * d0.E);
  assert_true(bal <= 1e-5);
  sph_rk3_free(w);
  free(y);
  sph_model_free(m);
  /* eta = infinity reproduces neo-Hooke to rounding: the probe series agree to 1e-10 relative */
  sph_series a, b;
  const char *nh[] = {"time.end=1", NULL}, *mi[] = {"time.end=1", "material.model=maxwell", "material.eta=inf", NULL};
  run(nh, 21, &a);
  run(mi, 21, &b);
  for (int i = 0; i < a.nrows; i++)
    for (int j = SPH_UX; j <= SPH_SZZ; j++)
      assert_true(fabs(col(&a, i, j) - col(&b, i, j)) <= 1e-10 * (fabs(col(&a, i, j)) + 1e-3));
  sph_series_free(&a);
  sph_series_free(&b);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_swing_energy),
      cmocka_unit_test(test_kernel_functions_energy),
      cmocka_unit_test(test_rk3_order),
      cmocka_unit_test(test_hourglass_control),
      cmocka_unit_test(test_failure_reported),
      cmocka_unit_test(test_state_scan),
      cmocka_unit_test(test_maxwell_run),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
