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

/* Returns 1 on success, 0 on an error (reported on stderr with prog), exits 0 after --help. */
int val_cli_options(int argc, char **argv, const char *prog, const val_cli_opt *opts, int nopts, long *particles,
                    void (*usage)(FILE *));

/* OUT.error holds the message of a comparison that could not be made (read by the report); msg NULL:
 * the comparison was made, a stale OUT.error is removed. With a message OUT itself is removed. */
void val_cli_error_file(const char *out, const char *msg);

#endif
