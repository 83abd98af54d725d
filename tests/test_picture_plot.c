/* Tests of the picture section's text, lines and plots: glyphs cover
 * exactly their bitmaps, clipping, anti-aliased lines, histogram bars in
 * proportion to their counts, markers of line plots where the axes put
 * them (linear and logarithmic), and the rejections. */
#include "wgtest.h"

static const unsigned char black[4] = {0, 0, 0, 255};
static const unsigned char bar_red[4] = {200, 30, 30, 255};
static const unsigned char dot_green[4] = {0, 200, 0, 255};

static unsigned char *pix(const wg_image *img, int x, int y) {
  return img->pixels + 4 * ((size_t)y * (size_t)img->width + (size_t)x);
}
static int is_rgba(const unsigned char *p, const unsigned char c[4]) {
  return p[0] == c[0] && p[1] == c[1] && p[2] == c[2] && p[3] == c[3];
}
static int is_white(const unsigned char *p) {
  return p[0] == 255 && p[1] == 255 && p[2] == 255 && p[3] == 255;
}
static wg_image *image(int w, int h) {
  wg_image *img = NULL;
  if (wg_image_create(w, h, NULL, &img, NULL) != WG_OK) return NULL;
  return img;
}

/* Shapes known independently of the font table: "I", "-" and "_". */
static const char *const shape_I[9] = {".###.", "..#..", "..#..",
                                       "..#..", "..#..", "..#..",
                                       ".###.", ".....", "....."};
static const char *const shape_minus[9] = {".....", ".....", ".....",
                                           "#####", ".....", ".....",
                                           ".....", ".....", "....."};
static const char *const shape_under[9] = {".....", ".....", ".....",
                                           ".....", ".....", ".....",
                                           ".....", "#####", "....."};

/* Whether pixel (x, y) belongs to a shape drawn at (ox, oy), scale s. */
static int in_shape(const char *const shape[9], int ox, int oy, int s, int x,
                    int y) {
  int col = x - ox, row = y - oy;
  if (col < 0 || row < 0 || col >= 5 * s || row >= 9 * s) return 0;
  return shape[row / s][col / s] == '#';
}

/* The image holds exactly the shape in black (clipped), white elsewhere;
 * returns the number of black pixels, -1 on any mismatch. */
static long match_shape(const wg_image *img, const char *const shape[9], int ox,
                        int oy, int s) {
  long n = 0;
  int x, y;
  for (y = 0; y < img->height; y++)
    for (x = 0; x < img->width; x++) {
      int want = in_shape(shape, ox, oy, s, x, y);
      const unsigned char *p = pix(img, x, y);
      if (want ? !is_rgba(p, black) : !is_white(p)) return -1;
      n += want;
    }
  return n;
}

static void test_glyphs(void) {
  wg_image *img = image(40, 40), *img2 = image(40, 40);
  if (!img || !img2) {
    CHECK(0);
    return;
  }
  wg_image_draw_text(img, 10, 10, 1, black, "I");
  CHECK(match_shape(img, shape_I, 10, 10, 1) == 11);
  wg_image_fill(img, (const unsigned char *)"\377\377\377\377");
  wg_image_draw_text(img, 3, 2, 3, black, "I");
  CHECK(match_shape(img, shape_I, 3, 2, 3) == 11 * 9);
  wg_image_fill(img, (const unsigned char *)"\377\377\377\377");
  wg_image_draw_text(img, 7, 5, 1, black, "-");
  CHECK(match_shape(img, shape_minus, 7, 5, 1) == 5);
  wg_image_fill(img, (const unsigned char *)"\377\377\377\377");
  wg_image_draw_text(img, 4, 6, 2, black, "_"); /* one row below the baseline */
  CHECK(match_shape(img, shape_under, 4, 6, 2) == 20);
  /* a second line 9 rows lower; a space draws nothing; scale 0 counts as 1 */
  wg_image_fill(img, (const unsigned char *)"\377\377\377\377");
  wg_image_draw_text(img, 20, 1, 0, black, " \n I");
  CHECK(match_shape(img, shape_I, 26, 10, 1) == 11);
  /* bytes outside 32..126 draw as '?' */
  wg_image_fill(img, (const unsigned char *)"\377\377\377\377");
  wg_image_draw_text(img, 2, 2, 2, black, "\310\001");
  wg_image_draw_text(img2, 2, 2, 2, black, "??");
  CHECK(memcmp(img->pixels, img2->pixels, 40 * 40 * 4) == 0);
  CHECK(!is_white(pix(img, 2 + 6 * 2 + 2 * 2, 2 + 6 * 2))); /* the dot of '?' */
  /* translucent text blends: half-covered white */
  wg_image_fill(img, (const unsigned char *)"\377\377\377\377");
  {
    static const unsigned char half[4] = {0, 0, 0, 128};
    const unsigned char *p;
    wg_image_draw_text(img, 10, 10, 1, half, "I");
    p = pix(img, 12, 12);
    CHECK(p[0] == 127 && p[1] == 127 && p[2] == 127 && p[3] == 255);
  }
  wg_image_free(img);
  wg_image_free(img2);
}

