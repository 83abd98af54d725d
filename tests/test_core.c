/* Tests of section 1 (core): status strings, PRNG, allocator resolution. */
#include "wgtest.h"

static void test_status_strings(void) {
  int s;
  CHECK(strcmp(wg_status_string(WG_OK), "ok") == 0);
  CHECK(strcmp(wg_status_string(WG_ERR_NOMEM), "out of memory") == 0);
  for (s = 0; s < (int)WG_STATUS_COUNT; s++) {
    const char *m = wg_status_string((wg_status)s);
    CHECKF(m && m[0] && strcmp(m, "unknown status") != 0, "status %d", s);
  }
  CHECK(strcmp(wg_status_string((wg_status)-1), "unknown status") == 0);
  CHECK(strcmp(wg_status_string(WG_STATUS_COUNT), "unknown status") == 0);
}

/* xoshiro256** reference: seeding state directly with s = {1,2,3,4} gives
 * 11520, 0, 1509978240, 1215971899390074240 (the authors' C code). */
static void test_rng_reference(void) {
  wg_rng r;
  r.s[0] = 1;
  r.s[1] = 2;
  r.s[2] = 3;
  r.s[3] = 4;
  CHECK(wg_rng_next(&r) == 11520ull);
  CHECK(wg_rng_next(&r) == 0ull);
  CHECK(wg_rng_next(&r) == 1509978240ull);
  CHECK(wg_rng_next(&r) == 1215971899390074240ull);
}

static void test_rng_distribution(void) {
  wg_rng r, r2;
  double sum = 0, sum2 = 0, nsum = 0, nsum2 = 0;
  long counts[7] = {0, 0, 0, 0, 0, 0, 0};
  int i, n = 200000, ok = 1;
  wg_rng_seed(&r, 42);
  wg_rng_seed(&r2, 42);
  for (i = 0; i < 100; i++) ok &= wg_rng_next(&r) == wg_rng_next(&r2);
  CHECK(ok);
  for (i = 0; i < n; i++) {
    double u = wg_rng_uniform(&r), g = wg_rng_normal(&r);
    ok &= u >= 0.0 && u < 1.0;
    sum += u;
    sum2 += u * u;
    nsum += g;
    nsum2 += g * g;
    counts[wg_rng_below(&r, 7)]++;
  }
  CHECK(ok);
  /* mean 1/2, variance 1/12; standard errors about 6.5e-4 and 2e-4 */
  CHECK_NEAR(sum / n, 0.5, 4e-3);
  CHECK_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 12.0, 2e-3);
  CHECK_NEAR(nsum / n, 0.0, 1e-2);
  CHECK_NEAR(nsum2 / n, 1.0, 2e-2);
  for (i = 0; i < 7; i++) CHECK_NEAR(counts[i] / (double)n, 1.0 / 7.0, 5e-3);
  CHECK(wg_rng_below(&r, 1) == 0);
}

/* A partly given allocator gets one message wherever it is passed. */
static void test_partial_allocator_message(void) {
  static const char msg[] =
      "the allocator is partial: give alloc, realloc and free, or none";
  const double pos[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0}, pts[4] = {0, 1, 2, 3};
  const int tri[3] = {0, 1, 2};
  wg_allocator part;
  wg_mesh_options mo;
  wg_grid_options go;
  wg_cluster_options co;
  wg_mesh *m = NULL;
  wg_clustering *c = NULL;
  wg_image *img = NULL;
  unsigned char *z = NULL;
  size_t zn = 0;
  wg_error e;
  memset(&part, 0, sizeof part);
  part.alloc = wgt_count_alloc;
  memset(&mo, 0, sizeof mo);
  mo.allocator = part;
  CHECK(wg_mesh_create_quads(pos, 3, tri, 0, &mo, &m, &e) == WG_ERR_INVALID_ARG &&
        strstr(e.what, msg) && strncmp(e.what, "mesh: ", 6) == 0);
  memset(&go, 0, sizeof go);
  go.nu = go.nv = 3;
  go.u1 = go.v1 = 1;
  go.allocator = part;
  CHECK(wg_mesh_grid(wg_surface_sphere, NULL, &go, &m, &e) == WG_ERR_INVALID_ARG &&
        strstr(e.what, msg) && strncmp(e.what, "grid: ", 6) == 0);
  memset(&co, 0, sizeof co);
  co.k = 2;
  co.allocator = part;
  CHECK(wg_cluster(pts, 4, 1, &co, &c, &e) == WG_ERR_INVALID_ARG &&
        strstr(e.what, msg));
  CHECK(wg_image_create(4, 4, &part, &img, &e) == WG_ERR_INVALID_ARG &&
        strstr(e.what, msg));
  CHECK(wg_zlib_compress((const unsigned char *)"ab", 2, 0, &part, &z, &zn,
                         &e) == WG_ERR_INVALID_ARG && strstr(e.what, msg));
  CHECK(!m && !c && !img && !z);
}

int main(void) {
  test_partial_allocator_message();
  test_status_strings();
  test_rng_reference();
  test_rng_distribution();
  return wgt_summary();
}
