/* Materials: P = dpsi/dF for every table entry (test_table_piola_is_energy_derivative), stress-free reference, objectivity, Cauchy = P F^T / J. */
#include "test_util.h"

#include <float.h>
#include <math.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "sph_cbrt.h"
#include "sph_material.h"

static const sph_material mat = {&sph_material_neohooke, 1.25, 68.0, HUGE_VAL};
static const sph_material mxw = {&sph_material_maxwell, 1.25, 68.0, 0.2};
/* inelastic states with det Ci = 1 (the 33 entry closes the determinant) */
static const double Cis[][4] = {{1, 0, 1, 1}, {1.2, 0.1, 0.9, 1.0 / (1.2 * 0.9 - 0.01)}, {0.8, -0.2, 1.1, 1.0 / (0.88 - 0.04)}};
static const double Fs[][4] = {{1.1, 0.3, -0.2, 0.95}, {0.8, -0.4, 0.25, 1.2}, {1.0, 0.7, 0.0, 1.0}, {1.3, 0.0, 0.0, 0.85}};

static void test_reference_state(void **state)
{
  (void)state;
  const double I[4] = {1, 0, 0, 1};
  double P[4], psi, s[4];
  sph_material_piola(&mat, 1, I, NULL, NULL, P, &psi);
  /* J = 1 and Bbar = 1 exactly in floating point: zero to rounding of mu (1e-15) */
  for (int i = 0; i < 4; i++)
    assert_true(fabs(P[i]) < 1e-14);
  assert_true(fabs(psi) < 1e-14);
  sph_material_cauchy(&mat, I, NULL, s);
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
      sph_material_piola(&mat, 1, F, NULL, NULL, P, &psi);
      sph_material_piola(&mat, 1, QF, NULL, NULL, PQ, &psiQ);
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
    sph_material_piola(&mat, 1, F, NULL, NULL, P, &psi);
    const double psi2 = sph_material_cauchy(&mat, F, NULL, s);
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
  assert_int_equal(sph_material_piola(&mat, 2, F, NULL, NULL, P, NULL), 2);
}

/* Every material: a call on many gradients (several blocks, some with J <= 0, infinite or NaN) gives
 * each gradient the P and psi of a call on that gradient alone, bit for bit (the same operations in the
 * same order), zero P and psi at the rejected ones, and the index + 1 of the first rejected. */
static void test_blocks_equal_single(void **state)
{
  (void)state;
  enum { N = 150 };
  static double F[4 * N], Ci[4 * N], V[N], P[4 * N], Q[4 * N], psi[N];
  for (int i = 0; i < N; i++) {
    for (int q = 0; q < 4; q++) {
      F[4 * i + q] = Fs[i % 4][q] * (1.0 + 1e-3 * (i % 7));
      Ci[4 * i + q] = Cis[i % 3][q];
    }
    V[i] = 1.0 / (1.0 + i);
  }
  F[4 * 70 + 3] = -F[4 * 70 + 3]; /* J < 0 */
  F[4 * 100] = NAN;
  F[4 * 149 + 1] = HUGE_VAL;
  for (int t = 0; sph_material_types[t]; t++) {
    const sph_material m = {sph_material_types[t], 1.25, 68.0, 0.2};
    const double *st = m.type->nstate ? Ci : NULL;
    assert_int_equal(sph_material_piola(&m, N, F, st, V, P, psi), 71);
    assert_int_equal(sph_material_piola(&m, N, F, st, NULL, Q, NULL), 71);
    for (int i = 0; i < N; i++) {
      const int bad = i == 70 || i == 100 || i == 149;
      double P1[4], psi1, Q1[4];
      assert_int_equal(sph_material_piola(&m, 1, F + 4 * i, st ? st + 4 * i : NULL, V + i, P1, &psi1), bad);
      assert_int_equal(sph_material_piola(&m, 1, F + 4 * i, st ? st + 4 * i : NULL, NULL, Q1, NULL), bad);
      assert_memory_equal(P + 4 * i, P1, sizeof P1);
      assert_memory_equal(Q + 4 * i, Q1, sizeof Q1);
      assert_memory_equal(psi + i, &psi1, sizeof psi1);
      if (bad)
        assert_true(P1[0] == 0.0 && P1[1] == 0.0 && P1[2] == 0.0 && P1[3] == 0.0 && psi1 == 0.0);
    }
  }
}

