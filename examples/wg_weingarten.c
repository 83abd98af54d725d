/* wg weingarten MESH --relation SPEC [--closeness W] [--fairness W]
 *               [--handles FILE] [--fixed-boundary] [--max-deviation F]
 *               [--passes N]
 *               -o OUT.obj [--json]
 * wg weingarten MESH --measure [--relation SPEC] [--json]
 * Weingarten design and measurement (section weingarten,
 * docs/weingarten.md). Every figure is given by two estimators of
 * different support: the 2-ring cubic (the library's default) and the
 * 1-ring quadric, so that a result that only fools one of them shows. */

static void wgc_weingarten_help(FILE *f) {
  fprintf(f,
          "usage: wg weingarten MESH --relation SPEC [--closeness W] "
          "[--fairness W]\n"
          "                     [--handles FILE] [--fixed-boundary] "
          "[--max-deviation F]\n"
          "                     [--passes N] -o OUT.obj [--json]\n"
          "       wg weingarten MESH --measure [--relation SPEC] [--json]\n"
          "  MESH              OBJ, OFF, PLY or STL (quads or any polygons)\n"
          "  --relation SPEC   minimal | cmc[:H] | gauss[:K] | hk:a,b,c (a H + "
          "b K = c) |\n"
          "                    linear[:a,b,c] (a k1 + b k2 = c) | ratio[:c] "
          "(k1 = c k2) |\n"
          "                    tube[:c] (one principal curvature c) | "
          "snet[:r,angle] (an S-net:\n"
          "                    every star on a sphere of signed radius r, 0 for "
          "planes, net angle in\n"
          "                    degrees; boundary held) | emergent (the "
          "relation found with the\n"
          "                    surface, within --max-deviation, default "
          "0.01); a value left out is\n"
          "                    the input's best fit\n"
          "  --closeness W     weight of the closeness to the input's tangent "
          "planes (default 0.01;\n"
          "                    0 turns it off)\n"
          "  --fairness W      weight of the fairness terms, divided by 4 "
          "after each of 4 rounds\n"
          "                    (default 0.1; > 0, never off; a first round "
          "that ends on its\n"
          "                    cap is run again 20 times fairer, the better "
          "end kept)\n"
          "  --handles FILE    soft handles, one 'i x y z' per line\n"
          "  --fixed-boundary  hold the boundary vertices\n"
          "  --max-deviation F exit 1 with a warning when a vertex moved more "
          "than F times the\n"
          "                    bounding-box diagonal (default: no limit; "
          "emergent: the budget, 0.01)\n"
          "  --passes N        emergent: at most N passes, each designing "
          "again from the last\n"
          "                    result while a third of the budget is left and "
          "rho falls 10 %%\n"
          "                    (default 1: one design from the input; at most "
          "8)\n"
          "  --measure         only measure: the best-fitting curve of the "
          "curvature pairs, its\n"
          "                    width W (rms, 90th percentile), spread S, rho "
          "= W / S, the best line\n"
          "  -o OUT.obj        the designed mesh (OFF / PLY by a .off / .ply "
          "extension)\n"
          "  --json            one JSON object on stdout\n"
          "Figures over the vertices two rings or more inside. Exit status 1 "
          "with a warning when\n"
          "the solve did not converge or --max-deviation was exceeded (the "
          "mesh is still\n"
          "written); 2 with one line on stderr for a bad argument or file.\n");
}

typedef struct wgc_wg_args {
  const char *mesh, *relation, *handles, *out;
  double closeness, fairness, max_dev;
  int fixed_boundary, measure, json, have_closeness, passes;
} wgc_wg_args;

