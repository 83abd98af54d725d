/* wg panel - cluster a mesh's panels into molds, fit shared molds, report
 * gaps and kinks (the paper's Table 1).
 *
 *   wg panel MESH [--molds K] [--shape paraboloid|cubic] [--out DIR] [--json]
 *
 * Prints the Table-1 row (molds panels gap_median gap_max kink_median_deg
 * kink_max_deg) for the shared molds, then the same row for one mold per
 * panel (the baseline). With --out, writes DIR/panels.ply (colour per
 * mold), DIR/labels.csv, DIR/report.json, DIR/gaps.svg, DIR/kinks.svg and
 * DIR/panels.obj (the fitted panels). --json prints report.json instead of
 * the text. The output writers below are shared with wg demo. */

static const char *wgp_usage_text =
    "usage: wg panel MESH [--molds K] [--shape paraboloid|cubic] [--out DIR] "
    "[--units U] [--json]\n"
    "                [--gap-tol G --kink-tol DEG [--percentile P]]\n"
    "                [--intrinsic REF | --bendable] [--strain-tol E] [--layout FILE]\n"
    "  Clusters the faces of MESH (OBJ, OFF, PLY or STL; every face is a panel)\n"
    "  into K\n"
    "  molds (default ceil(sqrt(N))) by their mean principal curvatures\n"
    "  (wg_curvature_faces), fits one shared mold\n"
    "  (cubic by default) per cluster and a rigid motion per panel, minimising\n"
    "  the distance to MESH and the gaps and kinks at the seams, and prints\n"
    "    molds panels gap_median gap_max kink_median_deg kink_max_deg\n"
    "  for the shared molds, then for one mold per panel (the baseline).\n"
    "  Gaps are in the mesh's units, kinks in degrees.\n"
    "  --out DIR  also write DIR/panels.ply (colour per mold), labels.csv,\n"
    "             report.json, gaps.svg, kinks.svg, panels.obj (fitted panels),\n"
    "             panels.png (by mold), zebra.png (shared molds beside one mold\n"
    "             per panel), gaps.png, kinks.png (histograms), and for the\n"
    "             workshop molds.csv, panels.csv, footprints.csv, seams.csv\n"
    "             (worst first), panels.mtl (formats: docs/panel.md),\n"
    "             report.html (one self-contained page to hand on)\n"
    "  --iterations N  joint-fit iterations, shared molds and baseline (default\n"
    "             300 and 20; 0: none, the per-cluster fit only)\n"
    "  --anderson M  Anderson acceleration of the joint fits over M past\n"
    "             steps (1-8; default 0, off): fewer iterations and lower\n"
    "             costs where the fit crawls (docs/panel.md, \"Anderson\")\n"
    "  --linear-solver auto|cholesky|pcg  the joint fits' steps: exact\n"
    "             (cholesky) or conjugate gradients (pcg: no factor, for\n"
    "             large meshes); auto (default): pcg from 2000 panels\n"
    "             (docs/panel.md, \"Linear solver\")\n";
/* in two parts: C99 compilers need only support strings of 4095 */
static const char *wgp_usage_text2 =
    "  --seed S   clustering seed (default 0)\n"
    "  --tol-gap G, --tol-kink DEG  the joint fit's tolerances, by which the gap\n"
    "             (mesh units) and kink (degrees) residuals are divided (defaults\n"
    "             1e-3 of the mean edge and 0.115 deg)\n"
    "  --no-baseline  skip the one-mold-per-panel baseline (its row)\n"
    "  --gap-tol G --kink-tol DEG [--percentile P]  the fewest molds whose fit\n"
    "             meets both at every seam sample (or at the P-th percentile):\n"
    "             a search over the count (docs/panel.md); prints the count, its\n"
    "             Table-1 rows and the curve of molds against gap and kink (JSON\n"
    "             molds_curve, tolerance_search; --out: molds_curve.svg/.png);\n"
    "             exit 1 when no count up to one mold per panel meets them\n"
    "  --intrinsic REF  bendable panels, the paper's intrinsic pipeline: cluster\n"
    "             and fit molds on REF (same connectivity as MESH, which is REF\n"
    "             bent), bend each mold panel onto MESH; rows: the bent panels,\n"
    "             the same mold panels placed rigidly, the rigid fit on REF\n"
    "  --bendable  bendable panels of any MESH: molds of constant Gaussian\n"
    "             curvature (plane, sphere, pseudosphere), clustered by K, each\n"
    "             panel bent from its mold onto MESH; rows as --intrinsic\n"
    "  --layout FILE  panels of several faces: FILE gives each face's panel, a\n"
    "             line \"PANEL\" per face in order or \"FACE,PANEL\"; each panel\n"
    "             must be a disk of faces (wg_mesh_group_faces); works with\n"
    "             every mode (with --intrinsic both meshes are grouped)\n"
    "  --strain-tol E  the largest strain the material takes (default 1e-3):\n"
    "             panels that need more are counted and warned about\n"
    "             (JSON strain_max, strain_median, over_strain; --out: strains.csv)\n"
    "  --units mm|cm|m|in|ft  the mesh's length unit: labels the figures in the\n"
    "             text, the JSON (key units), the pictures and report.html; no\n"
    "             figure changes\n"
    "  --json     print the report as one JSON object (keys panels, molds,\n"
    "             gap_median, gap_max, kink_median_deg, kink_max_deg,\n"
    "             seam_samples, converged, stop_reason, baseline {same\n"
    "             keys}, ...)\n"
    "  Exit status 1 with a warning when the joint fit did not converge, the\n"
    "  mesh folds or has no seams, or the largest gap or kink is over 100x the\n"
    "  fit's tolerance (the result is still printed and written), 2 for a bad\n"
    "  argument or file.\n";


