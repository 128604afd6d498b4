/* Manufactured solutions (sph_exact, sph_load): the body force and traction from one definition,
 * their consistency with the FEM's load functional, the operator traction's patch test, the energy
 * balance with external work, and a two-level convergence order (label short). */
#include "test_util.h"

#include <gsl/gsl_integration.h>
#include <math.h>

#include "sph_exact.h"
#include "sph_load.h"
#include "sph_model.h"
#include "sph_run.h"
#include "sph_system.h"

/* A loaded exact case (the modes of cases/mms-traction.ini). */
static const char loaded_case[] =
    "[case]\nname = t\n[geometry]\nW = 1\nH = 1\nclamped = bottom\n"
    "[material]\nmodel = neo-hooke\nrho0 = 1\nmu = 1\nk = 4\n"
    "[exact]\nux.1 = 0.2*sin(1.6*Y)*(1 + 0.3*X)\nuy.1 = 0.1*Y*sin(2*X)\ns.1 = cos(3*t)\n"
    "ux.2 = 0.1*Y*cos(2.5*X)\nuy.2 = 0.15*Y*Y*(1 - 0.5*X)\ns.2 = sin(4*t)\n"
    "[time]\nend = 1\noutput = 0.05\n[probes]\ndisplacement = 1, 1\nstress = 0.5, 0.5\n[sph]\nparticles = 441\n";

/* The interior bump of cases/mms.ini: u* and its first derivatives vanish on the edges. */
static const char bump_case[] =
    "[case]\nname = b\n[geometry]\nW = 1\nH = 1\nclamped = bottom\n"
    "[material]\nmodel = neo-hooke\nrho0 = 1\nmu = 1\nk = 4\n"
    "[exact]\nux.1 = 0.04*sin(pi*X)^4*sin(pi*Y)^4\nuy.1 = 0.024*sin(pi*X)^4*sin(pi*Y)^4*(1 + X)\ns.1 = cos(3*t)\n"
    "ux.2 = 0.016*sin(pi*X)^4*sin(pi*Y)^4*Y\nuy.2 = -0.032*sin(pi*X)^4*sin(pi*Y)^4*X\ns.2 = sin(4*t)\n"
    "[time]\nend = 1\noutput = 0.05\n[probes]\ndisplacement = 0.75, 0.75\nstress = 0.5, 0.5\n[sph]\nparticles = 441\n";

static sph_exact *load_exact(sph_case *c, const char *text, const char *const *set)
{
  assert_int_equal(test_load(c, text, set), SPH_OK);
  sph_exact *e = sph_exact_alloc(c);
  assert_non_null(e);
  return e;
}

static void fields_at(const sph_exact *e, double X, double Y, double t, sph_exact_fields *f)
{
  double sp[SPH_EXACT_NSPACE * SPH_EXACT_MODES], st[3 * SPH_EXACT_MODES];
  sph_exact_space(e, X, Y, sp);
  sph_exact_time(e, t, st);
  sph_exact_combine(sph_exact_modes(e), sp, st, f);
}

/* Div P by the fourth-order difference: halving the step changes it by the O(de^4) term only, so
 * Richardson's estimate of its own error, |d(de) - d(de/2)| 16/15, bounds the error; it must be
 * below 1e-8 relative, and a homogeneous F gives exactly 0. */