static int wgc_wg_parse(int argc, char **argv, wgc_wg_args *a) {
  int i;
  memset(a, 0, sizeof *a);
  a->max_dev = -1; /* fairness 0: the library's default */
  for (i = 1; i < argc; i++) {
    const char *s = argv[i];
    if (wgc_is_help(s)) {
      wgc_weingarten_help(stdout);
      return 0;
    } else if (!strcmp(s, "--json")) {
      a->json = 1;
    } else if (!strcmp(s, "--measure")) {
      a->measure = 1;
    } else if (!strcmp(s, "--fixed-boundary")) {
      a->fixed_boundary = 1;
    } else if (!strcmp(s, "--relation") || !strcmp(s, "--handles") ||
               !strcmp(s, "-o")) {
      if (i + 1 >= argc) return wgc_usage("weingarten", "%s needs a value", s);
      if (!strcmp(s, "--relation")) a->relation = argv[++i];
      else if (!strcmp(s, "--handles")) a->handles = argv[++i];
      else a->out = argv[++i];
    } else if (!strcmp(s, "--closeness") || !strcmp(s, "--fairness") ||
               !strcmp(s, "--max-deviation")) {
      double v;
      if (i + 1 >= argc) return wgc_usage("weingarten", "%s needs a value", s);
      if (!wgc_parse_double(argv[++i], &v) || v < 0 ||
          (strcmp(s, "--closeness") && !(v > 0)))
        return wgc_usage("weingarten", "%s needs a number %s 0, not '%s'", s,
                         strcmp(s, "--closeness") ? ">" : ">=", argv[i]);
      if (!strcmp(s, "--closeness")) {
        a->closeness = v;
        a->have_closeness = 1;
      } else if (!strcmp(s, "--fairness")) a->fairness = v;
      else a->max_dev = v;
    } else if (!strcmp(s, "--passes")) {
      if (i + 1 >= argc) return wgc_usage("weingarten", "%s needs a value", s);
      if (!wgc_parse_int(argv[++i], 1, WG_EMERGENT_MAX_PASSES, &a->passes))
        return wgc_usage("weingarten", "--passes needs a whole number 1..%d, "
                         "not '%s'", WG_EMERGENT_MAX_PASSES, argv[i]);
    } else if (s[0] == '-' && s[1] != '\0') {
      return wgc_usage("weingarten", "unknown option '%s'", s);
    } else if (a->mesh) {
      return wgc_usage("weingarten", "one MESH only ('%s' and '%s' given)",
                       a->mesh, s);
    } else {
      a->mesh = s;
    }
  }
  if (!a->mesh) return wgc_usage("weingarten", "no MESH given");
  if (!a->measure && !a->relation)
    return wgc_usage("weingarten", "no --relation SPEC given (or --measure)");
  if (!a->measure && !a->out)
    return wgc_usage("weingarten", "no -o OUT.obj given");
  if (a->out && strcmp(a->out, "-") == 0)
    return wgc_usage("weingarten", "-o -: the report goes to standard output; "
                     "name a file for the mesh");
  return -1; /* go on */
}

/* The two estimators: [0] the 2-ring cubic, [1] the 1-ring quadric. */
static wg_status wgc_wg_measure2(const wg_mesh *m, const wg_relation *rel,
                                 wg_weingarten_measure *me, wg_error *e) {
  wg_curvature_options co;
  wg_status st;
  memset(&co, 0, sizeof co);
  st = wg_weingarten_measure_mesh(m, &co, 2, rel, &me[0], e);
  if (st != WG_OK) return st;
  co.rings = 1;
  co.degree = 2;
  return wg_weingarten_measure_mesh(m, &co, 2, rel, &me[1], e);
}

/* The relation from the spec, missing values filled from the mesh. */
static wg_status wgc_wg_relation(const wg_mesh *m, const char *spec,
                                 wg_relation *rel, wg_error *e) {
  wg_curvature *c = NULL;
  int missing = 0, *dist = NULL, v, n = 0;
  double *k1 = NULL, *k2 = NULL;
  wg_status st = wg_relation_parse(spec, rel, &missing, e);
  if (st != WG_OK || !missing) return st;
  st = wg_curvature_vertices(m, NULL, &c, e);
  dist = (int *)malloc(sizeof(int) * (size_t)m->num_vertices);
  k1 = (double *)malloc(sizeof(double) * (size_t)m->num_vertices);
  k2 = (double *)malloc(sizeof(double) * (size_t)m->num_vertices);
  if (st == WG_OK && (!dist || !k1 || !k2)) st = WG_ERR_NOMEM;
  if (st == WG_OK) st = wg_mesh_boundary_distance(m, dist, e);
  if (st == WG_OK) {
    for (v = 0; v < m->num_vertices; v++)
      if (dist[v] >= 2) {
        k1[n] = c->k1[v];
        k2[n++] = c->k2[v];
      }
    st = wg_relation_fill(rel, missing, k1, k2, n, e);
  }
  free(dist);
  free(k1);
  free(k2);
  wg_curvature_free(c);
  return st;
}

