/* kill_at_rename.c -- an LD_PRELOAD shim that makes a program die by SIGKILL
 * right after its N-th successful rename(2), N from KILL_AT_RENAME.
 *
 * gransim puts a checkpoint in place with rename(), so this kills a run at
 * an exact moment a random kill reaches only by chance: just after a
 * checkpoint is in place, before the next byte of output.  Used by
 * tests/gransim_resume.sh (section 4d).  Built without sanitizers; under
 * AddressSanitizer the test sets verify_asan_link_order=0. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>

int rename(const char *from, const char *to)
{
    static int (*real_rename)(const char *, const char *);
    static long done;
    if (!real_rename) real_rename = (int (*)(const char *, const char *))dlsym(RTLD_NEXT, "rename");
    int rc = real_rename(from, to);
    const char *at = getenv("KILL_AT_RENAME");
    if (!rc && at && ++done == atol(at)) raise(SIGKILL);
    return rc;
}