static void test_div_piola_error(void **state)
{
  (void)state;
  sph_case c;
  sph_exact *e = load_exact(&c, loaded_case, NULL);
  const sph_material mat = {.type = &sph_material_neohooke, .mu = c.mu, .k = c.k, .eta = HUGE_VAL};
  double worst = 0.0;
  for (int i = 0; i <= 4; i++)
    for (int j = 0; j <= 4; j++) {
      sph_exact_fields f;
      fields_at(e, 0.25 * i, 0.25 * j, 0.3, &f);
      double d1[2], d2[2];
      assert_int_equal(sph_exact_div_piola(&mat, f.F, f.dF, SPH_EXACT_DE, d1), SPH_OK);
      assert_int_equal(sph_exact_div_piola(&mat, f.F, f.dF, 0.5 * SPH_EXACT_DE, d2), SPH_OK);
      const double n = hypot(d1[0], d1[1]);
      assert_true(n > 1e-3);
      worst = fmax(worst, 16.0 / 15.0 * hypot(d1[0] - d2[0], d1[1] - d2[1]) / n);
    }
  print_message("Div P: Richardson estimate of the difference's error %.3g relative\n", worst);
  assert_true(worst < 1e-8);
  const double F[4] = {1.1, 0.2, -0.1, 0.95}, dF[8] = {0};
  double d[2];
  assert_int_equal(sph_exact_div_piola(&mat, F, dF, SPH_EXACT_DE, d), SPH_OK);
  assert_true(d[0] == 0.0 && d[1] == 0.0);
  sph_exact_free(e);
}

/* One definition for both codes: the SPH loads b and P(F*) N and the FEM's load functional
 * int rho0 a*.w + int P(F*):grad w (reference/README.md) agree for a smooth w vanishing on the
 * clamped edge, int b.w + int_free P(F*)N.w = int rho0 a*.w + int P(F*):grad w; Gauss-Legendre
 * of order 40 makes the quadrature error negligible, so the bound is the FD error of Div P. */
static void test_load_functional(void **state)
{
  (void)state;
  sph_case c;
  sph_exact *e = load_exact(&c, loaded_case, NULL);
  const sph_material mat = {.type = &sph_material_neohooke, .mu = c.mu, .k = c.k, .eta = HUGE_VAL};
  const int nq = 40;
  gsl_integration_glfixed_table *tab = gsl_integration_glfixed_table_alloc(nq);
  const double t = 0.37;
  double lhs = 0.0, rhs = 0.0, scale = 0.0;
  for (int i = 0; i < nq; i++) {
    double X, wx;
    gsl_integration_glfixed_point(0, 1, (size_t)i, &X, &wx, tab);
    for (int j = 0; j < nq; j++) {
      double Y, wy;
      gsl_integration_glfixed_point(0, 1, (size_t)j, &Y, &wy, tab);
      /* w = (X Y, Y (1 + X^2)) = 0 on Y = 0 */
      const double w[2] = {X * Y, Y * (1 + X * X)}, gw[4] = {Y, X, 2 * X * Y, 1 + X * X};
      sph_exact_fields f;
      fields_at(e, X, Y, t, &f);
      double b[2], P[4];
      assert_int_equal(sph_exact_body_force(&mat, c.rho0, &f, b), SPH_OK);
      assert_int_equal(sph_material_piola(&mat, 1, f.F, NULL, NULL, P, NULL), 0);
      lhs += wx * wy * (b[0] * w[0] + b[1] * w[1]);
      const double in = c.rho0 * (f.a[0] * w[0] + f.a[1] * w[1]), pg = P[0] * gw[0] + P[1] * gw[1] + P[2] * gw[2] + P[3] * gw[3];
      rhs += wx * wy * (in + pg);
      scale += wx * wy * (fabs(in) + fabs(pg));
    }
    /* free edges X = 1 (N = (1, 0)), Y = 1 (N = (0, 1)), X = 0 (N = (-1, 0)); parameter s = X here */
    const double pts[3][2] = {{1, X}, {X, 1}, {0, X}}, N[3][2] = {{1, 0}, {0, 1}, {-1, 0}};
    for (int k = 0; k < 3; k++) {
      const double Xk = pts[k][0], Yk = pts[k][1];
      const double w[2] = {Xk * Yk, Yk * (1 + Xk * Xk)};
      sph_exact_fields f;
      fields_at(e, Xk, Yk, t, &f);
      double tr[2];
      assert_int_equal(sph_exact_traction(&mat, f.F, N[k], tr), SPH_OK);
      lhs += wx * (tr[0] * w[0] + tr[1] * w[1]);
    }
  }
  print_message("load functional: SPH loads vs weak form %.3g relative\n", fabs(lhs - rhs) / scale);
  assert_true(fabs(lhs - rhs) < 1e-9 * scale);
  gsl_integration_glfixed_table_free(tab);
  sph_exact_free(e);
}

