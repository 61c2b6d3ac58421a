/* fuzz_scene.c -- libFuzzer target for the scene text parser (scene records,
 * scene files, gframe dump headers): any text, a clean result or error. */
#include <stdint.h>
#include <stdlib.h>

#include "gframe.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    gf_scene *s = gf_scene_new();
    if (!s) return 0;
    int line = 0;
    if (gf_scene_from_text(s, (const char *)data, size, &line) == GF_OK) {
        size_t len;
        char *text = gf_scene_to_text(s, &len);
        gf_scene *t = gf_scene_new();
        /* what we write we must read back as the same scene */
        if (text && t && (gf_scene_from_text(t, text, len, &line) != GF_OK || !gf_scene_same(s, t, NULL))) abort();
        double v;
        for (size_t i = 0; i < gf_scene_count(s); i++) gf_scene_get_double(s, gf_scene_key(s, i), &v);
        free(text);
        gf_scene_free(t);
    }
    gf_scene_free(s);
    return 0;
}