static void test_text_clipping(void) {
  wg_image *img = image(20, 20);
  if (!img) {
    CHECK(0);
    return;
  }
  /* partly off the top-left corner: only the visible part, nothing else */
  wg_image_draw_text(img, -4, -9, 3, black, "I");
  {
    long want = 0;
    int x, y;
    for (y = 0; y < 20; y++)
      for (x = 0; x < 20; x++) want += in_shape(shape_I, -4, -9, 3, x, y);
    CHECK(want > 0 && match_shape(img, shape_I, -4, -9, 3) == want);
  }
  /* off the bottom-right corner */
  wg_image_fill(img, (const unsigned char *)"\377\377\377\377");
  wg_image_draw_text(img, 12, 14, 2, black, "I");
  {
    long want = 0;
    int x, y;
    for (y = 0; y < 20; y++)
      for (x = 0; x < 20; x++) want += in_shape(shape_I, 12, 14, 2, x, y);
    CHECK(want > 0 && match_shape(img, shape_I, 12, 14, 2) == want);
  }
  /* far outside, huge scales, long text: nothing drawn, no overflow */
  wg_image_fill(img, (const unsigned char *)"\377\377\377\377");
  wg_image_draw_text(img, 2147483000, 5, 1, black, "IIII");
  wg_image_draw_text(img, -2147483000, -2147483000, 100000, black, "I\nI");
  wg_image_draw_text(img, 0, 2147483000, 7, black, "abc\ndef");
  wg_image_draw_text(NULL, 0, 0, 1, black, "I");
  wg_image_draw_text(img, 0, 0, 1, NULL, "I");
  wg_image_draw_text(img, 0, 0, 1, black, NULL);
  CHECK(match_shape(img, shape_I, 1000, 1000, 1) == 0);
  /* widths */
  CHECK(wg_image_text_width("abc", 1) == 18);
  CHECK(wg_image_text_width("abc", 3) == 3 * 6 * 3);
  CHECK(wg_image_text_width("ab\nabcd\n", 2) == 4 * 6 * 2);
  CHECK(wg_image_text_width("", 2) == 0 && wg_image_text_width(NULL, 2) == 0);
  CHECK(wg_image_text_width("x", 0) == 6);
  wg_image_free(img);
}

/* Distance from (px, py) to the segment (x0, y0)-(x1, y1). */
static double seg_dist(double px, double py, double x0, double y0, double x1,
                       double y1) {
  double dx = x1 - x0, dy = y1 - y0, t;
  t = ((px - x0) * dx + (py - y0) * dy) / (dx * dx + dy * dy);
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  return hypot(x0 + t * dx - px, y0 + t * dy - py);
}

