#include "sph_stencil.h"

#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "sph_error.h"

void sph_stencil_free(sph_stencil *s)
{
  if (!s)
    return;
  free(s->off);
  free(s->g);
  free(s->gT);
  free(s->dX);
  free(s->k);
  free(s->up);
  free(s->q);
  free(s->half);
  free(s->slot);
  for (int d = 0; d < 2; d++) {
    for (int L = 0; L < s->nline[d]; L++) {
      sph_stencil_free(s->band[d] ? s->band[d][L] : NULL);
      sph_stencil_free(s->fband[d] ? s->fband[d][L] : NULL);
      sph_stencil_free(s->hband[d] ? s->hband[d][L] : NULL);
    }
    free(s->band[d]);
    free(s->fband[d]);
    free(s->hband[d]);
  }
  for (int kind = 0; kind < 3; kind++)
    free(s->span[kind]), free(s->span_row[kind]), free(s->column[kind]);
  free(s);
}

/* the rows' box of a sweep (lo, hi) and its band lines by direction */
static struct sph_stencil **const *stencil_kind(const sph_stencil *s, int kind, const int **lo, const int **hi)
{
  sph_stencil_box(s, kind, lo, hi);
  return kind == SPH_STENCIL_FORCE ? s->band : kind == SPH_STENCIL_F ? s->fband : s->hband;
}

/* lattice row j's span of kind from column i (sph_stencil_span): its end, *by, *side */
static int stencil_span(const sph_stencil *s, int kind, int j, int i, const sph_stencil **by, int *side)
{
  const int *lo, *hi, nx = s->nx;
  struct sph_stencil **const *band = stencil_kind(s, kind, &lo, &hi);
  const int mid = j >= lo[1] && j <= hi[1];
  const sph_stencil *row = mid ? s : band[0] ? band[0][j] : NULL;
  *by = row;
  *side = -1;
  if (row && i >= lo[0] && i <= hi[0])
    return hi[0] + 1;
  *by = row && mid && band[1] ? band[1][i] : NULL; /* a band column's particle */
  if (*by) {
    *side = i < lo[0] ? i : lo[0] + i - hi[0] - 1;
    return i + 1;
  }
  int e = i + 1; /* the rows, up to the next stencil or band column */
  while (e < nx && !(row && (e == lo[0] || (mid && band[1] && band[1][e]))))
    e++;
  return e;
}

/* the spans of every lattice row by kind (sph_stencil.span) and the band columns among them
 * (sph_stencil.column): SPH_OK, or SPH_ENOMEM with the old ones kept */
static int stencil_spans(sph_stencil *s, int ny)
{
  for (int kind = 0; kind < 3; kind++) {
    const sph_stencil *by;
    const int *lo, *hi;
    int n = 0, side;
    stencil_kind(s, kind, &lo, &hi);
    for (int j = 0; j < ny; j++)
      for (int i = 0; i < s->nx; i = stencil_span(s, kind, j, i, &by, &side))
        n++;
    sph_stencil_span *span = malloc((size_t)n * sizeof *span), *column = malloc((size_t)s->nx * sizeof *column);
    int *row = malloc((size_t)(ny + 1) * sizeof *row);
    if (!span || !column || !row) {
      free(span), free(column), free(row);
      return sph_error(SPH_ENOMEM, "out of memory for the lattice stencil's spans");
    }
    n = 0;
    for (int j = 0; j < ny; j++) {
      row[j] = n;
      for (int i = 0; i < s->nx; i = span[n++].i1) {
        span[n].i0 = i;
        span[n].i1 = stencil_span(s, kind, j, i, &span[n].by, &span[n].side);
      }
    }
    row[ny] = n;
    s->ncolumn[kind] = 0; /* those of a row inside the stencil rows */
    for (int k = row[lo[1]]; k < row[lo[1] + 1]; k++)
      if (span[k].side >= 0)
        column[s->ncolumn[kind]++] = span[k];
    free(s->span[kind]), free(s->span_row[kind]), free(s->column[kind]);
    s->span[kind] = span;
    s->span_row[kind] = row;
    s->column[kind] = column;
  }
  return SPH_OK;
}