static double mpsi(const double F[4], const double Ci[4])
{
  double P[4], psi;
  sph_material_piola(&mxw, 1, F, Ci, NULL, P, &psi);
  return psi;
}

static void test_maxwell_piola_is_derivative(void **state)
{
  (void)state;
  /* P = F T~ = dpsi/dF at fixed Ci, i.e. T~ = 2 dpsi/dC; same tolerance argument as neo-Hooke */
  const double eps = 1e-6;
  for (size_t q = 0; q < sizeof Cis / sizeof Cis[0]; q++)
    for (size_t s = 0; s < sizeof Fs / sizeof Fs[0]; s++) {
      double P[4], psi, pmax = 0;
      assert_int_equal(sph_material_piola(&mxw, 1, Fs[s], Cis[q], NULL, P, &psi), 0);
      for (int i = 0; i < 4; i++)
        pmax = fmax(pmax, fabs(P[i]));
      for (int i = 0; i < 4; i++) {
        double Fp[4], Fm[4];
        memcpy(Fp, Fs[s], sizeof Fp);
        memcpy(Fm, Fs[s], sizeof Fm);
        Fp[i] += eps;
        Fm[i] -= eps;
        assert_true(fabs((mpsi(Fp, Cis[q]) - mpsi(Fm, Cis[q])) / (2 * eps) - P[i]) < 1e-7 * pmax);
      }
      /* the Cauchy stress is P F^T / J, symmetric (checked through its use of P) */
      double sg[4];
      const double psi2 = sph_material_cauchy(&mxw, Fs[s], Cis[q], sg);
      assert_true(fabs(psi2 - psi) < 1e-14 * fmax(1.0, fabs(psi)));
    }
}

static void test_maxwell_elastic_limit(void **state)
{
  (void)state;
  /* Ci = 1 gives neo-Hooke: different formulas, the same tensor, to rounding (1e-13 relative) */
  const double I[4] = {1, 0, 1, 1};
  for (size_t s = 0; s < sizeof Fs / sizeof Fs[0]; s++) {
    double P[4], Q[4], p1, p2, s1[4], s2[4];
    sph_material_piola(&mat, 1, Fs[s], NULL, NULL, P, &p1);
    sph_material_piola(&mxw, 1, Fs[s], I, NULL, Q, &p2);
    sph_material_cauchy(&mat, Fs[s], NULL, s1);
    sph_material_cauchy(&mxw, Fs[s], I, s2);
    double sc = 0;
    for (int i = 0; i < 4; i++)
      sc = fmax(sc, fabs(P[i]));
    for (int i = 0; i < 4; i++) {
      assert_true(fabs(P[i] - Q[i]) < 1e-13 * sc);
      assert_true(fabs(s1[i] - s2[i]) < 1e-13 * sc);
    }
    assert_true(fabs(p1 - p2) < 1e-13 * fabs(p1));
    /* eta = infinity: the update leaves Ci = 1 exactly */
    sph_material inf = mxw;
    inf.eta = HUGE_VAL;
    double q[4] = {1, 0, 1, 1};
    sph_material_update(&inf, 0.01, Fs[s], q);
    assert_true(q[0] == 1.0 && q[1] == 0.0 && q[2] == 1.0 && q[3] == 1.0);
  }
}

static void test_maxwell_update_unimodular(void **state)
{
  (void)state;
  /* det Ci = 1 after every update, to rounding (1e-14 after 1000 updates: errors do not grow,
   * since each update renormalises) */
  double q[4] = {1, 0, 1, 1};
  for (int k = 0; k < 1000; k++) {
    sph_material_update(&mxw, 0.003, Fs[k % 4], q);
    assert_true(fabs((q[0] * q[2] - q[1] * q[1]) * q[3] - 1.0) < 1e-14);
    assert_true(q[0] > 0 && q[2] > 0 && q[3] > 0);
  }
}

