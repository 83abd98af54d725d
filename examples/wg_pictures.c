/* The pictures of wg panel --out and wg demo (the picture section,
 * docs/picture.md): panels.png (the panels coloured by mold, outlined),
 * zebra.png (zebra stripes over the fitted panels, the shared molds beside
 * one mold per panel: every kink shows as a break in the stripes),
 * gaps.png and kinks.png with gaps.svg and kinks.svg (the seam
 * histograms, median and tolerance marked; the same plot twice), lm.png
 * (the joint fit's cost against iterations). */

/* The fitted panels ids[0..n) as one unwelded mesh: a g x g grid of
 * points on each panel (its own vertices, so that shading and zebra see
 * every seam), from the shared molds or (baseline) from each panel's own
 * mold. */
static wg_status wgpic_fitted_mesh(const wg_panel_result *r, const int *ids,
                                   int n, int baseline, int g, wg_mesh **out,
                                   wg_error *e) {
  size_t nv = (size_t)n * g * g, nq = (size_t)n * (g - 1) * (g - 1);
  double *pos = (double *)malloc(sizeof(double) * 3 * nv);
  int *fv = (int *)malloc(sizeof(int) * 4 * nq), p, i, j, q = 0;
  wg_status s;
  *out = NULL;
  if (!pos || !fv) {
    free(pos);
    free(fv);
    return WG_ERR_NOMEM;
  }
  for (p = 0; p < n; p++)
    for (j = 0; j < g; j++)
      for (i = 0; i < g; i++) {
        double *X = pos + 3 * ((size_t)p * g * g + (size_t)j * g + i);
        double u = (double)i / (g - 1), v = (double)j / (g - 1);
        if (baseline)
          wg_panel_point_baseline(r, ids[p], u, v, X);
        else
          wg_panel_point(r, ids[p], u, v, X);
      }
  for (p = 0; p < n; p++)
    for (j = 0; j + 1 < g; j++)
      for (i = 0; i + 1 < g; i++, q++) {
        int b = p * g * g + j * g + i;
        fv[4 * q] = b;
        fv[4 * q + 1] = b + 1;
        fv[4 * q + 2] = b + g + 1;
        fv[4 * q + 3] = b + g;
      }
  s = wg_mesh_create_quads(pos, (int)nv, fv, (int)nq, NULL, out, e);
  free(pos);
  free(fv);
  return s;
}

/* The panels near the seam sample with the largest kink (centroids
 * within 3.5 mean panel diameters): their ids into ids (count returned),
 * the kink in degrees into *kink. */
static int wgpic_worst_region(const wg_panel_result *r, int *ids, double *kink) {
  int i, k, n = 0, worst = 0;
  double h = 0.0, p[3];
  for (i = 1; i < r->num_seam_samples; i++)
    if (r->seam_kink[i] > r->seam_kink[worst]) worst = i;
  *kink = r->num_seam_samples ? r->seam_kink[worst] * 45.0 / atan(1.0) : 0.0;
  for (k = 0; k < 3; k++) p[k] = r->num_seam_samples ? r->seam_points[3 * worst + k] : 0.0;
  for (i = 0; i < r->num_panels; i++) {
    const double *c = r->corners + 3 * r->face_offsets[i];
    int m = r->face_offsets[i + 1] - r->face_offsets[i];
    const double *d = c + 3 * (m / 2);
    h += sqrt((c[0] - d[0]) * (c[0] - d[0]) + (c[1] - d[1]) * (c[1] - d[1]) +
              (c[2] - d[2]) * (c[2] - d[2]));
  }
  h /= r->num_panels;
  for (i = 0; i < r->num_panels; i++) {
    int b = r->face_offsets[i], m = r->face_offsets[i + 1] - b, j;
    double c[3] = {0, 0, 0}, d2 = 0;
    for (j = 0; j < m; j++)
      for (k = 0; k < 3; k++) c[k] += r->corners[3 * (b + j) + k] / m;
    for (k = 0; k < 3; k++) d2 += (c[k] - p[k]) * (c[k] - p[k]);
    if (!r->num_seam_samples || d2 <= 3.5 * 3.5 * h * h) ids[n++] = i;
  }
  return n;
}

