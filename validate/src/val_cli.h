/* Command-line options of the harness's programs: "--name VALUE" pairs into string slots, and
 * --particles N; -h/--help prints the usage. */
#ifndef VAL_CLI_H
#define VAL_CLI_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    const char *name;
    const char **dst;
} val_cli_opt;

/* s as a count: digits only (no sign, no blanks), no overflow, > 0. Returns 0 and *n, or -1. */
int val_cli_count(const char *s, long *n);

/* Returns 1 on success, 0 on an error (reported on stderr with prog), exits 0 after --help. */
int val_cli_options(int argc, char **argv, const char *prog, const val_cli_opt *opts, int nopts, long *particles,
                    void (*usage)(FILE *));

/* Closes f, opened by sph_file_open(out) and written with the result rc: renamed to OUT when rc is SPH_OK,
   else removed; returns rc, or the error of the commit. */
int val_cli_commit(FILE *f, const char *out, int rc);

/* The end of a program's run with the result rc: after an error OUT.error holds its message (read by the
   report), OUT is removed and stderr says "PROG: error (name): message"; else a stale OUT.error is removed.
   Returns 2 after an error, else 0. */
int val_cli_finish(const char *prog, const char *out, int rc);

#endif
