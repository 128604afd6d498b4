/* Cubic spline kernel: normalisation, compact support, symmetry, derivative. */
#include "test_util.h"

#include <gsl/gsl_integration.h>
#include <math.h>

#include "sph_kernel.h"

static double radial(double r, void *p)
{
  const double h = *(double *)p;
  return 2.0 * M_PI * r * sph_kernel_w(h, r);
}

static void test_normalisation(void **state)
{
  (void)state;
  /* integral over the plane = 1; the spline is piecewise polynomial, so Gauss-Kronrod on each
   * piece is exact to rounding: 1e-12 leaves room for summation error only */
  const double hs[3] = {0.05, 1.0, 3.7};
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(100);
  for (int i = 0; i < 3; i++) {
    double h = hs[i], a, b, err;
    gsl_function f = {radial, &h};
    gsl_integration_qag(&f, 0, h, 1e-13, 0, 100, GSL_INTEG_GAUSS61, w, &a, &err);
    gsl_integration_qag(&f, h, 2 * h, 1e-13, 0, 100, GSL_INTEG_GAUSS61, w, &b, &err);
    assert_true(fabs(a + b - 1.0) < 1e-12);
  }
  gsl_integration_workspace_free(w);
}

static void test_support_and_symmetry(void **state)
{
  (void)state;
  const double h = 0.7;
  /* exactly zero at and beyond q = 2 */
  assert_true(sph_kernel_w(h, 2 * h) == 0.0);
  assert_true(sph_kernel_w(h, 2.5 * h) == 0.0);
  assert_true(sph_kernel_dw(h, 2 * h) == 0.0);
  assert_true(sph_kernel_w(h, 1.999 * h) > 0.0);
  /* W depends on |d| only, grad W is odd in d: exact in floating point (same operations) */
  const double d[2] = {0.31, -0.52}, md[2] = {-0.31, 0.52};
  double g[2], mg[2];
  sph_kernel_grad(h, d, g);
  sph_kernel_grad(h, md, mg);
  assert_true(g[0] == -mg[0] && g[1] == -mg[1]);
  /* continuity at q = 1: both branches give 1/4 sigma/h^2 */
  assert_true(fabs(sph_kernel_w(h, h * (1 - 1e-12)) - sph_kernel_w(h, h * (1 + 1e-12))) < 1e-10);
}

static void test_derivative(void **state)
{
  (void)state;
  /* dW/dr against central differences; O(eps^2) truncation with eps = 1e-5 h: < 1e-8 relative */
  const double h = 1.3, eps = 1e-5 * h;
  for (double q = 0.05; q < 2.0; q += 0.1) {
    const double r = q * h;
    const double fd = (sph_kernel_w(h, r + eps) - sph_kernel_w(h, r - eps)) / (2 * eps);
    assert_true(fabs(fd - sph_kernel_dw(h, r)) < 1e-8 * fabs(sph_kernel_dw(h, 0.5 * h)));
  }
}

static void test_one_pass(void **state)
{
  (void)state;
  /* sph_kernel_w_dwr is the same spline: W to rounding of the polynomial (1e-14 of W(0)), and
   * (dW/dr)/r to 1e-13 of (dW/dr)/r at q = 1 (the inner branch is divided out by q analytically);
   * at r = 0 the inner branch's limit -3 sigma/h^4, and both zero at q >= 2 */
  const double h = 0.37, s = 10.0 / (7.0 * M_PI * h * h), w0 = sph_kernel_w(h, 0), g1 = fabs(sph_kernel_dw(h, h)) / h;
  for (double q = 0.01; q < 2.0; q += 0.0137) {
    const double r = q * h;
    double w, dwr;
    sph_kernel_w_dwr(1.0 / h, r, &w, &dwr);
    assert_true(fabs(w - sph_kernel_w(h, r)) < 1e-14 * w0);
    assert_true(fabs(dwr - sph_kernel_dw(h, r) / r) < 1e-13 * g1);
  }
  double w, dwr;
  sph_kernel_w_dwr(1.0 / h, 0.0, &w, &dwr);
  assert_true(fabs(w - s) < 1e-14 * s && fabs(dwr + 3.0 * s / (h * h)) < 1e-13 * s / (h * h));
  sph_kernel_w_dwr(1.0 / h, 2.0 * h, &w, &dwr);
  assert_true(w == 0.0 && dwr == 0.0);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_normalisation),
      cmocka_unit_test(test_support_and_symmetry),
      cmocka_unit_test(test_derivative),
      cmocka_unit_test(test_one_pass),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
