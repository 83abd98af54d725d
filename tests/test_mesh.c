/* Tests of the mesh section: creation, validation, connectivity, grids. */
#include "wgtest.h"

static int euler(const wg_mesh *m) {
  return m->num_vertices - m->num_edges + m->num_faces;
}

static void plane(double u, double v, void *user, double out[3]) {
  (void)user;
  out[0] = u;
  out[1] = v;
  out[2] = 0.0;
}

static void torus(double u, double v, void *user, double out[3]) {
  double R = 2.0, r = 0.5;
  (void)user;
  out[0] = (R + r * cos(v)) * cos(u);
  out[1] = (R + r * cos(v)) * sin(u);
  out[2] = r * sin(v);
}

static void cylinder(double u, double v, void *user, double out[3]) {
  (void)user;
  out[0] = cos(u);
  out[1] = sin(u);
  out[2] = v;
}

static void nan_surface(double u, double v, void *user, double out[3]) {
  (void)user;
  out[0] = u;
  out[1] = v;
  out[2] = (u > 0.4 && v > 0.4) ? sqrt(-1.0 - u) : 0.0;
}

static wg_grid_options grid(int nu, int nv, double u1, double v1, int pu,
                         int pv) {
  wg_grid_options g;
  memset(&g, 0, sizeof g);
  g.nu = nu;
  g.nv = nv;
  g.u1 = u1;
  g.v1 = v1;
  g.periodic_u = pu;
  g.periodic_v = pv;
  return g;
}

