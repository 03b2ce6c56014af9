/* Minimal test bookkeeping: each case passes or fails with its why. */
#ifndef PITATTO_TEST_CHECK_H
#define PITATTO_TEST_CHECK_H

/* Record one case; on failure print the why and the formatted detail. */
void check(int ok, const char *why, const char *detail_fmt, ...)
#ifdef __GNUC__
    __attribute__((format(printf, 3, 4)))
#endif
    ;

/* Print "<suite>: N passed, M failed"; returns the process exit code. */
int check_finish(const char *suite);

#endif