/* Copy src into dst with its top-left corner at (x0, y0), clipped. */
static void wgpic_blit(wg_image *dst, const wg_image *src, int x0, int y0) {
  int y;
  for (y = 0; y < src->height && y0 + y < dst->height; y++) {
    int w = src->width;
    if (x0 + w > dst->width) w = dst->width - x0;
    if (w <= 0) return;
    memcpy(dst->pixels + 4 * ((size_t)(y0 + y) * dst->width + x0),
           src->pixels + 4 * (size_t)y * src->width, 4 * (size_t)w);
  }
}

static const unsigned char wgpic_ink[4] = {30, 30, 30, 255};

/* panels.png: the input mesh, faces by mold, every panel outlined. */
static wg_status wgpic_panels(const char *path, const wg_mesh *m,
                              const wg_panel_result *r, wg_error *e) {
  wg_image *im = NULL;
  wg_render_options o;
  wg_status s;
  char t[160];
  memset(&o, 0, sizeof o);
  o.face_labels = r->labels;
  o.outline = WG_OUTLINE_FACES;
  s = wg_image_create(1200, 900, NULL, &im, e);
  if (s == WG_OK) s = wg_render_mesh(m, &o, im, e);
  if (s == WG_OK) {
    snprintf(t, sizeof t, "%d panels on %d molds, coloured by mold",
             r->num_panels, r->num_molds);
    wg_image_draw_text(im, 16, 16, 2, wgpic_ink, t);
    s = wg_image_write_png(im, NULL, path, e);
  }
  wg_image_free(im);
  return s;
}

/* One zebra view of the fitted panels ids (shared molds or baseline)
 * with a title, into a w x h image. */
static wg_status wgpic_zebra_view(const wg_panel_result *r, const int *ids,
                                  int n, int baseline, int stripes, int w,
                                  int h, const char *title, wg_image **out,
                                  wg_error *e) {
  wg_mesh *fm = NULL;
  wg_render_options o;
  wg_status s = wgpic_fitted_mesh(r, ids, n, baseline, 9, &fm, e);
  *out = NULL;
  memset(&o, 0, sizeof o);
  o.zebra = 1;
  o.zebra_stripes = stripes;
  if (s == WG_OK) s = wg_image_create(w, h, NULL, out, e);
  if (s == WG_OK) s = wg_render_mesh(fm, &o, *out, e);
  if (s == WG_OK) wg_image_draw_text(*out, 12, 12, 2, wgpic_ink, title);
  wg_mesh_free(fm);
  return s;
}

/* zebra.png: the panels around the seam with the largest kink, under
 * stripes whose period (in reflected angle) is 4 times that kink, so that
 * a normal jump of the largest kink (a reflected jump of twice it) shifts
 * the stripes by half a period: the shared molds (left) beside one mold
 * per panel (right, when there is a baseline), at the same stripes. */
static wg_status wgpic_zebra(const char *path, const wg_panel_result *r,
                             wg_error *e) {
  wg_image *a = NULL, *b = NULL, *all = NULL;
  wg_status s = WG_OK;
  char t[160];
  int two = r->have_baseline, n, stripes;
  int *ids = (int *)malloc(sizeof(int) * (size_t)r->num_panels);
  double kink, period;
  if (!ids) return WG_ERR_NOMEM;
  n = wgpic_worst_region(r, ids, &kink);
  period = 4.0 * kink;
  stripes = period > 0.0 ? (int)floor(30.0 / period + 0.5) : 12;
  stripes = stripes < 6 ? 6 : (stripes > 400 ? 400 : stripes);
  snprintf(t, sizeof t, "zebra at the largest kink (%.3g deg): %d shared molds",
           kink, r->num_molds);
  s = wgpic_zebra_view(r, ids, n, 0, stripes, 800, 640, t, &a, e);
  if (s == WG_OK && two)
    s = wgpic_zebra_view(r, ids, n, 1, stripes, 800, 640,
                         "the same panels, one mold per panel", &b, e);
  if (s == WG_OK) s = wg_image_create(two ? 1600 : 800, 640, NULL, &all, e);
  if (s == WG_OK) {
    wgpic_blit(all, a, 0, 0);
    if (two) wgpic_blit(all, b, 800, 0);
    s = wg_image_write_png(all, NULL, path, e);
  }
  free(ids);
  wg_image_free(a);
  wg_image_free(b);
  wg_image_free(all);
  return s;
}

