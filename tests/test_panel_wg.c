/* Tests of `wg panel` (build/wg, built before the tests run; the tests run
 * from the repository root): the Table-1 row, JSON keys, output files,
 * exit status 2 with one line on stderr for bad arguments and input. */
#include "wgtest.h"

static char out_buf[16384], err_buf[2048];

/* Run build/wg with args; returns the exit status, fills out_buf/err_buf. */
static int run_wg(const char *args) {
  return wgt_run_wg("test_panel_wg", args, out_buf, sizeof out_buf, err_buf,
                    sizeof err_buf);
}

static int count_lines(const char *s) {
  int n = 0;
  for (; *s; s++) n += *s == '\n';
  return n;
}

/* Number after "key": (first occurrence); NaN when absent. */
static double json_num(const char *json, const char *key) {
  char pat[128];
  const char *p;
  snprintf(pat, sizeof pat, "\"%s\":", key);
  p = strstr(json, pat);
  if (!p) return strtod("nan", NULL);
  return strtod(p + strlen(pat), NULL);
}

static void enneper(double u, double v, void *user, double o[3]) {
  (void)user;
  o[0] = 3 * (u - u * u * u / 3 + u * v * v);
  o[1] = 3 * (v - v * v * v / 3 + v * u * u);
  o[2] = 3 * (u * u - v * v);
}

static int file_exists(const char *path) {
  FILE *f = fopen(path, "rb");
  if (f) fclose(f);
  return f != NULL;
}

/* The fabrication files alone rebuild every panel's corners: read
 * molds.csv, panels.csv and footprints.csv, lift each footprint corner
 * (x, y) onto its mold, place it at t + R (x, y, m(x, y)), and compare with
 * the mesh vertex it stands for. Returns the largest distance (-1 when a
 * file is missing or malformed). */
static double rebuild_corners(const char *dir, const wg_mesh *m, int *count) {
  static double coef[64][7], rt[64][12];
  static int mold_of[64];
  char path[512], line[1024];
  FILE *f;
  double worst = 0.0;
  int n = 0, k;
  *count = 0;
  snprintf(path, sizeof path, "%s/molds.csv", dir);
  f = fopen(path, "r");
  if (!f || !fgets(line, sizeof line, f) || strcmp(line, "mold,shape,panels,c_xx,c_xy,"
                                                   "c_yy,c_xxx,c_xxy,c_xyy,c_yyy\n")) {
    if (f) fclose(f);
    return -1;
  }
  while (fgets(line, sizeof line, f)) {
    int j, cnt;
    char shape[16];
    double *c;
    if (sscanf(line, "%d,%15[a-z],%d", &j, shape, &cnt) != 3 || j < 0 || j >= 64) break;
    c = coef[j];
    if (sscanf(strchr(strchr(strchr(line, ',') + 1, ',') + 1, ',') + 1,
               "%lf,%lf,%lf,%lf,%lf,%lf,%lf", c, c + 1, c + 2, c + 3, c + 4, c + 5,
               c + 6) != 7)
      break;
  }
  fclose(f);
  snprintf(path, sizeof path, "%s/panels.csv", dir);
  f = fopen(path, "r");
  if (!f || !fgets(line, sizeof line, f)) {
    if (f) fclose(f);
    return -1;
  }
  while (fgets(line, sizeof line, f)) {
    int p, j;
    double *q;
    if (sscanf(line, "%d,%d,", &p, &j) != 2 || p < 0 || p >= 64) break;
    mold_of[p] = j;
    q = rt[p];
    if (sscanf(strchr(strchr(line, ',') + 1, ',') + 1,
               "%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf,%lf", q, q + 1, q + 2,
               q + 3, q + 4, q + 5, q + 6, q + 7, q + 8, q + 9, q + 10, q + 11) != 12)
      break;
  }
  fclose(f);
  snprintf(path, sizeof path, "%s/footprints.csv", dir);
  f = fopen(path, "r");
  if (!f || !fgets(line, sizeof line, f) || strcmp(line, "panel,corner,vertex,x,y\n")) {
    if (f) fclose(f);
    return -1;
  }
  while (fgets(line, sizeof line, f)) {
    int p, c, v;
    double x, y, z, X[3], d = 0.0, *cf, *q;
    if (sscanf(line, "%d,%d,%d,%lf,%lf", &p, &c, &v, &x, &y) != 5 || p < 0 || p >= 64 ||
        v < 0 || v >= m->num_vertices)
      break;
    cf = coef[mold_of[p]];
    q = rt[p];
    z = cf[0] * x * x + cf[1] * x * y + cf[2] * y * y + cf[3] * x * x * x +
        cf[4] * x * x * y + cf[5] * x * y * y + cf[6] * y * y * y;
    for (k = 0; k < 3; k++) {
      X[k] = q[9 + k] + q[3 * k] * x + q[3 * k + 1] * y + q[3 * k + 2] * z;
      d += (X[k] - m->positions[3 * v + k]) * (X[k] - m->positions[3 * v + k]);
    }
    worst = sqrt(d) > worst ? sqrt(d) : worst;
    n++;
  }
  fclose(f);
  *count = n;
  return worst;
}

