/* wg deform MESH --handles FILE [--fairness W] [--rounds N] [--edges E]
 *           [--weight H] [--arc] [--fixed] -o OUT.obj [--json]
 * Isometric bending by handles (section isometry, docs/isometry.md). */

static void wgc_deform_help(FILE *f) {
  fprintf(f,
          "usage: wg deform MESH --handles FILE | --near FILE [--pin-boundary] "
          "[--fairness W]\n"
          "                 [--rounds N] [--edges E]\n"
          "                 [--weight H] [--arc] [--fixed] -o OUT.obj "
          "[--json]\n"
          "  MESH        OBJ, OFF, PLY or STL reference mesh (quads; other faces keep "
          "their pairwise distances)\n"
          "  --handles   one handle per line: 'i x y z' (0-based vertex "
          "index, target position);\n"
          "              blank lines and '#' comments allowed\n"
          "  --fairness  weight of the fairness terms (default %g); 0 turns "
          "them off\n"
          "  --rounds    solve N times, dividing the fairness weight by 10 "
          "after each (default 2: W, W/10)\n"
          "  --edges     weight of the quads' edge-length residuals "
          "(default 0: Jiang's constraints\n"
          "              alone); 1 with --rounds 4 keeps K of a smooth "
          "bending (docs/isometry.md)\n"
          "  --weight    weight of the soft handles (default 1); small "
          "(0.01) lets a boundary\n"
          "              full of handles settle on the nearest isometry\n"
          "  --arc       end with a solve that keeps the quads' estimated "
          "arc lengths (edges and\n"
          "              diagonals, curvature-corrected chords): K of a "
          "smooth bending converges\n"
          "              with the mesh (with --edges 1 --rounds 6 --weight "
          "0.01, docs/isometry.md)\n"
          "  --fixed     hold the handle vertices at their targets exactly "
          "(default: soft, weight 1)\n"
          "  --near FILE handles chosen by position: one per line 'x y z tx ty "
          "tz', the vertex\n"
          "              nearest to (x, y, z) pulled to (tx, ty, tz); with or "
          "instead of --handles\n"
          "  --pin-boundary  hold every boundary vertex without a handle where "
          "it is\n"
          "  -o          the bent mesh: OBJ, or OFF / PLY (ASCII) by the .off / "
          ".ply extension\n"
          "  --json      one JSON object on stdout: iterations, cost, "
          "diag_rel_max, diag_rel_mean,\n"
          "              angle_max_deg, seconds (and more)\n"
          "Prints iterations, cost and the isometry errors: max and mean "
          "relative change of the\n"
          "quad diagonals, max change of the angle between them in degrees. "
          "Exit status 1 with\n"
          "a warning when the solve did not converge or the result is not "
          "isometric to 1e-2\n"
          "(the mesh is still written); 2 with one line on stderr for a bad "
          "argument or file.\n",
          WG_BEND_DEFAULT_FAIRNESS);
}

/* A bend counts as converged when its last LM solve stopped on a
 * convergence test and the result is isometric to WGC_ISOMETRY_TOL:
 * quad diagonals (and other faces' distances) within 1e-2 relative, the
 * angle between the diagonals within 1e-2 rad: "far from isometric" is
 * 10x the 1e-3 a good bend reaches (an arc-length or soft-handle result
 * may differ from its chords by about 1e-3 on a coarse mesh). Otherwise
 * exit 1. */
#define WGC_ISOMETRY_TOL 1e-2
static int wgc_bend_converged(const wg_bend_report *r) {
  return wg_lm_stop_converged(r->stop) &&
         r->error.diag_rel_max <= WGC_ISOMETRY_TOL &&
         r->error.pair_rel_max <= WGC_ISOMETRY_TOL &&
         r->error.angle_max_deg <= WGC_ISOMETRY_TOL * 180.0 / 3.14159265358979;
}