/* A seam histogram (values times scale) with its median and tolerance,
 * as DIR/NAME.png and DIR/NAME.svg (the same plot). */
static wg_status wgpic_histogram(const char *dir, const char *name,
                                 const double *v, int n, double scale,
                                 double median, double tol, const char *title,
                                 const char *xlabel, wg_error *e) {
  wg_image *im = NULL;
  wg_plot_options o;
  wg_status s;
  char path[WGC_PATH_MAX], *svg = NULL;
  double *x = (double *)malloc(sizeof(double) * (size_t)(n > 0 ? n : 1));
  size_t len = 0;
  int i;
  if (!x) return WG_ERR_NOMEM;
  for (i = 0; i < n; i++) x[i] = v[i] * scale;
  memset(&o, 0, sizeof o);
  o.title = title;
  o.x_label = xlabel;
  o.y_label = "seam samples";
  o.bins = WG_PANEL_HIST_BINS;
  o.marker = median;
  o.has_marker = 1;
  o.tolerance = tol;
  o.has_tolerance = tol > 0.0;
  s = wg_image_create(800, 500, NULL, &im, e);
  if (s == WG_OK) s = wg_plot_histogram(im, x, n, &o, e);
  snprintf(path, sizeof path, "%s/%s.png", dir, name);
  if (s == WG_OK) s = wg_image_write_png(im, NULL, path, e);
  if (s == WG_OK) s = wg_plot_histogram_svg(800, 500, x, n, &o, NULL, 0, &len, e);
  if (s == WG_OK && !(svg = (char *)malloc(len + 1))) s = WG_ERR_NOMEM;
  if (s == WG_OK) s = wg_plot_histogram_svg(800, 500, x, n, &o, svg, len + 1, &len, e);
  if (s == WG_OK) {
    FILE *f;
    snprintf(path, sizeof path, "%s/%s.svg", dir, name);
    f = fopen(path, "wb");
    if (!f || fwrite(svg, 1, len, f) != len) s = WG_ERR_IO;
    if (f && fclose(f) != 0) s = WG_ERR_IO;
    if (s == WG_ERR_IO) {
      size_t k = strlen(path) < sizeof e->file ? strlen(path) : sizeof e->file - 1;
      memcpy(e->file, path, k);
      e->file[k] = '\0';
      snprintf(e->what, sizeof e->what, "cannot write: %s", strerror(errno));
    }
  }
  free(svg);
  wg_image_free(im);
  free(x);
  return s;
}

/* The joint fit's cost after each trial step, gathered by the panel
 * section's progress callback (wgpic_record_cost) for lm.png. */
typedef struct wgpic_costs {
  double *cost;
  int n, cap;
  int tty;         /* 1: a progress line on stderr (a terminal) */
  int fits;        /* joint fits seen (a tolerance search runs several) */
  int last_iter;   /* the previous iteration number */
} wgpic_costs;

static int wgpic_record_cost(const wg_lm_iteration *it, void *user) {
  wgpic_costs *c = (wgpic_costs *)user;
  if (c->tty) { /* one line, rewritten in place */
    if (it->iteration <= c->last_iter || c->fits == 0) c->fits++;
    c->last_iter = it->iteration;
    fprintf(stderr, "\rwg panel: joint fit %d, iteration %d, cost %.6g, "
            "%.1f s   ", c->fits, it->iteration, it->cost, it->seconds);
    fflush(stderr);
  }
  if (c->n == c->cap) {
    int cap = c->cap ? 2 * c->cap : 128;
    double *p = (double *)realloc(c->cost, sizeof(double) * (size_t)cap);
    if (!p) return 0; /* keep what we have; the fit goes on */
    c->cost = p;
    c->cap = cap;
  }
  c->cost[c->n++] = it->cost;
  return 0;
}

