#include "sph_case.h"

#include <errno.h>
#include <ini.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const char *const sph_case_metrics[] = {"e_u",   "e_u_rms", "e_sigma", "drift", "balance", "hg",    "eu_l2",
                                        "eu_max", "ev_l2",  "ev_max",  "es_l2", "es_max",  NULL};

typedef struct {
    sph_case *c;
    int code;
    char why[512];
    int have_end, have_out, have_window;
} sph_case_parse;

static int sph_case_fail(sph_case_parse *p, int code, const char *section, const char *name, const char *why)
{
    if (p->code == SPH_OK) {
        p->code = code;
        snprintf(p->why, sizeof p->why, "[%s] %s: %s", section, name, why);
    }
    return 0;
}

static int sph_case_number(const char *value, double *x)
{
    char *end;
    errno = 0;
    *x = strtod(value, &end);
    while (*end == ' ' || *end == '\t')
        end++;
    return end != value && *end == '\0' && errno == 0 && isfinite(*x);
}

static int sph_case_is_metric(const char *m)
{
    size_t i;
    for (i = 0; sph_case_metrics[i]; i++)
        if (strcmp(m, sph_case_metrics[i]) == 0)
            return 1;
    return 0;
}

static int sph_case_kernels(sph_case_parse *p, const char *value)
{
    const char *s = value;
    sph_case *c = p->c;
    while (*s) {
        size_t n;
        while (*s == ' ' || *s == '\t' || *s == ',')
            s++;
        n = strcspn(s, ", \t");
        if (n == 0)
            break;
        if (c->nxfail == SPH_CASE_MAX_KERNELS || n >= sizeof c->xfail[0])
            return sph_case_fail(p, SPH_EINVAL, "thresholds", "expect_fail", "too many or too long kernel names");
        memcpy(c->xfail[c->nxfail], s, n);
        c->xfail[c->nxfail][n] = '\0';
        c->nxfail++;
        s += n;
    }
    return 1;
}

static int sph_case_threshold_key(sph_case_parse *p, const char *name, const char *value)
{
    sph_case *c = p->c;
    sph_threshold *t;
    const char *dot = strchr(name, '.');
    size_t mlen = dot ? (size_t)(dot - name) : strlen(name), i;
    char metric[sizeof c->th[0].metric];
    long particles = 0;
    double x;

    if (strcmp(name, "expect_fail") == 0)
        return sph_case_kernels(p, value);
    if (strcmp(name, "window") == 0) {
        if (p->have_window)
            return sph_case_fail(p, SPH_EINVAL, "thresholds", name, "duplicate threshold key");
        if (!sph_case_number(value, &x) || !(x > 0.0))
            return sph_case_fail(p, SPH_EFORMAT, "thresholds", name, "the window must be a positive time");
        c->window = x;
        p->have_window = 1;
        return 1;
    }
    if (mlen >= sizeof metric)
        return sph_case_fail(p, SPH_EINVAL, "thresholds", name, "unknown threshold key (metrics: e_u, e_u_rms, e_sigma, drift, balance, hg, optionally .<particles>; or expect_fail, window)");
    memcpy(metric, name, mlen);
    metric[mlen] = '\0';
    if (!sph_case_is_metric(metric))
        return sph_case_fail(p, SPH_EINVAL, "thresholds", name, "unknown threshold key (metrics: e_u, e_u_rms, e_sigma, drift, balance, hg, optionally .<particles>; or expect_fail, window)");
    if (dot) {
        char *end;
        errno = 0;
        particles = strtol(dot + 1, &end, 10);
        if (end == dot + 1 || *end != '\0' || errno || particles <= 0)
            return sph_case_fail(p, SPH_EINVAL, "thresholds", name, "unknown threshold key: the suffix after '.' must be a particle count");
    }
    if (!sph_case_number(value, &x) || x < 0.0)
        return sph_case_fail(p, SPH_EFORMAT, "thresholds", name, "the bound must be a non-negative number");
    for (i = 0; i < c->nth; i++)
        if (strcmp(c->th[i].metric, metric) == 0 && c->th[i].particles == particles)
            return sph_case_fail(p, SPH_EINVAL, "thresholds", name, "duplicate threshold key");
    if (c->nth == SPH_CASE_MAX_THRESHOLDS)
        return sph_case_fail(p, SPH_EINVAL, "thresholds", name, "too many thresholds");
    t = &c->th[c->nth++];
    strcpy(t->metric, metric);
    t->particles = particles;
    t->bound = x;
    return 1;
}