/* max over free particles of |acceleration - a*| at t = 0 from the exact state */
static double residual_at_start(const sph_case *c, int n)
{
  int nx, ny;
  assert_int_equal(sph_case_grid(c, n, &nx, &ny), SPH_OK);
  sph_model *m = test_model_alloc(c, nx, ny);
  assert_non_null(m);
  sph_load *l = sph_load_alloc(c, m);
  assert_non_null(l);
  sph_system sys = {m, l};
  const size_t N = sph_model_state_size(m);
  double *y = calloc(N, sizeof *y), *dy = calloc(N, sizeof *dy);
  assert_int_equal(sph_run_initial_state(c, m, l, y), SPH_OK);
  assert_int_equal(sph_system_rhs(0.0, y, dy, &sys), SPH_OK);
  double worst = 0.0;
  for (int a = 0; a < m->nb; a++)
    worst = fmax(worst, hypot(dy[2 * m->nb + 2 * a], dy[2 * m->nb + 2 * a + 1]));
  free(y);
  free(dy);
  sph_load_free(l);
  sph_model_free(m);
  return worst;
}

/* Patch test of the traction (Bonet and Lok 1999): a free body held in a homogeneous stretch-shear by
 * its edge tractions is in equilibrium to rounding with the operator's boundary flux, not with the
 * trapezoid shares (their mismatch is O(|P| / dx) in the boundary rows). */
static void test_traction_patch(void **state)
{
  (void)state;
  static const char affine[] =
      "[case]\nname = p\n[geometry]\nW = 1\nH = 1\nclamped = none\n"
      "[material]\nmodel = neo-hooke\nrho0 = 1\nmu = 1\nk = 4\n"
      "[exact]\nux.1 = 0.1*X + 0.05*Y\nuy.1 = -0.04*X + 0.08*Y\ns.1 = 1\n"
      "[time]\nend = 1\noutput = 0.05\n[probes]\ndisplacement = 1, 1\nstress = 0.5, 0.5\n[sph]\nparticles = 441\n";
  const char *const op[] = {"sph.traction=operator", "sph.hourglass=off", NULL};
  const char *const tz[] = {"sph.traction=trapezoid", "sph.hourglass=off", NULL};
  sph_case c;
  assert_int_equal(test_load(&c, affine, op), SPH_OK);
  const double r_op = residual_at_start(&c, 441);
  assert_int_equal(test_load(&c, affine, tz), SPH_OK);
  const double r_tz = residual_at_start(&c, 441);
  print_message("patch residual: operator %.3g, trapezoid %.3g\n", r_op, r_tz);
  assert_true(r_op < 1e-10);
  assert_true(r_tz > 1e-2);
}

/* The balance E + W_hg - W_ext = E(0) closes up to the integration error: it falls by about 8 when
 * dt halves (SSP-RK3), so no work term is missing. */
static void test_external_work_balance(void **state)
{
  (void)state;
  double bal[2];
  for (int k = 0; k < 2; k++) {
    const char *const set[] = {"time.end=0.5", k ? "time.dt=0.0025" : "time.dt=0.005", NULL};
    sph_case c;
    assert_int_equal(test_load(&c, loaded_case, set), SPH_OK);
    sph_series s;
    assert_int_equal(sph_run(&c, 21, 21, NULL, &s), SPH_OK);
    assert_int_equal(s.ncol, SPH_NCOL);
    const double *r0 = s.rows;
    double b = 0.0, emax = 0.0;
    for (int i = 0; i < s.nrows; i++) {
      const double *r = s.rows + (size_t)i * SPH_NCOL;
      b = fmax(b, fabs(r[SPH_E] + r[SPH_D] + r[SPH_WHG] - r[SPH_WEXT] - r0[SPH_E]));
      emax = fmax(emax, r[SPH_E]);
    }
    assert_true(fabs(s.rows[(size_t)(s.nrows - 1) * SPH_NCOL + SPH_WEXT]) > 1e-2 * emax); /* the loads work */
    bal[k] = b / emax;
    sph_series_free(&s);
  }
  print_message("balance with W_ext: %.3g at dt = 0.005, %.3g at dt = 0.0025\n", bal[0], bal[1]);
  assert_true(bal[0] < 1e-4);
  assert_true(bal[0] / bal[1] > 6.0);
}

