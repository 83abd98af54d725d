/* wgt_surfaces.h - analytic surfaces shared by the curvature tests
 * (each a parametrisation X(u, v) with its domain below in the tests). */
#ifndef WGT_SURFACES_H
#define WGT_SURFACES_H

#include <math.h>

typedef void (*surf_fn)(double u, double v, double out[3]);

typedef struct surface {
  const char *name;
  surf_fn X;
  double u0, u1, v0, v1;
  int periodic_u, periodic_v;
} surface;

WGT_FN void s_sphere(double u, double v, double o[3]) { /* R = 2 */
  o[0] = 2 * cos(v) * cos(u);
  o[1] = 2 * cos(v) * sin(u);
  o[2] = 2 * sin(v);
}
WGT_FN void s_sphere_in(double u, double v, double o[3]) { /* reversed */
  s_sphere(-u, v, o);
}
WGT_FN void s_cylinder(double u, double v, double o[3]) { /* R = 1.5 */
  o[0] = 1.5 * cos(u);
  o[1] = 1.5 * sin(u);
  o[2] = v;
}
WGT_FN void s_torus(double u, double v, double o[3]) { /* R = 3, r = 1 */
  o[0] = (3 + cos(v)) * cos(u);
  o[1] = (3 + cos(v)) * sin(u);
  o[2] = sin(v);
}
WGT_FN void s_ellipsoid(double u, double v, double o[3]) { /* 12, 9, 6 */
  o[0] = 12 * cos(v) * cos(u);
  o[1] = 9 * cos(v) * sin(u);
  o[2] = 6 * sin(v);
}
WGT_FN void s_saddle(double u, double v, double o[3]) {
  o[0] = u;
  o[1] = v;
  o[2] = 0.5 * u * u - 0.3 * v * v + 0.2 * u * v;
}
WGT_FN void s_helicoid(double u, double v, double o[3]) { /* c = 1 */
  o[0] = u * cos(v);
  o[1] = u * sin(v);
  o[2] = v;
}
WGT_FN void s_catenoid(double u, double v, double o[3]) { /* c = 1 */
  o[0] = cosh(v) * cos(u);
  o[1] = cosh(v) * sin(u);
  o[2] = v;
}
WGT_FN void s_enneper(double u, double v, double o[3]) {
  o[0] = u - u * u * u / 3 + u * v * v;
  o[1] = v - v * v * v / 3 + v * u * u;
  o[2] = u * u - v * v;
}

#endif
