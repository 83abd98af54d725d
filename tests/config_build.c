/* Configuration builds (part of `make check-static`): the header with
 * WG_NO_STDIO and with the allocator macros of the host (WG_NO_SIMD is
 * checked by the examples' portable object, tests/impl.c). */
#ifdef CONFIG_HOST_ALLOCATOR
#include <stdlib.h>
static long config_allocs = 0;
#define WG_MALLOC(sz, u) ((void)(u), config_allocs++, malloc(sz))
#define WG_REALLOC(p, sz, u) ((void)(u), realloc(p, sz))
#define WG_FREE(p, u) ((void)(u), free(p))
#endif
#define WEINGARTEN_IMPLEMENTATION
#include "../weingarten.h"
#include <stdio.h>
#if defined(WG_NO_SIMD) && defined(WG__SP_X86)
#error "WG_NO_SIMD left the AVX2/AVX-512 Cholesky tiles in"
#endif

int main(void) {
  wg_mesh *m = NULL;
  wg_grid_options g;
  wg_status s;
  memset(&g, 0, sizeof g);
  g.nu = 4;
  g.nv = 3;
  g.u0 = 0;
  g.u1 = 1;
  g.v0 = 0;
  g.v1 = 1;
  s = wg_mesh_grid(wg_surface_sphere, NULL, &g, &m, NULL);
  wg_mesh_free(m);
#ifdef CONFIG_HOST_ALLOCATOR
  if (config_allocs == 0) s = WG_ERR_INVALID_ARG; /* macros not used */
#endif
  printf("%s\n", wg_status_string(s));
  return s == WG_OK ? 0 : 1;
}
