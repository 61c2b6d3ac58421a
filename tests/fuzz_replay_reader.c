/* fuzz_replay_reader.c -- the reader's fuzz seeds and crash inputs, replayed. */
#include "fuzz/fuzz_reader.c"
#include "fuzz/replay.h"

int main(void)
{
    const char *dirs[] = {"tests/fuzz/corpus-reader", "tests/fuzz/crashes-reader"};
    return replay_main(dirs, 2);
}
