/* The case schema: one table of every key (section, type, field, default, choices, range), the INI
 * parser that reads it (inih) with the checks of each type, the cross-key checks, and the queries of
 * the harness (thresholds, expected failures, given keys). Longer than 400 lines because the table
 * and the code that interprets it belong together: a key is added in one line here. */
#include "sph_case.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <math.h>
#include <matheval.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_error.h"

/* K_ORDERS: "metric=order, ..." (the stated convergence orders of a ladder) */
/* K_REAL: a finite number in its range; K_REAL_INF: the same or +inf (no limit: eta) */
/* K_INTLIST, K_REALLIST: at most SPH_CASE_LIST values separated by commas or spaces, each in the range */
enum key_type { K_STR, K_REAL, K_REAL_INF, K_INT, K_INTLIST, K_REALLIST, K_POINT, K_EXPR, K_EXPR_T, K_LIST, K_ORDERS };

typedef struct {
  const char *section, *key;
  enum key_type type;
  size_t offset;     /* into sph_case */
  const char *deflt; /* NULL: required */
  const char *choices; /* K_STR/K_LIST: "a|b|c"; NULL: any */
  double lo, hi;     /* K_REAL/K_INT: allowed range */
  int lo_open;       /* 1: lo excluded */
  size_t count;      /* K_INTLIST, K_REALLIST: offset of its length; K_STR: the field's size if not SPH_CASE_STR */
} case_key;

