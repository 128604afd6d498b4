#include "val_report.h"

#include <stdlib.h>
#include <string.h>

#include "val_compare.h"

/* The page is polyglot HTML5 (well-formed XML too: void elements closed, every attribute quoted), so
   that an XML parser checks it; no script, the style sheet inline. */

void val_report_html_text(FILE *f, const char *s)
{
    for (; *s; s++)
        switch (*s) {
        case '&': fputs("&amp;", f); break;
        case '<': fputs("&lt;", f); break;
        case '>': fputs("&gt;", f); break;
        case '"': fputs("&quot;", f); break;
        case '\'': fputs("&#39;", f); break;
        default: fputc(*s, f);
        }
}

/* RFC 3986: unreserved characters and the path separator as they are, every other byte %XX */
void val_report_html_url(FILE *f, const char *s)
{
    for (; *s; s++) {
        unsigned char c = (unsigned char)*s;
        if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || strchr("-._~/", c))
            fputc(c, f);
        else
            fprintf(f, "%%%02X", c);
    }
}

void val_report_html_begin(FILE *f, const char *title)
{
    fputs("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\"/>\n"
          "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n<title>", f);
    val_report_html_text(f, title);
    fputs("</title>\n<style>\n"
          "body { font-family: 'DejaVu Sans', sans-serif; margin: 1.5em; color: #222; max-width: 1400px; }\n"
          "table { border-collapse: collapse; margin: 0.5em 0 1em 0; font-size: 90%; }\n"
          "th, td { border: 1px solid #bbb; padding: 0.15em 0.4em; }\n"
          "th { background: #eee; } td.n { text-align: right; font-variant-numeric: tabular-nums; }\n"
          ".PASS { background: #c8efc8; } .FAIL { background: #f6b8b8; font-weight: bold; }\n"
          ".inconclusive { background: #fbe9a6; } .expected-fail { background: #dcdcf4; } .info { color: #666; }\n"
          "td.PASS, td.FAIL, td.inconclusive, td.expected-fail, td.info { white-space: nowrap; }\n"
          "span.v { padding: 0.1em 0.5em; border-radius: 0.3em; margin-right: 0.4em; }\n"
          "figure { display: inline-block; margin: 0.5em; vertical-align: top; }\n"
          "figure img { width: 560px; border: 1px solid #ccc; } figcaption { font-size: 90%; }\n"
          "</style>\n</head>\n<body>\n", f);
}

void val_report_html_end(FILE *f)
{
    fputs("</body>\n</html>\n", f);
}

void val_report_html_link(FILE *f, const char *href, const char *text)
{
    fputs("<a href=\"", f);
    val_report_html_url(f, href);
    fputs("\">", f);
    val_report_html_text(f, text);
    fputs("</a>", f);
}

/* a cell with a number, "-" when there is none */
static void val_report_html_num(FILE *f, double x, const char *none)
{
    char b[32];
    fputs("<td class=\"n\">", f);
    val_report_html_text(f, val_report_num(b, sizeof b, x, none));
    fputs("</td>", f);
}

static void val_report_html_verdict(FILE *f, val_verdict v)
{
    fprintf(f, "<td class=\"%s\">%s</td>", val_verdict_name(v), val_verdict_name(v));
}

static void val_report_html_headline(FILE *f, const val_report *rep, const char *case_name)
{
    static val_report_head_line lines[256];
    int have[VAL_REPORT_NHEAD], m;
    size_t k, n = val_report_headline(rep, case_name, lines, sizeof lines / sizeof lines[0], have);
    if (!n)
        return;
    fputs("<table class=\"headline\">\n<tr><th>resolution</th><th>kernel</th>", f);
    for (m = 0; m < VAL_REPORT_NHEAD; m++)
        if (have[m])
            fprintf(f, "<th>%s</th><th>threshold</th><th>verdict</th>", val_report_head_metrics[m]);
    fputs("</tr>\n", f);
    for (k = 0; k < n; k++) {
        if (lines[k].particles > 0) /* 0: a graded run that states no particle count */
            fprintf(f, "<tr><td class=\"n\">%ld</td><td>", lines[k].particles);
        else
            fputs("<tr><td class=\"n\">-</td><td>", f);
        val_report_html_text(f, lines[k].kernel);
        fputs("</td>", f);
        for (m = 0; m < VAL_REPORT_NHEAD; m++) {
            const val_row *r = lines[k].r[m];
            if (!have[m])
                continue;
            if (!r) {
                fputs("<td>-</td><td>-</td><td>-</td>", f);
                continue;
            }
            val_report_html_num(f, r->value, "n/a");
            val_report_html_num(f, r->threshold, "-");
            val_report_html_verdict(f, r->verdict);
        }
        fputs("</tr>\n", f);
    }
    fputs("</table>\n", f);
}