/* --intrinsic and --bendable: in wg_bent.c. */
static int wgbp_run(const char *mesh_path, const char *ref_path,
                   const char *layout, const wg_panel_options *po,
                   double strain_tol, const char *dir, int json,
                   const char *units);

/* --layout FILE: the panel of every face, one line each, "PANEL" (the
 * lines in face order) or "FACE,PANEL" (or separated by spaces); '#'
 * comments and a header line that is not a number are skipped. The mesh
 * is replaced by its grouped mesh (wg_mesh_group_faces). Exit status 0,
 * or 2 with one line naming the file, the line and the problem. */
static int wgp_apply_layout(const char *path, wg_mesh **m) {
  FILE *f = fopen(path, "r");
  char line[256];
  long ln = 0;
  int n = (*m)->num_faces, next = 0, G = 0, k, *lab;
  wg_mesh *g = NULL;
  wg_error e;
  wg_status s;
  if (!f) {
    fprintf(stderr, "wg panel: %s: cannot read: %s\n", path, strerror(errno));
    return 2;
  }
  lab = (int *)malloc(sizeof(int) * (size_t)(n > 0 ? n : 1));
  for (k = 0; lab && k < n; k++) lab[k] = -1;
  while (lab && fgets(line, sizeof line, f)) {
    char *p = line, *q;
    long a, b = -1;
    ln++;
    while (*p == ' ' || *p == '\t') p++;
    if (*p == '#' || *p == '\n' || *p == '\r' || !*p) continue;
    a = strtol(p, &q, 10);
    if (q == p) {
      if (ln == 1) continue; /* a header */
      fprintf(stderr, "wg panel: %s:%ld: expected a panel number\n", path, ln);
      goto bad;
    }
    p = q;
    while (*p == ' ' || *p == '\t' || *p == ',') p++;
    if (*p && *p != '\n' && *p != '\r' && *p != '#') {
      b = strtol(p, &q, 10);
      if (q == p) {
        fprintf(stderr, "wg panel: %s:%ld: expected FACE,PANEL\n", path, ln);
        goto bad;
      }
    }
    if (b < 0) { /* one number: the next face's panel */
      b = a;
      a = next;
    }
    if (a < 0 || a >= n || b < 0 || b >= n) {
      fprintf(stderr, "wg panel: %s:%ld: face %ld or panel %ld outside [0, %d)\n",
              path, ln, a, b, n);
      goto bad;
    }
    lab[a] = (int)b;
    next = (int)a + 1;
    if (b + 1 > G) G = (int)b + 1;
  }
  fclose(f);
  f = NULL;
  if (!lab) {
    fprintf(stderr, "wg panel: %s: out of memory\n", path);
    return 2;
  }
  for (k = 0; k < n; k++)
    if (lab[k] < 0) {
      fprintf(stderr, "wg panel: %s: face %d has no panel (%d faces)\n", path, k,
              n);
      goto bad;
    }
  s = wg_mesh_group_faces(*m, lab, G, &g, &e);
  if (s != WG_OK) {
    fprintf(stderr, "wg panel: %s: %s\n", path, e.what);
    goto bad;
  }
  free(lab);
  wg_mesh_free(*m);
  *m = g;
  return 0;
bad:
  if (f) fclose(f);
  free(lab);
  return 2;
}

/* One line on stderr: the file and why; exit status 2. */
static int wgp_cannot_write(const char *cmd, const char *path) {
  fprintf(stderr, "wg %s: %s: cannot write: %s\n", cmd, path, strerror(errno));
  return 2;
}

/* Open DIR/name for writing (DIR made by wgc_prepare_out_dir, its name
 * short enough for path). */
static FILE *wgp_open(const char *dir, const char *name, char *path,
                      size_t size) {
  snprintf(path, size, "%s/%s", dir, name);
  return fopen(path, "wb");
}

