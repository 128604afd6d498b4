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
   vsph <case> <particles> <kernel/deformation/force> <csv of that variant's run>. */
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
    char metric[16];
    size_t n;
    long particles[16];
    double dx[16];
    double e[16];
    double pair[16];
    int have_fit;
    val_order_fit fit;
} val_report_order;

typedef struct {
    char suite[32];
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
FILE *val_report_open(const char *dir, const char *name);
int val_report_close(FILE *f, const char *dir, const char *name);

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

/* the variants study (val_report_variants.c) */
void val_report_variants_md(FILE *f, const val_report *rep);
json_t *val_report_variants_json(const val_report *rep);
int val_report_variants_write(const val_report *rep, const char *dir);
int val_report_variants_plots(const val_report *rep, const sph_case *c, const char *dir, FILE *list);

#endif
