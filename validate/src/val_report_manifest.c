#include "val_report.h"

#include <stdlib.h>
#include <string.h>

static int val_report_field(char **p, char *dst, size_t cap)
{
    size_t n = strcspn(*p, "\t");
    if (n >= cap)
        return 0;
    memcpy(dst, *p, n);
    dst[n] = '\0';
    *p += n + ((*p)[n] == '\t');
    return 1;
}

static int val_report_entry(char *line, int lineno, val_manifest_entry *m)
{
    char *p = line;
    memset(m, 0, sizeof *m);
    m->line = lineno;
    if (!val_report_field(&p, m->kind, sizeof m->kind) || !val_report_field(&p, m->case_name, sizeof m->case_name))
        return 0;
    if (strcmp(m->kind, "case") == 0 || strcmp(m->kind, "gold") == 0)
        return val_report_field(&p, m->path, sizeof m->path) && m->path[0];
    if (strcmp(m->kind, "fem") == 0)
        return val_report_field(&p, m->a, sizeof m->a) && val_report_field(&p, m->path, sizeof m->path) &&
               m->path[0];
    if (strcmp(m->kind, "sph") == 0 || strcmp(m->kind, "rows") == 0 || strcmp(m->kind, "missing") == 0 ||
        strcmp(m->kind, "graded") == 0 ||
        strcmp(m->kind, "variant") == 0 || strcmp(m->kind, "vsph") == 0)
        return val_report_field(&p, m->a, sizeof m->a) && val_report_field(&p, m->b, sizeof m->b) &&
               val_report_field(&p, m->path, sizeof m->path) && m->path[0];
    return 0;
}

static void val_report_missing(val_report *rep, const char *msg)
{
    if (rep->nmissing < sizeof rep->missing / sizeof rep->missing[0]) {
        snprintf(rep->missing[rep->nmissing], sizeof rep->missing[0], "%s", msg);
        rep->nmissing++;
    }
}

/* Appends the records of m's file to all (n of them); a file that cannot be read is a missing comparison
   (what: why, in the report's list). */
static int val_report_append(val_report *rep, const val_manifest_entry *m, const val_record *type, const char *what,
                             void **all, size_t *n)
{
    void *got;
    char *grown;
    size_t k;
    if (val_csv_read_records(m->path, type, &got, &k)) {
        char msg[1400];
        snprintf(msg, sizeof msg, "%s %s %s: %s (%s)", m->case_name, m->a, m->b, what, sph_error_message());
        val_report_missing(rep, msg);
        return SPH_OK;
    }
    grown = realloc(*all, (*n + k + 1) * type->size);
    if (!grown) {
        free(got);
        return sph_error(SPH_ENOMEM, "out of memory");
    }
    memcpy(grown + *n * type->size, got, k * type->size);
    *all = grown;
    *n += k;
    free(got);
    return SPH_OK;
}

static int val_report_load(val_report *rep, const val_manifest_entry *m)
{
    if (strcmp(m->kind, "case") == 0) {
        if (rep->ncases == sizeof rep->cases / sizeof rep->cases[0])
            return sph_error(SPH_EFORMAT, "too many cases in the manifest");
        {
            int rc = sph_case_read(m->path, &rep->cases[rep->ncases]);
            if (rc)
                return rc;
        }
        strcpy(rep->cases[rep->ncases]->name, m->case_name);
        rep->ncases++;
    } else if (strcmp(m->kind, "missing") == 0) {
        char msg[1400];
        snprintf(msg, sizeof msg, "%s %s %s: %s", m->case_name, m->a, m->b, m->path);
        val_report_missing(rep, msg);
    } else if (strcmp(m->kind, "rows") == 0 || strcmp(m->kind, "variant") == 0) {
        int rows = strcmp(m->kind, "rows") == 0;
        void *all = rows ? (void *)rep->rows : (void *)rep->variants;
        int rc = val_report_append(rep, m, rows ? &val_rows_record : &val_variant_record,
                                   rows ? "no comparison rows" : "no variant row", &all,
                                   rows ? &rep->nrows : &rep->nvariants);
        if (rows)
            rep->rows = all;
        else
            rep->variants = all;
        return rc;
    }
    return SPH_OK;
}

int val_report_manifest_read(const char *path, val_report *rep)
{
    FILE *f = fopen(path, "r");
    char line[4096];
    int lineno = 0;
    size_t cap = 0, i;
    int pass;
    if (!f)
        return sph_error(SPH_EIO, "%s: cannot open the manifest", path);
    while (fgets(line, sizeof line, f)) {
        size_t len = strlen(line);
        lineno++;
        while (len && (line[len - 1] == '\n' || line[len - 1] == '\r'))
            line[--len] = '\0';
        if (len == 0 || line[0] == '#')
            continue;
        if (strncmp(line, "suite\t", 6) == 0) {
            snprintf(rep->suite, sizeof rep->suite, "%.*s", (int)sizeof rep->suite - 1, line + 6);
            continue;
        }
        if (rep->ne == cap) {
            val_manifest_entry *g;
            cap = cap ? 2 * cap : 64;
            g = realloc(rep->e, cap * sizeof *g);
            if (!g) {
                fclose(f);
                return sph_error(SPH_ENOMEM, "out of memory");
            }
            rep->e = g;
        }
        if (!val_report_entry(line, lineno, &rep->e[rep->ne])) {
            fclose(f);
            return sph_error(SPH_EFORMAT, "%s:%d: malformed manifest line", path, lineno);
        }
        rep->ne++;
    }
    fclose(f);
    /* the cases first: the rows are judged against them */
    for (pass = 0; pass < 2; pass++)
        for (i = 0; i < rep->ne; i++) {
            int is_case = strcmp(rep->e[i].kind, "case") == 0;
            int rc = is_case == !pass ? val_report_load(rep, &rep->e[i]) : SPH_OK;
            if (rc)
                return rc;
        }
    return SPH_OK;
}

const sph_case *val_report_case(const val_report *rep, const char *name)
{
    size_t i;
    for (i = 0; i < rep->ncases; i++)
        if (strcmp(rep->cases[i]->name, name) == 0)
            return rep->cases[i];
    return NULL;
}