/* The cube [0,1]^3, faces wound outwards. */
static const double cube_pos[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                    0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
static const int cube_quads[24] = {0, 3, 2, 1, 4, 5, 6, 7, 0, 1, 5, 4,
                                   1, 2, 6, 5, 2, 3, 7, 6, 3, 0, 4, 7};

static void test_open_grid(void) {
  wg_grid_options g = grid(5, 4, 4.0, 3.0, 0, 0);
  wg_mesh *m = NULL;
  wg_error e;
  int ring[8], n, v;
  CHECK_STATUS(wg_mesh_grid(plane, NULL, &g, &m, &e), WG_OK);
  if (!m) return;
  CHECK(m->num_vertices == 20);
  CHECK(m->num_faces == 12);
  CHECK(m->num_edges == 4 * 4 + 5 * 3);
  CHECK(euler(m) == 1);
  CHECK(m->num_boundary_loops == 1);
  CHECK(m->num_isolated_vertices == 0);
  CHECK_NEAR(m->positions[3 * 19 + 0], 4.0, 0);
  CHECK_NEAR(m->positions[3 * 19 + 1], 3.0, 0);
  CHECK(wg_mesh_vertex_valence(m, 0) == 2);
  CHECK(wg_mesh_vertex_valence(m, 1) == 3);
  CHECK(wg_mesh_vertex_valence(m, 6) == 4);
  CHECK(wg_mesh_vertex_is_boundary(m, 0));
  CHECK(wg_mesh_vertex_is_boundary(m, 5));
  CHECK(!wg_mesh_vertex_is_boundary(m, 6));
  CHECK(wg_mesh_face_size(m, 3) == 4);
  CHECK(wg_mesh_face_size(m, 12) == 0);
  /* interior vertex 6 = (1,1): +x, +y, -x, -y neighbours, counter-clockwise
   * about +z = X_u x X_v, starting anywhere */
  n = wg_mesh_vertex_ring(m, 6, ring, 8);
  CHECK(n == 4);
  for (v = 0; v < 4; v++) {
    int a = ring[v], b = ring[(v + 1) % 4];
    double ax = m->positions[3 * a] - 1, ay = m->positions[3 * a + 1] - 1;
    double bx = m->positions[3 * b] - 1, by = m->positions[3 * b + 1] - 1;
    CHECKF(ax * by - ay * bx > 0.5, "ring of 6 not counter-clockwise at %d", v);
  }
  /* boundary vertex 1 = (1,0): from one boundary neighbour to the other */
  n = wg_mesh_vertex_ring(m, 1, ring, 8);
  CHECK(n == 3);
  CHECK(ring[0] == 2 && ring[1] == 6 && ring[2] == 0);
  /* corner 0: neighbours 1 then 5 */
  n = wg_mesh_vertex_ring(m, 0, ring, 1);
  CHECK(n == 2 && ring[0] == 1);
  CHECK(wg_mesh_vertex_ring(m, 20, ring, 8) == -1);
  wg_mesh_free(m);
}

static void test_periodic_grids(void) {
  wg_grid_options g = grid(12, 8, 2 * 3.14159265358979323846,
                        2 * 3.14159265358979323846, 1, 1);
  wg_mesh *m = NULL;
  int v, all4 = 1;
  CHECK_STATUS(wg_mesh_grid(torus, NULL, &g, &m, NULL), WG_OK);
  if (m) {
    CHECK(m->num_vertices == 96 && m->num_faces == 96);
    CHECK(m->num_edges == 192);
    CHECK(euler(m) == 0);
    CHECK(m->num_boundary_loops == 0);
    for (v = 0; v < m->num_vertices; v++)
      if (wg_mesh_vertex_valence(m, v) != 4 || wg_mesh_vertex_is_boundary(m, v))
        all4 = 0;
    CHECK(all4);
    /* normal along X_u x X_v: outward at u = v = 0 (vertex 0) */
    {
      const double *p = m->positions;
      double a[3], b[3], c[3];
      const int *q = m->face_vertices;
      int k;
      for (k = 0; k < 3; k++) {
        a[k] = p[3 * q[1] + k] - p[3 * q[0] + k];
        b[k] = p[3 * q[3] + k] - p[3 * q[0] + k];
      }
      c[0] = a[1] * b[2] - a[2] * b[1];
      CHECK(c[0] > 0);
    }
    wg_mesh_free(m);
  }
  g = grid(10, 5, 2 * 3.14159265358979323846, 1.0, 1, 0);
  m = NULL;
  CHECK_STATUS(wg_mesh_grid(cylinder, NULL, &g, &m, NULL), WG_OK);
  if (m) {
    CHECK(m->num_vertices == 50 && m->num_faces == 40);
    CHECK(euler(m) == 0);
    CHECK(m->num_boundary_loops == 2);
    CHECK(wg_mesh_vertex_valence(m, 0) == 3);
    CHECK(wg_mesh_vertex_valence(m, 15) == 4);
    wg_mesh_free(m);
  }
  g = grid(2, 5, 1, 1, 1, 0);
  CHECK_STATUS(wg_mesh_grid(cylinder, NULL, &g, &m, NULL), WG_ERR_INVALID_ARG);
  g = grid(1, 5, 1, 1, 0, 0);
  CHECK_STATUS(wg_mesh_grid(cylinder, NULL, &g, &m, NULL), WG_ERR_INVALID_ARG);
  g = grid(100000, 100000, 1, 1, 0, 0);
  CHECK_STATUS(wg_mesh_grid(cylinder, NULL, &g, &m, NULL), WG_ERR_OVERFLOW);
  {
    wg_error e;
    g = grid(6, 6, 1, 1, 0, 0);
    CHECK_STATUS(wg_mesh_grid(nan_surface, NULL, &g, &m, &e), WG_ERR_NONFINITE);
    CHECK(e.index == 3 * 6 + 3);
  }
}

static void test_cube_and_copy(void) {
  wg_mesh *m = NULL, *c = NULL;
  int v, ok = 1;
  CHECK_STATUS(wg_mesh_create_quads(cube_pos, 8, cube_quads, 6, NULL, &m, NULL),
               WG_OK);
  if (!m) return;
  CHECK(m->num_edges == 12);
  CHECK(euler(m) == 2);
  CHECK(m->num_boundary_loops == 0);
  for (v = 0; v < 8; v++)
    if (wg_mesh_vertex_valence(m, v) != 3) ok = 0;
  CHECK(ok);
  CHECK_STATUS(wg_mesh_copy(m, &c, NULL), WG_OK);
  if (c) {
    CHECK(c->num_edges == m->num_edges && c->num_vertices == m->num_vertices);
    CHECK(memcmp(c->he_twin, m->he_twin, 24 * sizeof(int)) == 0);
    CHECK(memcmp(c->positions, m->positions, 24 * sizeof(double)) == 0);
    CHECK(c->positions != m->positions);
    wg_mesh_free(c);
  }
  wg_mesh_free(m);
  wg_mesh_free(NULL);
}

static void test_isolated(void) {
  /* a triangle and a quad sharing an edge, vertex 5 isolated */
  double p[18] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 9, 9, 9};
  int off[3] = {0, 3, 7};
  wg_mesh *m = NULL;
  int fv2[7] = {0, 1, 3, 1, 4, 2, 3};
  CHECK_STATUS(wg_mesh_create(p, 6, off, fv2, 2, NULL, &m, NULL), WG_OK);
  if (!m) return;
  CHECK(m->num_isolated_vertices == 1);
  CHECK(m->vertex_halfedge[5] == -1);
  CHECK(wg_mesh_vertex_valence(m, 5) == 0);
  CHECK(!wg_mesh_vertex_is_boundary(m, 5));
  CHECK(m->num_edges == 6);
  CHECK(m->num_boundary_loops == 1);
  wg_mesh_free(m);
}

