/* Tests of the mesh section's I/O: OBJ/OFF reading, OBJ/PLY writing,
 * rejections with status and line, the external meshes, allocation
 * failures. */
#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 200112L /* setenv, for a locale built in build/ */
#endif
#include <locale.h>

#include "wgtest.h"

static wg_status read_obj(const char *text, wg_mesh **m, wg_error *e) {
  *m = NULL;
  return wg_mesh_read_obj_memory(text, strlen(text), "t.obj", NULL, m, e);
}
static wg_status read_off(const char *text, wg_mesh **m, wg_error *e) {
  *m = NULL;
  return wg_mesh_read_off_memory(text, strlen(text), "t.off", NULL, m, e);
}

/* A rejection: status, line and that the message names the buffer. */
#define CHECK_REJECT(fn, text, want, want_line)                              \
  do {                                                                       \
    wg_mesh *m_ = NULL;                                                      \
    wg_error e_;                                                             \
    wg_status s_ = fn(text, &m_, &e_);                                       \
    CHECKF(s_ == (want) && e_.line == (want_line) && m_ == NULL &&          \
               e_.what[0] != '\0' && e_.file[0] == 't',                      \
           "%s: status %s line %ld (%s), expected %s line %d", #text,       \
           wg_status_string(s_), e_.line, e_.what, #want, (int)(want_line)); \
    wg_mesh_free(m_);                                                        \
  } while (0)

static void test_obj_features(void) {
  const char *text =
      "# a comment\r\n"
      "mtllib x.mtl\r\n"
      "o thing\n"
      "g group\n"
      "s 1\n"
      "usemtl red\n"
      "v 0 0 0\n"
      "v 1.0 0 0 1.0\n" /* w ignored */
      "v 1 1e0 0\n"
      "v 0 \\\n 1 0\n" /* continued line */
      "v 2 0 0 # trailing comment\n"
      "vt 0 0\nvt 1 0\nvn 0 0 1\nvp 0.5\nl 1 2\np 3\n"
      "\n   \n\t\n"
      "f 1/1 2/2 3/1\n"
      "f 1//1 3//1 4//1\n"
      "f -5/1/1 -1/2/1 -4/1/1\n"; /* vertices 1, 5, 2 */
  wg_mesh *m;
  wg_error e;
  CHECK_STATUS(read_obj(text, &m, &e), WG_OK);
  if (!m) {
    printf("  %s:%ld: %s\n", e.file, e.line, e.what);
    return;
  }
  CHECK(m->num_vertices == 5 && m->num_faces == 3);
  CHECK(m->positions[3 * 3 + 1] == 1.0);
  CHECK(m->face_vertices[6] == 0 && m->face_vertices[7] == 4 &&
        m->face_vertices[8] == 1);
  CHECK(m->num_edges == 7);
  CHECK(m->num_boundary_loops == 1);
  wg_mesh_free(m);
  /* polygon faces, isolated vertex kept */
  CHECK_STATUS(read_obj("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\n"
                        "v 9 9 9\nf 1 2 3 5 4\n",
                        &m, &e),
               WG_OK);
  if (m) {
    CHECK(wg_mesh_face_size(m, 0) == 5);
    CHECK(m->num_isolated_vertices == 1);
    wg_mesh_free(m);
  }
  /* not NUL-terminated: size bounds the parse */
  {
    const char buf[] = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\ncsh ls";
    CHECK_STATUS(wg_mesh_read_obj_memory(buf, sizeof buf - 1 - 6, NULL, NULL,
                                         &m, &e),
                 WG_OK);
    wg_mesh_free(m);
    CHECK_STATUS(wg_mesh_read_obj_memory(buf, sizeof buf - 1, NULL, NULL, &m,
                                         &e),
                 WG_ERR_UNSUPPORTED);
    CHECK(strcmp(e.file, "<memory>") == 0 && e.line == 5);
  }
}

static void test_obj_rejections(void) {
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 zero\n", WG_ERR_PARSE, 2);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0\n", WG_ERR_PARSE, 2);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0x10\n", WG_ERR_PARSE, 2);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 1,5\n", WG_ERR_PARSE, 2);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 1e\n", WG_ERR_PARSE, 2);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 .\n", WG_ERR_PARSE, 2);
  CHECK_REJECT(read_obj, "v 0 0 0\n\nv 1 0 nan\n", WG_ERR_NONFINITE, 3);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 -Inf\n", WG_ERR_NONFINITE, 2);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 1e999\n", WG_ERR_NONFINITE, 2);
  CHECK_REJECT(read_obj, "v 0 0 0\ncurv 0 1 1 2\n", WG_ERR_UNSUPPORTED, 2);
  CHECK_REJECT(read_obj, "v 0 0 0\n\\\ncstype bspline\n", WG_ERR_UNSUPPORTED, 2);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 0\n",
               WG_ERR_INDEX_RANGE, 4);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 -4\n",
               WG_ERR_INDEX_RANGE, 4);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 99999999999\n",
               WG_ERR_INDEX_RANGE, 4);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\n# c\nf 1 2 3\nf 1 3 4\n",
               WG_ERR_INDEX_RANGE, 6);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3//1/\n",
               WG_ERR_PARSE, 4);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 /3\n",
               WG_ERR_PARSE, 4);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/1/1/1\n",
               WG_ERR_PARSE, 4);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3/x\n",
               WG_ERR_PARSE, 4);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 a\n",
               WG_ERR_PARSE, 4);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2\n",
               WG_ERR_FACE_TOO_SMALL, 4);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 1\n",
               WG_ERR_FACE_REPEATED_VERTEX, 4);
  CHECK_REJECT(read_obj,
               "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
               "f 1 2 3\nf 2 1 4\nf 1 2 5\n",
               WG_ERR_NONMANIFOLD_EDGE, 8);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 3 1 2\n",
               WG_ERR_NONMANIFOLD_EDGE, 5);
  CHECK_REJECT(read_obj,
               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 4 3\n",
               WG_ERR_ORIENTATION, 6);
  /* bow tie at vertex 3 (defined on line 3) */
  CHECK_REJECT(read_obj,
               "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 2 1 0\nv 2 2 0\n"
               "f 1 2 3\nf 3 4 5\n",
               WG_ERR_NONMANIFOLD_VERTEX, 3);
  CHECK_REJECT(read_obj, "v 0 0 0\nv 1 0 nan\nv 0 1 0\nf 1 2 3\n",
               WG_ERR_NONFINITE, 2);
  CHECK_REJECT(read_obj, "# nothing\n\n", WG_ERR_EMPTY, 0);
  CHECK_REJECT(read_obj, "", WG_ERR_EMPTY, 0);
  {
    const char buf[] = "v 0 0 0\nv 1 \0 0\n";
    wg_mesh *m = NULL;
    wg_error e;
    CHECK_STATUS(wg_mesh_read_obj_memory(buf, sizeof buf - 1, "t.obj", NULL,
                                         &m, &e),
                 WG_ERR_PARSE);
    CHECK(e.line == 2 && strstr(e.what, "NUL") != NULL);
    CHECK_STATUS(wg_mesh_read_off_memory(buf, sizeof buf - 1, "t.off", NULL,
                                         &m, &e),
                 WG_ERR_PARSE);
  }
  {
    char big[400];
    memset(big, '1', sizeof big);
    memcpy(big, "v 0 0 ", 6);
    big[sizeof big - 1] = '\n';
    {
      wg_mesh *m = NULL;
      wg_error e;
      CHECK_STATUS(wg_mesh_read_obj_memory(big, sizeof big, "t.obj", NULL, &m,
                                           &e),
                   WG_ERR_PARSE);
      CHECK(e.line == 1);
    }
  }
}

