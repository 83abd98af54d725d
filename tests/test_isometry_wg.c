/* Tests of `wg deform` (build/wg, built before the tests run; the tests run
 * from the repository root): exit codes, JSON keys, one-line errors naming
 * the handle file and line, the written mesh. */
#include "wgtest.h"

static char out_buf[8192], err_buf[2048];

/* Run build/wg with args; returns the exit status, fills out_buf/err_buf. */
static int run_wg(const char *args) {
  return wgt_run_wg("test_isometry_wg", args, out_buf, sizeof out_buf, err_buf,
                    sizeof err_buf);
}

static double json_num(const char *json, const char *key) {
  char pat[128];
  const char *p;
  snprintf(pat, sizeof pat, "\"%s\":", key);
  p = strstr(json, pat);
  if (!p) return -99999.0;
  return strtod(p + strlen(pat), NULL);
}

static int count_lines(const char *s) {
  int n = 0;
  for (; *s; s++) n += *s == '\n';
  return n;
}

static void write_text(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  if (f) {
    fputs(text, f);
    fclose(f);
  }
}

static void sphere(double u, double v, void *user, double out[3]) {
  (void)user;
  out[0] = cos(v) * cos(u);
  out[1] = cos(v) * sin(u);
  out[2] = sin(v);
}

/* The format of -o follows the extension: .off (read back: the same
 * points as the .obj), .ply (PLY text, not OBJ). */
static void test_output_formats(void) {
  wg_mesh *r = NULL, *off = NULL;
  char ply[256];
  int rc = run_wg("deform build/test_isometry_wg.obj --handles "
                  "build/test_isometry_wg.h -o build/test_isometry_wg_fmt.obj");
  CHECK(rc == 0);
  CHECK_STATUS(wg_mesh_read_file("build/test_isometry_wg_fmt.obj", NULL, &r, NULL),
               WG_OK);
  rc = run_wg("deform build/test_isometry_wg.obj --handles "
              "build/test_isometry_wg.h -o build/test_isometry_wg_out.off");
  CHECK(rc == 0);
  CHECK_STATUS(wg_mesh_read_file("build/test_isometry_wg_out.off", NULL, &off, NULL),
               WG_OK);
  if (off && r) {
    int k, same = off->num_vertices == r->num_vertices &&
                  off->num_faces == r->num_faces;
    for (k = 0; same && k < 3 * r->num_vertices; k++)
      same = off->positions[k] == r->positions[k];
    CHECK(same);
  }
  wg_mesh_free(off);
  wg_mesh_free(r);
  rc = run_wg("deform build/test_isometry_wg.obj --handles "
              "build/test_isometry_wg.h -o build/test_isometry_wg_out.PLY");
  wgt_slurp("build/test_isometry_wg_out.PLY", ply, sizeof ply);
  CHECKF(rc == 0 && strncmp(ply, "ply\nformat ascii 1.0\n", 21) == 0 &&
             strstr(ply, "element vertex 49"),
         "deform -o .PLY: exit %d, '%.40s'", rc, ply);
}

