/* Tests of the picture section's PNG encoder and its parts: CRC-32 and
 * Adler-32 against published values, zlib streams and PNG files decoded by
 * an independent decoder (Python's zlib and tests/png_decode.py, which
 * checks chunks and CRCs and undoes the filters itself), colour types,
 * filter choice, sizes against stored, rejections, write errors and
 * allocation failures. */
#include <errno.h>

#include "wgtest.h"

#define WGT_PNG_DECODER "tests/png_decode.py"

#define TAG "test_picture_png"

/* ---- helpers ------------------------------------------------------------- */

static int write_file(const char *path, const unsigned char *data, size_t n) {
  FILE *f = fopen(path, "wb");
  int ok;
  if (!f) return 0;
  ok = n == 0 || fwrite(data, 1, n, f) == n;
  return fclose(f) == 0 && ok;
}

/* CRC-32 bit by bit (ISO 3309, reflected 0xEDB88320), the reference. */
static uint32_t crc_bitwise(const unsigned char *p, size_t n) {
  uint32_t c = 0xffffffffu;
  size_t i;
  int k;
  for (i = 0; i < n; i++) {
    c ^= p[i];
    for (k = 0; k < 8; k++) c = (c & 1u) ? (c >> 1) ^ 0xedb88320u : c >> 1;
  }
  return c ^ 0xffffffffu;
}

/* Adler-32 reduced at every byte, the reference. */
static uint32_t adler_naive(const unsigned char *p, size_t n) {
  uint32_t a = 1, b = 0;
  size_t i;
  for (i = 0; i < n; i++) {
    a = (a + p[i]) % 65521u;
    b = (b + a) % 65521u;
  }
  return (b << 16) | a;
}

static uint32_t get32(const unsigned char *p) {
  return ((uint32_t)p[0] << 24) | ((uint32_t)p[1] << 16) |
         ((uint32_t)p[2] << 8) | p[3];
}

/* An image built by hand around caller-owned pixels. */
static wg_image hand_image(int w, int h, unsigned char *pixels) {
  wg_image im;
  memset(&im, 0, sizeof im);
  im.width = w;
  im.height = h;
  im.pixels = pixels;
  return im;
}

/* ---- the independent decoder's batch ---------------------------------------
 * Every item is a file and its expected decoding, listed in
 * build/TAG.list; one run of the decoder checks them all and prints one
 * line per item, in order. */
#define MAX_ITEMS 96
typedef struct expect {
  char name[64];
  int colour_type; /* -1: any */
  int filter;      /* -1: any; else the filter most rows must use */
  int min_rows;
  char path[256], raw[256]; /* scratch files, removed when all pass */
} expect;
static expect items[MAX_ITEMS];
static int nitems = 0;
static FILE *list_file = NULL;

/* Queue data (a PNG or a zlib stream) whose decoding must equal the file
 * expected_path. */
static void queue(const char *kind, const char *name, const unsigned char *data,
                  size_t n, const char *expected_path, int colour_type,
                  int filter, int min_rows) {
  char path[256];
  expect *e;
  if (!list_file) return; /* no decoder: the checks here only */
  if (nitems >= MAX_ITEMS) {
    CHECKF(0, "too many decoder items (%s)", name);
    return;
  }
  snprintf(path, sizeof path, "build/%s_%d.%s", TAG, nitems, kind);
  CHECKF(write_file(path, data, n), "cannot write %s", path);
  fprintf(list_file, "%s %s %s %s\n", kind, name, path, expected_path);
  e = &items[nitems++];
  snprintf(e->name, sizeof e->name, "%s", name);
  e->colour_type = colour_type;
  e->filter = filter;
  e->min_rows = min_rows;
  snprintf(e->path, sizeof e->path, "%s", path);
  snprintf(e->raw, sizeof e->raw, "%s", expected_path);
}

/* Expected bytes into build/TAG_NAME.raw; path into out. */
static void expected_file(const char *name, const unsigned char *data,
                          size_t n, char *out, size_t cap) {
  snprintf(out, cap, "build/%s_%s.raw", TAG, name);
  CHECKF(write_file(out, data, n), "cannot write %s", out);
}