/* ", \"key\": value" (prefix as given: the first field has none). */
static void wgc_wg_kv(const char *prefix_key, double v) {
  printf("%s", prefix_key);
  wgc_json_num(stdout, v);
}

static void wgc_wg_json_measure(const wg_weingarten_measure *me) {
  int i;
  wgc_wg_kv("\"rho\": ", me->rho);
  wgc_wg_kv(", \"width\": ", me->width);
  wgc_wg_kv(", \"width_p90\": ", me->width_p90);
  wgc_wg_kv(", \"spread\": ", me->spread);
  printf(", \"linear\": [");
  for (i = 0; i < 3; i++) {
    if (i) printf(", ");
    wgc_json_num(stdout, me->linear[i]);
  }
  printf("], \"curve\": [");
  for (i = 0; i < WG_MEASURE_CURVE_POINTS; i++) {
    printf(i ? ", [" : "[");
    wgc_json_num(stdout, me->curve[2 * i]);
    printf(", ");
    wgc_json_num(stdout, me->curve[2 * i + 1]);
    printf("]");
  }
  printf("], \"vertices_used\": %d, \"residual\": ", me->vertices_used);
  wgc_json_num(stdout, me->residual);
}

static void wgc_wg_print_measure(const char *label,
                                 const wg_weingarten_measure *me, int rel) {
  printf("%-22s rho %.4g  width %.4g (p90 %.4g)  spread %.4g  line "
         "%.4g k1 + %.4g k2 = %.4g", label, me->rho, me->width,
         me->width_p90, me->spread, me->linear[0], me->linear[1],
         me->linear[2]);
  if (rel) printf("  |F| %.4g", me->residual);
  printf("\n");
}

static int wgc_wg_measure_only(const wg_mesh *m, const wgc_wg_args *a) {
  wg_relation rel;
  wg_weingarten_measure me[2];
  wg_error e;
  wg_status st = WG_OK;
  if (a->relation) st = wgc_wg_relation(m, a->relation, &rel, &e);
  if (st == WG_OK) st = wgc_wg_measure2(m, a->relation ? &rel : NULL, me, &e);
  if (st != WG_OK) return wgc_fail("weingarten", st, &e);
  if (a->json) {
    printf("{");
    wgc_wg_json_measure(&me[0]);
    printf(", \"check\": {");
    wgc_wg_json_measure(&me[1]);
    printf("}}\n");
    return 0;
  }
  printf("vertices used          %d (two rings or more inside)\n",
         me[0].vertices_used);
  wgc_wg_print_measure("2-ring cubic", &me[0], a->relation != NULL);
  wgc_wg_print_measure("1-ring quadric (check)", &me[1], a->relation != NULL);
  return 0;
}

/* The JSON keys every design result shares (docs/guide.md), from the opening
 * brace to deviation_rms; coef NULL prints null, stop NULL leaves
 * stop_reason out. The caller adds its own keys and the closing brace. */
