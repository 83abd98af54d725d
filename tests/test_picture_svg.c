/* Tests of the plots as SVG (wg_plot_histogram_svg, wg_plot_lines_svg):
 * the document is well-formed XML (parsed by Python when it is there), the
 * shapes sit where the image version of the same plot puts its pixels
 * (bars, the median and tolerance lines, the markers of a line plot),
 * text is escaped, numbers do not follow the locale, the buffer follows
 * wg_mesh_write_obj_memory's rules, and the rejections are the image
 * functions'. */
#include <locale.h>

#include "wgtest.h"

static const unsigned char bar_red[4] = {200, 30, 30, 255};
static const unsigned char vermillion[4] = {213, 94, 0, 255};
static const unsigned char black[4] = {0, 0, 0, 255};

static unsigned char *pix(const wg_image *img, int x, int y) {
  return img->pixels + 4 * ((size_t)y * (size_t)img->width + (size_t)x);
}
static int is_rgba(const unsigned char *p, const unsigned char c[4]) {
  return p[0] == c[0] && p[1] == c[1] && p[2] == c[2] && p[3] == c[3];
}
static wg_image *image(int w, int h) {
  wg_image *img = NULL;
  if (wg_image_create(w, h, NULL, &img, NULL) != WG_OK) return NULL;
  return img;
}

/* ---- reading the SVG back --------------------------------------------------
 * Just enough of XML for our own output: elements are found by name,
 * attributes by name within the start tag (the text is escaped, so a '>'
 * ends the tag). */

/* The next element <name ...> at or after p, or NULL. */
static const char *next_elem(const char *p, const char *name) {
  size_t n = strlen(name);
  for (; (p = strchr(p, '<')) != NULL; p++)
    if (strncmp(p + 1, name, n) == 0 &&
        (p[1 + n] == ' ' || p[1 + n] == '>' || p[1 + n] == '/'))
      return p;
  return NULL;
}

/* The value of attribute `name` of the element at e (NULL if absent);
 * *len its length. */
static const char *attr(const char *e, const char *name, size_t *len) {
  char key[64];
  const char *end = strchr(e, '>'), *p, *q;
  snprintf(key, sizeof key, " %s=\"", name);
  p = strstr(e, key);
  if (!p || !end || p > end) return NULL;
  p += strlen(key);
  q = strchr(p, '"');
  if (!q) return NULL;
  *len = (size_t)(q - p);
  return p;
}

/* Attribute `name` as a number (-1e300 if absent or not a number). */
static double num(const char *e, const char *name) {
  size_t len;
  const char *v = attr(e, name, &len);
  double d;
  if (!v || wg_parse_double(v, len, &d) != WG_OK) return -1e300;
  return d;
}

/* Whether attribute `name` of the element at e reads `value`. */
static int attr_is(const char *e, const char *name, const char *value) {
  size_t len;
  const char *v = attr(e, name, &len);
  return v && len == strlen(value) && memcmp(v, value, len) == 0;
}

/* The whole document of a histogram or line plot in a new buffer (measured
 * first), or NULL. */
static char *hist_svg(int w, int h, const double *v, int n,
                      const wg_plot_options *o) {
  size_t len = 0, again = 0;
  char *buf;
  if (wg_plot_histogram_svg(w, h, v, n, o, NULL, 0, &len, NULL) != WG_OK)
    return NULL;
  buf = (char *)malloc(len + 1);
  if (buf && (wg_plot_histogram_svg(w, h, v, n, o, buf, len + 1, &again,
                                    NULL) != WG_OK ||
              again != len)) {
    free(buf);
    return NULL;
  }
  return buf;
}
static char *lines_svg(int w, int h, const wg_plot_series *s, int num_series,
                       const wg_plot_options *o) {
  size_t len = 0, again = 0;
  char *buf;
  if (wg_plot_lines_svg(w, h, s, num_series, o, NULL, 0, &len, NULL) != WG_OK)
    return NULL;
  buf = (char *)malloc(len + 1);
  if (buf && (wg_plot_lines_svg(w, h, s, num_series, o, buf, len + 1, &again,
                                NULL) != WG_OK ||
              again != len)) {
    free(buf);
    return NULL;
  }
  return buf;
}

/* ---- well-formed XML ---------------------------------------------------- */

static int save(const char *path, const char *text) {
  FILE *f = fopen(path, "wb");
  size_t n = strlen(text);
  int ok = f && fwrite(text, 1, n, f) == n;
  if (f && fclose(f) != 0) ok = 0;
  return ok;
}