static void test_off(void) {
  wg_mesh *m, *m1;
  wg_error e;
  const char *zero = "OFF\n# comment\n\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                     "3 0 1 2\n3 0 2 3\n";
  const char *one = "OFF 4 2 5\n0 0 0\n1 0 0 # c\n1 1 0\n0 1 0\n"
                    "3 1 2\n 3\n\n3 1 3 4 255 0 0\n";
  CHECK_STATUS(read_off(zero, &m, &e), WG_OK);
  CHECK_STATUS(read_off(one, &m1, &e), WG_OK);
  if (!m1) printf("  %s:%ld: %s\n", e.file, e.line, e.what);
  if (m && m1) {
    CHECK(m->num_vertices == 4 && m->num_faces == 2);
    CHECK(m1->num_vertices == 4 && m1->num_faces == 2);
    CHECK(memcmp(m->face_vertices, m1->face_vertices, 6 * sizeof(int)) == 0);
    CHECK(memcmp(m->positions, m1->positions, 12 * sizeof(double)) == 0);
  }
  wg_mesh_free(m);
  wg_mesh_free(m1);
  /* vertex spanning lines, COFF colours ignored */
  CHECK_STATUS(read_off("COFF\n3 1 0\n0 0\n0 1 1 1 1\n1 0 0 1 1 1 1\n"
                        "0 1 0 1 1 1 1\n3 0 1 2\n",
                        &m, &e),
               WG_OK);
  if (m) {
    CHECK(m->positions[3] == 1.0 && m->positions[4] == 0.0);
    wg_mesh_free(m);
  }
  /* sniffing */
  CHECK_STATUS(wg_mesh_read_memory(zero, strlen(zero), "x.obj", NULL, &m, &e),
               WG_OK);
  wg_mesh_free(m);
  CHECK_STATUS(wg_mesh_read_memory(zero, strlen(zero), NULL, NULL, &m, &e),
               WG_OK);
  wg_mesh_free(m);
  CHECK_STATUS(wg_mesh_read_memory("v 0 0 0\n", 8, "a.OFF", NULL, &m, &e),
               WG_ERR_PARSE);
  CHECK_STATUS(wg_mesh_read_memory("v 0 0 0\n", 8, "a", NULL, &m, &e), WG_OK);
  wg_mesh_free(m);

  CHECK_REJECT(read_off, "PFF\n3 1 0\n", WG_ERR_PARSE, 1);
  CHECK_REJECT(read_off, "\n\nOFF\n3 x 0\n", WG_ERR_PARSE, 4);
  CHECK_REJECT(read_off, "OFF\n3 -1 0\n", WG_ERR_PARSE, 2);
  CHECK_REJECT(read_off, "OFF\n99999999999 1 0\n", WG_ERR_OVERFLOW, 2);
  CHECK_REJECT(read_off, "OFF\n0 0 0\n", WG_ERR_EMPTY, 2);
  CHECK_REJECT(read_off, "OFF\n3 1 0\n0 0 0\n1 0 0\n", WG_ERR_PARSE, 4);
  CHECK_REJECT(read_off, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 q\n3 0 1 2\n",
               WG_ERR_PARSE, 5);
  CHECK_REJECT(read_off, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 nan\n3 0 1 2\n",
               WG_ERR_NONFINITE, 5);
  CHECK_REJECT(read_off, "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0\n",
               WG_ERR_PARSE, 7);
  CHECK_REJECT(read_off, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n",
               WG_ERR_PARSE, 6);
  CHECK_REJECT(read_off, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
               WG_ERR_FACE_TOO_SMALL, 6);
  CHECK_REJECT(read_off, "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\n3 0 1 3\n",
               WG_ERR_INDEX_RANGE, 8);
  CHECK_REJECT(read_off, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n",
               WG_ERR_FACE_REPEATED_VERTEX, 6);
  CHECK_REJECT(read_off,
               "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n3 0 3 2\n",
               WG_ERR_ORIENTATION, 8);
  {
    /* messages number vertices as the file does */
    wg_mesh *m2 = NULL;
    CHECK_STATUS(read_off("OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                          "3 1 2 3\n3 1 4 3\n",
                          &m2, &e),
                 WG_ERR_ORIENTATION);
    CHECKF(strstr(e.what, "from vertex 3 to 1") != NULL, "%s", e.what);
    CHECK_STATUS(read_off("OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n"
                          "3 0 1 2\n3 0 3 2\n",
                          &m2, &e),
                 WG_ERR_ORIENTATION);
    CHECKF(strstr(e.what, "from vertex 2 to 0") != NULL, "%s", e.what);
  }
}

