/* The bodies of the fuzz targets, on the public API only, so that
 * tests/test_fuzz_replay.c runs exactly what libFuzzer runs.
 *
 * For every input: the reader must return a status; on failure the error
 * must carry a message and the buffer's name and no mesh; on success the
 * mesh must satisfy the half-edge invariants, its statistics must agree with
 * them, and writing it as OBJ and reading it back must give the same mesh
 * bit for bit. wg_fuzz_* return 0, or the number of the broken rule. */
#ifndef WG_FUZZ_COMMON_H
#define WG_FUZZ_COMMON_H

#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#if defined(__GNUC__) || defined(__clang__)
#define WG_FUZZ_FN static __attribute__((unused))
#else
#define WG_FUZZ_FN static
#endif

/* Half-edge invariants. */
WG_FUZZ_FN int wg_fuzz_check_mesh(const wg_mesh *m) {
  int h, v, loops_edges = 0;
  wg_mesh_stats s;
  if (m->num_halfedges != m->face_offsets[m->num_faces]) return 10;
  for (h = 0; h < m->num_halfedges; h++) {
    int t = m->he_twin[h];
    if (m->he_prev[m->he_next[h]] != h) return 11;
    if (m->he_face[m->he_next[h]] != m->he_face[h]) return 12;
    if (t >= 0) {
      if (m->he_twin[t] != h) return 13;
      if (m->face_vertices[t] != wg_mesh_halfedge_target(m, h)) return 14;
      if (m->he_edge[t] != m->he_edge[h]) return 15;
    } else {
      loops_edges++;
    }
    if (m->he_edge[h] < 0 || m->he_edge[h] >= m->num_edges) return 16;
  }
  for (v = 0; v < m->num_vertices; v++) {
    int vh = m->vertex_halfedge[v], n, val, k;
    int ring[64];
    if (vh >= 0 && m->face_vertices[vh] != v) return 17;
    n = wg_mesh_vertex_ring(m, v, ring, 64);
    val = wg_mesh_vertex_valence(m, v);
    if (n != val || n < 0) return 18;
    for (k = 0; k < n && k < 64; k++)
      if (ring[k] < 0 || ring[k] >= m->num_vertices || ring[k] == v) return 19;
  }
  wg_mesh_get_stats(m, &s);
  if (s.boundary_edges != loops_edges) return 20;
  if (s.euler_characteristic != m->num_vertices - m->num_edges + m->num_faces)
    return 21;
  if (s.triangles + s.quads + s.other_faces != m->num_faces) return 22;
  return 0;
}

/* OBJ round trip: identical arrays, positions bit for bit. */
WG_FUZZ_FN int wg_fuzz_round_trip(const wg_mesh *m) {
  size_t len = 0;
  char *buf;
  wg_mesh *back = NULL;
  int bad = 0;
  if (wg_mesh_write_obj_memory(m, NULL, 0, &len, NULL) != WG_OK) return 30;
  buf = (char *)malloc(len + 1);
  if (!buf) return 0;
  if (wg_mesh_write_obj_memory(m, buf, len + 1, NULL, NULL) != WG_OK) bad = 31;
  if (!bad && wg_mesh_read_obj_memory(buf, len, "round-trip", NULL, &back,
                                      NULL) != WG_OK)
    bad = 32;
  if (!bad && (back->num_vertices != m->num_vertices ||
               back->num_faces != m->num_faces ||
               back->num_edges != m->num_edges))
    bad = 33;
  if (!bad &&
      (memcmp(back->positions, m->positions,
              3 * (size_t)m->num_vertices * sizeof(double)) != 0 ||
       memcmp(back->face_offsets, m->face_offsets,
              ((size_t)m->num_faces + 1) * sizeof(int)) != 0 ||
       memcmp(back->face_vertices, m->face_vertices,
              (size_t)m->num_halfedges * sizeof(int)) != 0))
    bad = 34;
  wg_mesh_free(back);
  free(buf);
  return bad;
}

typedef wg_status (*wg_fuzz_reader)(const char *, size_t, const char *,
                                    const wg_mesh_options *, wg_mesh **,
                                    wg_error *);

WG_FUZZ_FN int wg_fuzz_read(wg_fuzz_reader reader, const uint8_t *data,
                        size_t size) {
  wg_mesh *m = NULL;
  wg_error e;
  wg_status s;
  int bad;
  memset(&e, 0, sizeof e);
  s = reader((const char *)data, size, "fuzz-input", NULL, &m, &e);
  if (s != WG_OK) {
    if (m) return 1;
    if (e.status != s || !e.what[0]) return 2;
    if (strcmp(e.file, "fuzz-input") != 0 && s != WG_ERR_NOMEM) return 3;
    return 0;
  }
  if (!m) return 4;
  bad = wg_fuzz_check_mesh(m);
  if (!bad) bad = wg_fuzz_round_trip(m);
  wg_mesh_free(m);
  return bad;
}

WG_FUZZ_FN int wg_fuzz_obj(const uint8_t *data, size_t size) {
  return wg_fuzz_read(wg_mesh_read_obj_memory, data, size);
}
WG_FUZZ_FN int wg_fuzz_off(const uint8_t *data, size_t size) {
  return wg_fuzz_read(wg_mesh_read_off_memory, data, size);
}
WG_FUZZ_FN int wg_fuzz_ply(const uint8_t *data, size_t size) {
  return wg_fuzz_read(wg_mesh_read_ply_memory, data, size);
}
WG_FUZZ_FN int wg_fuzz_stl(const uint8_t *data, size_t size) {
  return wg_fuzz_read(wg_mesh_read_stl_memory, data, size);
}

/* wg_parse_double against the C library's strtod (correctly rounded in
 * glibc) on inputs our syntax accepts, in the C locale. */
WG_FUZZ_FN int wg_fuzz_number(const uint8_t *data, size_t size) {
  char buf[512];
  double got = 0, want;
  wg_status s;
  size_t i;
  if (size >= sizeof buf) size = sizeof buf - 1;
  memcpy(buf, data, size);
  buf[size] = '\0';
  s = wg_parse_double(buf, size, &got);
  if (s != WG_OK && s != WG_ERR_PARSE && s != WG_ERR_NONFINITE) return 40;
  if (s == WG_ERR_PARSE) return 0;
  for (i = 0; i < size; i++) /* our syntax is a subset of strtod's */
    if (buf[i] == '\0') return 41;
  want = strtod(buf, NULL);
  if (s == WG_ERR_NONFINITE) return (want - want == 0.0) ? 42 : 0;
  if (memcmp(&got, &want, sizeof got) != 0) return 43;
  return 0;
}

#endif