/* Python's XML parser reads every file, each an <svg> root in the SVG
 * namespace with the given size; skipped without python3. */
static void check_well_formed(const char *const *texts, int n) {
  char cmd[4096], path[128];
  int i, rc;
  if (system("command -v python3 > /dev/null 2>&1") != 0) {
    wgt_skip("python3 not found: SVG documents not parsed as XML");
    return;
  }
  snprintf(cmd, sizeof cmd,
           "python3 -c 'import sys, xml.etree.ElementTree as E\n"
           "for f in sys.argv[1:]:\n"
           "  r = E.parse(f).getroot()\n"
           "  assert r.tag == \"{http://www.w3.org/2000/svg}svg\", f\n"
           "  assert int(r.get(\"width\")) >= 120, f\n'");
  for (i = 0; i < n; i++) {
    if (!texts[i]) continue; /* a failed call: counted by the caller */
    snprintf(path, sizeof path, "build/test_picture_svg_%d.svg", i);
    if (!save(path, texts[i])) {
      wgt_skip("cannot write %s (run from the repository root)", path);
      return;
    }
    strcat(cmd, " ");
    strcat(cmd, path);
  }
  strcat(cmd, " > build/test_picture_svg_xml.out 2>&1");
  rc = system(cmd);
  CHECKF(rc == 0, "python3 xml.etree rejects an SVG (build/test_picture_svg_"
                  "*.svg; see build/test_picture_svg_xml.out)");
}

static void test_well_formed(void) {
  static const double v[6] = {1, 2, 2, 3, 40, 0.5};
  static const double xs[4] = {1, 10, 100, 1000}, ys[4] = {3, 1, 2e-6, 5e7};
  wg_plot_options o;
  wg_plot_series s[2];
  const char *texts[4];
  char *a, *b, *c, *d;
  memset(&o, 0, sizeof o);
  o.title = "quotes \" ' and <&> and \x01 control, \xc3\xa9 bytes";
  o.x_label = "x & y";
  o.y_label = "<count>\nsecond line";
  o.has_marker = 1;
  o.marker = 2;
  o.marker_label = "m\"'";
  o.has_tolerance = 1;
  o.tolerance = 3;
  a = hist_svg(400, 300, v, 6, &o);
  o.x_min = 0;
  o.x_max = 10; /* 40 is outside: the "1 outside" label */
  o.scale = 2;
  b = hist_svg(700, 400, v, 6, &o);
  memset(s, 0, sizeof s);
  s[0].x = xs;
  s[0].y = ys;
  s[0].n = 4;
  s[0].label = "a<b>&c";
  s[1].y = ys;
  s[1].n = 3;
  s[1].label = "'second'";
  s[1].rgba[0] = 50;
  s[1].rgba[3] = 100; /* translucent: an opacity */
  memset(&o, 0, sizeof o);
  o.log_x = o.log_y = 1;
  o.x_min = 0.5;
  o.x_max = 2000;
  o.has_tolerance = 1;
  o.tolerance = 1e-3;
  s[1].x = xs;
  c = lines_svg(400, 300, s, 2, &o);
  d = lines_svg(120, 80, s, 1, NULL);
  texts[0] = a;
  texts[1] = b;
  texts[2] = c;
  texts[3] = d;
  CHECK(a && b && c && d);
  CHECK(c && strstr(c, "fill-opacity=\"0.39\"") &&
        strstr(c, "stroke-opacity=\"0.39\""));
  check_well_formed(texts, 4);
  free(a);
  free(b);
  free(c);
  free(d);
}

/* ---- the histogram against its image ---------------------------------------
 */

/* The histogram of test_picture_plot.c: counts 1 2 3 4 8 4 2 1 0 5 in ten
 * bins of [0, 10], a median at 6.6 and a tolerance at 8.5. */
static int hist_data(double *v, wg_plot_options *o) {
  static const int counts[10] = {1, 2, 3, 4, 8, 4, 2, 1, 0, 5};
  int n = 0, b, i;
  for (b = 0; b < 10; b++)
    for (i = 0; i < counts[b]; i++) v[n++] = b + 0.25 + 0.05 * i;
  memset(o, 0, sizeof *o);
  o->x_min = 0.0;
  o->x_max = 10.0;
  o->bins = 10;
  memcpy(o->bar_rgba, bar_red, 4);
  o->has_marker = 1;
  o->marker = 6.6;
  o->has_tolerance = 1;
  o->tolerance = 8.5;
  return n;
}