/* Bit-exact round trip of awkward doubles through OBJ text. */
static void test_round_trip(void) {
  wg_rng r;
  int nv = 300, i, k;
  double *p = (double *)malloc(3 * (size_t)nv * sizeof(double));
  int *fv = (int *)malloc(3 * (size_t)(nv - 2) * sizeof(int));
  int *off = (int *)malloc((size_t)(nv - 1) * sizeof(int));
  wg_mesh *m = NULL, *back = NULL;
  size_t len = 0, len2 = 0;
  char *buf;
  wg_error e;
  wg_rng_seed(&r, 12345);
  for (i = 0; i < 3 * nv; i++) {
    double mant = wg_rng_uniform(&r) * 2 - 1;
    int ex = (int)wg_rng_below(&r, 600) - 300;
    p[i] = ldexp(mant, ex);
  }
  p[0] = -0.0;
  p[1] = 4.9406564584124654e-324; /* smallest subnormal */
  p[2] = 1.7976931348623157e308;
  p[3] = 0.1;
  p[4] = 2.2250738585072009e-308; /* largest subnormal */
  p[5] = 9007199254740993.0;
  /* a triangle strip */
  off[0] = 0;
  for (i = 0; i < nv - 2; i++) {
    fv[3 * i] = i;
    fv[3 * i + 1] = (i % 2) ? i + 2 : i + 1;
    fv[3 * i + 2] = (i % 2) ? i + 1 : i + 2;
    off[i + 1] = 3 * (i + 1);
  }
  CHECK_STATUS(wg_mesh_create(p, nv, off, fv, nv - 2, NULL, &m, &e), WG_OK);
  if (!m) goto done;
  CHECK_STATUS(wg_mesh_write_obj_memory(m, NULL, 0, &len, &e), WG_OK);
  buf = (char *)malloc(len + 1);
  CHECK_STATUS(wg_mesh_write_obj_memory(m, buf, len + 1, &len2, &e), WG_OK);
  CHECK(len2 == len && buf[len] == '\0' && strlen(buf) == len);
  CHECK_STATUS(wg_mesh_read_obj_memory(buf, len, "rt", NULL, &back, &e), WG_OK);
  if (back) {
    CHECK(back->num_vertices == nv && back->num_faces == nv - 2);
    CHECK(memcmp(back->positions, p, 3 * (size_t)nv * sizeof(double)) == 0);
    CHECK(memcmp(back->face_vertices, fv, 3 * (size_t)(nv - 2) * sizeof(int)) ==
          0);
    for (k = 0, i = 0; i < 3 * nv; i++)
      if (memcmp(&back->positions[i], &p[i], sizeof(double)) != 0) k++;
    CHECKF(k == 0, "%d coordinates changed in the round trip", k);
    wg_mesh_free(back);
    back = NULL;
  }
  /* too small a buffer: truncated, NUL-terminated, WG_ERR_OVERFLOW */
  {
    char small[16];
    CHECK_STATUS(wg_mesh_write_obj_memory(m, small, sizeof small, &len2, &e),
                 WG_ERR_OVERFLOW);
    CHECK(len2 == len && strlen(small) == sizeof small - 1);
  }
  /* through a file */
  CHECK_STATUS(wg_mesh_write_obj_file(m, "build/test_io_rt.obj", &e), WG_OK);
  CHECK_STATUS(wg_mesh_read_obj_file("build/test_io_rt.obj", NULL, &back, &e),
               WG_OK);
  if (back) {
    CHECK(memcmp(back->positions, p, 3 * (size_t)nv * sizeof(double)) == 0);
    wg_mesh_free(back);
    back = NULL;
  }
  remove("build/test_io_rt.obj");
  /* under a locale with a decimal comma, if the machine has one */
  {
    const char *names[] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR.UTF-8",
                           "de_DE", "German_Germany.1252"};
    const char *got = NULL;
    size_t j;
    for (j = 0; j < sizeof names / sizeof names[0] && !got; j++)
      if (setlocale(LC_NUMERIC, names[j])) got = names[j];
    if (!got) {
      /* build one with localedef where the locale sources are installed */
      FILE *probe = fopen("build/test_locale/de_DE.UTF-8/LC_NUMERIC", "rb");
      if (probe) {
        fclose(probe);
      } else {
        int rc = system("mkdir -p build/test_locale && localedef -i de_DE "
                        "-f UTF-8 build/test_locale/de_DE.UTF-8 >/dev/null "
                        "2>&1");
        (void)rc; /* judged by setlocale below */
      }
      setenv("LOCPATH", "build/test_locale", 1);
      if (setlocale(LC_NUMERIC, "de_DE.UTF-8")) got = "de_DE.UTF-8 (built)";
    }
    if (got) {
      char b[8];
      snprintf(b, sizeof b, "%.1f", 0.5);
      CHECKF(strcmp(b, "0,5") == 0, "locale %s prints 0.5 as %s", got, b);
    }
    if (!got) {
      wgt_skip("no decimal-comma locale (none installed, localedef failed): "
               "the locale round trip is not run");
    } else {
      char *ref = (char *)malloc(len + 1);
      memcpy(ref, buf, len + 1);
      memset(buf, 0, len + 1);
      CHECK_STATUS(wg_mesh_write_obj_memory(m, buf, len + 1, &len2, &e), WG_OK);
      CHECK(len2 == len && memcmp(buf, ref, len + 1) == 0);
      free(ref);
      CHECK_STATUS(wg_mesh_read_obj_memory(buf, len, "rt", NULL, &back, &e),
                   WG_OK);
      if (back)
        CHECK(memcmp(back->positions, p, 3 * (size_t)nv * sizeof(double)) == 0);
      wg_mesh_free(back);
      setlocale(LC_NUMERIC, "C");
    }
  }
  free(buf);
  wg_mesh_free(m);
