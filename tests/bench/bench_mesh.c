#ifndef _POSIX_C_SOURCE
#define _POSIX_C_SOURCE 199309L
#endif
/* Benchmarks of the mesh section: connectivity build, OBJ write and read,
 * OFF read, on an N x N periodic torus grid. Figures go to docs/mesh.md. */
#define WEINGARTEN_IMPLEMENTATION
#include "../../weingarten.h"

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

int main(int argc, char **argv) {
  int n = argc > 1 ? atoi(argv[1]) : 1000;
  wg_grid_options g;
  wg_mesh *m = NULL, *back = NULL;
  wg_error e;
  size_t len = 0;
  char *buf;
  double t0, t1, t2, t3;
  memset(&g, 0, sizeof g);
  g.nu = g.nv = n;
  g.u1 = g.v1 = 2 * 3.14159265358979323846;
  g.periodic_u = g.periodic_v = 1;
  t0 = now();
  if (wg_mesh_grid(wg_surface_torus, NULL, &g, &m, &e) != WG_OK) {
    fprintf(stderr, "%s\n", e.what);
    return 1;
  }
  t1 = now();
  wg_mesh_write_obj_memory(m, NULL, 0, &len, NULL);
  buf = (char *)malloc(len + 1);
  wg_mesh_write_obj_memory(m, buf, len + 1, NULL, NULL);
  t2 = now();
  if (wg_mesh_read_obj_memory(buf, len, "bench.obj", NULL, &back, &e) != WG_OK) {
    fprintf(stderr, "%s\n", e.what);
    return 1;
  }
  t3 = now();
  printf("bench_mesh: %d x %d torus, %d vertices, %d quads, %lu bytes OBJ\n",
         n, n, m->num_vertices, m->num_faces, (unsigned long)len);
  printf("  grid + connectivity  %.3f s\n", t1 - t0);
  printf("  OBJ write (memory)   %.3f s  (%.1f MB/s)\n", t2 - t1,
         (double)len / 1e6 / (t2 - t1));
  printf("  OBJ read (memory)    %.3f s  (%.1f MB/s)\n", t3 - t2,
         (double)len / 1e6 / (t3 - t2));
  printf("  round trip exact     %s\n",
         memcmp(back->positions, m->positions,
                3 * (size_t)m->num_vertices * sizeof(double)) == 0
             ? "yes"
             : "NO");
  free(buf);
  wg_mesh_free(back);
  wg_mesh_free(m);
  return 0;
}
