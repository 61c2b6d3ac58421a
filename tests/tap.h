/* tap.h -- a minimal Test Anything Protocol emitter for the C tests (run by
 * prove).  ok() records one assertion; done() prints the plan and the count
 * line and returns the exit status. */
#ifndef TAP_H
#define TAP_H

#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

static int tap_n, tap_failed;

__attribute__((format(printf, 2, 3))) static int ok(int cond, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    tap_n++;
    printf("%sok %d - ", cond ? "" : "not ", tap_n);
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
    if (!cond) tap_failed++;
    fflush(stdout);
    return cond;
}

__attribute__((format(printf, 1, 2), unused)) static void diag(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    printf("# ");
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
}

/* Tests of a program: its path (GRANULAR_BIN, default build/bin) into tool
 * and a new scratch directory into dir.  0; or 1 after the plan of a skipped
 * test (no such program); or -1 after a bail-out (no directory). */
__attribute__((unused)) static int tap_tool_and_dir(const char *name, char *tool, size_t ntool, char *dir, size_t ndir)
{
    const char *bin = getenv("GRANULAR_BIN");
    snprintf(tool, ntool, "%s/%s", bin ? bin : "build/bin", name);
    if (access(tool, X_OK)) {
        printf("1..0 # SKIP no %s\n", tool);
        return 1;
    }
    snprintf(dir, ndir, "%s/%s-test-XXXXXX", getenv("TMPDIR") ? getenv("TMPDIR") : "/tmp", name);
    if (!mkdtemp(dir)) {
        printf("Bail out! cannot make a temporary directory: %s\n", strerror(errno));
        return -1;
    }
    return 0;
}

static int done(void)
{
    printf("1..%d\n", tap_n);
    return tap_failed ? 1 : 0;
}

#endif