/* Each rejection with its status and the offending element. */
static void test_rejections(void) {
  double p[3 * 7] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, 0, 0, 2, 1, 0, 0, 0, 1};
  wg_mesh *m = NULL;
  wg_error e;
  {
    int off[2] = {0, 2}, fv[2] = {0, 1};
    CHECK_STATUS(wg_mesh_create(p, 4, off, fv, 1, NULL, &m, &e),
                 WG_ERR_FACE_TOO_SMALL);
    CHECK(e.index == 0);
  }
  {
    int off[3] = {0, 3, 6}, fv[6] = {0, 1, 2, 0, 2, 4};
    CHECK_STATUS(wg_mesh_create(p, 4, off, fv, 2, NULL, &m, &e),
                 WG_ERR_INDEX_RANGE);
    CHECK(e.index == 1);
    fv[5] = -1;
    CHECK_STATUS(wg_mesh_create(p, 4, off, fv, 2, NULL, &m, &e),
                 WG_ERR_INDEX_RANGE);
  }
  {
    int off[3] = {0, 3, 7}, fv[7] = {0, 1, 2, 0, 2, 3, 2};
    CHECK_STATUS(wg_mesh_create(p, 4, off, fv, 2, NULL, &m, &e),
                 WG_ERR_FACE_REPEATED_VERTEX);
    CHECK(e.index == 1);
  }
  {
    double q[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
    int off[2] = {0, 4}, fv[4] = {0, 1, 2, 3};
    q[7] = sqrt(-1.0 - q[0]);
    CHECK_STATUS(wg_mesh_create(q, 4, off, fv, 1, NULL, &m, &e),
                 WG_ERR_NONFINITE);
    CHECK(e.index == 2);
  }
  {
    /* three triangles on the edge (0,1) */
    int off[4] = {0, 3, 6, 9}, fv[9] = {0, 1, 2, 1, 0, 3, 0, 1, 6};
    CHECK_STATUS(wg_mesh_create(p, 7, off, fv, 3, NULL, &m, &e),
                 WG_ERR_NONMANIFOLD_EDGE);
    CHECK(e.index == 2);
  }
  {
    /* the same face twice */
    int off[3] = {0, 3, 6}, fv[6] = {0, 1, 2, 1, 2, 0};
    CHECK_STATUS(wg_mesh_create(p, 3, off, fv, 2, NULL, &m, &e),
                 WG_ERR_NONMANIFOLD_EDGE);
    CHECK(e.index == 1);
  }
  {
    /* second triangle flipped */
    int off[3] = {0, 3, 6}, fv[6] = {0, 1, 2, 0, 2, 3};
    fv[4] = 3;
    fv[5] = 2; /* 0,3,2: edge 0->2? no: edges 0-3,3-2,2-0; first has 2->0 */
    CHECK_STATUS(wg_mesh_create(p, 4, off, fv, 2, NULL, &m, &e),
                 WG_ERR_ORIENTATION);
    CHECK(e.index == 1);
  }
  {
    /* bow tie: two triangles meeting at vertex 2 only */
    int off[3] = {0, 3, 6}, fv[6] = {0, 1, 2, 2, 4, 5};
    CHECK_STATUS(wg_mesh_create(p, 6, off, fv, 2, NULL, &m, &e),
                 WG_ERR_NONMANIFOLD_VERTEX);
    CHECK(e.index == 2);
  }
  {
    /* two closed tetrahedra sharing vertex 0: every edge manifold */
    double t[3 * 7] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1,
                       -1, 0, 0, 0, -1, 0, 0, 0, -1};
    int off[9] = {0, 3, 6, 9, 12, 15, 18, 21, 24};
    int fv[24] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3,
                  0, 5, 4, 0, 4, 6, 0, 6, 5, 4, 5, 6};
    CHECK_STATUS(wg_mesh_create(t, 7, off, fv, 4, NULL, &m, &e), WG_OK);
    if (m) {
      CHECK(euler(m) == 2 + 3); /* first tetrahedron + 3 isolated */
      CHECK(m->num_isolated_vertices == 3);
      wg_mesh_free(m);
      m = NULL;
    }
    CHECK_STATUS(wg_mesh_create(t, 7, off, fv, 8, NULL, &m, &e),
                 WG_ERR_NONMANIFOLD_VERTEX);
    CHECK(e.index == 0);
  }
  {
    int off[2] = {1, 4}, fv[4] = {0, 0, 1, 2};
    CHECK_STATUS(wg_mesh_create(p, 4, off, fv, 1, NULL, &m, &e),
                 WG_ERR_INVALID_ARG);
    CHECK_STATUS(wg_mesh_create(p, -1, off, fv, 1, NULL, &m, &e),
                 WG_ERR_INVALID_ARG);
    CHECK_STATUS(wg_mesh_create(NULL, 4, off, fv, 1, NULL, &m, &e),
                 WG_ERR_INVALID_ARG);
  }
  {
    wg_mesh_options d;
    int off[2] = {0, 3}, fv[3] = {0, 1, 2};
    memset(&d, 0, sizeof d);
    d.allocator.alloc = wgt_count_alloc;
    CHECK_STATUS(wg_mesh_create(p, 4, off, fv, 1, &d, &m, &e),
                 WG_ERR_INVALID_ARG);
  }
}

