/* PLY and STL reading (section mesh): ASCII and binary of both byte
 * orders, the elements and properties a reader must read past, STL
 * welding with and without a tolerance, the format chosen by name and by
 * content, every rejection with its status and place, and allocation
 * failures at every call. Binary files are built here byte by byte, so
 * the expected values are exact (float32 inputs). */
#include "wgtest.h"

/* ---- byte builders -------------------------------------------------------- */
typedef struct bytes {
  unsigned char d[8192];
  size_t n;
} bytes;

static void put(bytes *b, const void *p, size_t n, int big_endian) {
  size_t i;
  for (i = 0; i < n; i++)
    b->d[b->n + i] = ((const unsigned char *)p)[big_endian ? n - 1 - i : i];
  b->n += n;
}
static void put_text(bytes *b, const char *s) {
  memcpy(b->d + b->n, s, strlen(s));
  b->n += strlen(s);
}
static void put_f32(bytes *b, float f, int be) { put(b, &f, 4, be); }
static void put_u8(bytes *b, unsigned v) {
  unsigned char c = (unsigned char)v;
  put(b, &c, 1, 0);
}
static void put_i32(bytes *b, int32_t v, int be) { put(b, &v, 4, be); }
static void put_u16(bytes *b, unsigned v, int be) {
  uint16_t u = (uint16_t)v;
  put(b, &u, 2, be);
}

/* A unit square split in two quads (6 vertices) at z = 0.25 x. */
static const float SQ[6][3] = {{0, 0, 0},      {0.5f, 0, 0.125f}, {1, 0, 0.25f},
                               {0, 1, 0},      {0.5f, 1, 0.125f}, {1, 1, 0.25f}};
static const int SQF[2][4] = {{0, 1, 4, 3}, {1, 2, 5, 4}};

static int same_square(const wg_mesh *m) {
  int v, k, f, ok = m && m->num_vertices == 6 && m->num_faces == 2;
  for (v = 0; ok && v < 6; v++)
    for (k = 0; k < 3; k++) ok &= m->positions[3 * v + k] == (double)SQ[v][k];
  for (f = 0; ok && f < 2; f++)
    for (k = 0; k < 4; k++)
      ok &= m->face_vertices[m->face_offsets[f] + k] == SQF[f][k];
  return ok;
}

/* The square as binary PLY: float x y z, uchar colours, a uchar-int index
 * list, a face flag, and an edge element with two ints to read past. */
static void binary_square(bytes *b, int be) {
  int v, f, k;
  b->n = 0;
  put_text(b, be ? "ply\nformat binary_big_endian 1.0\n"
                 : "ply\r\nformat binary_little_endian 1.0\r\n");
  put_text(b, "comment made by test_mesh_formats\nobj_info square\n"
              "element vertex 6\nproperty float x\nproperty float y\n"
              "property float z\nproperty uchar red\nproperty uchar green\n"
              "property uchar blue\nelement face 2\n"
              "property list uchar int vertex_indices\nproperty int flags\n"
              "element edge 1\nproperty int vertex1\nproperty int vertex2\n"
              "end_header\n");
  for (v = 0; v < 6; v++) {
    for (k = 0; k < 3; k++) put_f32(b, SQ[v][k], be);
    put_u8(b, 10);
    put_u8(b, 20);
    put_u8(b, 30);
  }
  for (f = 0; f < 2; f++) {
    put_u8(b, 4);
    for (k = 0; k < 4; k++) put_i32(b, SQF[f][k], be);
    put_i32(b, -7, be);
  }
  put_i32(b, 0, be);
  put_i32(b, 1, be);
}

static wg_status read_ply(const bytes *b, wg_mesh **m, wg_error *e) {
  return wg_mesh_read_ply_memory((const char *)b->d, b->n, "sq.ply", NULL, m, e);
}

static void test_ply_binary(void) {
  bytes b;
  wg_mesh *m = NULL;
  wg_error e;
  int be;
  for (be = 0; be < 2; be++) {
    binary_square(&b, be);
    CHECKF(read_ply(&b, &m, &e) == WG_OK && same_square(m), "%s: %s",
           be ? "big-endian" : "little-endian", m ? "" : e.what);
    wg_mesh_free(m);
    m = NULL;
    /* truncated in the face data: the byte offset in the message */
    CHECK(wg_mesh_read_ply_memory((const char *)b.d, b.n - 9, "cut.ply", NULL,
                                  &m, &e) == WG_ERR_PARSE &&
          strstr(e.what, "end early") && strstr(e.what, "byte") && !m);
  }
}