int main(void) {
  FILE *f = fopen(wgt_wg(), "rb");
  wg_grid_options g;
  wg_mesh *m = NULL;
  const char *mesh = "build/test_panel_wg_mesh.obj";
  const char *dir = "build/test_panel_wg_out";
  char args[512], buf[16384];
  const char *bad[] = {"panel", "panel --molds", "panel MESH --molds 0",
                       "panel MESH --molds x", "panel MESH --molds 31",
                       "panel MESH --shape plane", "panel MESH --frob",
                       "panel MESH MESH", "panel build/no_such_mesh.obj",
                       "panel MESH --out"};
  int i, rc, molds, panels;
  double gm, gx, km, kx;
  if (!f) {
    wgt_skip("%s not built", wgt_wg());
    return wgt_summary();
  }
  fclose(f);
  if (wgt_wg_quick("panel")) return wgt_summary();
  memset(&g, 0, sizeof g);
  g.nu = 7;
  g.nv = 6;
  g.u0 = g.v0 = -1;
  g.u1 = g.v1 = 1;
  CHECK_STATUS(wg_mesh_grid(enneper, NULL, &g, &m, NULL), WG_OK);
  if (!m) return wgt_summary();
  CHECK_STATUS(wg_mesh_write_obj_file(m, mesh, NULL), WG_OK);
  wg_mesh_free(m);

  /* text: header, the row, the baseline row */
  snprintf(args, sizeof args, "panel %s --shape paraboloid", mesh);
  CHECKF(run_wg(args) == 0, "%s", err_buf); /* converges (cost test) */
  CHECK(err_buf[0] == '\0');
  CHECK(count_lines(out_buf) == 3);
  CHECK(strncmp(out_buf,
                "molds panels gap_median gap_max kink_median_deg "
                "kink_max_deg\n",
                60) == 0);
  CHECK(sscanf(strchr(out_buf, '\n') + 1, "%d %d %lf %lf %lf %lf", &molds,
               &panels, &gm, &gx, &km, &kx) == 6);
  CHECK(molds == 6 && panels == 30); /* ceil(sqrt(30)) = 6 */
  CHECK(gm >= 0 && gm <= gx && km >= 0 && km <= kx && kx < 90);
  snprintf(args, sizeof args, "panel %s --shape paraboloid --json", mesh);
  CHECK(run_wg(args) == 0 &&
        strstr(out_buf, "\"converged\": true, \"stop_reason\": ") != NULL);
  /* a joint fit cut by its cap (3 iterations): exit 1, one warning line,
     the result printed all the same */
  snprintf(args, sizeof args, "panel %s --iterations 3 --json", mesh);
  rc = run_wg(args);
  CHECKF(rc == 1, "exit %d", rc);
  CHECK(count_lines(err_buf) == 1 && strstr(err_buf, "warning") &&
        strstr(err_buf, "did not converge") &&
        strstr(err_buf, "max_iterations"));
  CHECK(strstr(out_buf, "\"converged\": false, \"stop_reason\": "
                        "\"max_iterations\"") != NULL);
  CHECK(out_buf[0] == '{' && count_lines(out_buf) == 1);

  /* JSON with the contract's keys, and the output files */
  snprintf(args, sizeof args, "panel %s --molds 4 --json --out %s", mesh,
           dir);
  rc = run_wg(args);
  /* 4 cubic molds: the joint fit stops on its plateau test (a cost test)
     before its cap (it used to reach the former cap of 100) */
  CHECKF(rc == 0, "exit %d: %s", rc, err_buf);
  CHECK(err_buf[0] == '\0');
  CHECK(strstr(out_buf, "\"converged\": true, \"stop_reason\": "
                        "\"cost\"") != NULL);
  CHECK(out_buf[0] == '{' && count_lines(out_buf) == 1);
  CHECK(json_num(out_buf, "panels") == 30 && json_num(out_buf, "molds") == 4);
  CHECK(json_num(out_buf, "gap_median") >= 0);
  CHECK(json_num(out_buf, "gap_max") >= json_num(out_buf, "gap_median"));
  CHECK(json_num(out_buf, "kink_median_deg") >= 0);
  CHECK(json_num(out_buf, "kink_max_deg") >= 0);
  CHECK(json_num(out_buf, "seam_samples") > 200);
  {
    const char *b = strstr(out_buf, "\"baseline\": {");
    CHECK(b != NULL);
    if (b) {
      CHECK(json_num(b, "molds") == 30 && json_num(b, "panels") == 30);
      CHECK(json_num(b, "gap_median") >= 0 && json_num(b, "kink_max_deg") >= 0);
      CHECK(json_num(b, "seam_samples") == json_num(out_buf, "seam_samples"));
    }
  }
  snprintf(buf, sizeof buf, "%s/report.json", dir);
  {
    char rep[16384];
    wgt_slurp(buf, rep, sizeof rep);
    CHECK(strcmp(rep, out_buf) == 0);
  }
  snprintf(buf, sizeof buf, "%s/labels.csv", dir);
  {
    char lab[4096];
    wgt_slurp(buf, lab, sizeof lab);
    CHECK(strncmp(lab, "panel,mold\n", 11) == 0 && count_lines(lab) == 31);
  }
  snprintf(buf, sizeof buf, "%s/panels.ply", dir);
  {
    /* panels.ply: each panel its own corners (at the mesh's corners), the
       vertex and face colours those of its mold in labels.csv */
    wg_mesh *ply = NULL, *ref = NULL;
    static char txt[65536], lab[4096];
    int label[30], fc, k, ok = 1, nl = 0;
    const char *q;
    char path2[512];
    snprintf(path2, sizeof path2, "%s/labels.csv", dir);
    wgt_slurp(path2, lab, sizeof lab);
    for (q = strchr(lab, '\n'); q && nl < 30; q = strchr(q + 1, '\n')) {
      int pp, ll;
      if (sscanf(q + 1, "%d,%d", &pp, &ll) == 2 && pp == nl) label[nl++] = ll;
    }
    wgt_slurp(buf, txt, sizeof txt);
    CHECK_STATUS(wg_mesh_read_file(buf, NULL, &ply, NULL), WG_OK);
    CHECK_STATUS(wg_mesh_read_file(mesh, NULL, &ref, NULL), WG_OK);
    q = strstr(txt, "end_header\n");
    ok = nl == 30 && ply && ref && q && ply->num_faces == 30 &&
         ply->num_vertices == ref->face_offsets[30];
    if (q) q += 11;
    for (fc = 0; ok && fc < 30; fc++) {
      unsigned char c[3];
      wg_palette_color(label[fc], c);
      for (k = ref->face_offsets[fc]; ok && k < ref->face_offsets[fc + 1]; k++) {
        const double *a = ply->positions + 3 * ply->face_vertices[k];
        const double *b3 = ref->positions + 3 * ref->face_vertices[k];
        double x, y, z;
        int rr, gg, bb;
        ok = a[0] == b3[0] && a[1] == b3[1] && a[2] == b3[2] &&
             sscanf(q, "%lf %lf %lf %d %d %d", &x, &y, &z, &rr, &gg, &bb) == 6 &&
             rr == c[0] && gg == c[1] && bb == c[2];
        q = strchr(q, '\n');
        ok = ok && q++ != NULL;
      }
    }
    CHECKF(ok, "panels.ply: %d faces, %d vertices, face %d", ply ? ply->num_faces : -1,
           ply ? ply->num_vertices : -1, fc);
    wg_mesh_free(ply);
    wg_mesh_free(ref);
  }
  snprintf(buf, sizeof buf, "%s/gaps.svg", dir);
  CHECK(file_exists(buf));
  snprintf(buf, sizeof buf, "%s/kinks.svg", dir);
  CHECK(file_exists(buf));
  {
    /* the pictures: PNG files of the documented sizes (their pixels are
       checked in test_picture and test_picture_wg) */
    static const char *const png[5] = {"panels.png", "zebra.png", "gaps.png",
                                       "kinks.png", "lm.png"};
    static const long wh[5][2] = {{1200, 900}, {1600, 640}, {800, 500}, {800, 500},
                                  {800, 500}};
    for (i = 0; i < 5; i++) {
      unsigned char head[24];
      FILE *pf;
      size_t got = 0;
      long w = 0, h = 0;
      snprintf(buf, sizeof buf, "%s/%s", dir, png[i]);
      pf = fopen(buf, "rb");
      if (pf) {
        got = fread(head, 1, sizeof head, pf);
        fclose(pf);
      }
      if (got == sizeof head) {
        w = ((long)head[16] << 24) | (head[17] << 16) | (head[18] << 8) | head[19];
        h = ((long)head[20] << 24) | (head[21] << 16) | (head[22] << 8) | head[23];
      }
      CHECKF(got == sizeof head && memcmp(head, "\x89PNG\r\n\x1a\n", 8) == 0 &&
                 memcmp(head + 12, "IHDR", 4) == 0 && w == wh[i][0] && h == wh[i][1],
             "%s: %zu bytes read, %ld x %ld", buf, got, w, h);
    }
  }
  {
    /* fabrication files: every corner rebuilt from the CSV files alone
       lies within ref_max of the mesh (ref_max covers the corners as well
       as the reference samples; when it covered the samples only, the
       corners lay up to 1.19 x it away). The 1e-9 is the rebuild's own
       rounding (the files hold %.17g; the report is computed on the mesh
       over its mean edge), far below a real miss */
    wg_mesh *ref = NULL;
    int corners = 0;
    double worst = -1, ref_max = json_num(out_buf, "ref_max");
    CHECK_STATUS(wg_mesh_read_file(mesh, NULL, &ref, NULL), WG_OK);
    if (ref) worst = rebuild_corners(dir, ref, &corners);
    CHECKF(worst >= 0 && corners == 120,
           "corners rebuilt from the CSV files: %d of 120, largest distance %g "
           "(ref_max %g)", corners, worst, ref_max);
    CHECK_NAMED(worst >= 0 && worst <= ref_max * (1 + 1e-9), "fab_corners_within_ref_max",
                "largest corner distance %.3g = %.2f x ref_max %.3g", worst,
                worst / ref_max, ref_max);
    wg_mesh_free(ref);
  }
  snprintf(buf, sizeof buf, "%s/panels.obj", dir);
  {
    wg_mesh *obj = NULL;
    CHECK_STATUS(wg_mesh_read_file(buf, NULL, &obj, NULL), WG_OK);
    if (obj) CHECK(obj->num_faces == 30 * 16 && obj->num_vertices == 30 * 25);
    wg_mesh_free(obj);
  }

  /* --help, and bad arguments: status 2, one line on stderr */
  CHECK(run_wg("panel --help") == 0 && strstr(out_buf, "usage: wg panel"));
  for (i = 0; i < (int)(sizeof bad / sizeof bad[0]); i++) {
    char a[512], *p;
    snprintf(a, sizeof a, "%s", bad[i]);
    while ((p = strstr(a, "MESH")) != NULL) {
      char tail[512];
      snprintf(tail, sizeof tail, "%s", p + 4);
      snprintf(p, sizeof a - (size_t)(p - a), "%s%s", mesh, tail);
    }
    rc = run_wg(a);
    CHECKF(rc == 2 && count_lines(err_buf) == 1 && out_buf[0] == '\0',
           "'wg %s': exit %d, stderr '%s'", a, rc, err_buf);
  }
  CHECK(run_wg("demo --bogus") == 2 && count_lines(err_buf) == 1);
  /* output directories: made before the fit by the system call (no shell),
     any name, any depth; a long name is never truncated */
  {
    char deep[1400], path2[1500], big[1600];
    int k;
    snprintf(deep, sizeof deep, "build/test_panel_wg_deep");
    for (k = 0; k < 11; k++)
      strcat(deep, "/dddddddddddddddddddddddddddddddddddddddddddddddddddddddddd"
                   "dddddddddddddddddddddddddddddddddddddddddd");
    snprintf(big, sizeof big, "panel %s --molds 6 --shape paraboloid --out %s", mesh,
             deep);
    CHECK(strlen(deep) > 1090 && strlen(big) < sizeof big - 1);
    {
      rc = run_wg(big);
      snprintf(path2, sizeof path2, "%s/panels.ply", deep);
      CHECK(rc == 0 && file_exists(path2));
      snprintf(path2, sizeof path2, "%s/zebra.png", deep);
      CHECKF(file_exists(path2), "deep --out (%zu characters): exit %d, %s",
             strlen(deep), rc, err_buf);
    }
    snprintf(args, sizeof args, "panel %s --molds 6 --shape paraboloid --out "
             "\"build/test_panel_wg it's\"", mesh);
    rc = run_wg(args);
    CHECKF(rc == 0 && file_exists("build/test_panel_wg it's/labels.csv"),
           "--out with a quote: exit %d, %s", rc, err_buf);
    snprintf(args, sizeof args, "panel %s --out %s/report.json/sub", mesh, dir);
    rc = run_wg(args);
    CHECKF(rc == 2 && count_lines(err_buf) == 1 && strstr(err_buf, "Not a directory") &&
               out_buf[0] == '\0',
           "--out under a file: exit %d, '%s'", rc, err_buf);
    rc = run_wg("panel build/no_such_mesh.obj --out build/test_panel_wg_never");
    CHECK(rc == 2 && !file_exists("build/test_panel_wg_never"));
  }
  /* inputs that make a paneling meaningless: reported, exit 1 (the
     result is still written) */
  {
    FILE *w = fopen("build/test_panel_wg_unwelded.obj", "w");
    if (w) {
      fputs("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 1 0 0\nv 2 0 0\n"
            "v 2 1 0.1\nv 1 1 0\nf 1 2 3 4\nf 5 6 7 8\n", w);
      fclose(w);
    }
    rc = run_wg("panel build/test_panel_wg_unwelded.obj");
    CHECKF(rc == 1 && strstr(err_buf, "no two faces share an edge") &&
               strstr(out_buf, "molds panels"),
           "unwelded: exit %d, '%s'", rc, err_buf);
    w = fopen("build/test_panel_wg_bowtie.obj", "w");
    if (w) {
      fputs("v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\n"
            "f 1 2 5 4\nf 2 6 3 5\n", w);
      fclose(w);
    }
    rc = run_wg("panel build/test_panel_wg_bowtie.obj");
    CHECKF(rc == 1 && strstr(err_buf, "folds"), "bow-tie: exit %d, '%s'", rc,
           err_buf);
    /* a crease (two planes at 40 deg to the horizontal meeting along
       x = 0) clad from one mold: the fit converges to panels flipped over
       at the crease (largest kink 175 deg), which used to exit 0 */
    w = fopen("build/test_panel_wg_crease.obj", "w");
    if (w) {
      int a, b;
      double slope = tan(40 * atan(1.0) / 45);
      for (b = 0; b < 5; b++)
        for (a = 0; a < 7; a++)
          fprintf(w, "v %d %d %.17g\n", a - 3, b, fabs(a - 3.0) * slope);
      for (b = 0; b < 4; b++)
        for (a = 0; a < 6; a++)
          fprintf(w, "f %d %d %d %d\n", 7 * b + a + 1, 7 * b + a + 2,
                  7 * b + a + 9, 7 * b + a + 8);
      fclose(w);
    }
    rc = run_wg("panel build/test_panel_wg_crease.obj --molds 1 --no-baseline --json");
    CHECKF(rc == 1 && strstr(err_buf, "far outside the fit's tolerances") &&
               json_num(out_buf, "kink_max_deg") > 100 * 0.1145 &&
               strstr(out_buf, "\"converged\": true"),
           "crease: exit %d, '%s'", rc, err_buf);
  }
  /* the fit's controls from the command line */
  snprintf(args, sizeof args, "panel %s --iterations 3 --no-baseline --seed 7 "
           "--tol-gap 0.01 --tol-kink 0.5 --json", mesh);
  rc = run_wg(args);
  CHECKF(rc == 1 && json_num(out_buf, "lm_iterations") == 3 &&
             strstr(out_buf, "\"baseline\": null") != NULL,
         "--iterations 3 --no-baseline: exit %d, %s", rc, out_buf);
  snprintf(args, sizeof args, "panel %s --tol-kink 90", mesh);
  CHECK(run_wg(args) == 2 && strstr(err_buf, "--tol-kink"));
  snprintf(args, sizeof args, "panel %s --tol-gap -1", mesh);
  CHECK(run_wg(args) == 2 && strstr(err_buf, "--tol-gap"));
  snprintf(args, sizeof args, "panel %s --iterations x", mesh);
  CHECK(run_wg(args) == 2 && strstr(err_buf, "--iterations"));
  snprintf(args, sizeof args, "panel %s --seed -2", mesh);
  CHECK(run_wg(args) == 2 && strstr(err_buf, "--seed"));
  snprintf(args, sizeof args, "panel %s --anderson 9", mesh);
  CHECK(run_wg(args) == 2 && strstr(err_buf, "--anderson"));
  snprintf(args, sizeof args, "panel %s --anderson 3 --no-baseline --json", mesh);
  rc = run_wg(args);
  CHECKF(rc <= 1 && json_num(out_buf, "lm_iterations") > 0,
         "--anderson 3: exit %d, %.200s", rc, out_buf);
  snprintf(args, sizeof args, "panel %s --linear-solver lu", mesh);
  CHECK(run_wg(args) == 2 && strstr(err_buf, "--linear-solver"));
  snprintf(args, sizeof args, "panel %s --linear-solver", mesh);
  CHECK(run_wg(args) == 2 && strstr(err_buf, "--linear-solver"));
  { /* 30 panels: auto is the exact steps; pcg is another path */
    double g_auto, g_chol, g_pcg;
    snprintf(args, sizeof args, "panel %s --no-baseline --json", mesh);
    run_wg(args);
    g_auto = json_num(out_buf, "gap_max");
    snprintf(args, sizeof args, "panel %s --linear-solver cholesky "
             "--no-baseline --json", mesh);
    run_wg(args);
    g_chol = json_num(out_buf, "gap_max");
    snprintf(args, sizeof args, "panel %s --linear-solver pcg --no-baseline "
             "--json", mesh);
    rc = run_wg(args);
    g_pcg = json_num(out_buf, "gap_max");
    CHECKF(g_auto == g_chol && g_auto > 0 && rc <= 1 && g_pcg > 0 &&
               g_pcg != g_chol && fabs(g_pcg - g_chol) < 0.2 * g_chol,
           "--linear-solver: gap_max auto %.17g, cholesky %.17g, pcg %.17g "
           "(exit %d)", g_auto, g_chol, g_pcg, rc);
  }
  /* --molds beyond the panels: said so, not "needs a positive integer" */
  snprintf(args, sizeof args, "panel %s --molds 1000000000", mesh);
  CHECKF(run_wg(args) == 2 && strstr(err_buf, "exceeds the 30 panels"), "%s", err_buf);
  snprintf(args, sizeof args, "panel %s --molds 99999999999", mesh);
  CHECKF(run_wg(args) == 2 && strstr(err_buf, "more than any mesh has panels"), "%s",
         err_buf);

  /* progress lines on stderr only when it is a terminal: the runs above
     had an empty stderr; under script(1) (a pseudo-terminal) they show */
  if (system("command -v script > /dev/null 2>&1") == 0) {
    static char tty[65536];
    snprintf(args, sizeof args,
             "script -qec '%s panel %s --iterations 5' /dev/null "
             "> build/test_panel_wg_tty.out 2>&1", wgt_wg(), mesh);
    rc = system(args);
    wgt_slurp("build/test_panel_wg_tty.out", tty, sizeof tty);
    CHECKF(strstr(tty, "wg panel: curvature of the faces") &&
               strstr(tty, "wg panel: setup, every panel alone, clustering") &&
               strstr(tty, "wg panel: joint fit 1, iteration 5") &&
               strstr(tty, "wg panel: baseline (one mold per panel), iteration 5") &&
               strstr(tty, "wg panel: fitted") && strstr(tty, "molds panels"),
           "under a terminal (exit %d): %.300s", rc, tty);
    remove("build/test_panel_wg_tty.out");
  } else {
    wgt_skip("script (util-linux) not found: progress lines on a terminal not "
             "checked");
  }

  /* the tolerance search: twice what the default count's paraboloids
     reached (gx, kx above) is met, by the count the JSON names */
  snprintf(args, sizeof args, "panel %s --shape paraboloid --gap-tol %.9g "
           "--kink-tol %.9g --json --out %s/search", mesh, 2 * gx, 2 * kx, dir);
  rc = run_wg(args);
  {
    const char *t = strstr(out_buf, "\"tolerance_search\": {");
    CHECKF(rc <= 1 && t && strstr(t, "\"met\": true") &&
               json_num(t, "molds") == json_num(out_buf, "molds") &&
               json_num(t, "gap") <= 2 * gx && json_num(t, "kink_deg") <= 2 * kx &&
               strstr(out_buf, "\"molds_curve\": [[") != NULL,
           "search: exit %d %s", rc, out_buf);
  }
  snprintf(buf, sizeof buf, "%s/search/molds_curve.svg", dir);
  CHECK(file_exists(buf));
  snprintf(buf, sizeof buf, "%s/search/report.html", dir);
  {
    static char html[1 << 20];
    wgt_slurp(buf, html, sizeof html);
    CHECK(strstr(html, "Fewest molds") && strstr(html, "id=\"molds_curve\""));
  }
  snprintf(args, sizeof args, "panel %s --gap-tol 1e-12 --kink-tol 1e-9 "
           "--iterations 5 --no-baseline", mesh);
  rc = run_wg(args);
  CHECKF(rc == 1 && strstr(err_buf, "no mold count up to 30") &&
             strstr(out_buf, "fewest molds: none up to 30"),
         "impossible search: exit %d %s", rc, err_buf);
  snprintf(args, sizeof args, "panel %s --gap-tol 0.1", mesh);
  CHECK(run_wg(args) == 2 && strstr(err_buf, "go together"));
  snprintf(args, sizeof args, "panel %s --molds 3 --gap-tol 0.1 --kink-tol 1", mesh);
  CHECK(run_wg(args) == 2 && strstr(err_buf, "exclude"));
  snprintf(args, sizeof args, "panel %s --percentile 50", mesh);
  CHECK(run_wg(args) == 2 && strstr(err_buf, "--percentile"));
  snprintf(args, sizeof args, "panel %s --gap-tol 0.1 --kink-tol 1 --percentile 0",
           mesh);
  CHECK(run_wg(args) == 2 && strstr(err_buf, "--percentile"));
  return wgt_summary();
}