static void wgp_json_report(FILE *f, const wg_seam_report *r) {
  fprintf(f, "\"panels\": %d, \"molds\": %d, \"gap_median\": ", r->panels,
          r->molds);
  wgc_json_num(f, r->gap_median);
  fputs(", \"gap_max\": ", f);
  wgc_json_num(f, r->gap_max);
  fputs(", \"kink_median_deg\": ", f);
  wgc_json_num(f, r->kink_median_deg);
  fputs(", \"kink_max_deg\": ", f);
  wgc_json_num(f, r->kink_max_deg);
  fprintf(f, ", \"seam_samples\": %d, \"gap_mean\": ", r->seam_samples);
  wgc_json_num(f, r->gap_mean);
  fputs(", \"kink_mean_deg\": ", f);
  wgc_json_num(f, r->kink_mean_deg);
  fputs(", \"ref_rms\": ", f);
  wgc_json_num(f, r->ref_rms);
  fputs(", \"ref_max\": ", f);
  wgc_json_num(f, r->ref_max);
  fputs(", \"cost\": ", f);
  wgc_json_num(f, r->cost);
}

/* The joint fit converged: it ran, succeeded and stopped on a convergence
 * test (not on its iteration cap). No joint fit asked for: converged. */
static int wgp_converged(const wg_panel_result *r) {
  if (r->lm_iterations == 0 && r->lm_stop == WG_LM_STOP_NONE &&
      r->lm_status == WG_OK)
    return 1;
  return r->lm_status == WG_OK && wg_lm_stop_converged(r->lm_stop);
}

/* A result far outside the joint fit's own tolerances is a failed paneling
 * even when the fit converged (a crease, a mesh too coarse for its molds):
 * a largest gap or kink over 100 times its tolerance (at the defaults a
 * tenth of the mean edge, 11.5 deg). Warns and returns exit status 1. */
#define WGP_FAR_OUTSIDE 100.0
static int wgp_warn_far(const wg_panel_result *r) {
  double kt = r->tol_kink * 45.0 / atan(1.0);
  const wg_seam_report *s = &r->report;
  if (!(s->gap_max > WGP_FAR_OUTSIDE * r->tol_gap) &&
      !(s->kink_max_deg > WGP_FAR_OUTSIDE * kt))
    return 0;
  fprintf(stderr,
          "wg panel: warning: the result is far outside the fit's tolerances: "
          "largest gap %g (%.0fx the gap tolerance %g), largest kink %g deg "
          "(%.0fx the kink tolerance %g deg); the result is reported and "
          "written anyway\n",
          s->gap_max, s->gap_max / r->tol_gap, r->tol_gap, s->kink_max_deg,
          s->kink_max_deg / kt, kt);
  return 1;
}

/* The warning for a fit that did not converge; returns exit status 1. */
static int wgp_warn(const wg_panel_result *r) {
  if (r->lm_status != WG_OK)
    fprintf(stderr,
            "wg panel: warning: the joint fit failed (%s); the per-cluster "
            "fit is reported and written\n",
            wg_status_string(r->lm_status));
  else
    fprintf(stderr,
            "wg panel: warning: the joint fit did not converge (stopped on "
            "%s after %d iterations); the result is reported and written "
            "anyway\n",
            wg_lm_stop_string(r->lm_stop), r->lm_iterations);
  return 1;
}

/* The report as JSON without the closing brace (wgp_json closes it; the
 * tolerance search adds its keys first). */
static void wgp_json_open(FILE *f, const wg_panel_result *r, const char *units) {
  int i;
  fputs("{", f);
  wgp_json_report(f, &r->report);
  if (units)
    fprintf(f, ", \"units\": \"%s\"", units);
  else
    fputs(", \"units\": null", f);
  fprintf(f, ", \"converged\": %s, \"stop_reason\": \"%s\"",
          wgp_converged(r) ? "true" : "false",
          r->lm_status != WG_OK ? "failed" : wg_lm_stop_string(r->lm_stop));
  fprintf(f, ", \"shape\": \"%s\"",
          r->shape == WG_MOLD_PARABOLOID ? "paraboloid" : "cubic");
  fputs(", \"cluster_spread_rms\": ", f);
  wgc_json_num(f, r->cluster_spread_rms);
  fputs(", \"cluster_spread_max\": ", f);
  wgc_json_num(f, r->cluster_spread_max);
  fprintf(f, ", \"lm_iterations\": %d, \"seconds\": ", r->lm_iterations);
  wgc_json_num(f, r->seconds_setup + r->seconds_cluster + r->seconds_initial +
                      r->seconds_joint + r->seconds_baseline);
  fputs(", \"gap_bin_width\": ", f);
  wgc_json_num(f, r->report.gap_bin_width);
  fputs(", \"gap_hist\": [", f);
  for (i = 0; i < WG_PANEL_HIST_BINS; i++)
    fprintf(f, "%s%d", i ? ", " : "", r->report.gap_hist[i]);
  fputs("], \"kink_bin_width_deg\": ", f);
  wgc_json_num(f, r->report.kink_bin_width_deg);
  fputs(", \"kink_hist\": [", f);
  for (i = 0; i < WG_PANEL_HIST_BINS; i++)
    fprintf(f, "%s%d", i ? ", " : "", r->report.kink_hist[i]);
  fputs("], \"initial\": {", f);
  wgp_json_report(f, &r->initial);
  fputs("}, \"baseline\": ", f);
  if (r->have_baseline) {
    fputs("{", f);
    wgp_json_report(f, &r->baseline);
    fputs("}", f);
  } else {
    fputs("null", f);
  }
}