/* The warning for a bend that did not converge; returns exit status 1. */
static int wgc_deform_warn(const wg_bend_report *r, const char *out) {
  if (!wg_lm_stop_converged(r->stop))
    fprintf(stderr,
            "wg deform: warning: the solve did not converge (stopped on %s "
            "after %d iterations); diagonals change by up to %.3g, "
            "tolerance %g; %s written anyway\n",
            wg_lm_stop_string(r->stop), r->iterations, r->error.diag_rel_max,
            WGC_ISOMETRY_TOL, out);
  else
    fprintf(stderr,
            "wg deform: warning: the result is not isometric: diagonals "
            "change by up to %.3g, distances by %.3g, angles by %.3g deg "
            "(tolerance %g); the handles may ask for more than a bending; "
            "%s written anyway\n",
            r->error.diag_rel_max, r->error.pair_rel_max,
            r->error.angle_max_deg, WGC_ISOMETRY_TOL, out);
  return 1;
}

static void wgc_deform_print(const wg_bend_report *r, const char *out,
                             int arc, int json) {
  int conv = wgc_bend_converged(r);
  if (json) {
    printf("{\"iterations\": %d, \"converged\": %s, \"stop_reason\": "
           "\"%s\", \"cost\": ",
           r->iterations, conv ? "true" : "false",
           wg_lm_stop_string(r->stop));
    wgc_json_num(stdout, r->cost);
    printf(", \"diag_rel_max\": ");
    wgc_json_num(stdout, r->error.diag_rel_max);
    printf(", \"diag_rel_mean\": ");
    wgc_json_num(stdout, r->error.diag_rel_mean);
    printf(", \"angle_max_deg\": ");
    wgc_json_num(stdout, r->error.angle_max_deg);
    printf(", \"seconds\": ");
    wgc_json_num(stdout, r->seconds);
    printf(", \"rounds\": %d, \"fairness_final\": ", r->rounds);
    wgc_json_num(stdout, r->fairness);
    printf(", \"angle_mean_deg\": ");
    wgc_json_num(stdout, r->error.angle_mean_deg);
    printf(", \"edge_rel_max\": ");
    wgc_json_num(stdout, r->error.edge_rel_max);
    printf(", \"area_rel_max\": ");
    wgc_json_num(stdout, r->error.area_rel_max);
    printf(", \"quads\": %d, \"arc_length\": %d, \"output\": \"",
           r->error.quads, arc);
    {
      const char *s;
      for (s = out; *s; s++) {
        if (*s == '"' || *s == '\\') putchar('\\');
        if ((unsigned char)*s >= 0x20) putchar(*s);
      }
    }
    printf("\"}\n");
    return;
  }
  printf("iterations     %d (%d rounds%s, final fairness %g)\n",
         r->iterations, r->rounds, arc ? " with the arc solve" : "",
         r->fairness);
  printf("cost           %.6g\n", r->cost);
  printf("diag_rel_max   %.3g\n", r->error.diag_rel_max);
  printf("diag_rel_mean  %.3g\n", r->error.diag_rel_mean);
  printf("angle_max_deg  %.3g\n", r->error.angle_max_deg);
  printf("edge_rel_max   %.3g\n", r->error.edge_rel_max);
  printf("seconds        %.3f\n", r->seconds);
  printf("converged      %s (%s)\n", conv ? "yes" : "NO",
         wg_lm_stop_string(r->stop));
  printf("wrote %s\n", out);
}

/* A growing list of handles. */
typedef struct wgc_handles {
  wg_handle *h;
  int n, cap;
} wgc_handles;

static int wgc_handles_add(wgc_handles *l, int v, const double *t, int fixed,
                           double weight) {
  if (l->n == l->cap) {
    int cap = l->cap ? 2 * l->cap : 64;
    wg_handle *h = (wg_handle *)realloc(l->h, sizeof(wg_handle) * (size_t)cap);
    if (!h) return 0;
    l->h = h;
    l->cap = cap;
  }
  l->h[l->n].vertex = v;
  memcpy(l->h[l->n].target, t, 3 * sizeof(double));
  l->h[l->n].fixed = fixed;
  l->h[l->n].weight = weight;
  l->n++;
  return 1;
}