static void test_lines(void) {
  wg_image *img = image(64, 48);
  int x, y, ok, full, far;
  if (!img) {
    CHECK(0);
    return;
  }
  wg_image_draw_line(img, 5.0, 10.5, 50.0, 10.5, 1.0, black);
  for (ok = 1, x = 5; x < 50; x++) ok &= is_rgba(pix(img, x, 10), black);
  CHECK(ok);
  for (ok = 1, x = 0; x < 64; x++)
    ok &= is_white(pix(img, x, 8)) && is_white(pix(img, x, 12));
  CHECK(ok);
  for (ok = 1, x = 6; x < 49; x++)
    ok &= is_white(pix(img, x, 9)) && is_white(pix(img, x, 11));
  CHECK(ok);
  /* a diagonal: everything touched within width / 2 + 1 of the segment,
   * the pixels well inside fully covered */
  wg_image_fill(img, (const unsigned char *)"\377\377\377\377");
  wg_image_draw_line(img, 4.2, 3.7, 57.9, 40.1, 2.5, black);
  ok = 1;
  full = far = 0;
  for (y = 0; y < 48; y++)
    for (x = 0; x < 64; x++) {
      double d = seg_dist(x + 0.5, y + 0.5, 4.2, 3.7, 57.9, 40.1);
      const unsigned char *p = pix(img, x, y);
      if (!is_white(p) && d > 1.25 + 1.0) ok = 0;
      if (d <= 1.25 - 0.5) {
        full++;
        if (!is_rgba(p, black)) ok = 0;
      }
      if (d >= 1.25 + 0.5 && !is_white(p)) far++;
    }
  CHECKF(ok && full > 60 && far == 0, "diagonal: ok %d, %d full, %d far", ok,
         full, far);
  /* degenerate and hostile input: no crash, bounded time */
  wg_image_fill(img, (const unsigned char *)"\377\377\377\377");
  wg_image_draw_line(img, NAN, 1, 5, 5, 1, black);
  wg_image_draw_line(img, 1, 1, INFINITY, 5, 1, black);
  wg_image_draw_line(img, 1, 1, 5, 5, 0.0, black);
  wg_image_draw_line(img, 1, 1, 5, 5, -1.0, black);
  wg_image_draw_line(NULL, 1, 1, 5, 5, 1.0, black);
  for (ok = 1, x = 0; x < 64 * 48; x++) ok &= is_white(img->pixels + 4 * x);
  CHECK(ok);
  wg_image_draw_line(img, -1e9, -1e9, 1e9, 1e9, 3.0, black);
  wg_image_draw_line(img, -1e300, 20.5, 1e300, 20.5, 1.0, black);
  CHECK(is_rgba(pix(img, 30, 30), black) && is_rgba(pix(img, 3, 20), black));
  /* a zero-length line is a disc */
  wg_image_fill(img, (const unsigned char *)"\377\377\377\377");
  wg_image_draw_line(img, 20.5, 20.5, 20.5, 20.5, 5.0, black);
  CHECK(is_rgba(pix(img, 20, 20), black) && is_rgba(pix(img, 22, 20), black) &&
        is_white(pix(img, 24, 20)) && is_white(pix(img, 23, 23)));
  /* rectangles, clipped */
  wg_image_fill(img, (const unsigned char *)"\377\377\377\377");
  wg_image_fill_rect(img, -5, -5, 10, 10, black);
  wg_image_fill_rect(img, 60, 40, 100, 100, black);
  wg_image_fill_rect(img, 10, 10, 0, 5, black);
  for (full = 0, x = 0; x < 64 * 48; x++)
    full += is_rgba(img->pixels + 4 * x, black);
  CHECK(full == 25 + 4 * 8 && is_rgba(pix(img, 4, 4), black) &&
        is_white(pix(img, 5, 4)) && is_rgba(pix(img, 63, 47), black));
  wg_image_free(img);
}

/* ---- plots: reading the frame back ----------------------------------------
 */

/* The plot area [x0, x1) x [y0, y1) read off the image: the frame lines are
 * the only black runs at least half the image long. lw: frame width. */
typedef struct frame {
  int x0, y0, x1, y1, lw;
} frame;

static int longest_run(const wg_image *img, int fixed, int vertical) {
  int i, run = 0, best = 0, n = vertical ? img->height : img->width;
  for (i = 0; i < n; i++) {
    const unsigned char *p = vertical ? pix(img, fixed, i) : pix(img, i, fixed);
    run = is_rgba(p, black) ? run + 1 : 0;
    if (run > best) best = run;
  }
  return best;
}

static int find_frame(const wg_image *img, frame *f) {
  int x, y, first = -1, last = -1, top = -1, bottom = -1, lw = 0;
  for (x = 0; x < img->width; x++)
    if (longest_run(img, x, 1) >= img->height / 2) {
      if (first < 0) first = x;
      if (first >= 0 && last < 0 && x == first + lw) lw++;
      if (x > first + lw) last = x;
    }
  for (y = 0; y < img->height; y++)
    if (longest_run(img, y, 0) >= img->width / 2) {
      if (top < 0) top = y;
      bottom = y;
    }
  if (first < 0 || last < 0 || top < 0 || bottom <= top) return 0;
  f->lw = lw;
  f->x0 = first + lw;
  f->x1 = last - lw + 1; /* the right frame's first column */
  f->y0 = top + lw;
  f->y1 = bottom - lw + 1;
  return 1;
}

