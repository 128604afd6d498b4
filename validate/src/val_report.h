#ifndef VAL_REPORT_H
#define VAL_REPORT_H

#include <stddef.h>
#include <stdio.h>

#include <jansson.h>

#include "sph_case.h"
#include "sph_error.h"
#include "val_order.h"
#include "val_rows.h"
#include "val_variant.h"

/* One manifest line (tab-separated): kind, case, a, b, path. Kinds:
   case <case> <ini>; gold <case> <csv>; fem <case> <label> <csv>;
   sph <case> <particles> <kernel> <csv>; rows <case> <particles> <kernel> <csv>;
   missing <case> <particles> <kernel> <why the rows are missing>;
   variant <case> <particles> <kernel/deformation/force> <variant row csv>;
   vsph <case> <particles> <kernel/deformation/force> <csv of that variant's run>;
   graded <case> - <name> <csv of another code's run> (its rows: rows <case> - <name> <csv>). */
typedef struct {
    char kind[8];
    char case_name[64];
    char a[64];
    char b[64];
    char path[1024];
    int line;
} val_manifest_entry;

typedef struct {
    char case_name[64];
    char kernel[32];
    char metric[32];
    size_t n;
    long particles[16];
    double dx[16];
    double e[16];
    double pair[16];
    int have_fit;
    val_order_fit fit;
} val_report_order;

typedef struct {
    char suite[512];
    char root[1024]; /* the repository: paths below it are shown relative to it ("" shows them as given) */
    char code_version[128];
    char generated[32];
    val_manifest_entry *e;
    size_t ne;
    sph_case *cases[32];
    size_t ncases;
    val_row *rows;
    size_t nrows;
    char missing[64][1400];
    size_t nmissing;
    val_report_order orders[256];
    size_t norders;
    val_variant *variants;
    size_t nvariants;
} val_report;

int val_report_manifest_read(const char *path, val_report *rep);
const sph_case *val_report_case(const val_report *rep, const char *name);
int val_report_orders(val_report *rep);
int val_report_tables_write(const val_report *rep, const char *dir);
int val_report_plots_write(const val_report *rep, const char *dir);
/* Whether the rows of the run of manifest entry m are in the report. */
int val_report_has_rows(const val_report *rep, const val_manifest_entry *m);
/* A line of plots.list: script, stem, then the gnuplot variables (datafile, plottitle, nblocks, extra). */
void val_report_plot_line(FILE *list, const char *script, const char *stem, const char *dat, const char *title,
                          int nblocks, const char *extra);
FILE *val_report_open(const char *dir, const char *name);
int val_report_close(FILE *f, const char *dir, const char *name);

/* path relative to rep->root when it lies below it, else path itself */
const char *val_report_rel(const val_report *rep, const char *path);
/* the case names of the manifest, in its order, joined by sep */
void val_report_case_list(const val_report *rep, char *buf, size_t cap, const char *sep);

/* The headline of one case (val_report_headline.c): one line per resolution x kernel (code), the rows of
   e_u, e_sigma (or, in an exact case, eu_l2, es_l2), balance and period; a column is shown only when the
   case has a row of its metric. */
enum {
    VAL_REPORT_HEAD_E_U,
    VAL_REPORT_HEAD_E_SIGMA,
    VAL_REPORT_HEAD_EU_L2,
    VAL_REPORT_HEAD_ES_L2,
    VAL_REPORT_HEAD_BALANCE,
    VAL_REPORT_HEAD_PERIOD,
    VAL_REPORT_NHEAD
};
extern const char *const val_report_head_metrics[VAL_REPORT_NHEAD];
typedef struct {
    long particles;
    char kernel[32];
    const val_row *r[VAL_REPORT_NHEAD];
} val_report_head_line;
/* Fills lines (at most cap, by resolution, kernels in the order of the rows) and have[] (a row of that
   metric exists); returns the number of lines. */
size_t val_report_headline(const val_report *rep, const char *case_name, val_report_head_line *lines, size_t cap,
                           int have[VAL_REPORT_NHEAD]);
void val_report_headline_md(FILE *f, const val_report *rep);

/* The web page (val_report_html.c): DIR/index.html, the headline tables with the verdicts coloured, the
   rows, every plot of DIR/plots.list inline and links to the report's files. */
int val_report_html_write(const val_report *rep, const char *dir);
/* HTML text with & < > " ' escaped; a relative URL percent-encoded (safe in an attribute too) */
void val_report_html_text(FILE *f, const char *s);
void val_report_html_url(FILE *f, const char *s);
/* <a href="href">text</a>; whether DIR/NAME can be opened */
void val_report_html_link(FILE *f, const char *href, const char *text);
int val_report_exists(const char *dir, const char *name);
/* A plot: STEM.png inline, linked to STEM.pdf, the caption linking PNG, PDF and STEM.dat where it exists
   in DIR (the PNG and PDF come from gnuplot after the page is written) */
void val_report_html_figure(FILE *f, const char *dir, const char *stem);
/* <!DOCTYPE html> ... <body> with the shared style sheet; the closing tags */
void val_report_html_begin(FILE *f, const char *title);
void val_report_html_end(FILE *f);
/* the nightly overview (val_report_nightly.c): LIST (tab-separated lines, see the file) -> DIR/index.html */
int val_report_nightly_write(const char *list, const char *dir);

/* formatting shared by the tables (val_report_tables.c) */
const char *val_report_num(char *buf, size_t cap, double x, const char *none);
/* A booktabs table: the comment line naming what it is, \begin{tabular}{columns}, the header row; closed
   with \bottomrule. */
FILE *val_report_tex_open(const char *dir, const char *name, const char *what, const char *columns,
                          const char *header);
int val_report_tex_close(FILE *f, const char *dir, const char *name);
void val_report_tex_str(FILE *f, const char *s);
/* x printed with fmt (%e or %g), an exponent as $m\times10^{e}$; none for NaN or an infinity. */
void val_report_tex_num(FILE *f, double x, const char *fmt, const char *none);
json_t *val_report_json_num(double x);

/* the field plots (val_report_fields.c): whether case c has [fields] and a gold field file; its plots
   <case>-fields (errors over time) and <case>-map-<N>-<kernel>-t<time> (heat maps at [fields] maps) */
int val_report_fields_any(const val_report *rep, const sph_case *c);
int val_report_fields_plots(const val_report *rep, const sph_case *c, const char *dir, FILE *list);

/* the variants study (val_report_variants.c) */
void val_report_variants_md(FILE *f, const val_report *rep);
json_t *val_report_variants_json(const val_report *rep);
int val_report_variants_write(const val_report *rep, const char *dir);
int val_report_variants_plots(const val_report *rep, const sph_case *c, const char *dir, FILE *list);

#endif
