/* A manufactured solution (case [exact]): the prescribed motion
 *   u*(X, t) = sum_k s_k(t) phi_k(X)
 * and the loads that make it exact: the body force per reference volume b = rho0 d2(u*)/dt2 - Div P(F*)
 * and the traction P(F*) N on the free edges, F* = 1 + grad u*. The expressions are differentiated
 * symbolically by libmatheval; Div P = sum_J d/de P(F* + e d(F*)/dX_J) e_J by a fourth-order central
 * difference of the material's own P (its error is below 1e-10 relative, tests/test_exact.c).
 * Pure maths apart from libmatheval: no I/O. */
#ifndef SPH_EXACT_H
#define SPH_EXACT_H

#include <stddef.h>

#include "sph_case.h"
#include "sph_material.h"

/* Spatial data of one mode at one point: phi (2), grad phi (4, row-major like F), second
 * derivatives {x_XX, x_XY, x_YY, y_XX, y_XY, y_YY} (6). */
#define SPH_EXACT_NSPACE 12

typedef struct sph_exact sph_exact;

/* From the case's [exact] section (c->exact_modes > 0); NULL with sph_error_message() set. */
sph_exact *sph_exact_alloc(const sph_case *c);
void sph_exact_free(sph_exact *e);
int sph_exact_modes(const sph_exact *e);

/* SPH_EXACT_NSPACE numbers per mode at (X, Y) into sp. */
void sph_exact_space(const sph_exact *e, double X, double Y, double *sp);
/* s_k, ds_k/dt, d2s_k/dt2 per mode at t (3 numbers per mode). */
void sph_exact_time(const sph_exact *e, double t, double *st);

typedef struct {
  double u[2], v[2], a[2]; /* u*, d(u*)/dt, d2(u*)/dt2 */
  double F[4];             /* F* = 1 + grad u* */
  double dF[8];            /* d(F*)/dX (4), d(F*)/dY (4) */
} sph_exact_fields;

/* The fields at a point from its spatial data sp and the time data st of the same solution. */
void sph_exact_combine(int modes, const double *sp, const double *st, sph_exact_fields *f);

/* b = rho0 a* - Div P(F*) (per reference volume). Returns SPH_EINVAL if P is undefined (J <= 0). */
int sph_exact_body_force(const sph_material *mat, double rho0, const sph_exact_fields *f, double b[2]);
/* Div P(F*) alone (the fourth-order difference with relative step de; the default is SPH_EXACT_DE). */
#define SPH_EXACT_DE 1e-3
int sph_exact_div_piola(const sph_material *mat, const double F[4], const double dF[8], double de, double div[2]);
/* t = P(F*) N for the outward reference normal N. */
int sph_exact_traction(const sph_material *mat, const double F[4], const double N[2], double t[2]);

/* The exact time series on the case's output grid: per output time the columns
 * t, ux, uy (u* at the displacement probe), sxx, syy, sxy, szz (sigma(F*) at the stress probe),
 * K, U (Gauss-Legendre quadrature of order nq per direction), E = K + U, W_ext = E - E(0);
 * rows holds nout x SPH_EXACT_NCOL numbers; J* over the quadrature points and times into jrange. */
#define SPH_EXACT_NCOL 11
int sph_exact_series(const sph_exact *e, const sph_case *c, int nq, double *rows, double jrange[2]);

/* The FreeFEM macros of the solution (u*, d(u*)/dt, d2(u*)/dt2 and grad u* as functions of X, Y, t),
 * written to a buffer the caller frees; NULL with sph_error_message() set when an expression
 * cannot be printed exactly (libmatheval prints 6 significant digits: the text is re-parsed and
 * checked against the original at sample points). e NULL: the same macros, all 0, and exactCase = 0. */
char *sph_exact_freefem(const sph_exact *e);
/* A case expression in X and Y as FreeFEM text, with the same check; the caller frees it. */
char *sph_exact_ff_expr(const char *text);

#endif
