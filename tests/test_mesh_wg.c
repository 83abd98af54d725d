/* Tests of `wg info` (build/wg, built before the tests run; the tests run
 * from the repository root): exit codes, JSON keys, one-line errors. */
#include "wgtest.h"

static char out_buf[8192], err_buf[2048];

/* Run build/wg with args; returns the exit status, fills out_buf/err_buf. */
static int run_wg(const char *args) {
  return wgt_run_wg("test_mesh_wg", args, out_buf, sizeof out_buf, err_buf,
                    sizeof err_buf);
}

/* Integer value of "key": in a flat JSON object; -99999 when absent. */
static long json_int(const char *json, const char *key) {
  char pat[128];
  const char *p;
  snprintf(pat, sizeof pat, "\"%s\":", key);
  p = strstr(json, pat);
  if (!p) return -99999;
  return strtol(p + strlen(pat), NULL, 10);
}

static int count_lines(const char *s) {
  int n = 0;
  for (; *s; s++) n += *s == '\n';
  return n;
}

static void torus_fn(double u, double v, void *user, double out[3]) {
  wg_surface_torus(u, v, user, out);
}

static void write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  if (f) {
    fputs(text, f);
    fclose(f);
  }
}

int main(void) {
  const double pi = 3.14159265358979323846;
  FILE *f = fopen(wgt_wg(), "rb");
  wg_grid_options g;
  wg_mesh *m = NULL;
  int rc;
  if (!f) {
    wgt_skip("%s not built: wg info not tested", wgt_wg());
    return wgt_summary();
  }
  fclose(f);
  if (wgt_wg_quick("info")) return wgt_summary();
  memset(&g, 0, sizeof g);
  g.nu = 12;
  g.nv = 8;
  g.u1 = g.v1 = 2 * pi;
  g.periodic_u = g.periodic_v = 1;
  CHECK_STATUS(wg_mesh_grid(torus_fn, NULL, &g, &m, NULL), WG_OK);
  CHECK_STATUS(wg_mesh_write_obj_file(m, "build/test_mesh_wg_torus.obj", NULL),
               WG_OK);
  wg_mesh_free(m);

  rc = run_wg("info build/test_mesh_wg_torus.obj --json");
  CHECKF(rc == 0, "wg info --json exit %d: %s", rc, err_buf);
  CHECK(json_int(out_buf, "vertices") == 96);
  CHECK(json_int(out_buf, "faces") == 96);
  CHECK(json_int(out_buf, "quads") == 96);
  CHECK(json_int(out_buf, "boundary_loops") == 0);
  CHECK(json_int(out_buf, "irregular_vertices") == 0);
  CHECK(json_int(out_buf, "euler_characteristic") == 0);
  CHECK(json_int(out_buf, "edges") == 192);
  CHECK(out_buf[0] == '{' && count_lines(out_buf) == 1);

  rc = run_wg("info build/test_mesh_wg_torus.obj");
  CHECK(rc == 0);
  CHECK(strstr(out_buf, "euler characteristic  0") != NULL);
  CHECK(strstr(out_buf, "vertices              96") != NULL);
  /* "-": the mesh from standard input */
  rc = run_wg("info --json - < build/test_mesh_wg_torus.obj");
  CHECKF(rc == 0 && json_int(out_buf, "faces") == 96, "info -: exit %d, %s", rc,
         err_buf);

  /* an irregular disc as OFF, 1-based */
  write_text("build/test_mesh_wg_hex.off",
             "OFF\n7 3 0\n1 0 0\n0.5 0.8 0\n-0.5 0.8 0\n-1 0 0\n-0.5 -0.8 0\n"
             "0.5 -0.8 0\n0 0 0\n4 7 1 2 3\n4 7 3 4 5\n4 7 5 6 1\n");
  rc = run_wg("info --json build/test_mesh_wg_hex.off");
  CHECKF(rc == 0, "hex exit %d: %s", rc, err_buf);
  CHECK(json_int(out_buf, "irregular_vertices") == 1);
  CHECK(json_int(out_buf, "euler_characteristic") == 1);
  CHECK(json_int(out_buf, "boundary_loops") == 1);

  rc = run_wg("info --help");
  CHECK(rc == 0 && strstr(out_buf, "usage: wg info") != NULL);

  /* a file with corners "v//" and statements the reader skips, counted */
  write_text("build/test_mesh_wg_skip.obj",
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1// 2// 3// 4//\n"
             "t crease 2/1/0 1 2 4.7\nvw 1 0 0.5\n");
  rc = run_wg("info --json build/test_mesh_wg_skip.obj");
  CHECKF(rc == 0 && json_int(out_buf, "faces") == 1 &&
             json_int(out_buf, "skipped_statements") == 2 &&
             json_int(out_buf, "first_skipped_line") == 6,
         "skipped statements: exit %d, %s", rc, out_buf);
  rc = run_wg("info build/test_mesh_wg_skip.obj");
  CHECK(rc == 0 && strstr(out_buf, "skipped statements    2") != NULL &&
        strstr(out_buf, "line 6") != NULL);
  rc = run_wg("info build/test_mesh_wg_torus.obj");
  CHECK(rc == 0 && strstr(out_buf, "skipped statements") == NULL);
  /* the checks: the torus is one clean piece; an unwelded pair with a
     bow-tie is not */
  rc = run_wg("info --json build/test_mesh_wg_torus.obj");
  CHECKF(rc == 0 && json_int(out_buf, "components") == 1 &&
             json_int(out_buf, "folded_faces") == 0 &&
             json_int(out_buf, "folded_edges") == 0 &&
             json_int(out_buf, "duplicate_vertices") == 0 &&
             json_int(out_buf, "zero_area_faces") == 0,
         "torus checks: %s", out_buf);
  write_text("build/test_mesh_wg_skip.obj",
             "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
             "v 1 0 0\nv 2 1 0\nv 2 0 0\nv 1 1 0\n"
             "f 1 2 3 4\nf 5 6 7 8\n");
  rc = run_wg("info --json build/test_mesh_wg_skip.obj");
  CHECKF(rc == 0 && json_int(out_buf, "components") == 2 &&
             json_int(out_buf, "folded_faces") == 1 &&
             json_int(out_buf, "duplicate_vertices") == 2,
         "unwelded bow-tie checks: %s", out_buf);
  rc = run_wg("info build/test_mesh_wg_skip.obj");
  CHECK(rc == 0 && strstr(out_buf, "components            2") &&
        strstr(out_buf, "1 non-convex or bow-tie faces"));
  remove("build/test_mesh_wg_skip.obj");

  /* bad input: exit 2, one line naming file, line and problem */
  write_text("build/test_mesh_wg_bad.obj",
             "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 2 9\n");
  rc = run_wg("info build/test_mesh_wg_bad.obj");
  CHECK(rc == 2);
  CHECK(count_lines(err_buf) == 1 && out_buf[0] == '\0');
  CHECKF(strstr(err_buf, "build/test_mesh_wg_bad.obj:5:") != NULL &&
             strstr(err_buf, "index out of range") != NULL,
         "stderr: %s", err_buf);
  write_text("build/test_mesh_wg_bad.obj", "v 0 0 0\nv 1 zero 0\n");
  rc = run_wg("info --json build/test_mesh_wg_bad.obj");
  CHECK(rc == 2 && count_lines(err_buf) == 1 &&
        strstr(err_buf, "test_mesh_wg_bad.obj:2:") != NULL);
  rc = run_wg("info build/no_such_mesh.obj");
  CHECK(rc == 2 && count_lines(err_buf) == 1 &&
        strstr(err_buf, "build/no_such_mesh.obj") != NULL);

  /* bad arguments */
  rc = run_wg("info");
  CHECK(rc == 2 && count_lines(err_buf) == 1);
  rc = run_wg("info --bogus build/test_mesh_wg_torus.obj");
  CHECK(rc == 2 && count_lines(err_buf) == 1 && strstr(err_buf, "--bogus"));
  rc = run_wg("info build/test_mesh_wg_torus.obj build/test_mesh_wg_hex.off");
  CHECK(rc == 2 && count_lines(err_buf) == 1);

  /* PLY (the tool's own output) and STL in, by extension and by content;
   * --weld on an STL whose corners are 1e-6 apart */
  m = NULL;
  CHECK_STATUS(wg_mesh_read_obj_file("build/test_mesh_wg_torus.obj", NULL, &m,
                                     NULL), WG_OK);
  CHECK_STATUS(wg_mesh_write_ply_file(m, NULL, "build/test_mesh_wg_torus.ply",
                                      NULL), WG_OK);
  wg_mesh_free(m);
  rc = run_wg("info build/test_mesh_wg_torus.ply --json");
  CHECKF(rc == 0 && json_int(out_buf, "vertices") == 96 &&
             json_int(out_buf, "quads") == 96,
         "wg info on PLY: exit %d %s", rc, err_buf);
  write_text("build/test_mesh_wg_tet.stl",
             "solid t\nfacet normal 0 0 0\nouter loop\nvertex 0 0 0\n"
             "vertex 0 1 0\nvertex 1 0 0\nendloop\nendfacet\n"
             "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 0 0 1\n"
             "vertex 0 1 0\nendloop\nendfacet\n"
             "facet normal 0 0 0\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
             "vertex 0 0 1\nendloop\nendfacet\n"
             "facet normal 0 0 0\nouter loop\nvertex 1 0 0.000001\n"
             "vertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid t\n");
  rc = run_wg("info build/test_mesh_wg_tet.stl --json");
  CHECKF(rc == 0 && json_int(out_buf, "vertices") == 5 &&
             json_int(out_buf, "boundary_loops") == 1,
         "tet, exact welding: exit %d, %s %s", rc, out_buf, err_buf);
  rc = run_wg("info --weld 1e-5 build/test_mesh_wg_tet.stl --json");
  CHECKF(rc == 0 && json_int(out_buf, "vertices") == 4 &&
             json_int(out_buf, "boundary_loops") == 0 &&
             json_int(out_buf, "euler_characteristic") == 2,
         "tet, --weld 1e-5: exit %d, %s %s", rc, out_buf, err_buf);
  rc = run_wg("info build/test_mesh_wg_tet.stl --weld -1");
  CHECK(rc == 2 && count_lines(err_buf) == 1 && strstr(err_buf, "--weld"));
  rc = run_wg("info build/test_mesh_wg_tet.stl --weld");
  CHECK(rc == 2 && count_lines(err_buf) == 1 && strstr(err_buf, "--weld"));

  remove("build/test_mesh_wg_torus.obj");
  remove("build/test_mesh_wg_torus.ply");
  remove("build/test_mesh_wg_tet.stl");
  remove("build/test_mesh_wg_hex.off");
  remove("build/test_mesh_wg_bad.obj");
  remove("build/test_mesh_wg.out");
  remove("build/test_mesh_wg.err");
  remove("build/test_mesh_wg.rc");
  return wgt_summary();
}