/* The vertex nearest to p (the first of equals). */
static int wgc_nearest_vertex(const wg_mesh *m, const double *p) {
  int v, best = 0;
  double bd = -1.0;
  for (v = 0; v < m->num_vertices; v++) {
    const double *x = m->positions + 3 * v;
    double d = (x[0] - p[0]) * (x[0] - p[0]) + (x[1] - p[1]) * (x[1] - p[1]) +
               (x[2] - p[2]) * (x[2] - p[2]);
    if (bd < 0.0 || d < bd) {
      bd = d;
      best = v;
    }
  }
  return best;
}

/* --near FILE: one handle per line, "x y z tx ty tz": the vertex nearest
 * to (x, y, z) is pulled to (tx, ty, tz); blank lines and '#' comments
 * allowed. 0, or exit status 2 with one line naming file:line. */
static int wgc_near_handles(const char *path, const wg_mesh *m, int fixed,
                            double weight, wgc_handles *l) {
  char line[4096];
  long ln = 0;
  FILE *f = fopen(path, "rb");
  if (!f) {
    fprintf(stderr, "wg deform: %s: cannot open: %s\n", path, strerror(errno));
    return 2;
  }
  while (fgets(line, sizeof line, f)) {
    double x[6];
    char *tok, *hash = strchr(line, '#');
    int k = 0;
    ln++;
    if (!strchr(line, '\n') && !feof(f)) {
      fclose(f);
      return wgc_usage("deform", "%s:%ld: line longer than %d characters", path,
                       ln, (int)sizeof line - 2);
    }
    if (hash) *hash = '\0';
    for (tok = strtok(line, " \t\r\n"); tok && k < 7;
         tok = strtok(NULL, " \t\r\n"))
      if (k == 6 || !wgc_parse_double(tok, &x[k++])) k = 7;
    if (k == 0) continue;
    if (k != 6) {
      fclose(f);
      return wgc_usage("deform", "%s:%ld: a --near line is 'x y z tx ty tz' "
                       "(six numbers)", path, ln);
    }
    if (!wgc_handles_add(l, wgc_nearest_vertex(m, x), x + 3, fixed, weight)) {
      fclose(f);
      return wgc_usage("deform", "out of memory");
    }
  }
  fclose(f);
  return 0;
}

/* --pin-boundary: every boundary vertex that has no handle yet is held
 * where it is. */
static int wgc_pin_boundary(const wg_mesh *m, wgc_handles *l) {
  int v, k, had = l->n;
  for (v = 0; v < m->num_vertices; v++) {
    int taken = 0;
    if (!wg_mesh_vertex_is_boundary(m, v)) continue;
    for (k = 0; k < had && !taken; k++) taken = l->h[k].vertex == v;
    if (!taken && !wgc_handles_add(l, v, m->positions + 3 * v, 1, 0.0)) return 0;
  }
  return 1;
}