void sph_stencil_band_count(const sph_stencil *s, int d, int n[3])
{
  for (int kind = 0; kind < 3; kind++) {
    const int *lo, *hi;
    struct sph_stencil **const *band = stencil_kind(s, kind, &lo, &hi);
    n[kind] = 0;
    for (int L = 0; L < s->nline[d]; L++)
      if (band[d] && band[d][L])
        n[kind] += hi[d] - lo[d] + 1;
  }
}

/* the entry of the stencil at offset d, -1 if none */
static int stencil_find(const sph_stencil *s, int d)
{
  for (int k = 0; k < s->K; k++)
    if (s->off[k] == d)
      return k;
  return -1;
}

/* |row a - stencil| / scale over g and S, HUGE_VAL if a's neighbours are not the stencil's */
static double stencil_row_deviation(const sph_stencil *s, const sph_lattice *l, const sph_operator *ref,
                                    const double *stiffness, int a, int a0, double gmax, double kmax)
{
  const int e0 = ref->start[a];
  if (ref->start[a + 1] - e0 != s->K || l->fixed[a] || l->V[a] != l->V[a0])
    return HUGE_VAL;
  double dev = 0.0;
  for (int k = 0; k < s->K; k++) {
    const int e = e0 + k;
    if (ref->idx[e] - a != s->off[k])
      return HUGE_VAL;
    dev = fmax(dev, fmax(fabs(ref->g[2 * e] - s->g[2 * k]), fabs(ref->g[2 * e + 1] - s->g[2 * k + 1])) / gmax);
    if (stiffness && kmax > 0)
      dev = fmax(dev, fabs(stiffness[e] - s->k[k]) / kmax);
  }
  dev = fmax(dev, fmax(fabs(ref->S[2 * a] - s->S[0]), fabs(ref->S[2 * a + 1] - s->S[1])) / gmax);
  return dev;
}

