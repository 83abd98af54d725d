/* Tests of `wg render` (build/wg; the tests run from the repository root):
 * the PNG it writes, decoded by an independent decoder (Python's zlib
 * through tests/png_decode.py; skipped, saying so, without python3), holds
 * the pixels the library's wg_render_mesh draws with the options the
 * command documents (labels, a curvature map with its legend, zebra with
 * perspective); bad arguments and files give exit status 2 and one line
 * on stderr. */
#include "wgtest.h"

static char out_buf[1 << 16], err_buf[4096];

static int run_wg(const char *args) {
  return wgt_run_wg("test_picture_wg", args, out_buf, sizeof out_buf, err_buf,
                    sizeof err_buf);
}

static void dome(double u, double v, void *user, double o[3]) {
  (void)user;
  o[0] = u;
  o[1] = v;
  o[2] = 0.3 * (1.0 - u * u) * (1.0 - 0.5 * v * v) + 0.1 * u * v;
}

static int have_python(void) {
  return system("python3 -c 'import zlib' > /dev/null 2>&1") == 0;
}

/* Decode build/NAME.png to RGBA with the independent decoder, compare
 * with im: the number of pixels where a channel differs by more than 2
 * (another build of the library may round a few samples differently), or
 * -1 when the file could not be decoded or has another size. */
static long png_differs(const char *name, const wg_image *im) {
  char cmd[512], path[256];
  unsigned char *buf;
  size_t n = 4 * (size_t)im->width * (size_t)im->height, got, i;
  long bad = 0;
  FILE *f;
  snprintf(cmd, sizeof cmd,
           "python3 tests/png_decode.py decode build/%s.png build/%s.rgba > /dev/null",
           name,
           name);
  if (system(cmd) != 0) return -1;
  snprintf(path, sizeof path, "build/%s.rgba", name);
  f = fopen(path, "rb");
  if (!f) return -1;
  buf = (unsigned char *)malloc(n + 1);
  got = fread(buf, 1, n + 1, f);
  fclose(f);
  if (got != n) {
    free(buf);
    return -1;
  }
  for (i = 0; i < n; i += 4) {
    int k, off = 0;
    for (k = 0; k < 4; k++) off |= abs((int)buf[i + k] - (int)im->pixels[i + k]) > 2;
    bad += off;
  }
  free(buf);
  return bad;
}

/* The library's picture of m with the options the command uses, compared
 * with what `wg render ARGS -o build/NAME.png` wrote (120 x 90). */
static void check_same(const char *name, const char *args, const wg_mesh *m,
                       const wg_render_options *o, int python) {
  char full[512];
  wg_image *im = NULL;
  wg_error e;
  int rc;
  long bad;
  snprintf(full, sizeof full, "render build/test_picture_wg.obj %s --size 120x90 -o build/%s.png",
           args, name);
  rc = run_wg(full);
  CHECKF(rc == 0 && err_buf[0] == '\0', "wg %s: exit %d, stderr %s", full, rc, err_buf);
  if (!python) return;
  CHECK_STATUS(wg_image_create(120, 90, NULL, &im, &e), WG_OK);
  if (!im) return;
  CHECK_STATUS(wg_render_mesh(m, o, im, &e), WG_OK);
  bad = png_differs(name, im);
  CHECKF(bad >= 0 && bad <= 10, "%s: %ld of 10800 pixels differ from the library's "
         "picture (-1: not decoded)", name, bad);
  wg_image_free(im);
}

static void base_options(wg_render_options *o) {
  memset(o, 0, sizeof *o);
  o->view.set = 1;
  o->view.azimuth_deg = -90;
  o->view.elevation_deg = 90;
  o->shading = WG_SHADING_SMOOTH;
}