static void wgc_wg_json_head(int iterations, double seconds, int converged,
                             const char *stop, const char *relation,
                             const double *coef, const wg_weingarten_measure *b,
                             const wg_weingarten_measure *f, double dmax,
                             double drms) {
  int i;
  printf("{\"iterations\": %d", iterations);
  wgc_wg_kv(", \"seconds\": ", seconds);
  printf(", \"converged\": %s", converged ? "true" : "false");
  if (stop) printf(", \"stop_reason\": \"%s\"", stop);
  printf(", \"relation\": \"%s\", \"coefficients\": ", relation);
  if (coef) {
    for (i = 0; i < 3; i++) wgc_wg_kv(i ? ", " : "[", coef[i]);
    printf("]");
  } else {
    printf("null");
  }
  wgc_wg_kv(", \"residual_before\": ", b[0].residual);
  wgc_wg_kv(", \"residual_after\": ", f[0].residual);
  wgc_wg_kv(", \"rho_before\": ", b[0].rho);
  wgc_wg_kv(", \"rho_after\": ", f[0].rho);
  wgc_wg_kv(", \"spread_before\": ", b[0].spread);
  wgc_wg_kv(", \"spread_after\": ", f[0].spread);
  wgc_wg_kv(", \"deviation_max\": ", dmax);
  wgc_wg_kv(", \"deviation_rms\": ", drms);
}

static void wgc_wg_print_design(const wgc_wg_args *a, const wg_relation *rel,
                                const wg_design_report *r,
                                const wg_weingarten_measure *b,
                                const wg_weingarten_measure *f) {
  char spec[200];
  wg_relation_format(rel, spec, sizeof spec);
  if (a->json) {
    double coef[3];
    coef[0] = rel->a;
    coef[1] = rel->b;
    coef[2] = rel->c;
    wgc_wg_json_head(r->iterations, r->seconds, r->converged,
                     wg_lm_stop_string(r->stop), spec, coef, b, f,
                     r->deviation_max, r->deviation_rms);
    printf(", \"curve\": null, \"check\": {\"residual_before\": ");
    wgc_json_num(stdout, b[1].residual);
    wgc_wg_kv(", \"residual_after\": ", f[1].residual);
    wgc_wg_kv(", \"rho_before\": ", b[1].rho);
    wgc_wg_kv(", \"rho_after\": ", f[1].rho);
    printf("}, \"relation_vertices\": %d, \"rounds\": %d, \"retried\": %s, "
           "\"fairness\": ", r->relation_vertices, r->rounds,
           r->retried ? "true" : "false");
    wgc_json_num(stdout, r->fairness);
    printf("}\n");
    return;
  }
  printf("relation        %s\n", spec);
  printf("|F| before      %.4g (1-ring quadric %.4g)   median distance "
         "over median |k|\n", b[0].residual, b[1].residual);
  printf("|F| after       %.4g (1-ring quadric %.4g)\n", f[0].residual,
         f[1].residual);
  printf("rho             %.4g -> %.4g\n", b[0].rho, f[0].rho);
  printf("deviation       max %.4g, rms %.4g of the diagonal\n",
         r->deviation_max, r->deviation_rms);
  printf("iterations      %d (%d rounds%s), %.2f s\n", r->iterations,
         r->rounds, r->retried ? "; the first crawled: retried fairer" : "",
         r->seconds);
  printf("converged       %s (%s)\n", r->converged ? "yes" : "NO",
         wg_lm_stop_string(r->stop));
  printf("wrote %s\n", a->out);
}

static wg_status wgc_wg_design(wg_mesh *m, const wgc_wg_args *a,
                               wg_relation *rel, wg_design_report *r,
                               wg_weingarten_measure *b,
                               wg_weingarten_measure *f, wg_error *e) {
  wg_handle_set *hs = NULL;
  wg_design_options o;
  wg_design *d = NULL;
  wg_status st = wgc_wg_relation(m, a->relation, rel, e);
  if (st == WG_OK) st = wgc_wg_measure2(m, rel, b, e);
  if (st == WG_OK && a->handles)
    st = wg_handles_read_file(a->handles, m->num_vertices, NULL, &hs, e);
  memset(&o, 0, sizeof o);
  o.fairness = a->fairness;
  o.closeness = a->have_closeness ? (a->closeness > 0 ? a->closeness : -1) : 0;
  o.fixed_rings = a->fixed_boundary ? 1 : 0;
  if (st == WG_OK)
    st = wg_design_create(m, rel, hs ? hs->handles : NULL, hs ? hs->count : 0,
                          &o, &d, e);
  if (st == WG_OK) st = wg_design_solve(d, r, e);
  if (st == WG_OK) {
    memcpy(m->positions, wg_design_positions(d),
           sizeof(double) * 3 * (size_t)m->num_vertices);
    st = wgc_write_mesh(m, a->out, e);
  }
  if (st == WG_OK) st = wgc_wg_measure2(m, rel, f, e);
  wg_design_free(d);
  wg_handle_set_free(hs);
  return st;
}