/* Fail the k-th allocation for every k until success. */
static void test_alloc_failures(void) {
  long k;
  int ok = 1, done = 0;
  for (k = 1; k < 200 && !done; k++) {
    wgt_counting c;
    wg_mesh_options d;
    wg_mesh *m = NULL, *cp = NULL;
    wg_status s;
    memset(&d, 0, sizeof d);
    d.allocator = wgt_counting_allocator(&c, k);
    s = wg_mesh_create_quads(cube_pos, 8, cube_quads, 6, &d, &m, NULL);
    if (s == WG_OK) {
      s = wg_mesh_copy(m, &cp, NULL);
      if (s == WG_OK) {
        done = 1;
        wg_mesh_free(cp);
      } else if (s != WG_ERR_NOMEM) {
        ok = 0;
      }
      wg_mesh_free(m);
    } else if (s != WG_ERR_NOMEM) {
      ok = 0;
    }
    if (c.live != 0) ok = 0;
    CHECKF(ok, "allocation failure %ld: status %d live %ld", k, (int)s, c.live);
    if (!ok) break;
  }
  CHECK(done);
  done = 0;
  for (k = 1; k < 200 && !done; k++) {
    wgt_counting c;
    wg_grid_options g = grid(6, 5, 1, 1, 1, 0);
    wg_mesh *m = NULL;
    wg_status s;
    g.allocator = wgt_counting_allocator(&c, k);
    s = wg_mesh_grid(cylinder, NULL, &g, &m, NULL);
    if (s == WG_OK) done = 1;
    wg_mesh_free(m);
    CHECKF((s == WG_OK || s == WG_ERR_NOMEM) && c.live == 0,
           "grid allocation failure %ld: status %d live %ld", k, (int)s, c.live);
  }
  CHECK(done);
}

static void cross_normal(const wg_mesh *m, int f, double n[3]) {
  /* quad normal from its diagonals */
  const int *q = m->face_vertices + m->face_offsets[f];
  const double *p = m->positions;
  double a[3], b[3];
  int k;
  for (k = 0; k < 3; k++) {
    a[k] = p[3 * q[2] + k] - p[3 * q[0] + k];
    b[k] = p[3 * q[3] + k] - p[3 * q[1] + k];
  }
  n[0] = a[1] * b[2] - a[2] * b[1];
  n[1] = a[2] * b[0] - a[0] * b[2];
  n[2] = a[0] * b[1] - a[1] * b[0];
}

static double face_centre_dot(const wg_mesh *m, int f, const double *axis_pt) {
  const int *q = m->face_vertices + m->face_offsets[f];
  double n[3], c[3] = {0, 0, 0};
  int k, j;
  cross_normal(m, f, n);
  for (j = 0; j < 4; j++)
    for (k = 0; k < 3; k++) c[k] += 0.25 * m->positions[3 * q[j] + k];
  if (axis_pt) {
    c[0] -= axis_pt[0];
    c[1] -= axis_pt[1];
    c[2] -= axis_pt[2];
  }
  return n[0] * c[0] + n[1] * c[1] + n[2] * c[2];
}

static void profile_cone(double t, void *user, double out[2]) {
  (void)user;
  out[0] = 1.0 + 0.5 * t;
  out[1] = t;
}