/* the rows with a threshold (judged 1) or the info rows (judged 0) */
static void val_report_html_rows(FILE *f, const val_report *rep, int judged)
{
    size_t i;
    fputs("<table>\n<tr><th>case</th><th>resolution</th><th>kernel</th><th>metric</th><th>value</th>"
          "<th>threshold</th><th>reference</th><th>reference error</th><th>verdict</th><th>vs matched FEM</th>"
          "<th>vs paper FEM</th></tr>\n", f);
    for (i = 0; i < rep->nrows; i++) {
        const val_row *r = &rep->rows[i];
        if (judged == (r->verdict == VAL_VERDICT_INFO))
            continue;
        fputs("<tr><td>", f);
        val_report_html_text(f, r->case_name);
        fprintf(f, "</td><td class=\"n\">%ld</td><td>", r->particles);
        val_report_html_text(f, r->kernel);
        fputs("</td><td>", f);
        val_report_html_text(f, r->metric);
        fputs("</td>", f);
        val_report_html_num(f, r->value, "n/a");
        val_report_html_num(f, r->threshold, "-");
        fputs("<td>", f);
        val_report_html_text(f, r->reference);
        fputs("</td>", f);
        val_report_html_num(f, r->ref_err, "-");
        val_report_html_verdict(f, r->verdict);
        val_report_html_num(f, r->matched.value, "-");
        val_report_html_num(f, r->paper.value, "-");
        fputs("</tr>\n", f);
    }
    fputs("</table>\n", f);
}

/* the plots of plots.list: stem per line (the second field) */
typedef struct {
    char (*stem)[256];
    size_t n;
} val_report_stems;

static int val_report_stems_read(const char *dir, val_report_stems *s)
{
    char path[2048], line[16384];
    FILE *f;
    size_t cap = 0;
    s->stem = NULL;
    s->n = 0;
    snprintf(path, sizeof path, "%s/plots.list", dir);
    f = fopen(path, "r");
    if (!f)
        return sph_error(SPH_EIO, "%s: cannot open", path);
    while (fgets(line, sizeof line, f)) {
        char *p = strchr(line, '\t');
        size_t len = p ? strcspn(p + 1, "\t\n") : 0;
        if (!p || len == 0 || len >= sizeof s->stem[0])
            continue;
        if (s->n == cap) {
            void *g = realloc(s->stem, (cap = cap ? 2 * cap : 32) * sizeof s->stem[0]);
            if (!g) {
                fclose(f);
                return sph_error(SPH_ENOMEM, "out of memory");
            }
            s->stem = g;
        }
        memcpy(s->stem[s->n], p + 1, len);
        s->stem[s->n][len] = '\0';
        s->n++;
    }
    fclose(f);
    return SPH_OK;
}

/* the case a plot belongs to: the longest case name that, with '-', begins its stem (NULL: all cases) */
static const char *val_report_stem_case(const val_report *rep, const char *stem)
{
    const char *best = NULL;
    size_t i;
    for (i = 0; i < rep->ncases; i++) {
        const char *cn = rep->cases[i]->name;
        size_t n = strlen(cn);
        if (!strncmp(stem, cn, n) && stem[n] == '-' && (!best || n > strlen(best)))
            best = cn;
    }
    return best;
}

int val_report_exists(const char *dir, const char *name)
{
    char path[2400];
    FILE *t;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    t = fopen(path, "r");
    if (t)
        fclose(t);
    return t != NULL;
}

void val_report_html_figure(FILE *f, const char *dir, const char *stem)
{
    const char *base = strrchr(stem, '/');
    char png[1100], pdf[1100], dat[1100];
    base = base ? base + 1 : stem;
    snprintf(png, sizeof png, "%s.png", stem);
    snprintf(pdf, sizeof pdf, "%s.pdf", stem);
    snprintf(dat, sizeof dat, "%s.dat", stem);
    fputs("<figure><a href=\"", f);
    val_report_html_url(f, pdf);
    fputs("\"><img src=\"", f);
    val_report_html_url(f, png);
    fputs("\" alt=\"", f);
    val_report_html_text(f, base);
    fputs("\"/></a><figcaption>", f);
    val_report_html_text(f, base);
    fputs(": ", f);
    val_report_html_link(f, png, "PNG");
    fputs(", ", f);
    val_report_html_link(f, pdf, "PDF");
    if (val_report_exists(dir, dat)) {
        fputs(", ", f);
        val_report_html_link(f, dat, "data");
    }
    fputs("</figcaption></figure>\n", f);
}