/* molds_curve.svg and .png: the probed counts' largest gap and kink at
 * the percentile over their tolerances, the dashed line at 1 the bar. */
static int wgp_curve_plot(const char *cmd, const char *dir,
                          const wg_molds_search_report *q,
                          const wg_molds_search_options *so) {
  double x[WG_MOLDS_CURVE_MAX], g[WG_MOLDS_CURVE_MAX], k[WG_MOLDS_CURVE_MAX];
  char path[WGC_PATH_MAX], title[160], *svg = NULL;
  wg_plot_series sr[2];
  wg_plot_options o;
  wg_image *im = NULL;
  wg_error e;
  size_t len = 0;
  int i;
  wg_status st;
  for (i = 0; i < q->curve_points; i++) {
    x[i] = q->curve_molds[i];
    g[i] = q->curve_gap[i] / so->gap_tol;
    k[i] = q->curve_kink_deg[i] / so->kink_tol_deg;
  }
  memset(sr, 0, sizeof sr);
  memset(&o, 0, sizeof o);
  memset(&e, 0, sizeof e);
  sr[0].x = sr[1].x = x;
  sr[0].n = sr[1].n = q->curve_points;
  sr[0].y = g;
  sr[1].y = k;
  sr[0].label = "gap / gap tolerance";
  sr[1].label = "kink / kink tolerance";
  snprintf(title, sizeof title, "molds against gap and kink (percentile %g): "
           "%d molds %s", so->percentile > 0 ? so->percentile : 100.0, q->molds,
           q->met ? "meet both" : "(none meets)");
  o.title = title;
  o.x_label = "molds";
  o.y_label = "measured / tolerance";
  o.tolerance = 1.0;
  o.has_tolerance = 1;
  st = wg_plot_lines_svg(800, 500, sr, 2, &o, NULL, 0, &len, &e);
  if (st == WG_OK && !(svg = (char *)malloc(len + 1))) st = WG_ERR_NOMEM;
  if (st == WG_OK) st = wg_plot_lines_svg(800, 500, sr, 2, &o, svg, len + 1, &len, &e);
  if (st == WG_OK) {
    FILE *f = wgf_open(cmd, dir, "molds_curve.svg");
    int bad;
    if (!f) {
      free(svg);
      return 2;
    }
    bad = fwrite(svg, 1, len, f) != len;
    if (wgf_close(cmd, dir, "molds_curve.svg", f, !bad)) {
      free(svg);
      return 2;
    }
  }
  free(svg);
  if (st == WG_OK) st = wg_image_create(800, 500, NULL, &im, &e);
  if (st == WG_OK) st = wg_plot_lines(im, sr, 2, &o, &e);
  snprintf(path, sizeof path, "%s/molds_curve.png", dir);
  if (st == WG_OK) st = wg_image_write_png(im, NULL, path, &e);
  wg_image_free(im);
  return st == WG_OK ? 0 : wgc_fail(cmd, st, &e);
}

/* The search's JSON keys (after the report's): molds_curve and
 * tolerance_search. */
static void wgp_json_search(FILE *f, const wg_molds_search_report *q,
                            const wg_molds_search_options *so) {
  int i;
  fputs(", \"molds_curve\": [", f);
  for (i = 0; i < q->curve_points; i++) {
    fprintf(f, "%s[%d, ", i ? ", " : "", q->curve_molds[i]);
    wgc_json_num(f, q->curve_gap[i]);
    fputs(", ", f);
    wgc_json_num(f, q->curve_kink_deg[i]);
    fputs("]", f);
  }
  fprintf(f, "], \"tolerance_search\": {\"met\": %s, \"molds\": %d, "
          "\"gap_tol\": ", q->met ? "true" : "false", q->molds);
  wgc_json_num(f, so->gap_tol);
  fputs(", \"kink_tol_deg\": ", f);
  wgc_json_num(f, so->kink_tol_deg);
  fputs(", \"percentile\": ", f);
  wgc_json_num(f, so->percentile > 0 ? so->percentile : 100.0);
  fputs(", \"gap\": ", f);
  wgc_json_num(f, q->gap);
  fputs(", \"kink_deg\": ", f);
  wgc_json_num(f, q->kink_deg);
  fprintf(f, ", \"probes\": %d, \"full_fits\": %d, \"seconds\": ", q->probes,
          q->full_fits);
  wgc_json_num(f, q->seconds);
  fputs("}", f);
}