static void test_generators(void) {
  const double pi = 3.14159265358979323846;
  wg_grid_options g;
  wg_mesh *m = NULL;
  wg_surface_params sp;
  wg_mesh_stats st;
  int v, f, ok;
  double origin[3] = {0, 0, 0};
  /* sphere patch of radius 3: on the sphere, outward, a disc */
  memset(&sp, 0, sizeof sp);
  sp.a = 3.0;
  g = grid(9, 7, 2.0, 1.2, 0, 0);
  g.u0 = -0.5;
  g.v0 = -1.0;
  CHECK_STATUS(wg_mesh_grid(wg_surface_sphere, &sp, &g, &m, NULL), WG_OK);
  if (m) {
    ok = 1;
    for (v = 0; v < m->num_vertices; v++) {
      const double *p = m->positions + 3 * v;
      if (fabs(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 3.0) > 1e-14)
        ok = 0;
    }
    CHECK(ok);
    ok = 1;
    for (f = 0; f < m->num_faces; f++)
      if (face_centre_dot(m, f, origin) <= 0) ok = 0;
    CHECK(ok);
    wg_mesh_get_stats(m, &st);
    CHECK(st.euler_characteristic == 1 && st.boundary_loops == 1);
    CHECK(st.irregular_vertices == 0);
    wg_mesh_free(m);
    m = NULL;
  }
  /* default torus R = 2, r = 1: |rho - 2|^2 + z^2 = 1, outward, chi 0 */
  g = grid(16, 10, 2 * pi, 2 * pi, 1, 1);
  CHECK_STATUS(wg_mesh_grid(wg_surface_torus, NULL, &g, &m, NULL), WG_OK);
  if (m) {
    ok = 1;
    for (v = 0; v < m->num_vertices; v++) {
      const double *p = m->positions + 3 * v;
      double rho = sqrt(p[0] * p[0] + p[1] * p[1]);
      if (fabs((rho - 2) * (rho - 2) + p[2] * p[2] - 1) > 1e-14) ok = 0;
    }
    CHECK(ok);
    ok = 1;
    for (f = 0; f < m->num_faces; f++) {
      /* outward: away from the core circle */
      const int *q = m->face_vertices + m->face_offsets[f];
      const double *p = m->positions + 3 * q[0];
      double rho = sqrt(p[0] * p[0] + p[1] * p[1]);
      double core[3];
      core[0] = 2 * p[0] / rho;
      core[1] = 2 * p[1] / rho;
      core[2] = 0;
      if (face_centre_dot(m, f, core) <= 0) ok = 0;
    }
    CHECK(ok);
    wg_mesh_get_stats(m, &st);
    CHECK(st.euler_characteristic == 0 && st.boundary_loops == 0);
    CHECK(st.irregular_vertices == 0 && st.quads == 160);
    wg_mesh_free(m);
    m = NULL;
  }
  /* catenoid: rho = cosh z, two boundary loops, chi 0 */
  g = grid(12, 6, 2 * pi, 1.0, 1, 0);
  g.v0 = -1.0;
  CHECK_STATUS(wg_mesh_grid(wg_surface_catenoid, NULL, &g, &m, NULL), WG_OK);
  if (m) {
    ok = 1;
    for (v = 0; v < m->num_vertices; v++) {
      const double *p = m->positions + 3 * v;
      if (fabs(sqrt(p[0] * p[0] + p[1] * p[1]) - cosh(p[2])) > 1e-14) ok = 0;
    }
    CHECK(ok);
    wg_mesh_get_stats(m, &st);
    CHECK(st.euler_characteristic == 0 && st.boundary_loops == 2);
    wg_mesh_free(m);
    m = NULL;
  }
  /* helicoid: z = rise * angle / 2pi, x, y on the ruling */
  memset(&sp, 0, sizeof sp);
  sp.a = 2.0;
  g = grid(9, 5, 4 * pi, 1.0, 0, 0);
  g.v0 = -1.0;
  CHECK_STATUS(wg_mesh_grid(wg_surface_helicoid, &sp, &g, &m, NULL), WG_OK);
  if (m) {
    const double *p = m->positions + 3 * (2 * 9 + 4); /* u = 2pi, v = 0 */
    const double *q = m->positions + 3 * (4 * 9 + 2); /* u = pi, v = 1 */
    CHECK_NEAR(p[2], 2.0, 1e-15);
    CHECK_NEAR(q[0], -1.0, 1e-15);
    CHECK_NEAR(q[2], 1.0, 1e-15);
    wg_mesh_free(m);
    m = NULL;
  }
  /* revolution and helical surfaces from a cone profile */
  memset(&sp, 0, sizeof sp);
  sp.profile = profile_cone;
  sp.a = 3.0;
  g = grid(8, 4, 2 * pi, 1.0, 1, 0);
  CHECK_STATUS(wg_mesh_grid(wg_surface_revolution, &sp, &g, &m, NULL), WG_OK);
  if (m) {
    const double *p = m->positions + 3 * (3 * 8 + 2); /* u = pi/2, t = 1 */
    CHECK_NEAR(p[0], 0.0, 1e-15);
    CHECK_NEAR(p[1], 1.5, 1e-15);
    CHECK_NEAR(p[2], 1.0, 1e-15);
    wg_mesh_free(m);
    m = NULL;
  }
  g = grid(9, 4, 2 * pi, 1.0, 0, 0);
  CHECK_STATUS(wg_mesh_grid(wg_surface_helical, &sp, &g, &m, NULL), WG_OK);
  if (m) {
    const double *p = m->positions + 3 * (3 * 9 + 8); /* u = 2pi, t = 1 */
    CHECK_NEAR(p[0], 1.5, 1e-15);
    CHECK_NEAR(p[2], 1.0 + 3.0, 1e-14);
    wg_mesh_free(m);
    m = NULL;
  }
  /* Enneper at (u, v) = (1, 1): (5/3, 5/3, 0); normal +z at the origin */
  g = grid(5, 5, 1.0, 1.0, 0, 0);
  g.u0 = g.v0 = -1.0;
  CHECK_STATUS(wg_mesh_grid(wg_surface_enneper, NULL, &g, &m, NULL), WG_OK);
  if (m) {
    const double *p = m->positions + 3 * 24;
    double n[3];
    CHECK_NEAR(p[0], 5.0 / 3.0, 1e-15);
    CHECK_NEAR(p[1], 5.0 / 3.0, 1e-15);
    CHECK_NEAR(p[2], 0.0, 1e-15);
    cross_normal(m, 2 * 4 + 2, n); /* the quad at (0,0)-(0.5,0.5) */
    CHECK(n[2] > 0);
    wg_mesh_free(m);
  }
}