/* The reduced two-level check of make test (the nightly fits the whole ladder): the interior bump at
 * 1681 and 6561 particles to t = 0.25; L2 errors of u and sigma fall at order 2 +- 0.2 (README,
 * "Exact cases": interior truncation O(dx^2), the edges carry no stress). */
static void test_two_level_order(void **state)
{
  (void)state;
  const int n[2] = {41, 81};
  double eu[2], es[2];
  for (int k = 0; k < 2; k++) {
    const char *const set[] = {"time.end=0.25", NULL};
    sph_case c;
    assert_int_equal(test_load(&c, bump_case, set), SPH_OK);
    sph_series s;
    assert_int_equal(sph_run(&c, n[k], n[k], NULL, &s), SPH_OK);
    double e[4] = {0};
    for (int i = 0; i < s.nrows; i++) {
      const double *r = s.rows + (size_t)i * SPH_NCOL + SPH_EU_L2;
      e[0] = fmax(e[0], r[0]);  /* eu_l2 */
      e[1] = fmax(e[1], r[6]);  /* nu_l2 */
      e[2] = fmax(e[2], r[4]);  /* es_l2 */
      e[3] = fmax(e[3], r[10]); /* ns_l2 */
    }
    eu[k] = e[0] / e[1];
    es[k] = e[2] / e[3];
    sph_series_free(&s);
  }
  const double pu = log2(eu[0] / eu[1]), ps = log2(es[0] / es[1]);
  print_message("two-level orders 1681 -> 6561: u %.3f, sigma %.3f\n", pu, ps);
  assert_true(fabs(pu - 2.0) <= 0.2);
  assert_true(fabs(ps - 2.0) <= 0.2);
}

/* Bad [exact] input: a mode not vanishing on the clamped edge, an incomplete mode, [initial] given too. */
static void test_bad_exact(void **state)
{
  (void)state;
  sph_case c;
  const char *const incomplete[] = {"exact.ux.3=0.1*Y", NULL};
  assert_int_equal(test_load(&c, loaded_case, incomplete), SPH_EINVAL);
  assert_non_null(strstr(sph_error_message(), "mode 3"));
  const char *const initial[] = {"initial.vx=Y", NULL};
  assert_int_equal(test_load(&c, loaded_case, initial), SPH_EINVAL);
  assert_non_null(strstr(sph_error_message(), "[initial] vx"));
  const char *const moving[] = {"exact.ux.1=0.1 + 0.1*Y", NULL};
  assert_int_equal(test_load(&c, loaded_case, moving), SPH_OK);
  sph_model *m = test_model_alloc(&c, 21, 21);
  assert_non_null(m);
  assert_null(sph_load_alloc(&c, m));
  assert_non_null(strstr(sph_error_message(), "does not vanish on the clamped edge"));
  sph_model_free(m);
  const char *const tvar[] = {"exact.s.1=X*t", NULL};
  assert_int_equal(test_load(&c, loaded_case, tvar), SPH_EINVAL);
  assert_non_null(strstr(sph_error_message(), "only the variable t"));
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_div_piola_error),      cmocka_unit_test(test_load_functional),
      cmocka_unit_test(test_traction_patch),       cmocka_unit_test(test_external_work_balance),
      cmocka_unit_test(test_two_level_order),      cmocka_unit_test(test_bad_exact),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
