/* Replays the seed corpus of the fuzz targets (tests/fuzz/corpus) through
 * the same checks libFuzzer runs (tests/fuzz/fuzz_common.h), plus every
 * prefix of each seed and a fixed set of seeded random mutations, through
 * both readers and the number parser. Runs from the repository root. */
#include "wgtest.h"
#include "fuzz/fuzz_common.h"

typedef struct seed {
  const char *path;
  wg_status want; /* what its own reader returns */
} seed;

static const seed seeds[] = {
    {"tests/fuzz/corpus/fuzz_obj/grid.obj", WG_OK},
    {"tests/fuzz/corpus/fuzz_obj/features.obj", WG_OK},
    {"tests/fuzz/corpus/fuzz_obj/polygon.obj", WG_OK},
    {"tests/fuzz/corpus/fuzz_obj/numbers.obj", WG_OK},
    {"tests/fuzz/corpus/fuzz_obj/closed.obj", WG_OK},
    {"tests/fuzz/corpus/fuzz_obj/orientation.obj", WG_ERR_ORIENTATION},
    {"tests/fuzz/corpus/fuzz_obj/nonmanifold.obj", WG_ERR_NONMANIFOLD_EDGE},
    {"tests/fuzz/corpus/fuzz_off/zero_based.off", WG_OK},
    {"tests/fuzz/corpus/fuzz_off/one_based.off", WG_OK},
    {"tests/fuzz/corpus/fuzz_off/multiline.off", WG_OK},
    {"tests/fuzz/corpus/fuzz_off/coff.off", WG_OK},
    {"tests/fuzz/corpus/fuzz_off/nonfinite.off", WG_ERR_NONFINITE},
    {"tests/fuzz/corpus/fuzz_off/orientation.off", WG_ERR_ORIENTATION},
    {"tests/fuzz/corpus/fuzz_ply/ascii.ply", WG_OK},
    {"tests/fuzz/corpus/fuzz_ply/le.ply", WG_OK},
    {"tests/fuzz/corpus/fuzz_ply/be.ply", WG_OK},
    {"tests/fuzz/corpus/fuzz_stl/ascii.stl", WG_OK},
    {"tests/fuzz/corpus/fuzz_stl/binary.stl", WG_OK},
    {"tests/fuzz/corpus/fuzz_number/a", WG_OK},
    {"tests/fuzz/corpus/fuzz_number/b", WG_OK},
    {"tests/fuzz/corpus/fuzz_number/c", WG_OK},
    {"tests/fuzz/corpus/fuzz_number/d", WG_OK},
    {"tests/fuzz/corpus/fuzz_number/e", WG_OK},
    {"tests/fuzz/corpus/fuzz_number/f", WG_OK}};

static unsigned char *read_all(const char *path, size_t *size) {
  FILE *f = fopen(path, "rb");
  unsigned char *buf;
  size_t n;
  if (!f) return NULL;
  buf = (unsigned char *)malloc(65536);
  n = buf ? fread(buf, 1, 65536, f) : 0;
  fclose(f);
  *size = n;
  return buf;
}

/* Every target on the input (each reader must cope with any bytes). */
static int both(const unsigned char *d, size_t n) {
  int a = wg_fuzz_obj(d, n), b = wg_fuzz_off(d, n), c = wg_fuzz_number(d, n);
  int p = wg_fuzz_ply(d, n), t = wg_fuzz_stl(d, n);
  return a ? a : b ? b : c ? c : p ? p : t;
}

int main(void) {
  static const char specials[] = "\n\r\\#/-+.eE0123456789 \t\0fvOFn";
  size_t i;
  int nseeds = (int)(sizeof seeds / sizeof seeds[0]), loaded = 0;
  wg_rng r;
  wg_rng_seed(&r, 2026);
  for (i = 0; i < sizeof seeds / sizeof seeds[0]; i++) {
    size_t n = 0, k;
    unsigned char *d = read_all(seeds[i].path, &n);
    int is_off = strstr(seeds[i].path, ".off") != NULL, bad = 0, j;
    int is_num = strstr(seeds[i].path, "fuzz_number") != NULL;
    wg_mesh *m = NULL;
    wg_error e;
    wg_status s;
    if (!d) {
      CHECKF(0, "cannot read %s (run from the repository root)",
             seeds[i].path);
      continue;
    }
    loaded++;
    if (is_num) {
      double x;
      s = wg_parse_double((const char *)d, n, &x);
      e.what[0] = '\0';
    } else if (strstr(seeds[i].path, ".ply")) {
      s = wg_mesh_read_ply_memory((const char *)d, n, seeds[i].path, NULL, &m,
                                  &e);
    } else if (strstr(seeds[i].path, ".stl")) {
      s = wg_mesh_read_stl_memory((const char *)d, n, seeds[i].path, NULL, &m,
                                  &e);
    } else if (is_off) {
      s = wg_mesh_read_off_memory((const char *)d, n, seeds[i].path, NULL, &m,
                                  &e);
    } else {
      s = wg_mesh_read_obj_memory((const char *)d, n, seeds[i].path, NULL, &m,
                                  &e);
    }
    CHECKF(s == seeds[i].want, "%s: %s (%s), expected %s", seeds[i].path,
           wg_status_string(s), s ? e.what : "", wg_status_string(seeds[i].want));
    wg_mesh_free(m);
    CHECKF(both(d, n) == 0, "%s: fuzz check %d", seeds[i].path, both(d, n));
    for (k = 0; k < n && !bad; k++)
      if ((bad = both(d, k)) != 0)
        CHECKF(0, "%s prefix of %lu bytes: fuzz check %d", seeds[i].path,
               (unsigned long)k, bad);
    for (j = 0; j < 300 && !bad; j++) {
      unsigned char mut[4096];
      size_t len = n < sizeof mut - 8 ? n : sizeof mut - 8, at;
      int edits = 1 + (int)wg_rng_below(&r, 4), q;
      memcpy(mut, d, len);
      for (q = 0; q < edits && len > 0; q++) {
        at = (size_t)wg_rng_below(&r, len);
        switch (wg_rng_below(&r, 3)) {
        case 0: /* replace */
          mut[at] = (unsigned char)specials[wg_rng_below(&r, sizeof specials - 1)];
          break;
        case 1: /* insert */
          memmove(mut + at + 1, mut + at, len - at);
          mut[at] = (unsigned char)specials[wg_rng_below(&r, sizeof specials - 1)];
          len++;
          break;
        default: /* delete */
          memmove(mut + at, mut + at + 1, len - at - 1);
          len--;
        }
      }
      if ((bad = both(mut, len)) != 0)
        CHECKF(0, "%s mutation %d: fuzz check %d", seeds[i].path, j, bad);
    }
    CHECK(bad == 0);
    free(d);
  }
  CHECK(loaded == nseeds);
  return wgt_summary();
}
