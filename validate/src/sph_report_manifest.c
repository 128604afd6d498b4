#include "sph_report.h"

#include <stdlib.h>
#include <string.h>

static int sph_report_field(char **p, char *dst, size_t cap)
{
    size_t n = strcspn(*p, "\t");
    if (n >= cap)
        return 0;
    memcpy(dst, *p, n);
    dst[n] = '\0';
    *p += n + ((*p)[n] == '\t');
    return 1;
}

static int sph_report_entry(char *line, int lineno, sph_manifest_entry *m)
{
    char *p = line;
    memset(m, 0, sizeof *m);
    m->line = lineno;
    if (!sph_report_field(&p, m->kind, sizeof m->kind) || !sph_report_field(&p, m->case_name, sizeof m->case_name))
        return 0;
    if (strcmp(m->kind, "case") == 0 || strcmp(m->kind, "gold") == 0)
        return sph_report_field(&p, m->path, sizeof m->path) && m->path[0];
    if (strcmp(m->kind, "fem") == 0)
        return sph_report_field(&p, m->a, sizeof m->a) && sph_report_field(&p, m->path, sizeof m->path) &&
               m->path[0];
    if (strcmp(m->kind, "sph") == 0 || strcmp(m->kind, "rows") == 0 || strcmp(m->kind, "missing") == 0 ||
        strcmp(m->kind, "variant") == 0 || strcmp(m->kind, "vsph") == 0)
        return sph_report_field(&p, m->a, sizeof m->a) && sph_report_field(&p, m->b, sizeof m->b) &&
               sph_report_field(&p, m->path, sizeof m->path) && m->path[0];
    return 0;
}

static void sph_report_missing(sph_report *rep, const char *msg)
{
    if (rep->nmissing < sizeof rep->missing / sizeof rep->missing[0]) {
        sph_error_copy(rep->missing[rep->nmissing], sizeof rep->missing[0], msg);
        rep->nmissing++;
    }
}

static int sph_report_load(sph_report *rep, const sph_manifest_entry *m, sph_error *err)
{
    sph_error e2;
    sph_error_clear(&e2);
    if (strcmp(m->kind, "case") == 0) {
        if (rep->ncases == sizeof rep->cases / sizeof rep->cases[0])
            return sph_error_set(err, SPH_EFORMAT, "too many cases in the manifest");
        if (sph_case_read(m->path, &rep->cases[rep->ncases], err))
            return err->code;
        strcpy(rep->cases[rep->ncases]->name, m->case_name);
        rep->ncases++;
    } else if (strcmp(m->kind, "missing") == 0) {
        char msg[1400];
        snprintf(msg, sizeof msg, "%s %s %s: %s", m->case_name, m->a, m->b, m->path);
        sph_report_missing(rep, msg);
    } else if (strcmp(m->kind, "rows") == 0) {
        sph_row *rows, *grown;
        size_t n;
        if (sph_rows_read(m->path, &rows, &n, &e2)) {
            char msg[1400];
            snprintf(msg, sizeof msg, "%s %s %s: no comparison rows (%s)", m->case_name, m->a, m->b, e2.msg);
            sph_report_missing(rep, msg);
            return SPH_OK;
        }
        grown = realloc(rep->rows, (rep->nrows + n + 1) * sizeof *grown);
        if (!grown) {
            free(rows);
            return sph_error_set(err, SPH_ENOMEM, "out of memory");
        }
        rep->rows = grown;
        memcpy(rep->rows + rep->nrows, rows, n * sizeof *rows);
        rep->nrows += n;
        free(rows);
    } else if (strcmp(m->kind, "variant") == 0) {
        sph_variant *v, *grown;
        size_t n;
        if (sph_variant_read(m->path, &v, &n, &e2)) {
            char msg[1400];
            snprintf(msg, sizeof msg, "%s %s %s: no variant row (%s)", m->case_name, m->a, m->b, e2.msg);
            sph_report_missing(rep, msg);
            return SPH_OK;
        }
        grown = realloc(rep->variants, (rep->nvariants + n + 1) * sizeof *grown);
        if (!grown) {
            free(v);
            return sph_error_set(err, SPH_ENOMEM, "out of memory");
        }
        rep->variants = grown;
        memcpy(rep->variants + rep->nvariants, v, n * sizeof *v);
        rep->nvariants += n;
        free(v);
    }
    return SPH_OK;
}

int sph_report_manifest_read(const char *path, sph_report *rep, sph_error *err)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    int lineno = 0;
    size_t cap = 0;
    if (!f)
        return sph_error_set(err, SPH_EIO, "%s: cannot open the manifest", path);
    while (fgets(line, sizeof line, f)) {
        size_t len = strlen(line);
        lineno++;
        while (len && (line[len - 1] == '\n' || line[len - 1] == '\r'))
            line[--len] = '\0';
        if (len == 0 || line[0] == '#')
            continue;
        if (strncmp(line, "suite\t", 6) == 0) {
            sph_error_copy(rep->suite, sizeof rep->suite, line + 6);
            continue;
        }
        if (rep->ne == cap) {
            sph_manifest_entry *g;
            cap = cap ? 2 * cap : 64;
            g = realloc(rep->e, cap * sizeof *g);
            if (!g) {
                fclose(f);
                return sph_error_set(err, SPH_ENOMEM, "out of memory");
            }
            rep->e = g;
        }
        if (!sph_report_entry(line, lineno, &rep->e[rep->ne])) {
            fclose(f);
            return sph_error_set(err, SPH_EFORMAT, "%s:%d: malformed manifest line", path, lineno);
        }
        rep->ne++;
    }
    fclose(f);
    {
        size_t i;
        for (i = 0; i < rep->ne; i++)
            if (strcmp(rep->e[i].kind, "case") == 0 && sph_report_load(rep, &rep->e[i], err))
                return err->code;
        for (i = 0; i < rep->ne; i++)
            if ((strcmp(rep->e[i].kind, "rows") == 0 || strcmp(rep->e[i].kind, "missing") == 0 ||
                 strcmp(rep->e[i].kind, "variant") == 0) &&
                sph_report_load(rep, &rep->e[i], err))
                return err->code;
    }
    return SPH_OK;
}

const sph_case *sph_report_case(const sph_report *rep, const char *name)
{
    size_t i;
    for (i = 0; i < rep->ncases; i++)
        if (strcmp(rep->cases[i]->name, name) == 0)
            return rep->cases[i];
    return NULL;
}