sph_stencil *sph_stencil_alloc(const sph_lattice *l, const sph_operator *ref, const double *stiffness, double rmax,
                               int *applies)
{
  *applies = 0;
  const int nx = l->nx, ny = l->ny;
  if (nx < 3 || ny < 3)
    return NULL;
  /* the representative row: the centre, its support (at most R lattice steps) inside the interior */
  const int R = (int)ceil(rmax / fmin(l->dx, l->dy)), ic = nx / 2, jc = ny / 2, a0 = jc * nx + ic;
  if (ic - R < 1 || ic + R > nx - 2 || jc - R < 1 || jc + R > ny - 2)
    return NULL;
  int reach[2] = {0, 0}; /* the stencil's reach in lattice steps, x and y */
  for (int e = ref->start[a0]; e < ref->start[a0 + 1]; e++)
    for (int d = 0; d < 2; d++) {
      const int r = abs(l->I[2 * ref->idx[e] + d] - l->I[2 * a0 + d]);
      reach[d] = r > reach[d] ? r : reach[d];
    }
  const int f0[2] = {reach[0] + 1, reach[1] + 1}, f1[2] = {nx - 2 - reach[0], ny - 2 - reach[1]};
  const int d0[2] = {2 * reach[0] + 1, 2 * reach[1] + 1}, d1[2] = {nx - 2 - 2 * reach[0], ny - 2 - 2 * reach[1]};
  if (d1[0] < d0[0] || d1[1] < d0[1])
    return NULL;
  sph_stencil *s = calloc(1, sizeof *s);
  const int K = s ? ref->start[a0 + 1] - ref->start[a0] : 0;
  if (s) {
    s->K = K;
    s->off = malloc((size_t)(K ? K : 1) * sizeof *s->off);
    s->g = malloc(2 * (size_t)(K ? K : 1) * sizeof *s->g);
    s->gT = malloc(2 * (size_t)(K ? K : 1) * sizeof *s->gT);
    s->dX = malloc(2 * (size_t)(K ? K : 1) * sizeof *s->dX);
    s->k = malloc((size_t)(K ? K : 1) * sizeof *s->k);
  }
  if (!s || !s->off || !s->g || !s->gT || !s->dX || !s->k) {
    sph_stencil_free(s);
    *applies = 1;
    sph_error(SPH_ENOMEM, "out of memory for the lattice stencil");
    return NULL;
  }
  s->nx = nx;
  for (int d = 0; d < 2; d++)
    s->f0[d] = f0[d], s->f1[d] = f1[d], s->d0[d] = d0[d], s->d1[d] = d1[d];
  double gmax = 0.0, kmax = 0.0;
  for (int k = 0; k < K; k++) {
    const int e = ref->start[a0] + k, b = ref->idx[e];
    s->off[k] = b - a0;
    s->g[2 * k] = ref->g[2 * e];
    s->g[2 * k + 1] = ref->g[2 * e + 1];
    sph_lattice_offset(l, a0, b, s->dX + 2 * k);
    s->k[k] = stiffness ? stiffness[e] : 0.0;
    gmax = fmax(gmax, fmax(fabs(s->g[2 * k]), fabs(s->g[2 * k + 1])));
    kmax = fmax(kmax, fabs(s->k[k]));
  }
  s->S[0] = ref->S[2 * a0];
  s->S[1] = ref->S[2 * a0 + 1];
  int ok = gmax > 0.0 && K % 2 == 0;
  for (int k = 0; k < K && ok; k++) { /* the transposed entries; dX and k are (anti)symmetric exactly */
    const int t = stencil_find(s, -s->off[k]);
    ok = t >= 0;
    if (ok) {
      s->gT[2 * k] = s->g[2 * t];
      s->gT[2 * k + 1] = s->g[2 * t + 1];
    }
  }
  /* the half stencil and the offset table */
  s->dmax = 0;
  for (int k = 0; k < K; k++)
    s->dmax = s->off[k] > s->dmax ? s->off[k] : s->dmax;
  s->up = malloc((size_t)(K ? K : 1) * sizeof *s->up);
  s->q = malloc((size_t)(K ? K : 1) * sizeof *s->q);
  s->half = malloc((size_t)(s->dmax ? s->dmax : 1) * sizeof *s->half);
  if (!s->up || !s->q || !s->half) {
    sph_stencil_free(s);
    *applies = 1;
    sph_error(SPH_ENOMEM, "out of memory for the lattice stencil");
    return NULL;
  }
  for (int d = 0; d < s->dmax; d++)
    s->half[d] = -1;
  s->Kh = 0;
  for (int k = 0; k < K; k++)
    if (s->off[k] > 0) {
      s->half[s->off[k] - 1] = s->Kh;
      s->up[s->Kh++] = k;
    }
  for (int k = 0; k < K && ok; k++) {
    const int d = abs(s->off[k]);
    ok = d >= 1 && d <= s->dmax && s->half[d - 1] >= 0;
    s->q[k] = ok ? s->half[d - 1] : -1;
  }
  double dev = 0.0;
  for (int j = f0[1]; j <= f1[1] && ok; j++)
    for (int i = f0[0]; i <= f1[0] && ok; i++) {
      dev = fmax(dev, stencil_row_deviation(s, l, ref, stiffness, j * nx + i, a0, gmax, kmax));
      ok = dev <= SPH_STENCIL_TOL;
    }
  for (int a = 0; a < ref->rows && ok; a++) /* every pair of the lists is a half-stencil entry */
    for (int e = ref->upper[a]; e < ref->start[a + 1] && ok; e++) {
      const int d = ref->idx[e] - a;
      ok = d >= 1 && d <= s->dmax && s->half[d - 1] >= 0;
    }
  if (!ok) {
    sph_stencil_free(s);
    return NULL;
  }
  s->deviation = dev;
  *applies = 1;
  if (stencil_spans(s, ny)) {
    sph_stencil_free(s);
    return NULL;
  }
  return s;
}

/* component c of entry e: g, or with transposed the transposed entry (by g and reverse: sph_operator_transposed) */
static inline double stencil_band_entry(const sph_operator *ref, int e, int c, int transposed)
{
  return transposed ? sph_operator_transposed(ref, e, c) : ref->g[2 * e + c];
}

/* the reference row of a0 as a stencil when every row a = a0 + t stride, 0 <= t < n (a band line) has its
 * offsets, entries (g_transposed with transposed, else g) and S bit for bit and no layer; NULL if not
 * (or out of memory: the rows serve either way) */