/* The baseline's joint fit on a terminal: one line, rewritten in place
 * (below the shared molds' line); its costs are not lm.png's. */
static int wgpic_baseline_line(const wg_lm_iteration *it, void *user) {
  (void)user;
  fprintf(stderr, "%s\rwg panel: baseline (one mold per panel), iteration %d, "
          "cost %.6g, %.1f s   ", it->iteration == 1 ? "\n" : "",
          it->iteration, it->cost, it->seconds);
  fflush(stderr);
  return 0;
}

/* lm.png: the joint fit's cost against iterations, logarithmic. */
static wg_status wgpic_lm_plot(const char *dir, const wgpic_costs *c,
                               wg_error *e) {
  wg_image *im = NULL;
  wg_plot_options o;
  wg_plot_series sr;
  wg_status s;
  char path[WGC_PATH_MAX];
  int i, ok = 1;
  for (i = 0; i < c->n; i++) ok &= c->cost[i] > 0.0;
  memset(&o, 0, sizeof o);
  memset(&sr, 0, sizeof sr);
  o.title = "joint fit of the shared molds: cost after each trial step";
  o.x_label = "iteration";
  o.y_label = "cost (1/2 sum r^2)";
  o.log_y = ok;
  sr.y = c->cost;
  sr.n = c->n;
  sr.label = "cost";
  s = wg_image_create(800, 500, NULL, &im, e);
  if (s == WG_OK) s = wg_plot_lines(im, &sr, 1, &o, e);
  snprintf(path, sizeof path, "%s/lm.png", dir);
  if (s == WG_OK) s = wg_image_write_png(im, NULL, path, e);
  wg_image_free(im);
  return s;
}

/* Every picture of a paneling into dir; 0 or exit status 2 (printed). A
 * result without seams gets no histograms. */
static int wgpic_write_all(const char *cmd, const char *dir, const wg_mesh *m,
                           const wg_panel_result *r, const wgpic_costs *costs,
                           const char *units) {
  char path[WGC_PATH_MAX], t[200], xl[64];
  wg_error e;
  wg_status s;
  const double deg = 45.0 / atan(1.0);
  memset(&e, 0, sizeof e);
  snprintf(path, sizeof path, "%s/panels.png", dir);
  s = wgpic_panels(path, m, r, &e);
  if (s == WG_OK) {
    snprintf(path, sizeof path, "%s/zebra.png", dir);
    s = wgpic_zebra(path, r, &e);
  }
  if (s == WG_OK && r->num_seam_samples > 0) {
    snprintf(t, sizeof t, "gaps: %d molds, %d panels, median %.3g %s, max %.3g %s",
             r->num_molds, r->num_panels, r->report.gap_median, units,
             r->report.gap_max, units);
    snprintf(xl, sizeof xl, "gap (%s)", units);
    s = wgpic_histogram(dir, "gaps", r->seam_gap, r->num_seam_samples, 1.0,
                        r->report.gap_median, r->tol_gap, t, xl, &e);
  }
  if (s == WG_OK && r->num_seam_samples > 0) {
    snprintf(t, sizeof t, "kinks: %d molds, %d panels, median %.3g deg, max %.3g deg",
             r->num_molds, r->num_panels, r->report.kink_median_deg,
             r->report.kink_max_deg);
    s = wgpic_histogram(dir, "kinks", r->seam_kink, r->num_seam_samples, deg,
                        r->report.kink_median_deg, r->tol_kink * deg, t,
                        "kink (deg)", &e);
  }
  if (s == WG_OK && costs && costs->n > 0) s = wgpic_lm_plot(dir, costs, &e);
  if (s != WG_OK) return wgc_fail(cmd, s, &e);
  return 0;
}