/* Encode im, check the file's frame here, queue it for the decoder. */
static void queue_png(const char *name, const wg_image *im,
                      const wg_png_options *o, int colour_type, int filter,
                      int min_rows) {
  unsigned char *png = NULL;
  size_t size = 0;
  char raw[256];
  wg_error e;
  wg_status s = wg_image_encode_png(im, o, &png, &size, &e);
  CHECKF(s == WG_OK, "encode %s: %s", name, e.what);
  if (s != WG_OK) return;
  CHECKF(size > 57 && memcmp(png, "\x89PNG\r\n\x1a\n", 8) == 0 &&
             get32(png + 8) == 13 && memcmp(png + 12, "IHDR", 4) == 0 &&
             get32(png + 16) == (uint32_t)im->width &&
             get32(png + 20) == (uint32_t)im->height && png[24] == 8 &&
             (colour_type < 0 || png[25] == colour_type) &&
             get32(png + 29) == wg_crc32(0, png + 12, 17) &&
             memcmp(png + size - 12, "\0\0\0\0IEND\xae\x42\x60\x82", 12) == 0,
         "%s: signature, IHDR (colour type %d, wanted %d) or IEND", name,
         png[25], colour_type);
  if (list_file) {
    expected_file(name, im->pixels,
                  4 * (size_t)im->width * (size_t)im->height, raw, sizeof raw);
    queue("png", name, png, size, raw, colour_type, filter, min_rows);
  }
  wg_png_free(im, png);
}

/* Run the decoder on the batch; check each item's line. */
static void run_decoder(void) {
  char cmd[512], *out, *line;
  int i;
  size_t cap = 1 << 16;
  if (list_file) fclose(list_file);
  list_file = NULL;
  snprintf(cmd, sizeof cmd,
           "python3 %s check build/%s.list > build/%s.out 2> build/%s.err",
           WGT_PNG_DECODER, TAG, TAG, TAG);
  if (system(cmd) == -1) {
    wgt_skip("could not run python3 (%d decoder checks)", nitems);
    return;
  }
  out = (char *)malloc(cap);
  if (!out) return;
  snprintf(cmd, sizeof cmd, "build/%s.out", TAG);
  wgt_slurp(cmd, out, cap);
  line = out;
  for (i = 0; i < nitems; i++) {
    char *nl = line ? strchr(line, '\n') : NULL, want[80];
    int ok;
    if (nl) *nl = '\0';
    snprintf(want, sizeof want, "ok %.63s ", items[i].name);
    ok = line && strncmp(line, want, strlen(want)) == 0;
    CHECKF(ok, "decoder on %s: %s", items[i].name, line ? line : "(no line)");
    if (ok && items[i].colour_type >= 0) {
      const char *t = strstr(line, " type=");
      CHECKF(t && atoi(t + 6) == items[i].colour_type,
             "%s: decoded colour type: %s", items[i].name, line);
    }
    if (ok && items[i].filter >= 0) {
      const char *f = strstr(line, " filters=");
      int k, count[5] = {0, 0, 0, 0, 0};
      if (f) {
        f += 9;
        for (k = 0; k < 5 && f; k++) {
          count[k] = atoi(f);
          f = strchr(f, ',');
          if (f) f++;
        }
      }
      CHECKF(count[items[i].filter] >= items[i].min_rows,
             "%s: filter %d in %d rows, wanted >= %d (%s)", items[i].name,
             items[i].filter, count[items[i].filter], items[i].min_rows, line);
    }
    line = nl ? nl + 1 : NULL;
  }
  free(out);
  if (wgt_failed == 0) /* keep the files of a failure to look at */
    for (i = 0; i < nitems; i++) {
      remove(items[i].path);
      remove(items[i].raw); /* shared by some items: the first removes */
    }
}

/* ---- checksums ----------------------------------------------------------- */

