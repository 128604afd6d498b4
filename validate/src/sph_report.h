#ifndef SPH_REPORT_H
#define SPH_REPORT_H

#include <stddef.h>
#include <stdio.h>

#include "sph_case.h"
#include "sph_error.h"
#include "sph_order.h"
#include "sph_rows.h"
#include "sph_variant.h"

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
} sph_manifest_entry;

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
    sph_order_fit fit;
} sph_report_order;

typedef struct {
    char suite[32];
    char code_version[128];
    char generated[32];
    sph_manifest_entry *e;
    size_t ne;
    sph_case *cases[32];
    size_t ncases;
    sph_row *rows;
    size_t nrows;
    char missing[64][1400];
    size_t nmissing;
    sph_report_order orders[256];
    size_t norders;
    sph_variant *variants;
    size_t nvariants;
} sph_report;

int sph_report_manifest_read(const char *path, sph_report *rep, sph_error *err);
const sph_case *sph_report_case(const sph_report *rep, const char *name);
int sph_report_orders(sph_report *rep, sph_error *err);
int sph_report_tables_write(const sph_report *rep, const char *dir, sph_error *err);
int sph_report_plots_write(const sph_report *rep, const char *dir, sph_error *err);
FILE *sph_report_open(const char *dir, const char *name, sph_error *err);
int sph_report_close(FILE *f, const char *dir, const char *name, sph_error *err);

/* formatting shared by the tables (sph_report_tables.c) */
const char *sph_report_num(char *buf, size_t cap, double x, const char *none);
void sph_report_tex_str(FILE *f, const char *s);
void sph_report_tex_num(FILE *f, double x, const char *none);
void sph_report_json_str(FILE *f, const char *s);
void sph_report_json_num(FILE *f, double x);

/* the variants study (sph_report_variants.c) */
void sph_report_variants_md(FILE *f, const sph_report *rep);
void sph_report_variants_json(FILE *f, const sph_report *rep);
int sph_report_variants_write(const sph_report *rep, const char *dir, sph_error *err);
int sph_report_variants_plots(const sph_report *rep, const sph_case *c, const char *dir, FILE *list,
                              sph_error *err);

#endif