/* Axis positions: lo and hi of an axis on the centre lines of the frame. */
static double map_x(const frame *f, double t) {
  return (f->x0 - 0.5 * f->lw) +
         t * ((f->x1 + 0.5 * f->lw) - (f->x0 - 0.5 * f->lw));
}
static double map_y(const frame *f, double t) {
  return (f->y1 + 0.5 * f->lw) -
         t * ((f->y1 + 0.5 * f->lw) - (f->y0 - 0.5 * f->lw));
}

/* The topmost row of colour c in column x inside the frame, or -1. */
static int top_of(const wg_image *img, const frame *f, int x,
                  const unsigned char c[4]) {
  int y;
  for (y = f->y0; y < f->y1; y++)
    if (is_rgba(pix(img, x, y), c)) return y;
  return -1;
}

static void test_histogram(void) {
  static const int counts[10] = {1, 2, 3, 4, 8, 4, 2, 1, 0, 5};
  static const unsigned char vermillion[4] = {213, 94, 0, 255};
  double v[64];
  int n = 0, b, i, x, y;
  wg_image *img = image(400, 300);
  wg_plot_options o;
  wg_error e;
  frame f;
  if (!img) {
    CHECK(0);
    return;
  }
  for (b = 0; b < 10; b++)
    for (i = 0; i < counts[b]; i++) v[n++] = b + 0.25 + 0.05 * i;
  memset(&o, 0, sizeof o);
  o.x_min = 0.0;
  o.x_max = 10.0;
  o.bins = 10;
  memcpy(o.bar_rgba, bar_red, 4);
  o.has_marker = 1;
  o.marker = 6.6;
  o.has_tolerance = 1;
  o.tolerance = 8.5;
  CHECK_STATUS(wg_plot_histogram(img, v, n, &o, &e), WG_OK);
  if (!find_frame(img, &f)) {
    CHECKF(0, "histogram: no frame found");
    wg_image_free(img);
    return;
  }
  CHECK(f.lw == 1);
  for (b = 0; b < 10; b++) {
    int c0 = (int)floor(map_x(&f, b / 10.0) + 0.5) + 1;
    int top = top_of(img, &f, c0, bar_red), h = top < 0 ? 0 : f.y1 - top;
    double want = counts[b] / 8.0 * (f.y1 - f.y0);
    CHECKF(fabs(h - want) <= 1.0, "bin %d: bar %d px, expected %.1f", b, h,
           want);
    if (b == 4)
      CHECKF(top == f.y0 && is_rgba(pix(img, c0, top - 1), black),
             "tallest bar: top %d, plot area from %d", top, f.y0);
  }
  /* the first bar starts at the frame; values are counted once each */
  CHECK(is_rgba(pix(img, f.x0, f.y1 - 1), bar_red) &&
        is_rgba(pix(img, f.x0 - 1, f.y1 - 1), black));
  /* the marker: a 2-pixel vermillion line centred at x = 6.6 */
  {
    int first = -1, last = -1;
    for (x = f.x0; x < f.x1; x++)
      if (is_rgba(pix(img, x, f.y1 - 3), vermillion)) {
        if (first < 0) first = x;
        last = x;
      }
    CHECKF(first >= 0 && last == first + 1 &&
               fabs(first + 1.0 - map_x(&f, 0.66)) <= 0.5,
           "marker at columns %d..%d, expected around %.2f", first, last,
           map_x(&f, 0.66));
  }
  /* the tolerance: dashed black at x = 8.5, about 5 of every 8 rows */
  {
    int best = -1, most = 0, dark;
    for (x = f.x0 + 2; x < f.x1 - 2; x++) {
      for (dark = 0, y = f.y0 + 40; y < f.y1; y++)
        dark += is_rgba(pix(img, x, y), black);
      if (dark > most) {
        most = dark;
        best = x;
      }
    }
    CHECKF(best >= 0 && fabs(best + 0.5 - map_x(&f, 0.85)) <= 1.0 &&
               most > 0.5 * (f.y1 - f.y0 - 40) &&
               most < 0.75 * (f.y1 - f.y0 - 40),
           "tolerance at column %d (%d dark), expected around %.2f", best, most,
           map_x(&f, 0.85));
  }
  /* an empty bin draws no bar */
  CHECK(top_of(img, &f, (int)floor(map_x(&f, 0.82)), bar_red) < 0);
  /* the same call draws the same pixels */
  {
    wg_image *again = image(400, 300);
    CHECK(again && wg_plot_histogram(again, v, n, &o, NULL) == WG_OK &&
          memcmp(again->pixels, img->pixels, 400 * 300 * 4) == 0);
    wg_image_free(again);
  }
  /* from the data: [0, 0.95] widens to [0, 1] (nice ticks), so the bars of
   * bins 0 and 9 of 10 touch the frame on both sides */
  {
    double w[3] = {0.05, 0.95, 0.95};
    memset(&o, 0, sizeof o);
    o.bins = 10;
    memcpy(o.bar_rgba, bar_red, 4);
    CHECK_STATUS(wg_plot_histogram(img, w, 3, &o, &e), WG_OK);
    CHECK(find_frame(img, &f) && is_rgba(pix(img, f.x0, f.y1 - 1), bar_red) &&
          top_of(img, &f, f.x1 - 3, bar_red) == f.y0 &&
          is_rgba(pix(img, f.x1 - 2, f.y1 - 1), bar_red));
  }
  wg_image_free(img);
}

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

