#include "sph_exact.h"

#include <ctype.h>
#include <gsl/gsl_integration.h>
#include <math.h>
#include <matheval.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_error.h"

struct sph_exact {
  int modes;
  void *sp[SPH_EXACT_MODES][SPH_EXACT_NSPACE]; /* phi, grad phi, second derivatives */
  void *st[SPH_EXACT_MODES][3];                /* s, s', s'' */
  double W, H, t_end;
};

static char *xy_names[] = {"X", "Y"}, *t_names[] = {"t"};

void sph_exact_free(sph_exact *e)
{
  if (!e)
    return;
  for (int k = 0; k < SPH_EXACT_MODES; k++) {
    for (int j = 0; j < SPH_EXACT_NSPACE; j++)
      if (e->sp[k][j])
        evaluator_destroy(e->sp[k][j]);
    for (int j = 0; j < 3; j++)
      if (e->st[k][j])
        evaluator_destroy(e->st[k][j]);
  }
  free(e);
}

sph_exact *sph_exact_alloc(const sph_case *c)
{
  if (c->exact_modes <= 0) {
    sph_error(SPH_EINVAL, "%s: no [exact] section", c->path);
    return NULL;
  }
  sph_exact *e = calloc(1, sizeof *e);
  if (!e) {
    sph_error(SPH_ENOMEM, "out of memory");
    return NULL;
  }
  e->modes = c->exact_modes;
  e->W = c->W;
  e->H = c->H;
  e->t_end = c->t_end;
  int ok = 1;
  for (int i = 0; i < e->modes && ok; i++) {
    const int k = c->exact_mode[i];
    void **sp = e->sp[i], **st = e->st[i];
    sp[0] = evaluator_create((char *)c->ex_ux[k]);
    sp[1] = evaluator_create((char *)c->ex_uy[k]);
    st[0] = evaluator_create((char *)c->ex_s[k]);
    ok = sp[0] && sp[1] && st[0];
    for (int comp = 0; comp < 2 && ok; comp++) { /* grad: sp[2 + 2 comp + J]; second: sp[6 + 3 comp + ...] */
      void *dX = evaluator_derivative(sp[comp], "X"), *dY = evaluator_derivative(sp[comp], "Y");
      sp[2 + 2 * comp] = dX;
      sp[3 + 2 * comp] = dY;
      ok = dX && dY;
      if (ok) {
        sp[6 + 3 * comp] = evaluator_derivative(dX, "X");
        sp[7 + 3 * comp] = evaluator_derivative(dX, "Y");
        sp[8 + 3 * comp] = evaluator_derivative(dY, "Y");
        ok = sp[6 + 3 * comp] && sp[7 + 3 * comp] && sp[8 + 3 * comp];
      }
    }
    if (ok) {
      st[1] = evaluator_derivative(st[0], "t");
      st[2] = st[1] ? evaluator_derivative(st[1], "t") : NULL;
      ok = st[1] && st[2];
    }
    if (!ok)
      sph_error(SPH_EINVAL, "%s: [exact] mode %d: the expressions cannot be differentiated", c->path, k + 1);
  }
  if (!ok) {
    sph_exact_free(e);
    return NULL;
  }
  return e;
}

int sph_exact_modes(const sph_exact *e) { return e->modes; }

void sph_exact_space(const sph_exact *e, double X, double Y, double *sp)
{
  double xy[2] = {X, Y};
  for (int k = 0; k < e->modes; k++)
    for (int j = 0; j < SPH_EXACT_NSPACE; j++)
      sp[SPH_EXACT_NSPACE * k + j] = evaluator_evaluate(e->sp[k][j], 2, xy_names, xy);
}

void sph_exact_time(const sph_exact *e, double t, double *st)
{
  for (int k = 0; k < e->modes; k++)
    for (int j = 0; j < 3; j++)
      st[3 * k + j] = evaluator_evaluate(e->st[k][j], 1, t_names, &t);
}

void sph_exact_combine(int modes, const double *sp, const double *st, sph_exact_fields *f)
{
  memset(f, 0, sizeof *f);
  f->F[0] = f->F[3] = 1.0;
  for (int k = 0; k < modes; k++) {
    const double *p = sp + SPH_EXACT_NSPACE * k, s = st[3 * k], sd = st[3 * k + 1], sdd = st[3 * k + 2];
    for (int i = 0; i < 2; i++) {
      f->u[i] += s * p[i];
      f->v[i] += sd * p[i];
      f->a[i] += sdd * p[i];
    }
    for (int j = 0; j < 4; j++)
      f->F[j] += s * p[2 + j];
    const double *q = p + 6; /* x_XX x_XY x_YY y_XX y_XY y_YY */
    const double dX[4] = {q[0], q[1], q[3], q[4]}, dY[4] = {q[1], q[2], q[4], q[5]};
    for (int j = 0; j < 4; j++) {
      f->dF[j] += s * dX[j];
      f->dF[4 + j] += s * dY[j];
    }
  }
}

