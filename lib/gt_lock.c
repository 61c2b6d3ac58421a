/* gt_lock.c -- one writer per file.
 *
 * Two programs writing one file at once (a job started twice, a --resume
 * typed while the run still goes, two tools given the same -o) interleave
 * their bytes or silently keep only the last one's.  Every file a program
 * writes is therefore locked first, and a second writer stops at once with
 * one line naming the file and, when the system says, the process holding
 * it (as GROMACS's mdrun does).
 *
 * Choices:
 *  - flock(2) on the open file, not a lock file beside it: the kernel drops
 *    the lock with the last descriptor, so a killed process (kill -9, a
 *    machine going down) leaves nothing that blocks its own resume.  flock
 *    locks belong to the open file description, so closing another
 *    descriptor on the same file (a reader of it) does not drop them, as it
 *    would drop a POSIX fcntl lock.  Who holds a lock is read from
 *    /proc/locks (Linux), which names the process of a FLOCK entry.
 *  - A checkpoint is replaced by rename at every write, so no one inode
 *    stays at its name.  The run holds the inode it last put in place (its
 *    descriptor stays open); before the first checkpoint exists it holds an
 *    empty NAME.tmp instead, the file the first checkpoint is then written
 *    into.  At every moment one of NAME and NAME.tmp exists and is locked, so
 *    a second run finds the lock, whatever it is doing.
 *  - Devices, fifos and standard output are not locked: many writers to
 *    /dev/null are fine, and a pipe has one reader anyway.
 *
 * Known limits: the locks are advisory (a program that does not take them,
 * rm or a shell's > redirection, is not stopped); on NFS, flock is emulated
 * by byte-range locks, which still exclude each other across machines.
 */
#define _DEFAULT_SOURCE /* flock */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <time.h>
#include <unistd.h>

#include "gtool.h"

/* The process holding a FLOCK on the file of st, from /proc/locks: lines
 * "1: FLOCK  ADVISORY  WRITE 1234 08:01:56789 0 EOF" (major and minor in
 * hex, the inode in decimal).  0 when unknown. */
static long lock_holder(const struct stat *st)
{
    FILE *f = fopen("/proc/locks", "r");
    if (!f) return 0;
    char line[256];
    long pid = 0;
    while (!pid && fgets(line, sizeof line, f)) {
        char kind[16], mode[16], rw[16];
        long p;
        unsigned maj, min;
        unsigned long long ino;
        if (strstr(line, "->")) continue; /* a waiter, not the holder */
        if (sscanf(line, "%*d: %15s %15s %15s %ld %x:%x:%llu", kind, mode, rw, &p, &maj, &min, &ino) != 7) continue;
        if (!strcmp(kind, "FLOCK") && maj == major(st->st_dev) && min == minor(st->st_dev) &&
            ino == (unsigned long long)st->st_ino && p > 0)
            pid = p;
    }
    fclose(f);
    return pid;
}

int gt_lock_try(int fd, long *holder)
{
    if (holder) *holder = 0;
    for (;;) {
        if (flock(fd, LOCK_EX | LOCK_NB) == 0) return 0;
        if (errno == EINTR) continue;
        if (errno == EWOULDBLOCK && holder) {
            struct stat st;
            if (fstat(fd, &st) == 0) *holder = lock_holder(&st);
            errno = EWOULDBLOCK;
        }
        return -1;
    }
}

void gt_lock_die(const char *path, long holder)
{
    if (holder > 0 && holder != (long)getpid())
        gt_die("%s: in use: process %ld is writing it (a second writer is refused; wait for it or stop it)", path,
               holder);
    gt_die("%s: in use: another process is writing it (a second writer is refused; wait for it or stop it)", path);
}

void gt_lock_or_die(int fd, const char *path)
{
    struct stat st;
    if (fstat(fd, &st) || !S_ISREG(st.st_mode)) return; /* devices and fifos: any number of writers */
    long holder;
    if (gt_lock_try(fd, &holder) == 0) return;
    if (errno != EWOULDBLOCK) gt_die("%s: cannot lock it: %s", path, strerror(errno));
    gt_lock_die(path, holder);
}

/* ---- checkpoints --------------------------------------------------------- */

/* The placeholder NAME.tmp a run created and still holds unused: removed at
 * exit, so a run that never checkpointed leaves no empty file behind. */
static gt_ckpt *placeholder_of;

static void remove_placeholder(void)
{
    gt_ckpt *k = placeholder_of;
    struct stat a, b;
    if (k && k->fd >= 0 && k->placeholder && !fstat(k->fd, &a) && !lstat(k->tmp, &b) && a.st_ino == b.st_ino &&
        a.st_dev == b.st_dev && a.st_size == 0)
        unlink(k->tmp);
}

