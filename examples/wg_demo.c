/* wg demo - the whole paneling pipeline on a built-in Weingarten surface.
 *
 *   wg demo [--out DIR]       (make demo runs: build/wg demo --out out)
 *
 * A piece of Enneper's minimal surface (H = 0, so k2 = -k1: a Weingarten
 * surface) about 30 m across, laid out in 32 x 30 = 960 quad panels of
 * about 1 m, clustered into ceil(sqrt(960)) = 31 molds, fitted with cubic
 * molds (gaps and kinks minimised), compared with one mold per panel.
 * Prints the Table-1 row of both and where the outputs went; the paper's
 * Table 1 (Fig. 6 a: 30 molds, 960 panels) is printed alongside. */

static void wgd_enneper(double u, double v, void *user, double out[3]) {
  double s = *(const double *)user;
  out[0] = s * (u - u * u * u / 3 + u * v * v);
  out[1] = s * (v - v * v * v / 3 + v * u * u);
  out[2] = s * (u * u - v * v);
}

static int wg_cmd_demo(int argc, char **argv) {
  const char *dir = "out";
  double scale = 7.5, t0, lo[3] = {1e300, 1e300, 1e300},
         hi[3] = {-1e300, -1e300, -1e300};
  wg_grid_desc g;
  wg_mesh *m = NULL;
  wg_panel_options o;
  wg_panel_result *r = NULL;
  wg_curvature *cv = NULL;
  wg_error e;
  wg_status s;
  int i, rc;
  char path[1100];
  for (i = 1; i < argc; i++) {
    if (wgc_is_help(argv[i])) {
      printf("usage: wg demo [--out DIR]\n"
             "  Panels a 30 m piece of Enneper's minimal surface (960 quads)\n"
             "  with ceil(sqrt(960)) = 31 cubic molds, prints the Table-1 row\n"
             "  (molds panels gap_median gap_max kink_median_deg kink_max_deg)\n"
             "  for the shared molds and for one mold per panel, and writes\n"
             "  DIR/surface.obj and the outputs of 'wg panel --out DIR'\n"
             "  (default DIR: out).\n");
      return 0;
    } else if (strcmp(argv[i], "--out") == 0) {
      if (i + 1 >= argc || !argv[i + 1][0])
        return wgc_usage("demo", "--out needs a directory");
      dir = argv[++i];
    } else {
      return wgc_usage("demo", "unknown argument '%s'", argv[i]);
    }
  }
  t0 = wgc_seconds();
  memset(&g, 0, sizeof g);
  g.nu = 33;
  g.nv = 31;
  g.u0 = g.v0 = -1.1;
  g.u1 = g.v1 = 1.1;
  s = wg_mesh_grid(wgd_enneper, &scale, &g, &m, &e);
  if (s != WG_OK) return wgc_fail("demo", s, &e);
  for (i = 0; i < m->num_vertices; i++) {
    int d;
    for (d = 0; d < 3; d++) {
      double x = m->positions[3 * i + d];
      if (x < lo[d]) lo[d] = x;
      if (x > hi[d]) hi[d] = x;
    }
  }
  printf("surface: Enneper's minimal surface (k1 = -k2), %.1f x %.1f x %.1f m,"
         " %d quad panels\n",
         hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], m->num_faces);
  memset(&o, 0, sizeof o); /* defaults: ceil(sqrt(N)) molds, cubic */
  s = wg_curvature_faces(m, NULL, &cv, &e); /* features: mean k1, k2 */
  if (s != WG_OK) {
    wg_mesh_free(m);
    return wgc_fail("demo", s, &e);
  }
  o.face_k1 = cv->mean_k1;
  o.face_k2 = cv->mean_k2;
  s = wg_panel_solve(m, &o, &r, &e);
  wg_curvature_free(cv);
  if (s != WG_OK) {
    wg_mesh_free(m);
    return wgc_fail("demo", s, &e);
  }
  printf("clustered into %d molds (feature spread rms %.3g 1/m), fitted in "
         "%d LM iterations\n\n",
         r->num_molds, r->cluster_spread_rms, r->lm_iterations);
  wgp_print_rows(r);
  printf("(first row: shared molds; second row: one mold per panel)\n");
  printf("paper, Table 1, Fig. 6(a): 30 960 0.0023 0.0544 0.549 12.954\n");
  printf("seam samples: %d; distance to the surface rms %.3g m\n\n",
         r->num_seam_samples, r->report.ref_rms);
  rc = wgp_write_outputs("demo", dir, m, r);
  if (!rc) {
    snprintf(path, sizeof path, "%s/surface.obj", dir);
    s = wg_mesh_write_obj_file(m, path, &e);
    if (s != WG_OK) rc = wgc_fail("demo", s, &e);
  }
  if (!rc)
    printf("outputs in %s/: surface.obj panels.ply (colour per mold) "
           "labels.csv report.json gaps.svg kinks.svg panels.obj\n"
           "(rerun on them: build/wg panel %s/surface.obj --out %s)\n",
           dir, dir, dir);
  printf("total %.1f s\n", wgc_seconds() - t0);
  wg_panel_result_free(r);
  wg_mesh_free(m);
  return rc;
}