done:
  free(p);
  free(fv);
  free(off);
}

static void test_ply(void) {
  double p[15] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0.5, 2, 0};
  int off[3] = {0, 4, 7}, fv[7] = {0, 1, 2, 3, 3, 2, 4};
  unsigned char rgb[6] = {255, 0, 0, 1, 2, 3};
  wg_mesh *m = NULL;
  char buf[2048];
  size_t len;
  wg_error e;
  const char *want =
      "ply\nformat ascii 1.0\ncomment weingarten.h " WG_VERSION_STRING
      "\nelement vertex 5\nproperty double x\nproperty double y\n"
      "property double z\nelement face 2\n"
      "property list uchar int vertex_indices\nproperty uchar red\n"
      "property uchar green\nproperty uchar blue\nend_header\n"
      "0 0 0\n1 0 0\n1 1 0\n0 1 0\n0.5 2 0\n4 0 1 2 3 255 0 0\n"
      "3 3 2 4 1 2 3\n";
  CHECK_STATUS(wg_mesh_create(p, 5, off, fv, 2, NULL, &m, &e), WG_OK);
  if (!m) return;
  CHECK_STATUS(wg_mesh_write_ply_memory(m, rgb, buf, sizeof buf, &len, &e),
               WG_OK);
  CHECKF(strcmp(buf, want) == 0, "PLY text:\n%s", buf);
  CHECK(len == strlen(want));
  CHECK_STATUS(wg_mesh_write_ply_memory(m, NULL, buf, sizeof buf, &len, &e),
               WG_OK);
  CHECK(strstr(buf, "4 0 1 2 3 200 200 200\n") != NULL);
  CHECK_STATUS(wg_mesh_write_ply_file(m, rgb, "build/test_io.ply", &e), WG_OK);
  {
    FILE *f = fopen("build/test_io.ply", "rb");
    char fbuf[2048];
    size_t n = f ? fread(fbuf, 1, sizeof fbuf - 1, f) : 0;
    if (f) fclose(f);
    fbuf[n] = '\0';
    CHECK(strcmp(fbuf, want) == 0);
    remove("build/test_io.ply");
  }
  m->positions[4] = sqrt(-1.0 - m->positions[3]);
  CHECK_STATUS(wg_mesh_write_ply_memory(m, NULL, buf, sizeof buf, &len, &e),
               WG_ERR_NONFINITE);
  CHECK(e.index == 1);
  CHECK_STATUS(wg_mesh_write_obj_memory(m, buf, sizeof buf, &len, &e),
               WG_ERR_NONFINITE);
  wg_mesh_free(m);
}