static void test_checksums(void) {
  const unsigned char *digits = (const unsigned char *)"123456789";
  const unsigned char *fox =
      (const unsigned char *)"The quick brown fox jumps over the lazy dog";
  const unsigned char *wiki = (const unsigned char *)"Wikipedia";
  unsigned char *big = (unsigned char *)malloc(100000);
  wg_rng r;
  size_t i, cut;
  CHECK(wg_crc32(0, digits, 9) == 0xcbf43926u);
  CHECK(wg_crc32(0, fox, 43) == 0x414fa339u);
  CHECK(wg_crc32(0, NULL, 0) == 0);
  CHECK(wg_adler32(1, wiki, 9) == 0x11e60398u);
  CHECK(wg_adler32(1, NULL, 0) == 1);
  CHECK(wg_crc32(wg_crc32(0, digits, 4), digits + 4, 5) == 0xcbf43926u);
  CHECK(wg_adler32(wg_adler32(1, wiki, 3), wiki + 3, 6) == 0x11e60398u);
  if (!big) return;
  wg_rng_seed(&r, 7);
  for (i = 0; i < 100000; i++)
    big[i] = i < 50000 ? (unsigned char)wg_rng_next(&r) : 255; /* s1 large */
  CHECK(wg_crc32(0, big, 100000) == crc_bitwise(big, 100000));
  CHECK(wg_adler32(1, big, 100000) == adler_naive(big, 100000));
  for (cut = 0; cut <= 100000; cut += 12345) {
    CHECKF(wg_crc32(wg_crc32(0, big, cut), big + cut, 100000 - cut) ==
               wg_crc32(0, big, 100000),
           "crc32 split at %lu", (unsigned long)cut);
    CHECKF(wg_adler32(wg_adler32(1, big, cut), big + cut, 100000 - cut) ==
               wg_adler32(1, big, 100000),
           "adler32 split at %lu", (unsigned long)cut);
  }
  free(big);
}

/* ---- zlib streams -------------------------------------------------------- */

/* The test inputs, by index: name and bytes (malloc'ed into *out). */
static const char *zlib_input(int which, unsigned char **out, size_t *n) {
  wg_rng r;
  size_t i, len = 0;
  unsigned char *p = NULL;
  static const char *const words[] = {"panel ", "mold ", "curvature ",
                                      "Weingarten ", "surface ", "the ",
                                      "of ", "a ", "isometric ", "bending "};
  wg_rng_seed(&r, (uint64_t)which + 11);
  switch (which) {
  case 0: *out = NULL; *n = 0; return "empty";
  case 1: len = 1; break;
  case 2: len = 1u << 20; break;
  case 3: len = 100000; break;
  case 4: len = 60000; break;
  case 5: len = 70003; break;
  case 6: len = 3 * 32768 + 100; break;
  case 7: len = 3 * 32769 + 100; break;
  case 8: len = 40000; break;
  case 9: len = 300000; break;
  case 10: len = 65536 + 3; break;
  case 11: len = 1024 + 10945 * 8; break;
  default: return NULL;
  }
  p = (unsigned char *)malloc(len);
  *out = p;
  *n = len;
  if (!p) return "nomem";
  switch (which) {
  case 1: p[0] = 'x'; return "one_byte";
  case 2: memset(p, 0, len); return "zeros_1MiB";
  case 3:
    for (i = 0; i < len; i++) p[i] = (unsigned char)(wg_rng_next(&r) >> 24);
    return "random";
  case 4:
    for (i = 0; i < len;) {
      const char *w = words[wg_rng_below(&r, 10)];
      while (*w && i < len) p[i++] = (unsigned char)*w++;
    }
    return "text";
  case 5: /* a run at distance 1 after a short head */
    memset(p, 'a', len);
    memcpy(p, "xyz", 3);
    return "run_distance_1";
  case 6: /* a random 32 KiB block three times: matches at distance 32768 */
    for (i = 0; i < 32768; i++) p[i] = (unsigned char)(wg_rng_next(&r) >> 24);
    for (i = 32768; i < len; i++) p[i] = p[i - 32768];
    return "repeat_32768";
  case 7: /* period 32769: just out of the window */
    for (i = 0; i < 32769; i++) p[i] = (unsigned char)(wg_rng_next(&r) >> 24);
    for (i = 32769; i < len; i++) p[i] = p[i - 32769];
    return "repeat_32769";
  case 8: { /* random text with copies of lengths 3, 4, 257, 258, 259, 600 */
    static const size_t lens[6] = {3, 4, 257, 258, 259, 600};
    for (i = 0; i < len; i++) p[i] = (unsigned char)(wg_rng_next(&r) >> 24);
    for (i = 1000; i + 2000 < len; i += 1500) {
      size_t k = lens[(i / 1500) % 6], back = 1 + wg_rng_below(&r, 900);
      memmove(p + i, p + i - back - k, k); /* source before the copy */
    }
    return "match_lengths";
  }
  case 9: /* blocks of text, noise and runs: many deflate blocks */
    for (i = 0; i < len; i++) {
      size_t seg = (i / 20000) % 3;
      p[i] = seg == 0 ? (unsigned char)"panel mold curvature"[i % 20]
             : seg == 1 ? (unsigned char)(wg_rng_next(&r) >> 24)
                        : (unsigned char)(i / 300);
    }
    return "mixed_300k";
  case 10:
    for (i = 0; i < len; i++) p[i] = (unsigned char)(i * 7 + (i >> 8));
    return "all_bytes";
  case 11: { /* distance codes 0..17 with Fibonacci frequencies (1, 2, 3,
               * 5, ..., 4181) in one block: an unlimited Huffman code
               * would need 17 bits, so the 15-bit limit must act */
    static const unsigned short base[18] = {1,  2,  3,  4,  5,   7,
                                            9,  13, 17, 25, 33,  49,
                                            65, 97, 129, 193, 257, 385};
    unsigned char *codes = (unsigned char *)malloc(10945);
    size_t nc = 0, k, c, f0 = 1, f1 = 1, at = 1024;
    if (!codes) {
      free(p);
      *out = NULL;
      return "nomem";
    }
    for (k = 0; k < 18; k++) {
      for (c = 0; c < f1; c++) codes[nc++] = (unsigned char)k;
      f1 += f0;
      f0 = f1 - f0;
    }
    for (k = nc - 1; k > 0; k--) { /* shuffle */
      size_t j = (size_t)wg_rng_below(&r, k + 1);
      unsigned char t = codes[k];
      codes[k] = codes[j];
      codes[j] = t;
    }
    for (i = 0; i < at; i++) p[i] = (unsigned char)(wg_rng_next(&r) >> 24);
    for (k = 0; k < nc; k++) { /* 2 random bytes, 6 copied from base[code] */
      p[at] = (unsigned char)(wg_rng_next(&r) >> 24);
      p[at + 1] = (unsigned char)(wg_rng_next(&r) >> 24);
      at += 2;
      for (c = 0; c < 6; c++, at++) p[at] = p[at - base[codes[k]]];
    }
    free(codes);
    return "fibonacci_distances";
  }
  }
  return NULL;
}