static int piola(const sph_material *mat, const double F[4], double P[4])
{
  return sph_material_piola(mat, 1, F, NULL, NULL, P, NULL) ? SPH_EINVAL : SPH_OK;
}

/* (Div P)_i = sum_J d/de P_iJ(F + e dF/dX_J) at e = 0, fourth order:
 * f'(0) = [8 (f(e) - f(-e)) - (f(2e) - f(-2e))] / (12 e) + O(e^4) */
int sph_exact_div_piola(const sph_material *mat, const double F[4], const double dF[8], double de, double div[2])
{
  div[0] = div[1] = 0.0;
  for (int J = 0; J < 2; J++) {
    const double *D = dF + 4 * J;
    const double nD = sqrt(D[0] * D[0] + D[1] * D[1] + D[2] * D[2] + D[3] * D[3]);
    if (nD == 0.0)
      continue;
    const double eps = de / nD;
    static const double off[4] = {1, -1, 2, -2}, wt[4] = {8, -8, -1, 1};
    for (int s = 0; s < 4; s++) {
      double Fs[4], P[4];
      for (int j = 0; j < 4; j++)
        Fs[j] = F[j] + off[s] * eps * D[j];
      if (piola(mat, Fs, P))
        return SPH_EINVAL;
      div[0] += wt[s] * P[J] / (12.0 * eps);     /* P_xJ */
      div[1] += wt[s] * P[2 + J] / (12.0 * eps); /* P_yJ */
    }
  }
  return SPH_OK;
}

int sph_exact_body_force(const sph_material *mat, double rho0, const sph_exact_fields *f, double b[2])
{
  double div[2];
  if (sph_exact_div_piola(mat, f->F, f->dF, SPH_EXACT_DE, div))
    return SPH_EINVAL;
  b[0] = rho0 * f->a[0] - div[0];
  b[1] = rho0 * f->a[1] - div[1];
  return SPH_OK;
}

int sph_exact_traction(const sph_material *mat, const double F[4], const double N[2], double t[2])
{
  double P[4];
  if (piola(mat, F, P))
    return SPH_EINVAL;
  t[0] = P[0] * N[0] + P[1] * N[1];
  t[1] = P[2] * N[0] + P[3] * N[1];
  return SPH_OK;
}

int sph_exact_series(const sph_exact *e, const sph_case *c, int nq, double *rows, double jrange[2])
{
  const sph_material mat = {.type = &sph_material_neohooke, .mu = c->mu, .k = c->k, .eta = HUGE_VAL};
  gsl_integration_glfixed_table *tab = gsl_integration_glfixed_table_alloc((size_t)nq);
  const size_t ns = (size_t)SPH_EXACT_NSPACE * e->modes;
  double *sp = malloc((size_t)nq * nq * ns * sizeof *sp), *wq = malloc((size_t)nq * nq * sizeof *wq);
  if (!tab || !sp || !wq) {
    gsl_integration_glfixed_table_free(tab);
    free(sp);
    free(wq);
    return sph_error(SPH_ENOMEM, "out of memory");
  }
  for (int i = 0; i < nq; i++)
    for (int j = 0; j < nq; j++) {
      double X, Y, wx, wy;
      gsl_integration_glfixed_point(0.0, c->W, (size_t)i, &X, &wx, tab);
      gsl_integration_glfixed_point(0.0, c->H, (size_t)j, &Y, &wy, tab);
      sph_exact_space(e, X, Y, sp + ns * (size_t)(i * nq + j));
      wq[i * nq + j] = wx * wy;
    }
  double pu[SPH_EXACT_NSPACE * SPH_EXACT_MODES], ps[SPH_EXACT_NSPACE * SPH_EXACT_MODES];
  sph_exact_space(e, c->probe_u[0], c->probe_u[1], pu);
  sph_exact_space(e, c->probe_s[0], c->probe_s[1], ps);
  const int nout = (int)lround(c->t_end / c->dt_out) + 1;
  jrange[0] = HUGE_VAL;
  jrange[1] = -HUGE_VAL;
  int rc = SPH_OK;
  for (int k = 0; k < nout && !rc; k++) {
    const double t = k * c->dt_out;
    double st[3 * SPH_EXACT_MODES], *r = rows + (size_t)k * SPH_EXACT_NCOL;
    sph_exact_time(e, t, st);
    sph_exact_fields f;
    sph_exact_combine(e->modes, pu, st, &f);
    r[0] = t;
    r[1] = f.u[0];
    r[2] = f.u[1];
    sph_exact_combine(e->modes, ps, st, &f);
    sph_material_cauchy(&mat, f.F, NULL, r + 3);
    double K = 0.0, U = 0.0; /* K = int rho0 |v*|^2 / 2, U = int psi(F*) */
    for (int q = 0; q < nq * nq && !rc; q++) {
      sph_exact_combine(e->modes, sp + ns * (size_t)q, st, &f);
      double psi;
      const double J = f.F[0] * f.F[3] - f.F[1] * f.F[2];
      jrange[0] = fmin(jrange[0], J);
      jrange[1] = fmax(jrange[1], J);
      double P[4];
      if (sph_material_piola(&mat, 1, f.F, NULL, NULL, P, &psi))
        rc = sph_error(SPH_EINVAL, "[exact] J* = %g <= 0 at t = %g", J, t);
      K += wq[q] * 0.5 * c->rho0 * (f.v[0] * f.v[0] + f.v[1] * f.v[1]);
      U += wq[q] * psi;
    }
    r[7] = K;
    r[8] = U;
    r[9] = K + U;
    r[10] = K + U - rows[9];
  }
  gsl_integration_glfixed_table_free(tab);
  free(sp);
  free(wq);
  return rc;
}