static sph_stencil *stencil_band_row(const sph_stencil *s, const sph_operator *ref, int a0, int stride, int n,
                                     int transposed)
{
  const int nb = ref->rows, e0 = ref->start[a0], K = ref->start[a0 + 1] - e0;
  if (K < 1)
    return NULL;
  for (int a = a0; a < a0 + n * stride; a += stride) {
    const int e1 = ref->start[a];
    if (ref->start[a + 1] - e1 != K || memcmp(ref->S + 2 * a, ref->S + 2 * a0, 2 * sizeof *ref->S))
      return NULL;
    for (int e = 0; e < K; e++) {
      const int b = ref->idx[e1 + e], d = abs(b - a);
      if (b >= nb || b - a != ref->idx[e0 + e] - a0 || d < 1 || d > s->dmax || s->half[d - 1] < 0)
        return NULL;
      for (int c = 0; c < 2; c++) { /* bit for bit */
        const double x = stencil_band_entry(ref, e1 + e, c, transposed);
        const double y = stencil_band_entry(ref, e0 + e, c, transposed);
        if (memcmp(&x, &y, sizeof x))
          return NULL;
      }
    }
  }
  sph_stencil *r = calloc(1, sizeof *r);
  double *rg = NULL;
  if (r) {
    r->K = K;
    r->off = malloc((size_t)K * sizeof *r->off);
    r->q = malloc((size_t)K * sizeof *r->q);
    rg = malloc(2 * (size_t)K * sizeof *rg);
    if (transposed)
      r->gT = rg;
    else
      r->g = rg;
  }
  if (!r || !r->off || !r->q || !rg) {
    sph_stencil_free(r);
    return NULL;
  }
  for (int e = 0; e < K; e++) {
    r->off[e] = ref->idx[e0 + e] - a0;
    r->q[e] = s->half[abs(r->off[e]) - 1];
    rg[2 * e] = stencil_band_entry(ref, e0 + e, 0, transposed);
    rg[2 * e + 1] = stencil_band_entry(ref, e0 + e, 1, transposed);
  }
  r->S[0] = ref->S[2 * a0];
  r->S[1] = ref->S[2 * a0 + 1];
  return r;
}

/* the pairs from the lower index of the reference row of a0 (its entries b > a0) as a stencil when every
 * row of the band line a0 + t stride, 0 <= t < n, has their offsets and stiffness k bit for bit: K pairs,
 * off, q the pair's plane (half[off - 1]), dX the stencil's offset of that plane (the same lattice
 * offset), k; NULL if not */
static sph_stencil *stencil_band_pairs(const sph_stencil *s, const sph_operator *ref, const double *k, int a0,
                                       int stride, int n)
{
  const int e0 = ref->upper[a0], K = ref->start[a0 + 1] - e0;
  if (K < 1 || !k)
    return NULL;
  for (int a = a0; a < a0 + n * stride; a += stride) {
    const int e1 = ref->upper[a];
    if (ref->start[a + 1] - e1 != K || memcmp(k + e1, k + e0, (size_t)K * sizeof *k))
      return NULL;
    for (int e = 0; e < K; e++) {
      const int d = ref->idx[e1 + e] - a;
      if (d != ref->idx[e0 + e] - a0 || d < 1 || d > s->dmax || s->half[d - 1] < 0)
        return NULL;
    }
  }
  sph_stencil *r = calloc(1, sizeof *r);
  if (r) {
    r->K = K;
    r->off = malloc((size_t)K * sizeof *r->off);
    r->q = malloc((size_t)K * sizeof *r->q);
    r->dX = malloc(2 * (size_t)K * sizeof *r->dX);
    r->k = malloc((size_t)K * sizeof *r->k);
  }
  if (!r || !r->off || !r->q || !r->dX || !r->k) {
    sph_stencil_free(r);
    return NULL;
  }
  for (int e = 0; e < K; e++) {
    const int d = ref->idx[e0 + e] - a0, q = s->half[d - 1];
    r->off[e] = d;
    r->q[e] = q;
    r->dX[2 * e] = s->dX[2 * s->up[q]];
    r->dX[2 * e + 1] = s->dX[2 * s->up[q] + 1];
    r->k[e] = k[e0 + e];
  }
  return r;
}

