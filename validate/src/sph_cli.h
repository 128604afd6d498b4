/* Command-line options of the harness's programs: "--name VALUE" pairs into string slots, and
 * --particles N; -h/--help prints the usage. */
#ifndef SPH_CLI_H
#define SPH_CLI_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    const char *name;
    const char **dst;
} sph_cli_opt;

/* Returns 1 on success, 0 on an error (reported on stderr with prog), exits 0 after --help. */
int sph_cli_options(int argc, char **argv, const char *prog, const sph_cli_opt *opts, int nopts, long *particles,
                    void (*usage)(FILE *));

/* An output written whole or not at all: sph_cli_open_tmp opens PATH.tmp (tmp receives the name), and
 * sph_cli_commit closes it and renames it to path when ok (else removes it); SPH_OK or SPH_EIO. */
FILE *sph_cli_open_tmp(const char *path, char *tmp, size_t len);
int sph_cli_commit(FILE *f, const char *tmp, const char *path, int ok);

/* OUT.error holds the message of a comparison that could not be made (read by the report); msg NULL:
 * the comparison was made, a stale OUT.error is removed. With a message OUT itself is removed. */
void sph_cli_error_file(const char *out, const char *msg);

#endif