/* Each bar rect covers exactly the bar's pixels of the image: its columns
 * (neighbours not bar-coloured), its top row; heights in proportion. */
static void check_bars(const char *svg, const wg_image *img) {
  static const int counts[10] = {1, 2, 3, 4, 8, 4, 2, 1, 0, 5};
  const char *e = svg;
  int bars = 0, nonzero[9], b, k = 0;
  double tall = 0.0, h[9];
  for (b = 0; b < 10; b++)
    if (counts[b]) nonzero[k++] = counts[b];
  while ((e = next_elem(e, "rect")) != NULL && bars < 9) {
    int x, y, w;
    if (!attr_is(e++, "fill", "#c81e1e")) continue;
    x = (int)num(e - 1, "x");
    y = (int)num(e - 1, "y");
    w = (int)num(e - 1, "width");
    h[bars] = num(e - 1, "height");
    CHECKF(is_rgba(pix(img, x, y), bar_red) &&
               is_rgba(pix(img, x + w - 1, y), bar_red) &&
               !is_rgba(pix(img, x - 1, y + 1), bar_red) &&
               !is_rgba(pix(img, x + w, y + 1), bar_red) &&
               !is_rgba(pix(img, x, y - 1), bar_red),
           "bar %d: rect x %d..%d from y %d is not the image's bar", bars, x,
           x + w - 1, y);
    if (h[bars] > tall) tall = h[bars];
    bars++;
  }
  CHECKF(bars == 9, "%d bar rects, expected 9 (one bin is empty)", bars);
  for (b = 0; b < bars && b < 9; b++)
    CHECKF(fabs(h[b] - nonzero[b] / 8.0 * tall) <= 1.0,
           "bar %d: height %.0f, expected %.1f", b, h[b],
           nonzero[b] / 8.0 * tall);
}

/* The median: a vermillion rect on the image's vermillion columns. The
 * tolerance: a dashed line centred between the image's two dashed
 * columns, dashes 5 and gaps 3 pixels, from the bottom of the plot area. */
static void check_hist_lines(const char *svg, const wg_image *img) {
  const char *m = next_elem(svg, "rect"), *t = next_elem(svg, "line");
  int first = -1, last = -1, x, dark0 = 0, dark1 = 0, y, top;
  double mx, tx;
  while (m && !attr_is(m, "fill", "#d55e00")) m = next_elem(m + 1, "rect");
  if (!m || !t) {
    CHECKF(0, "no median rect or no tolerance line in the SVG");
    return;
  }
  mx = num(m, "x");
  top = (int)num(m, "y");
  for (x = 0; x < img->width; x++)
    if (is_rgba(pix(img, x, top + 5), vermillion)) {
      if (first < 0) first = x;
      last = x;
    }
  CHECKF(first == (int)mx && last == first + 1 && num(m, "width") == 2.0,
         "median rect at x %.2f (width %.0f), image columns %d..%d", mx,
         num(m, "width"), first, last);
  tx = num(t, "x1");
  x = (int)floor(tx) - 1; /* the two columns left and right of the centre */
  for (y = (int)num(t, "y2"); y < (int)num(t, "y1"); y++) {
    dark0 += is_rgba(pix(img, x, y), black);
    dark1 += is_rgba(pix(img, x + 1, y), black);
  }
  CHECKF(tx == floor(tx) && num(t, "x2") == tx && dark0 == dark1 &&
             dark0 > 0.55 * (num(t, "y1") - num(t, "y2")) &&
             dark0 < 0.7 * (num(t, "y1") - num(t, "y2")) &&
             !is_rgba(pix(img, x - 1, (int)num(t, "y1") - 1), black) &&
             is_rgba(pix(img, x, (int)num(t, "y1") - 1), black),
         "tolerance line at x %.2f: image columns %d, %d have %d, %d dark "
         "rows",
         tx, x, x + 1, dark0, dark1);
  CHECK(attr_is(t, "stroke-dasharray", "5 3") && num(t, "stroke-width") == 2 &&
        num(t, "y1") > num(t, "y2"));
}

