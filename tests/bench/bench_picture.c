/* bench_picture: the picture section's targets (issue "Pictures").
 *
 * Speed: a 1600 x 1200 picture (2 x 2 samples per pixel) of a roof of
 * 10^5 quads: panels by label with outlines, zebra stripes, a colour map
 * with k1 and k2 isolines; and the PNG encoding of each (bar: render
 * < 1 s on one core).
 *
 * Size: each PNG against what ImageMagick's convert writes for the same
 * pixels at its default compression (bar: <= 1.5x), when an ImageMagick
 * convert is installed (apt-get install imagemagick); skipped, saying so,
 * otherwise. Readability: ImageMagick reads each file back, and a
 * headless Chromium (apt-get install chromium) shows it, to the same
 * pixels.
 *
 * usage: bench_picture [FACES]   (default 100000) */
#define WEINGARTEN_IMPLEMENTATION
#include "../../weingarten.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static void roof(double u, double v, void *user, double out[3]) {
  (void)user;
  out[0] = u;
  out[1] = v;
  out[2] = 2.0 * sin(0.2 * u) * cos(0.15 * v) + 0.01 * u * v;
}

/* An ImageMagick convert on the PATH (not a stand-in): its command, or
 * NULL. */
static const char *find_convert(void) {
  static const char *const cands[] = {"/usr/bin/convert", "convert-im6.q16",
                                      "convert"};
  size_t i;
  for (i = 0; i < sizeof cands / sizeof cands[0]; i++) {
    char cmd[256], line[256] = "";
    FILE *p;
    snprintf(cmd, sizeof cmd, "%s -version 2>/dev/null", cands[i]);
    p = popen(cmd, "r");
    if (!p) continue;
    if (!fgets(line, sizeof line, p)) line[0] = '\0';
    pclose(p);
    if (strstr(line, "ImageMagick")) return cands[i];
  }
  return NULL;
}

static long file_size(const char *path) {
  FILE *f = fopen(path, "rb");
  long n;
  if (!f) return -1;
  fseek(f, 0, SEEK_END);
  n = ftell(f);
  fclose(f);
  return n;
}

/* 1 when the raw RGB file holds im's pixels exactly, 0 when not, -1 when
 * unreadable. */
static long rgb_matches(const char *path, const wg_image *im) {
  FILE *f = fopen(path, "rb");
  long i, n = (long)im->width * im->height, ok = 1;
  if (!f) return -1;
  for (i = 0; i < n && ok; i++) {
    unsigned char c[3];
    if (fread(c, 1, 3, f) != 3) {
      fclose(f);
      return -1;
    }
    ok = memcmp(c, im->pixels + 4 * i, 3) == 0;
  }
  fclose(f);
  return ok;
}

/* 1 when a headless Chromium (Debian's chromium) shows the PNG file at
 * its natural size with im's pixels (within 2 levels: colour handling),
 * 0 when not, -1 when it could not be run. The screenshot is decoded by
 * tests/png_decode.py. */
static long browser_matches(const char *png_path, const wg_image *im) {
  char cmd[1024];
  FILE *f = fopen("build/bench_picture.html", "w");
  long i, n = (long)im->width * im->height, ok = 1;
  if (!f) return -1;
  fprintf(f, "<!doctype html><html><body style=\"margin:0;background:#f0f\">"
          "<img src=\"%s\" style=\"display:block\"></body></html>\n", png_path);
  fclose(f);
  snprintf(cmd, sizeof cmd,
           "cd build && timeout 120 chromium --headless --no-sandbox --disable-gpu "
           "--hide-scrollbars --force-device-scale-factor=1 --window-size=%d,%d "
           "--screenshot=bench_picture_shot.png file://$PWD/bench_picture.html "
           "> /dev/null 2>&1 && cd .. && python3 tests/png_decode.py decode "
           "build/bench_picture_shot.png build/bench_picture_shot.rgba > /dev/null",
           im->width, im->height);
  if (system(cmd) != 0) return -1;
  f = fopen("build/bench_picture_shot.rgba", "rb");
  if (!f) return -1;
  for (i = 0; i < n && ok; i++) {
    unsigned char c[4];
    int k;
    if (fread(c, 1, 4, f) != 4) {
      fclose(f);
      return -1;
    }
    for (k = 0; k < 3; k++) ok &= abs((int)c[k] - (int)im->pixels[4 * i + k]) <= 2;
  }
  fclose(f);
  return ok;
}

