#include "val_variant.h"
#include "val_cli.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "val_csv.h"
#include "val_compare.h"
#include "val_metrics.h"

static const char *const val_variant_status_names[] = {"ok", "broke-down", NULL};

/* The columns of a variant row (sph_variant -o, the report's variants.csv). */
static const val_field val_variant_fields[] = {
    VAL_FIELD("case", VAL_FIELD_TEXT, val_variant, case_name),
    VAL_FIELD("particles", VAL_FIELD_LONG, val_variant, particles),
    VAL_FIELD("kernel", VAL_FIELD_TEXT, val_variant, kernel),
    VAL_FIELD("deformation", VAL_FIELD_TEXT, val_variant, deformation),
    VAL_FIELD("force", VAL_FIELD_TEXT, val_variant, force),
    VAL_FIELD_ENUM("status", val_variant, status, val_variant_status_names),
    VAL_FIELD("e_u", VAL_FIELD_REAL, val_variant, e_u),
    VAL_FIELD("e_sigma", VAL_FIELD_REAL, val_variant, e_sigma),
    VAL_FIELD("drift", VAL_FIELD_REAL, val_variant, drift),
    VAL_FIELD("balance", VAL_FIELD_REAL, val_variant, balance),
    VAL_FIELD("hg", VAL_FIELD_REAL, val_variant, hg),
    VAL_FIELD("wall_time_s", VAL_FIELD_REAL, val_variant, wall_s),
    VAL_FIELD("steps", VAL_FIELD_REAL, val_variant, steps),
    VAL_FIELD("neighbour_rebuilds", VAL_FIELD_REAL, val_variant, rebuilds),
    VAL_FIELD("t_break", VAL_FIELD_REAL, val_variant, t_break),
    VAL_FIELD("step_break", VAL_FIELD_LONG, val_variant, step_break),
    VAL_FIELD("reason", VAL_FIELD_TEXT, val_variant, reason)};
void val_variant_init(val_variant *v, const sph_case *c, const val_variant_key *key)
{
    memset(v, 0, sizeof *v);
    snprintf(v->case_name, sizeof v->case_name, "%s", c->name);
    v->particles = key->particles;
    snprintf(v->kernel, sizeof v->kernel, "%s", key->kernel);
    snprintf(v->deformation, sizeof v->deformation, "%s", key->deformation);
    snprintf(v->force, sizeof v->force, "%s", key->force);
    v->status = VAL_VARIANT_OK;
    v->e_u = v->e_sigma = v->drift = v->balance = v->hg = NAN;
    v->wall_s = v->steps = v->rebuilds = v->t_break = NAN;
}

/* "# key: value" as a number; NaN if absent; an error if present and not a number */
static int val_variant_meta_number(const val_series *s, const char *key, double *x)
{
    const char *m = val_series_meta(s, key);
    char *end;
    *x = NAN;
    if (!m)
        return SPH_OK;
    errno = 0;
    *x = strtod(m, &end);
    if (end == m || *end != '\0' || errno || !isfinite(*x))
        return sph_error(SPH_EFORMAT, "%s: metadata '# %s: %s' is not a number", val_series_path(s), key, m);
    return SPH_OK;
}

static int val_variant_meta_is(const val_series *s, const char *key, const char *want)
{
    const char *m = val_series_meta(s, key);
    if (m && strcmp(m, want) != 0)
        return sph_error(SPH_EFORMAT, "%s: metadata says %s %s, the variant expects %s", val_series_path(s),
                             key, m, want);
    return SPH_OK;
}

static int val_variant_check_meta(const sph_case *c, const val_variant_key *key, const val_series *run,
                                  const val_series *gold)
{
    const char *p = val_series_meta(run, "particles");
    int rc = val_variant_meta_is(run, "case", c->name);
    if (!rc)
        rc = val_variant_meta_is(gold, "case", c->name);
    if (!rc)
        rc = val_variant_meta_is(run, "kernel", key->kernel);
    if (!rc) { /* the variant's word: the form, with -<smoothing> when h is not fixed (rate-volume), -band
                * with a referential band (rate-volume-band) */
        const char *d = val_series_meta(run, "deformation"), *h = val_series_meta(run, "smoothing");
        const char *b = val_series_meta(run, "referential_band");
        const int adaptive = h && strcmp(h, "fixed"), band = b && strcmp(b, "0");
        char word[96];
        snprintf(word, sizeof word, "%s%s%s%s", d ? d : "", adaptive ? "-" : "", adaptive ? h : "", band ? "-band" : "");
        if (d && strcmp(word, key->deformation))
            rc = sph_error(SPH_EFORMAT, "%s: metadata says deformation %s%s%s, the variant expects %s",
                           val_series_path(run), d, adaptive ? ", smoothing " : "", adaptive ? h : "",
                           key->deformation);
    }
    if (!rc)
        rc = val_variant_meta_is(run, "force", key->force);
    long n = 0;
    if (!rc && p && (val_cli_count(p, &n) || n != key->particles))
        rc = sph_error(SPH_EFORMAT, "%s: metadata says particles %s, the variant expects %ld",
                           val_series_path(run), p, key->particles);
    return rc;
}