static void test_zlib(int decode) {
  static const int levels[4] = {-1, 1, 6, 9};
  int which, li;
  for (which = 0; which < 12; which++) {
    unsigned char *in = NULL;
    size_t n = 0;
    char raw[256];
    const char *name = zlib_input(which, &in, &n);
    if (!name || strcmp(name, "nomem") == 0) continue;
    if (decode) expected_file(name, in, n, raw, sizeof raw);
    for (li = 0; li < 4; li++) {
      unsigned char *z = NULL;
      size_t zn = 0, stored = n + 5 * (n ? (n + 65534) / 65535 : 1) + 6;
      char item[80];
      wg_error e;
      wg_status s = wg_zlib_compress(in, n, levels[li], NULL, &z, &zn, &e);
      CHECKF(s == WG_OK, "zlib %s level %d: %s", name, levels[li], e.what);
      if (s != WG_OK) continue;
      /* RFC 1950 2.2: CM 8, CINFO 7, check bits, no dictionary, FLEVEL */
      CHECKF(zn >= 6 && z[0] == 0x78 && (z[0] * 256 + z[1]) % 31 == 0 &&
                 !(z[1] & 0x20) &&
                 (z[1] >> 6) == (levels[li] < 2 ? 0 : levels[li] == 6 ? 2 : 3),
             "zlib %s level %d: header %02x %02x", name, levels[li], z[0], z[1]);
      CHECKF(get32(z + zn - 4) == wg_adler32(1, in, n),
             "zlib %s level %d: Adler-32 trailer", name, levels[li]);
      if (levels[li] < 0)
        CHECKF(zn == stored, "zlib %s stored: %lu bytes, expected %lu", name,
               (unsigned long)zn, (unsigned long)stored);
      else /* every block is at worst stored */
        CHECKF(zn <= stored + 16 * (n / 20000 + 1),
               "zlib %s level %d: %lu bytes, stored would be %lu", name,
               levels[li], (unsigned long)zn, (unsigned long)stored);
      if (strcmp(name, "zeros_1MiB") == 0 && levels[li] > 0)
        CHECKF(zn < 5000, "zeros level %d: %lu bytes", levels[li],
               (unsigned long)zn);
      if (decode) {
        snprintf(item, sizeof item, "zlib_%s_L%d", name, levels[li]);
        queue("zlib", item, z, zn, raw, -1, -1, 0);
      }
      free(z);
    }
    free(in);
  }
  { /* same input, same output; level 0 is level 6 */
    unsigned char *in = NULL, *a = NULL, *b = NULL;
    size_t n = 0, na = 0, nb = 0;
    zlib_input(4, &in, &n);
    CHECK_STATUS(wg_zlib_compress(in, n, 0, NULL, &a, &na, NULL), WG_OK);
    CHECK_STATUS(wg_zlib_compress(in, n, 6, NULL, &b, &nb, NULL), WG_OK);
    CHECK(a && b && na == nb && memcmp(a, b, na) == 0);
    free(a);
    free(b);
    free(in);
  }
}