static void test_pictures(int python) {
  wg_grid_options g;
  wg_mesh *m = NULL;
  wg_curvature *c = NULL;
  wg_render_options o;
  wg_error e;
  int labels[48], f;
  FILE *fl;
  memset(&g, 0, sizeof g);
  g.nu = 9;
  g.nv = 7;
  g.u0 = -1;
  g.u1 = 1;
  g.v0 = -1;
  g.v1 = 1;
  CHECK_STATUS(wg_mesh_grid(dome, NULL, &g, &m, &e), WG_OK);
  if (!m) return;
  CHECK_STATUS(wg_mesh_write_obj_file(m, "build/test_picture_wg.obj", &e), WG_OK);
  fl = fopen("build/test_picture_wg_labels.csv", "w");
  if (!fl) { CHECK(fl != NULL); wg_mesh_free(m); return; }
  fputs("panel,mold\n", fl);
  for (f = 0; f < 48; f++) {
    labels[f] = (f * 5) % 7;
    if (f != 13) fprintf(fl, "%d,%d\n", f, labels[f]);
  }
  labels[13] = -1; /* not listed: grey */
  fclose(fl);
  base_options(&o);
  o.face_labels = labels;
  o.outline = WG_OUTLINE_FACES;
  check_same("test_picture_wg_labels", "--labels build/test_picture_wg_labels.csv "
             "--view -90,90", m, &o, python);
  CHECK_STATUS(wg_curvature_vertices(m, NULL, &c, &e), WG_OK);
  if (c) {
    base_options(&o);
    o.vertex_scalar = c->k1;
    o.legend_label = "k1";
    o.isoline_scalar[0] = c->k1;
    o.isoline_scalar[1] = c->k2;
    check_same("test_picture_wg_k1", "--color k1 --isolines k1,k2 --view -90,90",
               m, &o, python);
  }
  base_options(&o);
  o.view.azimuth_deg = -60;
  o.view.elevation_deg = 35;
  o.view.projection = WG_PROJECTION_PERSPECTIVE;
  o.view.zoom = 1.2;
  o.zebra = 1;
  check_same("test_picture_wg_zebra", "--zebra --perspective --zoom 1.2 --view -60,35",
             m, &o, python);
  wg_curvature_free(c);
  wg_mesh_free(m);
}

/* Exit 2, one line on stderr that contains `what`. */
static void check_rejects(const char *args, const char *what) {
  char full[512];
  int rc;
  snprintf(full, sizeof full, "render %s", args);
  rc = run_wg(full);
  CHECKF(rc == 2 && strstr(err_buf, what) && strchr(err_buf, '\n') ==
                                                 err_buf + strlen(err_buf) - 1,
         "wg %s: exit %d, stderr '%s' (want 2 and '%s')", full, rc, err_buf, what);
}

static void test_errors(void) {
  FILE *f = fopen("build/test_picture_wg_bad.csv", "w");
  if (f) {
    fputs("panel,mold\n0,1\n1;2\n", f);
    fclose(f);
  }
  check_rejects("build/test_picture_wg.obj", "-o");
  check_rejects("-o build/x.png", "no MESH");
  check_rejects("build/test_picture_wg.obj --size 10x10 -o build/x.png", "--size");
  check_rejects("build/test_picture_wg.obj --size 100 -o build/x.png", "--size");
  check_rejects("build/test_picture_wg.obj --view 0,100 -o build/x.png", "--view");
  check_rejects("build/test_picture_wg.obj --color k3 -o build/x.png", "--color");
  check_rejects("build/test_picture_wg.obj --isolines k1,k7 -o build/x.png", "--isolines");
  check_rejects("build/test_picture_wg.obj --zoom -1 -o build/x.png", "--zoom");
  check_rejects("build/test_picture_wg.obj --labels build/test_picture_wg_bad.csv "
                "--color k1 -o build/x.png", "exclude");
  check_rejects("build/test_picture_wg.obj --labels build/test_picture_wg_bad.csv "
                "-o build/x.png", "test_picture_wg_bad.csv:3:");
  check_rejects("build/test_picture_wg.obj --labels build/no_such.csv -o build/x.png",
                "no_such.csv");
  check_rejects("build/no_such_mesh.obj -o build/x.png", "no_such_mesh.obj");
  check_rejects("build/test_picture_wg.obj -o build/no_such_dir/x.png",
                "no_such_dir/x.png");
  check_rejects("build/test_picture_wg.obj --bogus -o build/x.png", "--bogus");
  CHECK(run_wg("render --help") == 0 && strstr(out_buf, "usage: wg render"));
  /* "-": the mesh from standard input, the PNG to standard output */
  {
    unsigned char head[8] = {0};
    FILE *f2;
    int rc2 = run_wg("render - --size 64x48 -o - < build/test_picture_wg.obj");
    f2 = fopen("build/test_picture_wg.out", "rb");
    if (f2) {
      if (fread(head, 1, 8, f2) != 8) head[0] = 0;
      fclose(f2);
    }
    CHECKF(rc2 == 0 && memcmp(head, "\x89PNG\r\n\x1a\n", 8) == 0,
           "render - -o -: exit %d, %s", rc2, err_buf);
  }
}

int main(void) {
  int python;
  if (!wgt_wg_built()) {
    wgt_skip("the wg tool is not built (%s)", wgt_wg());
    return wgt_summary();
  }
  if (wgt_wg_quick("render")) return wgt_summary();
  python = have_python();
  if (!python)
    wgt_skip("python3 with zlib not found: the PNG files of wg render are not "
             "decoded (the exit statuses are checked)");
  test_pictures(python);
  test_errors();
  return wgt_summary();
}
