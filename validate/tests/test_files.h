/* Shared helpers of the harness's tests: files in the test directory TEST_FILES_DIR (an expression
 * the including file defines) and reading the gnuplot data files the report writes. */
#ifndef SPH_TEST_FILES_H
#define SPH_TEST_FILES_H

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "test_case_text.h"

#define assert_near(a, b, tol) assert_near_impl((a), (b), (tol), #a, __FILE__, __LINE__)
static inline void assert_near_impl(double a, double b, double tol, const char *expr, const char *file, int line)
{
    if (!(fabs(a - b) <= tol))
        fail_msg("%s:%d: %s = %.17g, expected %.17g +- %g", file, line, expr, a, b, tol);
}

static inline const char *path_of(const char *name)
{
    static char buf[8][1200];
    static int k;
    char *p = buf[k++ % 8];
    snprintf(p, 1200, "%s/%s", TEST_FILES_DIR, name);
    return p;
}

static inline void write_file(const char *name, const char *text)
{
    FILE *f = fopen(path_of(name), "w");
    assert_non_null(f);
    fputs(text, f);
    fclose(f);
}

static inline int count_prefix(const char *name, const char *prefix)
{
    FILE *f = fopen(path_of(name), "r");
    char line[4096];
    int n = 0;
    assert_non_null(f);
    while (fgets(line, sizeof line, f))
        n += strncmp(line, prefix, strlen(prefix)) == 0;
    fclose(f);
    return n;
}

static inline int count_substr(const char *name, const char *s)
{
    FILE *f = fopen(path_of(name), "r");
    char line[4096];
    int n = 0;
    assert_non_null(f);
    while (fgets(line, sizeof line, f))
        n += strstr(line, s) != NULL;
    fclose(f);
    return n;
}

/* column col (0-based) of the data rows of block b (0-based) of a gnuplot data file */
static inline int read_block(const char *name, int b, int col, double *out, int max)
{
    FILE *f = fopen(path_of(name), "r");
    char line[4096];
    int block = -1, n = 0;
    assert_non_null(f);
    while (fgets(line, sizeof line, f)) {
        char *p = line;
        int c;
        if (line[0] == '"') {
            block++;
            continue;
        }
        if (line[0] == '#' || line[0] == '\n' || block != b)
            continue;
        for (c = 0; c < col; c++)
            strtod(p, &p);
        if (n < max)
            out[n++] = strtod(p, NULL);
    }
    fclose(f);
    return n;
}

#endif
