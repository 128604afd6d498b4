/* Kernel functions: normalisation, compact support, symmetry, derivative, the one-pass evaluation,
 * for every entry of the table. */
#include "test_util.h"

#include <gsl/gsl_integration.h>
#include <math.h>

#include "sph_kernel.h"

typedef struct {
  const sph_kernel_type *k;
  double h;
} radial_params;

static double radial(double r, void *p)
{
  const radial_params *rp = p;
  return 2.0 * M_PI * r * sph_kernel_w(rp->k, rp->h, r);
}

static void test_table(void **state)
{
  (void)state;
  const char *names[] = {"cubic", "wendland-c2", "wendland-c4", "quintic"};
  const double support[] = {2.0, 2.0, 2.0, 3.0};
  int n = 0;
  for (; sph_kernel_types[n]; n++) {
    assert_string_equal(sph_kernel_types[n]->name, names[n]);
    assert_true(sph_kernel_types[n]->support == support[n]);
    assert_ptr_equal(sph_kernel_type_find(names[n]), sph_kernel_types[n]);
  }
  assert_int_equal(n, 4);
  assert_ptr_equal(sph_kernel_type_find("cubic"), &sph_kernel_cubic);
  assert_null(sph_kernel_type_find("gaussian"));
  assert_null(sph_kernel_type_find(""));
}

static void test_normalisation(void **state)
{
  (void)state;
  /* integral over the plane = 1; each kernel is a polynomial in q between its break points q = 1, 2
   * (and 3), so Gauss-Kronrod on each piece is exact to rounding: 1e-10 leaves room for summation
   * error only, and a wrong normalisation constant misses by O(1) */
  const double hs[3] = {0.05, 1.0, 3.7};
  gsl_integration_workspace *w = gsl_integration_workspace_alloc(100);
  for (int k = 0; sph_kernel_types[k]; k++)
    for (int i = 0; i < 3; i++) {
      radial_params p = {sph_kernel_types[k], hs[i]};
      gsl_function f = {radial, &p};
      double total = 0;
      for (int piece = 0; piece < (int)p.k->support; piece++) {
        double a, err;
        gsl_integration_qag(&f, piece * p.h, (piece + 1) * p.h, 1e-13, 0, 100, GSL_INTEG_GAUSS61, w, &a, &err);
        total += a;
      }
      print_message("%s, h = %g: integral of W = 1 %+.3e\n", p.k->name, p.h, total - 1.0);
      assert_true(fabs(total - 1.0) < 1e-10);
    }
  gsl_integration_workspace_free(w);
}

static void test_support_and_symmetry(void **state)
{
  (void)state;
  const double h = 0.625; /* a binary fraction: q = S h / h is S exactly */
  for (int k = 0; sph_kernel_types[k]; k++) {
    const sph_kernel_type *K = sph_kernel_types[k];
    const double S = K->support;
    /* exactly zero at and beyond q = support, positive inside */
    assert_true(sph_kernel_w(K, h, S * h) == 0.0);
    assert_true(sph_kernel_w(K, h, (S + 0.5) * h) == 0.0);
    assert_true(sph_kernel_w(K, h, 10 * S * h) == 0.0);
    assert_true(sph_kernel_dw(K, h, S * h) == 0.0);
    assert_true(sph_kernel_dw(K, h, (S + 0.5) * h) == 0.0);
    for (double q = 0; q < S; q += 1e-3)
      assert_true(sph_kernel_w(K, h, q * h) > 0.0);
    assert_true(sph_kernel_w(K, h, (S - 1e-3) * h) > 0.0);
    /* W depends on |d| only, grad W is odd in d: exact in floating point (same operations) */
    const double d[2] = {0.31, -0.52}, md[2] = {-0.31, 0.52};
    double g[2], mg[2];
    sph_kernel_grad(K, h, d, g);
    sph_kernel_grad(K, h, md, mg);
    assert_true(g[0] == -mg[0] && g[1] == -mg[1]);
    assert_true(g[0] < 0 && g[1] > 0); /* W decreases outwards: the gradient points back to the centre */
    /* continuity at the interior break points: W is at least C2, so a jump of 1e-12 q moves W by
     * 1e-12 of its slope, far below 1e-10 W(0) */
    const double w0 = sph_kernel_w(K, h, 0);
    for (double q = 1; q < S; q += 1)
      assert_true(fabs(sph_kernel_w(K, h, h * q * (1 - 1e-12)) - sph_kernel_w(K, h, h * q * (1 + 1e-12))) < 1e-10 * w0);
  }
}