/* Statistics: chi, irregular vertices, face sizes, edge lengths. */
static void test_stats(void) {
  wg_mesh *m = NULL;
  wg_mesh_stats s;
  /* three quads around a valence-3 centre (a hexagon) */
  double p[21];
  int quads[12] = {6, 0, 1, 2, 6, 2, 3, 4, 6, 4, 5, 0};
  int k;
  for (k = 0; k < 6; k++) {
    p[3 * k] = cos(k * 3.14159265358979323846 / 3);
    p[3 * k + 1] = sin(k * 3.14159265358979323846 / 3);
    p[3 * k + 2] = 0;
  }
  p[18] = p[19] = p[20] = 0;
  CHECK_STATUS(wg_mesh_create_quads(p, 7, quads, 3, NULL, &m, NULL), WG_OK);
  if (m) {
    wg_mesh_get_stats(m, &s);
    CHECK(s.vertices == 7 && s.faces == 3 && s.quads == 3 && s.edges == 9);
    CHECK(s.euler_characteristic == 1 && s.boundary_loops == 1);
    CHECK(s.irregular_vertices == 1 && s.irregular_interior == 1);
    CHECK(wg_mesh_vertex_is_irregular(m, 6));
    CHECK(!wg_mesh_vertex_is_irregular(m, 1)); /* boundary valence 2 */
    CHECK(!wg_mesh_vertex_is_irregular(m, 2)); /* boundary valence 3 */
    CHECK(s.boundary_edges == 6 && s.boundary_vertices == 6);
    CHECK(s.face_size_count[4] == 3 && s.max_face_size == 4);
    CHECK_NEAR(s.edge_min, 1.0, 1e-15);
    CHECK_NEAR(s.edge_max, 1.0, 1e-15);
    CHECK_NEAR(s.edge_mean, 1.0, 1e-15);
    CHECK_NEAR(s.bbox_min[0], -1.0, 0);
    CHECK_NEAR(s.bbox_max[0], 1.0, 0);
    wg_mesh_free(m);
    m = NULL;
  }
  /* the cube: chi 2, all 8 vertices interior with valence 3 */
  CHECK_STATUS(wg_mesh_create_quads(cube_pos, 8, cube_quads, 6, NULL, &m, NULL),
               WG_OK);
  if (m) {
    wg_mesh_get_stats(m, &s);
    CHECK(s.euler_characteristic == 2 && s.irregular_vertices == 8);
    CHECK(s.irregular_boundary == 0 && s.boundary_loops == 0);
    wg_mesh_free(m);
    m = NULL;
  }
  /* a boundary vertex of valence 4 is irregular: an L-shaped region's
   * inner corner has valence 4 on the boundary... use 3 quads of a 2x2
   * block: the missing quad's corner (1,1) is on the boundary, valence 4 */
  {
    double q[27];
    int quads3[12] = {0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 7, 6};
    int i, j;
    for (j = 0; j < 3; j++)
      for (i = 0; i < 3; i++) {
        q[3 * (3 * j + i)] = i;
        q[3 * (3 * j + i) + 1] = j;
        q[3 * (3 * j + i) + 2] = 0;
      }
    CHECK_STATUS(wg_mesh_create_quads(q, 9, quads3, 3, NULL, &m, NULL), WG_OK);
    if (m) {
      wg_mesh_get_stats(m, &s);
      CHECK(wg_mesh_vertex_is_boundary(m, 4) &&
            wg_mesh_vertex_valence(m, 4) == 4);
      CHECK(s.irregular_vertices == 1 && s.irregular_boundary == 1);
      CHECK(s.isolated_vertices == 1); /* vertex 8 */
      CHECK(s.euler_characteristic == 9 - 10 + 3);
      wg_mesh_free(m);
    }
  }
  /* a mixed mesh's face sizes */
  {
    double q[18] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0, 0, 1, 0};
    int off[3] = {0, 3, 8}, fv[8] = {0, 1, 5, 1, 2, 3, 4, 5};
    m = NULL;
    CHECK_STATUS(wg_mesh_create(q, 6, off, fv, 2, NULL, &m, NULL), WG_OK);
    if (m) {
      wg_mesh_get_stats(m, &s);
      CHECK(s.triangles == 1 && s.quads == 0 && s.other_faces == 1);
      CHECK(s.face_size_count[3] == 1 && s.face_size_count[5] == 1);
      CHECK(s.max_face_size == 5);
      wg_mesh_free(m);
    }
  }
  wg_mesh_get_stats(NULL, &s);
  CHECK(s.vertices == 0);
}

/* A disc of n triangles around vertex 0: the high-valence path. */
static void test_fan(void) {
  enum { N = 200 };
  double p[3 * (N + 1)];
  int off[N + 1], fv[3 * N], ring[N + 8], k, ok = 1;
  wg_mesh *m = NULL;
  p[0] = p[1] = p[2] = 0;
  for (k = 0; k < N; k++) {
    double a = 2 * 3.14159265358979323846 * k / N;
    p[3 * (k + 1)] = cos(a);
    p[3 * (k + 1) + 1] = sin(a);
    p[3 * (k + 1) + 2] = 0;
    fv[3 * k] = 0;
    fv[3 * k + 1] = 1 + k;
    fv[3 * k + 2] = 1 + (k + 1) % N;
    off[k] = 3 * k;
  }
  off[N] = 3 * N;
  CHECK_STATUS(wg_mesh_create(p, N + 1, off, fv, N, NULL, &m, NULL), WG_OK);
  if (!m) return;
  CHECK(wg_mesh_vertex_valence(m, 0) == N && !wg_mesh_vertex_is_boundary(m, 0));
  CHECK(wg_mesh_vertex_ring(m, 0, ring, N + 8) == N);
  for (k = 0; k < N; k++)
    if (ring[(k + 1) % N] != 1 + (ring[k] - 1 + 1) % N) ok = 0;
  CHECK(ok);
  CHECK(m->num_edges == 2 * N && m->num_boundary_loops == 1);
  CHECK(m->num_vertices - m->num_edges + m->num_faces == 1);
  wg_mesh_free(m);
  /* the same fan with one triangle flipped */
  fv[3 * 77 + 1] = 1 + 78;
  fv[3 * 77 + 2] = 1 + 77;
  CHECK_STATUS(wg_mesh_create(p, N + 1, off, fv, N, NULL, &m, NULL),
               WG_ERR_ORIENTATION);
}