static void test_ply_ascii(void) {
  const char *txt =
      "ply\nformat ascii 1.0\ncomment x\nelement vertex 6\n"
      "property double x\nproperty double y\nproperty double z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 2\nproperty list uchar uint vertex_index\n"
      "end_header\n"
      "0 0 0 1 2 3\n0.5 0 0.125 1 2 3\n1 0 0.25 1 2 3\n"
      "0 1 0 1 2 3\n0.5 1 0.125 1 2 3\n1 1 0.25 1 2 3\n"
      "4 0 1 4 3\n4 1 2 5 4\n";
  wg_mesh *m = NULL, *r = NULL;
  wg_error e;
  char buf[4096];
  size_t len = 0;
  int v, ok = 1;
  CHECKF(wg_mesh_read_ply_memory(txt, strlen(txt), "a.ply", NULL, &m, &e) ==
                 WG_OK && same_square(m), "%s", m ? "" : e.what);
  /* the library's own PLY (doubles, face colours) reads back exactly */
  if (m) {
    m->positions[4] = 0.1; /* not a float32: the round trip keeps doubles */
    CHECK(wg_mesh_write_ply_memory(m, NULL, buf, sizeof buf, &len, &e) == WG_OK);
    CHECK(wg_mesh_read_memory(buf, len, "<ply>", NULL, &r, &e) == WG_OK &&
          r->num_vertices == 6 && r->num_faces == 2);
    for (v = 0; r && v < 18; v++) ok &= r->positions[v] == m->positions[v];
    CHECK(ok);
  }
  wg_mesh_free(m);
  wg_mesh_free(r);
}

/* Each bad PLY: its status and a word of its message. */
static void test_ply_errors(void) {
  static const struct {
    const char *text, *word;
    wg_status status;
    long line;
  } cases[] = {
      {"plx\n", "starts with", WG_ERR_PARSE, 1},
      {"ply\nformat ascii 1.0\nelement vertex 1\n", "no end_header",
       WG_ERR_PARSE, 3},
      {"ply\nformat ebcdic 1.0\nend_header\n", "unknown PLY format",
       WG_ERR_PARSE, 2},
      {"ply\nend_header\n", "no format", WG_ERR_PARSE, 2},
      {"ply\nformat ascii 1.0\nproperty float x\nend_header\n",
       "before any element", WG_ERR_PARSE, 3},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\n"
       "end_header\n", "not a PLY type", WG_ERR_PARSE, 4},
      {"ply\nformat ascii 1.0\nelement vertex x\nend_header\n",
       "valid count", WG_ERR_PARSE, 3},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
       "property float y\nend_header\n0 0\n", "no x, y and z", WG_ERR_PARSE, 3},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
       "property float y\nproperty float z\nelement face 1\n"
       "property int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n0\n",
       "no vertex_indices", WG_ERR_PARSE, 7},
      {"ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n0 0 0\n1 0\n",
       "end early", WG_ERR_PARSE, 9},
      {"ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n0 nan 0\n",
       "finite", WG_ERR_NONFINITE, 8},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
       "property float y\nproperty float z\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
       "0 1 0\n3 0 1 5\n", "", WG_ERR_INDEX_RANGE, 12},
      {"ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
       "property float y\nproperty float z\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n"
       "0 1 0\n99999 0 1 2\n", "list of", WG_ERR_PARSE, 12},
      {"ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\n"
       "property float y\nproperty float z\nend_header\n", "no vertices",
       WG_ERR_EMPTY, 0},
      {"ply\nformat ascii 1.0\nbanana\nend_header\n", "unknown PLY header",
       WG_ERR_PARSE, 3}};
  size_t i;
  for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    wg_mesh *m = NULL;
    wg_error e;
    wg_status s = wg_mesh_read_ply_memory(cases[i].text, strlen(cases[i].text),
                                          "bad.ply", NULL, &m, &e);
    CHECKF(s == cases[i].status && !m && strstr(e.what, cases[i].word) &&
               e.line == cases[i].line && strcmp(e.file, "bad.ply") == 0,
           "case %d: %s (line %ld) '%s'", (int)i, wg_status_string(s), e.line,
           e.what);
  }
}