static void check_dots(const wg_image *img, const double *xs, const double *ys,
                       int n, double xlo, double xhi, double ylo, double yhi,
                       int log_y, const char *what) {
  frame f;
  int i;
  if (!find_frame(img, &f)) {
    CHECKF(0, "%s: no frame found", what);
    return;
  }
  for (i = 0; i < n; i++) {
    double tx = (xs[i] - xlo) / (xhi - xlo);
    double ty = log_y ? (log10(ys[i]) - log10(ylo)) / (log10(yhi) - log10(ylo))
                      : (ys[i] - ylo) / (yhi - ylo);
    double ex = map_x(&f, tx), ey = map_y(&f, ty), gx, gy;
    green_centroid(img, ex, ey, &gx, &gy);
    CHECKF(fabs(gx - ex) <= 0.5 && fabs(gy - ey) <= 0.5,
           "%s point %d: dot at (%.2f, %.2f), expected (%.2f, %.2f)", what, i,
           gx, gy, ex, ey);
  }
}

static void test_lines_plot(void) {
  static const double xs[3] = {2.0, 5.0, 8.0}, ys[3] = {20.0, 50.0, 90.0};
  static const double ls[3] = {3.0, 30.0, 300.0};
  static const unsigned char grey150[4] = {150, 150, 150, 255};
  wg_plot_series s[3];
  wg_plot_options o;
  wg_image *img = image(400, 300);
  int i, x, y, legend;
  frame f;
  if (!img) {
    CHECK(0);
    return;
  }
  memset(s, 0, sizeof s);
  for (i = 0; i < 3; i++) { /* one point each: pure discs */
    s[i].x = &xs[i];
    s[i].y = &ys[i];
    s[i].n = 1;
    memcpy(s[i].rgba, dot_green, 4);
  }
  memset(&o, 0, sizeof o);
  o.x_min = 0;
  o.x_max = 10;
  o.y_min = 0;
  o.y_max = 100;
  o.has_tolerance = 1;
  o.tolerance = 40;
  CHECK_STATUS(wg_plot_lines(img, s, 3, &o, NULL), WG_OK);
  check_dots(img, xs, ys, 3, 0, 10, 0, 100, 0, "linear");
  /* the tolerance: a dashed black band at y = 40 */
  if (find_frame(img, &f)) {
    int first = -1, last = -1;
    for (y = f.y0 + 1; y < f.y1 - 1; y++) {
      int dark = 0;
      for (x = f.x0; x < f.x1; x++) dark += is_rgba(pix(img, x, y), black);
      if (dark > 0.4 * (f.x1 - f.x0)) {
        if (first < 0) first = y;
        last = y;
      }
    }
    CHECKF(first >= 0 && fabs(0.5 * (first + last + 1) - map_y(&f, 0.4)) <= 0.5,
           "tolerance rows %d..%d, expected around %.2f", first, last,
           map_y(&f, 0.4));
  }
  /* no labels, no legend; a label brings one */
  for (legend = 0, i = 0; i < 400 * 300; i++)
    legend += is_rgba(img->pixels + 4 * i, grey150);
  CHECK(legend == 0);
  s[1].label = "middle";
  CHECK_STATUS(wg_plot_lines(img, s, 3, &o, NULL), WG_OK);
  for (legend = 0, i = 0; i < 400 * 300; i++)
    legend += is_rgba(img->pixels + 4 * i, grey150);
  CHECK(legend > 20);
  s[1].label = NULL;
  /* logarithmic y */
  for (i = 0; i < 3; i++) s[i].y = &ls[i];
  o.log_y = 1;
  o.y_min = 1;
  o.y_max = 1000;
  o.has_tolerance = 0;
  CHECK_STATUS(wg_plot_lines(img, s, 3, &o, NULL), WG_OK);
  check_dots(img, xs, ls, 3, 0, 10, 1, 1000, 1, "log y");
  wg_image_free(img);
  /* a wide image gets text scale 2: the frame is 2 pixels wide */
  img = image(1300, 600);
  if (img) {
    o.log_y = 0;
    o.y_min = o.y_max = 0;
    for (i = 0; i < 3; i++) s[i].y = &ys[i];
    CHECK_STATUS(wg_plot_lines(img, s, 3, &o, NULL), WG_OK);
    CHECK(find_frame(img, &f) && f.lw == 2);
  }
  wg_image_free(img);
}