static void test_cube_sphere(void) {
  int n, v, f, ok;
  double origin[3] = {0, 0, 0};
  for (n = 1; n <= 6; n++) {
    wg_mesh *m = NULL;
    wg_mesh_stats st;
    CHECK_STATUS(wg_mesh_cube_sphere(n, 2.5, NULL, &m, NULL), WG_OK);
    if (!m) continue;
    wg_mesh_get_stats(m, &st);
    CHECKF(st.vertices == 6 * n * n + 2 && st.quads == 6 * n * n &&
               st.edges == 12 * n * n,
           "n %d: V %d F %d E %d", n, st.vertices, st.quads, st.edges);
    CHECK(st.euler_characteristic == 2 && st.boundary_loops == 0);
    CHECK(st.irregular_vertices == 8 && st.irregular_interior == 8);
    ok = 1;
    for (v = 0; v < m->num_vertices; v++) {
      const double *p = m->positions + 3 * v;
      if (fabs(sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]) - 2.5) > 1e-14)
        ok = 0;
    }
    CHECK(ok);
    ok = 1;
    for (f = 0; f < m->num_faces; f++)
      if (face_centre_dot(m, f, origin) <= 0) ok = 0;
    CHECK(ok);
    if (n == 6) /* equiangular: edge lengths within a factor 1.5 */
      CHECKF(st.edge_max < 1.5 * st.edge_min, "edges %g .. %g", st.edge_min,
             st.edge_max);
    wg_mesh_free(m);
  }
  {
    wg_mesh *m = NULL;
    CHECK_STATUS(wg_mesh_cube_sphere(0, 1, NULL, &m, NULL), WG_ERR_INVALID_ARG);
    CHECK_STATUS(wg_mesh_cube_sphere(100000, 1, NULL, &m, NULL),
                 WG_ERR_OVERFLOW);
  }
  {
    long k;
    int done = 0;
    for (k = 1; k < 100 && !done; k++) {
      wgt_counting c;
      wg_mesh_options d;
      wg_mesh *m = NULL;
      wg_status s;
      memset(&d, 0, sizeof d);
      d.allocator = wgt_counting_allocator(&c, k);
      s = wg_mesh_cube_sphere(3, 1, &d, &m, NULL);
      if (s == WG_OK) done = 1;
      wg_mesh_free(m);
      CHECKF((s == WG_OK || s == WG_ERR_NOMEM) && c.live == 0,
             "cube sphere allocation failure %ld: %d live %ld", k, (int)s,
             c.live);
    }
    CHECK(done);
  }
}

static void test_face_geometry(void) {
  /* a planar pentagon in the plane x + y + z = 1, CCW about (1,1,1) */
  double p[15];
  int off[2] = {0, 5}, fv[5] = {0, 1, 2, 3, 4}, k;
  double e1[3] = {0.70710678118654752, -0.70710678118654752, 0};
  double e2[3] = {0.40824829046386302, 0.40824829046386302,
                  -0.81649658092772603};
  double n[3], c[3], area, r = 2.0, want;
  wg_mesh *m = NULL;
  /* e1 x e2 = (1,1,1)/sqrt 3 */
  for (k = 0; k < 5; k++) {
    double a = 2 * 3.14159265358979323846 * k / 5;
    int j;
    for (j = 0; j < 3; j++)
      p[3 * k + j] = 1.0 / 3.0 + r * (cos(a) * e1[j] + sin(a) * e2[j]);
  }
  CHECK_STATUS(wg_mesh_create(p, 5, off, fv, 1, NULL, &m, NULL), WG_OK);
  if (!m) return;
  area = wg_mesh_face_normal(m, 0, n);
  want = 0.5 * 5 * r * r * sin(2 * 3.14159265358979323846 / 5);
  CHECK_NEAR(area, want, 1e-14);
  CHECK_NEAR(n[0], 1 / sqrt(3.0), 1e-15);
  CHECK_NEAR(n[1], 1 / sqrt(3.0), 1e-15);
  CHECK_NEAR(n[2], 1 / sqrt(3.0), 1e-15);
  wg_mesh_face_centroid(m, 0, c);
  CHECK_NEAR(c[0], 1.0 / 3.0, 1e-15);
  CHECK_NEAR(c[2], 1.0 / 3.0, 1e-15);
  /* degenerate: all corners on a line */
  for (k = 0; k < 5; k++) {
    p[3 * k] = k;
    p[3 * k + 1] = 2 * k;
    p[3 * k + 2] = 0;
  }
  wg_mesh_free(m);
  m = NULL;
  CHECK_STATUS(wg_mesh_create(p, 5, off, fv, 1, NULL, &m, NULL), WG_OK);
  if (m) {
    CHECK(wg_mesh_face_normal(m, 0, n) == 0.0);
    CHECK(n[0] == 0.0 && n[1] == 0.0 && n[2] == 0.0);
    wg_mesh_free(m);
  }
}