/* Is fd still the file named path? */
static int names(int fd, const char *path)
{
    struct stat a, b;
    return !fstat(fd, &a) && !lstat(path, &b) && a.st_ino == b.st_ino && a.st_dev == b.st_dev;
}

void gt_ckpt_lock(gt_ckpt *k, const char *path)
{
    memset(k, 0, sizeof *k);
    k->fd = -1;
    size_t len = strlen(path) + 8;
    k->path = strdup(path);
    k->tmp = malloc(len);
    if (!k->path || !k->tmp) gt_die("out of memory");
    snprintf(k->tmp, len, "%s.tmp", path);
    for (int tries = 0; tries < 100; tries++) {
        /* the checkpoint in place, when there is one */
        int fd = open(path, O_RDONLY | O_NOCTTY | O_CLOEXEC);
        if (fd >= 0) {
            long holder;
            if (gt_lock_try(fd, &holder)) {
                if (errno != EWOULDBLOCK) gt_die("%s: cannot lock it: %s", path, strerror(errno));
                if (!names(fd, path)) { /* the holder put a new checkpoint in place meanwhile: ask that one */
                    close(fd);
                    continue;
                }
                gt_lock_die(path, holder);
            }
            if (!names(fd, path)) { /* replaced meanwhile: look again */
                close(fd);
                continue;
            }
            k->fd = fd;
            return;
        }
        if (errno != ENOENT) gt_die("%s: %s", path, strerror(errno));
        /* none yet: hold NAME.tmp, which the first checkpoint is written into */
        int created = access(k->tmp, F_OK) != 0;
        fd = open(k->tmp, O_RDWR | O_CREAT | O_NOFOLLOW | O_NOCTTY | O_CLOEXEC, 0666);
        if (fd < 0) gt_die("cannot write checkpoint %s: %s", k->tmp, strerror(errno));
        long holder;
        if (gt_lock_try(fd, &holder)) {
            if (errno != EWOULDBLOCK) gt_die("%s: cannot lock it: %s", k->tmp, strerror(errno));
            gt_lock_die(path, holder); /* a run before its first checkpoint */
        }
        if (!names(fd, k->tmp) || access(path, F_OK) == 0) {
            /* renamed into place by another run between our looks: start over */
            if (created && names(fd, k->tmp)) unlink(k->tmp);
            close(fd);
            continue;
        }
        k->fd = fd;
        k->placeholder = 1;
        static int registered;
        if (!registered && !atexit(remove_placeholder)) registered = 1;
        placeholder_of = k;
        return;
    }
    gt_die("%s: cannot lock it: it keeps being replaced", path);
}

int gt_ckpt_open_tmp(gt_ckpt *k)
{
    /* our checkpoint (or placeholder) removed or replaced under us: another
     * program took the run's files (rm, a second copy of the job started
     * afresh); writing on would fight it */
    if (k->fd >= 0 && !names(k->fd, k->placeholder ? k->tmp : k->path))
        gt_die("%s: removed or replaced by another program while this run held it: stopping (another copy of "
               "this run?)", k->placeholder ? k->tmp : k->path);
    if (k->placeholder) {
        if (ftruncate(k->fd, 0) || lseek(k->fd, 0, SEEK_SET) < 0)
            gt_die("cannot write checkpoint %s: %s", k->tmp, strerror(errno));
        int fd = k->fd;
        k->fd = -1;
        k->placeholder = 0;
        return fd;
    }
    for (int tries = 0;; tries++) {
        int fd = open(k->tmp, O_RDWR | O_CREAT | O_NOFOLLOW | O_NOCTTY | O_CLOEXEC, 0666);
        if (fd < 0) gt_die("cannot write checkpoint %s: %s", k->tmp, strerror(errno));
        /* only a second run being refused can hold it for a moment (it
         * looked at NAME.tmp while we held NAME): wait up to 2 s for it */
        long holder;
        if (gt_lock_try(fd, &holder)) {
            if (errno != EWOULDBLOCK) gt_die("%s: cannot lock it: %s", k->tmp, strerror(errno));
            close(fd);
            if (tries >= 100) gt_lock_die(k->tmp, holder);
            struct timespec ts = {0, 20 * 1000 * 1000};
            nanosleep(&ts, NULL);
            continue;
        }
        if (!names(fd, k->tmp)) {
            close(fd);
            continue;
        }
        if (ftruncate(fd, 0)) gt_die("cannot write checkpoint %s: %s", k->tmp, strerror(errno));
        return fd;
    }
}

void gt_ckpt_check(const gt_ckpt *k, int fd)
{
    if (!names(fd, k->tmp))
        gt_die("%s: removed or replaced by another program while this run wrote it: stopping (another copy of "
               "this run?)", k->tmp);
}

void gt_ckpt_placed(gt_ckpt *k, int fd)
{
    if (k->fd >= 0) close(k->fd); /* the previous checkpoint, now NAME.prev */
    k->fd = fd;
    k->placeholder = 0;
}
