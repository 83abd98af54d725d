/* Section picture: the mesh rasteriser on small scenes with known answers
 * (coverage, depth, anti-aliasing, colour maps and legend, outlines,
 * isolines, zebra stripes on a plane and at a kink), the palette, and bad
 * input. */
#include "wgtest.h"

static const unsigned char WHITE[3] = {255, 255, 255};

static const unsigned char *px(const wg_image *im, int x, int y) {
  return im->pixels + 4 * ((size_t)y * (size_t)im->width + (size_t)x);
}
static int same_rgb(const unsigned char *a, const unsigned char *b, int tol) {
  int k;
  for (k = 0; k < 3; k++)
    if (abs((int)a[k] - (int)b[k]) > tol) return 0;
  return 1;
}

/* Quads from a list of corners (4 per quad, counter-clockwise seen from
 * +z) given as points. */
static wg_mesh *quads(const double *pts, int nquads) {
  int *fv = (int *)malloc(sizeof(int) * 4 * (size_t)nquads), i;
  wg_mesh *m = NULL;
  wg_error e;
  for (i = 0; i < 4 * nquads; i++) fv[i] = i;
  if (wg_mesh_create_quads(pts, 4 * nquads, fv, nquads, NULL, &m, &e) != WG_OK)
    printf("quads: %s\n", e.what);
  free(fv);
  return m;
}

/* The top view: x to the right, y up. */
static void top_view(wg_render_options *o) {
  memset(o, 0, sizeof *o);
  o->view.set = 1;
  o->view.azimuth_deg = -90.0;
  o->view.elevation_deg = 90.0;
  o->shading = WG_SHADING_NONE;
  o->supersample = 1;
}

/* A unit square seen from above fills 90 % of the 80-pixel height,
 * centred: x in [14, 86], y in [4, 76]; pixel centres inside are red,
 * every other pixel white. With 2 x 2 samples the edges stay exact; at
 * zoom 73/72 the edges fall on pixel middles: half-covered pixels. */
