#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sph_file.h"
#include "val_cli.h"
#include "val_variant.h"
#include "sph_version.h"

typedef struct {
    const char *case_path, *run, *gold, *kernel, *deformation, *force, *out;
    long particles;
} val_variant_cli;

static void val_variant_usage(FILE *f)
{
    fputs("usage: sph_variant --case CASE.ini --run RUN.csv --gold GOLD.csv --particles N --kernel K\n"
          "                   --deformation D --force F -o ROWS.csv\n"
          "Measures one formulation variant against the gold reference (e_u, e_sigma, drift, balance, hg,\n"
          "wall time) and writes its row. A run that broke down (RUN.csv.broken from sph-run, no RUN.csv)\n"
          "gives a row that says when and why: a result, exit 0. Exit 2: an input error (ROWS.csv.error).\n", f);
}

static int val_variant_cli_parse(int argc, char **argv, val_variant_cli *o)
{
    memset(o, 0, sizeof *o);
    {
        const val_cli_opt opts[] = {{"--case", &o->case_path}, {"--run", &o->run},     {"--gold", &o->gold},
                                    {"--kernel", &o->kernel},  {"--deformation", &o->deformation},
                                    {"--force", &o->force},    {"-o", &o->out}};
        if (!val_cli_options(argc, argv, "sph_variant", opts, (int)(sizeof opts / sizeof opts[0]), &o->particles,
                             val_variant_usage))
            return 0;
    }
    if (!o->case_path || !o->run || !o->gold || !o->kernel || !o->deformation || !o->force || !o->out ||
        o->particles <= 0) {
        fputs("sph_variant: every option is required\n", stderr);
        return 0;
    }
    return 1;
}

static int val_variant_cli_write(const val_variant_cli *o, const val_variant *v)
{
    FILE *f = sph_file_open(o->out);
    if (!f)
        return SPH_EIO;
    fprintf(f, "# comparator: sph_variant %s\n# case_file: %s\n# run: %s\n# gold: %s\n", SPH_CODE_VERSION,
            o->case_path, o->run, o->gold);
    return val_cli_commit(f, o->out, val_csv_write_records(f, &val_variant_record, v, 1));
}

int main(int argc, char **argv)
{
    val_variant_cli o;
    val_variant_key key;
    val_variant v;
    sph_case *c = NULL;
    int rc;

    gsl_set_error_handler_off();
    sph_error_clear();
    if (!val_variant_cli_parse(argc, argv, &o)) {
        val_variant_usage(stderr);
        return 2;
    }
    key.particles = o.particles;
    key.kernel = o.kernel;
    key.deformation = o.deformation;
    key.force = o.force;
    rc = sph_case_read(o.case_path, &c);
    if (!rc)
        rc = val_variant_from_files(c, &key, o.run, o.gold, &v);
    if (!rc)
        rc = val_variant_cli_write(&o, &v);
    sph_case_free(c);
    if (val_cli_finish("sph_variant", o.out, rc))
        return 2;
    if (v.status == VAL_VARIANT_BROKE)
        printf("%s %ld %s %s %s: broke down at t = %.4g (step %ld): %s\n", v.case_name, v.particles, v.kernel,
               v.deformation, v.force, v.t_break, v.step_break, v.reason);
    else
        printf("%s %ld %s %s %s: e_u %.3e, e_sigma %.3e, drift %.3e, balance %.3e, hg %.3g, wall %.3g s\n",
               v.case_name, v.particles, v.kernel, v.deformation, v.force, v.e_u, v.e_sigma, v.drift, v.balance,
               v.hg, v.wall_s);
    return 0;
}