int val_variant_measure(const sph_case *c, const val_variant_key *key, const val_series *run,
                        const val_series *gold, val_variant *v)
{
    val_accuracy acc;
    val_energy en;
    val_compare_errors ge;
    int rc;

    val_variant_init(v, c, key);
    rc = val_variant_check_meta(c, key, run, gold);
    /* over the case's window as the pass/fail rows (the gold must state its error there) */
    if (!rc)
        rc = val_compare_gold_errors(gold, c, &ge);
    if (!rc)
        rc = val_metrics_compare(run, gold, c->dt_out, c->t_end, isnan(c->window) ? INFINITY : c->window,
                                        &acc);
    if (!rc)
        rc = val_metrics_energy(run, INFINITY, &en);
    if (!rc)
        rc = val_variant_meta_number(run, "wall_time_s", &v->wall_s);
    if (!rc)
        rc = val_variant_meta_number(run, "steps", &v->steps);
    if (!rc)
        rc = val_variant_meta_number(run, "neighbour_rebuilds", &v->rebuilds);
    if (rc)
        return rc;
    /* the definitions of SPEC section 7, shared with the pass/fail rows (val_metrics.c) */
    v->e_u = acc.e_u;
    v->e_sigma = acc.e_sigma;
    v->drift = en.drift;
    v->balance = en.balance;
    v->hg = en.has_hg ? en.hg : NAN;
    return SPH_OK;
}

/* The marker written by validate/sph-run --breakdown-status: "reason: ...", "wall_time_s: ...".
   The solver's reason reads "step N, t = T: why" (or names "step N, t = T" inside, as the NaN
   message does); the step and time are taken out, the rest kept as the reason. */
int val_variant_breakdown(const char *marker, val_variant *v)
{
    const char *line = marker;
    int have_reason = 0;
    v->status = VAL_VARIANT_BROKE;
    v->e_u = v->e_sigma = v->drift = v->balance = v->hg = NAN;
    v->steps = v->rebuilds = NAN;
    while (line && *line) {
        const char *eol = strchr(line, '\n');
        size_t n = eol ? (size_t)(eol - line) : strlen(line);
        char buf[sizeof v->reason];
        if (n >= sizeof buf)
            n = sizeof buf - 1;
        memcpy(buf, line, n);
        buf[n] = '\0';
        if (strncmp(buf, "reason:", 7) == 0) {
            const char *r = buf + 7, *st = NULL, *tt;
            while (*r == ' ')
                r++;
            have_reason = 1;
            st = strstr(r, "step ");
            tt = strstr(r, "t = ");
            if (st)
                v->step_break = strtol(st + 5, NULL, 10);
            if (tt)
                v->t_break = strtod(tt + 4, NULL);
            /* "step N, t = T: why" -> "why" */
            if (st == r && tt) {
                const char *colon = strchr(tt, ':');
                if (colon) {
                    r = colon + 1;
                    while (*r == ' ')
                        r++;
                }
            }
            snprintf(v->reason, sizeof v->reason, "%s", *r ? r : "no reason given");
        } else if (strncmp(buf, "wall_time_s:", 12) == 0) {
            char *end;
            double x = strtod(buf + 12, &end);
            v->wall_s = end != buf + 12 && isfinite(x) ? x : NAN;
        }
        line = eol ? eol + 1 : NULL;
    }
    if (!have_reason)
        return sph_error(SPH_EFORMAT, "breakdown marker without a 'reason:' line");
    return SPH_OK;
}

static int val_variant_slurp(const char *path, char *buf, size_t cap)
{
    FILE *f = fopen(path, "r");
    size_t n;
    if (!f)
        return sph_error(SPH_EIO, "%s: cannot open: %s", path, strerror(errno));
    n = fread(buf, 1, cap - 1, f);
    buf[n] = '\0';
    if (ferror(f)) {
        fclose(f);
        return sph_error(SPH_EIO, "%s: read error", path);
    }
    fclose(f);
    return SPH_OK;
}

int val_variant_from_files(const sph_case *c, const val_variant_key *key, const char *run_path,
                           const char *gold_path, val_variant *v)
{
    char marker[1100], text[4096];
    val_series *run = NULL, *gold = NULL;
    FILE *f;
    int rc;

    val_variant_init(v, c, key);
    if (snprintf(marker, sizeof marker, "%s.broken", run_path) >= (int)sizeof marker)
        return sph_error(SPH_EUSAGE, "%s: path too long", run_path);
    f = fopen(marker, "r");
    if (f) {
        fclose(f);
        rc = val_variant_slurp(marker, text, sizeof text);
        if (!rc && val_variant_breakdown(text, v))
            rc = sph_error(SPH_EFORMAT, "%s: breakdown marker without a 'reason:' line", marker);
        return rc;
    }
    f = fopen(run_path, "r");
    if (!f)
        return sph_error(SPH_EIO, "%s: the run wrote neither its CSV nor a breakdown marker (%s)",
                             run_path, marker);
    fclose(f);
    rc = val_series_read(run_path, &run);
    if (!rc)
        rc = val_series_read(gold_path, &gold);
    if (!rc)
        rc = val_variant_measure(c, key, run, gold, v);
    val_series_free(run);
    val_series_free(gold);
    return rc;
}

const val_record val_variant_record = {val_variant_fields,
                                       sizeof val_variant_fields / sizeof val_variant_fields[0], sizeof(val_variant)};

const char *val_variant_label(const val_variant *v, char *buf, size_t cap)
{
    snprintf(buf, cap, "%s %s %s", v->kernel, v->deformation, v->force);
    return buf;
}