/* PNG size and encode time, and convert's size for the same pixels. */
static void png_row(const char *name, const wg_image *im, double t_render,
                    const char *convert) {
  unsigned char *png = NULL;
  size_t size = 0;
  double t0 = wg__seconds(), t_png;
  long cs = -1;
  wg_error e;
  if (wg_image_encode_png(im, NULL, &png, &size, &e) != WG_OK) {
    printf("%-10s png failed: %s\n", name, e.what);
    return;
  }
  t_png = wg__seconds() - t0;
  if (convert) {
    /* ImageMagick reads our file back to the same pixels */
    char cmd[512];
    FILE *f = fopen("build/bench_picture_ours.png", "wb");
    long same = -1;
    if (f) {
      fwrite(png, 1, size, f);
      fclose(f);
      snprintf(cmd, sizeof cmd, "%s build/bench_picture_ours.png -depth 8 rgb:build/bench_picture_back.rgb",
               convert);
      if (system(cmd) == 0) same = rgb_matches("build/bench_picture_back.rgb", im);
    }
    printf("%-10s ImageMagick reads it back: %s\n", name,
           same == 1 ? "the same pixels" : same == 0 ? "DIFFERENT pixels" : "FAILED");
    if (system("command -v chromium > /dev/null 2>&1") == 0) {
      same = browser_matches("bench_picture_ours.png", im);
      printf("%-10s Chromium shows it: %s\n", name,
             same == 1 ? "the same pixels" : same == 0 ? "DIFFERENT pixels" : "FAILED");
    } else {
      printf("%-10s skip: no chromium (apt-get install chromium): browser not tried\n",
             name);
    }
    f = fopen("build/bench_picture.ppm", "wb");
    int i;
    fprintf(f, "P6 %d %d 255\n", im->width, im->height);
    for (i = 0; i < im->width * im->height; i++) fwrite(im->pixels + 4 * i, 1, 3, f);
    fclose(f);
    snprintf(cmd, sizeof cmd, "%s build/bench_picture.ppm build/bench_picture_im.png",
             convert);
    if (system(cmd) == 0) cs = file_size("build/bench_picture_im.png");
  }
  printf("%-10s render %6.3f s  png %6.3f s  %9zu bytes", name, t_render, t_png,
         size);
  if (cs > 0)
    printf("  convert %9ld bytes  ratio %.3f (bar <= 1.5)%s\n", cs,
           (double)size / cs, (double)size / cs <= 1.5 ? "" : "  MISSED");
  else
    printf("  convert: not measured\n");
  wg_png_free(im, png);
}

int main(int argc, char **argv) {
  int faces = argc > 1 ? atoi(argv[1]) : 100000, side, f, pass;
  const char *convert = find_convert();
  wg_grid_options g;
  wg_mesh *m = NULL;
  wg_curvature *c = NULL;
  wg_image *im = NULL;
  wg_error e;
  int *lab;
  if (faces < 4) faces = 4;
  side = (int)ceil(sqrt(faces * 4.0 / 3.0));
  memset(&g, 0, sizeof g);
  g.nu = side + 1;
  g.nv = (int)ceil(faces / (double)side) + 1;
  g.u0 = -20;
  g.u1 = 20;
  g.v0 = -15;
  g.v1 = 15;
  if (wg_mesh_grid(roof, NULL, &g, &m, &e) != WG_OK ||
      wg_curvature_vertices(m, NULL, &c, &e) != WG_OK ||
      wg_image_create(1600, 1200, NULL, &im, &e) != WG_OK) {
    printf("setup failed: %s\n", e.what);
    return 1;
  }
  printf("bench_picture: %d faces, 1600 x 1200, 2 x 2 samples; %s\n",
         m->num_faces,
         convert ? "ImageMagick convert found" : "skip: no ImageMagick convert "
                                                 "(apt-get install imagemagick)");
  lab = (int *)malloc(sizeof(int) * (size_t)m->num_faces);
  for (f = 0; f < m->num_faces; f++) lab[f] = (f / 7 + (f / (side * 5)) * 3) % 60;
  for (pass = 0; pass < 3; pass++) {
    wg_render_options o;
    double t0;
    static const char *const names[3] = {"labels", "zebra", "k1 map+iso"};
    memset(&o, 0, sizeof o);
    if (pass == 0) {
      o.face_labels = lab;
      o.outline = WG_OUTLINE_FACES;
    } else if (pass == 1) {
      o.zebra = 1;
    } else {
      o.vertex_scalar = c->k1;
      o.isoline_scalar[0] = c->k1;
      o.isoline_scalar[1] = c->k2;
      o.legend_label = "k1";
    }
    t0 = wg__seconds();
    if (wg_render_mesh(m, &o, im, &e) != WG_OK) {
      printf("render failed: %s\n", e.what);
      return 1;
    }
    png_row(names[pass], im, wg__seconds() - t0, convert);
  }
  free(lab);
  wg_image_free(im);
  wg_curvature_free(c);
  wg_mesh_free(m);
  return 0;
}