static void wgp_print_search(const wg_molds_search_report *q,
                             const wg_molds_search_options *so, int n) {
  int i;
  double pct = so->percentile > 0 ? so->percentile : 100.0;
  if (q->met)
    printf("fewest molds: %d meet gap <= %g and kink <= %g deg at the %g-th "
           "percentile (gap %.4g, kink %.4g deg)\n", q->molds, so->gap_tol,
           so->kink_tol_deg, pct, q->gap, q->kink_deg);
  else
    printf("fewest molds: none up to %d (one per panel) meets gap <= %g and "
           "kink <= %g deg at the %g-th percentile\n", n, so->gap_tol,
           so->kink_tol_deg, pct);
  printf("searched %d probes and %d full fits in %.1f s:\nmolds gap kink_deg\n",
         q->probes, q->full_fits, q->seconds);
  for (i = 0; i < q->curve_points; i++)
    printf("%d %.6g %.6g\n", q->curve_molds[i], q->curve_gap[i],
           q->curve_kink_deg[i]);
}

/* panels.ply: every panel with its own corners (so that a viewer shows
 * each in its mold's colour, with no colour bleeding over a seam), a
 * colour per vertex and per face from the palette. ASCII PLY (Turk 1994);
 * coordinates %.17g. 0, or exit status 2 (printed). */
static int wgp_panels_ply(const char *cmd, const char *dir, const wg_mesh *m,
                          const wg_panel_result *r) {
  int p, k, n = m->face_offsets[m->num_faces], ok;
  FILE *f = wgf_open(cmd, dir, "panels.ply");
  if (!f) return 2;
  ok = fprintf(f, "ply\nformat ascii 1.0\ncomment %d panels on %d molds (wg "
               "panel): each panel its own corners, coloured by its mold\n"
               "element vertex %d\nproperty double x\nproperty double y\n"
               "property double z\nproperty uchar red\nproperty uchar green\n"
               "property uchar blue\nelement face %d\n"
               "property list uchar int vertex_indices\nproperty uchar red\n"
               "property uchar green\nproperty uchar blue\nend_header\n",
               r->num_panels, r->num_molds, n, m->num_faces) > 0;
  for (p = 0; ok && p < m->num_faces; p++) {
    unsigned char c[3];
    wg_palette_color(r->labels[p], c);
    for (k = m->face_offsets[p]; ok && k < m->face_offsets[p + 1]; k++) {
      const double *x = m->positions + 3 * m->face_vertices[k];
      ok = fprintf(f, "%.17g %.17g %.17g %d %d %d\n", x[0], x[1], x[2], c[0],
                   c[1], c[2]) > 0;
    }
  }
  for (p = 0; ok && p < m->num_faces; p++) {
    unsigned char c[3];
    wg_palette_color(r->labels[p], c);
    ok = fprintf(f, "%d", m->face_offsets[p + 1] - m->face_offsets[p]) > 0;
    for (k = m->face_offsets[p]; ok && k < m->face_offsets[p + 1]; k++)
      ok = fprintf(f, " %d", k) > 0;
    ok = ok && fprintf(f, " %d %d %d\n", c[0], c[1], c[2]) > 0;
  }
  return wgf_close(cmd, dir, "panels.ply", f, ok);
}

/* Every output file; returns 0 or the exit status 2 (message printed). */
static int wgp_write_outputs(const wgh_info *in, const char *dir,
                             const wg_mesh *m, const wg_panel_result *r,
                             const wgpic_costs *costs) {
  const char *cmd = in->cmd;
  char path[WGC_PATH_MAX];
  FILE *f;
  int i, p, j, g = 5;
  if ((i = wgp_panels_ply(cmd, dir, m, r)) != 0) return i;
  f = wgp_open(dir, "labels.csv", path, sizeof path);
  if (!f) return wgp_cannot_write(cmd, path);
  fputs("panel,mold\n", f);
  for (p = 0; p < r->num_panels; p++) fprintf(f, "%d,%d\n", p, r->labels[p]);
  fclose(f);
  f = wgp_open(dir, "report.json", path, sizeof path);
  if (!f) return wgp_cannot_write(cmd, path);
  wgp_json_open(f, r, in->units_given ? in->units : NULL);
  if (in->search) wgp_json_search(f, in->search, in->search_options);
  fputs("}\n", f);
  fclose(f);
  if ((i = wgpic_write_all(cmd, dir, m, r, costs, in->units)) != 0) return i;
  if ((i = wgf_write_all(cmd, dir, m, r)) != 0) return i;
  if ((i = wgh_write_html(dir, in, m, r)) != 0) return i;
  /* the fitted panels: a g x g grid of points on each, one group each */
  f = wgp_open(dir, "panels.obj", path, sizeof path);
  if (!f) return wgp_cannot_write(cmd, path);
  fprintf(f, "# %d fitted panels on %d molds (wg panel)\nmtllib panels.mtl\n",
          r->num_panels, r->num_molds);
  for (p = 0; p < r->num_panels; p++)
    for (j = 0; j < g; j++)
      for (i = 0; i < g; i++) {
        double X[3];
        wg_panel_point(r, p, (double)i / (g - 1), (double)j / (g - 1), X);
        fprintf(f, "v %.9g %.9g %.9g\n", X[0], X[1], X[2]);
      }
  for (p = 0; p < r->num_panels; p++) {
    long base = (long)p * g * g + 1;
    fprintf(f, "g panel%d_mold%d\nusemtl mold%d\n", p, r->labels[p], r->labels[p]);
    for (j = 0; j + 1 < g; j++)
      for (i = 0; i + 1 < g; i++)
        fprintf(f, "f %ld %ld %ld %ld\n", base + j * g + i,
                base + j * g + i + 1, base + (j + 1) * g + i + 1,
                base + (j + 1) * g + i);
  }
  if (fclose(f) != 0) return wgp_cannot_write(cmd, path);
  return 0;
}

