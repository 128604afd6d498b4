#include "val_report.h"

#include <string.h>

/* The metrics a reader looks at first (SPEC section 7): corner trajectory and centre stress against the
   gold, or, in an exact case, the field errors against u* instead; the energy balance; the oscillation
   period of the cases that measure one. */
const char *const val_report_head_metrics[VAL_REPORT_NHEAD] = {"e_u", "e_sigma", "eu_l2", "es_l2", "balance",
                                                               "period"};

const char *val_report_rel(const val_report *rep, const char *path)
{
    size_t n = strlen(rep->root);
    while (n > 1 && rep->root[n - 1] == '/')
        n--;
    if (n && !strncmp(path, rep->root, n) && path[n] == '/')
        return path + n + 1;
    return path;
}

void val_report_case_list(const val_report *rep, char *buf, size_t cap, const char *sep)
{
    size_t i, len = 0;
    if (cap)
        buf[0] = '\0';
    for (i = 0; i < rep->ncases && len < cap; i++) {
        int n = snprintf(buf + len, cap - len, "%s%s", i ? sep : "", rep->cases[i]->name);
        if (n < 0)
            break;
        len += (size_t)n;
    }
}

static int val_report_head_metric(const char *metric)
{
    int m;
    for (m = 0; m < VAL_REPORT_NHEAD; m++)
        if (!strcmp(metric, val_report_head_metrics[m]))
            return m;
    return -1;
}

size_t val_report_headline(const val_report *rep, const char *case_name, val_report_head_line *lines, size_t cap,
                           int have[VAL_REPORT_NHEAD])
{
    size_t i, j, n = 0;
    memset(have, 0, VAL_REPORT_NHEAD * sizeof have[0]);
    for (i = 0; i < rep->nrows; i++) {
        const val_row *r = &rep->rows[i];
        int m = val_report_head_metric(r->metric);
        if (m < 0 || strcmp(r->case_name, case_name))
            continue;
        for (j = 0; j < n; j++)
            if (lines[j].particles == r->particles && !strcmp(lines[j].kernel, r->kernel))
                break;
        if (j == n) {
            if (n == cap)
                continue;
            memset(&lines[n], 0, sizeof lines[n]);
            lines[n].particles = r->particles;
            snprintf(lines[n].kernel, sizeof lines[n].kernel, "%s", r->kernel);
            n++;
        }
        /* a metric with two rows (a second reference): the judged one, else the first */
        if (!lines[j].r[m] || (lines[j].r[m]->verdict == VAL_VERDICT_INFO && r->verdict != VAL_VERDICT_INFO))
            lines[j].r[m] = r;
        have[m] = 1;
    }
    /* an exact case: its probe errors are relative to probe values near zero; the field errors say more */
    if (have[VAL_REPORT_HEAD_EU_L2] || have[VAL_REPORT_HEAD_ES_L2])
        have[VAL_REPORT_HEAD_E_U] = have[VAL_REPORT_HEAD_E_SIGMA] = 0;
    /* by resolution; a stable insertion sort keeps the kernels in the order of the rows */
    for (i = 1; i < n; i++)
        for (j = i; j > 0 && lines[j - 1].particles > lines[j].particles; j--) {
            val_report_head_line t = lines[j];
            lines[j] = lines[j - 1];
            lines[j - 1] = t;
        }
    return n;
}

void val_report_headline_md(FILE *f, const val_report *rep)
{
    static val_report_head_line lines[256];
    size_t i, k, n;
    int have[VAL_REPORT_NHEAD], m;
    char b[2][32];
    for (i = 0; i < rep->ncases; i++) {
        const char *cn = rep->cases[i]->name;
        n = val_report_headline(rep, cn, lines, sizeof lines / sizeof lines[0], have);
        if (!n)
            continue;
        fprintf(f, "### %s\n\n| resolution | kernel |", cn);
        for (m = 0; m < VAL_REPORT_NHEAD; m++)
            if (have[m])
                fprintf(f, " %s (threshold) | verdict |", val_report_head_metrics[m]);
        fputs("\n|--:|---|", f);
        for (m = 0; m < VAL_REPORT_NHEAD; m++)
            if (have[m])
                fputs("--:|---|", f);
        fputc('\n', f);
        for (k = 0; k < n; k++) {
            if (lines[k].particles > 0) /* 0: a graded run that states no particle count */
                fprintf(f, "| %ld | %s |", lines[k].particles, lines[k].kernel);
            else
                fprintf(f, "| - | %s |", lines[k].kernel);
            for (m = 0; m < VAL_REPORT_NHEAD; m++) {
                const val_row *r = lines[k].r[m];
                if (!have[m])
                    continue;
                if (!r)
                    fputs(" - | - |", f);
                else
                    fprintf(f, " %s (%s) | %s |", val_report_num(b[0], 32, r->value, "n/a"),
                            val_report_num(b[1], 32, r->threshold, "-"), val_verdict_name(r->verdict));
            }
            fputc('\n', f);
        }
        fputc('\n', f);
    }
}