int main(void) {
  FILE *f = fopen(wgt_wg(), "rb");
  wg_grid_options g;
  wg_mesh *m = NULL, *r = NULL;
  char text[512];
  int rc;
  if (!f) {
    wgt_skip("%s not built", wgt_wg());
    return wgt_summary();
  }
  fclose(f);
  if (wgt_wg_quick("deform")) return wgt_summary();
  memset(&g, 0, sizeof g);
  g.nu = g.nv = 7;
  g.u0 = g.v0 = -0.5;
  g.u1 = g.v1 = 0.5;
  CHECK_STATUS(wg_mesh_grid(sphere, NULL, &g, &m, NULL), WG_OK);
  if (!m) return wgt_summary();
  CHECK_STATUS(wg_mesh_write_obj_file(m, "build/test_isometry_wg.obj", NULL),
               WG_OK);
  /* three handles: two corners where they are, one corner lifted */
  snprintf(text, sizeof text, "# i x y z\n0 %.17g %.17g %.17g\n6 %.17g %.17g %.17g\n48 %.17g %.17g %.17g\n",
           m->positions[0], m->positions[1], m->positions[2],
           m->positions[18], m->positions[19], m->positions[20],
           m->positions[144], m->positions[145], m->positions[146] + 0.02);
  write_text("build/test_isometry_wg.h", text);
  rc = run_wg("deform build/test_isometry_wg.obj --handles "
              "build/test_isometry_wg.h -o build/test_isometry_wg_out.obj "
              "--json");
  CHECKF(rc == 0, "exit %d: %s", rc, err_buf);
  CHECK(count_lines(out_buf) == 1);
  CHECK(json_num(out_buf, "iterations") >= 1);
  CHECK(json_num(out_buf, "cost") >= 0.0);
  CHECK(json_num(out_buf, "diag_rel_max") >= 0.0 &&
        json_num(out_buf, "diag_rel_max") < 1e-2);
  CHECK(json_num(out_buf, "diag_rel_mean") >= 0.0 &&
        json_num(out_buf, "diag_rel_mean") <= json_num(out_buf, "diag_rel_max"));
  CHECK(json_num(out_buf, "angle_max_deg") >= 0.0);
  CHECK(json_num(out_buf, "seconds") >= 0.0);
  CHECK_STATUS(wg_mesh_read_file("build/test_isometry_wg_out.obj", NULL, &r,
                                 NULL),
               WG_OK);
  if (r) {
    wg_isometry_error e;
    CHECK(r->num_vertices == 49 && r->num_faces == 36);
    CHECK_STATUS(wg_isometry_measure(m, r->positions, NULL, &e, NULL), WG_OK);
    CHECK_NEAR(e.diag_rel_max, json_num(out_buf, "diag_rel_max"), 1e-9);
    CHECK(fabs(r->positions[146] - m->positions[146]) > 0.005);
    wg_mesh_free(r);
  }
  {
    /* edge residuals and soft-handle weight reach the solve: edges keep
     * their lengths better than with Jiang's constraints alone */
    double edge0 = json_num(out_buf, "edge_rel_max"), edge1;
    rc = run_wg("deform build/test_isometry_wg.obj --handles "
                "build/test_isometry_wg.h -o build/test_isometry_wg_out.obj "
                "--edges 1 --rounds 4 --weight 0.5 --json");
    edge1 = json_num(out_buf, "edge_rel_max");
    CHECKF(rc == 0 && edge1 >= 0.0 && edge1 < 0.5 * edge0,
           "exit %d, edge_rel_max %g with edges, %g without", rc, edge1,
           edge0);
    CHECK(json_num(out_buf, "rounds") == 4);
    CHECK(json_num(out_buf, "arc_length") == 0);
    /* --arc: one more solve, on the arc lengths */
    rc = run_wg("deform build/test_isometry_wg.obj --handles "
                "build/test_isometry_wg.h -o build/test_isometry_wg_out.obj "
                "--edges 1 --rounds 4 --weight 0.5 --arc --json");
    CHECKF(rc == 0 && json_num(out_buf, "rounds") == 5 &&
               json_num(out_buf, "arc_length") == 1 &&
               json_num(out_buf, "diag_rel_max") >= 0.0 &&
               json_num(out_buf, "diag_rel_max") < 1e-2,
           "exit %d: %s", rc, out_buf);
    rc = run_wg("deform build/test_isometry_wg.obj --handles "
                "build/test_isometry_wg.h -o build/test_isometry_wg_out.obj "
                "--arc");
    CHECK(rc == 0 && strstr(out_buf, "with the arc solve"));
  }
  rc = run_wg("deform build/test_isometry_wg.obj --handles "
              "build/test_isometry_wg.h -o build/test_isometry_wg_out.obj "
              "--fairness 0.05 --rounds 1");
  CHECK(rc == 0 && strstr(out_buf, "diag_rel_max") &&
        strstr(out_buf, "angle_max_deg"));
  CHECK(strstr(out_buf, "converged      yes") != NULL);
  /* handles that ask for a stretch: no bending reaches them; the result is
     written, with one warning line and exit 1 */
  snprintf(text, sizeof text, "0 %.17g %.17g %.17g\n48 %.17g %.17g %.17g\n",
           1.3 * m->positions[0], 1.3 * m->positions[1], m->positions[2],
           1.3 * m->positions[144], 1.3 * m->positions[145],
           m->positions[146]);
  write_text("build/test_isometry_wg_stretch.h", text);
  remove("build/test_isometry_wg_stretch.obj");
  rc = run_wg("deform build/test_isometry_wg.obj --handles "
              "build/test_isometry_wg_stretch.h -o "
              "build/test_isometry_wg_stretch.obj --json");
  CHECKF(rc == 1 && count_lines(err_buf) == 1 &&
             strstr(err_buf, "warning") && strstr(err_buf, "tolerance 0.01"),
         "exit %d: %s", rc, err_buf);
  CHECK(strstr(out_buf, "\"converged\": false") != NULL &&
        json_num(out_buf, "diag_rel_max") > 1e-2);
  {
    FILE *w = fopen("build/test_isometry_wg_stretch.obj", "rb");
    CHECK(w != NULL);
    if (w) fclose(w);
  }
  test_output_formats();
  /* bad handle files: exit 2, one line naming the file and the line */
  write_text("build/test_isometry_wg.h", "0 0 0 0\n1 2 3\n");
  rc = run_wg("deform build/test_isometry_wg.obj --handles "
              "build/test_isometry_wg.h -o build/test_isometry_wg_out.obj");
  CHECK(rc == 2 && count_lines(err_buf) == 1 &&
        strstr(err_buf, "build/test_isometry_wg.h:2:"));
  write_text("build/test_isometry_wg.h", "0 0 0 0\n\n49 0 0 0\n");
  rc = run_wg("deform build/test_isometry_wg.obj --handles "
              "build/test_isometry_wg.h -o build/test_isometry_wg_out.obj");
  CHECK(rc == 2 && count_lines(err_buf) == 1 &&
        strstr(err_buf, "build/test_isometry_wg.h:3:") &&
        strstr(err_buf, "out of range"));
  write_text("build/test_isometry_wg.h", "# nothing\n");
  rc = run_wg("deform build/test_isometry_wg.obj --handles "
              "build/test_isometry_wg.h -o build/test_isometry_wg_out.obj");
  CHECK(rc == 2 && count_lines(err_buf) == 1 &&
        strstr(err_buf, "build/test_isometry_wg.h"));
  rc = run_wg("deform build/test_isometry_wg.obj --handles "
              "build/no_such_handles.txt -o build/test_isometry_wg_out.obj");
  CHECK(rc == 2 && count_lines(err_buf) == 1 &&
        strstr(err_buf, "build/no_such_handles.txt"));
  /* bad arguments */
  CHECK(run_wg("deform build/test_isometry_wg.obj -o x.obj") == 2);
  CHECK(run_wg("deform --handles build/test_isometry_wg.h -o x.obj") == 2);
  CHECK(run_wg("deform build/test_isometry_wg.obj --handles h.txt") == 2);
  CHECK(run_wg("deform build/test_isometry_wg.obj --handles h.txt -o x.obj "
               "--fairness -1") == 2);
  CHECK(run_wg("deform build/test_isometry_wg.obj --handles h.txt -o x.obj "
               "--bogus") == 2 && count_lines(err_buf) == 1);
  CHECK(run_wg("deform build/test_isometry_wg.obj --handles h.txt -o x.obj "
               "--edges -1") == 2 && strstr(err_buf, "--edges"));
  CHECK(run_wg("deform build/test_isometry_wg.obj --handles h.txt -o x.obj "
               "--edges nan") == 2);
  CHECK(run_wg("deform build/test_isometry_wg.obj --handles h.txt -o x.obj "
               "--weight 0") == 2 && strstr(err_buf, "--weight"));
  CHECK(run_wg("deform build/test_isometry_wg.obj --handles h.txt -o x.obj "
               "--weight") == 2);
  /* handles by position: --near with points 1e-3 off the same three
   * vertices gives the --handles result exactly */
  {
    char a[65536], b2[65536];
    snprintf(text, sizeof text,
             "# x y z tx ty tz\n%.17g %.17g %.17g %.17g %.17g %.17g\n\n"
             "%.17g %.17g %.17g %.17g %.17g %.17g\n"
             "%.17g %.17g %.17g %.17g %.17g %.17g  # lifted\n",
             m->positions[0] + 1e-3, m->positions[1], m->positions[2],
             m->positions[0], m->positions[1], m->positions[2],
             m->positions[18], m->positions[19] - 1e-3, m->positions[20],
             m->positions[18], m->positions[19], m->positions[20],
             m->positions[144], m->positions[145], m->positions[146] + 1e-3,
             m->positions[144], m->positions[145], m->positions[146] + 0.02);
    write_text("build/test_isometry_wg.near", text);
    snprintf(text, sizeof text, "0 %.17g %.17g %.17g\n6 %.17g %.17g %.17g\n"
             "48 %.17g %.17g %.17g\n", m->positions[0], m->positions[1],
             m->positions[2], m->positions[18], m->positions[19],
             m->positions[20], m->positions[144], m->positions[145],
             m->positions[146] + 0.02);
    write_text("build/test_isometry_wg.h", text);
    rc = run_wg("deform build/test_isometry_wg.obj --handles "
                "build/test_isometry_wg.h -o build/test_isometry_wg_out.obj");
    wgt_slurp("build/test_isometry_wg_out.obj", a, sizeof a);
    rc += run_wg("deform build/test_isometry_wg.obj --near "
                 "build/test_isometry_wg.near -o build/test_isometry_wg_out.obj");
    wgt_slurp("build/test_isometry_wg_out.obj", b2, sizeof b2);
    CHECKF(rc == 0 && a[0] && strcmp(a, b2) == 0, "--near: exit %d %s", rc,
           err_buf);
    /* --pin-boundary: the centre lifted, every boundary vertex held */
    snprintf(text, sizeof text, "24 %.17g %.17g %.17g\n", m->positions[72],
             m->positions[73], m->positions[74] + 0.01);
    write_text("build/test_isometry_wg.h", text);
    rc = run_wg("deform build/test_isometry_wg.obj --handles "
                "build/test_isometry_wg.h --pin-boundary -o "
                "build/test_isometry_wg_out.obj");
    r = NULL;
    if (rc <= 1)
      CHECK_STATUS(wg_mesh_read_file("build/test_isometry_wg_out.obj", NULL,
                                     &r, NULL), WG_OK);
    if (r) {
      int v, k, held = 1, nb = 0;
      for (v = 0; v < 49; v++)
        if (wg_mesh_vertex_is_boundary(m, v)) {
          nb++;
          for (k = 0; k < 3; k++)
            held &= r->positions[3 * v + k] == m->positions[3 * v + k];
        }
      /* a soft handle against a held rim: the centre goes part of the way */
      CHECKF(held && nb == 24 && r->positions[74] - m->positions[74] > 0.001 &&
                 r->positions[74] - m->positions[74] < 0.01,
             "boundary held %d (%d vertices), centre moved %.3g", held, nb,
             r->positions[74] - m->positions[74]);
      wg_mesh_free(r);
    }
    write_text("build/test_isometry_wg.near", "0 0 0 1 1\n");
    rc = run_wg("deform build/test_isometry_wg.obj --near "
                "build/test_isometry_wg.near -o x.obj");
    CHECK(rc == 2 && count_lines(err_buf) == 1 &&
          strstr(err_buf, "test_isometry_wg.near:1") && strstr(err_buf, "six"));
    CHECK(run_wg("deform build/test_isometry_wg.obj --near build/none.near "
                 "-o x.obj") == 2 && strstr(err_buf, "none.near"));
    remove("build/test_isometry_wg.near");
  }
  CHECK(run_wg("deform --help") == 0 && strstr(out_buf, "usage: wg deform"));
  remove("build/test_isometry_wg.obj");
  remove("build/test_isometry_wg_out.obj");
  remove("build/test_isometry_wg.h");
  wg_mesh_free(m);
  return wgt_summary();
}