static void test_file_errors(void) {
  wg_mesh *m = NULL;
  wg_error e;
  CHECK_STATUS(wg_mesh_read_obj_file("build/no/such/file.obj", NULL, &m, &e),
               WG_ERR_IO);
  CHECK(strcmp(e.file, "build/no/such/file.obj") == 0);
  CHECK_STATUS(wg_mesh_read_file("build/no/such/file.off", NULL, &m, &e),
               WG_ERR_IO);
  CHECK_STATUS(wg_mesh_read_obj_memory("v 0 0 0\n", 8, "x", NULL, NULL, &e),
               WG_ERR_INVALID_ARG);
  {
    FILE *f = fopen("build/test_io_bad.obj", "wb");
    if (f) {
      fputs("v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 4\n", f);
      fclose(f);
    }
    CHECK_STATUS(wg_mesh_read_file("build/test_io_bad.obj", NULL, &m, &e),
                 WG_ERR_INDEX_RANGE);
    CHECK(strcmp(e.file, "build/test_io_bad.obj") == 0 && e.line == 5);
    CHECKF(strstr(e.what, "vertex 4, not in [1, 3]") != NULL, "%s", e.what);
    CHECK(e.index == 0);
    remove("build/test_io_bad.obj");
  }
}

/* The shared external meshes: counts from SOURCES.md. */
typedef struct ext_mesh {
  const char *file;
  int vertices, quads;
} ext_mesh;

