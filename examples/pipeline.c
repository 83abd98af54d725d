/* pipeline.c - the whole library in one short program: read a quad mesh
 * (or make a catenoid piece when no file is given), estimate principal
 * curvatures, cluster the panels into ceil(sqrt(N)) molds, fit shared mold
 * shapes and print the Table-1 row.
 *
 *   build/examples/pipeline [MESH.obj|MESH.off]
 */
#define WEINGARTEN_IMPLEMENTATION
#include "../weingarten.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

/* Catenoid x = c cosh(v/c) (cos u, sin u), z = v with waist radius c (m). */
static void catenoid(double u, double v, void *user, double out[3]) {
  double c = *(const double *)user;
  out[0] = c * cosh(v / c) * cos(u);
  out[1] = c * cosh(v / c) * sin(u);
  out[2] = v;
}

static int fail(const char *what, wg_status s, const wg_error *e) {
  fprintf(stderr, "pipeline: %s: %s%s%s (%s)\n", what, e->file,
          e->file[0] ? ": " : "", e->what, wg_status_string(s));
  return 2;
}

int main(int argc, char **argv) {
  wg_mesh *m = NULL;
  wg_curvature *c = NULL;
  wg_panel_result *r = NULL;
  wg_curvature_options co;
  wg_panel_options po;
  wg_error e;
  wg_status s;
  double waist = 6.0, k1 = 0, k2 = 0;
  int v;

  if (argc > 1) {
    s = wg_mesh_read_file(argv[1], NULL, &m, &e);
    if (s != WG_OK) return fail("reading the mesh", s, &e);
  } else {
    wg_grid_options g;
    memset(&g, 0, sizeof g);
    g.nu = 33; /* 32 x 15 = 480 quads around half the catenoid */
    g.nv = 16;
    g.u0 = 0;
    g.u1 = 3.14159265358979323846;
    g.v0 = -6;
    g.v1 = 6;
    s = wg_mesh_grid(catenoid, &waist, &g, &m, &e);
    if (s != WG_OK) return fail("making the catenoid", s, &e);
  }

  memset(&co, 0, sizeof co); /* zero = the documented defaults */
  s = wg_curvature_vertices(m, &co, &c, &e);
  if (s != WG_OK) return fail("curvature", s, &e);
  for (v = 0; v < c->count; v++) {
    k1 += c->k1[v];
    k2 += c->k2[v];
  }
  printf("%d vertices, %d faces; mean k1 %.4g, mean k2 %.4g (1/unit)\n",
         m->num_vertices, m->num_faces, k1 / c->count, k2 / c->count);

  memset(&po, 0, sizeof po); /* k = ceil(sqrt(N)) molds, cubic shapes */
  s = wg_panel_solve(m, &po, &r, &e);
  if (s != WG_OK) return fail("paneling", s, &e);
  printf("molds panels gap_median gap_max kink_median_deg kink_max_deg\n");
  printf("%d %d %.4g %.4g %.4g %.4g\n", r->report.molds, r->report.panels,
         r->report.gap_median, r->report.gap_max, r->report.kink_median_deg,
         r->report.kink_max_deg);

  wg_panel_result_free(r);
  wg_curvature_free(c);
  wg_mesh_free(m);
  return 0;
}
