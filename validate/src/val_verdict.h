#ifndef VAL_VERDICT_H
#define VAL_VERDICT_H

typedef enum {
    VAL_VERDICT_INFO,
    VAL_VERDICT_PASS,
    VAL_VERDICT_FAIL,
    VAL_VERDICT_INCONCLUSIVE,
    VAL_VERDICT_XFAIL
} val_verdict;

/* The names of the verdicts, in the order of the enum, NULL-terminated. */
extern const char *const val_verdict_names[];
const char *val_verdict_name(val_verdict v);
val_verdict val_verdict_decide(double value, double threshold, double ref_err, int ref_err_required, int expect_fail);

#endif
