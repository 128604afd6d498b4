/* Command-line options of the harness's programs: "--name VALUE" pairs into string slots, and
 * --particles N; -h/--help prints the usage. */
#ifndef SPH_CLI_H
#define SPH_CLI_H

#include <stdio.h>

typedef struct {
    const char *name;
    const char **dst;
} sph_cli_opt;

/* Returns 1 on success, 0 on an error (reported on stderr with prog), exits 0 after --help. */
int sph_cli_options(int argc, char **argv, const char *prog, const sph_cli_opt *opts, int nopts, long *particles,
                    void (*usage)(FILE *));

#endif
