/* gf_names.c -- messages for return codes, names of fields and encodings. */
#include <string.h>

#include "gf_internal.h"

const char *gf_strerror(int code)
{
    switch (code) {
    case GF_OK: return "success";
    case GF_END: return "end of stream";
    case GF_ESYS: return "system error";
    case GF_ENOMEM: return "out of memory";
    case GF_EMAGIC: return "not a gframe stream (bad magic)";
    case GF_EVERSION: return "stream written by a newer major format version";
    case GF_ETRUNC: return "truncated stream";
    case GF_ECRC: return "bad CRC: damaged record";
    case GF_EFORMAT: return "malformed record";
    case GF_ELIMIT: return "size beyond sane bounds";
    case GF_EZLIB: return "compression library failure";
    case GF_EINVAL: return "invalid argument";
    case GF_ERANGE: return "value not representable in the chosen encoding";
    case GF_EPIPE: return "output closed by its reader";
    case GF_ESEQUENCE: return "files do not form one trajectory";
    case GF_ENOTSEEK: return "not a seekable file";
    case GF_ESTATE: return "call not valid in this state";
    }
    return "unknown error";
}

static const char *const field_names[GF_NFIELDS] = {"pos", "vel", "omega"};
static const char *const encoding_names[GF_NENCODINGS] = {"f64", "f32", "quant"};

const char *gf_field_name(int f) { return f >= 0 && f < GF_NFIELDS ? field_names[f] : "?"; }
const char *gf_encoding_name(int e) { return e >= 0 && e < GF_NENCODINGS ? encoding_names[e] : "?"; }

int gf_field_from_name(const char *name)
{
    for (int f = 0; f < GF_NFIELDS; f++)
        if (!strcmp(name, field_names[f])) return f;
    return GF_EINVAL;
}

int gf_encoding_from_name(const char *name)
{
    for (int e = 0; e < GF_NENCODINGS; e++)
        if (!strcmp(name, encoding_names[e])) return e;
    return GF_EINVAL;
}

int gf_fields_from_list(const char *list, unsigned *mask)
{
    unsigned m = 0;
    const char *p = list;
    if (!*p) return GF_EINVAL;
    while (*p) {
        const char *c = strchr(p, ',');
        size_t len = c ? (size_t)(c - p) : strlen(p);
        char name[16];
        if (len == 0 || len >= sizeof name) return GF_EINVAL;
        memcpy(name, p, len);
        name[len] = 0;
        if (!strcmp(name, "all")) {
            m |= GF_ALL_FIELDS;
        } else {
            int f = gf_field_from_name(name);
            if (f < 0) return GF_EINVAL;
            m |= GF_FIELD_BIT(f);
        }
        p += len;
        if (*p == ',') p++;
    }
    *mask = m;
    return GF_OK;
}