static int untouched(const wg_image *img, const unsigned char c[4]) {
  int i;
  for (i = 0; i < img->width * img->height; i++)
    if (!is_rgba(img->pixels + 4 * i, c)) return 0;
  return 1;
}

static void test_plot_errors(void) {
  static const unsigned char mark[4] = {1, 2, 3, 4};
  double v[5] = {1, 2, 3, 4, 5};
  wg_image *img = image(200, 150), *tiny = image(119, 80),
           *flat = image(120, 79);
  wg_image *least = image(120, 80);
  wg_plot_options o;
  wg_plot_series s;
  wg_error e;
  if (!img || !tiny || !flat || !least) {
    CHECK(0);
    goto done;
  }
  wg_image_fill(img, mark);
  memset(&o, 0, sizeof o);
  CHECK_STATUS(wg_plot_histogram(NULL, v, 5, &o, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_plot_histogram(img, NULL, 5, &o, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_plot_histogram(img, v, -1, &o, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_plot_histogram(img, v, 0, &o, &e), WG_ERR_EMPTY);
  CHECK_STATUS(wg_plot_histogram(tiny, v, 5, &o, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_plot_histogram(flat, v, 5, &o, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_plot_histogram(least, v, 5, NULL, &e), WG_OK);
  v[2] = NAN;
  CHECK_STATUS(wg_plot_histogram(img, v, 5, &o, &e), WG_ERR_NONFINITE);
  CHECK(e.index == 2);
  v[2] = 3;
  v[4] = -INFINITY;
  CHECK_STATUS(wg_plot_histogram(img, v, 5, &o, NULL), WG_ERR_NONFINITE);
  v[4] = 5;
  v[1] = 0.0;
  o.log_x = 1;
  CHECK_STATUS(wg_plot_histogram(img, v, 5, &o, &e), WG_ERR_INVALID_ARG);
  CHECK(e.index == 1);
  v[1] = 2;
  o.log_x = 0;
  o.bins = 1001;
  CHECK_STATUS(wg_plot_histogram(img, v, 5, &o, &e), WG_ERR_INVALID_ARG);
  o.bins = -1;
  CHECK_STATUS(wg_plot_histogram(img, v, 5, &o, &e), WG_ERR_INVALID_ARG);
  o.bins = 0;
  o.scale = 17;
  CHECK_STATUS(wg_plot_histogram(img, v, 5, &o, &e), WG_ERR_INVALID_ARG);
  o.scale = 16; /* valid, but the image cannot hold the text */
  CHECK_STATUS(wg_plot_histogram(img, v, 5, &o, &e), WG_ERR_INVALID_ARG);
  o.scale = 0;
  o.x_min = 5;
  o.x_max = 1;
  CHECK_STATUS(wg_plot_histogram(img, v, 5, &o, &e), WG_ERR_INVALID_ARG);
  o.x_min = NAN;
  CHECK_STATUS(wg_plot_histogram(img, v, 5, &o, &e), WG_ERR_NONFINITE);
  o.x_min = o.x_max = 0;
  o.log_y = 1;
  o.y_min = -1;
  o.y_max = 10;
  CHECK_STATUS(wg_plot_histogram(img, v, 5, &o, &e), WG_ERR_INVALID_ARG);
  CHECK(untouched(img, mark));
  memset(&o, 0, sizeof o);
  o.bins = 1000;
  CHECK_STATUS(wg_plot_histogram(img, v, 5, &o, &e), WG_OK);

  wg_image_fill(img, mark);
  memset(&o, 0, sizeof o);
  memset(&s, 0, sizeof s);
  s.y = v;
  s.n = 5;
  CHECK_STATUS(wg_plot_lines(NULL, &s, 1, &o, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_plot_lines(img, NULL, 1, &o, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_plot_lines(img, &s, -1, &o, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_plot_lines(img, &s, 0, &o, &e), WG_ERR_EMPTY);
  CHECK_STATUS(wg_plot_lines(tiny, &s, 1, &o, &e), WG_ERR_INVALID_ARG);
  s.n = 0;
  CHECK_STATUS(wg_plot_lines(img, &s, 1, &o, &e), WG_ERR_EMPTY);
  s.n = -2;
  CHECK_STATUS(wg_plot_lines(img, &s, 1, &o, &e), WG_ERR_INVALID_ARG);
  s.n = 5;
  s.y = NULL;
  CHECK_STATUS(wg_plot_lines(img, &s, 1, &o, &e), WG_ERR_INVALID_ARG);
  s.y = v;
  v[3] = NAN;
  CHECK_STATUS(wg_plot_lines(img, &s, 1, &o, &e), WG_ERR_NONFINITE);
  CHECK(e.index == 3);
  v[3] = 4;
  {
    double xs[5] = {0, INFINITY, 2, 3, 4};
    s.x = xs;
    CHECK_STATUS(wg_plot_lines(img, &s, 1, &o, &e), WG_ERR_NONFINITE);
    CHECK(e.index == 1);
    s.x = NULL;
  }
  o.log_x = 1; /* x = 0, 1, ...: the first is 0 */
  CHECK_STATUS(wg_plot_lines(img, &s, 1, &o, &e), WG_ERR_INVALID_ARG);
  o.log_x = 0;
  o.log_y = 1;
  v[0] = -1;
  CHECK_STATUS(wg_plot_lines(img, &s, 1, &o, &e), WG_ERR_INVALID_ARG);
  CHECK(e.index == 0);
  v[0] = 1;
  o.log_y = 0;
  o.bins = 1001; /* checked for line plots too */
  CHECK_STATUS(wg_plot_lines(img, &s, 1, &o, &e), WG_ERR_INVALID_ARG);
  CHECK(untouched(img, mark));
  o.bins = 0;
  CHECK_STATUS(wg_plot_lines(img, &s, 1, &o, NULL), WG_OK);
  /* all points equal, degenerate ranges: still a plot */
  {
    double same[3] = {7, 7, 7};
    s.y = same;
    s.n = 3;
    CHECK_STATUS(wg_plot_lines(least, &s, 1, &o, &e), WG_OK);
    CHECK_STATUS(wg_plot_histogram(least, same, 3, &o, &e), WG_OK);
    same[0] = same[1] = same[2] = 0;
    CHECK_STATUS(wg_plot_histogram(least, same, 3, &o, &e), WG_OK);
    o.log_y = 1;
    same[0] = same[1] = same[2] = 1e-300;
    CHECK_STATUS(wg_plot_lines(least, &s, 1, &o, &e), WG_OK);
  }
done:
  wg_image_free(img);
  wg_image_free(tiny);
  wg_image_free(flat);
  wg_image_free(least);
}

int main(void) {
  test_glyphs();
  test_text_clipping();
  test_lines();
  test_histogram();
  test_lines_plot();
  test_plot_errors();
  return wgt_summary();
}
