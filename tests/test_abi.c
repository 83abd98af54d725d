/* The layout table behind wg_abi_field (what bindings mirror), checked on
 * the C side: members against offsetof/sizeof written here by hand, every
 * struct's members tiling it in order (a forgotten member leaves a hole
 * the padding rules cannot explain), the edges of the query, the version.
 * tests/python/test_py_abi.py checks the same table against ctypes. */
#include <stddef.h>
#include "wgtest.h"

/* one member of struct T by hand */
#define ABI_IS(T, f)                                                          \
  do {                                                                        \
    const char *nm_ = NULL;                                                   \
    size_t sz_ = 0, off_ = 0;                                                 \
    int i_, found_ = 0;                                                       \
    for (i_ = 0; wg_abi_field(#T, i_, &nm_, &sz_, &off_) == WG_OK; i_++)      \
      if (strcmp(nm_, #f) == 0) {                                             \
        found_ = 1;                                                           \
        break;                                                                \
      }                                                                       \
    CHECKF(found_ && off_ == offsetof(T, f) && sz_ == sizeof(((T *)0)->f),    \
           "%s.%s: table %lu+%lu, compiler %lu+%lu", #T, #f,                  \
           (unsigned long)off_, (unsigned long)sz_,                           \
           (unsigned long)offsetof(T, f),                                     \
           (unsigned long)sizeof(((T *)0)->f));                               \
  } while (0)

#define ABI_SIZE(T)                                                           \
  do {                                                                        \
    size_t sz_ = 0;                                                           \
    CHECKF(wg_abi_field(#T, -1, NULL, &sz_, NULL) == WG_OK &&                 \
               sz_ == sizeof(T),                                              \
           "sizeof %s: table %lu, compiler %lu", #T, (unsigned long)sz_,      \
           (unsigned long)sizeof(T));                                         \
  } while (0)

static void test_members_by_hand(void) {
  ABI_SIZE(wg_error);
  ABI_IS(wg_error, status);
  ABI_IS(wg_error, what);
  ABI_IS(wg_error, index);
  ABI_SIZE(wg_mesh);
  ABI_IS(wg_mesh, num_vertices);
  ABI_IS(wg_mesh, positions);
  ABI_IS(wg_mesh, face_vertices);
  ABI_IS(wg_mesh, allocator);
  ABI_SIZE(wg_curvature);
  ABI_IS(wg_curvature, k1);
  ABI_IS(wg_curvature, flags);
  ABI_SIZE(wg_panel_options);
  ABI_IS(wg_panel_options, seed);
  ABI_IS(wg_panel_options, progress_user);
  ABI_SIZE(wg_seam_report);
  ABI_IS(wg_seam_report, kink_hist);
  ABI_SIZE(wg_panel_result);
  ABI_IS(wg_panel_result, report);
  ABI_IS(wg_panel_result, jacobian_error);
  ABI_SIZE(wg_bend_options);
  ABI_IS(wg_bend_options, lm);
  ABI_IS(wg_bend_options, arc_length);
  ABI_SIZE(wg_design_options);
  ABI_IS(wg_design_options, lm);
  ABI_SIZE(wg_emergent_report);
  ABI_IS(wg_emergent_report, relation);
  ABI_IS(wg_emergent_report, control);
  ABI_SIZE(wg_render_options);
  ABI_IS(wg_render_options, isoline_scalar);
  ABI_IS(wg_render_options, outline);
}

/* Every struct: members in increasing order, none overlapping, the gap
 * before each smaller than 8 bytes (alignment padding on every ABI we
 * build for) and the tail inside the struct. */
static void test_members_tile(void) {
  static const char *const types[] = {
      "wg_error", "wg_allocator", "wg_mesh", "wg_mesh_stats", "wg_mesh_checks",
      "wg_lm_options", "wg_lm_report", "wg_curvature_options", "wg_curvature",
      "wg_handle", "wg_bend_options", "wg_bend_report", "wg_cluster_options",
      "wg_clustering", "wg_panel_options", "wg_seam_report",
      "wg_panel_result", "wg_relation", "wg_weingarten_measure",
      "wg_design_options", "wg_design_report", "wg_snet_report",
      "wg_emergent_report", "wg_image", "wg_render_options", "wg_png_options"};
  size_t t;
  for (t = 0; t < sizeof types / sizeof types[0]; t++) {
    size_t total = 0, end = 0, sz, off;
    int i, ok = 1, n = 0;
    CHECKF(wg_abi_field(types[t], -1, NULL, &total, NULL) == WG_OK,
           "%s unknown", types[t]);
    for (i = 0; wg_abi_field(types[t], i, NULL, &sz, &off) == WG_OK; i++) {
      if (off < end || off - end >= 8 || sz == 0) ok = 0;
      end = off + sz;
      n++;
    }
    CHECKF(ok && n > 0 && end <= total && total - end < 8,
           "%s: %d members ending at %lu of %lu", types[t], n,
           (unsigned long)end, (unsigned long)total);
  }
}

static void test_edges(void) {
  const char *name = NULL;
  size_t sz = 1, off = 1;
  CHECK(wg_abi_field(NULL, 0, NULL, NULL, NULL) == WG_ERR_INVALID_ARG);
  CHECK(wg_abi_field("wg_nothing", -1, NULL, NULL, NULL) == WG_ERR_INVALID_ARG);
  CHECK(wg_abi_field("wg_error", 5, NULL, NULL, NULL) == WG_ERR_INDEX_RANGE);
  CHECK(wg_abi_field("wg_error", -2, NULL, NULL, NULL) == WG_ERR_INDEX_RANGE);
  CHECK(wg_abi_field("wg_error", 4, &name, &sz, &off) == WG_OK &&
        strcmp(name, "index") == 0);
  CHECK(wg_abi_field("wg_error", -1, &name, &sz, &off) == WG_OK &&
        strcmp(name, "wg_error") == 0 && off == 0);
  /* a member name is not a struct name */
  CHECK(wg_abi_field("status", -1, NULL, NULL, NULL) == WG_ERR_INVALID_ARG);
}

static void test_version(void) {
  char buf[32];
  snprintf(buf, sizeof buf, "%d.%d.%d", WG_VERSION_MAJOR, WG_VERSION_MINOR,
           WG_VERSION_PATCH);
  CHECK(strcmp(wg_version_string(), WG_VERSION_STRING) == 0);
  CHECK(strcmp(wg_version_string(), buf) == 0);
  CHECK(wg_version_number() == WG_VERSION_MAJOR * 10000 +
                                   WG_VERSION_MINOR * 100 + WG_VERSION_PATCH);
}

int main(void) {
  test_members_by_hand();
  test_members_tile();
  test_edges();
  test_version();
  return wgt_summary();
}