static void test_derivative(void **state)
{
  (void)state;
  /* dW/dr against central differences, relative to the largest |dW/dr|: the truncation is
   * eps^2 / 6 W''' ~ 2e-9 with eps = 1e-4 h (W''' = O(1) in units of h; across a break point the
   * jump of W''' enters with the same eps^2), rounding 1e-16 W / eps ~ 1e-12: bound 1e-7 */
  const double h = 1.3, eps = 1e-4 * h;
  for (int k = 0; sph_kernel_types[k]; k++) {
    const sph_kernel_type *K = sph_kernel_types[k];
    double gmax = 0;
    for (double q = 0; q < K->support; q += 1e-3)
      gmax = fmax(gmax, fabs(sph_kernel_dw(K, h, q * h)));
    double worst = 0;
    for (double q = 0.013; q < K->support; q += 0.0173) {
      const double r = q * h;
      const double fd = (sph_kernel_w(K, h, r + eps) - sph_kernel_w(K, h, r - eps)) / (2 * eps);
      worst = fmax(worst, fabs(fd - sph_kernel_dw(K, h, r)) / gmax);
      /* the table's dw/dq and (dw/dq)/q agree with sph_kernel_dw (scaling norm / h^3): rounding */
      assert_true(fabs(K->norm / (h * h * h) * K->dw(q) - sph_kernel_dw(K, h, r)) < 1e-14 * gmax);
      assert_true(fabs(K->dwq(q) * q - K->dw(q)) < 1e-13 * fabs(K->dw(1.0)));
    }
    print_message("%s: central differences %.3e of max |dW/dr|\n", K->name, worst);
    assert_true(worst < 1e-7);
    assert_true(sph_kernel_dw(K, h, 0.0) == 0.0); /* smooth at the centre */
  }
}

static void test_one_pass(void **state)
{
  (void)state;
  /* sph_kernel_w_dwr is the same kernel: W to rounding of the polynomial (1e-14 of W(0)), and
   * (dW/dr)/r to 1e-13 of (dW/dr)/r at q = 1 (the inner branch is divided out by q analytically);
   * at r = 0 the finite limit norm / h^4 dwq(0) (the cubic: -3 sigma/h^4), both zero at q >= support */
  const double h = 0.37;
  for (int k = 0; sph_kernel_types[k]; k++) {
    const sph_kernel_type *K = sph_kernel_types[k];
    const double s = K->norm / (h * h), w0 = sph_kernel_w(K, h, 0), g1 = fabs(sph_kernel_dw(K, h, h)) / h;
    for (double q = 0.01; q < K->support; q += 0.0137) {
      const double r = q * h;
      double w, dwr;
      sph_kernel_w_dwr(K, 1.0 / h, r, &w, &dwr);
      assert_true(fabs(w - sph_kernel_w(K, h, r)) < 1e-14 * w0);
      assert_true(fabs(dwr - sph_kernel_dw(K, h, r) / r) < 1e-13 * g1);
    }
    double w, dwr;
    sph_kernel_w_dwr(K, 1.0 / h, 0.0, &w, &dwr);
    const double lim = s * K->dwq(0.0) / (h * h);
    assert_true(fabs(w - w0) < 1e-14 * w0 && fabs(dwr - lim) < 1e-13 * fabs(lim) && lim < 0);
    sph_kernel_w_dwr(K, 1.0 / h, (K->support + 1e-9) * h, &w, &dwr);
    assert_true(w == 0.0 && dwr == 0.0);
    sph_kernel_w_dwr(K, 2.0, 0.5 * K->support, &w, &dwr); /* h = 1/2: q = S exactly */
    assert_true(w == 0.0 && dwr == 0.0);
  }
  double w, dwr;
  const double s = 10.0 / (7.0 * M_PI * h * h);
  sph_kernel_w_dwr(&sph_kernel_cubic, 1.0 / h, 0.0, &w, &dwr);
  assert_true(fabs(w - s) < 1e-14 * s && fabs(dwr + 3.0 * s / (h * h)) < 1e-13 * s / (h * h));
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_table),
      cmocka_unit_test(test_normalisation),
      cmocka_unit_test(test_support_and_symmetry),
      cmocka_unit_test(test_derivative),
      cmocka_unit_test(test_one_pass),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