/* --- FreeFEM export ------------------------------------------------------------------------------ */

typedef struct {
  char *buf;
  size_t len, cap;
} strbuf;

static int sb_add(strbuf *b, const char *s)
{
  const size_t n = strlen(s);
  if (b->len + n + 1 > b->cap) {
    size_t cap = b->cap ? 2 * b->cap : 4096;
    while (cap < b->len + n + 1)
      cap *= 2;
    char *p = realloc(b->buf, cap);
    if (!p)
      return SPH_ENOMEM;
    b->buf = p;
    b->cap = cap;
  }
  memcpy(b->buf + b->len, s, n + 1);
  b->len += n;
  return SPH_OK;
}

/* s with every integer literal written as a real ("3" -> "3."): FreeFEM divides integers as integers;
 * the variables X, Y, t parenthesised, so that a macro argument such as t + dt stays one operand */
static int sb_add_reals(strbuf *b, const char *s)
{
  char tok[2] = {0, 0};
  for (size_t i = 0; s[i];) {
    const int var = (s[i] == 'X' || s[i] == 'Y' || s[i] == 't') && (i == 0 || !(isalnum((unsigned char)s[i - 1]) || s[i - 1] == '_')) &&
                    !(isalnum((unsigned char)s[i + 1]) || s[i + 1] == '_');
    if (var) {
      char v[4] = {'(', s[i], ')', 0};
      if (sb_add(b, v))
        return SPH_ENOMEM;
      i++;
      continue;
    }
    if (isdigit((unsigned char)s[i]) && (i == 0 || !(isalnum((unsigned char)s[i - 1]) || s[i - 1] == '_' || s[i - 1] == '.'))) {
      size_t j = i;
      int real = 0;
      while (isdigit((unsigned char)s[j]) || s[j] == '.' || s[j] == 'e' || s[j] == 'E' ||
             ((s[j] == '-' || s[j] == '+') && (s[j - 1] == 'e' || s[j - 1] == 'E'))) {
        real |= s[j] == '.' || s[j] == 'e' || s[j] == 'E';
        j++;
      }
      char num[64];
      snprintf(num, sizeof num, "%.*s%s", (int)(j - i < 60 ? j - i : 60), s + i, real ? "" : ".");
      if (sb_add(b, num))
        return SPH_ENOMEM;
      i = j;
    } else {
      tok[0] = s[i++];
      if (sb_add(b, tok))
        return SPH_ENOMEM;
    }
  }
  return SPH_OK;
}

/* The printed text of ev, checked to evaluate as ev does at sample points (libmatheval prints
 * numbers with 6 significant digits; an expression whose text rounds is refused). */