static int wg_cmd_deform(int argc, char **argv) {
  const char *mesh_path = NULL, *handle_path = NULL, *out = NULL;
  const char *near_path = NULL;
  int pin_boundary = 0;
  wgc_handles hl = {NULL, 0, 0};
  double fairness = WG_BEND_DEFAULT_FAIRNESS, edges = 0.0, weight = 1.0;
  int rounds = 2, fixed = 0, json = 0, arc = 0, i, rc = 0, bad_input;
  wg_mesh *m = NULL;
  wg_handle_set *hs = NULL;
  wg_bend *b = NULL;
  wg_bend_options o;
  wg_bend_report r;
  wg_error e;
  wg_status st;
  for (i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (wgc_is_help(a)) {
      wgc_deform_help(stdout);
      return 0;
    } else if (strcmp(a, "--json") == 0) {
      json = 1;
    } else if (strcmp(a, "--fixed") == 0) {
      fixed = 1;
    } else if (strcmp(a, "--pin-boundary") == 0) {
      pin_boundary = 1;
    } else if (strcmp(a, "--near") == 0) {
      if (i + 1 >= argc) return wgc_usage("deform", "--near needs a file");
      near_path = argv[++i];
    } else if (strcmp(a, "--arc") == 0) {
      arc = 1;
    } else if (strcmp(a, "--edges") == 0 || strcmp(a, "--weight") == 0) {
      int is_edges = strcmp(a, "--edges") == 0; /* >= 0; weight > 0 */
      double *dst = is_edges ? &edges : &weight;
      if (i + 1 >= argc) return wgc_usage("deform", "%s needs a value", a);
      if (!wgc_parse_double(argv[++i], dst) ||
          (is_edges ? *dst < 0.0 : !(*dst > 0.0)))
        return wgc_usage("deform", "%s needs a number %s 0, not '%s'", a,
                         is_edges ? ">=" : ">", argv[i]);
    } else if (strcmp(a, "--handles") == 0 || strcmp(a, "-o") == 0 ||
               strcmp(a, "--fairness") == 0 || strcmp(a, "--rounds") == 0) {
      if (i + 1 >= argc) return wgc_usage("deform", "%s needs a value", a);
      if (strcmp(a, "--handles") == 0)
        handle_path = argv[++i];
      else if (strcmp(a, "-o") == 0)
        out = argv[++i];
      else if (strcmp(a, "--fairness") == 0) {
        if (!wgc_parse_double(argv[++i], &fairness) || fairness < 0.0)
          return wgc_usage("deform", "--fairness needs a number >= 0, not '%s'",
                           argv[i]);
      } else if (!wgc_parse_int(argv[++i], 1, 100, &rounds))
        return wgc_usage("deform", "--rounds needs an integer 1..100, not '%s'",
                         argv[i]);
    } else if (a[0] == '-' && a[1] != '\0') {
      return wgc_usage("deform", "unknown option '%s'", a);
    } else if (mesh_path) {
      return wgc_usage("deform", "one MESH only ('%s' and '%s' given)",
                       mesh_path, a);
    } else {
      mesh_path = a;
    }
  }
  if (!mesh_path) return wgc_usage("deform", "no MESH given");
  if (!handle_path && !near_path)
    return wgc_usage("deform", "no --handles FILE or --near FILE given");
  if (!out) return wgc_usage("deform", "no -o OUT.obj given");
  if (strcmp(out, "-") == 0)
    return wgc_usage("deform", "-o -: the report goes to standard output; "
                     "name a file for the mesh");
  st = wgc_read_mesh(mesh_path, &m, &e);
  if (st != WG_OK) return wgc_fail("deform", st, &e);
  bad_input = wgc_warn_input("deform", mesh_path, m);
  st = handle_path ? wg_handles_read_file(handle_path, m->num_vertices, NULL,
                                          &hs, &e)
                   : WG_OK;
  for (i = 0; st == WG_OK && hs && i < hs->count; i++)
    if (!wgc_handles_add(&hl, hs->handles[i].vertex, hs->handles[i].target,
                         fixed, weight))
      st = WG_ERR_NOMEM;
  if (st == WG_OK && near_path &&
      (rc = wgc_near_handles(near_path, m, fixed, weight, &hl)) != 0) {
    free(hl.h);
    wg_handle_set_free(hs);
    wg_mesh_free(m);
    return rc;
  }
  if (st == WG_OK && pin_boundary && !wgc_pin_boundary(m, &hl)) st = WG_ERR_NOMEM;
  if (st == WG_ERR_NOMEM) {
    memset(&e, 0, sizeof e);
    snprintf(e.what, sizeof e.what, "out of memory for the handles");
  }
  if (st == WG_OK) {
    memset(&o, 0, sizeof o);
    o.fairness = fairness > 0.0 ? fairness : -1.0;
    o.fairness_rounds = rounds;
    o.edge_weight = edges;
    o.arc_length = arc;
    st = wg_bend_create(m, hl.h, hl.n, &o, &b, &e);
  }
  if (st == WG_OK) st = wg_bend_solve(b, &r, &e);
  if (st == WG_OK) {
    memcpy(m->positions, wg_bend_positions(b),
           sizeof(double) * 3 * (size_t)m->num_vertices);
    st = wgc_write_mesh(m, out, &e);
  }
  if (st != WG_OK)
    rc = wgc_fail("deform", st, &e);
  else {
    wgc_deform_print(&r, out, arc, json);
    if (!wgc_bend_converged(&r)) rc = wgc_deform_warn(&r, out);
    if (bad_input) rc = 1;
  }
  wg_bend_free(b);
  free(hl.h);
  wg_handle_set_free(hs);
  wg_mesh_free(m);
  return rc;
}
