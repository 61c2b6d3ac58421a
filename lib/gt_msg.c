/* gt_msg.c -- the messages every granular program writes: its name, then
 * one line on stderr (see gtool.h).  Apart from gt_cli.c so that the helpers
 * below the parser (gt_lock.c) can stop with a message without calling up
 * into it. */
#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "gtool.h"

static const char *prog_name = "granular";

void gt_set_prog(const char *prog) { prog_name = prog; }
const char *gt_prog(void) { return prog_name; }

static void vmsg(const char *fmt, va_list ap)
{
    fprintf(stderr, "%s: ", prog_name);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
}

void gt_warn(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmsg(fmt, ap);
    va_end(ap);
}

void gt_die(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmsg(fmt, ap);
    va_end(ap);
    exit(GT_EXIT_DATA);
}

void gt_usage(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vmsg(fmt, ap);
    va_end(ap);
    fprintf(stderr, "Try '%s --help' for more information.\n", prog_name);
    exit(GT_EXIT_USAGE);
}

static void reader_message(gf_reader *r, int rc)
{
    const char *file = "?";
    uint64_t rec = 0, off = 0;
    gf_reader_where(r, &file, &rec, &off);
    const char *detail = gf_reader_detail(r);
    int e = errno;
    if (rc == GF_ESYS && rec == 0 && off == 0) {
        /* the file could not be opened or its header read: no record to name */
        fprintf(stderr, "%s: %s: %s\n", prog_name, file, strerror(e));
        return;
    }
    fprintf(stderr, "%s: %s: record %llu at byte %llu: %s", prog_name, file,
            (unsigned long long)rec, (unsigned long long)off, gf_strerror(rc));
    if (detail && *detail) fprintf(stderr, " (%s)", detail);
    if (rc == GF_ESYS) fprintf(stderr, ": %s", strerror(e));
    fputc('\n', stderr);
}

void gt_warn_reader(gf_reader *r, int rc) { reader_message(r, rc); }

void gt_die_reader(gf_reader *r, int rc)
{
    reader_message(r, rc);
    exit(GT_EXIT_DATA);
}
