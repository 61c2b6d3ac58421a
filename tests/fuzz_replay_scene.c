/* fuzz_replay_scene.c -- the scene parser's fuzz seeds and crash inputs, replayed. */
#include "fuzz/fuzz_scene.c"
#include "fuzz/replay.h"

int main(void)
{
    const char *dirs[] = {"tests/fuzz/corpus-scene", "tests/fuzz/crashes-scene"};
    return replay_main(dirs, 2);
}