static void test_square_coverage(void) {
  static const double sq[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  static const unsigned char red[3] = {255, 0, 0}, half[3] = {255, 128, 128};
  wg_mesh *m = quads(sq, 1);
  wg_image *im = NULL;
  wg_render_options o;
  wg_error e;
  int x, y, ss, bad = 0, nhalf = 0;
  CHECK(m != NULL);
  if (!m) return;
  CHECK_STATUS(wg_image_create(100, 80, NULL, &im, &e), WG_OK);
  for (ss = 1; ss <= 2; ss++) {
    top_view(&o);
    o.face_rgb = red;
    o.supersample = ss;
    CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
    bad = 0;
    for (y = 0; y < 80; y++)
      for (x = 0; x < 100; x++) {
        int in = x >= 14 && x < 86 && y >= 4 && y < 76;
        bad += !same_rgb(px(im, x, y), in ? red : WHITE, 0);
      }
    CHECKF(bad == 0, "square at %dx%d samples: %d pixels wrong", ss, ss, bad);
  }
  o.view.zoom = 73.0 / 72.0;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
  bad = 0;
  for (y = 0; y < 80; y++)
    for (x = 0; x < 100; x++) {
      int inx = x >= 14 && x < 86, iny = y >= 4 && y < 76;
      int edgex = x == 13 || x == 86, edgey = y == 3 || y == 76;
      const unsigned char *want = WHITE;
      if (inx && iny) want = red;
      else if ((edgex && iny) || (edgey && inx)) want = half, nhalf++;
      else if (edgex && edgey) continue; /* a quarter */
      bad += !same_rgb(px(im, x, y), want, 1);
    }
  CHECKF(bad == 0 && nhalf == 2 * 72 + 2 * 72,
         "anti-aliased square: %d pixels wrong, %d half-covered", bad, nhalf);
  wg_image_free(im);
  wg_mesh_free(m);
}

/* Two overlapping squares, the upper one (z = 1) smaller: it shows on top
 * whichever face comes first; from below (elevation -90) the other does. */
static void test_depth(void) {
  static const double two[2][24] = {
      {0, 0, 0, 4, 0, 0, 4, 4, 0, 0, 4, 0, 1, 1, 1, 3, 1, 1, 3, 3, 1, 1, 3, 1},
      {1, 1, 1, 3, 1, 1, 3, 3, 1, 1, 3, 1, 0, 0, 0, 4, 0, 0, 4, 4, 0, 0, 4, 0}};
  static const unsigned char rgb[2][6] = {{0, 0, 255, 0, 255, 0},
                                          {0, 255, 0, 0, 0, 255}};
  int order;
  for (order = 0; order < 2; order++) {
    wg_mesh *m = quads(two[order], 2);
    wg_image *im = NULL;
    wg_render_options o;
    wg_error e;
    static const unsigned char blue[3] = {0, 0, 255}, green[3] = {0, 255, 0};
    if (!m) { CHECK(m != NULL); return; }
    wg_image_create(64, 64, NULL, &im, &e);
    top_view(&o);
    o.face_rgb = rgb[order];
    CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
    CHECKF(same_rgb(px(im, 32, 32), green, 0) && same_rgb(px(im, 6, 6), blue, 0),
           "depth, order %d: centre %d %d %d", order, px(im, 32, 32)[0],
           px(im, 32, 32)[1], px(im, 32, 32)[2]);
    o.view.elevation_deg = -90.0;
    CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
    CHECKF(same_rgb(px(im, 32, 32), blue, 0),
           "depth from below, order %d: centre %d %d %d", order,
           px(im, 32, 32)[0], px(im, 32, 32)[1], px(im, 32, 32)[2]);
    wg_image_free(im);
    wg_mesh_free(m);
  }
}

/* Perspective keeps a square facing the camera square and centred. */
static void test_perspective_square(void) {
  static const double sq[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  static const unsigned char red[3] = {255, 0, 0};
  wg_mesh *m = quads(sq, 1);
  wg_image *im = NULL;
  wg_render_options o;
  wg_error e;
  int x, y, x0 = 999, x1 = -1, y0 = 999, y1 = -1;
  if (!m) { CHECK(m != NULL); return; }
  wg_image_create(90, 60, NULL, &im, &e);
  top_view(&o);
  o.face_rgb = red;
  o.view.projection = WG_PROJECTION_PERSPECTIVE;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
  for (y = 0; y < 60; y++)
    for (x = 0; x < 90; x++)
      if (same_rgb(px(im, x, y), red, 0)) {
        x0 = x < x0 ? x : x0; x1 = x > x1 ? x : x1;
        y0 = y < y0 ? y : y0; y1 = y > y1 ? y : y1;
      }
  CHECKF(x0 == 18 && x1 == 71 && y0 == 3 && y1 == 56,
         "perspective square covers x %d..%d, y %d..%d (want 18..71, 3..56)",
         x0, x1, y0, y1);
  wg_image_free(im);
  wg_mesh_free(m);
}

/* sRGB to CIELAB (D65), written apart from the palette's generator. */
static void lab(const unsigned char *c, double *out) {
  double l[3], X, Y, Z, f[3];
  int k;
  for (k = 0; k < 3; k++) {
    double v = c[k] / 255.0;
    l[k] = v <= 0.04045 ? v / 12.92 : pow((v + 0.055) / 1.055, 2.4);
  }
  X = (0.4124 * l[0] + 0.3576 * l[1] + 0.1805 * l[2]) / 0.95047;
  Y = 0.2126 * l[0] + 0.7152 * l[1] + 0.0722 * l[2];
  Z = (0.0193 * l[0] + 0.1192 * l[1] + 0.9505 * l[2]) / 1.08883;
  f[0] = X; f[1] = Y; f[2] = Z;
  for (k = 0; k < 3; k++)
    f[k] = f[k] > 0.008856 ? cbrt(f[k]) : 7.787 * f[k] + 16.0 / 116.0;
  out[0] = 116.0 * f[1] - 16.0;
  out[1] = 500.0 * (f[0] - f[1]);
  out[2] = 200.0 * (f[1] - f[2]);
}

/* 60 mold colours pairwise at least 20 CIE76 units apart, lightness 35..90
 * (visible on white and against outlines); -1 grey; the palette repeats
 * after 64. */
static void test_palette(void) {
  unsigned char c[60][3], g[3], a[3];
  double L[60][3], dmin = 1e9, lmin = 1e9, lmax = -1e9;
  int i, j;
  for (i = 0; i < 60; i++) {
    wg_palette_color(i, c[i]);
    lab(c[i], L[i]);
    lmin = L[i][0] < lmin ? L[i][0] : lmin;
    lmax = L[i][0] > lmax ? L[i][0] : lmax;
  }
  for (i = 0; i < 60; i++)
    for (j = i + 1; j < 60; j++) {
      double d = sqrt((L[i][0] - L[j][0]) * (L[i][0] - L[j][0]) +
                      (L[i][1] - L[j][1]) * (L[i][1] - L[j][1]) +
                      (L[i][2] - L[j][2]) * (L[i][2] - L[j][2]));
      dmin = d < dmin ? d : dmin;
    }
  CHECKF(dmin >= 20.0 && lmin >= 35.0 && lmax <= 90.0,
         "palette: closest pair %.1f (want >= 20), lightness %.1f..%.1f", dmin,
         lmin, lmax);
  wg_palette_color(-1, g);
  wg_palette_color(64, a);
  CHECK(g[0] == 200 && g[1] == 200 && g[2] == 200);
  CHECK(same_rgb(a, c[0], 0));
}

/* Colour maps at their published control points, and a scalar map with
 * its legend: the bar's top, middle and bottom show the map's ends and
 * middle; the mesh shows the value at each pixel. */
static void test_colormap_legend(void) {
  static const double sq[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  static const unsigned char vir0[3] = {68, 1, 84}, vir1[3] = {253, 231, 37};
  static const unsigned char vmid[3] = {33, 145, 140}, grey[3] = {221, 221, 221};
  static const unsigned char blue[3] = {59, 76, 192}, red[3] = {180, 4, 38};
  double xs[4] = {-1, 1, 1, -1};
  unsigned char c[3];
  wg_mesh *m = quads(sq, 1);
  wg_image *im = NULL;
  wg_render_options o;
  wg_error e;
  int lx, top, bot, mid;
  wg_colormap_color(WG_COLORMAP_SEQUENTIAL, 0.0, c);
  CHECK(same_rgb(c, vir0, 0));
  wg_colormap_color(WG_COLORMAP_SEQUENTIAL, 0.5, c);
  CHECK(same_rgb(c, vmid, 0));
  wg_colormap_color(WG_COLORMAP_DIVERGING, 1.5, c);
  CHECK(same_rgb(c, red, 0));
  wg_colormap_color(WG_COLORMAP_DIVERGING, 0.5, c);
  CHECK(same_rgb(c, grey, 0));
  if (!m) { CHECK(m != NULL); return; }
  wg_image_create(240, 160, NULL, &im, &e);
  top_view(&o);
  o.vertex_scalar = xs;
  o.colormap = WG_COLORMAP_SEQUENTIAL;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
  /* legend strip: 70 px at the right; bar from x = 178, rows 20..139 */
  lx = 240 - 70 + 8 + 8;
  top = 160 / 8;
  bot = 160 - 160 / 8 - 1;
  mid = 80;
  CHECKF(same_rgb(px(im, lx, top), vir1, 6) && same_rgb(px(im, lx, bot), vir0, 6) &&
             same_rgb(px(im, lx, mid), vmid, 6),
         "legend: top %d %d %d, bottom %d %d %d, middle %d %d %d",
         px(im, lx, top)[0], px(im, lx, top)[1], px(im, lx, top)[2],
         px(im, lx, bot)[0], px(im, lx, bot)[1], px(im, lx, bot)[2],
         px(im, lx, mid)[0], px(im, lx, mid)[1], px(im, lx, mid)[2]);
  /* the mesh: viewport 170 wide, the square 144 px from x = 13 to 157;
   * default range: the 1-99 % of {-1, 1, 1, -1}, symmetric on the
   * default (diverging) map */
  o.colormap = WG_COLORMAP_DEFAULT;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
  CHECKF(same_rgb(px(im, 13, 80), blue, 8) && same_rgb(px(im, 156, 80), red, 8) &&
             same_rgb(px(im, 85, 80), grey, 3),
         "scalar map: left %d %d %d, middle %d %d %d, right %d %d %d",
         px(im, 13, 80)[0], px(im, 13, 80)[1], px(im, 13, 80)[2],
         px(im, 85, 80)[0], px(im, 85, 80)[1], px(im, 85, 80)[2],
         px(im, 156, 80)[0], px(im, 156, 80)[1], px(im, 156, 80)[2]);
  o.no_legend = 1; /* the square fills 144 px from x = 48 */
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
  CHECK(same_rgb(px(im, 46, 80), WHITE, 0) && !same_rgb(px(im, 49, 80), WHITE, 0));
  wg_image_free(im);
  wg_mesh_free(m);
}

/* Two unit squares side by side (x 0..2) fill 90 % of a 200 x 100 image:
 * 180 px from x = 10, the shared edge at x = 100. */
static wg_mesh *two_squares(void) {
  static const double p[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                               1, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0};
  return quads(p, 2);
}

static int is_dark(const unsigned char *c) { return c[0] < 100 && c[1] < 100 && c[2] < 100; }

/* Face outlines on the shared edge and around, none inside; label
 * outlines only where the labels differ. */
static void test_outlines(void) {
  static const unsigned char rgb[6] = {250, 250, 150, 250, 250, 150};
  int same[2] = {3, 3}, diff[2] = {3, 4}, y, edge = 0, inside = 0, k;
  wg_mesh *m = two_squares();
  wg_image *im = NULL;
  wg_render_options o;
  wg_error e;
  if (!m) { CHECK(m != NULL); return; }
  wg_image_create(200, 100, NULL, &im, &e);
  top_view(&o);
  o.face_rgb = rgb;
  o.outline = WG_OUTLINE_FACES;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
  for (y = 15; y < 85; y++) {
    edge += is_dark(px(im, 99, y)) || is_dark(px(im, 100, y));
    inside += is_dark(px(im, 50, y)) + is_dark(px(im, 150, y));
  }
  CHECKF(edge == 70 && inside == 0, "face outlines: %d of 70 rows at the edge, %d inside",
         edge, inside);
  CHECK(is_dark(px(im, 9, 50)) || is_dark(px(im, 10, 50)));
  for (k = 0; k < 2; k++) {
    o.face_rgb = NULL;
    o.face_labels = k ? diff : same;
    o.outline = WG_OUTLINE_LABELS;
    CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
    edge = 0;
    for (y = 15; y < 85; y++) edge += is_dark(px(im, 99, y)) || is_dark(px(im, 100, y));
    CHECKF(edge == (k ? 70 : 0), "label outlines (%s labels): %d rows at the edge",
           k ? "different" : "equal", edge);
  }
  wg_image_free(im);
  wg_mesh_free(m);
}

/* Isolines of s = x (red) and t = y (blue), spacing 0.25 over the two
 * squares: red lines at x = 0.25 k (pixel 10 + 90 x), blue at y = 0.25,
 * 0.5, 0.75 (pixel 95 - 90 y); nothing between them. */
static void test_isolines(void) {
  static const unsigned char grey200[3] = {200, 200, 200};
  double sx[8], sy[8];
  wg_mesh *m = two_squares();
  wg_image *im = NULL;
  wg_render_options o;
  wg_error e;
  int v, k, x, y, miss = 0, stray = 0;
  if (!m) { CHECK(m != NULL); return; }
  for (v = 0; v < 8; v++) {
    sx[v] = m->positions[3 * v];
    sy[v] = m->positions[3 * v + 1];
  }
  wg_image_create(200, 100, NULL, &im, &e);
  top_view(&o);
  o.supersample = 2;
  o.isoline_scalar[0] = sx;
  o.isoline_scalar[1] = sy;
  o.isoline_spacing[0] = o.isoline_spacing[1] = 0.25;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
  for (k = 1; k < 8; k++) {
    int col = 10 + (int)(90 * 0.25 * k), hit = 0;
    for (x = col - 1; x <= col; x++) {
      const unsigned char *c = px(im, x, 30);
      hit |= c[0] > c[2] + 60 && c[1] < 150;
    }
    miss += !hit;
  }
  for (k = 1; k < 4; k++) {
    int row = 95 - (int)(90 * 0.25 * k), hit = 0;
    for (y = row - 1; y <= row; y++) {
      const unsigned char *c = px(im, 33, y);
      hit |= c[2] > c[0] + 60 && c[1] < 150;
    }
    miss += !hit;
  }
  for (x = 14; x < 30; x++) stray += !same_rgb(px(im, x, 40), grey200, 0);
  CHECKF(miss == 0 && stray == 0, "isolines: %d of 10 lines missing, %d stray pixels",
         miss, stray);
  wg_image_free(im);
  wg_mesh_free(m);
}

/* The stripe value (0 or 1) of a pixel: black or white. */
static int stripe(const wg_image *im, int x, int y) { return px(im, x, y)[0] > 128; }

/* Zebra on a plane facing a perspective camera: the stripes are straight
 * diagonal lines (a pixel agrees with its neighbour one up and to the
 * right) and evenly spaced along a row (widths within 10 %; in angle they
 * are exactly even, in tan 6 % over the view). At a ridge of two planes
 * meeting at a 1 degree kink along x = 0 the stripes break: along the
 * diagonals, 3 px before and after the seam disagree in many rows, while
 * across a column inside one plane they agree. */
static void test_zebra(void) {
  static const double plane[12] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  static const double base[24] = {-1, -1, 1, 0, -1, 0, 0, 1, 0, -1, 1, 1,
                                  0,  -1, 0, 1, -1, 1, 1, 1, 1, 0,  1, 0};
  double ridge[24], h = tan(0.5 * 3.14159265358979323846 / 180.0);
  wg_mesh *m = quads(plane, 1), *r;
  wg_image *im = NULL;
  wg_render_options o;
  wg_error e;
  int x, y, k, bent = 0, runs = 0, wmin = 1 << 30, wmax = 0, run = 0;
  int seam = 0, inside = 0, n = 0;
  if (!m) { CHECK(m != NULL); return; }
  wg_image_create(160, 160, NULL, &im, &e);
  top_view(&o);
  o.view.projection = WG_PROJECTION_PERSPECTIVE;
  o.supersample = 2;
  o.zebra = 1;
  o.zebra_stripes = 16;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
  for (y = 12; y < 148; y++)
    for (x = 12; x < 148; x++) bent += stripe(im, x, y) != stripe(im, x + 1, y - 1);
  for (x = 9; x < 152; x++) {
    if (x > 9 && stripe(im, x, 80) != stripe(im, x - 1, 80)) {
      if (runs > 0) {
        wmin = run < wmin ? run : wmin;
        wmax = run > wmax ? run : wmax;
      }
      runs++;
      run = 0;
    }
    run++;
  }
  CHECKF(bent <= 90 && runs >= 6 && wmax <= 1.1 * wmin + 1,
         "zebra on a plane: %d of 18496 pixels differ from their diagonal "
         "neighbour, %d stripes along a row, widths %d..%d", bent, runs, wmin,
         wmax);
  for (k = 0; k < 24; k++) ridge[k] = k % 3 == 2 ? h * base[k] : base[k];
  r = quads(ridge, 2);
  if (!r) { CHECK(r != NULL); return; }
  CHECK_STATUS(wg_render_mesh(r, &o, im, &e), WG_OK);
  for (y = 20; y < 140; y++, n++) {
    seam += stripe(im, 77, y + 3) != stripe(im, 83, y - 3);
    inside += stripe(im, 37, y + 3) != stripe(im, 43, y - 3);
  }
  CHECKF(seam >= n / 3 && inside <= n / 30,
         "zebra at a 1 degree kink: %d of %d diagonals break at the seam "
         "(want >= 1/3), %d inside one plane (want <= 1/30)", seam, n, inside);
  wg_image_free(im);
  wg_mesh_free(m);
  wg_mesh_free(r);
}

/* Flat shading gives one colour per face of a sphere; smooth shading
 * varies inside faces. */
static void test_shading(void) {
  wg_mesh *m = NULL;
  wg_image *im = NULL;
  wg_render_options o;
  wg_error e;
  int x, n, distinct[2];
  CHECK_STATUS(wg_mesh_cube_sphere(2, 1.0, NULL, &m, &e), WG_OK);
  if (!m) return;
  wg_image_create(120, 120, NULL, &im, &e);
  for (n = 0; n < 2; n++) {
    unsigned char last = 0;
    memset(&o, 0, sizeof o);
    o.shading = n ? WG_SHADING_SMOOTH : WG_SHADING_FLAT;
    o.supersample = 1;
    CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_OK);
    distinct[n] = 0;
    for (x = 52; x < 68; x++) {
      unsigned char g = px(im, x, 60)[0];
      distinct[n] += x > 52 && g != last;
      last = g;
    }
  }
  CHECKF(distinct[0] <= 2 && distinct[1] >= 6,
         "shading: flat %d changes along 16 px (want <= 2), smooth %d (want >= 6)",
         distinct[0], distinct[1]);
  wg_image_free(im);
  wg_mesh_free(m);
}

/* Bad input: specific statuses, the image untouched; allocation failure
 * leaks nothing. */
static void test_bad_input(void) {
  static const double sq[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  double s[4] = {0, 1, NAN, 2};
  wg_mesh *m = quads(sq, 1);
  wg_image *im = NULL;
  wg_render_options o;
  wg_error e;
  wgt_counting cnt;
  wg_allocator a;
  long k;
  if (!m) { CHECK(m != NULL); return; }
  CHECK_STATUS(wg_image_create(0, 10, NULL, &im, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_image_create(10, WG_IMAGE_MAX_SIDE + 1, NULL, &im, &e),
               WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_image_create(10, 10, NULL, NULL, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_image_create(20, 20, NULL, &im, &e), WG_OK);
  memset(&o, 0, sizeof o);
  CHECK_STATUS(wg_render_mesh(NULL, &o, im, &e), WG_ERR_INVALID_ARG);
  CHECK_STATUS(wg_render_mesh(m, &o, NULL, &e), WG_ERR_INVALID_ARG);
  o.supersample = 5;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.shading = (wg_shading)99;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.view.set = 1;
  o.view.elevation_deg = 100;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.view.fov_deg = 170;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.outline = WG_OUTLINE_LABELS;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.scalar_min = 2;
  o.scalar_max = 1;
  o.vertex_scalar = s;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_ERR_INVALID_ARG);
  memset(&o, 0, sizeof o);
  o.vertex_scalar = s;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_ERR_NONFINITE);
  CHECKF(e.index == 2 && strstr(e.what, "vertex 2") != NULL, "NaN scalar: %s",
         e.what);
  memset(&o, 0, sizeof o);
  o.isoline_scalar[1] = s;
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_ERR_NONFINITE);
  m->positions[4] = HUGE_VAL;
  memset(&o, 0, sizeof o);
  CHECK_STATUS(wg_render_mesh(m, &o, im, &e), WG_ERR_NONFINITE);
  CHECK(e.index == 1);
  m->positions[4] = 0.0;
  {
    wg_mesh empty = *m;
    empty.num_faces = 0;
    CHECK_STATUS(wg_render_mesh(&empty, &o, im, &e), WG_ERR_EMPTY);
  }
  wg_image_free(im);
  for (k = 1; k < 10; k++) {
    wg_status st;
    im = NULL;
    a = wgt_counting_allocator(&cnt, k);
    st = wg_image_create(30, 20, &a, &im, &e);
    if (st == WG_OK) st = wg_render_mesh(m, &o, im, &e);
    wg_image_free(im);
    if (st == WG_OK) break;
    CHECKF(st == WG_ERR_NOMEM && cnt.live == 0,
           "allocation %ld failing: status %d, %ld blocks alive", k, (int)st,
           cnt.live);
  }
  CHECK(k < 10 && k > 3);
  wg_mesh_free(m);
}

int main(void) {
  test_square_coverage();
  test_depth();
  test_perspective_square();
  test_palette();
  test_colormap_legend();
  test_outlines();
  test_isolines();
  test_zebra();
  test_shading();
  test_bad_input();
  return wgt_summary();
}