static void test_histogram_matches_image(void) {
  double v[64];
  wg_plot_options o;
  int n = hist_data(v, &o);
  wg_image *img = image(400, 300);
  char *svg = hist_svg(400, 300, v, n, &o);
  if (!img || !svg) {
    CHECKF(0, "histogram: no image or no SVG");
    goto done;
  }
  CHECK_STATUS(wg_plot_histogram(img, v, n, &o, NULL), WG_OK);
  check_bars(svg, img);
  check_hist_lines(svg, img);
  /* one white background rect over the whole canvas, first */
  {
    const char *r = next_elem(svg, "rect");
    CHECK(r && num(r, "x") == 0 && num(r, "y") == 0 &&
          num(r, "width") == 400 && num(r, "height") == 300 &&
          attr_is(r, "fill", "#ffffff"));
  }
  /* labels: the tick labels and the marker's, monospace of the 9-pixel
   * cell (scale 1) */
  {
    const char *t = next_elem(svg, "text");
    CHECK(t && attr_is(t, "font-family", "monospace") &&
          num(t, "font-size") == 9);
    CHECK(strstr(svg, ">median</text>") && strstr(svg, ">tol</text>") &&
          strstr(svg, ">10</text>"));
  }
done:
  wg_image_free(img);
  free(svg);
}

/* ---- the line plot against its image ---------------------------------------
 */

/* Centroid of the green of dots inside a window around (cx, cy). */
static void green_centroid(const wg_image *img, double cx, double cy,
                           double *gx, double *gy) {
  double sw = 0, sx = 0, sy = 0;
  int x, y;
  for (y = (int)cy - 10; y <= (int)cy + 10; y++)
    for (x = (int)cx - 10; x <= (int)cx + 10; x++) {
      const unsigned char *p;
      double w;
      if (x < 0 || y < 0 || x >= img->width || y >= img->height) continue;
      p = pix(img, x, y);
      w = (p[1] - p[0]) / 200.0;
      if (w <= 0.02) continue;
      sw += w;
      sx += w * (x + 0.5);
      sy += w * (y + 0.5);
    }
  *gx = sw > 0 ? sx / sw : -1;
  *gy = sw > 0 ? sy / sw : -1;
}

/* Every green circle of the SVG sits on a green disc of the image. */
static void check_markers(const char *svg, const wg_image *img, int want,
                          double r, const char *what) {
  const char *e = svg;
  int found = 0;
  while ((e = next_elem(e, "circle")) != NULL) {
    double cx = num(e, "cx"), cy = num(e, "cy"), gx, gy;
    if (!attr_is(e++, "fill", "#00c800")) continue;
    green_centroid(img, cx, cy, &gx, &gy);
    CHECKF(fabs(gx - cx) <= 0.25 && fabs(gy - cy) <= 0.25 &&
               num(e - 1, "r") == r,
           "%s circle %d at (%.2f, %.2f) r %.2f, image disc at (%.2f, %.2f)",
           what, found, cx, cy, num(e - 1, "r"), gx, gy);
    found++;
  }
  CHECKF(found == want, "%s: %d circles, expected %d", what, found, want);
}

static void test_lines_match_image(void) {
  static const double xs[3] = {2.0, 5.0, 8.0}, ys[3] = {20.0, 50.0, 90.0};
  static const double ls[3] = {3.0, 30.0, 300.0};
  static const unsigned char green[4] = {0, 200, 0, 255};
  wg_plot_series s[3];
  wg_plot_options o;
  wg_image *img = image(400, 300), *wide = image(1300, 600);
  char *svg = NULL;
  int i;
  memset(s, 0, sizeof s);
  for (i = 0; i < 3; i++) { /* one point each: a circle each */
    s[i].x = &xs[i];
    s[i].y = &ys[i];
    s[i].n = 1;
    memcpy(s[i].rgba, green, 4);
  }
  memset(&o, 0, sizeof o);
  o.x_min = 0;
  o.x_max = 10;
  o.y_min = 0;
  o.y_max = 100;
  s[1].label = "middle";
  if (!img || !wide ||
      !(svg = lines_svg(400, 300, s, 3, &o))) {
    CHECKF(0, "lines: no image or no SVG");
    goto done;
  }
  CHECK_STATUS(wg_plot_lines(img, s, 3, &o, NULL), WG_OK);
  /* three markers and the legend's sample disc, all where the image has
   * them */
  check_markers(svg, img, 4, 2.5, "linear");
  CHECK(strstr(svg, ">middle</text>") != NULL);
  free(svg);
  s[1].label = NULL;
  for (i = 0; i < 3; i++) s[i].y = &ls[i];
  o.log_y = 1;
  o.y_min = 1;
  o.y_max = 1000;
  svg = lines_svg(400, 300, s, 3, &o);
  CHECK_STATUS(wg_plot_lines(img, s, 3, &o, NULL), WG_OK);
  if (svg) check_markers(svg, img, 3, 2.5, "log y");
  free(svg);
  /* wider than 1200: text scale 2, discs and fonts twice as large */
  o.log_y = 0;
  o.y_min = o.y_max = 0;
  for (i = 0; i < 3; i++) s[i].y = &ys[i];
  svg = lines_svg(1300, 600, s, 3, &o);
  CHECK_STATUS(wg_plot_lines(wide, s, 3, &o, NULL), WG_OK);
  if (svg) {
    const char *t = next_elem(svg, "text");
    check_markers(svg, wide, 3, 5.0, "scale 2");
    CHECK(t && num(t, "font-size") == 18);
  }
done:
  free(svg);
  wg_image_free(img);
  wg_image_free(wide);
}

