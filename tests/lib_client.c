/* A host program linked against build/libweingarten.a or .so (make
 * check-static runs both): the header's declarations only, the
 * implementation from the library. Prints the version and the curvature
 * of a sphere patch; exits 1 if either is wrong. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../weingarten.h"

int main(void) {
  wg_grid_options g;
  wg_mesh *m = NULL;
  wg_curvature *c = NULL;
  wg_surface_params p;
  int bad;
  memset(&g, 0, sizeof g);
  memset(&p, 0, sizeof p);
  g.nu = g.nv = 21;
  g.u0 = 0.0;
  g.u1 = 1.0;
  g.v0 = -0.5;
  g.v1 = 0.5;
  p.a = 2.0;
  if (wg_mesh_grid(wg_surface_sphere, &p, &g, &m, NULL) != WG_OK) return 1;
  if (wg_curvature_vertices(m, NULL, &c, NULL) != WG_OK) return 1;
  /* an interior vertex of a radius-2 sphere: k1 = k2 = 1/2, to the
   * estimator's O(h^2) error on this grid (h = 0.1: 0.4 %) */
  bad = strcmp(wg_version_string(), WG_VERSION_STRING) != 0 ||
        fabs(c->k1[220] - 0.5) > 5e-3 || fabs(c->k2[220] - 0.5) > 5e-3;
  printf("lib_client: weingarten %s, k1 %.6f k2 %.6f\n", wg_version_string(),
         c->k1[220], c->k2[220]);
  wg_curvature_free(c);
  wg_mesh_free(m);
  return bad;
}