/* ---- images -------------------------------------------------------------- */

/* A w x h image from packed rows of bpp channels (3: opaque RGB). */
static void unpack(wg_image *im, const unsigned char *packed, int bpp) {
  size_t i, n = (size_t)im->width * (size_t)im->height;
  for (i = 0; i < n; i++) {
    memcpy(im->pixels + 4 * i, packed + bpp * i, (size_t)bpp);
    if (bpp == 3) im->pixels[4 * i + 3] = 255;
  }
}

/* Images made for one filter each (rows after the first), packed RGB; each
 * ties Paeth in the interior at best and wins by the first pixel of a row
 * (ties go to the lower type):
 * 0 None: sparse small values on zero (a difference costs two);
 * 1 Sub: 3 x + 128 in odd rows (Up and Average off by about 128);
 * 2 Up: every row the same random row;
 * 3 Average: each byte the mean of its left and upper neighbours, below a
 *   random first row;
 * 4 Paeth: 190 + 2 x - 2 y (Average off in the first column). */
static void filter_image(int t, int w, int h, unsigned char *rgb, wg_rng *r) {
  int x, y, c;
  for (y = 0; y < h; y++)
    for (x = 0; x < w; x++)
      for (c = 0; c < 3; c++) {
        unsigned char *p = rgb + 3 * ((size_t)y * w + x) + c;
        int v;
        switch (t) {
        case 0: v = wg_rng_below(r, 40) == 0 ? 1 + c : 0; break;
        case 1: v = 3 * x + (y & 1) * 128 + 5 * c; break;
        case 2: v = y ? p[-3 * w] : (int)wg_rng_below(r, 200) + 20 * c; break;
        case 3:
          if (y == 0) v = (int)wg_rng_below(r, 256);
          else v = ((x ? p[-3] : 0) + p[-3 * w]) >> 1;
          break;
        default: v = 190 + 2 * x - 2 * y + c; break;
        }
        *p = (unsigned char)v;
      }
}

