/* The nightly overview page, reports/nightly/index.html: the history of the nightly runs (one line each:
 * date, commit, verdict counts of its report, the regression check's outcome, links) and the trend plots.
 * Its input is a list that validate/sph-collect writes, one tab-separated line each, paths relative to
 * the page's directory:
 *   run    DIR  DATE  COMMIT      a nightly run (DIR/report/metrics.json, DIR/regress.txt, ...)
 *   trend  PNG                    a trend plot (PNG inline; the .pdf and .dat beside it linked)
 *   file   PATH  LABEL            a link (the history CSV)                                          */
#include "val_report.h"

#include <string.h>

typedef struct {
    char kind[8], a[1024], b[256], c[256];
} val_nightly_line;

/* "a", "a b", "a b c" split on tabs into the line's fields; 0 when a field is too long or the kind unknown */
static int val_nightly_parse(char *s, val_nightly_line *l)
{
    char *field[4] = {l->kind, l->a, l->b, l->c};
    const size_t cap[4] = {sizeof l->kind, sizeof l->a, sizeof l->b, sizeof l->c};
    int k;
    memset(l, 0, sizeof *l);
    for (k = 0; k < 4 && *s; k++) {
        size_t n = strcspn(s, "\t");
        if (n >= cap[k])
            return 0;
        memcpy(field[k], s, n);
        field[k][n] = '\0';
        s += n + (s[n] == '\t');
    }
    if (!strcmp(l->kind, "run"))
        return l->a[0] && l->b[0] && l->c[0];
    if (!strcmp(l->kind, "trend"))
        return l->a[0] != '\0';
    if (!strcmp(l->kind, "file"))
        return l->a[0] && l->b[0];
    return 0;
}

/* The verdict counts of DIR/report/metrics.json as coloured cells; "-" cells when it cannot be read. */
static void val_nightly_counts(FILE *f, const char *dir, const char *run)
{
    static const char *const names[5] = {"PASS", "FAIL", "inconclusive", "expected-fail", "info"};
    char path[2400];
    json_t *root, *counts;
    int k;
    snprintf(path, sizeof path, "%s/%s/report/metrics.json", dir, run);
    root = json_load_file(path, 0, NULL);
    counts = root ? json_object_get(root, "counts") : NULL;
    for (k = 0; k < 5; k++) {
        json_t *v = counts ? json_object_get(counts, names[k]) : NULL;
        if (json_is_integer(v))
            fprintf(f, "<td class=\"n %s\">%lld</td>", json_integer_value(v) ? names[k] : "", (long long)json_integer_value(v));
        else
            fputs("<td>-</td>", f);
    }
    json_decref(root);
}

/* the first line of DIR/regress.txt */
static void val_nightly_regress(FILE *f, const char *dir, const char *run)
{
    char path[2400], line[1024] = "";
    FILE *t;
    snprintf(path, sizeof path, "%s/%s/regress.txt", dir, run);
    t = fopen(path, "r");
    if (t) {
        if (!fgets(line, sizeof line, t))
            line[0] = '\0';
        fclose(t);
    }
    line[strcspn(line, "\n")] = '\0';
    fputs("<td>", f);
    val_report_html_text(f, line[0] ? line : "-");
    fputs("</td>", f);
}

static void val_nightly_run(FILE *f, const char *dir, const val_nightly_line *l)
{
    static const char *const files[][2] = {{"report/index.html", "report"}, {"rows.csv", "rows.csv"},
                                           {"meta.txt", "meta.txt"}, {"regress.txt", "regress.txt"}};
    size_t k;
    int n = 0;
    fputs("<tr><td>", f);
    val_report_html_text(f, l->b);
    fputs("</td><td><code>", f);
    val_report_html_text(f, l->c);
    fputs("</code></td>", f);
    val_nightly_counts(f, dir, l->a);
    val_nightly_regress(f, dir, l->a);
    fputs("<td>", f);
    for (k = 0; k < sizeof files / sizeof files[0]; k++) {
        char rel[1400];
        snprintf(rel, sizeof rel, "%s/%s", l->a, files[k][0]);
        if (!val_report_exists(dir, rel))
            continue;
        fputs(n++ ? ", " : "", f);
        val_report_html_link(f, rel, files[k][1]);
    }
    fputs("</td></tr>\n", f);
}

/* a trend plot, PATH.png: the figure of the report's plots */
static void val_nightly_trend(FILE *f, const char *dir, const char *png)
{
    char stem[1100];
    size_t n = strlen(png);
    if (n < 4 || strcmp(png + n - 4, ".png") || n - 4 >= sizeof stem)
        return;
    snprintf(stem, sizeof stem, "%.*s", (int)(n - 4), png);
    val_report_html_figure(f, dir, stem);
}

int val_report_nightly_write(const char *list, const char *dir)
{
    FILE *in = fopen(list, "r"), *f;
    char s[4096];
    val_nightly_line l;
    int pass, lineno, nruns = 0;
    if (!in)
        return sph_error(SPH_EIO, "%s: cannot open the nightly list", list);
    for (lineno = 0; fgets(s, sizeof s, in);) { /* checked whole before anything is written */
        lineno++;
        s[strcspn(s, "\r\n")] = '\0';
        if (!s[0] || s[0] == '#')
            continue;
        if (!val_nightly_parse(s, &l)) {
            fclose(in);
            return sph_error(SPH_EFORMAT, "%s:%d: malformed line", list, lineno);
        }
        nruns += !strcmp(l.kind, "run");
    }
    f = val_report_open(dir, "index.html");
    if (!f) {
        fclose(in);
        return SPH_EIO;
    }
    val_report_html_begin(f, "sphsolid nightly accuracy");
    fprintf(f, "<h1>sphsolid nightly accuracy</h1>\n<p>%d nightly runs, newest first; each links to its report.",
            nruns);
    for (pass = 0; pass < 3; pass++) {
        const char *kind = pass == 0 ? "file" : pass == 1 ? "run" : "trend";
        if (pass == 1)
            fputs("</p>\n<h2>History</h2>\n<table>\n<tr><th>date</th><th>commit</th><th>PASS</th><th>FAIL</th>"
                  "<th>inconclusive</th><th>expected-fail</th><th>info</th><th>regression check</th>"
                  "<th>files</th></tr>\n", f);
        if (pass == 2)
            fputs("</table>\n<h2>Trends</h2>\n", f);
        rewind(in);
        while (fgets(s, sizeof s, in)) {
            s[strcspn(s, "\r\n")] = '\0';
            if (!s[0] || s[0] == '#' || !val_nightly_parse(s, &l) || strcmp(l.kind, kind))
                continue;
            if (pass == 0) {
                fputs(" ", f);
                val_report_html_link(f, l.a, l.b);
                fputs(".", f);
            } else if (pass == 1)
                val_nightly_run(f, dir, &l);
            else
                val_nightly_trend(f, dir, l.a);
        }
    }
    fclose(in);
    val_report_html_end(f);
    return val_report_close(f, dir, "index.html");
}
