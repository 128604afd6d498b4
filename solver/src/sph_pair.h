/* The pair terms of the SPH sums (SPEC section 2): pure inline functions of one particle pair,
 * no loops over particles, no state, no I/O. Every particle loop of the solver builds its sums
 * from these, so each term is written once. Tensors are row-major {T11, T12, T21, T22}. */
#ifndef SPH_PAIR_H
#define SPH_PAIR_H

/* r = T w */
static inline void sph_pair_apply(const double T[4], double w0, double w1, double r[2])
{
  r[0] = T[0] * w0 + T[1] * w1;
  r[1] = T[2] * w0 + T[3] * w1;
}

/* G += w_b (x) g_ab: one term of sum_b V_b w_b (x) grad W~_b(x_a), g_ab = V_b grad W~_b(x_a)
 * (F of eq. 8 with w = u, L of eq. 6 with w = v) */
static inline void sph_pair_gradient(double w0, double w1, double g0, double g1, double G[4])
{
  G[0] += w0 * g0;
  G[1] += w0 * g1;
  G[2] += w1 * g0;
  G[3] += w1 * g1;
}

/* F = 1 + G - u_a (x) S_a (eq. 8): the deformation gradient of row a from its sum G = sum_b u_b (x) g_ab
 * and S_a = sum_b g_ab */
static inline void sph_pair_deformation(const double G[4], double ua0, double ua1, double s0, double s1, double F[4])
{
  F[0] = 1.0 + G[0] - ua0 * s0;
  F[1] = G[1] - ua0 * s1;
  F[2] = G[2] - ua1 * s0;
  F[3] = 1.0 + G[3] - ua1 * s1;
}

/* f -= T_a g_ac: one term of the adjoint force of eq. (5), f_c = -sum_a T_a g_ac + T_c S_c, with
 * T_a the stress times the volume and g_ac the transposed operator's entry */
static inline void sph_pair_force(const double Ta[4], double g0, double g1, double f[2])
{
  double r[2];
  sph_pair_apply(Ta, g0, g1, r);
  f[0] -= r[0];
  f[1] -= r[1];
}

/* Four-lane accumulators of the row sums, for AVX: f as {f0, f0, f1, f1} and G as {G0, G1, G2, G3}, each
 * lane the same operations in the same order as sph_pair_force and sph_pair_gradient (one multiply, then
 * one add or subtract), so the same numbers bit for bit with or without AVX. */
#if defined(__AVX__)
#include <immintrin.h>
typedef __m256d sph_pair_lanes;

static inline sph_pair_lanes sph_pair_lanes_set(double a, double b, double c, double d)
{
  return _mm256_setr_pd(a, b, c, d);
}

static inline double sph_pair_lanes_get(sph_pair_lanes s, int k)
{
  double out[4];
  _mm256_storeu_pd(out, s);
  return out[k];
}

static inline sph_pair_lanes sph_pair_lanes_load(const double s[4]) { return _mm256_loadu_pd(s); }
static inline void sph_pair_lanes_store(double s[4], sph_pair_lanes l) { _mm256_storeu_pd(s, l); }

/* T_a g_ac as {r0, r0, r1, r1} (sph_pair_apply): {T0 g0, T1 g1, T2 g0, T3 g1}, then pairwise sums */
static inline sph_pair_lanes sph_pair_lanes_term(const double Ta[4], const double g[2])
{
  const __m256d p = _mm256_mul_pd(_mm256_loadu_pd(Ta), _mm256_broadcast_pd((const __m128d *)g));
  return _mm256_hadd_pd(p, p);
}

static inline sph_pair_lanes sph_pair_lanes_sub(sph_pair_lanes f, sph_pair_lanes t) { return _mm256_sub_pd(f, t); }

/* f -= T_a g_ac on {f0, f0, f1, f1} (sph_pair_force) */
static inline sph_pair_lanes sph_pair_lanes_force(sph_pair_lanes f, const double Ta[4], const double g[2])
{
  return sph_pair_lanes_sub(f, sph_pair_lanes_term(Ta, g));
}

/* G += w_b (x) g_ab (sph_pair_gradient): {w0, w0, w1, w1} times {g0, g1, g0, g1} */
static inline sph_pair_lanes sph_pair_lanes_gradient(sph_pair_lanes G, const double w[2], const double g[2])
{
  const __m256d ww = _mm256_permute_pd(_mm256_broadcast_pd((const __m128d *)w), 0xC);
  return _mm256_add_pd(G, _mm256_mul_pd(ww, _mm256_broadcast_pd((const __m128d *)g)));
}
#else
typedef struct {
  double v[4];
} sph_pair_lanes;

