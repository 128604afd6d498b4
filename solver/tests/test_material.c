/* Neo-Hooke: P = dpsi/dF, stress-free reference, objectivity, Cauchy = P F^T / J. */
#include "test_util.h"

#include <math.h>

#include "sph_material.h"

static const sph_material mat = {1.25, 68.0, HUGE_VAL};
static const double Fs[][4] = {{1.1, 0.3, -0.2, 0.95}, {0.8, -0.4, 0.25, 1.2}, {1.0, 0.7, 0.0, 1.0}, {1.3, 0.0, 0.0, 0.85}};

static double psi_of(const double F[4])
{
  double P[4], psi;
  sph_material_neohooke_piola(&mat, 1, F, NULL, P, &psi);
  return psi;
}

static void test_piola_is_derivative(void **state)
{
  (void)state;
  /* central differences, eps = 1e-6: truncation O(eps^2 psi''') ~ 1e-10 k, rounding
   * ~ 1e-16 psi / eps ~ 1e-9: tolerance 1e-7 relative to |P| */
  const double eps = 1e-6;
  for (size_t s = 0; s < sizeof Fs / sizeof Fs[0]; s++) {
    double P[4], psi, pmax = 0;
    assert_int_equal(sph_material_neohooke_piola(&mat, 1, Fs[s], NULL, P, &psi), 0);
    for (int i = 0; i < 4; i++)
      pmax = fmax(pmax, fabs(P[i]));
    for (int i = 0; i < 4; i++) {
      double Fp[4], Fm[4];
      memcpy(Fp, Fs[s], sizeof Fp);
      memcpy(Fm, Fs[s], sizeof Fm);
      Fp[i] += eps;
      Fm[i] -= eps;
      const double fd = (psi_of(Fp) - psi_of(Fm)) / (2 * eps);
      assert_true(fabs(fd - P[i]) < 1e-7 * pmax);
    }
  }
}

static void test_reference_state(void **state)
{
  (void)state;
  const double I[4] = {1, 0, 0, 1};
  double P[4], psi, s[4];
  sph_material_neohooke_piola(&mat, 1, I, NULL, P, &psi);
  /* J = 1 and Bbar = 1 exactly in floating point: zero to rounding of mu (1e-15) */
  for (int i = 0; i < 4; i++)
    assert_true(fabs(P[i]) < 1e-14);
  assert_true(fabs(psi) < 1e-14);
  sph_material_neohooke_cauchy(&mat, I, s);
  for (int i = 0; i < 4; i++)
    assert_true(fabs(s[i]) < 1e-14);
}

static void test_objectivity(void **state)
{
  (void)state;
  /* psi(QF) = psi(F), P(QF) = Q P(F), sigma(QF) = Q sigma Q^T: rounding only, 1e-12 relative */
  for (double th = 0.3; th < 6.3; th += 1.1) {
    const double c = cos(th), s = sin(th);
    for (size_t k = 0; k < sizeof Fs / sizeof Fs[0]; k++) {
      const double *F = Fs[k];
      const double QF[4] = {c * F[0] - s * F[2], c * F[1] - s * F[3], s * F[0] + c * F[2], s * F[1] + c * F[3]};
      double P[4], PQ[4], psi, psiQ;
      sph_material_neohooke_piola(&mat, 1, F, NULL, P, &psi);
      sph_material_neohooke_piola(&mat, 1, QF, NULL, PQ, &psiQ);
      assert_true(fabs(psi - psiQ) < 1e-12 * fabs(psi));
      const double QP[4] = {c * P[0] - s * P[2], c * P[1] - s * P[3], s * P[0] + c * P[2], s * P[1] + c * P[3]};
      for (int i = 0; i < 4; i++)
        assert_true(fabs(QP[i] - PQ[i]) < 1e-12 * (fabs(P[0]) + fabs(P[3]) + fabs(P[1]) + fabs(P[2])));
    }
  }
}

static void test_cauchy_consistent(void **state)
{
  (void)state;
  /* sigma = P F^T / J, and the psi of both routines agree (1e-12 relative: pow vs cbrt) */
  for (size_t k = 0; k < sizeof Fs / sizeof Fs[0]; k++) {
    const double *F = Fs[k];
    double P[4], psi, s[4];
    sph_material_neohooke_piola(&mat, 1, F, NULL, P, &psi);
    const double psi2 = sph_material_neohooke_cauchy(&mat, F, s);
    const double J = F[0] * F[3] - F[1] * F[2];
    const double sxx = (P[0] * F[0] + P[1] * F[1]) / J, syy = (P[2] * F[2] + P[3] * F[3]) / J;
    const double sxy = (P[0] * F[2] + P[1] * F[3]) / J, syx = (P[2] * F[0] + P[3] * F[1]) / J;
    const double sc = fabs(s[0]) + fabs(s[1]) + fabs(s[2]);
    assert_true(fabs(sxx - s[0]) < 1e-12 * sc && fabs(syy - s[1]) < 1e-12 * sc);
    assert_true(fabs(sxy - s[2]) < 1e-12 * sc && fabs(syx - s[2]) < 1e-12 * sc);
    assert_true(fabs(psi - psi2) < 1e-12 * fabs(psi));
  }
}

static void test_bad_jacobian(void **state)
{
  (void)state;
  const double F[8] = {1, 0, 0, 1, 1, 0, 0, -0.5};
  double P[8];
  /* the second gradient has J < 0: reported as index + 1 */
  assert_int_equal(sph_material_neohooke_piola(&mat, 2, F, NULL, P, NULL), 2);
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_piola_is_derivative), cmocka_unit_test(test_reference_state),
      cmocka_unit_test(test_objectivity),         cmocka_unit_test(test_cauchy_consistent),
      cmocka_unit_test(test_bad_jacobian),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
