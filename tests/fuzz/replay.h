/* replay.h -- run a libFuzzer target's entry point over every file of its
 * corpus and crash directories, as a TAP test: the seeds and every input that
 * ever crashed a fuzzer stay regression tests in make check (built with the
 * ordinary compiler, and under SANITIZE= with the sanitizers). */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int replay_dir(const char *dir, int *n)
{
    DIR *d = opendir(dir);
    if (!d) return 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        if (e->d_name[0] == '.') continue;
        size_t plen = strlen(dir) + strlen(e->d_name) + 2;
        char *path = malloc(plen);
        snprintf(path, plen, "%s/%s", dir, e->d_name);
        FILE *f = fopen(path, "rb");
        if (!f) {
            free(path);
            continue;
        }
        fseek(f, 0, SEEK_END);
        long len = ftell(f);
        rewind(f);
        unsigned char *buf = malloc(len > 0 ? (size_t)len : 1);
        size_t got = fread(buf, 1, (size_t)len, f);
        fclose(f);
        LLVMFuzzerTestOneInput(buf, got);
        free(buf);
        printf("ok %d - %s: read without a crash\n", ++*n, path);
        free(path);
    }
    closedir(d);
    return 0;
}

static int replay_main(const char *const *dirs, int ndirs)
{
    const char *top = getenv("GRANULAR_TOP") ? getenv("GRANULAR_TOP") : ".";
    int n = 0;
    for (int i = 0; i < ndirs; i++) {
        char dir[4096];
        snprintf(dir, sizeof dir, "%s/%s", top, dirs[i]);
        replay_dir(dir, &n);
    }
    if (n == 0) printf("not ok 1 - no corpus found under %s\n", top), n = 1;
    printf("1..%d\n", n);
    return 0;
}