/* wg_mesh_check on meshes with known defects: a bow-tie, a zero-area
 * quad, a fold, an unwelded pair, a lifted corner (planarity h /
 * sqrt(2 h^2 + 4) over the mean edge, by hand). */
static wg_mesh *check_quads(const double *p, int nv, const int *q, int nq) {
  wg_mesh *m = NULL;
  wg_error e;
  if (wg_mesh_create_quads(p, nv, q, nq, NULL, &m, &e) != WG_OK)
    printf("check_quads: %s\n", e.what);
  return m;
}

static void test_checks(void) {
  static const double grid[24] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 0, 1, 0,
                                  1, 1, 0, 2, 1, 0, 0, 2, 0, 1, 2, 0};
  static const int gq[8] = {0, 1, 4, 3, 1, 2, 5, 4};
  static const double bow[12] = {0, 0, 0, 1, 1, 0, 1, 0, 0, 0, 1, 0};
  static const double flat[12] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 3, 0, 0};
  static const int q1[4] = {0, 1, 2, 3};
  /* the second quad folded back over the first along x = 1 */
  static const double fold[18] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                  0.2, 0, 0.1, 0.2, 1, 0.1};
  static const int fq[8] = {0, 1, 2, 3, 1, 4, 5, 2};
  static const double apart[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                   1, 0, 0, 2, 0, 0, 2, 1, 0, 1, 1, 0};
  static const int aq[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  double lift[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0.1, 0, 1, 0}, want;
  wg_mesh_checks c;
  wg_mesh *m;
  m = check_quads(grid, 6, gq, 2);
  if (m) {
    CHECK_STATUS(wg_mesh_check(m, 0.0, &c, NULL), WG_OK);
    CHECKF(c.folded_faces == 0 && c.zero_area_faces == 0 && c.folded_edges == 0 &&
               c.components == 1 && c.duplicate_vertices == 0 && c.quads == 2 &&
               c.planarity_max == 0.0 && c.first_folded_edge == -1,
           "clean grid: %d %d %d %d %d %g", c.folded_faces, c.zero_area_faces,
           c.folded_edges, c.components, c.duplicate_vertices, c.planarity_max);
    CHECK_STATUS(wg_mesh_check(m, -1.0, &c, NULL), WG_ERR_INVALID_ARG);
    CHECK_STATUS(wg_mesh_check(NULL, 0.0, &c, NULL), WG_ERR_INVALID_ARG);
    wg_mesh_free(m);
  }
  m = check_quads(bow, 4, q1, 1);
  if (m) {
    CHECK_STATUS(wg_mesh_check(m, 0.0, &c, NULL), WG_OK);
    CHECKF(c.folded_faces == 1 && c.first_folded_face == 0, "bow-tie: %d",
           c.folded_faces);
    wg_mesh_free(m);
  }
  m = check_quads(flat, 4, q1, 1);
  if (m) {
    CHECK_STATUS(wg_mesh_check(m, 0.0, &c, NULL), WG_OK);
    CHECKF(c.zero_area_faces == 1 && c.folded_faces == 0, "zero area: %d",
           c.zero_area_faces);
    wg_mesh_free(m);
  }
  m = check_quads(fold, 6, fq, 2);
  if (m) {
    CHECK_STATUS(wg_mesh_check(m, 0.0, &c, NULL), WG_OK);
    CHECKF(c.folded_edges == 1 && c.first_folded_edge >= 0 && c.components == 1,
           "fold: %d folded edges", c.folded_edges);
    wg_mesh_free(m);
  }
  m = check_quads(apart, 8, aq, 2);
  if (m) {
    CHECK_STATUS(wg_mesh_check(m, 0.0, &c, NULL), WG_OK);
    CHECKF(c.components == 2 && c.duplicate_vertices == 2,
           "unwelded: %d components, %d duplicates", c.components,
           c.duplicate_vertices);
    CHECK_STATUS(wg_mesh_check(m, 0.5, &c, NULL), WG_OK);
    CHECK(c.duplicate_vertices == 2 && c.weld_tolerance == 0.5);
    wg_mesh_free(m);
  }
  m = check_quads(lift, 4, q1, 1);
  if (m) {
    /* edges 1, sqrt(1.01), sqrt(1.01), 1 */
    want = 0.1 / sqrt(2 * 0.01 + 4) / (0.5 * (1.0 + sqrt(1.01)));
    CHECK_STATUS(wg_mesh_check(m, 0.0, &c, NULL), WG_OK);
    CHECKF(fabs(c.planarity_max - want) < 1e-14 && c.planarity_max_face == 0 &&
               fabs(c.planarity_median - want) < 1e-14,
           "planarity %.17g, want %.17g", c.planarity_max, want);
    wg_mesh_free(m);
  }
}

int main(void) {
  test_checks();
  test_generators();
  test_stats();
  test_face_geometry();
  test_cube_sphere();
  test_fan();
  test_open_grid();
  test_periodic_grids();
  test_cube_and_copy();
  test_isolated();
  test_rejections();
  test_alloc_failures();
  return wgt_summary();
}