/* ---- text, numbers, buffers --------------------------------------------- */

static void test_escaping(void) {
  static const double v[3] = {1, 2, 3};
  wg_plot_options o;
  char *svg;
  memset(&o, 0, sizeof o);
  o.title = "<&>";
  o.x_label = "\"it's\"";
  svg = hist_svg(300, 200, v, 3, &o);
  CHECK(svg && strstr(svg, ">&lt;&amp;&gt;</text>") &&
        strstr(svg, ">&quot;it&apos;s&quot;</text>") && !strstr(svg, "<&>") &&
        !strstr(svg, "it's"));
  free(svg);
}

/* The decimal point is '.' in any locale (when one with a comma is
 * installed to try). */
static void test_locale(void) {
  static const double v[4] = {0.1, 0.2, 0.25, 0.3};
  static const char *const names[3] = {"de_DE.UTF-8", "de_DE.utf8", "fr_FR"};
  char *before = hist_svg(400, 300, v, 4, NULL), *after;
  const char *got = NULL;
  int i;
  CHECK(before && strstr(before, ">0.1</text>") && !strchr(before, ','));
  for (i = 0; i < 3 && !got; i++) got = setlocale(LC_NUMERIC, names[i]);
  if (!got) {
    wgt_skip("no locale with a decimal comma installed: SVG numbers not "
             "tried under one");
    free(before);
    return;
  }
  after = hist_svg(400, 300, v, 4, NULL);
  CHECK(after && before && strcmp(after, before) == 0);
  setlocale(LC_NUMERIC, "C");
  free(before);
  free(after);
}

static void test_buffer(void) {
  static const double v[5] = {1, 2, 3, 4, 5};
  size_t len = 0, got = 0;
  char *full = hist_svg(300, 200, v, 5, NULL), small[10];
  wg_error e;
  CHECK_STATUS(wg_plot_histogram_svg(300, 200, v, 5, NULL, NULL, 0, &len, &e),
               WG_OK);
  CHECK(full && strlen(full) == len && len > 1000);
  CHECK(full && strncmp(full, "<?xml version=\"1.0\"", 19) == 0 &&
        strcmp(full + len - 7, "</svg>\n") == 0);
  memset(small, 'x', sizeof small);
  CHECK_STATUS(wg_plot_histogram_svg(300, 200, v, 5, NULL, small, sizeof small,
                                     &got, &e),
               WG_ERR_OVERFLOW);
  CHECK(got == len && small[9] == '\0' && full &&
        strncmp(small, full, 9) == 0);
  if (full) {
    char *exact = (char *)malloc(len);
    memset(exact, 'x', len);
    CHECK_STATUS(wg_plot_histogram_svg(300, 200, v, 5, NULL, exact, len, &got,
                                       NULL),
                 WG_ERR_OVERFLOW); /* no room for the NUL */
    CHECK(exact[len - 1] == '\0' && memcmp(exact, full, len - 1) == 0);
    free(exact);
  }
  CHECK_STATUS(wg_plot_histogram_svg(300, 200, v, 5, NULL, small, 0, &got,
                                     NULL),
               WG_ERR_OVERFLOW);
  CHECK_STATUS(wg_plot_histogram_svg(300, 200, v, 5, NULL, NULL, 0, NULL, NULL),
               WG_OK);
  free(full);
}

/* ---- errors as the image functions' -------------------------------------- */

/* The image function and the SVG one reject the same way (status and
 * index), the SVG one leaving buf and *length alone; or both succeed
 * (want WG_OK: the SVG only measured). */