static int sph_case_handler(void *user, const char *section, const char *name, const char *value)
{
    sph_case_parse *p = user;
    sph_case *c = p->c;
    double x;

    if (strcmp(section, "thresholds") == 0)
        return sph_case_threshold_key(p, name, value);
    if (strcmp(section, "case") == 0 && strcmp(name, "name") == 0) {
        if (strlen(value) >= sizeof c->name || strpbrk(value, ", \t/"))
            return sph_case_fail(p, SPH_EFORMAT, section, name, "a case name is one word, at most 63 characters");
        strcpy(c->name, value);
        return 1;
    }
    if (strcmp(section, "geometry") == 0 && (strcmp(name, "W") == 0 || strcmp(name, "H") == 0)) {
        if (!sph_case_number(value, &x) || !(x > 0.0))
            return sph_case_fail(p, SPH_EFORMAT, section, name, "must be a positive number");
        *(name[0] == 'W' ? &c->w : &c->h) = x;
        return 1;
    }
    if (strcmp(section, "geometry") == 0 && strcmp(name, "clamped") == 0) {
        c->free_body = strcmp(value, "none") == 0;
        return 1;
    }
    if (strcmp(section, "time") == 0 && (strcmp(name, "end") == 0 || strcmp(name, "output") == 0)) {
        if (!sph_case_number(value, &x) || !(x > 0.0))
            return sph_case_fail(p, SPH_EFORMAT, section, name, "must be a positive number");
        if (name[0] == 'e') {
            c->t_end = x;
            p->have_end = 1;
        } else {
            c->dt_out = x;
            p->have_out = 1;
        }
    }
    return 1;
}

int sph_case_read(const char *path, sph_case **out)
{
    sph_case_parse p;
    sph_case *c;
    const char *base;
    int line;

    *out = NULL;
    if (strlen(path) >= sizeof c->path)
        return sph_error(SPH_EUSAGE, "case file path too long");
    c = calloc(1, sizeof *c);
    if (!c)
        return sph_error(SPH_ENOMEM, "%s: out of memory", path);
    strcpy(c->path, path);
    c->w = c->h = NAN;
    c->window = NAN;
    memset(&p, 0, sizeof p);
    p.c = c;
    line = ini_parse(path, sph_case_handler, &p);
    if (line == -1) {
        free(c);
        return sph_error(SPH_EIO, "%s: cannot open the case file", path);
    }
    if (line == -2) {
        free(c);
        return sph_error(SPH_ENOMEM, "%s: out of memory", path);
    }
    if (line > 0) {
        int code = p.code ? p.code : SPH_EFORMAT;
        free(c);
        if (p.code)
            return sph_error(code, "%s:%d: %s", path, line, p.why);
        return sph_error(code, "%s:%d: INI syntax error", path, line);
    }
    if (!p.have_end || !p.have_out) {
        free(c);
        return sph_error(SPH_EINVAL, "%s: [time] end and [time] output are required", path);
    }
    if (c->name[0] == '\0') {
        size_t n;
        base = strrchr(path, '/');
        base = base ? base + 1 : path;
        n = strcspn(base, ".");
        if (n >= sizeof c->name)
            n = sizeof c->name - 1;
        memcpy(c->name, base, n);
        c->name[n] = '\0';
    }
    *out = c;
    return SPH_OK;
}

void sph_case_free(sph_case *c)
{
    free(c);
}

double sph_case_threshold(const sph_case *c, const char *metric, long particles)
{
    size_t i;
    double generic = NAN;
    for (i = 0; i < c->nth; i++) {
        if (strcmp(c->th[i].metric, metric) != 0)
            continue;
        if (c->th[i].particles == particles && particles > 0)
            return c->th[i].bound;
        if (c->th[i].particles == 0)
            generic = c->th[i].bound;
    }
    return generic;
}

int sph_case_expect_fail(const sph_case *c, const char *kernel)
{
    size_t i;
    for (i = 0; i < c->nxfail; i++)
        if (strcmp(c->xfail[i], kernel) == 0)
            return 1;
    return 0;
}