static void test_images(void) {
  unsigned char px[64 * 64 * 4], rgb[32 * 32 * 3];
  wg_png_options o;
  wg_image im;
  wg_rng r;
  size_t i;
  int t;
  wg_rng_seed(&r, 5);
  memset(&o, 0, sizeof o);
  /* 1 x 1: RGB, grey, keep_alpha */
  im = hand_image(1, 1, px);
  px[0] = 10, px[1] = 200, px[2] = 30, px[3] = 255;
  queue_png("one_rgb", &im, NULL, 2, -1, 0);
  px[0] = px[1] = px[2] = 77;
  queue_png("one_grey", &im, NULL, 0, -1, 0);
  o.keep_alpha = 1;
  queue_png("one_keep_alpha", &im, &o, 6, -1, 0);
  o.keep_alpha = 0;
  /* 1 x N and N x 1 */
  for (i = 0; i < 4 * 64; i++) px[i] = (unsigned char)(wg_rng_next(&r) >> 40);
  for (i = 0; i < 64; i++) px[4 * i + 3] = 255;
  im = hand_image(1, 37, px);
  queue_png("column", &im, NULL, 2, -1, 0);
  im = hand_image(53, 1, px);
  queue_png("row", &im, NULL, 2, -1, 0);
  /* colour types of a 7 x 5 image */
  im = hand_image(7, 5, px);
  for (i = 0; i < 35; i++) {
    px[4 * i] = (unsigned char)(i * 7);
    px[4 * i + 1] = (unsigned char)(i * 3);
    px[4 * i + 2] = (unsigned char)(255 - i);
    px[4 * i + 3] = 255;
  }
  queue_png("opaque_rgb", &im, NULL, 2, -1, 0);
  o.keep_alpha = 1;
  queue_png("opaque_keep_alpha", &im, &o, 6, -1, 0);
  o.keep_alpha = 0;
  px[4 * 17 + 3] = 254;
  queue_png("one_alpha", &im, NULL, 6, -1, 0);
  for (i = 0; i < 35; i++) px[4 * i + 1] = px[4 * i + 2] = px[4 * i];
  queue_png("grey_alpha", &im, NULL, 4, -1, 0);
  o.keep_rgb = 1;
  queue_png("grey_alpha_keep_rgb", &im, &o, 6, -1, 0);
  px[4 * 17 + 3] = 255;
  queue_png("grey_keep_rgb", &im, &o, 2, -1, 0);
  o.keep_rgb = 0;
  queue_png("grey", &im, NULL, 0, -1, 0);
  /* one image per filter type, at each level */
  for (t = 0; t < 5; t++) {
    static const char *const names[5] = {"filter_none", "filter_sub",
                                          "filter_up", "filter_average",
                                          "filter_paeth"};
    char name[64];
    filter_image(t, 32, 32, rgb, &r);
    im = hand_image(32, 32, px);
    unpack(&im, rgb, 3);
    queue_png(names[t], &im, NULL, 2, t, 31);
    o.level = -1;
    snprintf(name, sizeof name, "%s_stored", names[t]);
    queue_png(name, &im, &o, 2, t, 31);
    o.level = 9;
    snprintf(name, sizeof name, "%s_L9", names[t]);
    queue_png(name, &im, &o, 2, t, 31);
    o.level = 0;
  }
  { /* noise: never much more than stored */
    unsigned char *png = NULL;
    size_t size = 0, filtered = 64 * (1 + 64 * 4);
    for (i = 0; i < sizeof px; i++) px[i] = (unsigned char)(wg_rng_next(&r) >> 32);
    im = hand_image(64, 64, px);
    queue_png("noise_rgba", &im, NULL, 6, -1, 0);
    CHECK_STATUS(wg_image_encode_png(&im, NULL, &png, &size, NULL), WG_OK);
    CHECKF(size <= filtered + 5 + 6 + 57 + 16,
           "noise: %lu bytes, stored %lu", (unsigned long)size,
           (unsigned long)(filtered + 5 + 6 + 57));
    wg_png_free(&im, png);
  }
}

/* Large images: sizes only (the decoder checked the same code on small
 * ones; the zlib streams decoded above cross every block boundary). */
static void test_large(int decode) {
  wg_image *im = NULL;
  int w = 512, h = 512, x, y, k;
  static const int levels[3] = {1, 6, 9};
  CHECK_STATUS(wg_image_create(w, h, NULL, &im, NULL), WG_OK);
  if (!im) return;
  for (y = 0; y < h; y++) /* flat rectangles with hard edges */
    for (x = 0; x < w; x++) {
      unsigned char *p = im->pixels + 4 * ((size_t)y * w + x);
      int cell = (x / 100) + 7 * (y / 70);
      p[0] = (unsigned char)(cell * 37);
      p[1] = (unsigned char)(cell * 91);
      p[2] = (unsigned char)(cell * 13 + 40);
      p[3] = 255;
    }
  for (k = 0; k < 3; k++) {
    wg_png_options o;
    unsigned char *png = NULL;
    size_t size = 0;
    memset(&o, 0, sizeof o);
    o.level = levels[k];
    CHECK_STATUS(wg_image_encode_png(im, &o, &png, &size, NULL), WG_OK);
    CHECKF(size < (size_t)w * h * 3 / 20 / 4,
           "flat 512 x 512 at level %d: %lu bytes (%.2f %% of raw RGB)",
           levels[k], (unsigned long)size, 100.0 * size / (w * h * 3.0));
    wg_png_free(im, png);
  }
  { /* smooth gradient: plausible ratio */
    unsigned char *png = NULL;
    size_t size = 0;
    for (y = 0; y < h; y++)
      for (x = 0; x < w; x++) {
        unsigned char *p = im->pixels + 4 * ((size_t)y * w + x);
        p[0] = (unsigned char)(x / 2);
        p[1] = (unsigned char)(y / 2);
        p[2] = (unsigned char)((x + y) / 4);
      }
    CHECK_STATUS(wg_image_encode_png(im, NULL, &png, &size, NULL), WG_OK);
    CHECKF(size < (size_t)w * h * 3 / 20, "gradient 512 x 512: %lu bytes",
           (unsigned long)size);
    wg_png_free(im, png);
  }
  wg_image_free(im);
  if (decode) { /* a 200 x 150 render-like picture through the decoder */
    wg_image *sm = NULL;
    CHECK_STATUS(wg_image_create(200, 150, NULL, &sm, NULL), WG_OK);
    if (!sm) return;
    for (y = 0; y < 150; y++)
      for (x = 0; x < 200; x++) {
        unsigned char *p = sm->pixels + 4 * ((size_t)y * 200 + x);
        int dx = x - 100, dy = y - 75, in = dx * dx + 2 * dy * dy < 4000;
        p[0] = (unsigned char)(in ? 60 + x / 2 : 255);
        p[1] = (unsigned char)(in ? 90 + y / 3 : 255);
        p[2] = (unsigned char)(in ? 200 - x / 4 : 250);
      }
    queue_png("picture_200x150", sm, NULL, 2, -1, 0);
    wg_image_free(sm);
  }
}