static void same_histogram_error(const double *v, int n, int w, int h,
                                 const wg_plot_options *o, wg_status want) {
  wg_image *img = image(w, h);
  wg_error ei, es;
  char buf[8] = "keep";
  size_t len = 77;
  wg_status si = img ? wg_plot_histogram(img, v, n, o, &ei) : WG_ERR_NOMEM;
  wg_status ss = wg_plot_histogram_svg(w, h, v, n, o, want ? buf : NULL,
                                       sizeof buf, &len, &es);
  CHECKF(si == want && ss == want && ei.index == es.index &&
             strcmp(buf, "keep") == 0 && (want ? len == 77 : len > 1000),
         "histogram %d x %d: image %s (index %d), SVG %s (index %d), "
         "expected %s",
         w, h, wg_status_string(si), ei.index, wg_status_string(ss),
         es.index, wg_status_string(want));
  wg_image_free(img);
}
static void same_lines_error(const wg_plot_series *s, int num, int w, int h,
                             const wg_plot_options *o, wg_status want) {
  wg_image *img = image(w, h);
  wg_error ei, es;
  char buf[8] = "keep";
  size_t len = 77;
  wg_status si = img ? wg_plot_lines(img, s, num, o, &ei) : WG_ERR_NOMEM;
  wg_status ss = wg_plot_lines_svg(w, h, s, num, o, want ? buf : NULL,
                                   sizeof buf, &len, &es);
  CHECKF(si == want && ss == want && ei.index == es.index &&
             strcmp(buf, "keep") == 0 && (want ? len == 77 : len > 1000),
         "lines %d x %d: image %s (index %d), SVG %s (index %d), expected %s",
         w, h, wg_status_string(si), ei.index, wg_status_string(ss), es.index,
         wg_status_string(want));
  wg_image_free(img);
}

static void test_errors(void) {
  double v[5] = {1, 2, 3, 4, 5};
  wg_plot_options o;
  wg_plot_series s;
  memset(&o, 0, sizeof o);
  same_histogram_error(v, 5, 119, 80, &o, WG_ERR_INVALID_ARG);
  same_histogram_error(v, 5, 120, 79, &o, WG_ERR_INVALID_ARG);
  same_histogram_error(NULL, 5, 200, 150, &o, WG_ERR_INVALID_ARG);
  same_histogram_error(v, -1, 200, 150, &o, WG_ERR_INVALID_ARG);
  same_histogram_error(v, 0, 200, 150, &o, WG_ERR_EMPTY);
  v[2] = NAN;
  same_histogram_error(v, 5, 200, 150, &o, WG_ERR_NONFINITE);
  v[2] = 3;
  o.scale = 16; /* too small for the text */
  same_histogram_error(v, 5, 200, 150, &o, WG_ERR_INVALID_ARG);
  o.scale = 0;
  o.bins = 1001;
  same_histogram_error(v, 5, 200, 150, &o, WG_ERR_INVALID_ARG);
  o.bins = 0;
  o.log_x = 1;
  v[1] = -2;
  same_histogram_error(v, 5, 200, 150, &o, WG_ERR_INVALID_ARG);
  v[1] = 2;
  o.log_x = 0;
  memset(&s, 0, sizeof s);
  s.y = v;
  s.n = 5;
  same_lines_error(&s, 1, 119, 80, &o, WG_ERR_INVALID_ARG);
  same_lines_error(NULL, 1, 200, 150, &o, WG_ERR_INVALID_ARG);
  same_lines_error(&s, 0, 200, 150, &o, WG_ERR_EMPTY);
  v[3] = INFINITY;
  same_lines_error(&s, 1, 200, 150, &o, WG_ERR_NONFINITE);
  v[3] = 4;
  o.y_min = 5;
  o.y_max = 1;
  same_lines_error(&s, 1, 200, 150, &o, WG_ERR_INVALID_ARG);
  o.y_min = o.y_max = 0;
  same_lines_error(&s, 1, 120, 80, NULL, WG_OK);
  same_histogram_error(v, 5, 120, 80, NULL, WG_OK);
}

/* The same call writes the same document. */
static void test_deterministic(void) {
  static const double v[7] = {3, 1, 4, 1, 5, 9, 2};
  char *a = hist_svg(500, 300, v, 7, NULL), *b = hist_svg(500, 300, v, 7, NULL);
  CHECK(a && b && strcmp(a, b) == 0);
  free(a);
  free(b);
}

int main(void) {
  test_well_formed();
  test_histogram_matches_image();
  test_lines_match_image();
  test_escaping();
  test_locale();
  test_buffer();
  test_errors();
  test_deterministic();
  return wgt_summary();
}