static wg_mesh *load_shared(const char *name) {
  char path[512];
  wg_mesh *m = NULL;
  wg_error e;
  char rel[256];
  snprintf(rel, sizeof rel, "data/meshes/%s", name);
  if (!wgt_shared_path(rel, path, sizeof path)) return NULL;
  if (wg_mesh_read_file(path, NULL, &m, &e) != WG_OK)
    CHECKF(0, "%s:%ld: %s", e.file, e.line, e.what);
  return m;
}

static void test_external(void) {
  static const ext_mesh table[] = {
      {"chebyshev_sphere.obj", 441, 400}, {"enneper2.obj", 961, 900},
      {"helical-minimal.obj", 441, 400},  {"cmc1.obj", 272, 240},
      {"conical1.obj", 1147, 1080},       {"botanic-garden-bubble-0.obj", 1121, 1076},
      {"hypar.obj", 81, 64},              {"YasIsland.off", 1085, 976},
      {"QuadMesh.off", 1085, 976}};
  char path[512];
  size_t i;
  wg_mesh *yas, *quad;
  if (!wgt_shared_path("data/meshes/SOURCES.md", path, sizeof path)) {
    wgt_skip("../shared/data/meshes absent: external meshes not tested");
    return;
  }
  for (i = 0; i < sizeof table / sizeof table[0]; i++) {
    wg_mesh *m = load_shared(table[i].file);
    wg_mesh_stats s;
    if (!m) {
      CHECKF(0, "%s did not load", table[i].file);
      continue;
    }
    wg_mesh_get_stats(m, &s);
    CHECKF(s.vertices == table[i].vertices && s.quads == table[i].quads &&
               s.faces == table[i].quads,
           "%s: %d vertices %d faces %d quads", table[i].file, s.vertices,
           s.faces, s.quads);
    if (strcmp(table[i].file, "chebyshev_sphere.obj") == 0) {
      int v, on = 1;
      for (v = 0; v < m->num_vertices; v++) {
        const double *p = m->positions + 3 * v;
        if (fabs(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 1) > 7e-7)
          on = 0;
      }
      CHECK(on);
      CHECK(s.euler_characteristic == 1 && s.boundary_loops == 1);
    }
    if (strcmp(table[i].file, "botanic-garden-bubble-0.obj") == 0) {
      int v, val3 = 0;
      for (v = 0; v < m->num_vertices; v++)
        if (!wg_mesh_vertex_is_boundary(m, v) &&
            wg_mesh_vertex_valence(m, v) == 3)
          val3++;
      CHECKF(val3 == 4, "botanic garden: %d interior valence-3 vertices", val3);
    }
    if (strcmp(table[i].file, "cmc1.obj") == 0)
      CHECKF(s.euler_characteristic == 0 && s.boundary_loops == 2,
             "cmc1 annulus: chi %d, %d loops", s.euler_characteristic,
             s.boundary_loops);
    if (strcmp(table[i].file, "hypar.obj") == 0) {
      int v, on = 1;
      for (v = 0; v < m->num_vertices; v++) {
        const double *p = m->positions + 3 * v;
        if (fabs(p[2] - (3 - 0.6 * p[0] - 0.6 * p[1] + 0.24 * p[0] * p[1])) >
            1e-9)
          on = 0;
      }
      CHECK(on);
      CHECK(s.irregular_vertices == 0 && s.euler_characteristic == 1);
    }
    wg_mesh_free(m);
  }
  yas = load_shared("YasIsland.off");
  quad = load_shared("QuadMesh.off");
  if (yas && quad) {
    CHECK(yas->num_vertices == quad->num_vertices &&
          yas->num_faces == quad->num_faces);
    CHECK(memcmp(yas->positions, quad->positions,
                 3 * (size_t)yas->num_vertices * sizeof(double)) == 0);
    CHECK(memcmp(yas->face_offsets, quad->face_offsets,
                 ((size_t)yas->num_faces + 1) * sizeof(int)) == 0);
    CHECK(memcmp(yas->face_vertices, quad->face_vertices,
                 (size_t)yas->num_halfedges * sizeof(int)) == 0);
    CHECK(memcmp(yas->he_twin, quad->he_twin,
                 (size_t)yas->num_halfedges * sizeof(int)) == 0);
  }
  wg_mesh_free(yas);
  wg_mesh_free(quad);
}