/* ---- STL -------------------------------------------------------------------- */

/* The 12 triangles of the unit cube, counter-clockwise seen from outside;
 * corner i (of 36) moved along x by jitter i / 36, so that no two corners
 * coincide and all those of one cube vertex lie within jitter. */
static void cube_triangles(float tri[12][3][3], float jitter) {
  static const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                              {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  int f, t, c, k, n = 0;
  for (f = 0; f < 6; f++)
    for (t = 0; t < 2; t++) {
      int idx[3] = {q[f][0], q[f][t + 1], q[f][t + 2]};
      for (c = 0; c < 3; c++)
        for (k = 0; k < 3; k++)
          tri[n][c][k] = (float)((idx[c] >> k) & 1) +
                         (k == 0 ? jitter * (float)(n * 3 + c + 1) / 36.0f
                                 : 0.0f);
      n++;
    }
}

static void stl_binary(bytes *b, float tri[12][3][3], const char *header) {
  int t, c, k;
  b->n = 0;
  memset(b->d, 0, 80);
  memcpy(b->d, header, strlen(header));
  b->n = 80;
  put_i32(b, 12, 0);
  for (t = 0; t < 12; t++) {
    for (k = 0; k < 3; k++) put_f32(b, 0.0f, 0);
    for (c = 0; c < 3; c++)
      for (k = 0; k < 3; k++) put_f32(b, tri[t][c][k], 0);
    put_u16(b, 0, 0);
  }
}

static void stl_ascii(bytes *b, float tri[12][3][3]) {
  char line[160];
  int t, c;
  b->n = 0;
  put_text(b, "solid cube\n");
  for (t = 0; t < 12; t++) {
    put_text(b, "  facet normal 0 0 0\n    outer loop\n");
    for (c = 0; c < 3; c++) {
      snprintf(line, sizeof line, "      vertex %.9g %.9g %.9g\n",
               tri[t][c][0], tri[t][c][1], tri[t][c][2]);
      put_text(b, line);
    }
    put_text(b, "    endloop\n  endfacet\n");
  }
  put_text(b, "endsolid cube\n");
}

/* A closed cube: 8 vertices, 12 faces, no boundary, Euler characteristic 2. */
static int closed_cube(const wg_mesh *m) {
  wg_mesh_stats s;
  if (!m) return 0;
  wg_mesh_get_stats(m, &s);
  return s.vertices == 8 && s.faces == 12 && s.boundary_loops == 0 &&
         s.euler_characteristic == 2;
}

static void test_stl(void) {
  float tri[12][3][3];
  bytes b;
  wg_mesh *m = NULL;
  wg_error e;
  wg_mesh_options d;
  int form;
  cube_triangles(tri, 0.0f);
  for (form = 0; form < 3; form++) {
    const char *what = form == 0 ? "binary" : form == 1 ? "binary 'solid'"
                                                        : "ASCII";
    if (form < 2) stl_binary(&b, tri, form ? "solid pretending" : "CAD export");
    else stl_ascii(&b, tri);
    /* by content: no extension in the name */
    CHECKF(wg_mesh_read_memory((const char *)b.d, b.n, "cube", NULL, &m,
                               &e) == WG_OK && closed_cube(m),
           "%s: %s", what, m ? "" : e.what);
    wg_mesh_free(m);
    m = NULL;
  }
  /* corners up to 2e-6 apart: exact welding leaves a triangle soup of 36
   * vertices (12 components), a tolerance of 1e-5 closes the cube */
  cube_triangles(tri, 2e-6f);
  stl_binary(&b, tri, "jitter");
  memset(&d, 0, sizeof d);
  CHECK(wg_mesh_read_stl_memory((const char *)b.d, b.n, "j.stl", &d, &m, &e) ==
            WG_OK && m->num_vertices == 36 && m->num_boundary_loops == 12);
  wg_mesh_free(m);
  m = NULL;
  d.weld_tolerance = 1e-5;
  CHECK(wg_mesh_read_stl_memory((const char *)b.d, b.n, "j.stl", &d, &m, &e) ==
            WG_OK && closed_cube(m));
  wg_mesh_free(m);
  m = NULL;
  /* the same moved by -1e-6 in x: the corners at x = 0 straddle a cell
   * border of the weld grid (side 1e-5), so neighbouring cells count */
  {
    int t, c;
    for (t = 0; t < 12; t++)
      for (c = 0; c < 3; c++) tri[t][c][0] -= 1e-6f;
  }
  stl_binary(&b, tri, "straddle");
  CHECK(wg_mesh_read_stl_memory((const char *)b.d, b.n, "s.stl", &d, &m, &e) ==
            WG_OK && closed_cube(m));
  wg_mesh_free(m);
  m = NULL;
  d.weld_tolerance = -1.0;
  CHECK(wg_mesh_read_stl_memory((const char *)b.d, b.n, "j.stl", &d, &m, &e) ==
            WG_ERR_INVALID_ARG && !m && strstr(e.what, "weld tolerance"));
  d.weld_tolerance = sqrt(-1.0);
  CHECK(wg_mesh_read_stl_memory((const char *)b.d, b.n, "j.stl", &d, &m, &e) ==
        WG_ERR_INVALID_ARG);
}

static void test_stl_errors(void) {
  static const struct {
    const char *text, *word;
    wg_status status;
    long line;
  } cases[] = {
      {"solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
       "vertex 0 1 0\nvertex 1 1 0\n", "more than 3", WG_ERR_PARSE, 7},
      {"solid a\nvertex 0 0 0\n", "outside a facet", WG_ERR_PARSE, 2},
      {"solid a\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\n",
       "ends inside", WG_ERR_PARSE, 2},
      {"solid a\nfacet normal 0 0 1\nvertex 0 0 0\nvertex 1 0 0\nendfacet\n",
       "2 vertices", WG_ERR_PARSE, 5},
      {"solid a\nfacet normal 0 0 1\nvertex 0 0\n", "coordinates",
       WG_ERR_PARSE, 3},
      {"solid a\nfacet normal 0 0 1\nvertex 0 0 inf\n", "finite",
       WG_ERR_NONFINITE, 3},
      {"solid a\nbanana\n", "'banana'", WG_ERR_PARSE, 2},
      {"solid a\nendsolid a\n", "no vertices", WG_ERR_EMPTY, 0},
      {"solid a\nfacet normal 0 0 1\nvertex 0 0 0\nvertex 1 0 0\n"
       "vertex 1 0 0\nendfacet\n", "", WG_ERR_FACE_REPEATED_VERTEX, 2}};
  size_t i;
  for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    wg_mesh *m = NULL;
    wg_error e;
    wg_status s = wg_mesh_read_stl_memory(cases[i].text, strlen(cases[i].text),
                                          "bad.stl", NULL, &m, &e);
    CHECKF(s == cases[i].status && !m && strstr(e.what, cases[i].word) &&
               e.line == cases[i].line,
           "case %d: %s (line %ld) '%s'", (int)i, wg_status_string(s), e.line,
           e.what);
  }
}