/* ---- rejections, files, allocation failures ------------------------------- */

static void test_rejections(void) {
  unsigned char px[16] = {0}, *png = (unsigned char *)px, *z = NULL;
  size_t size = 7, zn = 0;
  wg_image im = hand_image(2, 2, px), bad;
  wg_png_options o;
  wg_allocator partial;
  wg_error e;
  memset(&o, 0, sizeof o);
  CHECK_STATUS(wg_image_encode_png(NULL, NULL, &png, &size, &e),
               WG_ERR_INVALID_ARG);
  CHECK(png == NULL && size == 0);
  CHECK_STATUS(wg_image_encode_png(&im, NULL, NULL, &size, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_image_encode_png(&im, NULL, &png, NULL, &e),
               WG_ERR_INVALID_ARG);
  bad = im;
  bad.pixels = NULL;
  CHECK_STATUS(wg_image_encode_png(&bad, NULL, &png, &size, &e),
               WG_ERR_INVALID_ARG);
  CHECK(strstr(e.what, "NULL") != NULL);
  bad = im;
  bad.width = 0;
  CHECK_STATUS(wg_image_encode_png(&bad, NULL, &png, &size, &e),
               WG_ERR_INVALID_ARG);
  bad.width = WG_IMAGE_MAX_SIDE + 1;
  CHECK_STATUS(wg_image_encode_png(&bad, NULL, &png, &size, &e),
               WG_ERR_INVALID_ARG);
  bad = im;
  bad.height = -3;
  CHECK_STATUS(wg_image_encode_png(&bad, NULL, &png, &size, &e),
               WG_ERR_INVALID_ARG);
  o.level = 10;
  CHECK_STATUS(wg_image_encode_png(&im, &o, &png, &size, &e),
               WG_ERR_INVALID_ARG);
  CHECK(strstr(e.what, "10") != NULL);
  o.level = -2;
  CHECK_STATUS(wg_image_encode_png(&im, &o, &png, &size, &e),
               WG_ERR_INVALID_ARG);
  memset(&partial, 0, sizeof partial);
  partial.alloc = wgt_count_alloc;
  bad = im;
  bad.allocator = partial;
  CHECK_STATUS(wg_image_encode_png(&bad, NULL, &png, &size, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_zlib_compress(px, 4, 6, NULL, NULL, &zn, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_zlib_compress(px, 4, 6, NULL, &z, NULL, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_zlib_compress(NULL, 4, 6, NULL, &z, &zn, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_zlib_compress(px, 4, 10, NULL, &z, &zn, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_zlib_compress(px, 4, -2, NULL, &z, &zn, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_zlib_compress(px, 4, 6, &partial, &z, &zn, &e),
               WG_ERR_INVALID_ARG);
  CHECK(z == NULL && zn == 0);
  wg_png_free(&im, NULL); /* accepted */
  wg_png_free(NULL, NULL);
}

static void test_files(void) {
  unsigned char px[4 * 6 * 4], *png = NULL, back[512];
  const char *path = "build/" TAG "_write.png";
  const char *missing = "build/no_such_dir/x.png";
  wg_image im = hand_image(6, 4, px);
  size_t size = 0, i;
  wg_error e;
  FILE *f;
  for (i = 0; i < sizeof px; i++) px[i] = (unsigned char)(i * 5);
  CHECK_STATUS(wg_image_write_png(&im, NULL, missing, &e), WG_ERR_IO);
  CHECK(strcmp(e.file, missing) == 0);
  CHECKF(strstr(e.what, strerror(ENOENT)) != NULL, "message: %s", e.what);
  CHECK_STATUS(wg_image_write_png(&im, NULL, NULL, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_image_write_png(NULL, NULL, path, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_image_write_png(&im, NULL, path, &e), WG_OK);
  CHECK_STATUS(wg_image_encode_png(&im, NULL, &png, &size, &e), WG_OK);
  f = fopen(path, "rb");
  CHECK(f != NULL);
  if (f && png) {
    size_t got = fread(back, 1, sizeof back, f);
    CHECKF(got == size && memcmp(back, png, size) == 0,
           "file %lu bytes, encoded %lu", (unsigned long)got,
           (unsigned long)size);
  }
  if (f) fclose(f);
  wg_png_free(&im, png);
  remove(path);
}

/* Fail the k-th allocation for k = 1, 2, ... until the call succeeds:
 * every failure is WG_ERR_NOMEM with nothing left allocated. */
static void test_alloc_failures(void) {
  static unsigned char px[40 * 30 * 4];
  unsigned char *data = (unsigned char *)malloc(150000);
  wgt_counting c;
  long k;
  size_t i;
  int which;
  for (i = 0; i < sizeof px; i++) px[i] = (unsigned char)((i * 7) ^ (i >> 5));
  for (which = 0; which < 2; which++) {
    int done = 0, bad = 0;
    for (k = 1; k < 100 && !done; k++) {
      wg_image im = hand_image(40, 30, px);
      wg_png_options o;
      unsigned char *png = NULL;
      size_t size = 0;
      wg_status s;
      memset(&o, 0, sizeof o);
      o.level = which ? -1 : 0;
      im.allocator = wgt_counting_allocator(&c, k);
      s = wg_image_encode_png(&im, &o, &png, &size, NULL);
      if (s == WG_OK) {
        done = 1;
        CHECKF(c.live == 1 && png && size > 57, "png after %ld: live %ld", k,
               c.live);
        wg_png_free(&im, png);
        CHECK(c.live == 0);
      } else if (s != WG_ERR_NOMEM || c.live != 0 || png != NULL) {
        bad++;
      }
    }
    CHECKF(done && bad == 0, "png level %d allocation failures: done %d, %d bad",
           which ? -1 : 0, done, bad);
  }
  if (!data) return;
  for (i = 0; i < 150000; i++) data[i] = (unsigned char)(i % 251 < 120 ? i % 7 : i * 13);
  for (which = 0; which < 3; which++) {
    static const int levels[3] = {-1, 1, 6};
    int done = 0, bad = 0;
    for (k = 1; k < 200 && !done; k++) {
      wg_allocator a = wgt_counting_allocator(&c, k);
      unsigned char *z = NULL;
      size_t zn = 0;
      wg_status s = wg_zlib_compress(data, 150000, levels[which], &a, &z, &zn, NULL);
      if (s == WG_OK) {
        done = 1;
        CHECK(c.live == 1 && z != NULL);
        wgt_count_free(z, &c);
        CHECK(c.live == 0);
      } else if (s != WG_ERR_NOMEM || c.live != 0 || z != NULL) {
        bad++;
      }
    }
    CHECKF(done && bad == 0, "zlib level %d allocation failures: done %d, %d bad",
           levels[which], done, bad);
  }
  free(data);
}

int main(void) {
  int decode = system("python3 -c 'import zlib' > /dev/null 2>&1") == 0;
  FILE *probe = fopen(WGT_PNG_DECODER, "rb");
  if (probe) fclose(probe);
  if (!decode) wgt_skip("python3 not found: no independent decoding");
  else if (!probe) wgt_skip("%s not found: no independent decoding", WGT_PNG_DECODER);
  decode = decode && probe;
  if (decode) {
    list_file = fopen("build/" TAG ".list", "w");
    CHECKF(list_file != NULL, "cannot write build/%s.list", TAG);
    decode = list_file != NULL;
  }
  test_checksums();
  test_zlib(decode);
  test_images();
  test_large(decode);
  test_rejections();
  test_files();
  test_alloc_failures();
  if (decode) run_decoder();
  return wgt_summary();
}
