#include "check.h"

#include <stdarg.h>
#include <stdio.h>

static int passed;
static int failed;

void check(int ok, const char *why, const char *detail_fmt, ...)
{
    va_list ap;
    if (ok) {
        passed++;
        return;
    }
    failed++;
    printf("FAIL: %s\n      ", why);
    va_start(ap, detail_fmt);
    vprintf(detail_fmt, ap);
    va_end(ap);
    printf("\n");
}

int check_finish(const char *suite)
{
    printf("%s: %d passed, %d failed\n", suite, passed, failed);
    return (failed == 0 && passed > 0) ? 0 : 1;
}