int sph_stencil_release(sph_stencil *s, sph_operator *ref, double **stiffness, const unsigned char *keep)
{
  if (!s->band[0] && s->nx > 0) { /* the band lines by one row each, where they are one */
    s->nline[0] = ref->rows / s->nx;
    s->nline[1] = s->nx;
    for (int d = 0; d < 2; d++) { /* d = 0: lattice rows j, a = j nx + i; d = 1: columns i */
      const int o = 1 - d, step = d ? 1 : s->nx, stride = d ? s->nx : 1;
      s->band[d] = calloc((size_t)s->nline[d], sizeof *s->band[d]);
      s->fband[d] = calloc((size_t)s->nline[d], sizeof *s->fband[d]);
      s->hband[d] = calloc((size_t)s->nline[d], sizeof *s->hband[d]);
      for (int L = 0; L < s->nline[d]; L++) {
        const int a = L * step + s->f0[d] * stride, n = s->f1[d] - s->f0[d] + 1;
        if (L < s->f0[o] || L > s->f1[o]) {
          if (s->hband[d])
            s->hband[d][L] = stencil_band_pairs(s, ref, stiffness ? *stiffness : NULL, a, stride, n);
          if (s->fband[d])
            s->fband[d][L] = stencil_band_row(s, ref, a, stride, n, 0);
        }
        if (s->band[d] && (L < s->d0[o] || L > s->d1[o]) && (!d || 2 * s->d0[0] <= SPH_STENCIL_SIDES))
          s->band[d][L] = stencil_band_row(s, ref, L * step + s->d0[d] * stride, stride, s->d1[d] - s->d0[d] + 1, 1);
      }
    }
  }

  if (stencil_spans(s, ref->rows / s->nx))
    return SPH_ENOMEM;

  const int nb = ref->rows, nx = s->nx;
  size_t kept = 0;
  for (int a = 0; a < nb; a++)
    if (!sph_stencil_force_row(s, a % nx, a / nx) || (keep && keep[a]))
      kept += (size_t)(ref->start[a + 1] - ref->start[a]);
  const size_t cap = kept ? kept : 1;
  int *idx = malloc(cap * sizeof *idx);
  double *g = malloc(2 * cap * sizeof *g), *gT = malloc(2 * cap * sizeof *gT);
  double *k = stiffness && *stiffness ? malloc(cap * sizeof *k) : NULL;
  const int slots = (size_t)s->Kh * (size_t)nb <= INT_MAX; /* else the force finds each pair's place */
  int *slot = slots ? malloc(cap * sizeof *slot) : NULL;
  if (!idx || !g || !gT || (stiffness && *stiffness && !k) || (slots && !slot)) {
    free(idx), free(g), free(gT), free(k), free(slot);
    return sph_error(SPH_ENOMEM, "out of memory compacting the reference operator");
  }
  size_t n = 0;
  for (int a = 0; a < nb; a++) {
    const int e0 = ref->start[a], e1 = ref->start[a + 1], up = ref->upper[a];
    ref->start[a] = (int)n;
    ref->upper[a] = (int)n;
    if (sph_stencil_force_row(s, a % nx, a / nx) && !(keep && keep[a]))
      continue;
    ref->upper[a] = (int)n + (up - e0);
    for (int e = e0; e < e1; e++, n++) {
      idx[n] = ref->idx[e];
      g[2 * n] = ref->g[2 * e];
      g[2 * n + 1] = ref->g[2 * e + 1];
      gT[2 * n] = sph_operator_transposed(ref, e, 0);
      gT[2 * n + 1] = sph_operator_transposed(ref, e, 1);
      if (k)
        k[n] = (*stiffness)[e];
      if (slot) {
        const int b = ref->idx[e], d = b > a ? b - a : a - b;
        slot[n] = s->half[d - 1] * nb + (b < a ? b : a);
      }
    }
  }
  ref->start[nb] = (int)n;
  free(ref->idx), free(ref->g), free(ref->g_transposed), free(ref->reverse);
  ref->idx = idx, ref->g = g, ref->g_transposed = gT, ref->reverse = NULL;
  ref->cap = cap;
  if (k) {
    free(*stiffness);
    *stiffness = k;
  }
  free(s->slot);
  s->slot = slot;
  s->nslot = slot ? cap : 0;
  ref->stencil = s;
  return SPH_OK;
}