/* The format by name: a .ply or .stl name wins over the content. */
static void test_dispatch(void) {
  const char *obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  wg_mesh *m = NULL;
  wg_error e;
  CHECK(wg_mesh_read_memory(obj, strlen(obj), "x.obj", NULL, &m, &e) == WG_OK);
  wg_mesh_free(m);
  m = NULL;
  CHECK(wg_mesh_read_memory(obj, strlen(obj), "x.PLY", NULL, &m, &e) ==
            WG_ERR_PARSE && strstr(e.what, "ply"));
  CHECK(wg_mesh_read_memory(obj, strlen(obj), "x.stl", NULL, &m, &e) ==
            WG_ERR_PARSE && strstr(e.what, "solid"));
}

static void test_alloc_failures(void) {
  bytes b;
  float tri[12][3][3];
  binary_square(&b, 1);
  wgt_reader_alloc_failures(wg_mesh_read_ply_memory, (const char *)b.d, b.n,
                            0.0, "ply");
  cube_triangles(tri, 2e-6f);
  stl_binary(&b, tri, "x");
  wgt_reader_alloc_failures(wg_mesh_read_stl_memory, (const char *)b.d, b.n,
                            1e-5, "stl binary");
  cube_triangles(tri, 0.0f);
  stl_ascii(&b, tri);
  wgt_reader_alloc_failures(wg_mesh_read_stl_memory, (const char *)b.d, b.n,
                            0.0, "stl ascii");
}

int main(void) {
  test_ply_binary();
  test_ply_ascii();
  test_ply_errors();
  test_stl();
  test_stl_errors();
  test_dispatch();
  test_alloc_failures();
  return wgt_summary();
}