/* eq. (15) for a fixed F: dCi/dt = mu/eta [Cbar - tr(Cbar Ci^-1)/3 Ci] */
static int ci_rhs(double t, const double q[], double dq[], void *p)
{
  (void)t;
  const double *F = p;
  const double J = F[0] * F[3] - F[1] * F[2], j23 = pow(J, -2.0 / 3.0);
  const double C[4] = {j23 * (F[0] * F[0] + F[2] * F[2]), j23 * (F[0] * F[1] + F[2] * F[3]),
                       j23 * (F[1] * F[1] + F[3] * F[3]), j23};
  const double d = q[0] * q[2] - q[1] * q[1];
  const double tr3 = (C[0] * q[2] / d - 2 * C[1] * q[1] / d + C[2] * q[0] / d + C[3] / q[3]) / 3.0;
  for (int i = 0; i < 4; i++)
    dq[i] = mxw.mu / mxw.eta * (C[i] - tr3 * q[i]);
  return GSL_SUCCESS;
}

static void relax(double dt, double T, const double F[4], double q[4])
{
  q[0] = q[2] = q[3] = 1.0;
  q[1] = 0.0;
  const int n = (int)lround(T / dt);
  for (int k = 0; k < n; k++)
    sph_material_update(&mxw, dt, F, q);
}

static void test_maxwell_relaxation(void **state)
{
  (void)state;
  /* an isochoric stretch and shear held fixed: J = 1, so only the deviatoric stress, which relaxes */
  const double F[4] = {1.2, 0.15, 0.0, 1.0 / 1.2};
  double exact[4] = {1, 0, 1, 1};
  const double T = 0.1; /* half a relaxation time eta/mu = 0.16 */
  gsl_odeiv2_system sys = {ci_rhs, NULL, 4, (void *)F};
  gsl_odeiv2_driver *drv = gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-6, 1e-13, 1e-13);
  double t = 0;
  assert_int_equal(gsl_odeiv2_driver_apply(drv, &t, T, exact), GSL_SUCCESS);
  gsl_odeiv2_driver_free(drv);
  /* the iteration-free update is first order: halving dt halves the error (ratio 2 +- 0.2) */
  double e[3];
  for (int k = 0; k < 3; k++) {
    double q[4];
    relax(0.01 / (1 << k), T, F, q);
    e[k] = 0;
    for (int i = 0; i < 4; i++)
      e[k] = fmax(e[k], fabs(q[i] - exact[i]));
  }
  print_message("Maxwell update vs rk8pd: errors %.3e %.3e %.3e\n", e[0], e[1], e[2]);
  assert_true(fabs(e[0] / e[1] - 2.0) < 0.2 && fabs(e[1] / e[2] - 2.0) < 0.2);
  /* long hold (25 relaxation times): Ci -> Cbar, the stress decays to 1e-6 of its start */
  double q[4], s0[4], s1[4];
  const double I[4] = {1, 0, 1, 1};
  relax(0.01, 4.0, F, q);
  sph_material_cauchy(&mxw, F, I, s0);
  sph_material_cauchy(&mxw, F, q, s1);
  const double n0 = sqrt(s0[0] * s0[0] + s0[1] * s0[1] + 2 * s0[2] * s0[2] + s0[3] * s0[3]);
  const double n1 = sqrt(s1[0] * s1[0] + s1[1] * s1[1] + 2 * s1[2] * s1[2] + s1[3] * s1[3]);
  assert_true(n1 < 1e-6 * n0);
}

/* Every entry of the material table: piola = d(energy)/dF by central differences (eps = 1e-6:
 * truncation eps^2 |psi'''| ~ 1e-10, rounding 1e-16 |psi| / eps ~ 1e-9 for |psi| < 10, so 1e-7 of the
 * largest |P| holds with a margin), energy = the psi piola returns (the same operations: equal to
 * 1e-15 relative), and update keeps the state at state0 when F = 1 (to rounding). */