static const char *exact_text(void *ev, int nvar, char **names, const double *lo, const double *hi, const char *what)
{
  const char *text = evaluator_get_string(ev);
  void *back = evaluator_create((char *)text);
  if (!back) {
    sph_error(SPH_EINVAL, "%s: libmatheval's text '%.60s...' does not parse back", what, text);
    return NULL;
  }
  double worst = 0.0, scale = 0.0;
  for (int i = 0; i <= 6; i++)
    for (int j = 0; j <= (nvar > 1 ? 6 : 0); j++) {
      double x[2] = {lo[0] + (hi[0] - lo[0]) * i / 6.0, nvar > 1 ? lo[1] + (hi[1] - lo[1]) * j / 6.0 : 0.0};
      const double a = evaluator_evaluate(ev, nvar, names, x), b = evaluator_evaluate(back, nvar, names, x);
      worst = fmax(worst, fabs(a - b));
      scale = fmax(scale, fabs(a));
    }
  evaluator_destroy(back);
  if (!(worst <= 1e-13 * fmax(scale, 1e-300))) {
    sph_error(SPH_EINVAL,
              "%s: libmatheval prints it with rounded constants (difference %.3g of %.3g); write its "
              "constants with at most 6 significant digits",
              what, worst, scale);
    return NULL;
  }
  return text;
}

/* the buffer when rc is SPH_OK, else NULL (freed) with the error set */
static char *sb_finish(strbuf *b, int rc)
{
  if (!rc)
    return b->buf;
  if (rc == SPH_ENOMEM)
    sph_error(SPH_ENOMEM, "out of memory");
  free(b->buf);
  return NULL;
}

char *sph_exact_freefem(const sph_exact *e)
{
  static const char *const names[10] = {"exUx", "exUy", "exVx", "exVy", "exAx", "exAy",
                                        "exGxX", "exGxY", "exGyX", "exGyY"};
  strbuf b = {0};
  if (!e) { /* no exact solution: the macros exist and are 0, so hyper.edp reads every case alike */
    int rc = sb_add(&b, "int exactCase = 0;\n");
    for (int m = 0; m < 10 && !rc; m++) {
      char line[64];
      snprintf(line, sizeof line, "macro %s(X, Y, t) (0.) //\n", names[m]);
      rc = sb_add(&b, line);
    }
    return sb_finish(&b, rc);
  }
  const double lo_xy[2] = {0, 0}, hi_xy[2] = {e->W, e->H}, lo_t[1] = {0}, hi_t[1] = {e->t_end};
  int rc = sb_add(&b, "int exactCase = 1;\n// u*(X, t) = sum_k s_k(t) phi_k(X) and its derivatives (sphsolid, libmatheval)\n");
  for (int m = 0; m < 10 && !rc; m++) {
    const int comp = m < 6 ? m % 2 : (m - 6) / 2;           /* x or y component */
    const int tder = m < 6 ? m / 2 : 0;                      /* time derivative of s */
    const int sidx = m < 6 ? comp : 2 + 2 * comp + (m - 6) % 2; /* phi or grad phi entry */
    char head[64];
    snprintf(head, sizeof head, "macro %s(X, Y, t) (", names[m]);
    rc = sb_add(&b, head);
    for (int k = 0; k < e->modes && !rc; k++) {
      char what[64];
      snprintf(what, sizeof what, "[exact] mode %d, %s", k + 1, names[m]);
      const char *ts = exact_text(e->st[k][tder], 1, t_names, lo_t, hi_t, what);
      const char *xs = ts ? exact_text(e->sp[k][sidx], 2, xy_names, lo_xy, hi_xy, what) : NULL;
      if (!ts || !xs) {
        rc = SPH_EINVAL;
        break;
      }
      rc = sb_add(&b, k ? " + (" : "(");
      rc = rc ? rc : sb_add_reals(&b, ts);
      rc = rc ? rc : sb_add(&b, ")*(");
      rc = rc ? rc : sb_add_reals(&b, xs);
      rc = rc ? rc : sb_add(&b, ")");
    }
    rc = rc ? rc : sb_add(&b, ") //\n");
  }
  return sb_finish(&b, rc);
}

char *sph_exact_ff_expr(const char *text)
{
  void *ev = evaluator_create((char *)text);
  if (!ev) {
    sph_error(SPH_EINVAL, "expression '%s' is not valid", text);
    return NULL;
  }
  char what[SPH_CASE_STR + 16];
  snprintf(what, sizeof what, "'%s'", text);
  const double lo[2] = {0, 0}, hi[2] = {1, 1};
  char *names[2] = {"X", "Y"};
  const char *s = exact_text(ev, 2, names, lo, hi, what);
  strbuf b = {0};
  int rc = s ? sb_add(&b, "(") : SPH_EINVAL;
  rc = rc ? rc : sb_add_reals(&b, s);
  rc = rc ? rc : sb_add(&b, ")");
  evaluator_destroy(ev);
  return sb_finish(&b, rc);
}