/* Each plot of the case (case_name NULL: those of all cases). */
static void val_report_html_plots(FILE *f, const val_report *rep, const val_report_stems *s, const char *case_name,
                                  const char *dir)
{
    size_t i;
    for (i = 0; i < s->n; i++) {
        const char *c = val_report_stem_case(rep, s->stem[i]);
        if (case_name ? !c || strcmp(c, case_name) : c != NULL)
            continue;
        val_report_html_figure(f, dir, s->stem[i]);
    }
}

int val_report_html_write(const val_report *rep, const char *dir)
{
    static const char *const files[] = {"summary.md", "summary.csv", "summary.tex", "metrics.json",
                                        "convergence.csv", "variants.csv", "variants.tex", "manifest.tsv",
                                        "plots.list"};
    FILE *f;
    val_report_stems stems;
    size_t i, c[5], nf = 0;
    char cases[2048];
    int v, rc = val_report_stems_read(dir, &stems);
    if (rc)
        return rc;
    f = val_report_open(dir, "index.html");
    if (!f) {
        free(stems.stem);
        return SPH_EIO;
    }
    val_report_case_list(rep, cases, sizeof cases, ", ");
    val_report_html_begin(f, "sphsolid validation report");
    fputs("<h1>sphsolid validation report</h1>\n<p>Cases: ", f);
    val_report_html_text(f, cases);
    fputs(". Code version <code>", f);
    val_report_html_text(f, rep->code_version);
    fputs("</code>, generated ", f);
    val_report_html_text(f, rep->generated);
    fputs(".</p>\n<p>", f);
    for (v = 0; v < 5; v++)
        c[v] = val_compare_count(rep->rows, rep->nrows, (val_verdict)v);
    fprintf(f, "%zu rows: ", rep->nrows);
    {
        static const val_verdict order[5] = {VAL_VERDICT_PASS, VAL_VERDICT_FAIL, VAL_VERDICT_INCONCLUSIVE,
                                             VAL_VERDICT_XFAIL, VAL_VERDICT_INFO};
        for (v = 0; v < 5; v++)
            fprintf(f, "<span class=\"v %s\">%zu %s</span>", val_verdict_name(order[v]), c[order[v]],
                    val_verdict_name(order[v]));
    }
    if (rep->nmissing)
        fputs(" <strong class=\"FAIL\">The report is incomplete.</strong>", f);
    fputs("</p>\n<p>Data: ", f);
    for (i = 0; i < sizeof files / sizeof files[0]; i++) {
        if (!val_report_exists(dir, files[i]))
            continue;
        fputs(nf++ ? ", " : "", f);
        val_report_html_link(f, files[i], files[i]);
    }
    fputs(". How to read the tables: <code>docs/harness.md</code> of the repository.</p>\n", f);
    if (rep->nmissing) {
        fputs("<h2>Missing comparisons</h2>\n<ul>\n", f);
        for (i = 0; i < rep->nmissing; i++) {
            fputs("<li>", f);
            val_report_html_text(f, rep->missing[i]);
            fputs("</li>\n", f);
        }
        fputs("</ul>\n", f);
    }
    /* the headline tables of every case first (the verdicts in one screen), then each case's plots */
    fputs("<section>\n<h2>Headline: per case, resolution x kernel</h2>\n", f);
    for (i = 0; i < rep->ncases; i++) {
        fputs("<h3>", f);
        val_report_html_text(f, rep->cases[i]->name);
        fputs("</h3>\n", f);
        val_report_html_headline(f, rep, rep->cases[i]->name);
    }
    fputs("</section>\n", f);
    for (i = 0; i < rep->ncases; i++) {
        fputs("<section>\n<h2>Plots: ", f);
        val_report_html_text(f, rep->cases[i]->name);
        fputs("</h2>\n", f);
        val_report_html_plots(f, rep, &stems, rep->cases[i]->name, dir);
        fputs("</section>\n", f);
    }
    fputs("<section>\n<h2>Plots: all cases</h2>\n", f);
    val_report_html_plots(f, rep, &stems, NULL, dir);
    fputs("</section>\n<section>\n<h2>Rows with a threshold</h2>\n", f);
    val_report_html_rows(f, rep, 1);
    fprintf(f, "<details><summary>Info rows (%zu, no threshold)</summary>\n", c[VAL_VERDICT_INFO]);
    val_report_html_rows(f, rep, 0);
    fputs("</details>\n</section>\n", f);
    val_report_html_end(f);
    free(stems.stem);
    return val_report_close(f, dir, "index.html");
}
