/* The host tests' table runner: each case is a name, a check and the reason it matters. */
#ifndef PITATTO_HOST_TEST_CASES_H
#define PITATTO_HOST_TEST_CASES_H

#include <stddef.h>
#include <stdio.h>

typedef struct {
    const char *name;
    int (*run)(void);
    const char *why;
} test_case_t;

/* Runs every case, printing its detail (and its why on failure), then
   "<suite>: N passed, M failed". Returns the process exit code. */
static int test_cases_run(const char *suite, const test_case_t *cases, size_t count, char *detail)
{
    int passed = 0, failed = 0;
    for (size_t i = 0; i < count; i++) {
        detail[0] = '\0';
        const int ok = cases[i].run();
        printf("%s %s: %s\n", ok ? "ok  " : "FAIL", cases[i].name, detail);
        if (!ok) printf("     why: %s\n", cases[i].why);
        if (ok) passed++;
        else failed++;
        fflush(stdout); /* the sim's cases run child processes that share stdout */
    }
    printf("%s: %d passed, %d failed\n", suite, passed, failed);
    return failed == 0 ? 0 : 1;
}

#endif
