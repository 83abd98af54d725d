/* Tests of `wg weingarten` (build/wg; run from the repository root): the
 * design and --measure, exit codes, the JSON keys of the wg contract
 * (docs/guide.md), one-line errors, and the written mesh against the library
 * called directly. */
#include "wgtest.h"
#include "wgt_revolution.h"
#include "wgt_weingarten.h"

static char out_buf[16384], err_buf[2048];

static int run_wg(const char *args) {
  return wgt_run_wg("test_weingarten_wg", args, out_buf, sizeof out_buf,
                    err_buf, sizeof err_buf);
}

static double json_num(const char *json, const char *key) {
  char pat[128];
  const char *p;
  snprintf(pat, sizeof pat, "\"%s\":", key);
  p = strstr(json, pat);
  if (!p) return -99999.0;
  return strtod(p + strlen(pat), NULL);
}

static int has_key(const char *json, const char *key) {
  char pat[128];
  snprintf(pat, sizeof pat, "\"%s\":", key);
  return strstr(json, pat) != NULL;
}

int main(void) {
  static const char *design_keys[] = {
      "iterations", "seconds", "converged", "relation", "coefficients",
      "residual_before", "residual_after", "rho_before", "rho_after",
      "spread_before", "spread_after", "deviation_max", "deviation_rms",
      "curve"};
  static const char *measure_keys[] = {"rho", "width", "width_p90", "spread",
                                       "linear", "curve", "vertices_used"};
  FILE *f = fopen(wgt_wg(), "rb");
  wgt_rev g;
  wg_mesh *m = NULL, *r = NULL;
  wg_relation rel;
  wg_design_report rep;
  double *x;
  int rc, k, v;
  if (!f) {
    wgt_skip("%s not built", wgt_wg());
    return wgt_summary();
  }
  fclose(f);
  if (wgt_wg_quick("weingarten")) return wgt_summary();
  memset(&g, 0, sizeof g);
  g.rel.kind = WG_RELATION_CMC;
  g.rel.c = 0.3;
  g.r0 = 1;
  g.psi0 = 1.5707963267948966;
  g.s0 = -0.6;
  g.s1 = 0.6;
  g.u1 = 1.2;
  g.nu = g.ns = 17;
  if (!wgt_rev_profile(&g)) {
    CHECK(0);
    return wgt_summary();
  }
  m = wgt_rev_mesh(&g);
  wgt_rev_perturb(&g, m, 0.005, 0.002, 2, 7);
  CHECK_STATUS(wg_mesh_write_obj_file(m, "build/test_weingarten_wg.obj", NULL), WG_OK);
  /* measure */
  rc = run_wg("weingarten build/test_weingarten_wg.obj --measure --json");
  CHECKF(rc == 0, "measure exit %d: %s", rc, err_buf);
  for (k = 0; k < (int)(sizeof measure_keys / sizeof measure_keys[0]); k++)
    CHECKF(has_key(out_buf, measure_keys[k]), "measure: no key %s", measure_keys[k]);
  CHECK(json_num(out_buf, "vertices_used") == 13 * 13);
  CHECK(json_num(out_buf, "rho") > 0 && json_num(out_buf, "spread") > 0);
  /* design, --fixed-boundary, the value of cmc filled from the mesh */
  rc = run_wg("weingarten build/test_weingarten_wg.obj --relation cmc "
              "--fixed-boundary -o build/test_weingarten_wg_out.obj --json");
  CHECKF(rc == 0, "design exit %d: %s", rc, err_buf);
  for (k = 0; k < (int)(sizeof design_keys / sizeof design_keys[0]); k++)
    CHECKF(has_key(out_buf, design_keys[k]), "design: no key %s", design_keys[k]);
  CHECK(strstr(out_buf, "\"relation\": \"cmc:0.") != NULL);
  CHECK(strstr(out_buf, "\"converged\": true") != NULL);
  /* a CMC design whose first round converges: no fair retry */
  CHECK(strstr(out_buf, "\"retried\": false") != NULL &&
        json_num(out_buf, "fairness") == 0.1);
  CHECKF(json_num(out_buf, "residual_after") < 0.1 * json_num(out_buf, "residual_before"),
         "residual %g -> %g", json_num(out_buf, "residual_before"),
         json_num(out_buf, "residual_after"));
  /* the written mesh is the library's own design (same relation, same
   * options), to the 17 digits of the OBJ */
  CHECK_STATUS(wg_mesh_read_file("build/test_weingarten_wg_out.obj", NULL, &r, NULL), WG_OK);
  {
    const char *p = strstr(out_buf, "\"relation\": \"cmc:");
    wg_design_options o;
    double worst = 0;
    memset(&rel, 0, sizeof rel);
    rel.kind = WG_RELATION_CMC;
    rel.c = p ? strtod(p + strlen("\"relation\": \"cmc:"), NULL) : 0;
    memset(&o, 0, sizeof o);
    o.fixed_rings = 1;
    x = (double *)malloc(sizeof(double) * 3 * (size_t)m->num_vertices);
    CHECK_STATUS(wg_weingarten_design(m, &rel, NULL, 0, &o, x, &rep, NULL), WG_OK);
    for (v = 0; r && v < 3 * m->num_vertices; v++)
      if (fabs(x[v] - r->positions[v]) > worst) worst = fabs(x[v] - r->positions[v]);
    CHECKF(r && worst < 1e-12, "written mesh differs from the library's by %.3g", worst);
    CHECK_NEAR(json_num(out_buf, "deviation_max"), rep.deviation_max, 1e-12);
    free(x);
  }
  /* human-readable output */
  rc = run_wg("weingarten build/test_weingarten_wg.obj --relation linear:2,1,1 "
              "-o build/test_weingarten_wg_out.obj");
  CHECK(strstr(out_buf, "relation        linear:2,1,1") != NULL);
  CHECK(rc == 0 || (rc == 1 && strstr(err_buf, "warning") != NULL));
  /* --max-deviation too small: exit 1 with a warning, mesh written */
  remove("build/test_weingarten_wg_out.obj");
  rc = run_wg("weingarten build/test_weingarten_wg.obj --relation cmc:0.3 "
              "--max-deviation 1e-9 -o build/test_weingarten_wg_out.obj");
  CHECK(rc == 1 && strstr(err_buf, "--max-deviation") != NULL);
  f = fopen("build/test_weingarten_wg_out.obj", "rb");
  CHECK(f != NULL);
  if (f) fclose(f);
  /* bad arguments: exit 2, one line */
  {
    static const char *bad[] = {
        "weingarten build/test_weingarten_wg.obj -o x.obj",
        "weingarten build/test_weingarten_wg.obj --relation cmc",
        "weingarten build/test_weingarten_wg.obj --relation sphere -o build/x.obj",
        "weingarten build/test_weingarten_wg.obj --relation hk -o build/x.obj",
        "weingarten build/test_weingarten_wg.obj --relation cmc --fairness 0 -o build/x.obj",
        "weingarten build/test_weingarten_wg.obj --relation cmc --closeness -1 -o build/x.obj",
        "weingarten build/no_such_file.obj --measure",
        "weingarten build/test_weingarten_wg.obj --measure --bogus"};
    for (k = 0; k < (int)(sizeof bad / sizeof bad[0]); k++) {
      int nl = 0;
      const char *s;
      rc = run_wg(bad[k]);
      for (s = err_buf; *s; s++) nl += *s == '\n';
      CHECKF(rc == 2 && nl == 1, "'%s': exit %d, stderr '%s'", bad[k], rc, err_buf);
    }
  }
  /* snet on the exact cylinder net (noise inside, boundary held) */
  {
    int n = 21;
    wg_mesh *c = wgt_cylinder_net(n, 0.03, 0.018, 0.01, 5, NULL);
    CHECK(c != NULL);
    CHECK_STATUS(wg_mesh_write_obj_file(c, "build/test_weingarten_wg_cyl.obj", NULL), WG_OK);
    rc = run_wg("weingarten build/test_weingarten_wg_cyl.obj --relation snet "
                "-o build/test_weingarten_wg_cyl_out.obj --json");
    CHECKF(rc == 0, "snet exit %d: %s", rc, err_buf);
    for (k = 0; k < (int)(sizeof design_keys / sizeof design_keys[0]); k++)
      CHECKF(has_key(out_buf, design_keys[k]), "snet: no key %s", design_keys[k]);
    CHECK(json_num(out_buf, "incidence_max") >= 0 && json_num(out_buf, "incidence_max") < 1e-8);
    CHECK(json_num(out_buf, "spheres") == (n - 2) * (n - 2));
    CHECK(strstr(out_buf, "\"relation\": \"snet:-1.36") != NULL);
    rc = run_wg("weingarten build/test_weingarten_wg_cyl.obj --relation snet:1 -o build/x.obj");
    CHECK(rc == 2);
    wg_mesh_free(c);
  }
  /* emergent on the perturbed patch: the budget holds, the curve comes back */
  rc = run_wg("weingarten build/test_weingarten_wg.obj --relation emergent "
              "--max-deviation 0.005 -o build/test_weingarten_wg_em.obj --json");
  CHECKF(rc == 0 || rc == 1, "emergent exit %d: %s", rc, err_buf);
  for (k = 0; k < (int)(sizeof design_keys / sizeof design_keys[0]); k++)
    CHECKF(has_key(out_buf, design_keys[k]), "emergent: no key %s", design_keys[k]);
  CHECK(strstr(out_buf, "\"relation\": \"emergent\"") != NULL);
  CHECK(strstr(out_buf, "\"curve\": [[") != NULL);
  CHECKF(rc == 0 && json_num(out_buf, "deviation_max") <= 0.005 &&
             json_num(out_buf, "rho_after") < json_num(out_buf, "rho_before"),
         "emergent: exit %d, moved %g, rho %g -> %g", rc,
         json_num(out_buf, "deviation_max"), json_num(out_buf, "rho_before"),
         json_num(out_buf, "rho_after"));
  CHECKF(json_num(out_buf, "passes") == 1, "emergent: passes %g (default 1)",
         json_num(out_buf, "passes"));
  /* --passes: at most N passes (a whole number 1..8), reported */
  rc = run_wg("weingarten build/test_weingarten_wg.obj --relation emergent "
              "--max-deviation 0.005 --passes 2 -o build/test_weingarten_wg_em2.obj --json");
  CHECKF((rc == 0 || rc == 1) && json_num(out_buf, "passes") >= 1 &&
             json_num(out_buf, "passes") <= 2 &&
             json_num(out_buf, "deviation_max") <= 0.005,
         "emergent --passes 2: exit %d, passes %g, moved %g", rc,
         json_num(out_buf, "passes"), json_num(out_buf, "deviation_max"));
  rc = run_wg("weingarten build/test_weingarten_wg.obj --relation emergent "
              "--passes 0 -o build/x.obj");
  CHECK(rc == 2 && strstr(err_buf, "--passes") != NULL);
  rc = run_wg("weingarten build/test_weingarten_wg.obj --relation emergent "
              "--passes 9 -o build/x.obj");
  CHECK(rc == 2);
  rc = run_wg("weingarten --help");
  CHECK(rc == 0 && strstr(out_buf, "--relation") != NULL &&
        strstr(out_buf, "--passes") != NULL);
  wg_mesh_free(m);
  wg_mesh_free(r);
  wgt_rev_free(&g);
  return wgt_summary();
}