static void test_table_piola_is_energy_derivative(void **state)
{
  (void)state;
  for (int t = 0; sph_material_types[t]; t++) {
    const sph_material_type *type = sph_material_types[t];
    assert_ptr_equal(sph_material_type_find(type->name), type);
    const sph_material m = {type, 1.25, 68.0, 0.2};
    const double *states[] = {type->state0, Cis[1], Cis[2]};
    for (size_t q = 0; q < (type->nstate ? 3 : 1); q++)
      for (size_t s = 0; s < sizeof Fs / sizeof Fs[0]; s++) {
        const double *st = type->nstate ? states[q] : NULL;
        double P[4], psi, pmax = 0;
        assert_int_equal(sph_material_piola(&m, 1, Fs[s], st, NULL, P, &psi), 0);
        assert_true(fabs(sph_material_energy(&m, Fs[s], st) - psi) <= 1e-15 * fmax(1.0, fabs(psi)));
        for (int i = 0; i < 4; i++)
          pmax = fmax(pmax, fabs(P[i]));
        for (int i = 0; i < 4; i++) {
          double Fp[4], Fm[4];
          memcpy(Fp, Fs[s], sizeof Fp);
          memcpy(Fm, Fs[s], sizeof Fm);
          Fp[i] += 1e-6;
          Fm[i] -= 1e-6;
          const double d = (sph_material_energy(&m, Fp, st) - sph_material_energy(&m, Fm, st)) / 2e-6;
          assert_true(fabs(d - P[i]) < 1e-7 * pmax);
        }
      }
    double q[SPH_MATERIAL_MAXSTATE];
    const double I[4] = {1, 0, 0, 1};
    memcpy(q, type->state0, sizeof q);
    sph_material_update(&m, 0.01, I, q);
    for (int i = 0; i < type->nstate; i++)
      assert_true(fabs(q[i] - type->state0[i]) <= 1e-15); /* one cbrt and one product: a few ulps of 1 */
  }
  assert_null(sph_material_type_find("no such material"));
}

/* |y - x^(-1/3)| in units of the last place of x^(-1/3), the exact value from long double (64-bit
 * significand: its own error is 2^-11 of a double's ulp) */
static double cbrt_inverse_ulps(double x)
{
  const long double exact = 1.0L / cbrtl((long double)x);
  int e;
  frexpl(exact, &e);
  return (double)(fabsl((long double)sph_cbrt_inverse(x) - exact) / ldexpl(1.0L, e - 53));
}

static void test_cbrt_inverse(void **state)
{
  (void)state;
  /* 2 ulp: the last step's e = 1 - x y^3 carries about 1.5 ulp from its three products (a third of
   * that in y), the step's own addition 0.5 ulp, the iteration's truncation 4e-19 */
  double worst = 0.0;
  for (int i = 0; i <= 400000; i++) { /* log-uniform over every positive double, subnormals included */
    const double x = exp(log(DBL_TRUE_MIN) + (log(DBL_MAX) - log(DBL_TRUE_MIN)) * i / 400000.0);
    worst = fmax(worst, cbrt_inverse_ulps(x));
  }
  for (int i = 0; i <= 1000000; i++) /* the Jacobians of a deforming body, densely */
    worst = fmax(worst, cbrt_inverse_ulps(0.25 + 3.75 * i / 1000000.0));
  const double edges[] = {DBL_TRUE_MIN, DBL_MIN, 0x1p-1000, nextafter(0x1p-1000, 0.0), 1.0, 8.0, 27.0, DBL_MAX};
  for (size_t i = 0; i < sizeof edges / sizeof edges[0]; i++)
    worst = fmax(worst, cbrt_inverse_ulps(edges[i]));
  assert_true(worst <= 2.0);
  assert_true(sph_cbrt_inverse(1.0) == 1.0 && sph_cbrt_inverse(8.0) == 0.5); /* exact cubes of powers of 2 */
  /* outside the domain: NaN, never a finite number */
  const double invalid[] = {0.0, -0.0, -1.0, -DBL_MIN, HUGE_VAL, -HUGE_VAL, NAN};
  for (size_t i = 0; i < sizeof invalid / sizeof invalid[0]; i++)
    assert_true(isnan(sph_cbrt_inverse(invalid[i])));
}

int main(void)
{
  const struct CMUnitTest tests[] = {
      cmocka_unit_test(test_reference_state),
      cmocka_unit_test(test_cbrt_inverse),
      cmocka_unit_test(test_objectivity),         cmocka_unit_test(test_cauchy_consistent),
      cmocka_unit_test(test_bad_jacobian),
      cmocka_unit_test(test_blocks_equal_single),
      cmocka_unit_test(test_maxwell_piola_is_derivative),
      cmocka_unit_test(test_maxwell_elastic_limit),
      cmocka_unit_test(test_maxwell_update_unimodular),
      cmocka_unit_test(test_maxwell_relaxation),
      cmocka_unit_test(test_table_piola_is_energy_derivative),
  };
  return cmocka_run_group_tests(tests, NULL, NULL);
}