/* --relation snet[:r,angle]: an S-net of constant sphere radius r (signed,
 * 0 for planes) and net angle (degrees), both found when left out; the
 * implied linear relation cos^2(phi) k1 + sin^2(phi) k2 = 1/r (phi half
 * the angle) is measured before and after. */
static int wgc_wg_snet(wg_mesh *m, const wgc_wg_args *a) {
  wg_snet_options o;
  wg_snet_report r;
  wg_relation rel;
  wg_weingarten_measure b[2], f[2];
  wg_error e;
  wg_status st = WG_OK;
  double *x = (double *)malloc(sizeof(double) * 3 * (size_t)m->num_vertices);
  double v[2] = {0, 0}, dmax = 0, drms = 0, diag, phi;
  const char *spec = a->relation + 4;
  int n = 0, i, rc = 0;
  wg_mesh_stats ms;
  memset(&o, 0, sizeof o);
  if (*spec == ':') {
    const char *p = spec + 1, *c = strchr(p, ',');
    char buf[64];
    if (!c || (size_t)(c - p) >= sizeof buf) n = -1;
    else {
      memcpy(buf, p, (size_t)(c - p));
      buf[c - p] = '\0';
      n = wgc_parse_double(buf, &v[0]) && wgc_parse_double(c + 1, &v[1]) ? 2 : -1;
    }
  } else if (*spec) {
    n = -1;
  }
  if (n < 0 || (n == 2 && !(v[1] > 0 && v[1] < 180))) {
    free(x);
    return wgc_usage("weingarten", "snet takes 'snet' or 'snet:r,angle' (r "
                     "the signed sphere radius, 0 for planes; 0 < angle < "
                     "180 degrees), not '%s'", a->relation);
  }
  if (n == 2) {
    o.fix_curvature = o.fix_angle = 1;
    o.curvature = v[0] != 0 ? 1.0 / v[0] : 0.0;
    o.angle_deg = v[1];
  }
  o.free_boundary = 0;
  if (!x) st = WG_ERR_NOMEM;
  if (st == WG_OK) st = wg_snet_design(m, &o, x, &r, &e);
  memset(&rel, 0, sizeof rel);
  rel.kind = WG_RELATION_LINEAR;
  phi = 0.5 * r.angle_deg * 3.14159265358979323846 / 180.0;
  rel.a = cos(phi) * cos(phi);
  rel.b = sin(phi) * sin(phi);
  rel.c = r.curvature;
  if (st == WG_OK) st = wgc_wg_measure2(m, &rel, b, &e);
  if (st == WG_OK) {
    wg_mesh_get_stats(m, &ms);
    diag = 0;
    for (i = 0; i < 3; i++)
      diag += (ms.bbox_max[i] - ms.bbox_min[i]) * (ms.bbox_max[i] - ms.bbox_min[i]);
    diag = sqrt(diag);
    for (i = 0; i < m->num_vertices; i++) {
      double d2 = 0;
      int k;
      for (k = 0; k < 3; k++)
        d2 += (x[3 * i + k] - m->positions[3 * i + k]) * (x[3 * i + k] - m->positions[3 * i + k]);
      drms += d2;
      if (sqrt(d2) > dmax) dmax = sqrt(d2);
    }
    dmax /= diag;
    drms = sqrt(drms / m->num_vertices) / diag;
    memcpy(m->positions, x, sizeof(double) * 3 * (size_t)m->num_vertices);
    st = wgc_write_mesh(m, a->out, &e);
  }
  if (st == WG_OK) st = wgc_wg_measure2(m, &rel, f, &e);
  free(x);
  if (st != WG_OK) return wgc_fail("weingarten", st, &e);
  if (a->json) {
    char name[96];
    double coef[3];
    snprintf(name, sizeof name, "snet:%.17g,%.17g",
             r.curvature != 0 ? 1.0 / r.curvature : 0.0, r.angle_deg);
    coef[0] = rel.a;
    coef[1] = rel.b;
    coef[2] = rel.c;
    wgc_wg_json_head(r.iterations, r.seconds, r.converged,
                     wg_lm_stop_string(r.stop), name, coef, b, f, dmax, drms);
    wgc_wg_kv(", \"curve\": null, \"incidence_max\": ", r.incidence_max);
    wgc_wg_kv(", \"radius_variation\": ", r.radius_variation);
    wgc_wg_kv(", \"angle_spread_deg\": ", r.angle_spread_deg);
    printf(", \"spheres\": %d}\n", r.spheres);
  } else {
    printf("relation        snet:%.10g,%.10g (radius, angle in degrees: "
           "%.6g k1 + %.6g k2 = %.6g)\n",
           r.curvature != 0 ? 1.0 / r.curvature : 0.0, r.angle_deg, rel.a,
           rel.b, rel.c);
    printf("spheres         %d: incidence %.3g of an edge, radius variation "
           "%.3g, angle spread %.3g deg\n", r.spheres, r.incidence_max,
           r.radius_variation, r.angle_spread_deg);
    printf("|F| before      %.4g, after %.4g (the implied relation)\n",
           b[0].residual, f[0].residual);
    printf("deviation       max %.4g, rms %.4g of the diagonal\n", dmax, drms);
    printf("iterations      %d, %.2f s\n", r.iterations, r.seconds);
    printf("converged       %s (%s)\n", r.converged ? "yes" : "NO",
           wg_lm_stop_string(r.stop));
    printf("wrote %s\n", a->out);
  }
  if (!r.converged) {
    fprintf(stderr, "wg weingarten: warning: the S-net solve did not converge "
            "(stopped on %s after %d iterations); %s written anyway\n",
            wg_lm_stop_string(r.stop), r.iterations, a->out);
    rc = 1;
  }
  if (a->max_dev >= 0 && dmax > a->max_dev) {
    fprintf(stderr, "wg weingarten: warning: a vertex moved %.4g of the "
            "diagonal, more than --max-deviation %g; %s written anyway\n",
            dmax, a->max_dev, a->out);
    rc = 1;
  }
  return rc;
}