#define OFF(f) offsetof(sph_case, f)
#define INF HUGE_VAL
static const case_key keys[] = {
  {"case", "name", K_STR, OFF(name), NULL, NULL, 0, 0, 0, sizeof ((sph_case *)0)->name},
  {"case", "description", K_STR, OFF(description), "", NULL, 0, 0, 0, 0},
  {"case", "suites", K_LIST, OFF(suites), "", "quick|nightly|paper", 0, 0, 0, 0},
  {"geometry", "W", K_REAL, OFF(W), NULL, NULL, 0, INF, 1, 0},
  {"geometry", "H", K_REAL, OFF(H), NULL, NULL, 0, INF, 1, 0},
  {"geometry", "clamped", K_LIST, OFF(clamped_str), NULL, "bottom|right|top|left|none", 0, 0, 0, 0},
  {"material", "model", K_STR, OFF(model_str), NULL, "neo-hooke|maxwell", 0, 0, 0, 0},
  {"material", "rho0", K_REAL, OFF(rho0), NULL, NULL, 0, INF, 1, 0},
  {"material", "mu", K_REAL, OFF(mu), NULL, NULL, 0, INF, 1, 0},
  {"material", "k", K_REAL, OFF(k), NULL, NULL, 0, INF, 1, 0},
  {"material", "eta", K_REAL_INF, OFF(eta), "inf", NULL, 0, INF, 1, 0},
  {"initial", "ux", K_EXPR, OFF(ux), "0", NULL, 0, 0, 0, 0},
  {"initial", "uy", K_EXPR, OFF(uy), "0", NULL, 0, 0, 0, 0},
  {"initial", "vx", K_EXPR, OFF(vx), NULL, NULL, 0, 0, 0, 0},
  {"initial", "vy", K_EXPR, OFF(vy), NULL, NULL, 0, 0, 0, 0},
  {"time", "end", K_REAL, OFF(t_end), NULL, NULL, 0, INF, 1, 0},
  {"time", "output", K_REAL, OFF(dt_out), NULL, NULL, 0, INF, 1, 0},
  {"time", "cfl", K_REAL, OFF(cfl), "0.2", NULL, 0, 1, 1, 0},
  {"time", "dt", K_REAL, OFF(dt_fixed), "0", NULL, 0, INF, 0, 0},
  {"probes", "displacement", K_POINT, OFF(probe_u), NULL, NULL, 0, 0, 0, 0},
  {"probes", "stress", K_POINT, OFF(probe_s), NULL, NULL, 0, 0, 0, 0},
  {"sph", "particles", K_INTLIST, OFF(particles), NULL, NULL, 4, INF, 0, OFF(n_particles)},
  {"sph", "kernels", K_LIST, OFF(kernels), "corrected", "standard|corrected|corrected-fd", 0, 0, 0, 0},
  {"sph", "kernel", K_STR, OFF(kernel_str), "corrected", "standard|corrected|corrected-fd", 0, 0, 0, 0},
  {"sph", "kernel_function", K_STR, OFF(kernel_function), "cubic", "cubic|wendland-c2|wendland-c4|quintic", 0, 0, 0, 0},
  {"sph", "kh", K_REAL, OFF(kh), "1.3", NULL, 1, 2, 0, 0},
  {"sph", "fd_dh", K_REAL, OFF(fd_dh), "1e-6", NULL, 0, 0.1, 1, 0},
  {"sph", "hourglass", K_STR, OFF(hourglass_str), "force", "off|force|penalty", 0, 0, 0, 0},
  {"sph", "hg_coeff", K_REAL, OFF(hg_coeff), "1", NULL, 0, INF, 0, 0},
  {"sph", "clamp_layers", K_INT, OFF(clamp_layers), "0", NULL, 0, 8, 0, 0},
  {"sph", "deformation", K_STR, OFF(deformation_str), "referential", "referential|rate|updated", 0, 0, 0, 0},
  {"sph", "force", K_STR, OFF(force_str), "adjoint", "adjoint|collocation", 0, 0, 0, 0},
  {"sph", "skin", K_REAL, OFF(skin), "0.1", NULL, 0, 2, 0, 0},
  /* updated form: the principal stretch of the deformation since the last reference beyond which the
   * reference moves to the current configuration */
  {"sph", "update_stretch", K_REAL, OFF(update_stretch), "0.3", NULL, 0, 1, 1, 0},
  {"sph", "variants_kernels", K_LIST, OFF(variants_kernels), "standard, corrected, corrected-fd",
   "standard|corrected|corrected-fd", 0, 0, 0, 0},
  /* <form>-<smoothing>: the rate or updated form with [sph] smoothing = <smoothing> (alone: fixed h) */
  /* <form>-<smoothing>-band: with [sph] referential_band = variants_band (adjoint force only) */
  {"sph", "variants_deformation", K_LIST, OFF(variants_deformation),
   "referential, rate, rate-volume, rate-band, rate-volume-band, updated-volume",
   "referential|rate|rate-volume|rate-stretch|rate-band|rate-volume-band|rate-stretch-band|updated|updated-volume|"
   "updated-stretch", 0, 0, 0, 0},
  /* the band of the <form>-band variants and its unit (as referential_band_unit): 0.13 of the length holds
   * at 441-25921 on swing (README "Rate form") */
  {"sph", "variants_band", K_REAL, OFF(variants_band), "0.13", NULL, 0, 1000, 1, 0},
  {"sph", "variants_band_unit", K_STR, OFF(variants_band_unit_str), "length", "h|length", 0, 0, 0, 0},
  {"sph", "variants_force", K_LIST, OFF(variants_force), "adjoint, collocation", "adjoint|collocation", 0, 0, 0, 0},
  {"sph", "operator", K_STR, OFF(operator_str), "auto", "auto|general", 0, 0, 0, 0},
  {"sph", "rate_update", K_STR, OFF(rate_update_str), "linear", "linear|exp", 0, 0, 0, 0},
  /* rate form: the current kernels rebuilt at every right-hand side (rhs) or at the first of each step (step) */
  {"sph", "rate_kernels", K_STR, OFF(rate_kernels_str), "rhs", "rhs|step", 0, 0, 0, 0},
  {"sph", "smoothing", K_STR, OFF(smoothing_str), "fixed", "fixed|volume|stretch", 0, 0, 0, 0},
  /* rate form: rows within referential_band (h or length, below; reference distance) of the set keep the
   * reference kernels; 0: none */
  {"sph", "referential_band", K_REAL, OFF(referential_band), "0", NULL, 0, 1000, 0, 0},
  {"sph", "referential_band_set", K_STR, OFF(referential_band_set_str), "corners", "corners|clamped", 0, 0, 0, 0},
  /* the unit of referential_band: h (the band shrinks with the lattice) or length (a reference distance) */
  {"sph", "referential_band_unit", K_STR, OFF(referential_band_unit_str), "h", "h|length", 0, 0, 0, 0},
  {"sph", "traction", K_STR, OFF(traction_str), "operator", "operator|trapezoid", 0, 0, 0, 0},
  {"fem", "meshes", K_INTLIST, OFF(meshes), "10, 20", NULL, 1, INF, 0, OFF(n_meshes)},
  {"fem", "paper_mesh", K_INT, OFF(paper_mesh), "7", NULL, 1, INF, 0, 0},
  {"fem", "paper_steps", K_INT, OFF(paper_steps), "400", NULL, 1, INF, 0, 0},
  {"fem", "scheme", K_STR, OFF(scheme), "euler", "euler|newmark|midpoint", 0, 0, 0, 0},
  /* how make reference makes the gold (reference/CMakeLists.txt): two-level: reference/gold-two-level;
   * study: reference/study, on the levels m:N of gold_levels with the quadrature gold_quad when given, and
   * with gold_graded_levels a graded ladder too (gold_grading towards the corners gold_graded_corners) */
  {"fem", "gold", K_STR, OFF(fem_gold), "study", "study|two-level", 0, 0, 0, 0},
  {"fem", "gold_levels", K_STR, OFF(fem_gold_levels), "", NULL, 0, 0, 0, 0},
  {"fem", "gold_quad", K_STR, OFF(fem_gold_quad), "2", "2|5|s", 0, 0, 0, 0},
  {"fem", "gold_graded_levels", K_STR, OFF(fem_gold_graded_levels), "", NULL, 0, 0, 0, 0},
  {"fem", "gold_grading", K_REAL, OFF(fem_gold_grading), "3", NULL, 1, 1000, 0, 0},
  {"fem", "gold_graded_corners", K_INT, OFF(fem_gold_graded_corners), "15", NULL, 1, 15, 0, 0},
  {"fem", "steps", K_INT, OFF(steps), "400", NULL, 1, INF, 0, 0},
  /* Newton's linear solver and when its tangent is assembled (reference/hyper.edp) */
  {"fem", "linear_solver", K_STR, OFF(fem_linear_solver), "cg", "cg|umfpack", 0, 0, 0, 0},
  {"fem", "tangent", K_STR, OFF(fem_tangent), "step", "step|keep", 0, 0, 0, 0},
  {"fem", "newton_tol", K_REAL, OFF(newton_tol), "1e-10", NULL, 0, 1, 1, 0},
  {"fem", "newton_max", K_INT, OFF(newton_max), "25", NULL, 1, 1000, 0, 0},
  {"ladder", "particles", K_INTLIST, OFF(ladder_particles), "", NULL, 4, INF, 0, OFF(n_ladder_particles)},
  {"ladder", "long_particles", K_INTLIST, OFF(ladder_long), "", NULL, 4, INF, 0, OFF(n_ladder_long)},
  {"ladder", "kernels", K_LIST, OFF(ladder_kernels), "corrected", "standard|corrected|corrected-fd", 0, 0, 0, 0},
  {"ladder", "meshes", K_INTLIST, OFF(ladder_meshes), "", NULL, 1, INF, 0, OFF(n_ladder_meshes)},
  {"ladder", "steps", K_INTLIST, OFF(ladder_steps), "", NULL, 1, INF, 0, OFF(n_ladder_steps)},
  {"ladder", "grading", K_STR, OFF(ladder_grading), "", NULL, 0, 0, 0, 0},
  {"ladder", "expected", K_ORDERS, OFF(ladder_expected), "", NULL, 0, 0, 0, 0},
  {"ladder", "fem_expected", K_ORDERS, OFF(ladder_fem_expected), "", NULL, 0, 0, 0, 0},
  {"ladder", "fit_from", K_INT, OFF(ladder_fit_from), "0", NULL, 0, INF, 0, 0},
  {"period", "component", K_STR, OFF(period_component), "none", "none|ux|uy", 0, 0, 0, 0},
  {"period", "theory", K_STR, OFF(period_theory), "none", "none|euler-bernoulli", 0, 0, 0, 0},
  {"fields", "nx", K_INT, OFF(fields_nx), "0", NULL, 0, INF, 0, 0},
  {"fields", "ny", K_INT, OFF(fields_ny), "0", NULL, 0, INF, 0, 0},
  {"fields", "every", K_INT, OFF(fields_every), "1", NULL, 1, INF, 0, 0},
  {"fields", "maps", K_REALLIST, OFF(fields_maps), "", NULL, 0, INF, 0, OFF(n_fields_maps)},
  {"fields", "corner_radius", K_REAL, OFF(fields_corner_radius), "0", NULL, 0, INF, 0, 0},
#define EXACT_MODE(k)                                                                                   \
  {"exact", "ux." #k, K_EXPR, OFF(ex_ux[k - 1]), "", NULL, 0, 0, 0, 0},                                      \
      {"exact", "uy." #k, K_EXPR, OFF(ex_uy[k - 1]), "", NULL, 0, 0, 0, 0},                                  \
      {"exact", "s." #k, K_EXPR_T, OFF(ex_s[k - 1]), "", NULL, 0, 0, 0, 0}
  EXACT_MODE(1), EXACT_MODE(2), EXACT_MODE(3), EXACT_MODE(4),
#undef EXACT_MODE
};
#define NKEYS (sizeof keys / sizeof keys[0])
_Static_assert(NKEYS <= SPH_CASE_NKEYS, "SPH_CASE_NKEYS is smaller than the schema");

/* Threshold keys <metric>[.<particles>] */
const char *const sph_case_metrics[] = {"e_u",   "e_u_rms", "e_sigma", "drift",  "balance", "hg",     "eu_l2",
                                        "eu_max", "ev_l2",  "ev_max",  "es_l2", "es_max",  "period",
                                        "period_spread", "amp_decay", "eu_field", "ev_field", "esigma_field",
                                        "eu_field_max", "ev_field_max", "esigma_field_max", NULL};

typedef struct {
  sph_case *c;
  const char *file;
  int line;
  int *seen; /* c->key_line */
  int rc;
  int window_line, expect_fail_line;
} parse_ctx;

static int in_choices(const char *choices, const char *word, size_t len)
{
  const char *p = choices;
  while (*p) {
    const char *q = strchr(p, '|');
    size_t n = q ? (size_t)(q - p) : strlen(p);
    if (n == len && strncmp(p, word, len) == 0)
      return 1;
    if (!q)
      break;
    p = q + 1;
  }
  return 0;
}

static const char *trim(char *s)
{
  while (isspace((unsigned char)*s))
    s++;
  char *e = s + strlen(s);
  while (e > s && isspace((unsigned char)e[-1]))
    *--e = '\0';
  return s;
}

static int parse_real(const char *v, double *out)
{
  char *end;
  errno = 0;
  double x = strtod(v, &end);
  while (isspace((unsigned char)*end))
    end++;
  if (end == v || *end || errno == ERANGE || isnan(x))
    return -1;
  *out = x;
  return 0;
}

static int parse_int(const char *v, int *out)
{
  char *end;
  errno = 0;
  long x = strtol(v, &end, 10);
  while (isspace((unsigned char)*end))
    end++;
  if (end == v || *end || errno == ERANGE || x < -2147483647L || x > 2147483647L)
    return -1;
  *out = (int)x;
  return 0;
}

/* The characters of libmatheval's grammar; its lexer drops (and prints) any other, so that
 * "0.5*Y²" would run as 0.5*Y. */
static const char expr_chars[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_.+-*/^() \t";

/* 0: a valid expression in the variables named in vars ("X|Y" or "t"); -1: invalid; -2: other variables;
 * -3 - i: a character libmatheval would ignore at position i */
static int check_expr(const char *v, const char *vars)
{
  const size_t stray = strspn(v, expr_chars);
  if (v[stray])
    return -3 - (int)stray;
  void *ev = evaluator_create((char *)v);
  if (!ev)
    return -1;
  char **names;
  int n, bad = 0;
  evaluator_get_variables(ev, &names, &n);
  for (int i = 0; i < n; i++)
    if (!in_choices(vars, names[i], strlen(names[i])))
      bad = 1;
  evaluator_destroy(ev);
  return bad ? -2 : 0;
}

/* "file:line" of the value being parsed, or "file" for values from the command line and defaults */
static const char *ctx_where(const parse_ctx *ctx)
{
  static _Thread_local char buf[SPH_CASE_STR + 32];
  if (ctx->line > 0)
    snprintf(buf, sizeof buf, "%s:%d", ctx->file, ctx->line);
  else
    snprintf(buf, sizeof buf, "%s", ctx->file);
  return buf;
}
#define WHERE(ctx) ctx_where(ctx)

static int set_value(parse_ctx *ctx, const case_key *k, const char *value)
{
  char buf[SPH_CASE_STR];
  if (strlen(value) >= sizeof buf)
    return sph_error(SPH_EINVAL, "%s: [%s] %s: value longer than %d characters", WHERE(ctx),
                     k->section, k->key, SPH_CASE_STR - 1);
  strcpy(buf, value);
  const char *v = trim(buf);
  char *dst = (char *)ctx->c + k->offset;
  switch (k->type) {
  case K_ORDERS: {
    char tmp[SPH_CASE_STR];
    strcpy(tmp, v);
    for (char *tok = strtok(tmp, ", "); tok; tok = strtok(NULL, ", ")) {
      const char *eq = strchr(tok, '=');
      double x;
      if (!eq || eq == tok || parse_real(eq + 1, &x) || !(x > 0))
        return sph_error(SPH_EINVAL, "%s: [%s] %s: '%s' is not metric=order with a positive order", WHERE(ctx),
                         k->section, k->key, tok);
    }
    strcpy(dst, v);
    return SPH_OK;
  }
  case K_STR:
    if (k->count && strlen(v) >= k->count)
      return sph_error(SPH_EINVAL, "%s: [%s] %s: longer than %zu characters", WHERE(ctx), k->section, k->key,
                       k->count - 1);
    if (k->choices && !in_choices(k->choices, v, strlen(v)))
      return sph_error(SPH_EINVAL, "%s: [%s] %s = '%s': expected one of %s", WHERE(ctx), k->section,
                       k->key, v, k->choices);
    if (!k->choices && !*v && !(k->deflt && !*k->deflt))
      return sph_error(SPH_EINVAL, "%s: [%s] %s is empty", WHERE(ctx), k->section, k->key);
    strcpy(dst, v);
    return SPH_OK;
  case K_LIST: {
    const char *p = v;
    while (*p) {
      while (*p == ' ' || *p == ',')
        p++;
      size_t n = strcspn(p, ", ");
      if (n && !in_choices(k->choices, p, n))
        return sph_error(SPH_EINVAL, "%s: [%s] %s: '%.*s' is not one of %s", WHERE(ctx), k->section,
                         k->key, (int)n, p, k->choices);
      p += n;
    }
    strcpy(dst, v);
    return SPH_OK;
  }
  case K_EXPR:
  case K_EXPR_T: {
    const char *vars = k->type == K_EXPR ? "X|Y" : "t";
    if (!*v && k->deflt && !*k->deflt) { /* an optional expression left empty */
      *dst = '\0';
      return SPH_OK;
    }
    int e = check_expr(v, vars);
    if (e <= -3)
      return sph_error(SPH_EINVAL, "%s: [%s] %s = '%s': character %d (byte 0x%02x) is not part of an expression "
                       "(letters, digits, _ . + - * / ^ ( ) and spaces)", WHERE(ctx), k->section, k->key, v, -e - 2,
                       (unsigned char)v[-e - 3]);
    if (e == -1)
      return sph_error(SPH_EINVAL, "%s: [%s] %s = '%s': not a valid expression", WHERE(ctx), k->section,
                       k->key, v);
    if (e == -2)
      return sph_error(SPH_EINVAL, "%s: [%s] %s = '%s': only the variable%s allowed", WHERE(ctx),
                       k->section, k->key, v, k->type == K_EXPR ? "s X and Y are" : " t is");
    strcpy(dst, v);
    return SPH_OK;
  }
  case K_REAL:
  case K_REAL_INF: {
    double x;
    if (parse_real(v, &x))
      return sph_error(SPH_EINVAL, "%s: [%s] %s = '%s': not a number", WHERE(ctx), k->section, k->key, v);
    if (!isfinite(x) && !(k->type == K_REAL_INF && x > 0))
      return sph_error(SPH_EINVAL, "%s: [%s] %s = '%s': not a finite number", WHERE(ctx), k->section, k->key, v);
    if ((k->lo_open ? !(x > k->lo) : !(x >= k->lo)) || !(x <= k->hi))
      return sph_error(SPH_EINVAL, "%s: [%s] %s = %g: must lie in %c%g, %g]", WHERE(ctx), k->section,
                       k->key, x, k->lo_open ? '(' : '[', k->lo, k->hi);
    *(double *)dst = x;
    return SPH_OK;
  }
  case K_INT: {
    int x;
    if (parse_int(v, &x) || x < k->lo || x > k->hi)
      return sph_error(SPH_EINVAL, "%s: [%s] %s = '%s': expected an integer in [%g, %g]", WHERE(ctx),
                       k->section, k->key, v, k->lo, k->hi);
    *(int *)dst = x;
    return SPH_OK;
  }
  case K_INTLIST:
  case K_REALLIST:
  case K_POINT: {
    char tmp[SPH_CASE_STR];
    strcpy(tmp, v);
    int n = 0;
    for (char *tok = strtok(tmp, ", "); tok; tok = strtok(NULL, ", ")) {
      if (k->type == K_POINT) {
        double x;
        if (n >= 2 || parse_real(tok, &x))
          return sph_error(SPH_EINVAL, "%s: [%s] %s = '%s': expected two numbers 'X, Y'", WHERE(ctx),
                           k->section, k->key, v);
        ((double *)dst)[n++] = x;
      } else if (k->type == K_REALLIST) {
        double x;
        if (n >= SPH_CASE_LIST || parse_real(tok, &x) || !isfinite(x) || x < k->lo || x > k->hi)
          return sph_error(SPH_EINVAL, "%s: [%s] %s: '%s' is not a number in [%g, %g] (at most %d values)",
                           WHERE(ctx), k->section, k->key, tok, k->lo, k->hi, SPH_CASE_LIST);
        ((double *)dst)[n++] = x;
      } else {
        int x;
        if (n >= SPH_CASE_LIST || parse_int(tok, &x) || x < k->lo)
          return sph_error(SPH_EINVAL, "%s: [%s] %s: '%s' is not an integer >= %g (at most %d values)",
                           WHERE(ctx), k->section, k->key, tok, k->lo, SPH_CASE_LIST);
        ((int *)dst)[n++] = x;
      }
    }
    if (k->type == K_POINT && n != 2)
      return sph_error(SPH_EINVAL, "%s: [%s] %s = '%s': expected two numbers 'X, Y'", WHERE(ctx),
                       k->section, k->key, v);
    if (n == 0 && !(k->type != K_POINT && k->deflt && !*k->deflt))
      return sph_error(SPH_EINVAL, "%s: [%s] %s is empty", WHERE(ctx), k->section, k->key);
    if (k->type != K_POINT)
      *(int *)((char *)ctx->c + k->count) = n;
    return SPH_OK;
  }
  }
  return SPH_EINVAL;
}

static int set_threshold(parse_ctx *ctx, const char *key, const char *value)
{
  sph_case *c = ctx->c;
  char buf[SPH_CASE_STR];
  snprintf(buf, sizeof buf, "%s", value);
  const char *v = trim(buf);
  if (strcmp(key, "window") == 0) { /* compare only over t <= window (where the gold is converged) */
    double w;
    if (ctx->window_line)
      return sph_error(SPH_EINVAL, "%s: [thresholds] window set twice", WHERE(ctx));
    if (parse_real(v, &w) || !(w > 0) || !isfinite(w))
      return sph_error(SPH_EINVAL, "%s: [thresholds] window = '%s': expected a positive time", WHERE(ctx), v);
    c->window = w;
    ctx->window_line = ctx->line ? ctx->line : -1;
    return SPH_OK;
  }
  if (strcmp(key, "expect_fail") == 0) {
    static const case_key kk = {"thresholds", "expect_fail", K_LIST, OFF(expect_fail), "", "standard|corrected|corrected-fd",
                                0, 0, 0, 0};
    if (ctx->expect_fail_line)
      return sph_error(SPH_EINVAL, "%s: [thresholds] expect_fail set twice", WHERE(ctx));
    ctx->expect_fail_line = ctx->line ? ctx->line : -1;
    return set_value(ctx, &kk, v);
  }
  size_t n = strcspn(key, ".");
  int known = 0;
  for (size_t i = 0; sph_case_metrics[i]; i++)
    if (strlen(sph_case_metrics[i]) == n && strncmp(key, sph_case_metrics[i], n) == 0)
      known = 1;
  int res = 0;
  if (!known || (key[n] == '.' && (parse_int(key + n + 1, &res) || res < 4)))
    return sph_error(SPH_EINVAL,
                     "%s: [thresholds] unknown key '%s' (expected <metric>[.<particles>], metric one of "
                     "e_u, e_u_rms, e_sigma, drift, balance, hg, eu_l2, eu_max, ev_l2, ev_max, es_l2, es_max, "
                     "period, period_spread, amp_decay, eu_field, ev_field, esigma_field, eu_field_max, ev_field_max, "
                     "esigma_field_max; "
                     "or expect_fail, window)",
                     WHERE(ctx), key);
  double x;
  if (parse_real(v, &x) || !(x > 0) || !isfinite(x))
    return sph_error(SPH_EINVAL, "%s: [thresholds] %s = '%s': expected a positive number", WHERE(ctx), key, v);
  for (int i = 0; i < c->n_thresholds; i++)
    if (strlen(c->thresholds[i].metric) == n && !strncmp(c->thresholds[i].metric, key, n) &&
        c->thresholds[i].particles == res)
      return sph_error(SPH_EINVAL, "%s: [thresholds] %s set twice", WHERE(ctx), key);
  if (c->n_thresholds == SPH_CASE_THRESHOLDS)
    return sph_error(SPH_EINVAL, "%s: [thresholds] more than %d thresholds", WHERE(ctx), SPH_CASE_THRESHOLDS);
  sph_case_threshold_entry *t = &c->thresholds[c->n_thresholds++];
  snprintf(t->metric, sizeof t->metric, "%.*s", (int)n, key);
  t->particles = res;
  t->bound = x;
  return SPH_OK;
}

static int apply(parse_ctx *ctx, const char *section, const char *key, const char *value)
{
  if (strcmp(section, "thresholds") == 0)
    return set_threshold(ctx, key, value);
  int known_section = 0;
  for (size_t i = 0; i < NKEYS; i++) {
    if (strcmp(keys[i].section, section))
      continue;
    known_section = 1;
    if (strcmp(keys[i].key, key))
      continue;
    if (ctx->seen[i] > 0 && ctx->line > 0)
      return sph_error(SPH_EINVAL, "%s: [%s] %s set twice (first at line %d)", WHERE(ctx), section, key,
                       ctx->seen[i]);
    int rc = set_value(ctx, &keys[i], value);
    if (!rc)
      ctx->seen[i] = ctx->line > 0 ? ctx->line : -1;
    return rc;
  }
  if (!known_section)
    return sph_error(SPH_EINVAL, "%s: unknown section [%s]", WHERE(ctx), section);
  return sph_error(SPH_EINVAL, "%s: unknown key '%s' in section [%s]", WHERE(ctx), key, section);
}

static int ini_cb(void *user, const char *section, const char *key, const char *value)
{
  parse_ctx *ctx = user;
  if (ctx->rc)
    return 0;
  ctx->rc = apply(ctx, section, key, value);
  return ctx->rc == SPH_OK;
}

typedef struct {
  FILE *f;
  parse_ctx *ctx;
} reader_ctx;

/* One line for inih, whose buffer holds num - 1 characters: the rest of a longer comment line is
 * skipped; any other longer line stops the parse with an error (inih would read its tail as the
 * next line). */
static char *ini_read_line(char *str, int num, void *stream)
{
  reader_ctx *r = stream;
  char *s = fgets(str, num, r->f);
  if (!s)
    return NULL;
  r->ctx->line++;
  const size_t len = strlen(s);
  if (len == 0 || s[len - 1] == '\n' || feof(r->f))
    return s;
  const char *p = s + strspn(s, " \t");
  if (*p != ';' && *p != '#') {
    r->ctx->rc = sph_error(SPH_EINVAL, "%s:%d: line longer than %d characters (only a comment may be longer)",
                           r->ctx->file, r->ctx->line, num - 2);
    return NULL;
  }
  int ch;
  while ((ch = fgetc(r->f)) != EOF && ch != '\n')
    ;
  s[len - 1] = '\n';
  return s;
}

/* "file:line" of a key, or where else its value came from (seen: the key lines) */
static const char *where_of(const char *file, const int *seen, const char *section, const char *key, char *buf,
                            size_t len)
{
  snprintf(buf, len, "%s", file);
  for (size_t i = 0; i < NKEYS; i++)
    if (!strcmp(keys[i].section, section) && !strcmp(keys[i].key, key)) {
      if (seen[i] > 0)
        snprintf(buf, len, "%s:%d", file, seen[i]);
      else
        snprintf(buf, len, "%s (%s)", file, seen[i] < 0 ? "set on the command line" : "default");
    }
  return buf;
}

static const char *key_where(const parse_ctx *ctx, const char *section, const char *key)
{
  static _Thread_local char buf[SPH_CASE_STR + 32];
  return where_of(ctx->file, ctx->seen, section, key, buf, sizeof buf);
}

const char *sph_case_where(const sph_case *c, const char *section, const char *key, char *buf, size_t len)
{
  return where_of(c->path, c->key_line, section, key, buf, len);
}

/* 1 if a key of section was given (in the file or with --set) */
static int section_given(const parse_ctx *ctx, const char *section)
{
  for (size_t i = 0; i < NKEYS; i++)
    if (ctx->seen[i] && !strcmp(keys[i].section, section))
      return 1;
  return 0;
}

/* [exact]: complete modes, no [initial] (u* gives the initial state), what the exact case needs */
static int check_exact(parse_ctx *ctx)
{
  sph_case *c = ctx->c;
  c->exact_modes = 0;
  if (!section_given(ctx, "exact"))
    return SPH_OK;
  for (int k = 0; k < SPH_EXACT_MODES; k++) {
    const char *f[3] = {c->ex_ux[k], c->ex_uy[k], c->ex_s[k]}, *name[3] = {"ux", "uy", "s"};
    const int given = *f[0] || *f[1] || *f[2];
    for (int j = 0; j < 3 && given; j++)
      if (!*f[j])
        return sph_error(SPH_EINVAL, "%s: [exact] mode %d has no %s.%d (each mode needs ux.%d, uy.%d and s.%d)",
                         ctx->file, k + 1, name[j], k + 1, k + 1, k + 1, k + 1);
    if (given)
      c->exact_mode[c->exact_modes++] = k;
  }
  if (!c->exact_modes)
    return sph_error(SPH_EINVAL, "%s: [exact] gives no mode (keys ux.k, uy.k, s.k)", ctx->file);
  for (size_t i = 0; i < NKEYS; i++)
    if (ctx->seen[i] && !strcmp(keys[i].section, "initial"))
      return sph_error(SPH_EINVAL, "%s: [initial] %s given in an exact case: it starts from u*(X, 0) of [exact]",
                       key_where(ctx, "initial", keys[i].key), keys[i].key);
  if (c->model != SPH_MODEL_NEOHOOKE)
    return sph_error(SPH_EINVAL, "%s: [exact] needs [material] model = neo-hooke (the body force is Div P(F*) "
                     "of a material without state)", key_where(ctx, "material", "model"));
  if (c->clamp_layers)
    return sph_error(SPH_EINVAL, "%s: [exact] needs [sph] clamp_layers = 0", key_where(ctx, "sph", "clamp_layers"));
  return SPH_OK;
}

/* [fields]: no grid (0 x 0) or at least 2 x 2 points; each map time a field time k dt_out, k a multiple
 * of every, within 1e-9 relative, in [0, end] */
static int check_fields(parse_ctx *ctx)
{
  const sph_case *c = ctx->c;
  const int nx = c->fields_nx, ny = c->fields_ny;
  if ((nx == 0) != (ny == 0) || (nx && (nx < 2 || ny < 2))) {
    const char *bad = nx == 1 ? "nx" : ny == 1 ? "ny" : nx == 0 ? "ny" : "nx"; /* the one given */
    return sph_error(SPH_EINVAL, "%s: [fields] nx = %d, ny = %d: both 0 (no field comparison) or both >= 2",
                     key_where(ctx, "fields", bad), nx, ny);
  }
  if (c->n_fields_maps && !nx)
    return sph_error(SPH_EINVAL, "%s: [fields] maps given without a field grid ([fields] nx, ny)",
                     key_where(ctx, "fields", "maps"));
  const double step = c->fields_every * c->dt_out;
  for (int i = 0; i < c->n_fields_maps; i++) {
    const double t = c->fields_maps[i], k = nearbyint(t / c->dt_out);
    const double tol = 1e-9 * fmax(fabs(t), c->dt_out);
    /* a map time after the end is allowed: a run shortened with --end does not reach it, and has no map */
    if (!(t >= -tol) || fabs(t - k * c->dt_out) > tol || fmod(k, c->fields_every) != 0)
      return sph_error(SPH_EINVAL,
                       "%s: [fields] maps: %g is not a field time (a multiple >= 0 of every x output = %d x %g = "
                       "%g)",
                       key_where(ctx, "fields", "maps"), t, c->fields_every, c->dt_out, step);
  }
  return SPH_OK;
}

/* [fem] key = "m:N m:N ...": whole numbers, mesh 1 .. 1e5, steps 1 .. 1e8, separated by spaces; "" none */
static int levels_check(parse_ctx *ctx, const char *key, const char *levels)
{
  for (const char *p = levels; *p;) {
    char *end;
    errno = 0;
    const long m = strtol(p, &end, 10), n = *end == ':' ? strtol(end + 1, &end, 10) : 0;
    if (errno || m < 1 || m > 100000 || n < 1 || n > 100000000 || (*end && *end != ' '))
      return sph_error(SPH_EINVAL, "%s: [fem] %s = '%s': expected levels m:N (mesh m >= 1, steps N >= 1) "
                       "separated by spaces", key_where(ctx, "fem", key), key, levels);
    p = end + strspn(end, " ");
  }
  return SPH_OK;
}

/* Cross-key checks: geometry, probes and grids (SPEC section 2). */
static int check_case(parse_ctx *ctx)
{
  sph_case *c = ctx->c;
  int rc;
  for (int e = 0; e < 4; e++)
    c->clamped[e] = 0;
  static const char *const edge[] = {"bottom", "right", "top", "left"};
  for (int e = 0; e < 4; e++)
    c->clamped[e] = strstr(c->clamped_str, edge[e]) != NULL;
  c->free_body = !c->clamped[0] && !c->clamped[1] && !c->clamped[2] && !c->clamped[3];
  c->model = strcmp(c->model_str, "maxwell") == 0 ? SPH_MODEL_MAXWELL : SPH_MODEL_NEOHOOKE;
  c->kernel = !strcmp(c->kernel_str, "standard") ? 0 : !strcmp(c->kernel_str, "corrected") ? 1 : 2;
  c->hourglass = !strcmp(c->hourglass_str, "off") ? SPH_HG_OFF
                 : !strcmp(c->hourglass_str, "force") ? SPH_HG_FORCE
                                                      : SPH_HG_PENALTY;
  c->deformation = !strcmp(c->deformation_str, "rate")      ? SPH_DEFORMATION_RATE
                   : !strcmp(c->deformation_str, "updated") ? SPH_DEFORMATION_UPDATED
                                                            : SPH_DEFORMATION_REFERENTIAL;
  c->force = !strcmp(c->force_str, "collocation") ? SPH_FORCE_COLLOCATION : SPH_FORCE_ADJOINT;
  c->rate_exp = !strcmp(c->rate_update_str, "exp");
  c->rate_kernels_step = !strcmp(c->rate_kernels_str, "step");
  c->operator_general = !strcmp(c->operator_str, "general");
  c->smoothing = !strcmp(c->smoothing_str, "volume")    ? SPH_SMOOTHING_VOLUME
                 : !strcmp(c->smoothing_str, "stretch") ? SPH_SMOOTHING_STRETCH
                                                        : SPH_SMOOTHING_FIXED;
  c->referential_band_corners = !strcmp(c->referential_band_set_str, "corners");
  c->referential_band_length = !strcmp(c->referential_band_unit_str, "length");
  c->traction_operator = !strcmp(c->traction_str, "operator");
  if ((rc = levels_check(ctx, "gold_levels", c->fem_gold_levels)) ||
      (rc = levels_check(ctx, "gold_graded_levels", c->fem_gold_graded_levels)))
    return rc;
  if (c->fem_gold_levels[0] && strcmp(c->fem_gold, "study"))
    return sph_error(SPH_EINVAL, "%s: [fem] gold_levels needs gold = study", key_where(ctx, "fem", "gold_levels"));
  if (c->fem_gold_graded_levels[0] && !c->fem_gold_levels[0])
    return sph_error(SPH_EINVAL, "%s: [fem] gold_graded_levels needs gold_levels (the uniform ladder)",
                     key_where(ctx, "fem", "gold_graded_levels"));
  /* the name enters file names, CSV keys and gnuplot's quoted strings: one word of letters, digits, . _ + - */
  if (!c->name[0] || c->name[strspn(c->name, "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789._+-")] ||
      c->name[0] == '.' || c->name[0] == '-')
    return sph_error(SPH_EINVAL,
                     "%s: [case] name = '%s': a case name is one word of letters, digits and . _ + -, not beginning "
                     "with . or -",
                     key_where(ctx, "case", "name"), c->name);
  const double *pr[2] = {c->probe_u, c->probe_s};
  const char *pk[2] = {"displacement", "stress"};
  for (int i = 0; i < 2; i++) {
    const double tol = 1e-12 * (c->W + c->H);
    if (pr[i][0] < -tol || pr[i][0] > c->W + tol || pr[i][1] < -tol || pr[i][1] > c->H + tol)
      return sph_error(SPH_EINVAL, "%s: [probes] %s = %g, %g lies outside the body [0, %g] x [0, %g]",
                       key_where(ctx, "probes", pk[i]), pk[i], pr[i][0], pr[i][1], c->W, c->H);
  }
  for (int i = 0; i < c->n_particles; i++) {
    int nx, ny;
    if (sph_case_grid(c, c->particles[i], &nx, &ny))
      return sph_error(SPH_EINVAL, "%s: [sph] particles: %s", key_where(ctx, "sph", "particles"),
                       sph_error_message());
  }
  const double r = c->t_end / c->dt_out;
  if (!(r <= SPH_CASE_MAX_OUTPUTS))
    return sph_error(SPH_EINVAL, "%s: [time] end / output = %g output intervals, more than %g",
                     key_where(ctx, "time", "end"), r, (double)SPH_CASE_MAX_OUTPUTS);
  if (fabs(r - nearbyint(r)) > 1e-9 * r)
    return sph_error(SPH_EINVAL, "%s: [time] end = %g is not a whole number of output intervals (%g)",
                     key_where(ctx, "time", "end"), c->t_end, c->dt_out);
  rc = check_fields(ctx);
  return rc ? rc : check_exact(ctx);
}

int sph_case_load(sph_case *c, const char *path, int n_set, char *const *set)
{
  FILE *f = fopen(path, "r");
  if (!f) {
    memset(c, 0, sizeof *c);
    return sph_error(SPH_EIO, "%s: cannot open case file: %s", path, strerror(errno));
  }
  const int rc = sph_case_load_stream(c, f, path, n_set, set);
  fclose(f);
  return rc;
}

int sph_case_load_stream(sph_case *c, FILE *f, const char *path, int n_set, char *const *set)
{
  memset(c, 0, sizeof *c);
  snprintf(c->path, sizeof c->path, "%s", path);
  c->window = NAN;
  parse_ctx ctx = {.c = c, .file = path, .seen = c->key_line};
  reader_ctx rd = {f, &ctx};
  int rc = ini_parse_stream(ini_read_line, &rd, ini_cb, &ctx);
  if (ctx.rc)
    return ctx.rc;
  if (rc)
    return sph_error(SPH_EINVAL, "%s:%d: syntax error (expected [section] or key = value)", path, rc);
  for (int i = 0; i < n_set; i++) {
    char sec[64], key[64];
    const char *dot = strchr(set[i], '.'), *eq = strchr(set[i], '=');
    ctx.file = "command line (--set)";
    ctx.line = 0;
    if (!dot || !eq || dot > eq || (size_t)(dot - set[i]) >= sizeof sec || (size_t)(eq - dot - 1) >= sizeof key)
      return sph_error(SPH_EINVAL, "--set '%s': expected section.key=value", set[i]);
    snprintf(sec, sizeof sec, "%.*s", (int)(dot - set[i]), set[i]);
    snprintf(key, sizeof key, "%.*s", (int)(eq - dot - 1), dot + 1);
    rc = apply(&ctx, trim(sec), trim(key), eq + 1);
    if (rc)
      return rc;
  }
  ctx.file = path;
  parse_ctx dflt = ctx;
  dflt.file = "built-in default";
  for (size_t i = 0; i < NKEYS; i++) {
    if (ctx.seen[i])
      continue;
    const char *deflt = keys[i].deflt;
    if (!deflt && !strcmp(keys[i].section, "initial") && section_given(&ctx, "exact"))
      deflt = "0"; /* an exact case takes its initial state from u* */
    if (!deflt)
      return sph_error(SPH_EINVAL, "%s: missing required key '%s' in section [%s]", path, keys[i].key,
                       keys[i].section);
    dflt.line = 0;
    rc = set_value(&dflt, &keys[i], deflt);
    if (rc)
      return rc;
  }
  return check_case(&ctx);
}

int sph_case_grid(const sph_case *c, int n, int *nx, int *ny)
{
  /* dx = W/(x-1) = H/(y-1) with x y = n: r x^2 + (1 - r) x - n = 0, r = H/W; the spacing of x columns
   * falls and that of y = n/x rows grows with x, so the root is the only candidate (and its
   * neighbours, for rounding) */
  const double r = c->H / c->W, root = (r - 1.0 + sqrt((1.0 - r) * (1.0 - r) + 4.0 * r * n)) / (2.0 * r);
  for (long x = (long)floor(root) - 2; x <= (long)floor(root) + 2; x++) {
    if (x < 2 || x > n / 2 || n % x)
      continue;
    const long y = n / x;
    const double dx = c->W / (double)(x - 1), dy = c->H / (double)(y - 1);
    if (y >= 2 && fabs(dx - dy) <= 1e-10 * dx) {
      *nx = (int)x;
      *ny = (int)y;
      return SPH_OK;
    }
  }
  return sph_error(SPH_EINVAL, "%d particles do not form a grid of at least 2 x 2 with equal spacing on %g x %g",
                   n, c->W, c->H);
}

void sph_case_print(const sph_case *c, void *file)
{
  FILE *f = file;
  fprintf(f, "# case: %s\n# case_file: %s\n", c->name, c->path);
  fprintf(f, "# W: %.17g\n# H: %.17g\n# clamped: %s\n", c->W, c->H, c->clamped_str);
  fprintf(f, "# material: %s\n# rho0: %.17g\n# mu: %.17g\n# k: %.17g\n# eta: %.17g\n", c->model_str, c->rho0,
          c->mu, c->k, c->eta);
  fprintf(f, "# init_ux: %s\n# init_uy: %s\n# init_vx: %s\n# init_vy: %s\n", c->ux, c->uy, c->vx, c->vy);
  fprintf(f, "# t_end: %.17g\n# dt_out: %.17g\n# cfl: %.17g\n# dt_fixed: %.17g\n", c->t_end, c->dt_out, c->cfl,
          c->dt_fixed);
  fprintf(f, "# probe_displacement: %.17g, %.17g\n# probe_stress: %.17g, %.17g\n", c->probe_u[0], c->probe_u[1],
          c->probe_s[0], c->probe_s[1]);
  fprintf(f, "# kernel: %s\n# kh: %.17g\n# fd_dh: %.17g\n# hourglass: %s\n# hg_coeff: %.17g\n# clamp_layers: %d\n",
          c->kernel_str, c->kh, c->fd_dh, c->hourglass_str, c->hg_coeff, c->clamp_layers);
  fprintf(f, "# kernel_function: %s\n", c->kernel_function);
  fprintf(f, "# deformation: %s\n# force: %s\n# skin: %.17g\n# rate_update: %s\n# rate_kernels: %s\n", c->deformation_str,
          c->force_str, c->skin, c->rate_update_str, c->rate_kernels_str);
  fprintf(f, "# operator: %s\n", c->operator_str);
  fprintf(f, "# smoothing: %s\n# update_stretch: %.17g\n", c->smoothing_str, c->update_stretch);
  fprintf(f, "# referential_band: %.17g\n# referential_band_set: %s\n# referential_band_unit: %s\n",
          c->referential_band, c->referential_band_set_str, c->referential_band_unit_str);
  if (c->fields_nx) { /* [fields], when the case has a field grid */
    fprintf(f, "# fields_grid: %d x %d\n# fields_every: %d\n# fields_maps:", c->fields_nx, c->fields_ny,
            c->fields_every);
    for (int i = 0; i < c->n_fields_maps; i++)
      fprintf(f, "%s %.17g", i ? "," : "", c->fields_maps[i]);
    fprintf(f, "%s\n", c->n_fields_maps ? "" : " none");
  }
  if (c->exact_modes)
    fprintf(f, "# traction: %s\n", c->traction_str);
  for (int i = 0; i < c->exact_modes; i++) {
    const int k = c->exact_mode[i];
    fprintf(f, "# exact_mode_%d: ux = %s; uy = %s; s = %s\n", k + 1, c->ex_ux[k], c->ex_uy[k], c->ex_s[k]);
  }
}

struct sph_expr {
  void *ev;
};

sph_expr *sph_expr_alloc(const char *text)
{
  sph_expr *e = malloc(sizeof *e);
  if (!e)
    return NULL;
  e->ev = evaluator_create((char *)text);
  if (!e->ev) {
    free(e);
    return NULL;
  }
  return e;
}

double sph_expr_eval(const sph_expr *e, double X, double Y)
{
  char *names[2] = {"X", "Y"};
  double vals[2] = {X, Y};
  return evaluator_evaluate(e->ev, 2, names, vals);
}

void sph_expr_free(sph_expr *e)
{
  if (!e)
    return;
  evaluator_destroy(e->ev);
  free(e);
}

int sph_case_given(const sph_case *c, const char *section, const char *key)
{
  for (size_t i = 0; i < NKEYS; i++)
    if (!strcmp(keys[i].section, section) && !strcmp(keys[i].key, key))
      return c->key_line[i] != 0;
  return 0;
}

double sph_case_threshold(const sph_case *c, const char *metric, long particles)
{
  double generic = NAN;
  for (int i = 0; i < c->n_thresholds; i++) {
    if (strcmp(c->thresholds[i].metric, metric))
      continue;
    if (c->thresholds[i].particles == particles && particles > 0)
      return c->thresholds[i].bound;
    if (c->thresholds[i].particles == 0)
      generic = c->thresholds[i].bound;
  }
  return generic;
}

const char *sph_case_refusal(const char *deformation, const char *force, int band, const char *hourglass)
{
  const int collocation = !strcmp(force, "collocation");
  if (!strcmp(deformation, "updated") && collocation)
    return "[sph] deformation = updated needs force = adjoint (its stress acts through the reference's operator on "
           "V0 P F_0^T, not on V sigma)";
  if (band && (strcmp(deformation, "rate") || collocation))
    return "[sph] referential_band > 0 needs deformation = rate and force = adjoint (the band's rows act through the "
           "reference operator's adjoint)";
  if (!strcmp(hourglass, "penalty") && (strcmp(deformation, "referential") || collocation))
    return "[sph] hourglass = penalty needs deformation = referential and force = adjoint (the penalty acts through "
           "the referential gradient operator)";
  return NULL;
}

int sph_case_expect_fail(const sph_case *c, const char *kernel)
{
  const size_t len = strlen(kernel);
  for (const char *p = c->expect_fail; *p;) {
    while (*p == ' ' || *p == ',')
      p++;
    const size_t n = strcspn(p, ", ");
    if (n && n == len && !strncmp(p, kernel, n))
      return 1;
    p += n;
  }
  return 0;
}

int sph_case_read(const char *path, sph_case **out)
{
  *out = malloc(sizeof **out);
  if (!*out)
    return sph_error(SPH_ENOMEM, "%s: out of memory", path);
  const int rc = sph_case_load(*out, path, 0, NULL);
  if (rc) {
    free(*out);
    *out = NULL;
  }
  return rc;
}

void sph_case_free(sph_case *c) { free(c); }