/* Fail the k-th allocation for every k until the load succeeds. */
static void alloc_failures(wgt_reader_fn reader, const char *text,
                           const char *what) {
  wgt_reader_alloc_failures(reader, text, strlen(text), 0.0, what);
}

static void test_alloc_failures(void) {
  static char big[60000];
  size_t n = 0;
  int i, j, g = 30;
  alloc_failures(wg_mesh_read_obj_memory,
                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n", "small.obj");
  alloc_failures(wg_mesh_read_off_memory,
                 "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n",
                 "small.off");
  /* big enough for the buffers to grow several times */
  for (j = 0; j < g; j++)
    for (i = 0; i < g; i++)
      n += (size_t)snprintf(big + n, sizeof big - n, "v %d %d 0\n", i, j);
  for (j = 0; j + 1 < g; j++)
    for (i = 0; i + 1 < g; i++)
      n += (size_t)snprintf(big + n, sizeof big - n, "f %d %d %d %d\n",
                            j * g + i + 1, j * g + i + 2, (j + 1) * g + i + 2,
                            (j + 1) * g + i + 1);
  alloc_failures(wg_mesh_read_obj_memory, big, "grid.obj");
  CHECK(strlen(big) == n && n < sizeof big);
  /* the same grid as OFF */
  n = (size_t)snprintf(big, sizeof big, "OFF\n%d %d 0\n", g * g,
                       (g - 1) * (g - 1));
  for (j = 0; j < g; j++)
    for (i = 0; i < g; i++)
      n += (size_t)snprintf(big + n, sizeof big - n, "%d %d 0\n", i, j);
  for (j = 0; j + 1 < g; j++)
    for (i = 0; i + 1 < g; i++)
      n += (size_t)snprintf(big + n, sizeof big - n, "4 %d %d %d %d\n",
                            j * g + i, j * g + i + 1, (j + 1) * g + i + 1,
                            (j + 1) * g + i);
  alloc_failures(wg_mesh_read_off_memory, big, "grid.off");
}

/* Real files (issue "wg for the people who build it"): corners with empty
 * texture and normal indices ("197//", "3/"), and statements the reader
 * does not know (subdivision tags, skin weights, typos) skipped and
 * counted; known non-geometry statements not counted; free-form geometry
 * still refused (above). */
static void test_obj_tolerant(void) {
  static const char *const text =
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
      "vn 0 0 1\nvt 0 0\ng roof\nusemtl steel\n"
      "f 1// 2// 3/ 4/1/\n"
      "t crease 2/1/0 1 5 4.7\n"
      "vw 1 0 0.5 1 0.5\n"
      "vx 1 2\n";
  wg_mesh *m = NULL;
  wg_error e;
  CHECK_STATUS(read_obj(text, &m, &e), WG_OK);
  if (!m) return;
  CHECKF(m->num_faces == 1 && m->face_offsets[1] == 4 &&
             m->face_vertices[0] == 0 && m->face_vertices[3] == 3,
         "faces %d", m->num_faces);
  CHECKF(m->num_skipped_statements == 3 && m->first_skipped_line == 10,
         "skipped %d statements, first on line %ld (want 3, 10)",
         m->num_skipped_statements, m->first_skipped_line);
  wg_mesh_free(m);
  CHECK_STATUS(read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", &m, &e), WG_OK);
  if (m) CHECK(m->num_skipped_statements == 0 && m->first_skipped_line == 0);
  wg_mesh_free(m);
}

int main(void) {
  test_obj_tolerant();
  test_obj_features();
  test_obj_rejections();
  test_off();
  test_round_trip();
  test_ply();
  test_file_errors();
  test_external();
  test_alloc_failures();
  return wgt_summary();
}