/* --relation emergent: the relation found with the surface (a curve in
 * the curvature plane), within --max-deviation (default 0.01). */
static int wgc_wg_emergent(wg_mesh *m, const wgc_wg_args *a) {
  wg_emergent_options o;
  wg_emergent_report r;
  wg_weingarten_measure b[2], f[2];
  wg_error e;
  wg_status st = WG_OK;
  double *x = (double *)malloc(sizeof(double) * 3 * (size_t)m->num_vertices);
  int rc = 0, i;
  memset(&o, 0, sizeof o);
  o.max_deviation = a->max_dev >= 0 ? a->max_dev : 0.01;
  if (!(o.max_deviation > 0)) {
    free(x);
    return wgc_usage("weingarten", "emergent needs --max-deviation > 0");
  }
  o.design.fairness = a->fairness;
  if (a->have_closeness) o.design.closeness = a->closeness > 0 ? a->closeness : -1;
  o.design.fixed_rings = a->fixed_boundary ? 1 : 0;
  o.passes = a->passes;
  if (!x) st = WG_ERR_NOMEM;
  if (st == WG_OK) st = wg_emergent_design(m, &o, x, &r, &e);
  if (st == WG_OK) st = wgc_wg_measure2(m, &r.relation, b, &e);
  if (st == WG_OK) {
    memcpy(m->positions, x, sizeof(double) * 3 * (size_t)m->num_vertices);
    st = wgc_write_mesh(m, a->out, &e);
  }
  if (st == WG_OK) st = wgc_wg_measure2(m, &r.relation, f, &e);
  free(x);
  if (st != WG_OK) return wgc_fail("weingarten", st, &e);
  if (a->json) {
    wgc_wg_json_head(r.iterations, r.seconds, 1, NULL, "emergent", NULL, b, f,
                     r.deviation_max, r.deviation_rms);
    printf(", \"curve\": [");
    for (i = 0; i < r.control_points; i++) {
      printf(i ? ", [" : "[");
      wgc_json_num(stdout, r.curve[2 * i]);
      printf(", ");
      wgc_json_num(stdout, r.curve[2 * i + 1]);
      printf("]");
    }
    printf("]");
    wgc_wg_kv(", \"closeness\": ", r.closeness);
    printf(", \"designs\": %d, \"passes\": %d, \"check\": {", r.designs,
           r.passes);
    wgc_wg_kv("\"rho_before\": ", b[1].rho);
    wgc_wg_kv(", \"rho_after\": ", f[1].rho);
    wgc_wg_kv(", \"residual_after\": ", f[1].residual);
    printf("}}\n");
  } else {
    printf("relation        emergent: a curve of %d control points in the "
           "curvature plane\n", r.control_points);
    printf("rho             %.4g -> %.4g (1-ring quadric %.4g -> %.4g)\n",
           b[0].rho, f[0].rho, b[1].rho, f[1].rho);
    printf("spread          %.4g -> %.4g\n", b[0].spread, f[0].spread);
    printf("deviation       max %.4g, rms %.4g of the diagonal (budget %g)\n",
           r.deviation_max, r.deviation_rms, o.max_deviation);
    printf("designs         %d in %d pass%s (%d iterations), closeness "
           "%.3g, %.2f s\n", r.designs, r.passes, r.passes == 1 ? "" : "es",
           r.iterations, r.closeness, r.seconds);
    if (r.passes == 0)
      printf("kept            the input: no design lowered rho\n");
    printf("wrote %s\n", a->out);
  }
  if (r.deviation_max > o.max_deviation) {
    fprintf(stderr, "wg weingarten: warning: a vertex moved %.4g of the "
            "diagonal, more than --max-deviation %g; %s written anyway\n",
            r.deviation_max, o.max_deviation, a->out);
    rc = 1;
  }
  return rc;
}