static inline sph_pair_lanes sph_pair_lanes_set(double a, double b, double c, double d)
{
  const sph_pair_lanes s = {{a, b, c, d}};
  return s;
}

static inline double sph_pair_lanes_get(sph_pair_lanes s, int k)
{
  return s.v[k];
}

static inline sph_pair_lanes sph_pair_lanes_load(const double s[4]) { return sph_pair_lanes_set(s[0], s[1], s[2], s[3]); }
static inline void sph_pair_lanes_store(double s[4], sph_pair_lanes l)
{
  for (int k = 0; k < 4; k++)
    s[k] = l.v[k];
}

static inline sph_pair_lanes sph_pair_lanes_term(const double Ta[4], const double g[2])
{
  double r[2];
  sph_pair_apply(Ta, g[0], g[1], r);
  return sph_pair_lanes_set(r[0], r[0], r[1], r[1]);
}

static inline sph_pair_lanes sph_pair_lanes_sub(sph_pair_lanes f, sph_pair_lanes t)
{
  return sph_pair_lanes_set(f.v[0] - t.v[0], f.v[1] - t.v[1], f.v[2] - t.v[2], f.v[3] - t.v[3]);
}

static inline sph_pair_lanes sph_pair_lanes_force(sph_pair_lanes f, const double Ta[4], const double g[2])
{
  return sph_pair_lanes_sub(f, sph_pair_lanes_term(Ta, g));
}

static inline sph_pair_lanes sph_pair_lanes_gradient(sph_pair_lanes G, const double w[2], const double g[2])
{
  sph_pair_gradient(w[0], w[1], g[0], g[1], G.v);
  return G;
}
#endif

/* The hourglass mismatch e_ab = 1/2 (F_a + F_b) X_ab - x_ab of a pair (X_ab = X_b - X_a,
 * x_ab = x_b - x_a): zero for affine motion, symmetric up to sign (e_ba = -e_ab) */
static inline void sph_pair_mismatch(const double Fa[4], const double Fb[4], double X0, double X1, double x0, double x1,
                                     double e[2])
{
  e[0] = 0.5 * ((Fa[0] + Fb[0]) * X0 + (Fa[1] + Fb[1]) * X1) - x0;
  e[1] = 0.5 * ((Fa[2] + Fb[2]) * X0 + (Fa[3] + Fb[3]) * X1) - x1;
}

/* Ganzenmueller (2015): the hourglass force on a from b is s x_ab with s = -k e_ab . x_ab / |x_ab|^2,
 * k = g E V_a V_b W_ab / |X_ab|^2 (sph_pair_hourglass_stiffness); s is symmetric in the pair, since
 * e and x both change sign. Written with 2 e_ab = (F_a + F_b) X_ab - 2 x_ab, exact in binary. */
static inline double sph_pair_hourglass_scalar(double k, const double e[2], double x0, double x1)
{
  return -0.5 * k * (2.0 * e[0] * x0 + 2.0 * e[1] * x1) / (x0 * x0 + x1 * x1);
}

/* k = g E V_a V_b W(|X_ab|) / |X_ab|^2, W_ab given */
static inline double sph_pair_hourglass_stiffness(double gE, double Va, double Vb, double W, double R2)
{
  return gE * Va * Vb * W / R2;
}

/* The penalty U_hg = 1/2 sum_pairs k |e_ab|^2, one ordered pair: dU/dF_a += 1/2 k e_ab (x) X_ab into Q,
 * the direct force -dU/dx_a += -k e_ab into f, and the pair's share 1/4 k |e_ab|^2 into *u */
static inline void sph_pair_penalty(double k, const double e[2], double X0, double X1, double Q[4], double f[2],
                                    double *u)
{
  Q[0] += 0.5 * k * e[0] * X0;
  Q[1] += 0.5 * k * e[0] * X1;
  Q[2] += 0.5 * k * e[1] * X0;
  Q[3] += 0.5 * k * e[1] * X1;
  f[0] -= k * e[0];
  f[1] -= k * e[1];
  *u += 0.25 * k * (e[0] * e[0] + e[1] * e[1]);
}

#endif