/* The --units labels the tool knows (a label only: no figure changes). */
static int wgp_known_units(const char *u) {
  static const char *const known[] = {"mm", "cm", "m", "in", "ft"};
  size_t i;
  for (i = 0; i < sizeof known / sizeof known[0]; i++)
    if (strcmp(u, known[i]) == 0) return 1;
  return 0;
}

static void wgp_print_rows(const wg_panel_result *r) {
  printf("molds panels gap_median gap_max kink_median_deg kink_max_deg\n");
  printf("%d %d %.6g %.6g %.6g %.6g\n", r->report.molds, r->report.panels,
         r->report.gap_median, r->report.gap_max, r->report.kink_median_deg,
         r->report.kink_max_deg);
  if (r->have_baseline)
    printf("%d %d %.6g %.6g %.6g %.6g\n", r->baseline.molds,
           r->baseline.panels, r->baseline.gap_median, r->baseline.gap_max,
           r->baseline.kink_median_deg, r->baseline.kink_max_deg);
}

static int wg_cmd_panel(int argc, char **argv) {
  const char *mesh_path = NULL, *dir = NULL, *units = NULL, *ref = NULL;
  const char *layout = NULL;
  int json = 0, i, rc = 0, bendable = 0;
  double strain_tol = 0;
  wgpic_costs costs = {NULL, 0, 0, 0, 0, 0};
  wg_panel_options o;
  wg_molds_search_options so;
  wg_molds_search_report sq;
  int search = 0;
  wg_mesh *m = NULL;
  wg_panel_result *r = NULL;
  wg_curvature *cv = NULL;
  wg_error e;
  wg_status s;
  memset(&o, 0, sizeof o);
  memset(&so, 0, sizeof so);
  memset(&sq, 0, sizeof sq);
  for (i = 1; i < argc; i++) {
    if (wgc_is_help(argv[i])) {
      fputs(wgp_usage_text, stdout);
      fputs(wgp_usage_text2, stdout);
      return 0;
    } else if (strcmp(argv[i], "--molds") == 0) {
      if (i + 1 >= argc || !wgc_parse_int(argv[i + 1], 1, 2147483647, &o.molds)) {
        const char *v = i + 1 < argc ? argv[i + 1] : "";
        size_t k = v[0] == '+' ? 1 : 0;
        while (v[k] >= '0' && v[k] <= '9') k++;
        if (v[0] && !v[k] && strspn(v, "+0") < strlen(v))
          return wgc_usage("panel", "--molds %s is more than any mesh has panels",
                           v);
        return wgc_usage("panel", "--molds needs a positive integer");
      }
      i++;
    } else if (strcmp(argv[i], "--shape") == 0) {
      if (i + 1 >= argc)
        return wgc_usage("panel", "--shape needs paraboloid or cubic");
      if (strcmp(argv[i + 1], "paraboloid") == 0)
        o.shape = WG_MOLD_PARABOLOID;
      else if (strcmp(argv[i + 1], "cubic") == 0)
        o.shape = WG_MOLD_CUBIC;
      else
        return wgc_usage("panel", "unknown shape '%s' (paraboloid or cubic)",
                         argv[i + 1]);
      i++;
    } else if (strcmp(argv[i], "--out") == 0) {
      if (i + 1 >= argc || !argv[i + 1][0])
        return wgc_usage("panel", "--out needs a directory");
      dir = argv[++i];
    } else if (strcmp(argv[i], "--iterations") == 0) {
      if (i + 1 >= argc || !wgc_parse_int(argv[i + 1], 0, 1000000, &o.max_iterations))
        return wgc_usage("panel", "--iterations needs an integer 0 to 1000000 "
                         "(0: none, only the per-cluster fit)");
      if (o.max_iterations == 0) o.max_iterations = -1;
      i++;
    } else if (strcmp(argv[i], "--anderson") == 0) {
      if (i + 1 >= argc || !wgc_parse_int(argv[i + 1], 0, 8, &o.anderson))
        return wgc_usage("panel", "--anderson needs an integer 0 to 8 (the "
                         "depth; 0: off)");
      i++;
    } else if (strcmp(argv[i], "--linear-solver") == 0) {
      static const char *const names[] = {"auto", "cholesky", "pcg"};
      int k = 0;
      while (i + 1 < argc && k < 3 && strcmp(argv[i + 1], names[k]) != 0) k++;
      if (i + 1 >= argc || k == 3)
        return wgc_usage("panel", "--linear-solver needs auto, cholesky or "
                         "pcg");
      o.linear_solver = (wg_lm_linear)k;
      i++;
    } else if (strcmp(argv[i], "--seed") == 0) {
      int seed;
      if (i + 1 >= argc || !wgc_parse_int(argv[i + 1], 0, 2147483647, &seed))
        return wgc_usage("panel", "--seed needs an integer 0 to 2147483647");
      o.seed = (uint64_t)seed;
      i++;
    } else if (strcmp(argv[i], "--tol-gap") == 0 || strcmp(argv[i], "--tol-kink") == 0) {
      double v;
      int kink = argv[i][6] == 'k';
      if (i + 1 >= argc || !wgc_parse_double(argv[i + 1], &v) || !(v > 0.0) ||
          (kink && v >= 90.0))
        return wgc_usage("panel", "%s needs a number > 0%s", argv[i],
                         kink ? " and < 90 (degrees)" : " (mesh units)");
      if (kink)
        o.tol_kink = v * atan(1.0) / 45.0;
      else
        o.tol_gap = v;
      i++;
    } else if (strcmp(argv[i], "--no-baseline") == 0) {
      o.skip_baseline = 1;
    } else if (strcmp(argv[i], "--gap-tol") == 0 || strcmp(argv[i], "--kink-tol") == 0 ||
               strcmp(argv[i], "--percentile") == 0) {
      double v;
      int which = argv[i][2] == 'g' ? 0 : argv[i][2] == 'k' ? 1 : 2;
      if (i + 1 >= argc || !wgc_parse_double(argv[i + 1], &v) || !(v > 0.0) ||
          (which == 1 && v >= 90.0) || (which == 2 && v > 100.0))
        return wgc_usage("panel", "%s needs a number > 0%s", argv[i],
                         which == 0 ? " (mesh units)" : which == 1
                             ? " and < 90 (degrees)" : " and <= 100");
      if (which == 0) so.gap_tol = v;
      else if (which == 1) so.kink_tol_deg = v;
      else so.percentile = v;
      i++;
    } else if (strcmp(argv[i], "--intrinsic") == 0) {
      if (i + 1 >= argc || !argv[i + 1][0])
        return wgc_usage("panel", "--intrinsic needs the reference mesh");
      ref = argv[++i];
    } else if (strcmp(argv[i], "--layout") == 0) {
      if (i + 1 >= argc || !argv[i + 1][0])
        return wgc_usage("panel", "--layout needs a file (a panel per face)");
      layout = argv[++i];
    } else if (strcmp(argv[i], "--bendable") == 0) {
      bendable = 1;
    } else if (strcmp(argv[i], "--strain-tol") == 0) {
      if (i + 1 >= argc || !wgc_parse_double(argv[i + 1], &strain_tol) ||
          !(strain_tol > 0.0) || !(strain_tol < 1.0))
        return wgc_usage("panel", "--strain-tol needs a number > 0 and < 1 "
                         "(a relative change of length)");
      i++;
    } else if (strcmp(argv[i], "--units") == 0) {
      if (i + 1 >= argc || !wgp_known_units(argv[i + 1]))
        return wgc_usage("panel", "--units needs mm, cm, m, in or ft");
      units = argv[++i];
    } else if (strcmp(argv[i], "--json") == 0) {
      json = 1;
    } else if (argv[i][0] == '-' && argv[i][1]) {
      return wgc_usage("panel", "unknown option '%s'", argv[i]);
    } else if (!mesh_path) {
      mesh_path = argv[i];
    } else {
      return wgc_usage("panel", "more than one mesh ('%s')", argv[i]);
    }
  }
  if (!mesh_path) return wgc_usage("panel", "no mesh given");
  search = so.gap_tol > 0 || so.kink_tol_deg > 0;
  if (search && !(so.gap_tol > 0 && so.kink_tol_deg > 0))
    return wgc_usage("panel", "--gap-tol and --kink-tol go together");
  if (so.percentile > 0 && !search)
    return wgc_usage("panel", "--percentile needs --gap-tol and --kink-tol");
  if (search && o.molds)
    return wgc_usage("panel", "--molds and --gap-tol/--kink-tol exclude each "
                     "other (the search finds the count)");
  if (ref && bendable)
    return wgc_usage("panel", "--intrinsic and --bendable exclude each other");
  if ((ref || bendable) && search)
    return wgc_usage("panel", "--gap-tol/--kink-tol work with rigid panels "
                     "only (not with --intrinsic or --bendable)");
  if (strain_tol > 0 && !ref && !bendable)
    return wgc_usage("panel", "--strain-tol needs --intrinsic or --bendable");
  if (ref || bendable)
    return wgbp_run(mesh_path, ref, layout, &o, strain_tol, dir, json, units);
  s = wgc_read_mesh(mesh_path, &m, &e);
  if (s != WG_OK) return wgc_fail("panel", s, &e);
  if (layout && (rc = wgp_apply_layout(layout, &m)) != 0) {
    wg_mesh_free(m);
    return rc;
  }
  if (dir && (rc = wgc_prepare_out_dir("panel", dir)) != 0) {
    wg_mesh_free(m);
    return rc;
  }
  if (o.molds > m->num_faces) {
    fprintf(stderr, "wg panel: %s: --molds %d exceeds the %d panels\n",
            mesh_path, o.molds, m->num_faces);
    wg_mesh_free(m);
    return 2;
  }
  /* progress on a terminal only (never mixed into --json on stdout) */
  costs.tty = WGC_STDERR_IS_TTY();
  if (costs.tty)
    fprintf(stderr, "wg panel: %s: %d panels; curvature, clustering, "
            "per-cluster fits, then the joint fit%s\n", mesh_path, m->num_faces,
            search ? "s of the mold-count search" : "");
  /* features: the curvature section's per-face means of k1 and k2 (the
     panel section's own local fits when that fails) */
  if (costs.tty) fprintf(stderr, "wg panel: curvature of the faces\n");
  if (wg_curvature_faces(m, NULL, &cv, NULL) == WG_OK) {
    o.face_k1 = cv->mean_k1;
    o.face_k2 = cv->mean_k2;
  }
  o.progress = wgpic_record_cost;
  o.progress_user = &costs;
  if (costs.tty) {
    o.baseline_progress = wgpic_baseline_line;
    fprintf(stderr, "wg panel: setup, every panel alone, clustering and "
            "per-cluster fits\n");
  }
  if (search) {
    so.panel = o;
    s = wg_panel_fewest_molds(m, &so, &r, &sq, &e);
  } else {
    s = wg_panel_solve(m, &o, &r, &e);
  }
  wg_curvature_free(cv);
  if (costs.tty)
    fprintf(stderr, "\nwg panel: fitted%s\n",
            o.skip_baseline ? "" : " (and one mold per panel, the baseline)");
  if (s != WG_OK) {
    rc = wgc_fail("panel", s, &e);
    wg_mesh_free(m);
    free(costs.cost);
    return rc;
  }
  if (json) {
    wgp_json_open(stdout, r, units);
    if (search) wgp_json_search(stdout, &sq, &so);
    fputs("}\n", stdout);
  } else {
    wgp_print_rows(r);
    if (units) printf("gaps and distances in %s, kinks in degrees\n", units);
    if (search) wgp_print_search(&sq, &so, m->num_faces);
  }
  if (dir) {
    wgh_info info;
    info.input = mesh_path;
    info.units = units ? units : "mesh units";
    info.units_given = units != NULL;
    info.cmd = "panel";
    info.search = search ? &sq : NULL;
    info.search_options = &so;
    if (search) rc = wgp_curve_plot("panel", dir, &sq, &so);
    if (!rc) rc = wgp_write_outputs(&info, dir, m, r, &costs);
    if (!rc && !json)
      printf("wrote %s/panels.ply labels.csv report.json gaps.svg kinks.svg "
             "panels.obj panels.png zebra.png gaps.png kinks.png lm.png\n"
             "  molds.csv panels.csv footprints.csv seams.csv panels.mtl "
             "report.html%s\n",
             dir, search ? " molds_curve.svg molds_curve.png" : "");
  }
  if (!rc && search && !sq.met) {
    fprintf(stderr, "wg panel: warning: no mold count up to %d (one per panel) "
            "meets gap <= %g and kink <= %g deg; the fit at %d is reported\n",
            m->num_faces, so.gap_tol, so.kink_tol_deg, sq.molds);
    rc = 1;
  }
  if (!rc && !wgp_converged(r)) rc = wgp_warn(r);
  if (!rc && wgc_warn_input("panel", mesh_path, m)) rc = 1;
  if (!rc && wgp_warn_far(r)) rc = 1;
  free(costs.cost);
  wg_panel_result_free(r);
  wg_mesh_free(m);
  return rc;
}