static int wg_cmd_weingarten(int argc, char **argv) {
  wgc_wg_args a;
  wg_mesh *m = NULL;
  wg_relation rel;
  wg_design_report r;
  wg_weingarten_measure b[2], f[2];
  wg_error e;
  wg_status st;
  int rc = wgc_wg_parse(argc, argv, &a);
  if (rc >= 0) return rc;
  st = wgc_read_mesh(a.mesh, &m, &e);
  if (st != WG_OK) return wgc_fail("weingarten", st, &e);
  if (a.measure) {
    rc = wgc_wg_measure_only(m, &a);
    wg_mesh_free(m);
    return rc;
  }
  if (!strcmp(a.relation, "emergent")) {
    rc = wgc_wg_emergent(m, &a);
    wg_mesh_free(m);
    return rc;
  }
  if (!strncmp(a.relation, "snet", 4) && (!a.relation[4] || a.relation[4] == ':')) {
    rc = wgc_wg_snet(m, &a);
    wg_mesh_free(m);
    return rc;
  }
  st = wgc_wg_design(m, &a, &rel, &r, b, f, &e);
  rc = 0;
  if (st != WG_OK) {
    rc = wgc_fail("weingarten", st, &e);
  } else {
    wgc_wg_print_design(&a, &rel, &r, b, f);
    if (!r.converged) {
      fprintf(stderr, "wg weingarten: warning: the solve did not converge "
              "(stopped on %s after %d iterations); %s written anyway\n",
              wg_lm_stop_string(r.stop), r.iterations, a.out);
      rc = 1;
    }
    if (a.max_dev >= 0 && r.deviation_max > a.max_dev) {
      fprintf(stderr, "wg weingarten: warning: a vertex moved %.4g of the "
              "diagonal, more than --max-deviation %g; %s written anyway\n",
              r.deviation_max, a.max_dev, a.out);
      rc = 1;
    }
  }
  wg_mesh_free(m);
  return rc;
}
