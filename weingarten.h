/* weingarten.h - v0.1.0 - MIT No Attribution (MIT-0) - single-header paneling library
 *
 * Architectural freeform surfaces paneled with few molds (Weingarten surfaces,
 * isometric bending), in one C99 header with libc and libm only.
 *
 * USAGE
 *   In exactly one C or C++ file of your program:
 *       #define WEINGARTEN_IMPLEMENTATION
 *       #include "weingarten.h"
 *   Everywhere else just #include "weingarten.h".
 *
 *   Pipeline:
 *     quad/polygon mesh -> principal curvatures -> ~sqrt(N) mold clusters
 *       -> shared mold shapes fitted (gaps and kinks minimised) -> seam report
 *     quad mesh -> isometric bending (handles) -> same panels, same molds
 *     freeform mesh -> nearest mesh obeying F(k1, k2) = 0 (layout-free
 *       design) -> paneling as above; how Weingarten a mesh is (rho)
 *
 * CONFIGURATION (define before including the implementation)
 *   WEINGARTEN_STATIC      all functions static (private to one file)
 *   WG_MALLOC(sz,u)        default allocator; define all three or none:
 *   WG_REALLOC(p,sz,u)       u is the allocator's user pointer
 *   WG_FREE(p,u)
 *   WG_ASSERT(x)           internal consistency checks (default assert())
 *   WG_NO_STDIO            drop the file functions (wg_mesh_read_obj_file,
 *                          ...); the in-memory ones stay
 *   WG_NO_SIMD             portable C kernels only (no AVX2 / AVX-512
 *                          tiles in the Cholesky): results independent
 *                          of the CPU
 *   WGDEF                  linkage of the public functions (default
 *                          extern); WG_SHARED_LIBRARY exports them from a
 *                          shared library / DLL
 *   Timing in the solver reports is wall-clock through POSIX clock_gettime
 *   when the host compiles with it declared (_POSIX_C_SOURCE >= 199309L or
 *   the compiler's default GNU mode), CPU time through clock() otherwise.
 *
 * CONVENTIONS
 *   - Every fallible function returns wg_status; an optional wg_error* gets
 *     the detail (what, file, line, index). Outputs are defined on success
 *     only; on failure nothing is leaked.
 *   - Option structs are zero-initialised by the caller; zero means the
 *     documented default.
 *   - Objects remember their allocator; wg_X_free(obj) accepts NULL.
 *   - Doubles throughout; units are the caller's.
 *   - Curvature sign: normals follow the face winding (counter-clockwise
 *     seen from the normal side); curvature is positive where the surface
 *     bends away from the normal (sphere with outward normals: +1/R);
 *     k1 >= k2.
 *   - No global mutable state: separate objects may be used from separate
 *     threads at once.
 *
 * WHAT IT DOES NOT DO
 *   No remeshing, no changes of connectivity, no GUI, no threads of its own.
 *
 * SECTIONS (each: declarations in the top half, implementation in the
 * bottom half, same order)
 *   1 core  2 mesh  3 sparse  4 lm  5 curvature  6 isometry  7 panel
 *   8 weingarten  9 picture
 *
 * LICENCE
 *   MIT No Attribution (MIT-0). Copyright (c) 2026 the weingarten.h authors.
 *   Permission is hereby granted, free of charge, to any person obtaining a
 *   copy of this software and associated documentation files (the
 *   "Software"), to deal in the Software without restriction, including
 *   without limitation the rights to use, copy, modify, merge, publish,
 *   distribute, sublicense, and/or sell copies of the Software, and to permit
 *   persons to whom the Software is furnished to do so.
 *   THE SOFTWARE IS PROVIDED "AS IS", WITHOUT WARRANTY OF ANY KIND, EXPRESS OR
 *   IMPLIED, INCLUDING BUT NOT LIMITED TO THE WARRANTIES OF MERCHANTABILITY,
 *   FITNESS FOR A PARTICULAR PURPOSE AND NONINFRINGEMENT. IN NO EVENT SHALL
 *   THE AUTHORS OR COPYRIGHT HOLDERS BE LIABLE FOR ANY CLAIM, DAMAGES OR OTHER
 *   LIABILITY, WHETHER IN AN ACTION OF CONTRACT, TORT OR OTHERWISE, ARISING
 *   FROM, OUT OF OR IN CONNECTION WITH THE SOFTWARE OR THE USE OR OTHER
 *   DEALINGS IN THE SOFTWARE.
 */
#ifndef WEINGARTEN_H
#define WEINGARTEN_H

#define WG_VERSION_MAJOR 0
#define WG_VERSION_MINOR 1
#define WG_VERSION_PATCH 0
#define WG_VERSION_STRING "0.1.0"

/* Standard headers first, outside extern "C" (C++ hosts may get their
 * own declarations from them). */
#include <stddef.h>
#include <stdint.h>
#ifndef WG_NO_STDIO
#include <stdio.h>
#endif

#if defined(__GNUC__) || defined(__clang__)
#define WG__MAYBE_UNUSED __attribute__((unused))
#else
#define WG__MAYBE_UNUSED
#endif

/* WGDEF: the linkage of every public function. A host may define it
 * itself; WEINGARTEN_STATIC makes the implementation private to one file;
 * WG_SHARED_LIBRARY (with WEINGARTEN_IMPLEMENTATION in the library's own
 * source) exports the functions from a shared library or DLL, and the
 * same macro without the implementation imports them on Windows. */
#ifndef WGDEF
#if defined(WEINGARTEN_STATIC)
#define WGDEF static WG__MAYBE_UNUSED
#elif defined(WG_SHARED_LIBRARY) && defined(_WIN32)
#ifdef WEINGARTEN_IMPLEMENTATION
#define WGDEF extern __declspec(dllexport)
#else
#define WGDEF extern __declspec(dllimport)
#endif
#elif defined(WG_SHARED_LIBRARY) && (defined(__GNUC__) || defined(__clang__))
#define WGDEF extern __attribute__((visibility("default")))
#else
#define WGDEF extern
#endif
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* ==========================================================================
 * 1. core: status codes, errors, allocator, PRNG
 * ========================================================================== */

/* The one list of status codes and their messages. */
#define WG__STATUS_LIST(X)                                                     \
  X(WG_OK, "ok")                                                               \
  X(WG_ERR_NOMEM, "out of memory")                                             \
  X(WG_ERR_INVALID_ARG, "invalid argument")                                    \
  X(WG_ERR_OVERFLOW, "size overflow: the problem is too large")                \
  X(WG_ERR_IO, "file could not be opened, read or written")                    \
  X(WG_ERR_PARSE, "malformed input")                                           \
  X(WG_ERR_NONFINITE, "NaN or infinite value")                                 \
  X(WG_ERR_INDEX_RANGE, "index out of range")                                  \
  X(WG_ERR_FACE_TOO_SMALL, "face with fewer than 3 vertices")                  \
  X(WG_ERR_FACE_REPEATED_VERTEX, "face uses a vertex more than once")          \
  X(WG_ERR_NONMANIFOLD_EDGE, "non-manifold edge (3 or more faces, or a "      \
                             "repeated edge)")                                 \
  X(WG_ERR_NONMANIFOLD_VERTEX, "non-manifold vertex (faces around it do "     \
                               "not form one fan)")                            \
  X(WG_ERR_ORIENTATION, "inconsistent face orientation")                       \
  X(WG_ERR_EMPTY, "empty input")                                               \
  X(WG_ERR_NOT_POSDEF, "matrix not positive definite (raise damping)")         \
  X(WG_ERR_SINGULAR, "singular or rank-deficient problem")                     \
  X(WG_ERR_UNDERDETERMINED, "problem is underdetermined (nothing pinned)")     \
  X(WG_ERR_NOT_QUAD, "operation needs quad faces")                             \
  X(WG_ERR_UNSUPPORTED, "unsupported feature")

typedef enum wg_status {
#define WG__STATUS_ENUM(code, msg) code,
  WG__STATUS_LIST(WG__STATUS_ENUM)
#undef WG__STATUS_ENUM
  WG_STATUS_COUNT
} wg_status;

/* Message for a status code (static string, never NULL). */
WGDEF const char *wg_status_string(wg_status s);

/* Detail of a failure. `file` is empty when not about a file, `line` is 0
 * when there is no line, `index` is -1 when no element (vertex, face,
 * pivot, residual block) is at fault. */
typedef struct wg_error {
  wg_status status;
  char what[256];
  char file[256];
  long line;
  long index;
} wg_error;

/* Runtime allocator. All-zero means the compile-time default
 * (WG_MALLOC/WG_REALLOC/WG_FREE). Either all three functions or none. */
typedef struct wg_allocator {
  void *(*alloc)(size_t size, void *user);
  void *(*realloc)(void *ptr, size_t size, void *user);
  void (*free)(void *ptr, void *user);
  void *user;
} wg_allocator;

/* Deterministic PRNG (xoshiro256**, Blackman & Vigna 2018), seeded through
 * splitmix64. The same seed gives the same stream on every platform. */
typedef struct wg_rng {
  uint64_t s[4];
} wg_rng;

WGDEF void wg_rng_seed(wg_rng *r, uint64_t seed);
WGDEF uint64_t wg_rng_next(wg_rng *r);
/* Uniform double in [0, 1), 53 random bits. */
WGDEF double wg_rng_uniform(wg_rng *r);
/* Uniform integer in [0, n) without modulo bias; n > 0. */
WGDEF uint64_t wg_rng_below(wg_rng *r, uint64_t n);
/* Standard normal deviate (Marsaglia polar method). */
WGDEF double wg_rng_normal(wg_rng *r);

/* The library's version, for hosts that load it at run time (a shared
 * library may be older or newer than the header a binding was written
 * against): WG_VERSION_STRING, and 10000 major + 100 minor + patch. */
WGDEF const char *wg_version_string(void);
WGDEF int wg_version_number(void);

/* Layout of the public structs, for bindings that mirror them (Python's
 * ctypes, cffi, another language's FFI), as the library's compiler laid
 * them out: member i (0-based, in declaration order) of the struct named
 * `type` ("wg_mesh"); i = -1 is the struct itself (*name = its name,
 * *size = sizeof, *offset = 0). A nested struct is one member of its own
 * size; an array member has the size of the whole array. Any output
 * pointer may be NULL. Returns WG_ERR_INVALID_ARG for a NULL or unknown
 * type, WG_ERR_INDEX_RANGE past the last member (so a loop over i from 0
 * lists them all). docs/hosts.md: how examples/python checks its mirrors. */
WGDEF wg_status wg_abi_field(const char *type, int i, const char **name,
                             size_t *size, size_t *offset);

/* ==========================================================================
 * 2. mesh: polygon meshes, connectivity, grids, OBJ/OFF/PLY
 * ========================================================================== */

/* WG-SECTION mesh declarations BEGIN */

/* A polygon mesh as plain arrays (quads first-class, any face size >= 3).
 * Face f has the corners face_vertices[face_offsets[f] .. face_offsets[f+1]),
 * counter-clockwise seen from the side its normal points to.
 * Connectivity (half-edges) is built once at creation and never changes;
 * a host may move the points (positions) freely afterwards.
 *
 * Half-edges are the corners: half-edge h runs from vertex
 * face_vertices[h] to vertex face_vertices[he_next[h]], inside face
 * he_face[h]. he_twin[h] is the opposite half-edge, or -1 on the boundary.
 * vertex_halfedge[v] is an outgoing half-edge of v; for a boundary vertex,
 * the one whose twin is -1 (so a walk around v starting there meets every
 * face of v); -1 for an isolated vertex. */
typedef struct wg_mesh {
  int num_vertices;
  int num_faces;
  double *positions;  /* 3 * num_vertices */
  int *face_offsets;  /* num_faces + 1 */
  int *face_vertices; /* face_offsets[num_faces] corners */

  int num_halfedges; /* == face_offsets[num_faces] */
  int *he_face;      /* num_halfedges */
  int *he_next;      /* num_halfedges */
  int *he_prev;      /* num_halfedges */
  int *he_twin;      /* num_halfedges, -1 = boundary */
  int *he_edge;      /* num_halfedges: undirected edge index */
  int num_edges;
  int *edge_halfedge;   /* num_edges: a half-edge of each edge */
  int *vertex_halfedge; /* num_vertices, -1 = isolated vertex */
  int num_boundary_loops;
  int num_isolated_vertices;

  /* Reading an OBJ file: statements the reader does not know, skipped as
   * tinyobjloader and assimp skip them (subdivision tags "t", skin weights
   * "vw", ...), and the line of the first; 0 otherwise. Statements known to
   * carry no surface geometry (vn, vt, g, usemtl, ...) are not counted. */
  int num_skipped_statements;
  long first_skipped_line;

  wg_allocator allocator;
} wg_mesh;

/* Options of mesh creation and reading; zero = defaults. */
typedef struct wg_mesh_options {
  wg_allocator allocator; /* zero: WG_MALLOC/WG_REALLOC/WG_FREE */
  double weld_tolerance;  /* STL: corners at most this far apart are one
                             vertex (greedy, in file order); 0: corners
                             with equal coordinates. Must be >= 0 */
} wg_mesh_options;

/* ---- creation and queries ------------------------------------------------ */

/* Build a mesh from plain arrays (copied; the caller keeps its own).
 * positions: 3 * num_vertices doubles. face_offsets: num_faces + 1 ints with
 * face_offsets[0] == 0, face f = face_vertices[face_offsets[f] ..
 * face_offsets[f+1]). desc may be NULL (defaults).
 * Validation, each with its own status and err->index naming the element:
 *   WG_ERR_INVALID_ARG          NULL arrays, negative counts, offsets that
 *                               do not start at 0 or decrease
 *   WG_ERR_FACE_TOO_SMALL       a face with fewer than 3 corners (face)
 *   WG_ERR_INDEX_RANGE          a corner outside [0, num_vertices) (face)
 *   WG_ERR_FACE_REPEATED_VERTEX a face uses a vertex twice (face)
 *   WG_ERR_NONFINITE            a NaN/Inf coordinate (vertex)
 *   WG_ERR_NONMANIFOLD_EDGE     an edge in 3+ faces, or a face listed twice
 *                               (face)
 *   WG_ERR_ORIENTATION          two faces run along their shared edge in the
 *                               same direction (face)
 *   WG_ERR_NONMANIFOLD_VERTEX   the faces around a vertex are not one fan
 *                               (vertex)
 *   WG_ERR_NOMEM                out of memory
 * Isolated vertices (in no face) are accepted and counted. */
WGDEF wg_status wg_mesh_create(const double *positions, int num_vertices,
                               const int *face_offsets,
                               const int *face_vertices, int num_faces,
                               const wg_mesh_options *desc, wg_mesh **out,
                               wg_error *err);
/* Same from quads, 4 corners each. */
WGDEF wg_status wg_mesh_create_quads(const double *positions,
                                     int num_vertices, const int *quads,
                                     int num_quads, const wg_mesh_options *desc,
                                     wg_mesh **out, wg_error *err);
/* Deep copy with m's allocator. */
WGDEF wg_status wg_mesh_copy(const wg_mesh *m, wg_mesh **out, wg_error *err);
/* Frees the mesh and its arrays; accepts NULL. */
WGDEF void wg_mesh_free(wg_mesh *m);

/* Panels of several faces (PAPER.md Fig. 9: hexagonal panels over a
 * triangle or quad mesh): the mesh whose faces are the groups of m's
 * faces given by face_group (num_faces labels in [0, num_groups)), each
 * group's face its boundary loop in m's winding; vertices are m's (the
 * groups' inner vertices stay, isolated), so every panel pipeline runs
 * on the result. Each group must be one piece of faces joined by edges
 * with a single boundary loop that passes each vertex once (a disk).
 * Errors: WG_ERR_INVALID_ARG (NULL, num_groups < 1, a label out of range:
 * err->index = the face; an empty group, a group in two pieces, with a
 * hole, with a handle, or pinched at a vertex: err->index = the group),
 * and wg_mesh_create's on the result (groups that meet along two
 * separate runs of edges make a non-manifold grouping). *out uses m's
 * allocator. */
WGDEF wg_status wg_mesh_group_faces(const wg_mesh *m, const int *face_group,
                                    int num_groups, wg_mesh **out,
                                    wg_error *err);
/* Corners of face f (0 if f is out of range). */
WGDEF int wg_mesh_face_size(const wg_mesh *m, int f);
/* 1 if v lies on the boundary (isolated vertices: 0; bad v: 0). */
WGDEF int wg_mesh_vertex_is_boundary(const wg_mesh *m, int v);
/* Number of edges at v (0 for an isolated vertex, -1 for a bad v). */
WGDEF int wg_mesh_vertex_valence(const wg_mesh *m, int v);
/* Ordered one-ring of v: neighbours in counter-clockwise order around the
 * normal; for a boundary vertex from one boundary neighbour to the other.
 * Writes at most `capacity` indices, returns the full count (the valence;
 * -1 for a bad v). */
WGDEF int wg_mesh_vertex_ring(const wg_mesh *m, int v, int *ring,
                              int capacity);
/* Vertex a half-edge ends at (face_vertices[h] is where it starts). */
WGDEF int wg_mesh_halfedge_target(const wg_mesh *m, int h);
/* Mean of the corners of face f. */
WGDEF void wg_mesh_face_centroid(const wg_mesh *m, int f, double out[3]);
/* Unit normal of face f by Newell's method (exact for planar polygons, the
 * best-fit plane's normal direction otherwise), oriented by the winding;
 * returns the area of the polygon projected on that plane (0, and a zero
 * normal, for a degenerate face). */
WGDEF double wg_mesh_face_normal(const wg_mesh *m, int f, double out[3]);

/* ---- parametric grids ------------------------------------------------------
 * Vertex k = j*nu + i sits at X(u_i, v_j). Open direction:
 * u_i = u0 + (u1-u0)*i/(nu-1); periodic: u_i = u0 + (u1-u0)*i/nu, the seam
 * identified (u1 is not sampled). Quads (i,j),(i+1,j),(i+1,j+1),(i,j+1):
 * the normal is along X_u x X_v. */
typedef void (*wg_surface_fn)(double u, double v, void *user, double out[3]);
typedef struct wg_grid_options {
  int nu, nv;                 /* vertices per direction (>= 2; >= 3 periodic) */
  double u0, u1, v0, v1;      /* parameter box */
  int periodic_u, periodic_v; /* 1 = identify the seam */
  wg_allocator allocator;
} wg_grid_options;
/* WG_ERR_INVALID_ARG for bad sizes, WG_ERR_OVERFLOW for too many vertices,
 * WG_ERR_NONFINITE when f returns NaN/Inf (err->index = vertex). */
WGDEF wg_status wg_mesh_grid(wg_surface_fn f, void *user,
                             const wg_grid_options *grid, wg_mesh **out,
                             wg_error *err);

/* ---- built-in surfaces -------------------------------------------------------
 * wg_surface_fn callbacks for wg_mesh_grid. `user` points to a
 * wg_surface_params (NULL, or zero fields: the defaults below). The angle
 * around the z axis is always u; the normal X_u x X_v is stated per
 * surface.
 *   wg_surface_sphere     a (cos v cos u, cos v sin u, sin v); a = radius
 *                         (default 1); v latitude in (-pi/2, pi/2) for a
 *                         patch; normal outward
 *   wg_surface_torus      ((a + b cos v) cos u, (a + b cos v) sin u, b sin v);
 *                         a = R (default 2), b = r (default 1); outward
 *   wg_surface_revolution (rho(v) cos u, rho(v) sin u, z(v)) from
 *                         profile(v) = (rho, z); default profile: the unit
 *                         cylinder rho = 1, z = v; outward where z' > 0
 *   wg_surface_helical    the same profile swept by a helical motion:
 *                         (rho cos u, rho sin u, z + a u / (2 pi)), a = rise
 *                         per turn (default 1)
 *   wg_surface_helicoid   (v cos u, v sin u, a u / (2 pi)), a = rise per
 *                         turn (default 1); v is the signed distance from
 *                         the axis
 *   wg_surface_catenoid   (a cosh(v/a) cos u, a cosh(v/a) sin u, v);
 *                         a = waist radius (default 1); outward
 *   wg_surface_enneper    a (u - u^3/3 + u v^2, v - v^3/3 + v u^2, u^2 - v^2)
 *                         (default a = 1); normal +z at u = v = 0 */
typedef void (*wg_profile_fn)(double t, void *user, double out[2]);
typedef struct wg_surface_params {
  double a, b;
  wg_profile_fn profile; /* revolution and helical surfaces */
  void *profile_user;
} wg_surface_params;
WGDEF void wg_surface_sphere(double u, double v, void *user, double out[3]);
WGDEF void wg_surface_torus(double u, double v, void *user, double out[3]);
WGDEF void wg_surface_revolution(double u, double v, void *user,
                                 double out[3]);
WGDEF void wg_surface_helical(double u, double v, void *user, double out[3]);
WGDEF void wg_surface_helicoid(double u, double v, void *user, double out[3]);
WGDEF void wg_surface_catenoid(double u, double v, void *user, double out[3]);
WGDEF void wg_surface_enneper(double u, double v, void *user, double out[3]);

/* A closed quad sphere of radius `radius` (0: 1): the cube [-1,1]^3 with
 * n x n quads per face, projected equiangularly (cube coordinate s maps to
 * tan(pi s / 4) before normalising) so the quads are nearly square; faces
 * wound outward. 6 n^2 + 2 vertices, 6 n^2 quads, chi 2, the 8 cube
 * corners are valence-3 (irregular) vertices. n >= 1; WG_ERR_OVERFLOW for
 * n beyond 9000. */
WGDEF wg_status wg_mesh_cube_sphere(int n, double radius,
                                    const wg_mesh_options *desc, wg_mesh **out,
                                    wg_error *err);

/* ---- statistics ------------------------------------------------------------
 * Irregular vertices are counted against the regular quad grid: an
 * interior vertex is irregular when its valence is not 4, a boundary vertex
 * when its valence is neither 3 (along a side) nor 2 (a corner). Isolated
 * vertices are not counted. Euler characteristic V - E + F (isolated
 * vertices included). */
#define WG_MESH_STATS_FACE_SIZES 16
typedef struct wg_mesh_stats {
  int vertices, faces, edges, halfedges;
  int triangles, quads, other_faces; /* other: 5 or more corners */
  int max_face_size;
  /* face_size_count[k]: faces with k corners (k < 16); [16]: 16 or more */
  int face_size_count[WG_MESH_STATS_FACE_SIZES + 1];
  int boundary_loops, boundary_edges, boundary_vertices, isolated_vertices;
  int irregular_vertices, irregular_interior, irregular_boundary;
  int euler_characteristic;
  double edge_min, edge_mean, edge_max; /* 0 without edges */
  double bbox_min[3], bbox_max[3];      /* 0 without vertices */
  int skipped_statements;  /* the mesh's num_skipped_statements (OBJ) */
  long first_skipped_line; /* and first_skipped_line */
} wg_mesh_stats;
WGDEF void wg_mesh_get_stats(const wg_mesh *m, wg_mesh_stats *s);
/* 1 if v is irregular by the rule above. */
WGDEF int wg_mesh_vertex_is_irregular(const wg_mesh *m, int v);

/* ---- checks ------------------------------------------------------------------
 * What can make a paneling meaningless, found before any solve (wg info
 * prints them; wg panel and wg deform warn):
 *   folded_faces     a corner turns against the face's normal (a bow-tie
 *                    quad, a folded or reflex polygon)
 *   zero_area_faces  area <= 1e-12 times the squared mean edge length
 *   folded_edges     interior edges whose two faces' normals point more
 *                    than 90 degrees apart (the surface folds back there)
 *   components       connected pieces of faces (through shared edges);
 *                    a welded surface has 1, an unwelded export one per face
 *   duplicate_vertices  vertices within weld_tolerance of an earlier one
 *                    (unwelded copies; 0 tolerance: 1e-9 of the bounding-box
 *                    diagonal)
 *   planarity        per quad, the distance between its two diagonals over
 *                    its mean edge length (0 for a planar quad): the largest
 *                    (and its face) and the median.
 * first_* name one offending face or edge (-1: none). */
typedef struct wg_mesh_checks {
  int folded_faces, zero_area_faces, folded_edges, components;
  int duplicate_vertices;
  double weld_tolerance;               /* resolved */
  int quads;                           /* quads measured for planarity */
  double planarity_max, planarity_median;
  int planarity_max_face;
  int first_folded_face, first_zero_area_face, first_folded_edge;
} wg_mesh_checks;
/* Errors: WG_ERR_INVALID_ARG (NULL, negative or non-finite tolerance),
 * WG_ERR_NOMEM. */
WGDEF wg_status wg_mesh_check(const wg_mesh *m, double weld_tolerance,
                              wg_mesh_checks *c, wg_error *err);

/* ---- numbers ------------------------------------------------------------------
 * Parse s[0..n) (no NUL needed) as a decimal [+-]digits[.digits][(e|E)
 * [+-]digits] ('.5' and '5.' too): WG_OK with *out the correctly rounded
 * double (ties to even), independent of the C locale and of the C
 * library's strtod; WG_ERR_PARSE for anything else (hex, inf, nan, blanks,
 * a decimal comma); WG_ERR_NONFINITE when it rounds beyond DBL_MAX.
 * Used by the OBJ/OFF readers; free for any host. */
WGDEF wg_status wg_parse_double(const char *s, size_t n, double *out);

/* ---- reading OBJ, OFF, PLY and STL ----------------------------------------------
 * From memory: `data` holds `size` bytes (no terminating NUL needed);
 * `name` names the buffer in error messages (NULL: "<memory>"). Every
 * rejection fills err with file (the name), line and the reason:
 *   WG_ERR_PARSE       malformed number, keyword or count, NUL byte
 *   WG_ERR_UNSUPPORTED OBJ free-form geometry (cstype, curv, surf, ...) or
 *                      commands (call, csh); other unknown statements
 *                      are skipped and counted (num_skipped_statements)
 *   WG_ERR_NONFINITE   nan/inf or a number beyond the double range
 *   WG_ERR_EMPTY       no vertices at all
 *   WG_ERR_INDEX_RANGE, ... and the validation statuses of wg_mesh_create,
 *                      with the line of the face or vertex at fault.
 * Numbers are read by wg_parse_double: locale-independent ('.' is the
 * decimal point whatever setlocale says) and correctly rounded, so OBJ
 * written with %.17g reads back bit for bit. Tokens longer than 255
 * characters are rejected.
 * OBJ: v x y z [more numbers ignored]; f with v, v/vt, v//vn, v/vt/vn
 * corners, 1-based or negative (relative) indices; comments (#), CRLF, a
 * backslash at the end of a line continues it; o g s usemtl mtllib vn vt
 * vp l p mg lod bevel c_interp d_interp shadow_obj trace_obj maplib usemap
 * are accepted and ignored.
 * OFF: the keyword OFF (or COFF, NOFF, CNOFF) with the counts on the same
 * or the next line; # comments and blank lines anywhere; a vertex or face
 * may span several lines, the rest of the line after its last value
 * (colours) is ignored; indices are 1-based when the largest is
 * num_vertices (and none is 0), 0-based otherwise.
 * PLY: ASCII, binary little- and big-endian; the vertex element's x, y, z
 * (any numeric type) and the face element's vertex_indices (or
 * vertex_index) list; other elements and properties (colours, normals,
 * edges) are read past. Binary errors name the byte offset, not a line.
 * STL: ASCII and binary (binary when the size is exactly 84 + 50 x its
 * triangle count); corners are welded into vertices by
 * desc->weld_tolerance (0: equal coordinates), so a closed STL surface
 * reads as one manifold mesh. */
WGDEF wg_status wg_mesh_read_obj_memory(const char *data, size_t size,
                                        const char *name,
                                        const wg_mesh_options *desc,
                                        wg_mesh **out, wg_error *err);
WGDEF wg_status wg_mesh_read_off_memory(const char *data, size_t size,
                                        const char *name,
                                        const wg_mesh_options *desc,
                                        wg_mesh **out, wg_error *err);
WGDEF wg_status wg_mesh_read_ply_memory(const char *data, size_t size,
                                        const char *name,
                                        const wg_mesh_options *desc,
                                        wg_mesh **out, wg_error *err);
WGDEF wg_status wg_mesh_read_stl_memory(const char *data, size_t size,
                                        const char *name,
                                        const wg_mesh_options *desc,
                                        wg_mesh **out, wg_error *err);
/* By the name's extension (.off, .ply, .stl, any case) or the content
 * (an OFF keyword, the line "ply", a binary STL's size or "solid" first),
 * OBJ otherwise. */
WGDEF wg_status wg_mesh_read_memory(const char *data, size_t size,
                                    const char *name,
                                    const wg_mesh_options *desc, wg_mesh **out,
                                    wg_error *err);

/* ---- writing OBJ and PLY to memory -------------------------------------------
 * snprintf-style: writes at most capacity - 1 bytes and a NUL into buf and
 * sets *length to the full length (NUL excluded). buf NULL: only measure
 * (WG_OK). A buf too small: WG_ERR_OVERFLOW (buf holds the truncated
 * text). OBJ: "v x y z" with %.17g (exact round trip), "f" 1-based.
 * PLY: ASCII, double x y z, a uchar red green blue per face from face_rgb
 * (3 bytes per face; NULL: grey 200 200 200). */
WGDEF wg_status wg_mesh_write_obj_memory(const wg_mesh *m, char *buf,
                                         size_t capacity, size_t *length,
                                         wg_error *err);
WGDEF wg_status wg_mesh_write_ply_memory(const wg_mesh *m,
                                         const unsigned char *face_rgb,
                                         char *buf, size_t capacity,
                                         size_t *length, wg_error *err);

#ifndef WG_NO_STDIO
/* Files: the path is the name in error messages; WG_ERR_IO when it cannot
 * be opened, read or written (the message has strerror). */
WGDEF wg_status wg_mesh_read_obj_file(const char *path,
                                      const wg_mesh_options *desc, wg_mesh **out,
                                      wg_error *err);
WGDEF wg_status wg_mesh_read_off_file(const char *path,
                                      const wg_mesh_options *desc, wg_mesh **out,
                                      wg_error *err);
/* By extension or content, as wg_mesh_read_memory. */
WGDEF wg_status wg_mesh_read_file(const char *path, const wg_mesh_options *desc,
                                  wg_mesh **out, wg_error *err);
WGDEF wg_status wg_mesh_write_obj(const wg_mesh *m, FILE *f, wg_error *err);
WGDEF wg_status wg_mesh_write_obj_file(const wg_mesh *m, const char *path,
                                       wg_error *err);
WGDEF wg_status wg_mesh_write_ply(const wg_mesh *m,
                                  const unsigned char *face_rgb, FILE *f,
                                  wg_error *err);
WGDEF wg_status wg_mesh_write_ply_file(const wg_mesh *m,
                                       const unsigned char *face_rgb,
                                       const char *path, wg_error *err);
#endif
/* WG-SECTION mesh declarations END */

/* ==========================================================================
 * 3. sparse: compressed-column matrices, ordering, Cholesky
 * ========================================================================== */

/* WG-SECTION sparse declarations BEGIN */

/* Compressed-column sparse matrix: column j has the entries
 * rowind[colptr[j] .. colptr[j+1]) with values values[...], rows sorted
 * ascending and unique. */
typedef struct wg_sparse {
  int nrows, ncols;
  int *colptr; /* ncols + 1 */
  int *rowind; /* colptr[ncols] */
  double *values;
  wg_allocator allocator;
} wg_sparse;


/* Fill-reducing orderings. */
typedef enum wg_ordering {
  WG_ORDERING_DEFAULT = 0, /* approximate minimum degree or nested
                              dissection, whichever predicts fewer flops */
  WG_ORDERING_AMD,         /* approximate minimum degree */
  WG_ORDERING_NATURAL,     /* the matrix's own order */
  WG_ORDERING_NESTED_DISSECTION
} wg_ordering;

typedef struct wg_cholesky_options {
  wg_ordering ordering;
  int block_size;         /* variables in blocks of this size (e.g. 3 for
                             mesh vertices): order the compressed graph;
                             0 or 1 = scalar; ignored (scalar) when n is
                             not a multiple of it */
  wg_allocator allocator; /* zero: defaults */
  int portable_kernels;   /* 1: portable C dense kernels only; 0: the
                             AVX2 / AVX-512 ones when the CPU has them */
} wg_cholesky_options;

/* Cholesky factorisation P A P^T = L L^T of a symmetric positive definite
 * matrix, given by its lower triangle (entries with row >= col; entries
 * above the diagonal are ignored). The symbolic analysis is done once per
 * sparsity pattern (wg_cholesky_analyze); the numeric factorisation
 * (wg_cholesky_factor) is repeated for new values on the same pattern. */
typedef struct wg_cholesky wg_cholesky;

typedef struct wg_cholesky_info {
  int n;
  size_t factor_nnz; /* nonzeros of L, diagonal included */
  double flops;      /* operations of one numeric factorisation, counted
                        as the sum over the columns of L of (nonzeros of
                        the column)^2 (explicit zeros of the relaxed
                        supernodes not counted) */
  int supernodes;
  size_t factor_storage; /* doubles stored for L: the dense supernode
                            blocks, explicit zeros of the relaxed
                            supernodes and unused upper triangles of the
                            diagonal blocks included */
} wg_cholesky_info;

/* Assemble an nrows x ncols compressed-column matrix from triplets
 * (rows[k], cols[k], values[k]), k < nnz: duplicates are summed, rows end
 * up sorted and unique in every column, explicit zeros are kept (they are
 * part of the pattern). allocator may be NULL (default). Errors:
 * WG_ERR_INVALID_ARG (negative sizes, NULL arrays), WG_ERR_INDEX_RANGE
 * (err->index = the triplet), WG_ERR_NONFINITE (err->index = the triplet),
 * WG_ERR_OVERFLOW, WG_ERR_NOMEM. */
WGDEF wg_status wg_sparse_from_triplets(int nrows, int ncols, int nnz,
                                        const int *rows, const int *cols,
                                        const double *values,
                                        const wg_allocator *allocator,
                                        wg_sparse **out, wg_error *err);
WGDEF void wg_sparse_free(wg_sparse *a);

/* Symbolic analysis of the pattern of `a` (square; only its lower triangle
 * row >= col is read): fill-reducing ordering, elimination tree, postorder,
 * column counts, supernodes and the pattern of L. options may be NULL.
 * Errors: WG_ERR_INVALID_ARG (NULL, not square, bad colptr, unsorted or
 * repeated rows), WG_ERR_INDEX_RANGE (row index out of range, err->index =
 * the column), WG_ERR_OVERFLOW, WG_ERR_NOMEM. */
WGDEF wg_status wg_cholesky_analyze(const wg_sparse *a,
                                    const wg_cholesky_options *options,
                                    wg_cholesky **out, wg_error *err);
/* Numeric factorisation of `a`, which must have exactly the pattern given
 * to wg_cholesky_analyze (else WG_ERR_INVALID_ARG). WG_ERR_NONFINITE for a
 * NaN/Inf value in the lower triangle (err->index = its column);
 * WG_ERR_NOT_POSDEF when a pivot is <= 0 or not finite, err->index = the
 * column of the ORIGINAL matrix where it happened. Allocates nothing (the
 * workspace comes from wg_cholesky_analyze). On failure the factor is
 * invalid until the next successful wg_cholesky_factor. */
WGDEF wg_status wg_cholesky_factor(wg_cholesky *c, const wg_sparse *a,
                                   wg_error *err);
/* Solve A x = b with the last successful factorisation (x and b may
 * alias). WG_ERR_INVALID_ARG when there is no valid factorisation. Uses a
 * work vector inside c: do not solve with one c from two threads at once. */
WGDEF wg_status wg_cholesky_solve(const wg_cholesky *c, const double *b,
                                  double *x);
WGDEF void wg_cholesky_get_info(const wg_cholesky *c, wg_cholesky_info *info);
/* The fill-reducing permutation: perm[k] = the original column eliminated
 * k-th (n entries; the pointer stays owned by c). */
WGDEF const int *wg_cholesky_permutation(const wg_cholesky *c);
WGDEF void wg_cholesky_free(wg_cholesky *c);

/* WG-SECTION sparse declarations END */

/* ==========================================================================
 * 4. lm: Levenberg-Marquardt over residual blocks
 * ========================================================================== */

/* WG-SECTION lm declarations BEGIN */

/* A residual block reads `num_vars` scalar variables x[vars[0..num_vars)]
 * and produces `num_residuals` residuals. `eval` gets the block's variable
 * values gathered in that order (xb), writes the residuals, and, when
 * `jacobian` is not NULL, the dense Jacobian d r_i / d xb_j row-major
 * (num_residuals x num_vars). It returns 0 on success, nonzero where the
 * residual cannot be evaluated (the step is then rejected).
 * has_jacobian = 0: the solver differentiates the block by central finite
 * differences (step scaled to |x|) and never asks eval for a Jacobian. */
typedef int (*wg_lm_eval_fn)(const double *xb, double *residuals,
                             double *jacobian, void *user);

typedef struct wg_lm_block {
  int num_residuals;
  int num_vars;
  const int *vars; /* indices into x; must stay valid during the solve */
  wg_lm_eval_fn eval;
  void *user;
  int has_jacobian;
} wg_lm_block;

typedef struct wg_lm_problem {
  int num_vars;
  int num_blocks;
  const wg_lm_block *blocks;
  const unsigned char *fixed; /* NULL, or num_vars flags: 1 = held fixed */
  int var_block_size;         /* hint for the ordering: 3 when variables
                                 come as xyz triples; 0 or 1 otherwise */
} wg_lm_problem;

/* ---- options, report, solve --------------------------------------------- */

/* One line of progress, passed to the callback after every iteration (each
 * trial step counts, accepted or not). seconds: time since the solve
 * started (wg__seconds: monotonic clock where visible, else clock()). step_norm: Euclidean norm of the trial step (0 when the damped
 * matrix could not be factored and damping was raised). */
typedef struct wg_lm_iteration {
  int iteration;
  double cost, lambda, step_norm, seconds;
} wg_lm_iteration;
/* Return nonzero to stop the solve (report.stop = WG_LM_STOP_CALLBACK). */
typedef int (*wg_lm_progress_fn)(const wg_lm_iteration *it, void *user);

/* Why a solve stopped. */
typedef enum wg_lm_stop {
  WG_LM_STOP_NONE = 0,
  WG_LM_STOP_GRADIENT,       /* max_j |(J^T r)_j| / (|J_j| |r|) <=
                                gradient_tol (r orthogonal to J) */
  WG_LM_STOP_STEP,           /* |h| <= step_tol (|x| + step_tol) */
  WG_LM_STOP_COST,           /* accepted step lowered the cost by less than
                                cost_tol relative */
  WG_LM_STOP_MAX_ITERATIONS, /* max_iterations trial steps taken */
  WG_LM_STOP_CALLBACK,       /* progress callback returned nonzero */
  WG_LM_STOP_LAMBDA          /* damping blew up (> 1e32): no descent found */
} wg_lm_stop;

/* A stop reason's short name, for reports and JSON: "none", "gradient",
 * "step", "cost", "max_iterations", "callback", "lambda" ("unknown" for a
 * value outside the enum). Static storage; thread-safe. */
WGDEF const char *wg_lm_stop_string(wg_lm_stop stop);
/* 1 when the stop is a convergence test (gradient, step, cost), 0 when
 * the solve was cut short (iteration cap, callback, damping blow-up). */
WGDEF int wg_lm_stop_converged(wg_lm_stop stop);

/* Damping schedules (how lambda changes after a trial step). */
typedef enum wg_lm_damping {
  WG_LM_DAMPING_DEFAULT = 0, /* = WG_LM_DAMPING_NIELSEN */
  WG_LM_DAMPING_NIELSEN,     /* Nielsen 1999: lambda *= max(1/3, 1-(2rho-1)^3)
                                on success, *= nu (nu doubling) on failure */
  WG_LM_DAMPING_DELAYED      /* "delayed gratification" (Transtrum, Machta,
                                Sethna 2011): /3 on success, *2 on failure */
} wg_lm_damping;

/* Geodesic acceleration (Transtrum & Sethna 2012). */
typedef enum wg_lm_geodesic {
  WG_LM_GEODESIC_DEFAULT = 0, /* = WG_LM_GEODESIC_OFF (measured: docs/lm.md) */
  WG_LM_GEODESIC_OFF,
  WG_LM_GEODESIC_ON
} wg_lm_geodesic;

/* The scaling D of the damping term lambda D. */
typedef enum wg_lm_scaling {
  WG_LM_SCALING_DEFAULT = 0, /* = WG_LM_SCALING_IDENTITY (measured best on
                                NIST and ISO(n), docs/lm.md) */
  WG_LM_SCALING_RUNNING_MAX, /* Moré 1978: running max of diag(J^T J) */
  WG_LM_SCALING_CURRENT,     /* Marquardt 1963: diag(J^T J) at the point */
  WG_LM_SCALING_IDENTITY     /* Levenberg 1944: D = c I, c = the largest
                                diagonal of J^T J at the start; not
                                invariant to rescaling variables: for mixed
                                units prefer RUNNING_MAX */
} wg_lm_scaling;

/* Solver options; zero-initialise, zero means the default given here. A
 * negative tolerance switches that test off. */
typedef struct wg_lm_options {
  int max_iterations;    /* 0 -> 100 trial steps; negative is an error */
  double gradient_tol;   /* 0 -> 1e-10: the largest cosine between r and
                            a column of J (MINPACK's gtol; invariant to
                            the units of r and x) */
  double step_tol;       /* 0 -> 1e-12 (relative step) */
  double cost_tol;       /* 0 -> 1e-12 (relative cost decrease) */
  double initial_lambda; /* 0 -> 1e-3 (relative: D carries the scale) */
  wg_lm_progress_fn progress;
  void *progress_user;
  wg_allocator allocator; /* zero: WG_MALLOC/WG_REALLOC/WG_FREE */
  /* the lm section's own fields */
  wg_lm_damping damping;   /* 0 -> Nielsen */
  wg_lm_geodesic geodesic; /* 0 -> off */
  double geodesic_alpha;   /* 0 -> 0.75: accept only if 2|a|/|v| <= alpha */
  double geodesic_h;       /* 0 -> 0.1: finite-difference step along v */
  double min_diagonal;     /* 0 -> 1e-12: floor of the scaling D */
  double fd_step;          /* 0 -> cbrt(DBL_EPSILON): relative FD step */
  double accept_ratio;     /* 0 -> 1e-4 (gain ratio needed to accept);
                              negative accepts any decrease */
  wg_lm_scaling scaling;   /* 0 -> identity (relative to max diagonal) */
  int extrapolate;         /* after an accepted step h, also try 2h, 4h, ...
                              (residual evaluations only) up to this many
                              doublings while the cost keeps falling;
                              0 -> 0 (off) */
  int backtrack;           /* after a rejected step h, try h/2, h/4, ...
                              (residual evaluations only) up to this many
                              halvings before the next factorisation;
                              0 -> 0 (off) */
  double fd_typical;       /* typical size of a variable (typx of Dennis &
                              Schnabel 1996, sec. 5.4): the FD step is
                              fd_step * max(|x|, fd_typical), so a
                              variable that is tiny but not 0 (a vertex
                              coordinate rounded near 0) still gets a
                              usable step; 0 -> fd_step * |x|, fd_step at
                              x = 0 */
} wg_lm_options;

/* The options as a solve uses them: every zero replaced by its default,
 * negative tolerances kept (test off), the allocator filled in (sokol's
 * query-defaults: wg_lm_resolve_options(NULL, &o, NULL) gives the
 * defaults). The one place where the defaults are decided. Errors:
 * WG_ERR_INVALID_ARG for an option out of range (as wg_lm_solve). */
WGDEF wg_status wg_lm_resolve_options(const wg_lm_options *in,
                                      wg_lm_options *out, wg_error *err);

/* What a solve did. */
typedef struct wg_lm_report {
  wg_lm_stop stop;
  int iterations; /* trial steps (accepted or not) */
  double initial_cost, final_cost;
  long residual_evaluations; /* passes over all blocks, residuals only */
  long jacobian_evaluations; /* passes over all blocks, with Jacobians */
  double seconds_total, seconds_evaluate, seconds_factor;
  int num_residuals;
  size_t jacobian_nnz; /* entries of J in the free columns */
  size_t factor_nnz;   /* nonzeros of L (0 when nothing is free) */
  /* the lm section's own fields */
  int num_unknowns;          /* free variables */
  int accepted_iterations;   /* trial steps taken */
  int geodesic_accepted;     /* steps that used the acceleration */
  int geodesic_rejected;     /* trial steps refused by 2|a|/|v| > alpha */
  int extrapolated;          /* accepted steps lengthened by extrapolate */
  int backtracked;           /* rejected steps saved by backtrack */
  double final_lambda;
  double gradient_norm;      /* |J^T r|_inf at the solution */
  size_t normal_nnz;         /* nonzeros of the lower triangle of J^T J */
} wg_lm_report;

/* Minimise cost = 1/2 sum r^2 over the free variables. x (num_vars
 * values): in the start, out the best point found (never NaN; fixed
 * variables untouched). Allocates its workspace once (wg_lm_solver_create)
 * and nothing in the iterations.
 * Errors: WG_ERR_INVALID_ARG (NULL problem/x, negative counts, NULL eval or
 * vars, a variable repeated within a block, bad options, non-finite start
 * x), WG_ERR_INDEX_RANGE (a block's variable outside [0, num_vars);
 * err->index = block), WG_ERR_NONFINITE (the residuals or Jacobian cannot
 * be evaluated, or are NaN/Inf, at the start; err->index = block),
 * WG_ERR_NOMEM, WG_ERR_OVERFLOW. On error x is unchanged. report may be
 * NULL; it is filled on success. Reaching max_iterations is not an error. */
WGDEF wg_status wg_lm_solve(const wg_lm_problem *p, double *x,
                            const wg_lm_options *o, wg_lm_report *report,
                            wg_error *err);

/* Reusable solver for interactive re-solves: the pattern of J^T J, the
 * scatter map of every block into it, the symbolic factorisation and all
 * work arrays are made once at create; run may be called many times.
 * The solver keeps p->blocks (the array must stay valid while the solver
 * lives): each run reads the blocks' eval, user and has_jacobian again, so
 * user data may change between runs; num_residuals, num_vars, vars and
 * p->fixed are copied at create and may not change. */
typedef struct wg_lm_solver wg_lm_solver;
WGDEF wg_status wg_lm_solver_create(const wg_lm_problem *p,
                                    const wg_lm_options *o,
                                    wg_lm_solver **out, wg_error *err);
/* One solve from x (as wg_lm_solve). Allocates nothing. */
WGDEF wg_status wg_lm_solver_run(wg_lm_solver *s, double *x,
                                 wg_lm_report *report, wg_error *err);
WGDEF void wg_lm_solver_free(wg_lm_solver *s);

/* Analytic block Jacobians against central differences at x: the worst
 * error |J - J_fd| / max(1, |J|) over the entries of the blocks with
 * has_jacobian (free and fixed columns alike), and that block (-1 when no
 * block has an analytic Jacobian). Errors as wg_lm_solve; WG_ERR_NONFINITE
 * when a block cannot be evaluated at or near x. Uses the default
 * allocator for its small scratch arrays. */
WGDEF wg_status wg_lm_check_jacobian(const wg_lm_problem *p, const double *x,
                                     double *max_rel_error, int *worst_block,
                                     wg_error *err);
/* WG-SECTION lm declarations END */

/* ==========================================================================
 * 5. curvature: normals, principal curvatures and directions
 * ========================================================================== */

/* WG-SECTION curvature declarations BEGIN */

/* Principal curvatures by local polynomial ("osculating jet") fitting,
 * Cazals & Pouget, "Estimating differential quantities using polynomial
 * fitting of osculating jets", CAGD 22(2), 2005: around each vertex (or
 * face centroid) the neighbourhood is written as a height function
 * z = f(x, y) over a tangent frame, f is fitted by least squares with a
 * polynomial of the chosen degree, and the curvatures are those of the
 * fitted graph at the centre (Monge form, the gradient term included, so
 * the tilt of the first frame does not bias them). docs/curvature.md has
 * the maths, the accuracy tables and the speed.
 *
 * Neighbourhoods are face rings: ring 1 of a vertex = every vertex of the
 * faces around it (8 on a regular quad mesh), ring k = ring 1 of ring k-1.
 * A neighbourhood too small or ill-conditioned for the fit (boundaries,
 * corners, degenerate geometry) is grown ring by ring (flag
 * WG_CURVATURE_GREW); if it still cannot carry the fit, the degree is
 * lowered and, as a last resort, the fit is regularised (flag
 * WG_CURVATURE_DEGENERATE). Every output is finite. */

/* Weighting of the neighbours in the fit. */
typedef enum wg_curvature_weighting {
  WG_CURVATURE_WEIGHT_DEFAULT = 0,  /* = WG_CURVATURE_WEIGHT_UNIFORM */
  WG_CURVATURE_WEIGHT_UNIFORM = 1,  /* every neighbour weight 1 */
  WG_CURVATURE_WEIGHT_GAUSSIAN = 2, /* exp(-d^2 / (2 s^2)), d = distance to
                                       the centre, s = RMS distance over
                                       the neighbourhood */
  WG_CURVATURE_WEIGHT_INVERSE = 3   /* 1 / (1 + d^2 / s^2) */
} wg_curvature_weighting;

typedef struct wg_curvature_options {
  int rings;     /* neighbourhood rings, 1..8; 0 -> 2 */
  int degree;    /* polynomial fit degree 2, 3 or 4; 0 -> 3. Degree 3 on
                    2 rings gives O(h^2) curvature on irregular sampling;
                    degree 2 only O(h) there (O(h^2) on symmetric grids);
                    degree 4 O(h^3) (O(h^4) on symmetric grids): 18 to
                    16000 times smaller errors at 129 x 129 on the
                    stretched grids of docs/curvature.md, at 3.2 times
                    the cost (the general fitting code) */
  int weighting; /* a wg_curvature_weighting; 0 -> uniform */
  wg_allocator allocator; /* of the result and the workspace; zero: default */
  int general_fit; /* nonzero: every fit by the general least-squares code,
                      the reference the fixed-size kernels of the vertex
                      fits (degree 2 and 3, the default) are tested
                      against: the same numbers (bit for bit where the
                      compiler does not fuse multiply-adds) at about 2/3
                      of the speed. 0: those kernels where they apply */
} wg_curvature_options;

enum {
  WG_CURVATURE_BOUNDARY = 1,   /* vertex on the boundary / face touching it */
  WG_CURVATURE_DEGENERATE = 2, /* neighbourhood too small or degenerate: the
                                  value is the best available estimate
                                  (lower degree, regularised fit, or zero
                                  curvature for an isolated vertex) */
  WG_CURVATURE_GREW = 4        /* neighbourhood enlarged to condition the fit */
};

/* Per-vertex or per-face curvature. All arrays are owned by the object. */
typedef struct wg_curvature {
  int count;                 /* vertices or faces */
  double *k1, *k2, *H, *K;   /* count each; k1 >= k2; H = (k1+k2)/2, K = k1 k2;
                                positive where the surface bends away from
                                the normal (sphere, outward normals: +1/R) */
  double *d1, *d2, *normal;  /* 3*count each, unit vectors: d1 principal
                                direction of k1, d2 = normal x d1 (of k2),
                                normal oriented by the face winding */
  double *mean_k1, *mean_k2; /* faces: mean of the vertex values over the
                                face's vertices; vertices: NULL */
  unsigned char *flags;      /* count; WG_CURVATURE_* bits */
  wg_allocator allocator;
} wg_curvature;

/* Curvature at every vertex of m. o may be NULL (defaults). On success *out
 * owns a new object (free with wg_curvature_free). Errors: WG_ERR_INVALID_ARG
 * (NULL m/out, options out of range, partial allocator), WG_ERR_NOMEM,
 * WG_ERR_OVERFLOW. A mesh with no vertices gives count 0. */
WGDEF wg_status wg_curvature_vertices(const wg_mesh *m,
                                      const wg_curvature_options *o,
                                      wg_curvature **out, wg_error *err);

/* Curvature at every face of m: the jet is fitted around the face centroid
 * over the union of the (rings-1)-rings (at least 1) of the face's
 * vertices, with a constant term, and evaluated at the centroid's foot
 * point; normal = the fitted normal there. mean_k1/mean_k2 are the means
 * of the vertex estimates (same options) over the face's vertices. Errors
 * as wg_curvature_vertices. */
WGDEF wg_status wg_curvature_faces(const wg_mesh *m,
                                   const wg_curvature_options *o,
                                   wg_curvature **out, wg_error *err);

/* The same estimates again into an existing result c, without allocating
 * one: c's arrays are overwritten in place. For repeated calls (a mesh
 * whose points move, interactive checks): fresh result memory is ~105
 * bytes per vertex, and its first touch can cost more than the estimate
 * itself. c must come from wg_curvature_vertices (resp. _faces, or an
 * earlier _into) for a mesh of the same size: count == m->num_vertices
 * (num_faces) and a vertex (face) result, i.e. mean_k1 NULL (set). Only
 * the workspace is allocated, with o's allocator (~3 bytes and 2 ints per
 * vertex and face; faces: 2 doubles per vertex more); c keeps its own.
 * Errors: WG_ERR_INVALID_ARG (NULL m or c, a size or kind that does not
 * match, missing arrays, and as wg_curvature_vertices), WG_ERR_NONFINITE,
 * WG_ERR_NOMEM; on failure c is unchanged. */
WGDEF wg_status wg_curvature_vertices_into(const wg_mesh *m,
                                           const wg_curvature_options *o,
                                           wg_curvature *c, wg_error *err);
WGDEF wg_status wg_curvature_faces_into(const wg_mesh *m,
                                        const wg_curvature_options *o,
                                        wg_curvature *c, wg_error *err);

/* Frees c and its arrays; NULL is fine. */
WGDEF void wg_curvature_free(wg_curvature *c);
/* WG-SECTION curvature declarations END */

/* ==========================================================================
 * 6. isometry: quad isometry constraints (Jiang et al. 2020), bending
 * ========================================================================== */

/* WG-SECTION isometry declarations BEGIN */

/* Isometric bending of quad meshes (Jiang, Wang, Rist, Wallner, Pottmann
 * 2020, "Quad-mesh based isometric mappings and developable surfaces",
 * ACM TOG 39(4) 128). A quad v1..v4 of the reference mesh and its image
 * v1'..v4' keep their diagonal lengths and the angle between the
 * diagonals:
 *     |v1'-v3'|^2 = |v1-v3|^2,  |v2'-v4'|^2 = |v2-v4|^2,
 *     (v1'-v3').(v2'-v4') = (v1-v3).(v2-v4),
 * each residual divided by L2 = mean over quads of (|v1-v3|^2+|v2-v4|^2)/2
 * so that it is dimensionless (about twice the relative change of a
 * diagonal length). Faces with other than four corners keep all their
 * pairwise squared distances, divided by the same L2.
 * Handles (fixed vertices, soft targets), fairness (second differences
 * along the mesh's polylines) and optional closeness to a surface are
 * further residual blocks; everything is solved by the lm section. See
 * docs/isometry.md. */

/* A handle: a vertex pulled to a target (soft, weighted) or held there
 * (fixed). */
typedef struct wg_handle {
  int vertex;       /* 0-based vertex index */
  double target[3]; /* target position */
  double weight;    /* soft handles: weight of the target residual
                       weight*(x - target)/length_scale; 0 -> 1 */
  int fixed;        /* 1: the vertex is held at the target exactly (its
                       coordinates are not unknowns) */
} wg_handle;

/* A list of handles as read from a handle file. */
typedef struct wg_handle_set {
  int count;
  wg_handle *handles; /* count entries; soft, weight 0 (= 1) */
  wg_allocator allocator;
} wg_handle_set;

/* Parse a handle file from memory: one handle per line, `i x y z` (0-based
 * vertex index, target position), separated by spaces or tabs; blank lines
 * and everything after '#' ignored; "\n" or "\r\n" line ends. `name` (may
 * be NULL) names the text in errors (err->file), err->line is the 1-based
 * line at fault. num_vertices >= 0: indices must be < num_vertices
 * (WG_ERR_INDEX_RANGE, err->index = the index); negative: not checked.
 * Coordinates are read by wg_parse_double (locale-independent, correctly
 * rounded). Errors: WG_ERR_PARSE (wrong field count, not a number - nan
 * and inf included -, index given twice), WG_ERR_NONFINITE (beyond the
 * double range), WG_ERR_INDEX_RANGE, WG_ERR_EMPTY (no handle at all),
 * WG_ERR_NOMEM. On success *out owns the handles (wg_handle_set_free). */
WGDEF wg_status wg_handles_parse(const char *text, size_t length,
                                 const char *name, int num_vertices,
                                 const wg_allocator *allocator,
                                 wg_handle_set **out, wg_error *err);
#ifndef WG_NO_STDIO
/* Same from a file (WG_ERR_IO if it cannot be read; err->file = path). */
WGDEF wg_status wg_handles_read_file(const char *path, int num_vertices,
                                     const wg_allocator *allocator,
                                     wg_handle_set **out, wg_error *err);
#endif
WGDEF void wg_handle_set_free(wg_handle_set *s);

/* Measured isometry error of positions (3 per vertex, the reference
 * mesh's connectivity) against the reference mesh. Relative changes are
 * | |d'| / |d| - 1 |; angles in degrees. */
typedef struct wg_isometry_error {
  int quads;             /* quads measured */
  double diag_rel_max;   /* both diagonals of every quad */
  double diag_rel_mean;
  double angle_max_deg;  /* change of the angle between the diagonals */
  double angle_mean_deg;
  double edge_rel_max;   /* every edge (not constrained: O(h^2) on a
                            bending, 0 for a rigid motion) */
  double edge_rel_mean;
  double area_rel_max;   /* every face, area = |vector area| (for a quad
                            |d13 x d24|/2: preserved by the constraints) */
  double area_rel_mean;
  double pair_rel_max;   /* faces other than quads: pairwise distances */
} wg_isometry_error;

/* Measure the isometry error. face_errors: NULL, or 3 per face: for a
 * quad the relative changes of diagonals v1v3 and v2v4 and the change of
 * the angle between them (degrees); for other faces the largest relative
 * change of a pairwise distance, twice, then 0. Errors: WG_ERR_INVALID_ARG
 * (NULL mesh or positions), WG_ERR_NONFINITE (a position), WG_ERR_SINGULAR
 * (a reference diagonal or edge of length 0). */
WGDEF wg_status wg_isometry_measure(const wg_mesh *reference,
                                    const double *positions,
                                    double *face_errors,
                                    wg_isometry_error *out, wg_error *err);

/* Change of Gaussian curvature (Gauss's Theorema egregium: an isometry
 * preserves K, so this is a check independent of the constraints), both
 * estimated by wg_curvature_vertices with options o (NULL: defaults). */
typedef struct wg_gauss_change {
  int vertices;       /* vertices compared */
  double max_abs;     /* max |K' - K| */
  double mean_abs;    /* mean |K' - K| */
  double ref_max_abs; /* max |K| of the reference there (a scale) */
} wg_gauss_change;

/* Compare K at positions (3 per vertex, the reference's connectivity)
 * with K of the reference. interior_only: skip vertices the estimator
 * flags as boundary (in either mesh). per_vertex: NULL, or num_vertices
 * values K' - K (all vertices). Errors: WG_ERR_INVALID_ARG, the
 * curvature section's. */
WGDEF wg_status wg_isometry_gauss_change(const wg_mesh *reference,
                                         const double *positions,
                                         const wg_curvature_options *o,
                                         int interior_only,
                                         double *per_vertex,
                                         wg_gauss_change *out, wg_error *err);

/* Closeness to a surface: write the point of the surface closest to p
 * (or any projection onto it) into out. */
typedef void (*wg_bend_project_fn)(const double *p, void *user, double *out);

#define WG_BEND_DEFAULT_FAIRNESS 0.1

/* Options of a bending; zero = defaults. */
typedef struct wg_bend_options {
  double fairness;        /* weight w of the fairness residuals
                             w*(x_a - 2 x_v + x_b)/length_scale for each
                             polyline through v (v of valence 4 inside,
                             of valence 3 on the boundary, along the
                             boundary); 0 -> WG_BEND_DEFAULT_FAIRNESS,
                             negative -> no fairness residuals */
  int fairness_rounds;    /* wg_bend_solve runs this many LM solves, the
                             weight divided by fairness_decay after each
                             (Jiang et al. 2020 relax fairness this way);
                             0 -> 1 */
  double fairness_decay;  /* 0 -> 10 */
  double isometry_weight; /* weight of the quad/face residuals; 0 -> 1 */
  double length_scale;    /* divides handle, fairness and closeness
                             residuals; 0 -> sqrt(L2) (dimensionless) */
  double closeness;       /* weight c of the closeness residuals, one
                             block per free vertex; 0 -> none */
  const double *closeness_points; /* 3 per vertex: c*(x_v - q_v)/scale;
                             NULL (and no project) -> the reference
                             positions */
  wg_bend_project_fn project;     /* if set: c*(x_v - project(x_v))/scale,
                             differentiated by finite differences */
  void *project_user;
  wg_lm_options lm;       /* the LM solver's options (zero: defaults;
                             lm.allocator unused: see allocator;
                             lm.initial_lambda 0 -> 1e-5,
                             lm.backtrack 0 -> 4 (-1: none) and
                             lm.cost_tol 0 -> 1e-5, so that large bends
                             converge and stop (docs/isometry.md);
                             lm.fd_typical 0 -> the length scale, for the
                             blocks differentiated by finite differences,
                             also in wg_bend_resolve_frozen) */
  wg_allocator allocator; /* zero: defaults */
  double resolve_tol;     /* wg_bend_resolve_frozen also stops once the
                             measured isometry errors (diag_rel_max,
                             pair_rel_max, the angle change in radians)
                             are all <= resolve_tol and the last step moved
                             no vertex by more than 1e-3 length scales;
                             0 -> no such stop */
  int resolve_mode;       /* what wg_bend_resolve_frozen returns:
                             WG_BEND_RESOLVE_ISOMETRIC (0, the default):
                             the fair state (the minimiser of
                             wg_bend_solve's energy, fairness at the last
                             round's weight, followed along the drag)
                             projected onto the isometry constraints: the
                             nearest isometry to it in the fairness
                             metric, errors to rounding when the handles
                             allow one; WG_BEND_RESOLVE_ENERGY: the fair
                             state itself (its isometry errors floor at
                             the fairness bias, about 1e-5 at 0.01) */
  double anchor_weight;   /* the projection's damping: weight of the
                             differences of its step along the face sides
                             (divided by the length scale; its Laplacian);
                             0 -> 1e-4 */
  double edge_weight;     /* weight e of the edge residuals, four per
                             quad: e*(|x_i - x_j|^2 - |p_i - p_j|^2)/L2
                             for its edges ij (an interior edge is in two
                             quads); part of the energy like the
                             fairness, never relaxed by the rounds, left
                             out of the isometric re-solve's projection.
                             Jiang's constraints join the two diagonal
                             half-lattices of a quad mesh only through
                             the angle; edges join them directly, so a
                             smooth bending stays smooth when fairness
                             is relaxed (K kept to the estimator's error,
                             docs/isometry.md). 0 -> none (Jiang's
                             constraints alone, as the paper) */
  int arc_length;         /* 1: wg_bend_solve ends with one more LM solve
                             in which every quad keeps the estimated arc
                             lengths of its four edges and two diagonals,
                             S = c^2 (1 + k^2 c^2 / 12) with k the
                             curvature of the mesh polyline through the
                             chord (weight isometry_weight / L2; Jiang's
                             and the edge residuals are off in it).
                             Chords of a sampled smooth isometry keep
                             their lengths to O(h^2), these arcs to
                             O(h^4), so K of a smooth bending converges
                             with the estimator (docs/isometry.md). The
                             interactive re-solves keep Jiang's chords.
                             0 (default) -> chords only, as the paper */
} wg_bend_options;

#define WG_BEND_RESOLVE_ISOMETRIC 0
#define WG_BEND_RESOLVE_ENERGY 1

/* Report of a bending solve. */
typedef struct wg_bend_report {
  int rounds;             /* LM solves run (fairness rounds, and the arc
                             solve with arc_length) */
  int iterations;         /* LM iterations, all rounds */
  double initial_cost;    /* cost 1/2 sum r^2 at the start (first round) */
  double cost;            /* at the end (last round's weights) */
  double fairness;        /* fairness weight of the last round */
  wg_lm_stop stop;        /* why the last round stopped */
  double seconds;         /* wall time of the solve */
  wg_isometry_error error; /* of the result against the reference */
  wg_lm_report lm;        /* the last round's LM report (sizes, times) */
  int refactors;          /* wg_bend_resolve_frozen: factorisations done */
} wg_bend_report;

/* An isometric bending problem, built once from the reference mesh, the
 * handles and the options: its residual blocks and an LM solver whose
 * symbolic analysis is reused by every solve. The mesh's connectivity and
 * positions are copied (the mesh may be freed). The state starts at the
 * reference positions with fixed handles at their targets.
 * Errors: WG_ERR_INVALID_ARG (NULL mesh/out, negative count, bad option),
 * WG_ERR_INDEX_RANGE (handle vertex; err->index = handle number),
 * WG_ERR_NONFINITE (target or weight), WG_ERR_UNDERDETERMINED (no handle
 * and no closeness to points: nothing pins the mesh), WG_ERR_EMPTY (no
 * face), WG_ERR_SINGULAR (L2 = 0), WG_ERR_NOMEM, and the lm section's
 * errors. */
typedef struct wg_bend wg_bend;
WGDEF wg_status wg_bend_create(const wg_mesh *reference,
                               const wg_handle *handles, int num_handles,
                               const wg_bend_options *options,
                               wg_bend **out,
                               wg_error *err);
WGDEF void wg_bend_free(wg_bend *b);
/* Move handle k (index into the handles given at create); a fixed
 * handle's vertex moves to the target at once. */
WGDEF wg_status wg_bend_set_target(wg_bend *b, int k, const double *target,
                                   wg_error *err);
/* Change handle k's weight (soft handles; > 0). */
WGDEF wg_status wg_bend_set_weight(wg_bend *b, int k, double weight,
                                   wg_error *err);
/* Full solve from the current state: fairness_rounds LM solves with the
 * fairness weight divided by fairness_decay after each; with arc_length
 * then the arc solve at the last round's weight. */
WGDEF wg_status wg_bend_solve(wg_bend *b, wg_bend_report *report,
                              wg_error *err);
/* Warm re-solve for interactive editing: one LM solve from the current
 * state with the last round's (relaxed) fairness weight (and the arc
 * solve after it with arc_length). */
WGDEF wg_status wg_bend_resolve(wg_bend *b, wg_bend_report *report,
                                wg_error *err);
/* Fast warm re-solve for interactive dragging: Gauss-Newton steps with the
 * normal matrix frozen at the state where it was last factored (a chord /
 * simplified Newton method, Kelley, "Iterative Methods for Linear and
 * Nonlinear Equations", SIAM 1995, ch. 5.4): each step costs one residual
 * evaluation and two triangular solves instead of a factorisation.
 * Two stages, each with its own matrix, factored on first use and kept
 * across calls (handle moves included):
 *   0. the fair state follows the handles: the energy of wg_bend_solve
 *      (fairness at the last round's weight), from the fair state the
 *      previous re-solve kept;
 *   1. (options.resolve_mode WG_BEND_RESOLVE_ISOMETRIC, the default, and
 *      fairness on) the fair state is projected onto the isometry
 *      constraints: quad/face and handle residuals only (no fairness or
 *      edge residuals), the step damped by its differences along the face
 *      sides (anchor_weight); the result, the positions,
 *      is an isometry to rounding when the handles allow one, and the
 *      next re-solve starts again from the fair state, so the projection
 *      never accumulates along a drag.
 * A step that raises the cost by more than 1e-9 relative is undone and
 * the matrix refactored there; a step from a fresh matrix that raises it
 * is halved up to 40 times (backtracking), and if none of them lowers it
 * the stage stops (WG_LM_STOP_STEP); a stage refactors at most 3 times
 * per call (call again to go on). Before the first step the fair state
 * is moved by the previous re-solve's displacement scaled by the
 * projection of this handle move on the previous one (a linear
 * extrapolation along a drag; nothing on the first call or after
 * wg_bend_set_positions, wg_bend_solve or wg_bend_resolve). Each stage
 * runs until its relative step is below 1e-10 (WG_LM_STOP_STEP), or
 * max_iterations (0 -> 30) steps (WG_LM_STOP_MAX_ITERATIONS); with
 * resolve_tol > 0 the last stage also stops on the resolve_tol test
 * (WG_LM_STOP_GRADIENT). Stage 0 of the isometric mode also stops on a
 * step below 1e-5 length scales, on a relative cost decrease below 1e-6,
 * and on a step that raises the cost after one was accepted or after a
 * step below 1e-3 length scales, and along a drag (the predictor moved
 * the state) after the last re-solve was projected it takes at most 2
 * steps (its state need not be converged: the next call goes on).
 * Stage 1 gives up when it stalls far from zero residual; when it has not
 * converged (no isometry near the fair state) the positions are the fair
 * state, finished with the energy's exact gradient. report: rounds 2 when
 * the positions are the projection, else 1; iterations and refactors
 * summed over the stages, cost and stop of the last; report->lm is zero
 * but for iterations.
 * Errors: WG_ERR_NOMEM, WG_ERR_NOT_POSDEF (from the factorisation), an
 * eval failure as WG_ERR_NONFINITE. */
WGDEF wg_status wg_bend_resolve_frozen(wg_bend *b, int max_iterations,
                                       wg_bend_report *report, wg_error *err);
/* Drop the frozen factorisations (the next wg_bend_resolve_frozen
 * refactors at its start state). */
WGDEF void wg_bend_refactor(wg_bend *b);
/* Current positions (3 per vertex), valid until the next call on b. */
WGDEF const double *wg_bend_positions(const wg_bend *b);
/* Replace the state (3 per vertex); fixed handles stay at their targets. */
WGDEF wg_status wg_bend_set_positions(wg_bend *b, const double *positions,
                                      wg_error *err);
/* The residual blocks (variables: 3 per vertex, xyz), e.g. for
 * wg_lm_check_jacobian; the fairness blocks use the current round's
 * weight. wg_bend_arc_problem: the arc_length phase's (its arc blocks,
 * then all others but Jiang's and the edges'), NULL without arc_length.
 * L2 and the length scale in use. */
WGDEF const wg_lm_problem *wg_bend_problem(const wg_bend *b);
WGDEF const wg_lm_problem *wg_bend_arc_problem(const wg_bend *b);
WGDEF double wg_bend_l2(const wg_bend *b);
WGDEF double wg_bend_length_scale(const wg_bend *b);

/* WG-SECTION isometry declarations END */

/* ==========================================================================
 * 7. panel: mold clustering, shared mold shapes, seam report
 * ========================================================================== */

/* WG-SECTION panel declarations BEGIN */

/* ---- clustering of feature points (panels -> molds) ----------------------
 * k-means (k-means++ seeding, Arthur & Vassilvitskii 2007, on a random
 * subsample of 64 k points when n is larger; Lloyd iterations accelerated
 * by Hamerly's bounds, Hamerly 2010, with an exact grid search for the
 * nearest centre in 2-D) and, because Weingarten
 * features lie near a curve, a 1-D clustering along the first principal
 * axis of the cloud: exact optimal 1-D k-means by dynamic programming
 * (Wang & Song 2011, divide-and-conquer over the monotone split points,
 * Gronlund et al. 2017) while n*k <= WG_CLUSTER_EXACT_LIMIT, 1-D Lloyd on
 * the sorted projections otherwise. */
typedef enum wg_cluster_method {
  WG_CLUSTER_BEST = 0, /* default: both below, plus k-means polish of the
                          1-D result; keeps the lowest sum of squares */
  WG_CLUSTER_KMEANS,   /* k-means++ seeding + Lloyd/Hamerly */
  WG_CLUSTER_CURVE     /* 1-D clustering along the principal axis only */
} wg_cluster_method;

/* Largest n*k for which the 1-D method runs the exact dynamic program
 * (memory: 4 bytes per n*k for the split points). */
#define WG_CLUSTER_EXACT_LIMIT 16000000.0
/* Largest n*k for which WG_CLUSTER_BEST runs full Lloyd from both starts
 * (k-means++ seeds and the 1-D result); above it BEST compares the two
 * starts and polishes only the better one, by at most 20 Lloyd rounds. */
#define WG_CLUSTER_SEEDING_LIMIT 100000000.0
/* k-means++ seeds are drawn from a random subsample of
 * WG_CLUSTER_SEED_SAMPLE * k points when n is larger (seeding O(n k) ->
 * O(64 k^2)); every point then goes to its nearest seed. */
#define WG_CLUSTER_SEED_SAMPLE 64

/* Default iteration caps of the joint LM (wg_panel_options.max_iterations
 * = 0), chosen by measurement on the demo surface (docs/panel.md). */
#define WG_PANEL_JOINT_ITERATIONS 100
#define WG_PANEL_BASELINE_ITERATIONS 20

typedef struct wg_cluster_options {
  int k;                    /* clusters; 0 -> ceil(sqrt(n)); 1 <= k <= n */
  wg_cluster_method method; /* 0 -> WG_CLUSTER_BEST */
  uint64_t seed;            /* seed of the k-means++ draws (0 is a seed) */
  int max_iterations;       /* Lloyd iterations; 0 -> 100 */
  wg_allocator allocator;   /* zero: default allocator */
} wg_cluster_options;

typedef struct wg_clustering {
  int n, dim, k;
  int *labels;              /* n, in [0, k) */
  double *centers;          /* k * dim: the mean of each cluster */
  int *sizes;               /* k (a cluster may be empty only when the
                               points have fewer than k distinct values) */
  double sse;               /* sum of squared distances to the centres */
  double spread_rms;        /* sqrt(sse / n) */
  double spread_max;        /* largest distance of a point to its centre */
  wg_cluster_method method; /* the method whose result was kept */
  int exact_1d;             /* 1 when the 1-D candidate was the exact DP */
  int iterations;           /* Lloyd iterations of the kept result */
  double sse_kmeans;        /* candidates' sums of squares; -1 = not run */
  double sse_curve;
  wg_allocator allocator;
} wg_clustering;

/* Cluster n points of dimension dim (row-major, n*dim doubles).
 * Deterministic for a given seed. Errors: WG_ERR_EMPTY (n == 0),
 * WG_ERR_INVALID_ARG (dim < 1, k < 0 or k > n, bad method, max_iterations
 * < 0, partial allocator), WG_ERR_NONFINITE (err->index = the point),
 * WG_ERR_NOMEM. *out is owned by the caller: wg_clustering_free. */
WGDEF wg_status wg_cluster(const double *points, int n, int dim,
                           const wg_cluster_options *options,
                           wg_clustering **out, wg_error *err);
WGDEF void wg_clustering_free(wg_clustering *c);

/* Nearest-centre labels: labels[i] = the index of the centre nearest to
 * point i (squared Euclidean distance; ties: the lower index), by the same
 * exact accelerated search as wg_cluster's Lloyd rounds (a grid over the
 * centres for dim 2, centres sorted along the principal axis otherwise).
 * n >= 0 points and k >= 1 centres of dimension dim, row-major.
 * Errors: WG_ERR_INVALID_ARG (NULL arrays, n < 0, k < 1, dim < 1, partial
 * allocator), WG_ERR_NONFINITE (err->index = the point, or -1 - j for
 * centre j), WG_ERR_NOMEM. allocator may be NULL (default). */
WGDEF wg_status wg_cluster_assign(const double *points, int n, int dim,
                                  const double *centers, int k, int *labels,
                                  const wg_allocator *allocator,
                                  wg_error *err);

/* ---- paneling with shared molds ------------------------------------------
 * A panel is a face of the mesh. Each panel is cut from a mold: the height
 * field z = m(x, y) of its mold over the panel's footprint, in the mold's
 * frame, placed by a rigid motion (rotation R, translation t: world point
 * t + R (x, y, m(x, y))). Molds are shared by the panels of one cluster.
 *   paraboloid: m = a x^2 + b xy + c y^2                  (3 coefficients)
 *   cubic:      ... + d x^3 + e x^2 y + f x y^2 + g y^3    (7 coefficients)
 * Pipeline (wg_panel_solve): a local cubic fit of the reference surface per
 * panel (its vertices and those of the faces around it) gives reference
 * samples over the panel; the features are the mean principal curvatures
 * per panel (section 5, wg_curvature_faces); every panel is first
 * fitted alone (one mold per panel); panels are clustered into molds
 * (default ceil(sqrt(N))); each cluster gets the mean of its panels'
 * coefficients in their principal frames, refitted by alternating motions
 * and coefficients; then one Levenberg-Marquardt solve over all mold
 * coefficients and panel motions minimises the distance to the reference,
 * the gaps and the kinks at seam samples, each over a user tolerance
 * (Eigensatz et al. 2010, "Paneling architectural freeform surfaces",
 * ACM TOG 29(4), with the clusters given). The seam report (Table 1 of
 * the paper) is computed after the per-cluster fit, after the joint fit,
 * and for the baseline of one mold per panel (same joint fit). */
typedef enum wg_mold_shape {
  WG_MOLD_DEFAULT = 0, /* cubic, as in the paper's examples */
  WG_MOLD_PARABOLOID,
  WG_MOLD_CUBIC
} wg_mold_shape;

typedef enum wg_panel_feature {
  WG_FEATURE_DEFAULT = 0, /* (mean k1, mean k2) over the panel */
  WG_FEATURE_K1K2,        /* the same, named */
  WG_FEATURE_GAUSS        /* mean of K = k1 k2 alone (bendable panels) */
} wg_panel_feature;

#define WG_PANEL_HIST_BINS 20
#define WG_MOLD_MAX_COEFFS 7

typedef struct wg_panel_options {
  int molds;               /* clusters; 0 -> ceil(sqrt(N)); with labels:
                              0 -> 1 + largest label */
  const int *labels;       /* NULL: cluster; else N mold labels, each in
                              [0, molds): the clusters are given */
  wg_mold_shape shape;     /* 0 -> cubic */
  wg_panel_feature feature;
  const double *face_k1;   /* NULL: wg_curvature_faces' mean_k1 and
                              mean_k2 (default options; the panels' own
                              local fits if it fails); else per face k1
                              and k2 of the caller's, both given */
  const double *face_k2;
  wg_cluster_method cluster_method; /* 0 -> WG_CLUSTER_BEST */
  uint64_t seed;           /* clustering seed (0 is a seed) */
  double tol_ref;          /* distance to the reference; 0 -> 1e-3 h */
  double tol_gap;          /* gap; 0 -> 1e-3 h (h = mean edge length) */
  double tol_kink;         /* kink angle in radians; 0 -> 2e-3 */
  double seam_spacing;     /* seam sample spacing; 0 -> total interior seam
                              length / (10 N): about 10 samples a panel */
  int ref_grid;            /* reference samples per quad side; 0 -> 5 */
  int max_iterations;      /* joint LM iterations; 0 ->
                              WG_PANEL_JOINT_ITERATIONS for the shared
                              molds and WG_PANEL_BASELINE_ITERATIONS for
                              one mold per panel; > 0: both; -1 = none
                              (stop after the per-cluster fit) */
  int refit_rounds;        /* per-cluster refit alternations; 0 -> 3 */
  int skip_baseline;       /* 1 = do not compute the one-mold-per-panel
                              baseline */
  wg_allocator allocator;
  int check_jacobian;      /* 1 = compare the joint fit's analytic block
                              Jacobians with central differences at its
                              start (result->jacobian_error) */
  wg_lm_progress_fn progress; /* NULL, or called after every trial step of
                                 the joint fit of the shared molds (not of
                                 the baseline), as the lm section's
                                 progress; nonzero stops that fit */
  void *progress_user;
} wg_panel_options;

/* Seam statistics of one state of the fit. Gaps in the mesh's units,
 * kinks in degrees. Histograms: WG_PANEL_HIST_BINS bins over [0, max]. */
typedef struct wg_seam_report {
  int panels, molds, seam_samples;
  double gap_median, gap_max, gap_mean;
  double kink_median_deg, kink_max_deg, kink_mean_deg;
  double ref_rms, ref_max; /* distance of the placed panels to the
                              reference: at its samples (to the mold, first
                              order) and at the panels' corners (the mold
                              point over the corner's footprint against the
                              vertex, as a rebuild from the fabrication
                              files shows it) */
  double cost;             /* the objective 1/2 sum r^2 in this state */
  double gap_bin_width, kink_bin_width_deg;
  int gap_hist[WG_PANEL_HIST_BINS], kink_hist[WG_PANEL_HIST_BINS];
} wg_seam_report;

typedef struct wg_panel_result {
  int num_panels, num_molds, num_coeffs;
  wg_mold_shape shape;
  int *labels;         /* num_panels: mold of each panel */
  double *coeffs;      /* num_molds * num_coeffs */
  double *rotation;    /* 9 per panel, row-major; columns = the mold
                          frame's x, y, z axes in world coordinates */
  double *translation; /* 3 per panel: the mold frame's origin */
  int feature_dim;     /* 2 (k1, k2) or 1 (K) */
  double *features;    /* num_panels * feature_dim */
  double cluster_spread_rms, cluster_spread_max; /* in feature space */
  wg_cluster_method cluster_method;              /* kept (or BEST if given) */
  int num_seam_samples;
  int *seam_faces;     /* 2 per sample: the panels on either side */
  double *seam_points; /* 3 per sample */
  double *seam_gap;    /* per sample, final fit */
  double *seam_kink;   /* per sample, final fit, radians */
  wg_seam_report report;   /* final (after the joint fit) */
  wg_seam_report initial;  /* after the per-cluster fit */
  wg_seam_report baseline; /* one mold per panel (if computed) */
  int have_baseline;
  double *baseline_coeffs;      /* have_baseline: num_coeffs per panel, the
                                   panel's own mold (else NULL) */
  double *baseline_rotation;    /* have_baseline: 9 per panel, as rotation */
  double *baseline_translation; /* have_baseline: 3 per panel */
  int lm_iterations;
  wg_lm_stop lm_stop;      /* why the joint solve stopped (WG_LM_STOP_NONE
                              when it did not run or failed; _COST also
                              for its plateau test: cost down by < 0.3 %
                              over 10 iterations, docs/panel.md) */
  wg_status lm_status;     /* status of the joint solve (WG_OK, or why the
                              per-cluster fit was kept) */
  double tol_ref, tol_gap, tol_kink, seam_spacing; /* resolved */
  double seconds_setup, seconds_cluster, seconds_initial, seconds_joint,
      seconds_baseline;
  /* footprints: corners of panel p are corners[3*face_offsets[p] ...] */
  int *face_offsets;
  double *corners;
  wg_allocator allocator;
  double jacobian_error;   /* with options.check_jacobian: worst relative
                              error of the analytic Jacobians (else 0) */
} wg_panel_result;

/* Cluster, fit and report. m: the reference mesh (every face a panel;
 * faces of 3 or more corners; quads get a grid of reference samples).
 * Errors: WG_ERR_INVALID_ARG (NULL, bad options: negative or too many
 * molds, labels out of range, bad shape/feature/method, negative
 * tolerances or spacing, partial allocator), WG_ERR_EMPTY (no faces),
 * WG_ERR_NONFINITE (face_k1/face_k2 value; err->index = face), WG_ERR_NOMEM,
 * and the LM's own errors. *out is the caller's: wg_panel_result_free. */
WGDEF wg_status wg_panel_solve(const wg_mesh *m, const wg_panel_options *o,
                               wg_panel_result **out, wg_error *err);
WGDEF void wg_panel_result_free(wg_panel_result *r);

/* Point of the fitted panel over its footprint, (u, v) in [0, 1]^2: for a
 * quad bilinear in its corners (corner 0 at (0,0), 1 at (1,0), 2 at (1,1),
 * 3 at (0,1)); for other faces v runs from the centroid (0) to the
 * boundary (1) and u once around it. */
WGDEF void wg_panel_point(const wg_panel_result *r, int panel, double u,
                          double v, double out[3]);
/* The same point of the baseline's panel (one mold per panel), when
 * r->have_baseline; else (0, 0, 0). */
WGDEF void wg_panel_point_baseline(const wg_panel_result *r, int panel,
                                   double u, double v, double out[3]);

/* Height of a mold and (grad may be NULL) its gradient. */
WGDEF double wg_mold_eval(wg_mold_shape shape, const double *coeffs,
                          double x, double y, double grad[2]);

/* Gap and kink at a seam point p between two placed molds (coefficients,
 * row-major rotation as in wg_panel_result, translation). Each panel's
 * foot point is p projected along its own mold axis onto it; the gap is
 * the mean of the two foot points' first-order distances to the other
 * surface, the kink the angle (radians) between the normals there. */
WGDEF void wg_mold_seam_measure(wg_mold_shape shape, const double *coeffs_a,
                                const double *rot_a, const double *trans_a,
                                const double *coeffs_b, const double *rot_b,
                                const double *trans_b, const double p[3],
                                double *gap, double *kink);
/* ---- the fewest molds for given tolerances --------------------------------
 * Beyond the paper (which fixes ceil(sqrt(N))): the smallest mold count
 * whose fit meets a largest gap and a largest kink at every seam sample
 * (or at a percentile of them). Probes are fits without the baseline and
 * with the joint fit capped at probe_iterations (about a quarter of a
 * default fit's time). The search starts at ceil(sqrt(N)), doubles the
 * count until a probe meets both tolerances (up to N, one mold per panel),
 * or halves it while they still meet, then bisects between the largest
 * count that failed and the smallest that met. The returned count gets
 * the full fit (the options' own iterations and baseline); if that fit
 * misses where its probe met, the count grows by one until a full fit
 * meets (at most 4 times). The figures as a function of the count are
 * not monotone in general: "fewest" means every probed smaller count
 * failed, the one below the answer among them. */
#define WG_MOLDS_CURVE_MAX 64

typedef struct wg_molds_search_options {
  double gap_tol;          /* largest gap, mesh units; > 0 */
  double kink_tol_deg;     /* largest kink, degrees; > 0 and < 90 */
  double percentile;       /* of the seam samples that must meet both
                              (nearest rank); 0 -> 100: every sample */
  int probe_iterations;    /* joint-fit iterations of a probe; 0 -> 30 */
  wg_panel_options panel;  /* the fits' options; molds and labels are
                              ignored (zero: the defaults) */
} wg_molds_search_options;

typedef struct wg_molds_search_report {
  int met;                 /* 1: the returned fit meets both tolerances */
  int molds;               /* its mold count (when not met: N, the last
                              count tried) */
  int probes, full_fits;   /* fits run of each kind */
  double gap, kink_deg;    /* the returned fit's figures at the percentile */
  int curve_points;        /* the counts probed, increasing; each with the
                              figures at the percentile of its latest fit
                              (the full fit's for the returned count) */
  int curve_molds[WG_MOLDS_CURVE_MAX];
  double curve_gap[WG_MOLDS_CURVE_MAX];
  double curve_kink_deg[WG_MOLDS_CURVE_MAX];
  double seconds;
} wg_molds_search_report;

/* Search as above; *out is the full fit at report->molds (free with
 * wg_panel_result_free), also when no count met (exit status 1 material
 * for a tool). Errors: WG_ERR_INVALID_ARG (NULL arguments, tolerances or
 * percentile out of range, and as wg_panel_solve), and wg_panel_solve's. */
WGDEF wg_status wg_panel_fewest_molds(const wg_mesh *m,
                                      const wg_molds_search_options *o,
                                      wg_panel_result **out,
                                      wg_molds_search_report *report,
                                      wg_error *err);
/* ---- bendable panels: the intrinsic pipeline and constant-K molds --------
 * Panels of bendable material (thin metal, cold-bent glass, plywood) are
 * cut from a mold and bent onto the building (PAPER.md 2.2 and 4.2; its
 * open problem in 5: mold repetition along curves of constant Gaussian
 * curvature, which bending keeps). Every panel here is a bicubic
 * tensor-product Bezier patch X(x, y) over its footprint (x, y: the mold
 * panel's own coordinates), found by small per-panel least-squares fits:
 *  - the mold panel: intrinsic, the rigid fit's shared cubic over the
 *    footprint of the panel on the reference W; bendable, the panel of S
 *    bent onto its cluster's constant-K mold (a plane for K = 0, a sphere
 *    of radius 1/sqrt(K), Beltrami's pseudosphere of a = 1/sqrt(-K)), as
 *    the least-strain image of S's panel that lies on the mold;
 *  - its needed strain: the least strain that puts the mold panel onto S
 *    exactly (a fit that lies on S and matches the mold panel's metric
 *    as well as it can): per panel the largest |lambda - 1| over its
 *    samples, lambda^2 the eigenvalues of I0^-1 I (principal stretches,
 *    I0 and I the first fundamental forms), and the largest change of
 *    normal curvature, the largest |eigenvalue| of I0^-1 (II - II0);
 *  - the placed panel: the mold panel bent onto S keeping its metric
 *    (isometric to about 1e-6), near S (point to tangent plane) and, in
 *    seam rounds, towards its neighbours (gaps and kinks at the seams,
 *    each round fitting every panel against the others' last state).
 * The Table-1 row of the placed panels is measured on S at seam samples
 * as wg_panel_solve measures rigid panels: at each sample the two panels'
 * boundary points, the mean of their first-order distances to the other
 * panel, the angle between their normals. For comparison the same mold
 * panels are also placed rigidly (least-squares rigid motion of their
 * samples onto S's, Horn 1987), and that row is reported as well. */
typedef enum wg_bent_mold_kind {
  WG_BENT_MOLD_CUBIC = 0,   /* the rigid fit's shared cubic (intrinsic) */
  WG_BENT_MOLD_PLANE,       /* K = 0: a flat sheet */
  WG_BENT_MOLD_SPHERE,      /* K > 0: a sphere of radius 1/sqrt(K) */
  WG_BENT_MOLD_PSEUDOSPHERE /* K < 0: Beltrami's pseudosphere, a = 1/sqrt(-K) */
} wg_bent_mold_kind;

#define WG_BENT_CONTROL 48 /* 16 control points x, y, z per panel */

typedef struct wg_bent_options {
  wg_panel_options panel; /* intrinsic: the rigid fit on the reference;
                             bendable: molds (0 -> ceil(sqrt(N))), labels,
                             face_k1/face_k2 (K = k1 k2), seed, tol_ref,
                             tol_gap, tol_kink, seam_spacing, allocator,
                             as in wg_panel_solve */
  double strain_tol;      /* the material's largest strain; 0 -> 1e-3;
                             panels that need more are counted */
  int samples;            /* samples per quad side; 0 -> 5, at least 4 */
  int seam_rounds;        /* seam-coupled refits; 0 -> 2, -1 = none */
  int max_iterations;     /* each per-panel solve; 0 -> 30 */
  double flat_tol;        /* bendable: |K| h^2 at or below it gets a plane
                             mold (h the mean edge); 0 -> 1e-6 */
} wg_bent_options;

typedef struct wg_bent_result {
  int num_panels, num_molds;
  int *labels;                  /* num_panels: mold of each panel */
  wg_bent_mold_kind *mold_kind; /* num_molds */
  double *mold_gauss;           /* num_molds: K of each mold (intrinsic:
                                   the mean over its panels' samples) */
  int *face_offsets;            /* num_panels + 1, as the mesh's */
  double *footprint;            /* 3 per corner: (x, y, 0), the corners in
                                   the panel's footprint coordinates */
  double *domain;               /* 4 per panel: x0, y0, wx, wy, the patch
                                   domain [x0, x0 + wx] x [y0, y0 + wy] */
  double *control;              /* WG_BENT_CONTROL per panel: the placed
                                   panel's control points P[j][i] (i along
                                   x), xyz, row-major */
  double *strain;               /* per panel: needed strain */
  double *curvature_change;     /* per panel: largest change of normal
                                   curvature, 1/length */
  double *placed_strain;        /* per panel: strain of the placed panel
                                   against its mold panel */
  double strain_max, strain_median, curvature_change_max, placed_strain_max;
  double strain_tol;            /* resolved */
  int over_strain;              /* panels whose strain > strain_tol */
  int num_seam_samples;
  int *seam_panels;             /* 2 per sample */
  double *seam_points;          /* 3 per sample, on S */
  double *seam_gap, *seam_kink; /* per sample, placed panels (radians) */
  wg_seam_report report;        /* the placed (bent) panels on S */
  wg_seam_report rigid;         /* the same mold panels placed rigidly */
  wg_seam_report reference;     /* intrinsic: the rigid fit on W */
  int have_reference;
  int fits, fits_converged;     /* per-panel solves, and those that
                                   stopped on a convergence test */
  double seconds_reference, seconds_bend;
  wg_allocator allocator;
} wg_bent_result;

/* Intrinsic pipeline: S, the surface to clad, and W, a reference with the
 * same connectivity that S is (nearly) isometric to (wg_bend, or the
 * caller's). Clusters and fits molds on W (wg_panel_solve with
 * options->panel), then bends each mold panel onto S. Errors:
 * WG_ERR_INVALID_ARG (NULL arguments, bad options as wg_panel_solve's,
 * S and W with different vertex or face counts or corners: err->index =
 * the first face that differs), WG_ERR_EMPTY, WG_ERR_NONFINITE,
 * WG_ERR_NOMEM, and wg_panel_solve's. *out: wg_bent_result_free. */
WGDEF wg_status wg_panel_intrinsic(const wg_mesh *S, const wg_mesh *W,
                                   const wg_bent_options *options,
                                   wg_bent_result **out, wg_error *err);
/* Bendable paneling of any surface: panels clustered by Gaussian
 * curvature (1-D, wg_cluster), one constant-K mold per cluster (K its
 * mean), each panel bent from its mold onto S. Errors as
 * wg_panel_intrinsic. */
WGDEF wg_status wg_panel_bendable(const wg_mesh *S,
                                  const wg_bent_options *options,
                                  wg_bent_result **out, wg_error *err);
WGDEF void wg_bent_result_free(wg_bent_result *r);
/* Point of placed panel `panel` at footprint parameter (u, v), as
 * wg_panel_point; (0, 0, 0) for a bad panel. */
WGDEF void wg_bent_panel_point(const wg_bent_result *r, int panel, double u,
                               double v, double out[3]);
/* WG-SECTION panel declarations END */

/* ==========================================================================
 * 8. weingarten: surfaces with a prescribed relation F(k1, k2) = 0
 * ========================================================================== */

/* WG-SECTION weingarten declarations BEGIN */

/* Weingarten surfaces (PAPER.md 3.1, 4.1): the principal curvatures obey
 * one relation F(k1, k2) = 0 everywhere. This section moves a mesh as
 * little as possible so that they do ("layout-free design": any quad or
 * polygon mesh, one residual per interior vertex), and measures how close
 * to a Weingarten surface a mesh is. docs/weingarten.md has the maths,
 * the choices and the measured figures.
 *
 * Every relation is written as a smooth function F(H, K) of the mean and
 * Gaussian curvature, i.e. a symmetric function of k1 and k2, so that it
 * stays differentiable at umbilics where the labels k1 >= k2 swap. A
 * relation between labelled curvatures such as a k1 + b k2 = c becomes
 * the product of both labellings,
 *     (a k1 + b k2 - c)(b k1 + a k2 - c)
 *       = 4ab H^2 + (a-b)^2 K - 2c(a+b) H + c^2,
 * which vanishes where either labelling satisfies it: its zero set in the
 * half-plane k1 >= k2 is the line and its mirror image in k1 = k2. */

typedef enum wg_relation_kind {
  WG_RELATION_NONE = 0,
  WG_RELATION_MINIMAL,  /* H = 0 */
  WG_RELATION_CMC,      /* H = c (constant mean curvature) */
  WG_RELATION_GAUSS,    /* K = c (constant Gaussian curvature) */
  WG_RELATION_HK,       /* a H + b K = c (Tellier's linear Weingarten) */
  WG_RELATION_LINEAR,   /* a k1 + b k2 = c (Pellis et al. 2020), as the
                           product above; for a = b (a double root there)
                           (a + b) H = c */
  WG_RELATION_RATIO,    /* k1 = c k2: linear with a = 1, b = -c, c = 0
                           (c = -1 is minimal; c = 1, umbilic everywhere,
                           is rejected: use cmc) */
  WG_RELATION_TUBE,     /* one principal curvature = c:
                           (k1 - c)(k2 - c) = K - 2cH + c^2 */
  WG_RELATION_CALLBACK  /* F(H, K) = 0 by the caller's fn */
} wg_relation_kind;

/* A caller's relation: F at (H, K); when dF_dH and dF_dK are not NULL and
 * the relation has has_gradient, also its partial derivatives (else the
 * library takes central differences). Return a finite value. */
typedef double (*wg_relation_fn)(double H, double K, double *dF_dH,
                                 double *dF_dK, void *user);

typedef struct wg_relation {
  wg_relation_kind kind;
  double a, b, c;     /* the coefficients the kind uses (see above) */
  wg_relation_fn fn;  /* WG_RELATION_CALLBACK */
  void *user;
  int has_gradient;   /* fn writes the derivatives */
} wg_relation;

/* Values a relation spec left out (wg_relation_parse), to be filled from a
 * mesh by wg_relation_fill: bit k set = coefficient k (a, b, c) missing. */
enum { WG_RELATION_MISSING_A = 1, WG_RELATION_MISSING_B = 2,
       WG_RELATION_MISSING_C = 4 };

/* Checks kind and coefficients: WG_ERR_INVALID_ARG for an unknown kind, a
 * missing callback, a relation with no curvature term (a = b = 0), ratio
 * c = 1; WG_ERR_NONFINITE for NaN/Inf coefficients. */
WGDEF wg_status wg_relation_check(const wg_relation *r, wg_error *err);
/* F(H, K) and (if not NULL) its partial derivatives. r must pass
 * wg_relation_check. */
WGDEF double wg_relation_eval(const wg_relation *r, double H, double K,
                              double *dF_dH, double *dF_dK);
/* Distance of (k1, k2) from the relation's zero set in the curvature
 * plane, to first order: |F| / |grad F| with the gradient taken in
 * (k1, k2) (the same for every way of writing F, in units of curvature).
 * A point where grad F = 0 and F != 0 gives |F| over a curvature scale:
 * sqrt(|F|) for the quadratic forms, |F| for the linear ones. */
WGDEF double wg_relation_distance(const wg_relation *r, double k1,
                                  double k2);
/* Parse a spec of `wg weingarten --relation`: minimal | cmc[:H] |
 * gauss[:K] | hk:a,b,c | linear[:a,b,c] | ratio[:c] | tube[:c]. Values
 * left out are flagged in *missing (may be NULL; then all are required).
 * snet and emergent are recognised and rejected with WG_ERR_UNSUPPORTED
 * (an S-net is not an F(H, K): wg_snet_design; the emergent relation is
 * found by wg_emergent_design). Errors: WG_ERR_PARSE (unknown name, bad number,
 * wrong count; err->what says which), the errors of wg_relation_check. */
WGDEF wg_status wg_relation_parse(const char *spec, wg_relation *out,
                                  int *missing, wg_error *err);
/* The relation as a spec with every value filled in ("cmc:0.5", ...;
 * "callback" for a callback), into buf (NUL-terminated, truncated to
 * size). Returns the length it needed. */
WGDEF int wg_relation_format(const wg_relation *r, char *buf, size_t size);
/* Fill the coefficients flagged in missing from n curvature pairs (the
 * best fit: cmc the mean H, gauss the mean K, linear the total
 * least-squares line, ratio the least-squares line through 0 in the
 * direction of the largest spread, tube the mean of whichever of k1, k2
 * varies less; hk needs all values). Errors: WG_ERR_INVALID_ARG (hk with
 * a missing value, n < 2), WG_ERR_SINGULAR (the pairs do not determine
 * the value), and wg_relation_check's. */
WGDEF wg_status wg_relation_fill(wg_relation *r, int missing,
                                 const double *k1, const double *k2, int n,
                                 wg_error *err);

/* ---- measurement ---------------------------------------------------------
 * How Weingarten a set of curvature pairs is (k1 >= k2 each): the best
 * fitting smooth curve is a cubic w = p(s) in the principal axes (s, w) of
 * the pairs (s along the direction of largest spread), by least squares;
 * width W = rms orthogonal distance of the pairs from it (to first order,
 * |w - p(s)| / sqrt(1 + p'(s)^2)); spread S = the standard deviation of
 * the arc length along the curve; rho = W / S (0 on a curve; about 1 for
 * a round blob; infinite when S = 0). */
#define WG_MEASURE_CURVE_POINTS 9

typedef struct wg_weingarten_measure {
  int vertices_used;
  double rho, width, width_p90, spread;
  double linear[3];   /* a, b, c of the total least-squares line
                         a k1 + b k2 = c, a^2 + b^2 = 1, a >= 0 */
  double linear_width; /* rms distance of the pairs from that line */
  double curve[2 * WG_MEASURE_CURVE_POINTS]; /* (k1, k2) points of the
                         fitted curve, from the 5th to the 95th percentile
                         of s */
  double k_median;    /* median of sqrt((k1^2 + k2^2) / 2) */
  double residual;    /* with a relation: median wg_relation_distance over
                         k_median (unit-free); else 0 */
  double residual_p90; /* its 90th percentile, over k_median */
} wg_weingarten_measure;

/* Measure n pairs. rel may be NULL. Errors: WG_ERR_INVALID_ARG (NULL
 * arrays or out, n < 3), WG_ERR_NONFINITE, WG_ERR_NOMEM (scratch of 3n
 * doubles with the default allocator). */
WGDEF wg_status wg_weingarten_measure_pairs(const double *k1,
                                            const double *k2, int n,
                                            const wg_relation *rel,
                                            wg_weingarten_measure *out,
                                            wg_error *err);
/* Measure a mesh with the curvature estimator o (NULL: the default, 2
 * rings, degree 3) over the vertices at least `min_rings` face rings from
 * the boundary (0 -> 2; every vertex of a closed mesh). Errors: as above,
 * WG_ERR_EMPTY when fewer than 3 vertices are that far inside, and the
 * curvature section's. */
WGDEF wg_status wg_weingarten_measure_mesh(const wg_mesh *m,
                                           const wg_curvature_options *o,
                                           int min_rings,
                                           const wg_relation *rel,
                                           wg_weingarten_measure *out,
                                           wg_error *err);
/* Face-ring distance of every vertex from the boundary into dist
 * (num_vertices ints: 0 on the boundary, 1 on the faces touching it, ...;
 * INT_MAX on a closed component; -1 for an isolated vertex). Errors:
 * WG_ERR_INVALID_ARG, WG_ERR_NOMEM. */
WGDEF wg_status wg_mesh_boundary_distance(const wg_mesh *m, int *dist,
                                          wg_error *err);

/* ---- layout-free design --------------------------------------------------
 * Unknowns: one offset t_v per free vertex along its normal n_v, x_v = p_v
 * + t_v n_v, where p and n are the positions and unit normals at the start
 * of a round (a relation constrains the shape, not the parametrisation,
 * and normal offsets keep the normal equations three times smaller than
 * free points; each round starts again from the moved mesh). Residual
 * blocks (all dimensionless, lengths over the mean edge length l):
 *   relation, one per vertex not on the boundary whose fit is well posed:
 *     w_F * F(H_v, K_v) / F_scale, H and K of the jet fitted to the
 *     vertex's rings (Cazals & Pouget 2005, as the curvature section: the
 *     graph through x_v over the tangent frame of n_v) - its Jacobian in
 *     closed form, the derivatives of the least-squares fit with respect
 *     to the sample heights and tangent coordinates (Golub & Pereyra 1973
 *     give the derivative of a pseudo-inverse); F_scale = kappa or
 *     kappa^2 for F of degree 1 or 2 in curvature, kappa the median of
 *     sqrt((k1^2 + k2^2) / 2) over the input;
 *   fairness, compulsory, for each polyline a-v-b of the mesh (as the
 *     isometry section): w * (x_a - 2 x_v + x_b) / l, the weight divided
 *     by fairness_decay after each round;
 *   closeness: w_c * n_in . (x_v - q_v) / (D / 50) to the input's
 *     tangent plane at q_v (the input point), or w_c * (x_v - P(x_v)) /
 *     (D / 50) to a caller's projection P (finite differences); D the
 *     bounding-box diagonal, so that the weight means the same at every
 *     resolution (it equals w_c / l at 50 edges across);
 *   soft handles: w_h * (x_v - target) / l; fixed handles are moved to
 *     their targets first and held. */

typedef struct wg_design_options {
  int rings;             /* the design estimator's rings 1..3; 0 -> 2
                            (1 when degree is 2) */
  int degree;            /* its degree 2 or 3; 0 -> 3 (2 when rings is
                            1). Vertices whose cubic is ill-posed drop to
                            degree 2, then are left out */
  double relation_weight; /* w_F; 0 -> 1 */
  double fairness;       /* 0 -> 0.1; must not be negative (fairness is
                            never off: an optimiser pushes the curvature
                            into the estimator's blind spots) */
  int rounds;            /* LM solves, each from the moved mesh; 0 -> 4 */
  double fairness_decay; /* 0 -> 4; >= 1 */
  double closeness;      /* w_c; 0 -> 0.01, negative -> none */
  double boundary_closeness; /* closeness weight at the free vertices
                            that carry no relation residual (the
                            boundary, where one-sided fits leave the
                            normal offset to closeness and fairness
                            alone, so that it would absorb the
                            estimator's error); 0 -> 1, negative -> the
                            same as closeness */
  wg_bend_project_fn project; /* NULL: the input's tangent planes */
  void *project_user;
  int fixed_rings;       /* vertices fewer than this many face rings from
                            the boundary are held (1: the boundary
                            itself); 0 -> none */
  double cross_weight;    /* weight of a second relation residual per
                            vertex by the other estimator (the 2-ring
                            cubic where the design estimator is the
                            1-ring quadric and vice versa), relative to
                            w_F; 0 -> 0.75, negative -> none */
  double smoothness;     /* weight of the displacement's second
                            differences along the polylines (from the
                            input), never relaxed; 0 -> none */
  int finite_differences; /* 1: the relation blocks by finite differences
                            (the reference the closed form is tested
                            against); 0 -> closed form */
  wg_lm_options lm;      /* per round; zero: defaults, max_iterations 0 ->
                            50 per round; lm.allocator unused */
  wg_allocator allocator;
} wg_design_options;

typedef struct wg_design_report {
  int rounds, iterations;
  int relation_vertices;  /* vertices with a relation residual */
  int free_vertices;
  double initial_cost, cost;
  wg_lm_stop stop;        /* of the last round */
  int converged;          /* the last round stopped on a convergence test */
  double seconds;
  double kappa;           /* the curvature scale */
  double length_scale;    /* l */
  double residual_before, residual_after; /* median |F| distance over
                            median |k| by the design estimator */
  double deviation_max, deviation_rms; /* distance moved, over the
                            bounding-box diagonal */
  wg_lm_report lm;        /* the last round's */
} wg_design_report;

/* The design problem, built once; its positions start at the mesh's. */
typedef struct wg_design wg_design;
/* Errors: WG_ERR_INVALID_ARG (NULL mesh or out, bad options), the
 * relation's (wg_relation_check), WG_ERR_INDEX_RANGE (a handle's vertex;
 * err->index = handle), WG_ERR_NONFINITE, WG_ERR_EMPTY (no vertex can
 * carry a relation residual), WG_ERR_SINGULAR (zero edge lengths),
 * WG_ERR_NOMEM and the lm section's. */
WGDEF wg_status wg_design_create(const wg_mesh *m, const wg_relation *rel,
                                 const wg_handle *handles, int num_handles,
                                 const wg_design_options *o, wg_design **out,
                                 wg_error *err);
WGDEF void wg_design_free(wg_design *d);
/* All rounds from the current positions. */
WGDEF wg_status wg_design_solve(wg_design *d, wg_design_report *report,
                                wg_error *err);
/* Current positions (3 per vertex), valid until the next call on d. */
WGDEF const double *wg_design_positions(const wg_design *d);
/* The current round's problem: variables are the normal offsets t (one
 * per vertex, 0 at the round's start; fixed vertices flagged), e.g. for
 * wg_lm_check_jacobian. */
WGDEF const wg_lm_problem *wg_design_problem(const wg_design *d);
/* Design estimator's H and K at vertex v for offsets t of the current
 * round (num_vertices values); 0 when v carries no relation residual. */
WGDEF int wg_design_vertex_curvature(const wg_design *d, const double *t,
                                     int v, double *H, double *K);
/* One call: create, solve, copy the positions into out (3 per vertex). */
WGDEF wg_status wg_weingarten_design(const wg_mesh *m, const wg_relation *rel,
                                     const wg_handle *handles,
                                     int num_handles,
                                     const wg_design_options *o, double *out,
                                     wg_design_report *report, wg_error *err);
/* ---- S-nets (Pellis, Kilian, Wang, Jiang, Müller, Pottmann 2020,
 * "Principal symmetric meshes", ACM TOG 39(4) 127) -------------------------
 * On a quad mesh whose net runs symmetric to the principal directions,
 * every interior valence-4 vertex and its four neighbours lie on a sphere
 * S_v: a |x|^2 + b . x + e = 0 with |b|^2 - 4 a e = 1 (so a plane is the
 * regular case a = 0, and the left side is the signed distance to first
 * order). The sphere touches the surface with curvature 2a = the normal
 * curvature along both net directions, k1 cos^2 phi + k2 sin^2 phi (2 phi
 * the angle between the net curves), so holding 2a and the angle constant
 * over the mesh gives the linear Weingarten relation a k1 + b k2 = c with
 * a, b >= 0: CMC (phi = 45 deg), minimal (2a = 0, planes) and the
 * constant-angle A-nets are special cases.
 * Unknowns: the points, per sphere vertex (b, e), the common curvature 2a
 * and the common cos(angle) (each fixed when prescribed). Residuals per
 * sphere vertex (points scaled to the mean edge about their centroid,
 * so all are unit-free): the five incidences, the normalisation, and
 * cos(angle between x_n2 - x_n0 and x_n3 - x_n1) - cos(common angle).
 * The spheres start as the tangent spheres of the common curvature at
 * each vertex (normal from the mesh), not as fits to the noisy points. */
typedef struct wg_snet_options {
  int fix_curvature;  /* 1: the spheres' curvature 1/r is `curvature`
                         (signed: positive where the centres lie behind
                         the surface, against its normal; 0 = planes) */
  double curvature;
  int fix_angle;      /* 1: the net angle is angle_deg (0 < angle < 180) */
  double angle_deg;
  int free_boundary;  /* 0 (default): the boundary vertices are held */
  double closeness;   /* weight of w (x - x_in) / l on every free point;
                         0 -> 1e-6 (a tie-break only), negative -> none */
  wg_lm_options lm;   /* zero: the LM's defaults but max_iterations 0 ->
                         100, initial_lambda 0 -> 1e-8 and cost_tol 0 ->
                         1e-3 (docs/weingarten.md); lm.allocator unused */
  wg_allocator allocator;
} wg_snet_options;

typedef struct wg_snet_report {
  int spheres;             /* vertices carrying a sphere */
  int iterations;
  int converged;
  wg_lm_stop stop;
  double seconds;
  double curvature;        /* the common 1/r (signed; 0: planes) */
  double angle_deg;        /* the common net angle */
  double incidence_max;    /* max |a |x|^2 + b.x + e| over the stars'
                              points, over the mean edge (the distance to
                              first order) */
  double radius_variation; /* max relative spread of the spheres' radii
                              sqrt(|b|^2 - 4ae) / (2|a|) (0 for planes) */
  double angle_spread_deg; /* max - min of the net angle over the spheres */
  double deviation_max;    /* distance moved over the mean edge */
} wg_snet_report;

/* Design an S-net of constant sphere radius and net angle from m (a quad
 * mesh whose net is about symmetric to the principal directions); out: 3
 * per vertex. Errors: WG_ERR_INVALID_ARG (NULL, bad options), WG_ERR_EMPTY
 * (no interior valence-4 vertex), WG_ERR_SINGULAR (zero edges),
 * WG_ERR_NONFINITE, WG_ERR_NOMEM, the lm section's. */
WGDEF wg_status wg_snet_design(const wg_mesh *m, const wg_snet_options *o,
                               double *out, wg_snet_report *report,
                               wg_error *err);
/* One star's residuals, as the solver evaluates them: x21 = the star's
 * five points (v, then its ordered ring n0..n3; scaled, 3 each), its
 * sphere's b (3) and e, the common curvature 2a and cos(angle); r7 = the
 * five incidences, |b|^2 - 4ae - 1, cos(angle(x_n2 - x_n0, x_n3 - x_n1))
 * - cos(angle); jac (NULL or 7 x 21 row-major) the closed-form Jacobian.
 * For checks and hosts that build their own problem. Returns 0, or 1
 * where the net's diagonals have length 0. */
WGDEF int wg_snet_star_residuals(const double *x21, double *r7, double *jac);
/* ---- emergent relation -----------------------------------------------------
 * Beyond a prescribed F: a freeform mesh in, a nearby mesh out whose
 * curvature pairs lie close to one curve, and that curve. The curve lives
 * in the plane (H, D^2 / q), D = (k1 - k2) / 2 and q the median |k|: one
 * point per unordered pair, and D^2 = H^2 - K, so a curve there is a
 * smooth F(H, K) with a single branch (a product of both labellings, as
 * the linear preset, has a mirror branch that the optimiser used). It is
 * a uniform cubic B-spline w = B(s) over the principal axes (s, w) of the
 * points (PCA, s along the largest spread), fitted by penalised least
 * squares (second differences of the control values; Eilers & Marx 1996,
 * P-splines); the relation is g = w - B(s). The surface and the curve
 * are fitted in alternation: the curve to the pairs, the mesh to the curve
 * by the layout-free design (closeness to the input, fairness, and the
 * displacement's smoothness against panel-scale roughness), the curve
 * again. The closeness weight is searched (x4 / 4 steps) so that the
 * largest move stays within max_deviation of the bounding-box diagonal;
 * the spread along the curve is kept by construction (the residual is the
 * distance across the curve, not along it). */
#define WG_EMERGENT_MAX_CONTROL 16

typedef struct wg_emergent_options {
  double max_deviation;  /* fraction of the bounding-box diagonal; 0 -> 0.01 */
  int control_points;    /* 4..16; 0 -> 10 */
  int alternations;      /* curve-mesh alternations; 0 -> 3 */
  wg_design_options design; /* the design's options (zero: its defaults,
                            but smoothness 0 -> 10 and closeness 0 -> the
                            search's start, 0.01) */
} wg_emergent_options;

typedef struct wg_emergent_report {
  int designs, iterations;
  double seconds;
  double closeness;      /* the weight the search settled on */
  double deviation_max, deviation_rms; /* over the diagonal */
  double rho_before, rho_after;        /* by the 2-ring cubic */
  double spread_before, spread_after;
  int control_points;
  double curve[2 * WG_EMERGENT_MAX_CONTROL]; /* the fitted curve sampled at
                            its control points' abscissae, as (k1, k2)
                            (k1 >= k2) */
  wg_relation relation;  /* the last curve as a callback relation; valid
                            while the report lives (it points into it) */
  double frame[6];       /* mean (2), e_s (2), e_w (2) of the curve, in
                            the (H, D^2 / qscale) plane */
  double s0, s1;         /* the spline's range in s */
  double qscale;         /* the curve lives in the plane (H, D^2 / qscale),
                            D = (k1 - k2) / 2: one point per unordered
                            pair, smooth in H and K (D^2 = H^2 - K) */
  double control[WG_EMERGENT_MAX_CONTROL]; /* its control values */
} wg_emergent_report;

/* Emergent design of m into out (3 per vertex). The report's relation
 * evaluates the found curve (wg_relation_eval / _distance) while the
 * report exists. Errors: WG_ERR_INVALID_ARG (NULL, options out of range),
 * the design's and the measurement's. */
WGDEF wg_status wg_emergent_design(const wg_mesh *m,
                                   const wg_emergent_options *o, double *out,
                                   wg_emergent_report *report, wg_error *err);
/* WG-SECTION weingarten declarations END */

/* ==========================================================================
 * 9. picture: RGBA images, a mesh rasteriser, plots, a PNG encoder
 * ========================================================================== */

/* WG-SECTION picture declarations BEGIN */

/* An 8-bit RGBA image, row 0 at the top: pixel (x, y) is
 * pixels[4 * ((size_t)y * width + x) + 0..3]. Remembers its allocator. */
typedef struct wg_image {
  int width, height;
  unsigned char *pixels;
  wg_allocator allocator;
} wg_image;

/* Largest width or height accepted (a 32768 x 32768 image is 4 GiB). */
#define WG_IMAGE_MAX_SIDE 32768

/* A width x height image filled with opaque white. Errors:
 * WG_ERR_INVALID_ARG (out NULL, a side < 1 or > WG_IMAGE_MAX_SIDE, a partial
 * allocator), WG_ERR_NOMEM. */
WGDEF wg_status wg_image_create(int width, int height,
                                const wg_allocator *allocator,
                                wg_image **out, wg_error *err);
WGDEF void wg_image_free(wg_image *img);
/* Every pixel set to rgba. */
WGDEF void wg_image_fill(wg_image *img, const unsigned char rgba[4]);

/* ---- text and drawing ----------------------------------------------------
 * Coordinates: pixel (x, y) covers the square [x, x + 1) x [y, y + 1), so its
 * centre is (x + 0.5, y + 0.5); y grows downwards. Colours are RGBA; a
 * colour is blended over the existing pixels by its alpha (255: replaced).
 * Everything is clipped at the image edges; a NULL image, colour or text
 * draws nothing. The pixels drawn are the same on every platform (integer
 * blending, rounding by floor(x + 0.5)). */

/* The built-in 5 x 7 pixel font in a 6 x 9 cell (WG_FONT_CELL_W x
 * WG_FONT_CELL_H), printable ASCII 32..126; any other byte draws as '?'.
 * A glyph's capitals fill rows 0..6 of its cell, lowercase letters rows
 * 2..6, descenders (g j p q y , _) reach rows 7..8. */
#define WG_FONT_CELL_W 6
#define WG_FONT_CELL_H 9

/* text drawn with its first cell's top-left corner at (x, y); every font
 * pixel becomes a scale x scale square (scale < 1 counts as 1). '\n' starts
 * a new line (9 * scale pixels lower, back at x). */
WGDEF void wg_image_draw_text(wg_image *img, int x, int y, int scale,
                              const unsigned char rgba[4], const char *text);
/* Width in pixels of text's longest line at scale (6 * scale per byte);
 * 0 for NULL or "". */
WGDEF int wg_image_text_width(const char *text, int scale);

/* An anti-aliased line from (x0, y0) to (x1, y1), width pixels wide with
 * round caps: each pixel is blended by the share of it the line covers
 * (distance of its centre to the segment, a one-pixel ramp). A zero-length
 * line is a disc. Non-finite coordinates or width <= 0 draw nothing. */
WGDEF void wg_image_draw_line(wg_image *img, double x0, double y0, double x1,
                              double y1, double width,
                              const unsigned char rgba[4]);
/* The pixels x..x+w-1, y..y+h-1 blended with rgba (w or h <= 0: none). */
WGDEF void wg_image_fill_rect(wg_image *img, int x, int y, int w, int h,
                              const unsigned char rgba[4]);

/* ---- plots -----------------------------------------------------------------
 * A plot fills the whole image (white background first): a framed plot
 * area with light grid lines, outward ticks at nice values (1, 2 or 5 times
 * a power of ten, Heckbert's "Nice numbers for graph labels", Graphics Gems,
 * 1990), tick labels printed compactly ("0.25", "1e-6"), the title above,
 * the axis labels below and (turned a quarter) left of the plot area.
 * An axis's ends lie on the centre lines of the frame: with the plot area
 * [x0, x1) x [y0, y1) inside a frame lw = scale pixels wide, x = x_min is at
 * pixel coordinate x0 - lw/2 and x_max at x1 + lw/2 (y likewise, y_min at
 * the bottom); a histogram's bars sit on the bottom frame, the tallest
 * reaching row y0.
 * Colours: the bars and series from the Okabe-Ito palette; the marker line
 * solid vermillion (213, 94, 0); the tolerance line dashed black.
 * The _svg functions write the same plot as a standalone SVG document of
 * width x height user units (one unit = one pixel): the same layout,
 * ticks, colours, markers and legend, as rect, line, circle and text
 * elements (coordinates to 1/100 unit with '.' whatever the locale; text
 * in font-family monospace, font-size 9 x scale, pinned to where the
 * bitmap text would be, XML-escaped, bytes outside 32..126 as '?' as the
 * bitmap font draws them). Tick labels use '.' in every locale. */

/* Options of wg_plot_histogram and wg_plot_lines; all zero = the defaults. */
typedef struct wg_plot_options {
  const char *title, *x_label, *y_label; /* NULL: none */
  /* Logarithmic axes (base 10); a value <= 0 on such an axis is an error.
   * A logarithmic histogram x axis has logarithmic bins. */
  int log_x, log_y;
  /* An axis range; both ends 0 (the default): from the data, widened to nice
   * ticks. Histograms: x from [min(0, smallest), largest value] (logarithmic:
   * [smallest, largest]), y from 0 (logarithmic: 0.5) to the largest count
   * exactly, so the tallest bar reaches the top. Values outside a given x
   * range are not counted (their number is written in the plot's corner). */
  double x_min, x_max, y_min, y_max;
  int bins; /* histograms: number of bars; 0 = 20 (1..1000) */
  /* Histograms: a solid vertical line at x = marker, labelled marker_label
   * (NULL: "median"), when has_marker is set and the marker is finite and
   * inside the x range. */
  double marker;
  int has_marker;
  const char *marker_label;
  /* A dashed line labelled "tol" at the tolerance, when has_tolerance is set
   * and it is finite and inside the range: vertical (x = tolerance) in a
   * histogram, horizontal (y = tolerance) in a line plot. */
  double tolerance;
  int has_tolerance;
  int scale; /* text scale 1..16; 0: 1, or 2 for images wider than 1200 px */
  unsigned char bar_rgba[4]; /* histograms: bar colour; all 0: blue */
} wg_plot_options;

/* Histogram of n values in the whole image img: bars of counts in equal
 * bins of the x range (value == x_max in the last bin). Errors:
 * WG_ERR_INVALID_ARG (img or values NULL, n < 0, image smaller than
 * 120 x 80 or too small for the text scale, bins < 0 or > 1000, scale < 0
 * or > 16, an x range with x_min >= x_max, a value <= 0 on a logarithmic
 * axis: err->index = its index), WG_ERR_EMPTY (n == 0), WG_ERR_NONFINITE
 * (a NaN or infinite value: err->index = its index, or a non-finite range).
 * On an error the image is untouched. */
WGDEF wg_status wg_plot_histogram(wg_image *img, const double *values, int n,
                                  const wg_plot_options *o, wg_error *err);

/* One polyline of a line plot: points (x[i], y[i]), i < n; x NULL: x[i] = i
 * (iterations). label NULL or "": not in the legend. rgba all 0: the i-th
 * palette colour (blue, vermillion, bluish green, reddish purple, orange,
 * sky blue, black, then round again). */
typedef struct wg_plot_series {
  const double *x, *y;
  int n;
  const char *label;
  unsigned char rgba[4];
} wg_plot_series;

/* Line plot of num_series series: each a polyline with a disc at every
 * point, clipped to the plot area; a legend (in the corner of the plot area
 * with the fewest points) of the labelled series. Errors as
 * wg_plot_histogram's: WG_ERR_INVALID_ARG (img or series NULL, num_series <
 * 0, a series with n < 0 or y NULL, a bad range, scale or bins, tiny image, a
 * value <= 0 on a logarithmic axis), WG_ERR_EMPTY (no point in any series),
 * WG_ERR_NONFINITE (a NaN or infinite coordinate); for a bad point
 * err->index is its index in its series (err->what names the series). */
WGDEF wg_status wg_plot_lines(wg_image *img, const wg_plot_series *series,
                              int num_series, const wg_plot_options *o,
                              wg_error *err);

/* The same plots as standalone SVG documents of width x height user units
 * (pixels) into buf, as wg_mesh_write_obj_memory: at most capacity - 1
 * bytes and a NUL, *length the full length (NUL excluded); buf NULL: only
 * measure (WG_OK). Errors as wg_plot_histogram's and wg_plot_lines's
 * (width x height in place of the image's size; buf and *length untouched
 * then), and WG_ERR_OVERFLOW for a buf too small (it holds the truncated
 * text). */
WGDEF wg_status wg_plot_histogram_svg(int width, int height,
                                      const double *values, int n,
                                      const wg_plot_options *o, char *buf,
                                      size_t capacity, size_t *length,
                                      wg_error *err);
WGDEF wg_status wg_plot_lines_svg(int width, int height,
                                  const wg_plot_series *series, int num_series,
                                  const wg_plot_options *o, char *buf,
                                  size_t capacity, size_t *length,
                                  wg_error *err);
/* ---- palette and colour maps ---------------------------------------------- */

/* Colour of label `index` (a mold, a cluster): the first 64 colours are a
 * farthest-point sampling of CIELAB (lightness 38..88), any two of the first
 * 60 at least 22 CIE76 units apart, so 60 molds stay distinguishable side by
 * side; later indices repeat them. A negative index gives grey 200. */
WGDEF void wg_palette_color(int index, unsigned char rgb[3]);

typedef enum wg_colormap {
  WG_COLORMAP_DEFAULT = 0, /* diverging when the range spans 0, else
                              sequential */
  WG_COLORMAP_SEQUENTIAL,  /* dark violet - blue - green - yellow (viridis-
                              like, van der Walt and Smith 2015) */
  WG_COLORMAP_DIVERGING,   /* blue - light grey - red (Moreland 2009),
                              grey at the middle of the range */
  WG_COLORMAP_COUNT
} wg_colormap;

/* Colour of t in [0, 1] (clamped; NaN gives black) on a map (DEFAULT:
 * sequential). */
WGDEF void wg_colormap_color(wg_colormap map, double t, unsigned char rgb[3]);

/* ---- mesh rendering ------------------------------------------------------- */

typedef enum wg_projection {
  WG_PROJECTION_DEFAULT = 0, /* orthographic */
  WG_PROJECTION_ORTHOGRAPHIC,
  WG_PROJECTION_PERSPECTIVE,
  WG_PROJECTION_COUNT
} wg_projection;

typedef enum wg_shading {
  WG_SHADING_DEFAULT = 0, /* smooth */
  WG_SHADING_SMOOTH,      /* Lambert with normals interpolated from the
                             vertices' (area-weighted face normals), so
                             creases show only where the mesh is unwelded */
  WG_SHADING_FLAT,        /* Lambert with each face's own normal */
  WG_SHADING_NONE,        /* the colours as given, unlit */
  WG_SHADING_COUNT
} wg_shading;

typedef enum wg_outline {
  WG_OUTLINE_DEFAULT = 0, /* none */
  WG_OUTLINE_NONE,
  WG_OUTLINE_FACES,       /* every face's boundary (panels: a face each) */
  WG_OUTLINE_LABELS,      /* where face_labels change (needs face_labels) */
  WG_OUTLINE_COUNT
} wg_outline;

/* The camera. z is up. The view direction comes from azimuth (degrees,
 * counter-clockwise from +x, seen from above) and elevation (degrees above
 * the xy plane, 90 = straight down); the camera looks at the centre of the
 * mesh's bounding box from where its bounding sphere fills the field of
 * view, and at zoom 1 the mesh's projected bounding box fills 90 % of the
 * picture (less the legend) in its tighter direction, centred. */
typedef struct wg_view {
  int set;              /* 0: the default view (azimuth -60, elevation 35) */
  double azimuth_deg, elevation_deg;
  double zoom;          /* 0: 1; > 1 closer */
  wg_projection projection;
  double fov_deg;       /* perspective's vertical field of view: 0 = 30,
                           else 1 to 120 */
} wg_view;

/* Options of wg_render_mesh; zero = defaults. The face colour comes from
 * the first of face_rgb, face_labels, vertex_scalar, face_scalar given, else
 * base_rgb. */
typedef struct wg_render_options {
  wg_view view;
  wg_shading shading;
  int supersample;                /* samples per pixel side (box filter):
                                     0 = 2, else 1 to 4 */
  unsigned char background[4];    /* all 0: opaque white */
  unsigned char base_rgb[3];      /* all 0: grey 200 */
  const unsigned char *face_rgb;  /* 3 per face */
  const int *face_labels;         /* per face: wg_palette_color(label) */
  const double *vertex_scalar;    /* per vertex, interpolated over faces */
  const double *face_scalar;      /* per face */
  double scalar_min, scalar_max;  /* both 0: the 1st and 99th percentiles
                                     of the scalar (symmetric about 0 on a
                                     diverging map) */
  wg_colormap colormap;
  const char *legend_label;       /* title of the legend (NULL: none) */
  int no_legend;                  /* 1: no colour bar for a scalar */
  /* Isolines of up to two per-vertex scalars (k1 and k2 together show
   * whether a surface is Weingarten: PAPER.md Fig. 3 a): lines where
   * floor(s / spacing) changes, dark red for [0], dark blue for [1]. */
  const double *isoline_scalar[2];
  double isoline_spacing[2];      /* 0: a twelfth of the scalar's 1-99 %
                                     range */
  int zebra;                      /* 1: zebra stripes replace the colours */
  int zebra_stripes;              /* stripes per field of view of
                                     reflected angle (the stripe cylinder's
                                     period is fov / stripes): 0 = 10 */
  wg_outline outline;
} wg_render_options;

/* Draw mesh m into img (its whole area; the background first), with a
 * z-buffer, the faces fanned into triangles. Zebra stripes: the reflection
 * of the view ray off the surface meets a light box of parallel stripes
 * behind the camera (the studio set-up for car bodies), so stripes run
 * straight and evenly spaced over a plane and break wherever the normal
 * jumps (a kink between panels). Errors: WG_ERR_INVALID_ARG (NULL, options
 * out of range, an enum out of range, OUTLINE_LABELS without labels),
 * WG_ERR_EMPTY (no faces), WG_ERR_NONFINITE (a position or scalar: index =
 * its vertex or face), WG_ERR_NOMEM. img keeps its pixels on error. */
WGDEF wg_status wg_render_mesh(const wg_mesh *m, const wg_render_options *o,
                               wg_image *img, wg_error *err);
/* ---- checksums, zlib, PNG ------------------------------------------------
 * A PNG encoder with its own deflate compressor (RFC 1950 zlib, RFC 1951
 * deflate, PNG: W3C 2003 / ISO/IEC 15948). */

/* CRC-32 of ISO 3309 / ITU-T V.42 (the one of PNG, zip and gzip:
 * reflected polynomial 0xEDB88320). Start with crc = 0 and pass the
 * previous result to continue: wg_crc32(wg_crc32(0, a, na), b, nb) is the
 * CRC of a followed by b. data may be NULL when n is 0. */
WGDEF uint32_t wg_crc32(uint32_t crc, const unsigned char *data, size_t n);
/* Adler-32 (RFC 1950 section 8.2). Start with adler = 1; continues like
 * wg_crc32. */
WGDEF uint32_t wg_adler32(uint32_t adler, const unsigned char *data,
                          size_t n);

/* A zlib stream (RFC 1950: header, deflate data, Adler-32) of data[0..n)
 * into *out (allocated with a; *out_size bytes), to be freed with a's free
 * (a NULL or all-zero allocator: the default one, freed with WG_FREE).
 * level as wg_png_options.level: 0 the default (6), 1..9, -1 stored
 * blocks. data may be NULL when n is 0. Errors: WG_ERR_INVALID_ARG (NULL
 * out/out_size, data NULL with n > 0, level outside -1..9, a partial
 * allocator), WG_ERR_OVERFLOW, WG_ERR_NOMEM. */
WGDEF wg_status wg_zlib_compress(const unsigned char *data, size_t n,
                                 int level, const wg_allocator *a,
                                 unsigned char **out, size_t *out_size,
                                 wg_error *err);

typedef struct wg_png_options {
  int level;      /* 0: default (6); 1..9 effort as zlib's levels (longer
                     hash chains, lazy matching from 4); -1: stored blocks
                     (no compression) */
  int keep_alpha; /* 0: no alpha channel when every alpha is 255 (colour
                     type 2 RGB, or 0 grey), else RGBA (6, or 4 grey +
                     alpha); 1: always RGBA (colour type 6) */
  int keep_rgb;   /* 0: grey colour types (0, 4: a third of the bytes) when
                     R = G = B in every pixel, as in an uncoloured render;
                     1: always RGB or RGBA (2, 6) */
} wg_png_options;

/* PNG of img (8 bits per channel, colour type per wg_png_options: the
 * pixels exactly in the fewest channels by default, no interlace, rows
 * filtered adaptively,
 * one IDAT chunk per MiB of compressed data) into a buffer allocated with
 * img's allocator (*png, *size); free it with wg_png_free. o may be NULL
 * (the defaults). Errors: WG_ERR_INVALID_ARG (NULL arguments, level
 * outside -1..9, an image with a side < 1 or > WG_IMAGE_MAX_SIDE or NULL
 * pixels), WG_ERR_OVERFLOW, WG_ERR_NOMEM. */
WGDEF wg_status wg_image_encode_png(const wg_image *img,
                                    const wg_png_options *o,
                                    unsigned char **png, size_t *size,
                                    wg_error *err);
/* Free a buffer of wg_image_encode_png with the allocator of the image it
 * was encoded from (img NULL: the default allocator). png may be NULL. */
WGDEF void wg_png_free(const wg_image *img, unsigned char *png);

#ifndef WG_NO_STDIO
/* wg_image_encode_png into the file path. Errors as wg_image_encode_png,
 * and WG_ERR_IO (path in err->file, strerror in the message) when the file
 * cannot be opened or written. */
WGDEF wg_status wg_image_write_png(const wg_image *img,
                                   const wg_png_options *o, const char *path,
                                   wg_error *err);
#endif

/* WG-SECTION picture declarations END */

#ifdef __cplusplus
}
#endif

#endif /* WEINGARTEN_H */

/* ==========================================================================
 * IMPLEMENTATION
 * ========================================================================== */
#ifdef WEINGARTEN_IMPLEMENTATION
#ifndef WEINGARTEN_IMPLEMENTATION_DONE
#define WEINGARTEN_IMPLEMENTATION_DONE

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <float.h> /* FLT_EVAL_METHOD for the fast path of wg_parse_double */
#if !defined(WG_NO_SIMD) && (defined(__GNUC__) || defined(__clang__)) && \
    (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h> /* the sparse section's AVX2 / AVX-512 tiles */
#define WG__SP_X86 1
#endif

#if defined(WG_MALLOC) && defined(WG_REALLOC) && defined(WG_FREE)
/* all three given */
#elif !defined(WG_MALLOC) && !defined(WG_REALLOC) && !defined(WG_FREE)
#define WG_MALLOC(sz, u) ((void)(u), malloc(sz))
#define WG_REALLOC(p, sz, u) ((void)(u), realloc(p, sz))
#define WG_FREE(p, u) ((void)(u), free(p))
#else
#error "weingarten.h: define all of WG_MALLOC, WG_REALLOC, WG_FREE or none"
#endif

#ifndef WG_ASSERT
#include <assert.h>
#define WG_ASSERT(x) assert(x)
#endif

/* Private helpers: static, and quiet when a build does not call them. */
#define WG__PRIV static WG__MAYBE_UNUSED

#ifdef __cplusplus
extern "C" {
#endif

/* ==========================================================================
 * 1. core (implementation)
 * ========================================================================== */

WGDEF const char *wg_status_string(wg_status s) {
  static const char *const messages[] = {
#define WG__STATUS_MSG(code, msg) msg,
      WG__STATUS_LIST(WG__STATUS_MSG)
#undef WG__STATUS_MSG
  };
  if ((int)s < 0 || (int)s >= (int)WG_STATUS_COUNT) return "unknown status";
  return messages[s];
}

/* Fill *e (if not NULL) and return s, so callers can `return wg__fail(...)`.
 * file may be NULL; line 0 means none; index -1 means none. */
WG__PRIV wg_status wg__fail(wg_error *e, wg_status s, const char *file,
                          long line, long index, const char *fmt, ...) {
  if (e) {
    va_list ap;
    e->status = s;
    e->line = line;
    e->index = index;
    e->file[0] = '\0';
    if (file) {
      size_t n = strlen(file);
      if (n >= sizeof e->file) n = sizeof e->file - 1;
      memcpy(e->file, file, n);
      e->file[n] = '\0';
    }
    va_start(ap, fmt);
    vsnprintf(e->what, sizeof e->what, fmt, ap);
    va_end(ap);
  }
  return s;
}

/* The one message of a partly given allocator (alloc, realloc and free
 * come together or not at all); who names the operation, file the input
 * (NULL: none). */
WG__PRIV wg_status wg__fail_allocator(wg_error *err, const char *file,
                                      const char *who) {
  return wg__fail(err, WG_ERR_INVALID_ARG, file, 0, -1,
                  "%s: the allocator is partial: give alloc, realloc and "
                  "free, or none", who);
}

/* Clear *e to "ok". */
WG__PRIV void wg__clear_error(wg_error *e) {
  if (!e) return;
  e->status = WG_OK;
  e->what[0] = '\0';
  e->file[0] = '\0';
  e->line = 0;
  e->index = -1;
}

/* ---- allocation ---------------------------------------------------------- */

WG__PRIV void *wg__default_alloc(size_t size, void *user) {
  (void)user;
  return WG_MALLOC(size, user);
}
WG__PRIV void *wg__default_realloc(void *p, size_t size, void *user) {
  (void)user;
  return WG_REALLOC(p, size, user);
}
WG__PRIV void wg__default_free(void *p, void *user) {
  (void)user;
  WG_FREE(p, user);
}

/* Resolve a user allocator: all-zero (or NULL) means the default. A partly
 * filled allocator is an invalid argument (returns 0). */
WG__PRIV int wg__resolve_allocator(const wg_allocator *in, wg_allocator *out) {
  if (!in || (!in->alloc && !in->realloc && !in->free)) {
    out->alloc = wg__default_alloc;
    out->realloc = wg__default_realloc;
    out->free = wg__default_free;
    out->user = in ? in->user : NULL;
    return 1;
  }
  if (!in->alloc || !in->realloc || !in->free) return 0;
  *out = *in;
  return 1;
}

/* a*b without overflow; returns 0 when it would overflow. */
WG__PRIV int wg__mul_size(size_t a, size_t b, size_t *out) {
  if (a != 0 && b > (size_t)-1 / a) return 0;
  *out = a * b;
  return 1;
}
WG__PRIV int wg__add_size(size_t a, size_t b, size_t *out) {
  if (b > (size_t)-1 - a) return 0;
  *out = a + b;
  return 1;
}

/* Allocate count*size bytes (overflow-checked); never returns a pointer for
 * a zero-size request's failure: count 0 allocates 1 byte so NULL always
 * means failure. */
WG__PRIV void *wg__alloc_array(const wg_allocator *a, size_t count, size_t size) {
  size_t bytes;
  if (!wg__mul_size(count, size, &bytes)) return NULL;
  if (bytes == 0) bytes = 1;
  return a->alloc(bytes, a->user);
}
/* Same, zero-filled. */
WG__PRIV void *wg__calloc_array(const wg_allocator *a, size_t count,
                              size_t size) {
  size_t bytes;
  void *p;
  if (!wg__mul_size(count, size, &bytes)) return NULL;
  if (bytes == 0) bytes = 1;
  p = a->alloc(bytes, a->user);
  if (p) memset(p, 0, bytes);
  return p;
}
WG__PRIV void *wg__realloc_array(const wg_allocator *a, void *p, size_t count,
                               size_t size) {
  size_t bytes;
  if (!wg__mul_size(count, size, &bytes)) return NULL;
  if (bytes == 0) bytes = 1;
  return a->realloc(p, bytes, a->user);
}
WG__PRIV void wg__free(const wg_allocator *a, void *p) {
  if (p) a->free(p, a->user);
}

#define WG__ALLOC(a, type, count) \
  ((type *)wg__alloc_array((a), (size_t)(count), sizeof(type)))
#define WG__CALLOC(a, type, count) \
  ((type *)wg__calloc_array((a), (size_t)(count), sizeof(type)))

/* ---- growable array (private) -------------------------------------------- */

typedef struct wg__buf {
  void *data;
  size_t len, cap, elem;
} wg__buf;

WG__PRIV void wg__buf_init(wg__buf *b, size_t elem) {
  b->data = NULL;
  b->len = b->cap = 0;
  b->elem = elem;
}
/* Make room for `extra` more elements; geometric growth. 0 on failure. */
WG__PRIV int wg__buf_reserve(wg__buf *b, const wg_allocator *a, size_t extra) {
  size_t need, cap;
  void *p;
  if (!wg__add_size(b->len, extra, &need)) return 0;
  if (need <= b->cap) return 1;
  cap = b->cap ? b->cap : 16;
  while (cap < need) {
    if (cap > (size_t)-1 / 2) { cap = need; break; }
    cap *= 2;
  }
  p = wg__realloc_array(a, b->data, cap, b->elem);
  if (!p) return 0;
  b->data = p;
  b->cap = cap;
  return 1;
}
/* Append one element copied from `item`. 0 on failure. */
WG__PRIV int wg__buf_push(wg__buf *b, const wg_allocator *a, const void *item) {
  if (!wg__buf_reserve(b, a, 1)) return 0;
  memcpy((char *)b->data + b->len * b->elem, item, b->elem);
  b->len++;
  return 1;
}
WG__PRIV void wg__buf_free(wg__buf *b, const wg_allocator *a) {
  wg__free(a, b->data);
  b->data = NULL;
  b->len = b->cap = 0;
}

/* ---- small vector helpers ------------------------------------------------ */

WG__PRIV double wg__dot3(const double *a, const double *b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
WG__PRIV void wg__sub3(double *out, const double *a, const double *b) {
  out[0] = a[0] - b[0];
  out[1] = a[1] - b[1];
  out[2] = a[2] - b[2];
}
WG__PRIV void wg__cross3(double *out, const double *a, const double *b) {
  double x = a[1] * b[2] - a[2] * b[1];
  double y = a[2] * b[0] - a[0] * b[2];
  double z = a[0] * b[1] - a[1] * b[0];
  out[0] = x;
  out[1] = y;
  out[2] = z;
}
WG__PRIV double wg__norm3(const double *a) { return sqrt(wg__dot3(a, a)); }
/* Normalise in place; returns the old length (0 leaves a unchanged). */
WG__PRIV double wg__normalize3(double *a) {
  double n = wg__norm3(a);
  if (n > 0) {
    a[0] /= n;
    a[1] /= n;
    a[2] /= n;
  }
  return n;
}
WG__PRIV int wg__isfinite(double x) { return x - x == 0.0; }

/* Wall-clock seconds for the solver's reports (monotonic where C11/POSIX
 * offers it; clock() otherwise). */
WG__PRIV double wg__seconds(void) {
#if defined(CLOCK_MONOTONIC) && !defined(_WIN32)
  struct timespec ts;
  if (clock_gettime(CLOCK_MONOTONIC, &ts) == 0)
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
#endif
  return (double)clock() / (double)CLOCKS_PER_SEC;
}

/* ---- PRNG ---------------------------------------------------------------- */

/* splitmix64 (Steele, Lea, Flood 2014) to spread a seed over the state. */
WG__PRIV uint64_t wg__splitmix64(uint64_t *x) {
  uint64_t z = (*x += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

WGDEF void wg_rng_seed(wg_rng *r, uint64_t seed) {
  int i;
  for (i = 0; i < 4; i++) r->s[i] = wg__splitmix64(&seed);
}

WG__PRIV uint64_t wg__rotl64(uint64_t x, int k) {
  return (x << k) | (x >> (64 - k));
}

/* xoshiro256** (Blackman & Vigna, "Scrambled linear pseudorandom number
 * generators", 2018). */
WGDEF uint64_t wg_rng_next(wg_rng *r) {
  uint64_t *s = r->s;
  uint64_t result = wg__rotl64(s[1] * 5, 7) * 9;
  uint64_t t = s[1] << 17;
  s[2] ^= s[0];
  s[3] ^= s[1];
  s[1] ^= s[2];
  s[0] ^= s[3];
  s[2] ^= t;
  s[3] = wg__rotl64(s[3], 45);
  return result;
}

WGDEF double wg_rng_uniform(wg_rng *r) {
  return (double)(wg_rng_next(r) >> 11) * (1.0 / 9007199254740992.0);
}

/* Lemire-style rejection: draw until the value falls in a whole number of
 * copies of [0, n). */
WGDEF uint64_t wg_rng_below(wg_rng *r, uint64_t n) {
  uint64_t limit, x;
  if (n == 0) return 0;
  limit = (uint64_t)-1 - ((uint64_t)-1 % n);
  do {
    x = wg_rng_next(r);
  } while (x >= limit);
  return x % n;
}

WGDEF double wg_rng_normal(wg_rng *r) {
  double u, v, s;
  do {
    u = 2.0 * wg_rng_uniform(r) - 1.0;
    v = 2.0 * wg_rng_uniform(r) - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  return u * sqrt(-2.0 * log(s) / s);
}

WGDEF const char *wg_version_string(void) { return WG_VERSION_STRING; }
WGDEF int wg_version_number(void) {
  return 10000 * WG_VERSION_MAJOR + 100 * WG_VERSION_MINOR + WG_VERSION_PATCH;
}

/* One row per struct (member NULL) followed by one per member. */
typedef struct wg__abi_entry {
  const char *type, *member;
  size_t size, offset;
} wg__abi_entry;

/* WG-ABI-TABLE BEGIN (generated by tools/abi_gen.py; do not edit) */
#define WG__ABI_T(T) {#T, NULL, sizeof(T), 0},
#define WG__ABI_F(T, f) {#T, #f, sizeof(((T *)0)->f), offsetof(T, f)},
static const wg__abi_entry wg__abi_table[] = {
    WG__ABI_T(wg_error)
    WG__ABI_F(wg_error, status) WG__ABI_F(wg_error, what)
    WG__ABI_F(wg_error, file) WG__ABI_F(wg_error, line)
    WG__ABI_F(wg_error, index)
    WG__ABI_T(wg_allocator)
    WG__ABI_F(wg_allocator, alloc) WG__ABI_F(wg_allocator, realloc)
    WG__ABI_F(wg_allocator, free) WG__ABI_F(wg_allocator, user)
    WG__ABI_T(wg_rng)
    WG__ABI_F(wg_rng, s)
    WG__ABI_T(wg_mesh)
    WG__ABI_F(wg_mesh, num_vertices) WG__ABI_F(wg_mesh, num_faces)
    WG__ABI_F(wg_mesh, positions) WG__ABI_F(wg_mesh, face_offsets)
    WG__ABI_F(wg_mesh, face_vertices) WG__ABI_F(wg_mesh, num_halfedges)
    WG__ABI_F(wg_mesh, he_face) WG__ABI_F(wg_mesh, he_next)
    WG__ABI_F(wg_mesh, he_prev) WG__ABI_F(wg_mesh, he_twin)
    WG__ABI_F(wg_mesh, he_edge) WG__ABI_F(wg_mesh, num_edges)
    WG__ABI_F(wg_mesh, edge_halfedge) WG__ABI_F(wg_mesh, vertex_halfedge)
    WG__ABI_F(wg_mesh, num_boundary_loops)
    WG__ABI_F(wg_mesh, num_isolated_vertices)
    WG__ABI_F(wg_mesh, num_skipped_statements)
    WG__ABI_F(wg_mesh, first_skipped_line) WG__ABI_F(wg_mesh, allocator)
    WG__ABI_T(wg_mesh_options)
    WG__ABI_F(wg_mesh_options, allocator)
    WG__ABI_F(wg_mesh_options, weld_tolerance)
    WG__ABI_T(wg_grid_options)
    WG__ABI_F(wg_grid_options, nu) WG__ABI_F(wg_grid_options, nv)
    WG__ABI_F(wg_grid_options, u0) WG__ABI_F(wg_grid_options, u1)
    WG__ABI_F(wg_grid_options, v0) WG__ABI_F(wg_grid_options, v1)
    WG__ABI_F(wg_grid_options, periodic_u)
    WG__ABI_F(wg_grid_options, periodic_v)
    WG__ABI_F(wg_grid_options, allocator)
    WG__ABI_T(wg_surface_params)
    WG__ABI_F(wg_surface_params, a) WG__ABI_F(wg_surface_params, b)
    WG__ABI_F(wg_surface_params, profile)
    WG__ABI_F(wg_surface_params, profile_user)
    WG__ABI_T(wg_mesh_stats)
    WG__ABI_F(wg_mesh_stats, vertices) WG__ABI_F(wg_mesh_stats, faces)
    WG__ABI_F(wg_mesh_stats, edges) WG__ABI_F(wg_mesh_stats, halfedges)
    WG__ABI_F(wg_mesh_stats, triangles) WG__ABI_F(wg_mesh_stats, quads)
    WG__ABI_F(wg_mesh_stats, other_faces)
    WG__ABI_F(wg_mesh_stats, max_face_size)
    WG__ABI_F(wg_mesh_stats, face_size_count)
    WG__ABI_F(wg_mesh_stats, boundary_loops)
    WG__ABI_F(wg_mesh_stats, boundary_edges)
    WG__ABI_F(wg_mesh_stats, boundary_vertices)
    WG__ABI_F(wg_mesh_stats, isolated_vertices)
    WG__ABI_F(wg_mesh_stats, irregular_vertices)
    WG__ABI_F(wg_mesh_stats, irregular_interior)
    WG__ABI_F(wg_mesh_stats, irregular_boundary)
    WG__ABI_F(wg_mesh_stats, euler_characteristic)
    WG__ABI_F(wg_mesh_stats, edge_min) WG__ABI_F(wg_mesh_stats, edge_mean)
    WG__ABI_F(wg_mesh_stats, edge_max) WG__ABI_F(wg_mesh_stats, bbox_min)
    WG__ABI_F(wg_mesh_stats, bbox_max)
    WG__ABI_F(wg_mesh_stats, skipped_statements)
    WG__ABI_F(wg_mesh_stats, first_skipped_line)
    WG__ABI_T(wg_mesh_checks)
    WG__ABI_F(wg_mesh_checks, folded_faces)
    WG__ABI_F(wg_mesh_checks, zero_area_faces)
    WG__ABI_F(wg_mesh_checks, folded_edges)
    WG__ABI_F(wg_mesh_checks, components)
    WG__ABI_F(wg_mesh_checks, duplicate_vertices)
    WG__ABI_F(wg_mesh_checks, weld_tolerance) WG__ABI_F(wg_mesh_checks, quads)
    WG__ABI_F(wg_mesh_checks, planarity_max)
    WG__ABI_F(wg_mesh_checks, planarity_median)
    WG__ABI_F(wg_mesh_checks, planarity_max_face)
    WG__ABI_F(wg_mesh_checks, first_folded_face)
    WG__ABI_F(wg_mesh_checks, first_zero_area_face)
    WG__ABI_F(wg_mesh_checks, first_folded_edge)
    WG__ABI_T(wg_sparse)
    WG__ABI_F(wg_sparse, nrows) WG__ABI_F(wg_sparse, ncols)
    WG__ABI_F(wg_sparse, colptr) WG__ABI_F(wg_sparse, rowind)
    WG__ABI_F(wg_sparse, values) WG__ABI_F(wg_sparse, allocator)
    WG__ABI_T(wg_cholesky_options)
    WG__ABI_F(wg_cholesky_options, ordering)
    WG__ABI_F(wg_cholesky_options, block_size)
    WG__ABI_F(wg_cholesky_options, allocator)
    WG__ABI_F(wg_cholesky_options, portable_kernels)
    WG__ABI_T(wg_cholesky_info)
    WG__ABI_F(wg_cholesky_info, n) WG__ABI_F(wg_cholesky_info, factor_nnz)
    WG__ABI_F(wg_cholesky_info, flops) WG__ABI_F(wg_cholesky_info, supernodes)
    WG__ABI_F(wg_cholesky_info, factor_storage)
    WG__ABI_T(wg_lm_block)
    WG__ABI_F(wg_lm_block, num_residuals) WG__ABI_F(wg_lm_block, num_vars)
    WG__ABI_F(wg_lm_block, vars) WG__ABI_F(wg_lm_block, eval)
    WG__ABI_F(wg_lm_block, user) WG__ABI_F(wg_lm_block, has_jacobian)
    WG__ABI_T(wg_lm_problem)
    WG__ABI_F(wg_lm_problem, num_vars) WG__ABI_F(wg_lm_problem, num_blocks)
    WG__ABI_F(wg_lm_problem, blocks) WG__ABI_F(wg_lm_problem, fixed)
    WG__ABI_F(wg_lm_problem, var_block_size)
    WG__ABI_T(wg_lm_iteration)
    WG__ABI_F(wg_lm_iteration, iteration) WG__ABI_F(wg_lm_iteration, cost)
    WG__ABI_F(wg_lm_iteration, lambda) WG__ABI_F(wg_lm_iteration, step_norm)
    WG__ABI_F(wg_lm_iteration, seconds)
    WG__ABI_T(wg_lm_options)
    WG__ABI_F(wg_lm_options, max_iterations)
    WG__ABI_F(wg_lm_options, gradient_tol) WG__ABI_F(wg_lm_options, step_tol)
    WG__ABI_F(wg_lm_options, cost_tol)
    WG__ABI_F(wg_lm_options, initial_lambda)
    WG__ABI_F(wg_lm_options, progress) WG__ABI_F(wg_lm_options, progress_user)
    WG__ABI_F(wg_lm_options, allocator) WG__ABI_F(wg_lm_options, damping)
    WG__ABI_F(wg_lm_options, geodesic)
    WG__ABI_F(wg_lm_options, geodesic_alpha)
    WG__ABI_F(wg_lm_options, geodesic_h)
    WG__ABI_F(wg_lm_options, min_diagonal) WG__ABI_F(wg_lm_options, fd_step)
    WG__ABI_F(wg_lm_options, accept_ratio) WG__ABI_F(wg_lm_options, scaling)
    WG__ABI_F(wg_lm_options, extrapolate) WG__ABI_F(wg_lm_options, backtrack)
    WG__ABI_F(wg_lm_options, fd_typical)
    WG__ABI_T(wg_lm_report)
    WG__ABI_F(wg_lm_report, stop) WG__ABI_F(wg_lm_report, iterations)
    WG__ABI_F(wg_lm_report, initial_cost) WG__ABI_F(wg_lm_report, final_cost)
    WG__ABI_F(wg_lm_report, residual_evaluations)
    WG__ABI_F(wg_lm_report, jacobian_evaluations)
    WG__ABI_F(wg_lm_report, seconds_total)
    WG__ABI_F(wg_lm_report, seconds_evaluate)
    WG__ABI_F(wg_lm_report, seconds_factor)
    WG__ABI_F(wg_lm_report, num_residuals)
    WG__ABI_F(wg_lm_report, jacobian_nnz) WG__ABI_F(wg_lm_report, factor_nnz)
    WG__ABI_F(wg_lm_report, num_unknowns)
    WG__ABI_F(wg_lm_report, accepted_iterations)
    WG__ABI_F(wg_lm_report, geodesic_accepted)
    WG__ABI_F(wg_lm_report, geodesic_rejected)
    WG__ABI_F(wg_lm_report, extrapolated) WG__ABI_F(wg_lm_report, backtracked)
    WG__ABI_F(wg_lm_report, final_lambda)
    WG__ABI_F(wg_lm_report, gradient_norm) WG__ABI_F(wg_lm_report, normal_nnz)
    WG__ABI_T(wg_curvature_options)
    WG__ABI_F(wg_curvature_options, rings)
    WG__ABI_F(wg_curvature_options, degree)
    WG__ABI_F(wg_curvature_options, weighting)
    WG__ABI_F(wg_curvature_options, allocator)
    WG__ABI_F(wg_curvature_options, general_fit)
    WG__ABI_T(wg_curvature)
    WG__ABI_F(wg_curvature, count) WG__ABI_F(wg_curvature, k1)
    WG__ABI_F(wg_curvature, k2) WG__ABI_F(wg_curvature, H)
    WG__ABI_F(wg_curvature, K) WG__ABI_F(wg_curvature, d1)
    WG__ABI_F(wg_curvature, d2) WG__ABI_F(wg_curvature, normal)
    WG__ABI_F(wg_curvature, mean_k1) WG__ABI_F(wg_curvature, mean_k2)
    WG__ABI_F(wg_curvature, flags) WG__ABI_F(wg_curvature, allocator)
    WG__ABI_T(wg_handle)
    WG__ABI_F(wg_handle, vertex) WG__ABI_F(wg_handle, target)
    WG__ABI_F(wg_handle, weight) WG__ABI_F(wg_handle, fixed)
    WG__ABI_T(wg_handle_set)
    WG__ABI_F(wg_handle_set, count) WG__ABI_F(wg_handle_set, handles)
    WG__ABI_F(wg_handle_set, allocator)
    WG__ABI_T(wg_isometry_error)
    WG__ABI_F(wg_isometry_error, quads)
    WG__ABI_F(wg_isometry_error, diag_rel_max)
    WG__ABI_F(wg_isometry_error, diag_rel_mean)
    WG__ABI_F(wg_isometry_error, angle_max_deg)
    WG__ABI_F(wg_isometry_error, angle_mean_deg)
    WG__ABI_F(wg_isometry_error, edge_rel_max)
    WG__ABI_F(wg_isometry_error, edge_rel_mean)
    WG__ABI_F(wg_isometry_error, area_rel_max)
    WG__ABI_F(wg_isometry_error, area_rel_mean)
    WG__ABI_F(wg_isometry_error, pair_rel_max)
    WG__ABI_T(wg_gauss_change)
    WG__ABI_F(wg_gauss_change, vertices) WG__ABI_F(wg_gauss_change, max_abs)
    WG__ABI_F(wg_gauss_change, mean_abs)
    WG__ABI_F(wg_gauss_change, ref_max_abs)
    WG__ABI_T(wg_bend_options)
    WG__ABI_F(wg_bend_options, fairness)
    WG__ABI_F(wg_bend_options, fairness_rounds)
    WG__ABI_F(wg_bend_options, fairness_decay)
    WG__ABI_F(wg_bend_options, isometry_weight)
    WG__ABI_F(wg_bend_options, length_scale)
    WG__ABI_F(wg_bend_options, closeness)
    WG__ABI_F(wg_bend_options, closeness_points)
    WG__ABI_F(wg_bend_options, project)
    WG__ABI_F(wg_bend_options, project_user) WG__ABI_F(wg_bend_options, lm)
    WG__ABI_F(wg_bend_options, allocator)
    WG__ABI_F(wg_bend_options, resolve_tol)
    WG__ABI_F(wg_bend_options, resolve_mode)
    WG__ABI_F(wg_bend_options, anchor_weight)
    WG__ABI_F(wg_bend_options, edge_weight)
    WG__ABI_F(wg_bend_options, arc_length)
    WG__ABI_T(wg_bend_report)
    WG__ABI_F(wg_bend_report, rounds) WG__ABI_F(wg_bend_report, iterations)
    WG__ABI_F(wg_bend_report, initial_cost) WG__ABI_F(wg_bend_report, cost)
    WG__ABI_F(wg_bend_report, fairness) WG__ABI_F(wg_bend_report, stop)
    WG__ABI_F(wg_bend_report, seconds) WG__ABI_F(wg_bend_report, error)
    WG__ABI_F(wg_bend_report, lm) WG__ABI_F(wg_bend_report, refactors)
    WG__ABI_T(wg_cluster_options)
    WG__ABI_F(wg_cluster_options, k) WG__ABI_F(wg_cluster_options, method)
    WG__ABI_F(wg_cluster_options, seed)
    WG__ABI_F(wg_cluster_options, max_iterations)
    WG__ABI_F(wg_cluster_options, allocator)
    WG__ABI_T(wg_clustering)
    WG__ABI_F(wg_clustering, n) WG__ABI_F(wg_clustering, dim)
    WG__ABI_F(wg_clustering, k) WG__ABI_F(wg_clustering, labels)
    WG__ABI_F(wg_clustering, centers) WG__ABI_F(wg_clustering, sizes)
    WG__ABI_F(wg_clustering, sse) WG__ABI_F(wg_clustering, spread_rms)
    WG__ABI_F(wg_clustering, spread_max) WG__ABI_F(wg_clustering, method)
    WG__ABI_F(wg_clustering, exact_1d) WG__ABI_F(wg_clustering, iterations)
    WG__ABI_F(wg_clustering, sse_kmeans) WG__ABI_F(wg_clustering, sse_curve)
    WG__ABI_F(wg_clustering, allocator)
    WG__ABI_T(wg_panel_options)
    WG__ABI_F(wg_panel_options, molds) WG__ABI_F(wg_panel_options, labels)
    WG__ABI_F(wg_panel_options, shape) WG__ABI_F(wg_panel_options, feature)
    WG__ABI_F(wg_panel_options, face_k1) WG__ABI_F(wg_panel_options, face_k2)
    WG__ABI_F(wg_panel_options, cluster_method)
    WG__ABI_F(wg_panel_options, seed) WG__ABI_F(wg_panel_options, tol_ref)
    WG__ABI_F(wg_panel_options, tol_gap) WG__ABI_F(wg_panel_options, tol_kink)
    WG__ABI_F(wg_panel_options, seam_spacing)
    WG__ABI_F(wg_panel_options, ref_grid)
    WG__ABI_F(wg_panel_options, max_iterations)
    WG__ABI_F(wg_panel_options, refit_rounds)
    WG__ABI_F(wg_panel_options, skip_baseline)
    WG__ABI_F(wg_panel_options, allocator)
    WG__ABI_F(wg_panel_options, check_jacobian)
    WG__ABI_F(wg_panel_options, progress)
    WG__ABI_F(wg_panel_options, progress_user)
    WG__ABI_T(wg_seam_report)
    WG__ABI_F(wg_seam_report, panels) WG__ABI_F(wg_seam_report, molds)
    WG__ABI_F(wg_seam_report, seam_samples)
    WG__ABI_F(wg_seam_report, gap_median) WG__ABI_F(wg_seam_report, gap_max)
    WG__ABI_F(wg_seam_report, gap_mean)
    WG__ABI_F(wg_seam_report, kink_median_deg)
    WG__ABI_F(wg_seam_report, kink_max_deg)
    WG__ABI_F(wg_seam_report, kink_mean_deg)
    WG__ABI_F(wg_seam_report, ref_rms) WG__ABI_F(wg_seam_report, ref_max)
    WG__ABI_F(wg_seam_report, cost) WG__ABI_F(wg_seam_report, gap_bin_width)
    WG__ABI_F(wg_seam_report, kink_bin_width_deg)
    WG__ABI_F(wg_seam_report, gap_hist) WG__ABI_F(wg_seam_report, kink_hist)
    WG__ABI_T(wg_panel_result)
    WG__ABI_F(wg_panel_result, num_panels)
    WG__ABI_F(wg_panel_result, num_molds)
    WG__ABI_F(wg_panel_result, num_coeffs) WG__ABI_F(wg_panel_result, shape)
    WG__ABI_F(wg_panel_result, labels) WG__ABI_F(wg_panel_result, coeffs)
    WG__ABI_F(wg_panel_result, rotation)
    WG__ABI_F(wg_panel_result, translation)
    WG__ABI_F(wg_panel_result, feature_dim)
    WG__ABI_F(wg_panel_result, features)
    WG__ABI_F(wg_panel_result, cluster_spread_rms)
    WG__ABI_F(wg_panel_result, cluster_spread_max)
    WG__ABI_F(wg_panel_result, cluster_method)
    WG__ABI_F(wg_panel_result, num_seam_samples)
    WG__ABI_F(wg_panel_result, seam_faces)
    WG__ABI_F(wg_panel_result, seam_points)
    WG__ABI_F(wg_panel_result, seam_gap) WG__ABI_F(wg_panel_result, seam_kink)
    WG__ABI_F(wg_panel_result, report) WG__ABI_F(wg_panel_result, initial)
    WG__ABI_F(wg_panel_result, baseline)
    WG__ABI_F(wg_panel_result, have_baseline)
    WG__ABI_F(wg_panel_result, baseline_coeffs)
    WG__ABI_F(wg_panel_result, baseline_rotation)
    WG__ABI_F(wg_panel_result, baseline_translation)
    WG__ABI_F(wg_panel_result, lm_iterations)
    WG__ABI_F(wg_panel_result, lm_stop) WG__ABI_F(wg_panel_result, lm_status)
    WG__ABI_F(wg_panel_result, tol_ref) WG__ABI_F(wg_panel_result, tol_gap)
    WG__ABI_F(wg_panel_result, tol_kink)
    WG__ABI_F(wg_panel_result, seam_spacing)
    WG__ABI_F(wg_panel_result, seconds_setup)
    WG__ABI_F(wg_panel_result, seconds_cluster)
    WG__ABI_F(wg_panel_result, seconds_initial)
    WG__ABI_F(wg_panel_result, seconds_joint)
    WG__ABI_F(wg_panel_result, seconds_baseline)
    WG__ABI_F(wg_panel_result, face_offsets)
    WG__ABI_F(wg_panel_result, corners) WG__ABI_F(wg_panel_result, allocator)
    WG__ABI_F(wg_panel_result, jacobian_error)
    WG__ABI_T(wg_molds_search_options)
    WG__ABI_F(wg_molds_search_options, gap_tol)
    WG__ABI_F(wg_molds_search_options, kink_tol_deg)
    WG__ABI_F(wg_molds_search_options, percentile)
    WG__ABI_F(wg_molds_search_options, probe_iterations)
    WG__ABI_F(wg_molds_search_options, panel)
    WG__ABI_T(wg_molds_search_report)
    WG__ABI_F(wg_molds_search_report, met)
    WG__ABI_F(wg_molds_search_report, molds)
    WG__ABI_F(wg_molds_search_report, probes)
    WG__ABI_F(wg_molds_search_report, full_fits)
    WG__ABI_F(wg_molds_search_report, gap)
    WG__ABI_F(wg_molds_search_report, kink_deg)
    WG__ABI_F(wg_molds_search_report, curve_points)
    WG__ABI_F(wg_molds_search_report, curve_molds)
    WG__ABI_F(wg_molds_search_report, curve_gap)
    WG__ABI_F(wg_molds_search_report, curve_kink_deg)
    WG__ABI_F(wg_molds_search_report, seconds)
    WG__ABI_T(wg_bent_options)
    WG__ABI_F(wg_bent_options, panel) WG__ABI_F(wg_bent_options, strain_tol)
    WG__ABI_F(wg_bent_options, samples)
    WG__ABI_F(wg_bent_options, seam_rounds)
    WG__ABI_F(wg_bent_options, max_iterations)
    WG__ABI_F(wg_bent_options, flat_tol)
    WG__ABI_T(wg_bent_result)
    WG__ABI_F(wg_bent_result, num_panels) WG__ABI_F(wg_bent_result, num_molds)
    WG__ABI_F(wg_bent_result, labels) WG__ABI_F(wg_bent_result, mold_kind)
    WG__ABI_F(wg_bent_result, mold_gauss)
    WG__ABI_F(wg_bent_result, face_offsets)
    WG__ABI_F(wg_bent_result, footprint) WG__ABI_F(wg_bent_result, domain)
    WG__ABI_F(wg_bent_result, control) WG__ABI_F(wg_bent_result, strain)
    WG__ABI_F(wg_bent_result, curvature_change)
    WG__ABI_F(wg_bent_result, placed_strain)
    WG__ABI_F(wg_bent_result, strain_max)
    WG__ABI_F(wg_bent_result, strain_median)
    WG__ABI_F(wg_bent_result, curvature_change_max)
    WG__ABI_F(wg_bent_result, placed_strain_max)
    WG__ABI_F(wg_bent_result, strain_tol)
    WG__ABI_F(wg_bent_result, over_strain)
    WG__ABI_F(wg_bent_result, num_seam_samples)
    WG__ABI_F(wg_bent_result, seam_panels)
    WG__ABI_F(wg_bent_result, seam_points) WG__ABI_F(wg_bent_result, seam_gap)
    WG__ABI_F(wg_bent_result, seam_kink) WG__ABI_F(wg_bent_result, report)
    WG__ABI_F(wg_bent_result, rigid) WG__ABI_F(wg_bent_result, reference)
    WG__ABI_F(wg_bent_result, have_reference) WG__ABI_F(wg_bent_result, fits)
    WG__ABI_F(wg_bent_result, fits_converged)
    WG__ABI_F(wg_bent_result, seconds_reference)
    WG__ABI_F(wg_bent_result, seconds_bend)
    WG__ABI_F(wg_bent_result, allocator)
    WG__ABI_T(wg_relation)
    WG__ABI_F(wg_relation, kind) WG__ABI_F(wg_relation, a)
    WG__ABI_F(wg_relation, b) WG__ABI_F(wg_relation, c)
    WG__ABI_F(wg_relation, fn) WG__ABI_F(wg_relation, user)
    WG__ABI_F(wg_relation, has_gradient)
    WG__ABI_T(wg_weingarten_measure)
    WG__ABI_F(wg_weingarten_measure, vertices_used)
    WG__ABI_F(wg_weingarten_measure, rho)
    WG__ABI_F(wg_weingarten_measure, width)
    WG__ABI_F(wg_weingarten_measure, width_p90)
    WG__ABI_F(wg_weingarten_measure, spread)
    WG__ABI_F(wg_weingarten_measure, linear)
    WG__ABI_F(wg_weingarten_measure, linear_width)
    WG__ABI_F(wg_weingarten_measure, curve)
    WG__ABI_F(wg_weingarten_measure, k_median)
    WG__ABI_F(wg_weingarten_measure, residual)
    WG__ABI_F(wg_weingarten_measure, residual_p90)
    WG__ABI_T(wg_design_options)
    WG__ABI_F(wg_design_options, rings) WG__ABI_F(wg_design_options, degree)
    WG__ABI_F(wg_design_options, relation_weight)
    WG__ABI_F(wg_design_options, fairness)
    WG__ABI_F(wg_design_options, rounds)
    WG__ABI_F(wg_design_options, fairness_decay)
    WG__ABI_F(wg_design_options, closeness)
    WG__ABI_F(wg_design_options, boundary_closeness)
    WG__ABI_F(wg_design_options, project)
    WG__ABI_F(wg_design_options, project_user)
    WG__ABI_F(wg_design_options, fixed_rings)
    WG__ABI_F(wg_design_options, cross_weight)
    WG__ABI_F(wg_design_options, smoothness)
    WG__ABI_F(wg_design_options, finite_differences)
    WG__ABI_F(wg_design_options, lm) WG__ABI_F(wg_design_options, allocator)
    WG__ABI_T(wg_design_report)
    WG__ABI_F(wg_design_report, rounds)
    WG__ABI_F(wg_design_report, iterations)
    WG__ABI_F(wg_design_report, relation_vertices)
    WG__ABI_F(wg_design_report, free_vertices)
    WG__ABI_F(wg_design_report, initial_cost)
    WG__ABI_F(wg_design_report, cost) WG__ABI_F(wg_design_report, stop)
    WG__ABI_F(wg_design_report, converged)
    WG__ABI_F(wg_design_report, seconds) WG__ABI_F(wg_design_report, kappa)
    WG__ABI_F(wg_design_report, length_scale)
    WG__ABI_F(wg_design_report, residual_before)
    WG__ABI_F(wg_design_report, residual_after)
    WG__ABI_F(wg_design_report, deviation_max)
    WG__ABI_F(wg_design_report, deviation_rms) WG__ABI_F(wg_design_report, lm)
    WG__ABI_T(wg_snet_options)
    WG__ABI_F(wg_snet_options, fix_curvature)
    WG__ABI_F(wg_snet_options, curvature)
    WG__ABI_F(wg_snet_options, fix_angle)
    WG__ABI_F(wg_snet_options, angle_deg)
    WG__ABI_F(wg_snet_options, free_boundary)
    WG__ABI_F(wg_snet_options, closeness) WG__ABI_F(wg_snet_options, lm)
    WG__ABI_F(wg_snet_options, allocator)
    WG__ABI_T(wg_snet_report)
    WG__ABI_F(wg_snet_report, spheres) WG__ABI_F(wg_snet_report, iterations)
    WG__ABI_F(wg_snet_report, converged) WG__ABI_F(wg_snet_report, stop)
    WG__ABI_F(wg_snet_report, seconds) WG__ABI_F(wg_snet_report, curvature)
    WG__ABI_F(wg_snet_report, angle_deg)
    WG__ABI_F(wg_snet_report, incidence_max)
    WG__ABI_F(wg_snet_report, radius_variation)
    WG__ABI_F(wg_snet_report, angle_spread_deg)
    WG__ABI_F(wg_snet_report, deviation_max)
    WG__ABI_T(wg_emergent_options)
    WG__ABI_F(wg_emergent_options, max_deviation)
    WG__ABI_F(wg_emergent_options, control_points)
    WG__ABI_F(wg_emergent_options, alternations)
    WG__ABI_F(wg_emergent_options, design)
    WG__ABI_T(wg_emergent_report)
    WG__ABI_F(wg_emergent_report, designs)
    WG__ABI_F(wg_emergent_report, iterations)
    WG__ABI_F(wg_emergent_report, seconds)
    WG__ABI_F(wg_emergent_report, closeness)
    WG__ABI_F(wg_emergent_report, deviation_max)
    WG__ABI_F(wg_emergent_report, deviation_rms)
    WG__ABI_F(wg_emergent_report, rho_before)
    WG__ABI_F(wg_emergent_report, rho_after)
    WG__ABI_F(wg_emergent_report, spread_before)
    WG__ABI_F(wg_emergent_report, spread_after)
    WG__ABI_F(wg_emergent_report, control_points)
    WG__ABI_F(wg_emergent_report, curve)
    WG__ABI_F(wg_emergent_report, relation)
    WG__ABI_F(wg_emergent_report, frame) WG__ABI_F(wg_emergent_report, s0)
    WG__ABI_F(wg_emergent_report, s1) WG__ABI_F(wg_emergent_report, qscale)
    WG__ABI_F(wg_emergent_report, control)
    WG__ABI_T(wg_image)
    WG__ABI_F(wg_image, width) WG__ABI_F(wg_image, height)
    WG__ABI_F(wg_image, pixels) WG__ABI_F(wg_image, allocator)
    WG__ABI_T(wg_plot_options)
    WG__ABI_F(wg_plot_options, title) WG__ABI_F(wg_plot_options, x_label)
    WG__ABI_F(wg_plot_options, y_label) WG__ABI_F(wg_plot_options, log_x)
    WG__ABI_F(wg_plot_options, log_y) WG__ABI_F(wg_plot_options, x_min)
    WG__ABI_F(wg_plot_options, x_max) WG__ABI_F(wg_plot_options, y_min)
    WG__ABI_F(wg_plot_options, y_max) WG__ABI_F(wg_plot_options, bins)
    WG__ABI_F(wg_plot_options, marker) WG__ABI_F(wg_plot_options, has_marker)
    WG__ABI_F(wg_plot_options, marker_label)
    WG__ABI_F(wg_plot_options, tolerance)
    WG__ABI_F(wg_plot_options, has_tolerance)
    WG__ABI_F(wg_plot_options, scale) WG__ABI_F(wg_plot_options, bar_rgba)
    WG__ABI_T(wg_plot_series)
    WG__ABI_F(wg_plot_series, x) WG__ABI_F(wg_plot_series, y)
    WG__ABI_F(wg_plot_series, n) WG__ABI_F(wg_plot_series, label)
    WG__ABI_F(wg_plot_series, rgba)
    WG__ABI_T(wg_view)
    WG__ABI_F(wg_view, set) WG__ABI_F(wg_view, azimuth_deg)
    WG__ABI_F(wg_view, elevation_deg) WG__ABI_F(wg_view, zoom)
    WG__ABI_F(wg_view, projection) WG__ABI_F(wg_view, fov_deg)
    WG__ABI_T(wg_render_options)
    WG__ABI_F(wg_render_options, view) WG__ABI_F(wg_render_options, shading)
    WG__ABI_F(wg_render_options, supersample)
    WG__ABI_F(wg_render_options, background)
    WG__ABI_F(wg_render_options, base_rgb)
    WG__ABI_F(wg_render_options, face_rgb)
    WG__ABI_F(wg_render_options, face_labels)
    WG__ABI_F(wg_render_options, vertex_scalar)
    WG__ABI_F(wg_render_options, face_scalar)
    WG__ABI_F(wg_render_options, scalar_min)
    WG__ABI_F(wg_render_options, scalar_max)
    WG__ABI_F(wg_render_options, colormap)
    WG__ABI_F(wg_render_options, legend_label)
    WG__ABI_F(wg_render_options, no_legend)
    WG__ABI_F(wg_render_options, isoline_scalar)
    WG__ABI_F(wg_render_options, isoline_spacing)
    WG__ABI_F(wg_render_options, zebra)
    WG__ABI_F(wg_render_options, zebra_stripes)
    WG__ABI_F(wg_render_options, outline)
    WG__ABI_T(wg_png_options)
    WG__ABI_F(wg_png_options, level) WG__ABI_F(wg_png_options, keep_alpha)
    WG__ABI_F(wg_png_options, keep_rgb)
};
#undef WG__ABI_T
#undef WG__ABI_F
/* WG-ABI-TABLE END */

/* Linear scans: about 400 rows, read once by a binding at load time. */
WGDEF wg_status wg_abi_field(const char *type, int i, const char **name,
                             size_t *size, size_t *offset) {
  size_t n = sizeof(wg__abi_table) / sizeof(wg__abi_table[0]), r;
  if (!type) return WG_ERR_INVALID_ARG;
  for (r = 0; r < n; r++) {
    const wg__abi_entry *e = &wg__abi_table[r];
    if (e->member || strcmp(e->type, type) != 0) continue;
    if (i >= 0) {
      size_t k = r + 1 + (size_t)i;
      if (k >= n || !wg__abi_table[k].member) return WG_ERR_INDEX_RANGE;
      e = &wg__abi_table[k];
    } else if (i < -1) {
      return WG_ERR_INDEX_RANGE;
    }
    if (name) *name = e->member ? e->member : e->type;
    if (size) *size = e->size;
    if (offset) *offset = e->offset;
    return WG_OK;
  }
  return WG_ERR_INVALID_ARG;
}

/* ==========================================================================
 * 2. mesh (implementation)
 * ========================================================================== */

/* WG-SECTION mesh implementation BEGIN */
/* Where the arrays came from, so validation errors can name a file line. */
typedef struct wg__mesh_src {
  const char *file;        /* NULL: not from a file */
  const long *face_line;   /* NULL, or the line of each face */
  const long *vertex_line; /* NULL, or the line of each vertex */
  int base;                /* messages number vertices from this (the
                              file's own numbering) */
} wg__mesh_src;

WG__PRIV const char *wg__mesh_src_file(const wg__mesh_src *s) {
  return s ? s->file : NULL;
}
WG__PRIV long wg__mesh_face_line(const wg__mesh_src *s, int f) {
  return (s && s->face_line) ? s->face_line[f] : 0;
}
WG__PRIV int wg__mesh_vb(const wg__mesh_src *s) { return s ? s->base : 0; }
WG__PRIV long wg__mesh_vertex_line(const wg__mesh_src *s, int v) {
  return (s && s->vertex_line) ? s->vertex_line[v] : 0;
}

/* The one place a wg_mesh_options is resolved. */
WG__PRIV wg_status wg__mesh_options_resolve(const wg_mesh_options *d,
                                         wg_allocator *a, wg_error *err) {
  if (!wg__resolve_allocator(d ? &d->allocator : NULL, a))
    return wg__fail_allocator(err, NULL, "mesh");
  if (d && !(d->weld_tolerance >= 0.0 && d->weld_tolerance < 1e300))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "weld tolerance %g: a distance >= 0 (0: equal points)",
                    d->weld_tolerance);
  return WG_OK;
}

WGDEF void wg_mesh_free(wg_mesh *m) {
  wg_allocator a;
  if (!m) return;
  a = m->allocator;
  wg__free(&a, m->positions);
  wg__free(&a, m->face_offsets);
  wg__free(&a, m->face_vertices);
  wg__free(&a, m->he_face);
  wg__free(&a, m->he_next);
  wg__free(&a, m->he_prev);
  wg__free(&a, m->he_twin);
  wg__free(&a, m->he_edge);
  wg__free(&a, m->edge_halfedge);
  wg__free(&a, m->vertex_halfedge);
  wg__free(&a, m);
}

/* An empty mesh shell holding the allocator; arrays NULL. */
WG__PRIV wg_mesh *wg__mesh_shell(const wg_allocator *a) {
  wg_mesh *m = WG__ALLOC(a, wg_mesh, 1);
  if (!m) return NULL;
  memset(m, 0, sizeof *m);
  m->allocator = *a;
  return m;
}

/* Face sizes, index range, repeated corners, then finite coordinates. */
WG__PRIV wg_status wg__mesh_check_faces(const double *positions, int nv,
                                        const int *offsets, const int *fv,
                                        int nf, const wg__mesh_src *src,
                                        const wg_allocator *a,
                                        wg_error *err) {
  const char *file = wg__mesh_src_file(src);
  int *mark;
  int f, k, v;
  if (nv < 0 || nf < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, file, 0, -1,
                    "negative count (%d vertices, %d faces)", nv, nf);
  if ((nv > 0 && !positions) || !offsets || (nf > 0 && !fv))
    return wg__fail(err, WG_ERR_INVALID_ARG, file, 0, -1,
                    "NULL positions, face_offsets or face_vertices");
  if (offsets[0] != 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, file, 0, -1,
                    "face_offsets[0] is %d, not 0", offsets[0]);
  for (f = 0; f < nf; f++) {
    int size = offsets[f + 1] - offsets[f];
    if (offsets[f + 1] < offsets[f])
      return wg__fail(err, WG_ERR_INVALID_ARG, file,
                      wg__mesh_face_line(src, f), f,
                      "face_offsets decrease at face %d", f);
    if (size < 3)
      return wg__fail(err, WG_ERR_FACE_TOO_SMALL, file,
                      wg__mesh_face_line(src, f), f,
                      "face %d has %d vertices (at least 3 needed)", f, size);
  }
  for (f = 0; f < nf; f++)
    for (k = offsets[f]; k < offsets[f + 1]; k++)
      if (fv[k] < 0 || fv[k] >= nv)
        return wg__fail(err, WG_ERR_INDEX_RANGE, file,
                        wg__mesh_face_line(src, f), f,
                        "face %d uses vertex %d, not in [%d, %d]", f,
                        fv[k] + wg__mesh_vb(src), wg__mesh_vb(src),
                        nv - 1 + wg__mesh_vb(src));
  mark = WG__ALLOC(a, int, nv);
  if (!mark) return wg__fail(err, WG_ERR_NOMEM, file, 0, -1, "out of memory");
  for (v = 0; v < nv; v++) mark[v] = -1;
  for (f = 0; f < nf; f++)
    for (k = offsets[f]; k < offsets[f + 1]; k++) {
      if (mark[fv[k]] == f) {
        int bad = fv[k];
        wg__free(a, mark);
        return wg__fail(err, WG_ERR_FACE_REPEATED_VERTEX, file,
                        wg__mesh_face_line(src, f), f,
                        "face %d uses vertex %d more than once", f,
                        bad + wg__mesh_vb(src));
      }
      mark[fv[k]] = f;
    }
  wg__free(a, mark);
  for (v = 0; v < 3 * nv; v++)
    if (!wg__isfinite(positions[v]))
      return wg__fail(err, WG_ERR_NONFINITE, file,
                      wg__mesh_vertex_line(src, v / 3), v / 3,
                      "vertex %d has a NaN or infinite coordinate",
                      v / 3 + wg__mesh_vb(src));
  return WG_OK;
}

/* Half-edges sorted by their undirected edge, to pair twins in
 * near-linear time whatever the valences. */
typedef struct wg__he_key {
  int lo, hi, h;
} wg__he_key;

static int wg__he_key_cmp(const void *pa, const void *pb) {
  const wg__he_key *a = (const wg__he_key *)pa, *b = (const wg__he_key *)pb;
  if (a->lo != b->lo) return a->lo < b->lo ? -1 : 1;
  if (a->hi != b->hi) return a->hi < b->hi ? -1 : 1;
  return a->h < b->h ? -1 : (a->h > b->h);
}

/* 1 if faces f and g list the same corners in the same cyclic order. */
WG__PRIV int wg__mesh_same_face(const wg_mesh *m, int f, int g) {
  int nf = m->face_offsets[f + 1] - m->face_offsets[f];
  int ng = m->face_offsets[g + 1] - m->face_offsets[g];
  const int *a = m->face_vertices + m->face_offsets[f];
  const int *b = m->face_vertices + m->face_offsets[g];
  int s, k;
  if (nf != ng) return 0;
  for (s = 0; s < ng && b[s] != a[0]; s++) {
  }
  if (s == ng) return 0;
  for (k = 0; k < nf; k++)
    if (a[k] != b[(s + k) % ng]) return 0;
  return 1;
}

/* Sort the keys by (lo, hi, h): a counting sort on lo (O(H + V)), then each
 * bucket (about one valence long) by insertion, or qsort when large. */
WG__PRIV wg_status wg__mesh_sort_keys(wg_mesh *m, wg__he_key *keys,
                                      wg_error *err) {
  const wg_allocator *a = &m->allocator;
  int n = m->num_halfedges, nv = m->num_vertices, h, v;
  int *start = WG__CALLOC(a, int, (size_t)nv + 1);
  if (!start) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  for (h = 0; h < n; h++) {
    int s = m->face_vertices[h], t = m->face_vertices[m->he_next[h]];
    start[(s < t ? s : t) + 1]++;
  }
  for (v = 0; v < nv; v++) start[v + 1] += start[v];
  for (h = 0; h < n; h++) { /* h ascending: buckets come out sorted by h */
    int s = m->face_vertices[h], t = m->face_vertices[m->he_next[h]];
    wg__he_key *k = &keys[start[s < t ? s : t]++];
    k->lo = s < t ? s : t;
    k->hi = s < t ? t : s;
    k->h = h;
  }
  for (v = nv; v > 0; v--) start[v] = start[v - 1];
  start[0] = 0;
  for (v = 0; v < nv; v++) {
    int b = start[v], e = start[v + 1], i, j;
    if (e - b > 32) {
      qsort(keys + b, (size_t)(e - b), sizeof *keys, wg__he_key_cmp);
      continue;
    }
    for (i = b + 1; i < e; i++) {
      wg__he_key x = keys[i];
      for (j = i; j > b && wg__he_key_cmp(&keys[j - 1], &x) > 0; j--)
        keys[j] = keys[j - 1];
      keys[j] = x;
    }
  }
  wg__free(a, start);
  return WG_OK;
}

/* Pair each half-edge with its opposite: an edge with one half-edge is a
 * boundary edge, two opposite ones are twins; anything else is rejected. */
WG__PRIV wg_status wg__mesh_pair_twins(wg_mesh *m, const wg__mesh_src *src,
                                       wg_error *err) {
  const wg_allocator *a = &m->allocator;
  const char *file = wg__mesh_src_file(src);
  int n = m->num_halfedges, h, i, j;
  wg__he_key *keys = WG__ALLOC(a, wg__he_key, n);
  if (!keys) return wg__fail(err, WG_ERR_NOMEM, file, 0, -1, "out of memory");
  for (h = 0; h < n; h++) m->he_twin[h] = -1;
  if (wg__mesh_sort_keys(m, keys, err) != WG_OK) {
    wg__free(a, keys);
    return WG_ERR_NOMEM;
  }
  for (i = 0; i < n; i = j) {
    int h0 = keys[i].h, h1, f0, f1, last;
    for (j = i + 1; j < n && keys[j].lo == keys[i].lo &&
                    keys[j].hi == keys[i].hi;
         j++) {
    }
    if (j - i == 1) continue;
    h1 = keys[i + 1].h;
    f0 = m->he_face[h0];
    f1 = m->he_face[h1];
    last = m->he_face[keys[j - 1].h];
    if (j - i > 2) {
      int lo = keys[i].lo, hi = keys[i].hi, cnt = j - i;
      wg__free(a, keys);
      return wg__fail(err, WG_ERR_NONMANIFOLD_EDGE, file,
                      wg__mesh_face_line(src, last), last,
                      "edge (%d, %d) is shared by %d faces (%d, %d, %d, ...)",
                      lo + wg__mesh_vb(src), hi + wg__mesh_vb(src), cnt, f0,
                      f1, last);
    }
    if (m->face_vertices[h0] == m->face_vertices[h1]) {
      int lo = keys[i].lo, hi = keys[i].hi;
      int dup = wg__mesh_same_face(m, f0, f1);
      wg__free(a, keys);
      if (dup)
        return wg__fail(err, WG_ERR_NONMANIFOLD_EDGE, file,
                        wg__mesh_face_line(src, f1), f1,
                        "face %d repeats face %d", f1, f0);
      return wg__fail(err, WG_ERR_ORIENTATION, file,
                      wg__mesh_face_line(src, f1), f1,
                      "faces %d and %d both run from vertex %d to %d: "
                      "flip one of them",
                      f0, f1, m->face_vertices[h0] + wg__mesh_vb(src),
                      (lo == m->face_vertices[h0] ? hi : lo) +
                          wg__mesh_vb(src));
    }
    m->he_twin[h0] = h1;
    m->he_twin[h1] = h0;
  }
  wg__free(a, keys);
  return WG_OK;
}

/* Number the undirected edges in half-edge order. */
WG__PRIV wg_status wg__mesh_number_edges(wg_mesh *m, wg_error *err) {
  int n = m->num_halfedges, h, e = 0;
  for (h = 0; h < n; h++)
    if (m->he_twin[h] < 0 || h < m->he_twin[h]) e++;
  m->num_edges = e;
  m->edge_halfedge = WG__ALLOC(&m->allocator, int, e);
  if (!m->edge_halfedge)
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  e = 0;
  for (h = 0; h < n; h++) {
    int t = m->he_twin[h];
    if (t >= 0 && t < h) continue;
    m->he_edge[h] = e;
    if (t >= 0) m->he_edge[t] = e;
    m->edge_halfedge[e++] = h;
  }
  return WG_OK;
}

/* Next outgoing half-edge of the same vertex, counter-clockwise (the face
 * of h lies between h and the result); -1 at the boundary. */
WG__PRIV int wg__mesh_rotate_ccw(const wg_mesh *m, int h) {
  return m->he_twin[m->he_prev[h]];
}

/* vertex_halfedge, and the fan test: the corners at v must be reached by
 * one rotation around v, starting at v's only outgoing boundary half-edge
 * if it has one. */
WG__PRIV wg_status wg__mesh_check_vertices(wg_mesh *m,
                                           const wg__mesh_src *src,
                                           wg_error *err) {
  const wg_allocator *a = &m->allocator;
  const char *file = wg__mesh_src_file(src);
  int nv = m->num_vertices, n = m->num_halfedges, v, h;
  int *corners = WG__CALLOC(a, int, nv);
  if (!corners) return wg__fail(err, WG_ERR_NOMEM, file, 0, -1, "out of memory");
  for (v = 0; v < nv; v++) m->vertex_halfedge[v] = -1;
  for (h = 0; h < n; h++) {
    int s = m->face_vertices[h];
    corners[s]++;
    if (m->he_twin[h] >= 0) {
      if (m->vertex_halfedge[s] < 0) m->vertex_halfedge[s] = h;
      continue;
    }
    if (m->vertex_halfedge[s] >= 0 && m->he_twin[m->vertex_halfedge[s]] < 0) {
      wg__free(a, corners);
      return wg__fail(err, WG_ERR_NONMANIFOLD_VERTEX, file,
                      wg__mesh_vertex_line(src, s), s,
                      "vertex %d joins two separate boundary fans "
                      "(faces %d and %d)",
                      s + wg__mesh_vb(src), m->he_face[m->vertex_halfedge[s]],
                      m->he_face[h]);
    }
    m->vertex_halfedge[s] = h;
  }
  m->num_isolated_vertices = 0;
  for (v = 0; v < nv; v++) {
    int start = m->vertex_halfedge[v], steps = 0;
    if (start < 0) {
      m->num_isolated_vertices++;
      continue;
    }
    h = start;
    do {
      steps++;
      h = wg__mesh_rotate_ccw(m, h);
    } while (h >= 0 && h != start && steps <= corners[v]);
    if (steps != corners[v]) {
      int c = corners[v];
      wg__free(a, corners);
      return wg__fail(err, WG_ERR_NONMANIFOLD_VERTEX, file,
                      wg__mesh_vertex_line(src, v), v,
                      "vertex %d: its %d faces form more than one fan "
                      "(one fan has %d)",
                      v + wg__mesh_vb(src), c, steps);
    }
  }
  wg__free(a, corners);
  return WG_OK;
}

/* Boundary loops: from a boundary half-edge the loop continues with the
 * boundary half-edge leaving its end vertex. */
WG__PRIV wg_status wg__mesh_count_loops(wg_mesh *m, wg_error *err) {
  int n = m->num_halfedges, h, loops = 0;
  unsigned char *seen = WG__CALLOC(&m->allocator, unsigned char, n);
  if (!seen) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  for (h = 0; h < n; h++) {
    int g = h, steps = 0;
    if (m->he_twin[h] >= 0 || seen[h]) continue;
    loops++;
    do {
      seen[g] = 1;
      g = m->vertex_halfedge[m->face_vertices[m->he_next[g]]];
    } while (g != h && ++steps <= n);
  }
  m->num_boundary_loops = loops;
  wg__free(&m->allocator, seen);
  return WG_OK;
}

WG__PRIV wg_status wg__mesh_alloc_arrays(wg_mesh *m, int nv, int nf,
                                         int nh) {
  const wg_allocator *a = &m->allocator;
  m->num_vertices = nv;
  m->num_faces = nf;
  m->num_halfedges = nh;
  m->positions = WG__ALLOC(a, double, 3 * (size_t)nv);
  m->face_offsets = WG__ALLOC(a, int, (size_t)nf + 1);
  m->face_vertices = WG__ALLOC(a, int, nh);
  m->he_face = WG__ALLOC(a, int, nh);
  m->he_next = WG__ALLOC(a, int, nh);
  m->he_prev = WG__ALLOC(a, int, nh);
  m->he_twin = WG__ALLOC(a, int, nh);
  m->he_edge = WG__ALLOC(a, int, nh);
  m->vertex_halfedge = WG__ALLOC(a, int, nv);
  if (!m->positions || !m->face_offsets || !m->face_vertices ||
      !m->he_face || !m->he_next || !m->he_prev || !m->he_twin ||
      !m->he_edge || !m->vertex_halfedge)
    return WG_ERR_NOMEM;
  return WG_OK;
}

/* Validate, copy and connect; the one builder behind every constructor. */
WG__PRIV wg_status wg__mesh_build(const double *positions, int nv,
                                  const int *offsets, const int *fv, int nf,
                                  const wg_allocator *a,
                                  const wg__mesh_src *src, wg_mesh **out,
                                  wg_error *err) {
  wg_status s;
  wg_mesh *m;
  int f, k, nh;
  if (!out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "out is NULL");
  s = wg__mesh_check_faces(positions, nv, offsets, fv, nf, src, a, err);
  if (s != WG_OK) return s;
  nh = offsets[nf];
  m = wg__mesh_shell(a);
  if (!m) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  if (wg__mesh_alloc_arrays(m, nv, nf, nh) != WG_OK) {
    wg_mesh_free(m);
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  }
  if (nv > 0) memcpy(m->positions, positions, 3 * (size_t)nv * sizeof(double));
  memcpy(m->face_offsets, offsets, ((size_t)nf + 1) * sizeof(int));
  if (nh > 0) memcpy(m->face_vertices, fv, (size_t)nh * sizeof(int));
  for (f = 0; f < nf; f++) {
    int b = offsets[f], e = offsets[f + 1];
    for (k = b; k < e; k++) {
      m->he_face[k] = f;
      m->he_next[k] = k + 1 < e ? k + 1 : b;
      m->he_prev[k] = k > b ? k - 1 : e - 1;
      m->he_edge[k] = -1;
    }
  }
  s = wg__mesh_pair_twins(m, src, err);
  if (s == WG_OK) s = wg__mesh_check_vertices(m, src, err);
  if (s == WG_OK) s = wg__mesh_number_edges(m, err);
  if (s == WG_OK) s = wg__mesh_count_loops(m, err);
  if (s != WG_OK) {
    wg_mesh_free(m);
    return s;
  }
  *out = m;
  wg__clear_error(err);
  return WG_OK;
}

WGDEF wg_status wg_mesh_create(const double *positions, int num_vertices,
                               const int *face_offsets,
                               const int *face_vertices, int num_faces,
                               const wg_mesh_options *desc, wg_mesh **out,
                               wg_error *err) {
  wg_allocator a;
  wg_status s = wg__mesh_options_resolve(desc, &a, err);
  if (s != WG_OK) return s;
  return wg__mesh_build(positions, num_vertices, face_offsets, face_vertices,
                        num_faces, &a, NULL, out, err);
}

/* Offsets 0, 4, 8, ... for n quads, or NULL (overflow or no memory). */
WG__PRIV int *wg__mesh_quad_offsets(const wg_allocator *a, int n) {
  int *off, f;
  if (n < 0 || n > (0x7fffffff / 4)) return NULL;
  off = WG__ALLOC(a, int, (size_t)n + 1);
  if (!off) return NULL;
  for (f = 0; f <= n; f++) off[f] = 4 * f;
  return off;
}

WGDEF wg_status wg_mesh_create_quads(const double *positions,
                                     int num_vertices, const int *quads,
                                     int num_quads, const wg_mesh_options *desc,
                                     wg_mesh **out, wg_error *err) {
  wg_allocator a;
  wg_status s = wg__mesh_options_resolve(desc, &a, err);
  int *off;
  if (s != WG_OK) return s;
  if (num_quads < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "negative quad count %d", num_quads);
  if (num_quads > 0x7fffffff / 4)
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1,
                    "%d quads: too many corners", num_quads);
  off = wg__mesh_quad_offsets(&a, num_quads);
  if (!off) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  s = wg__mesh_build(positions, num_vertices, off, quads, num_quads, &a, NULL,
                     out, err);
  wg__free(&a, off);
  return s;
}

WG__PRIV int *wg__mesh_dup_ints(const wg_allocator *a, const int *p, size_t n) {
  int *q = WG__ALLOC(a, int, n);
  if (q && n) memcpy(q, p, n * sizeof(int));
  return q;
}

WGDEF wg_status wg_mesh_copy(const wg_mesh *m, wg_mesh **out, wg_error *err) {
  wg_mesh *c;
  size_t nh, nv, nf;
  if (!m || !out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "NULL mesh or out");
  nh = (size_t)m->num_halfedges;
  nv = (size_t)m->num_vertices;
  nf = (size_t)m->num_faces;
  c = wg__mesh_shell(&m->allocator);
  if (!c) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  *c = *m;
  c->positions = WG__ALLOC(&c->allocator, double, 3 * nv);
  if (c->positions && nv)
    memcpy(c->positions, m->positions, 3 * nv * sizeof(double));
  c->face_offsets = wg__mesh_dup_ints(&c->allocator, m->face_offsets, nf + 1);
  c->face_vertices = wg__mesh_dup_ints(&c->allocator, m->face_vertices, nh);
  c->he_face = wg__mesh_dup_ints(&c->allocator, m->he_face, nh);
  c->he_next = wg__mesh_dup_ints(&c->allocator, m->he_next, nh);
  c->he_prev = wg__mesh_dup_ints(&c->allocator, m->he_prev, nh);
  c->he_twin = wg__mesh_dup_ints(&c->allocator, m->he_twin, nh);
  c->he_edge = wg__mesh_dup_ints(&c->allocator, m->he_edge, nh);
  c->edge_halfedge = wg__mesh_dup_ints(&c->allocator, m->edge_halfedge,
                                       (size_t)m->num_edges);
  c->vertex_halfedge = wg__mesh_dup_ints(&c->allocator, m->vertex_halfedge, nv);
  if (!c->positions || !c->face_offsets || !c->face_vertices || !c->he_face ||
      !c->he_next || !c->he_prev || !c->he_twin || !c->he_edge ||
      !c->edge_halfedge || !c->vertex_halfedge) {
    wg_mesh_free(c);
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  }
  *out = c;
  wg__clear_error(err);
  return WG_OK;
}

WGDEF int wg_mesh_face_size(const wg_mesh *m, int f) {
  if (!m || f < 0 || f >= m->num_faces) return 0;
  return m->face_offsets[f + 1] - m->face_offsets[f];
}

WGDEF int wg_mesh_halfedge_target(const wg_mesh *m, int h) {
  if (!m || h < 0 || h >= m->num_halfedges) return -1;
  return m->face_vertices[m->he_next[h]];
}

WGDEF void wg_mesh_face_centroid(const wg_mesh *m, int f, double out[3]) {
  int k, b = m->face_offsets[f], e = m->face_offsets[f + 1];
  out[0] = out[1] = out[2] = 0.0;
  for (k = b; k < e; k++) {
    const double *p = m->positions + 3 * m->face_vertices[k];
    out[0] += p[0];
    out[1] += p[1];
    out[2] += p[2];
  }
  out[0] /= (double)(e - b);
  out[1] /= (double)(e - b);
  out[2] /= (double)(e - b);
}

/* Newell's method (Sutherland, Sproull, Schumacker 1974; Foley et al.,
 * Computer Graphics 2nd ed., sec. 11.1.3): the sum of the cross products
 * of consecutive corners, relative to the centroid for accuracy, is twice
 * the vector area. */
WGDEF double wg_mesh_face_normal(const wg_mesh *m, int f, double out[3]) {
  int k, b = m->face_offsets[f], e = m->face_offsets[f + 1];
  double c[3], n[3] = {0.0, 0.0, 0.0}, len;
  wg_mesh_face_centroid(m, f, c);
  for (k = b; k < e; k++) {
    double p[3], q[3], x[3];
    wg__sub3(p, m->positions + 3 * m->face_vertices[k], c);
    wg__sub3(q, m->positions + 3 * m->face_vertices[m->he_next[k]], c);
    wg__cross3(x, p, q);
    n[0] += x[0];
    n[1] += x[1];
    n[2] += x[2];
  }
  len = wg__normalize3(n);
  if (len == 0.0) n[0] = n[1] = n[2] = 0.0;
  out[0] = n[0];
  out[1] = n[1];
  out[2] = n[2];
  return 0.5 * len;
}

WGDEF int wg_mesh_vertex_is_boundary(const wg_mesh *m, int v) {
  int h;
  if (!m || v < 0 || v >= m->num_vertices) return 0;
  h = m->vertex_halfedge[v];
  return h >= 0 && m->he_twin[h] < 0;
}

WGDEF int wg_mesh_vertex_ring(const wg_mesh *m, int v, int *ring,
                              int capacity) {
  int start, h, count = 0;
  if (!m || v < 0 || v >= m->num_vertices) return -1;
  start = h = m->vertex_halfedge[v];
  if (start < 0) return 0;
  do {
    if (ring && count < capacity) ring[count] = wg_mesh_halfedge_target(m, h);
    count++;
    if (m->he_twin[m->he_prev[h]] < 0) {
      /* boundary: the last neighbour is across the incoming boundary edge */
      if (ring && count < capacity) ring[count] = m->face_vertices[m->he_prev[h]];
      count++;
      break;
    }
    h = wg__mesh_rotate_ccw(m, h);
  } while (h != start);
  return count;
}

WGDEF int wg_mesh_vertex_valence(const wg_mesh *m, int v) {
  return wg_mesh_vertex_ring(m, v, NULL, 0);
}


/* ---- grouping faces into panels --------------------------------------------- */

/* Root of face f in the union-find forest (path halving). */
WG__PRIV int wg__uf_find(int *par, int f) {
  while (par[f] != f) {
    par[f] = par[par[f]];
    f = par[f];
  }
  return f;
}

/* The boundary half-edge after h within group g: turn about h's end
 * through the group's own faces (Botsch et al. 2010, "Polygon mesh
 * processing", Sec. 2.2: one-ring traversal by next and twin). */
WG__PRIV int wg__group_next(const wg_mesh *m, const int *grp, int h) {
  int g = grp[m->he_face[h]], n = m->he_next[h];
  while (m->he_twin[n] >= 0 && grp[m->he_face[m->he_twin[n]]] == g)
    n = m->he_next[m->he_twin[n]];
  return n;
}

WG__PRIV int wg__group_boundary(const wg_mesh *m, const int *grp, int h) {
  int t = m->he_twin[h];
  return t < 0 || grp[m->he_face[t]] != grp[m->he_face[h]];
}

/* Check the groups (one piece; one boundary loop through distinct
 * vertices) and write each group's loop into cv, in the order the groups
 * are met: start[g], len[g]. par: num_faces, seen: num_halfedges, vmark:
 * num_vertices set to -1. Returns the corners written, or -1 (err set). */
WG__PRIV int wg__group_loops(const wg_mesh *m, const int *grp, int G,
                            int *par, int *seen, int *start, int *len,
                            int *cv, int *vmark, wg_error *err) {
  int nh = m->num_halfedges, h, f, g, pos = 0;
  for (f = 0; f < m->num_faces; f++) par[f] = f;
  for (h = 0; h < nh; h++)
    if (!wg__group_boundary(m, grp, h)) {
      int a = wg__uf_find(par, m->he_face[h]);
      int b = wg__uf_find(par, m->he_face[m->he_twin[h]]);
      if (a != b) par[a] = b;
    }
  for (g = 0; g < G; g++) start[g] = -1;
  for (f = 0; f < m->num_faces; f++) {
    int r = wg__uf_find(par, f);
    if (start[grp[f]] == -1) {
      start[grp[f]] = r;
    } else if (start[grp[f]] != r) {
      wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, grp[f],
               "group %d is in two or more pieces (face %d is not joined to "
               "the others by edges)", grp[f], f);
      return -1;
    }
  }
  for (g = 0; g < G; g++) {
    if (start[g] == -1) {
      wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, g, "group %d has no faces",
               g);
      return -1;
    }
    start[g] = -1;
    len[g] = 0;
  }
  for (h = 0; h < nh; h++) seen[h] = 0;
  for (h = 0; h < nh; h++) {
    int k = h;
    g = grp[m->he_face[h]];
    if (seen[h] || !wg__group_boundary(m, grp, h)) continue;
    if (start[g] >= 0) {
      wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, g,
               "group %d has a hole (two or more boundary loops)", g);
      return -1;
    }
    start[g] = pos;
    do {
      int v = m->face_vertices[k];
      if (vmark[v] == g) {
        wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, g,
                 "group %d is pinched at vertex %d (its boundary passes the "
                 "vertex twice)", g, v);
        return -1;
      }
      vmark[v] = g;
      seen[k] = 1;
      cv[pos++] = v;
      k = wg__group_next(m, grp, k);
    } while (k != h && pos < nh);
    len[g] = pos - start[g];
  }
  for (g = 0; g < G; g++)
    if (start[g] < 0) {
      wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, g,
               "group %d has no boundary (it covers a closed surface)", g);
      return -1;
    }
  return pos;
}

/* Euler characteristic V - E + F of every group, 1 for a disk (one
 * boundary loop and no handle): faces in group order (gf, goff), each
 * group's vertices counted once by stamping them with the group. */
WG__PRIV wg_status wg__group_euler(const wg_mesh *m, const int *grp, int G,
                                  const int *goff, const int *gf, int *vmark,
                                  wg_error *err) {
  int g, i, h;
  for (i = 0; i < m->num_vertices; i++) vmark[i] = -1;
  for (g = 0; g < G; g++) {
    long chi = goff[g + 1] - goff[g];
    for (i = goff[g]; i < goff[g + 1]; i++) {
      int f = gf[i];
      for (h = m->face_offsets[f]; h < m->face_offsets[f + 1]; h++) {
        int v = m->face_vertices[h];
        if (vmark[v] != g) {
          vmark[v] = g;
          chi++;
        }
        /* an edge inside the group counts once, from its lower half */
        if (wg__group_boundary(m, grp, h) || m->he_twin[h] > h) chi--;
      }
    }
    if (chi != 1)
      return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, g,
                      "group %d is not a disk (Euler characteristic %ld: a "
                      "handle)", g, chi);
  }
  return WG_OK;
}

WGDEF wg_status wg_mesh_group_faces(const wg_mesh *m, const int *face_group,
                                    int num_groups, wg_mesh **out,
                                    wg_error *err) {
  const wg_allocator *al;
  int *par, *seen, *start, *len, *cv, *vmark, *goff, *gf, *noff, *ncv;
  int f, g, n, G = num_groups, total;
  size_t nh, need;
  wg_mesh_options mo;
  wg_status st = WG_OK;
  wg__clear_error(err);
  if (out) *out = NULL;
  if (!m || !face_group || !out || num_groups < 1 || !m->he_twin)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_mesh_group_faces: NULL argument, num_groups < 1 or "
                    "a mesh without connectivity");
  n = m->num_faces;
  for (f = 0; f < n; f++)
    if (face_group[f] < 0 || face_group[f] >= G)
      return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, f,
                      "face %d: group %d outside [0, %d)", f, face_group[f],
                      G);
  al = &m->allocator;
  nh = (size_t)m->num_halfedges;
  /* one block: par n, seen nh, start G, len G, cv nh, vmark nv, goff
     G + 1, gf n, noff G + 1, ncv nh */
  need = 2 * (size_t)n + 3 * nh + 4 * (size_t)G + 2 +
         (size_t)m->num_vertices;
  par = WG__ALLOC(al, int, need);
  if (!par)
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                    "group faces: out of memory");
  seen = par + n;
  start = seen + nh;
  len = start + G;
  cv = len + G;
  vmark = cv + nh;
  goff = vmark + m->num_vertices;
  gf = goff + G + 1;
  noff = gf + n;
  ncv = noff + G + 1;
  for (g = 0; g < m->num_vertices; g++) vmark[g] = -1;
  total = wg__group_loops(m, face_group, G, par, seen, start, len, cv, vmark,
                          err);
  if (total < 0) st = WG_ERR_INVALID_ARG;
  if (st == WG_OK) {
    for (g = 0; g <= G; g++) goff[g] = 0;
    for (f = 0; f < n; f++) goff[face_group[f] + 1]++;
    for (g = 0; g < G; g++) goff[g + 1] += goff[g];
    for (g = 0; g < G; g++) noff[g] = goff[g]; /* fill pointers */
    for (f = 0; f < n; f++) gf[noff[face_group[f]]++] = f;
    st = wg__group_euler(m, face_group, G, goff, gf, vmark, err);
  }
  if (st == WG_OK) {
    noff[0] = 0;
    for (g = 0; g < G; g++) {
      memcpy(ncv + noff[g], cv + start[g], sizeof(int) * (size_t)len[g]);
      noff[g + 1] = noff[g] + len[g];
    }
    memset(&mo, 0, sizeof mo);
    mo.allocator = m->allocator;
    st = wg_mesh_create(m->positions, m->num_vertices, noff, ncv, G, &mo, out,
                        err);
  }
  wg__free(al, par);
  return st;
}

/* ---- grids ---------------------------------------------------------------- */

WG__PRIV double wg__grid_param(double a, double b, int i, int n,
                               int periodic) {
  return a + (b - a) * (double)i / (double)(periodic ? n : n - 1);
}

WGDEF wg_status wg_mesh_grid(wg_surface_fn f, void *user,
                             const wg_grid_options *g, wg_mesh **out,
                             wg_error *err) {
  wg_allocator a;
  double *pos;
  int *quads, nu, nv, cu, cv, i, j, q = 0;
  wg_status s;
  if (!f || !g || !out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "NULL surface, grid or out");
  if (!wg__resolve_allocator(&g->allocator, &a))
    return wg__fail_allocator(err, NULL, "grid");
  nu = g->nu;
  nv = g->nv;
  if (nu < (g->periodic_u ? 3 : 2) || nv < (g->periodic_v ? 3 : 2))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "grid %d x %d too small (>= 2 per direction, >= 3 when "
                    "periodic)",
                    nu, nv);
  if (nu > 0x7fffffff / 4 / nv)
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1,
                    "grid %d x %d too large", nu, nv);
  cu = g->periodic_u ? nu : nu - 1;
  cv = g->periodic_v ? nv : nv - 1;
  pos = WG__ALLOC(&a, double, 3 * (size_t)nu * (size_t)nv);
  quads = WG__ALLOC(&a, int, 4 * (size_t)cu * (size_t)cv);
  if (!pos || !quads) {
    wg__free(&a, pos);
    wg__free(&a, quads);
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  }
  for (j = 0; j < nv; j++)
    for (i = 0; i < nu; i++)
      f(wg__grid_param(g->u0, g->u1, i, nu, g->periodic_u),
        wg__grid_param(g->v0, g->v1, j, nv, g->periodic_v), user,
        pos + 3 * ((size_t)j * nu + i));
  for (j = 0; j < cv; j++)
    for (i = 0; i < cu; i++) {
      int i1 = (i + 1) % nu, j1 = (j + 1) % nv;
      quads[q++] = j * nu + i;
      quads[q++] = j * nu + i1;
      quads[q++] = j1 * nu + i1;
      quads[q++] = j1 * nu + i;
    }
  {
    wg_mesh_options d;
    memset(&d, 0, sizeof d);
    d.allocator = a;
    s = wg_mesh_create_quads(pos, nu * nv, quads, cu * cv, &d, out, err);
  }
  wg__free(&a, pos);
  wg__free(&a, quads);
  return s;
}

/* ---- built-in surfaces ---------------------------------------------------- */

WG__PRIV double wg__surface_a(const void *user, double def) {
  const wg_surface_params *p = (const wg_surface_params *)user;
  return (p && p->a != 0.0) ? p->a : def;
}
WG__PRIV double wg__surface_b(const void *user, double def) {
  const wg_surface_params *p = (const wg_surface_params *)user;
  return (p && p->b != 0.0) ? p->b : def;
}
/* profile(t) = (rho, z); the unit cylinder when none is given. */
WG__PRIV void wg__surface_profile(const void *user, double t, double rz[2]) {
  const wg_surface_params *p = (const wg_surface_params *)user;
  if (p && p->profile) {
    p->profile(t, p->profile_user, rz);
    return;
  }
  rz[0] = 1.0;
  rz[1] = t;
}

WGDEF void wg_surface_sphere(double u, double v, void *user, double out[3]) {
  double a = wg__surface_a(user, 1.0);
  out[0] = a * cos(v) * cos(u);
  out[1] = a * cos(v) * sin(u);
  out[2] = a * sin(v);
}

WGDEF void wg_surface_torus(double u, double v, void *user, double out[3]) {
  double R = wg__surface_a(user, 2.0), r = wg__surface_b(user, 1.0);
  out[0] = (R + r * cos(v)) * cos(u);
  out[1] = (R + r * cos(v)) * sin(u);
  out[2] = r * sin(v);
}

WGDEF void wg_surface_revolution(double u, double v, void *user,
                                 double out[3]) {
  double rz[2];
  wg__surface_profile(user, v, rz);
  out[0] = rz[0] * cos(u);
  out[1] = rz[0] * sin(u);
  out[2] = rz[1];
}

WGDEF void wg_surface_helical(double u, double v, void *user, double out[3]) {
  double rise = wg__surface_a(user, 1.0);
  wg_surface_revolution(u, v, user, out);
  out[2] += rise * u / (2.0 * 3.14159265358979323846);
}

WGDEF void wg_surface_helicoid(double u, double v, void *user, double out[3]) {
  double rise = wg__surface_a(user, 1.0);
  out[0] = v * cos(u);
  out[1] = v * sin(u);
  out[2] = rise * u / (2.0 * 3.14159265358979323846);
}

WGDEF void wg_surface_catenoid(double u, double v, void *user, double out[3]) {
  double a = wg__surface_a(user, 1.0), rho = a * cosh(v / a);
  out[0] = rho * cos(u);
  out[1] = rho * sin(u);
  out[2] = v;
}

/* Enneper's minimal surface (e.g. do Carmo, Differential Geometry of Curves
 * and Surfaces, sec. 3-5, Example 4). */
WGDEF void wg_surface_enneper(double u, double v, void *user, double out[3]) {
  double a = wg__surface_a(user, 1.0);
  out[0] = a * (u - u * u * u / 3.0 + u * v * v);
  out[1] = a * (v - v * v * v / 3.0 + v * u * u);
  out[2] = a * (u * u - v * v);
}

/* ---- cube sphere ------------------------------------------------------------ */

/* Lattice point (i, j, k) in [0, n]^3 of cube face `face` at grid (a, b):
 * the face's fixed axis and the two running axes, ordered so that
 * u x v points outward. */
WG__PRIV void wg__cube_lattice(int face, int n, int a, int b, int c[3]) {
  static const int axis[6][3] = {/* fixed, u, v */
                                 {0, 1, 2}, {0, 2, 1}, {1, 2, 0},
                                 {1, 0, 2}, {2, 0, 1}, {2, 1, 0}};
  c[axis[face][0]] = (face % 2 == 0) ? n : 0;
  c[axis[face][1]] = a;
  c[axis[face][2]] = b;
}

typedef struct wg__cube_key {
  long long key;
  int local;
} wg__cube_key;

static int wg__cube_key_cmp(const void *pa, const void *pb) {
  const wg__cube_key *a = (const wg__cube_key *)pa;
  const wg__cube_key *b = (const wg__cube_key *)pb;
  if (a->key != b->key) return a->key < b->key ? -1 : 1;
  return a->local < b->local ? -1 : (a->local > b->local);
}

WGDEF wg_status wg_mesh_cube_sphere(int n, double radius,
                                    const wg_mesh_options *desc, wg_mesh **out,
                                    wg_error *err) {
  wg_allocator a;
  wg__cube_key *keys = NULL;
  int *id = NULL, *quads = NULL;
  double *pos = NULL;
  int per, local, f, i, j, nv = 0, q = 0, c[3];
  wg_status s = wg__mesh_options_resolve(desc, &a, err);
  if (s != WG_OK) return s;
  if (n < 1 || !out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "cube sphere needs n >= 1 and out (n = %d)", n);
  if (n > 9000)
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1,
                    "cube sphere n = %d too large", n);
  if (radius == 0.0) radius = 1.0;
  per = (n + 1) * (n + 1);
  keys = WG__ALLOC(&a, wg__cube_key, 6 * (size_t)per);
  id = WG__ALLOC(&a, int, 6 * (size_t)per);
  pos = WG__ALLOC(&a, double, 3 * 6 * (size_t)per);
  quads = WG__ALLOC(&a, int, 4 * 6 * (size_t)n * (size_t)n);
  if (!keys || !id || !pos || !quads) {
    s = wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
    goto done;
  }
  /* weld the faces' grid points by their lattice point */
  for (f = 0; f < 6; f++)
    for (j = 0; j <= n; j++)
      for (i = 0; i <= n; i++) {
        local = f * per + j * (n + 1) + i;
        wg__cube_lattice(f, n, i, j, c);
        keys[local].key =
            ((long long)c[2] * (n + 1) + c[1]) * (long long)(n + 1) + c[0];
        keys[local].local = local;
      }
  qsort(keys, 6 * (size_t)per, sizeof *keys, wg__cube_key_cmp);
  for (i = 0; i < 6 * per; i++) {
    if (i == 0 || keys[i].key != keys[i - 1].key) {
      long long k = keys[i].key;
      double p[3];
      int t;
      p[0] = (double)(k % (n + 1));
      p[1] = (double)((k / (n + 1)) % (n + 1));
      p[2] = (double)(k / ((long long)(n + 1) * (n + 1)));
      for (t = 0; t < 3; t++)
        p[t] = tan(0.78539816339744831 * (2.0 * p[t] / n - 1.0));
      wg__normalize3(p);
      for (t = 0; t < 3; t++) pos[3 * nv + t] = radius * p[t];
      nv++;
    }
    id[keys[i].local] = nv - 1;
  }
  for (f = 0; f < 6; f++)
    for (j = 0; j < n; j++)
      for (i = 0; i < n; i++) {
        int base = f * per + j * (n + 1) + i;
        quads[q++] = id[base];
        quads[q++] = id[base + 1];
        quads[q++] = id[base + n + 2];
        quads[q++] = id[base + n + 1];
      }
  {
    wg_mesh_options d;
    memset(&d, 0, sizeof d);
    d.allocator = a;
    s = wg_mesh_create_quads(pos, nv, quads, 6 * n * n, &d, out, err);
  }
done:
  wg__free(&a, keys);
  wg__free(&a, id);
  wg__free(&a, pos);
  wg__free(&a, quads);
  return s;
}

/* ---- statistics ------------------------------------------------------------ */

WGDEF int wg_mesh_vertex_is_irregular(const wg_mesh *m, int v) {
  int val = wg_mesh_vertex_valence(m, v);
  if (val <= 0) return 0;
  if (wg_mesh_vertex_is_boundary(m, v)) return val != 2 && val != 3;
  return val != 4;
}

WGDEF void wg_mesh_get_stats(const wg_mesh *m, wg_mesh_stats *s) {
  int f, v, e, k;
  double sum = 0.0;
  memset(s, 0, sizeof *s);
  if (!m) return;
  s->vertices = m->num_vertices;
  s->faces = m->num_faces;
  s->edges = m->num_edges;
  s->halfedges = m->num_halfedges;
  s->boundary_loops = m->num_boundary_loops;
  s->isolated_vertices = m->num_isolated_vertices;
  s->euler_characteristic = m->num_vertices - m->num_edges + m->num_faces;
  s->skipped_statements = m->num_skipped_statements;
  s->first_skipped_line = m->first_skipped_line;
  for (f = 0; f < m->num_faces; f++) {
    int n = wg_mesh_face_size(m, f);
    s->face_size_count[n < WG_MESH_STATS_FACE_SIZES ? n
                                                    : WG_MESH_STATS_FACE_SIZES]++;
    if (n > s->max_face_size) s->max_face_size = n;
    if (n == 3) s->triangles++;
    else if (n == 4) s->quads++;
    else s->other_faces++;
  }
  for (v = 0; v < m->num_vertices; v++) {
    const double *p = m->positions + 3 * v;
    int b = wg_mesh_vertex_is_boundary(m, v);
    s->boundary_vertices += b;
    if (wg_mesh_vertex_is_irregular(m, v)) {
      s->irregular_vertices++;
      if (b) s->irregular_boundary++;
      else s->irregular_interior++;
    }
    for (k = 0; k < 3; k++) {
      if (v == 0 || p[k] < s->bbox_min[k]) s->bbox_min[k] = p[k];
      if (v == 0 || p[k] > s->bbox_max[k]) s->bbox_max[k] = p[k];
    }
  }
  for (e = 0; e < m->num_edges; e++) {
    int h = m->edge_halfedge[e];
    double d[3], len;
    wg__sub3(d, m->positions + 3 * m->face_vertices[h],
             m->positions + 3 * wg_mesh_halfedge_target(m, h));
    len = wg__norm3(d);
    if (m->he_twin[h] < 0) s->boundary_edges++;
    if (e == 0 || len < s->edge_min) s->edge_min = len;
    if (e == 0 || len > s->edge_max) s->edge_max = len;
    sum += len;
  }
  if (m->num_edges > 0) s->edge_mean = sum / (double)m->num_edges;
}

/* ---- correctly rounded decimal to double -------------------------------------
 * Exact big-integer arithmetic, so the result is the double nearest to the
 * decimal value (ties to even) whatever the C library and the locale:
 * value = D * 10^e as the fraction N / M; q = floor(N / (M 2^k)) with k
 * chosen so q has 55 or 56 bits (k >= -1076 for subnormals); the bits
 * beyond the 53 kept (at least 2) and whether the remainder is zero
 * decide the rounding (Clinger, "How to read floating point numbers
 * accurately", PLDI 1990, sec. 2, with the division done exactly).
 * Short inputs take Clinger's fast path: D < 10^15 and |e| <= 22 are exact
 * doubles, so one correctly rounded IEEE multiplication or division gives
 * the answer (this needs FLT_EVAL_METHOD 0, i.e. no x87 extended
 * precision; with it the big-integer path is used for everything). */
WG__PRIV int wg__is_digit(char c) { return c >= '0' && c <= '9'; }

#define WG__BIG_WORDS 128
typedef struct wg__big {
  int n;                      /* words in use; w[n-1] != 0 unless n == 0 */
  uint32_t w[WG__BIG_WORDS];  /* little-endian */
} wg__big;

WG__PRIV void wg__big_trim(wg__big *b) {
  while (b->n > 0 && b->w[b->n - 1] == 0) b->n--;
}
/* Copy only the words in use (the struct is 0.5 KB). */
WG__PRIV void wg__big_copy(wg__big *dst, const wg__big *src) {
  dst->n = src->n;
  if (src->n) memcpy(dst->w, src->w, (size_t)src->n * sizeof(uint32_t));
}
WG__PRIV void wg__big_mul_add(wg__big *b, uint32_t m, uint32_t add) {
  uint64_t carry = add;
  int i;
  for (i = 0; i < b->n; i++) {
    uint64_t x = (uint64_t)b->w[i] * m + carry;
    b->w[i] = (uint32_t)x;
    carry = x >> 32;
  }
  if (carry) {
    WG_ASSERT(b->n < WG__BIG_WORDS);
    b->w[b->n++] = (uint32_t)carry;
  }
}
WG__PRIV void wg__big_mul_pow10(wg__big *b, int e) {
  static const uint32_t p10[10] = {1,      10,      100,      1000,      10000,
                                   100000, 1000000, 10000000, 100000000,
                                   1000000000};
  for (; e >= 9; e -= 9) wg__big_mul_add(b, p10[9], 0);
  if (e > 0) wg__big_mul_add(b, p10[e], 0);
}
WG__PRIV void wg__big_shl(wg__big *b, int bits) {
  int words = bits / 32, r = bits % 32, i;
  if (b->n == 0) return;
  WG_ASSERT(b->n + words + 1 <= WG__BIG_WORDS);
  b->w[b->n + words] = 0;
  for (i = b->n - 1; i >= 0; i--) {
    uint64_t x = (uint64_t)b->w[i] << r;
    b->w[i + words + 1] |= (uint32_t)(x >> 32);
    b->w[i + words] = (uint32_t)x;
  }
  for (i = 0; i < words; i++) b->w[i] = 0;
  b->n += words + 1;
  wg__big_trim(b);
}
WG__PRIV void wg__big_shr1(wg__big *b) {
  int i;
  for (i = 0; i < b->n; i++)
    b->w[i] = (b->w[i] >> 1) | (i + 1 < b->n ? b->w[i + 1] << 31 : 0);
  wg__big_trim(b);
}
WG__PRIV int wg__big_cmp(const wg__big *a, const wg__big *b) {
  int i;
  if (a->n != b->n) return a->n < b->n ? -1 : 1;
  for (i = a->n - 1; i >= 0; i--)
    if (a->w[i] != b->w[i]) return a->w[i] < b->w[i] ? -1 : 1;
  return 0;
}
/* a -= b, a >= b */
WG__PRIV void wg__big_sub(wg__big *a, const wg__big *b) {
  int64_t borrow = 0;
  int i;
  for (i = 0; i < a->n; i++) {
    int64_t x = (int64_t)a->w[i] - (i < b->n ? (int64_t)b->w[i] : 0) - borrow;
    borrow = x < 0;
    a->w[i] = (uint32_t)(x + (borrow ? ((int64_t)1 << 32) : 0));
  }
  wg__big_trim(a);
}
WG__PRIV int wg__big_bitlen(const wg__big *b) {
  uint32_t top;
  int bits = 0;
  if (b->n == 0) return 0;
  top = b->w[b->n - 1];
  while (top) {
    bits++;
    top >>= 1;
  }
  return 32 * (b->n - 1) + bits;
}

/* floor(num / den) for a quotient below 2^56; num becomes the remainder. */
WG__PRIV uint64_t wg__big_div_small_quotient(wg__big *num, const wg__big *den) {
  wg__big d;
  uint64_t q = 0;
  int bit;
  wg__big_copy(&d, den);
  wg__big_shl(&d, 55);
  for (bit = 55; bit >= 0; bit--) {
    if (wg__big_cmp(num, &d) >= 0) {
      wg__big_sub(num, &d);
      q |= (uint64_t)1 << bit;
    }
    wg__big_shr1(&d);
  }
  return q;
}

/* D (the significant digits, no leading or trailing zeros, nd of them) *
 * 10^e10, correctly rounded; *overflow set when it rounds beyond DBL_MAX. */
WG__PRIV double wg__decimal_to_double(const char *digits, int nd, int e10,
                                      int *overflow) {
  static const double p10[23] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,
                                 1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                 1e12, 1e13, 1e14, 1e15, 1e16, 1e17,
                                 1e18, 1e19, 1e20, 1e21, 1e22};
  wg__big N, M, num, den;
  uint64_t q;
  int k, i, shift;
  *overflow = 0;
  if (nd == 0) return 0.0;
  if (nd - 1 + e10 >= 309) { /* >= 1e309 > DBL_MAX */
    *overflow = 1;
    return 0.0;
  }
  if (nd + e10 <= -324) return 0.0; /* < 1e-324 < 2^-1075: rounds to 0 */
#if defined(FLT_EVAL_METHOD) && FLT_EVAL_METHOD == 0
  if (nd <= 15 && e10 >= -22 && e10 <= 22) {
    uint64_t d = 0;
    for (i = 0; i < nd; i++) d = 10 * d + (uint64_t)(digits[i] - '0');
    return e10 >= 0 ? (double)d * p10[e10] : (double)d / p10[-e10];
  }
#else
  (void)p10;
#endif
  N.n = 0;
  for (i = 0; i < nd; i++) {
    if (N.n == 0) {
      N.n = 1;
      N.w[0] = (uint32_t)(digits[i] - '0');
    } else {
      wg__big_mul_add(&N, 10, (uint32_t)(digits[i] - '0'));
    }
  }
  M.n = 1;
  M.w[0] = 1;
  if (e10 >= 0) wg__big_mul_pow10(&N, e10);
  else wg__big_mul_pow10(&M, -e10);
  /* one division with at least 2 guard bits: q in (2^54, 2^56), or k at
   * its floor -1076 for subnormals */
  k = wg__big_bitlen(&N) - wg__big_bitlen(&M) - 55;
  if (k < -1076) k = -1076;
  wg__big_copy(&num, &N);
  wg__big_copy(&den, &M);
  if (k < 0) wg__big_shl(&num, -k);
  else wg__big_shl(&den, k);
  q = wg__big_div_small_quotient(&num, &den);
  for (shift = 0; (q >> shift) >= ((uint64_t)1 << 53); shift++) {
  }
  if (k + shift < -1074) shift = -1074 - k;
  {
    /* round half to even on the guard bits, the remainder as sticky bit */
    uint64_t low = q & (((uint64_t)1 << shift) - 1);
    uint64_t half = (uint64_t)1 << (shift - 1);
    q >>= shift;
    k += shift;
    if (low > half || (low == half && (num.n != 0 || (q & 1)))) q++;
  }
  if (q == ((uint64_t)1 << 53)) {
    q >>= 1;
    k++;
  }
  if (k > 1023 - 52) {
    *overflow = 1;
    return 0.0;
  }
  return ldexp((double)q, k);
}

/* Parse s[0..n) as [+-]digits[.digits][(e|E)[+-]digits] (or .digits):
 * WG_OK, WG_ERR_PARSE for anything else (hex, inf, nan, spaces, a comma),
 * WG_ERR_NONFINITE beyond the double range. The result is correctly
 * rounded and does not depend on the locale. */
WGDEF wg_status wg_parse_double(const char *s, size_t n, double *out) {
  char sig[800];
  size_t i = 0;
  int nd = 0, digits = 0, dexp = 0, neg = 0, frac = 0, overflow = 0, sticky = 0;
  long ex = 0;
  double v;
  if (!s || !out) return WG_ERR_INVALID_ARG;
  if (i < n && (s[i] == '+' || s[i] == '-')) neg = s[i++] == '-';
  for (; i < n; i++) {
    if (s[i] == '.' && !frac) {
      frac = 1;
      continue;
    }
    if (!wg__is_digit(s[i])) break;
    digits++;
    if (nd == 0 && s[i] == '0') { /* leading zero */
      if (frac) dexp--;
    } else if (nd < (int)sizeof sig) {
      sig[nd++] = s[i];
      if (frac) dexp--;
    } else {
      /* digits beyond the buffer only matter through whether any is
       * non-zero: a halfway point between doubles has at most 767
       * significant digits, so a sticky 1 in the last kept place rounds
       * the same way as the whole tail */
      if (!frac) dexp++;
      if (s[i] != '0') sticky = 1;
    }
  }
  if (sticky && sig[nd - 1] == '0') sig[nd - 1] = '1';
  if (!digits) return WG_ERR_PARSE;
  if (i < n && (s[i] == 'e' || s[i] == 'E')) {
    int eneg = 0, edigits = 0;
    i++;
    if (i < n && (s[i] == '+' || s[i] == '-')) eneg = s[i++] == '-';
    for (; i < n && wg__is_digit(s[i]); i++, edigits++)
      if (ex < 100000) ex = 10 * ex + (s[i] - '0');
    if (!edigits) return WG_ERR_PARSE;
    if (eneg) ex = -ex;
  }
  if (i != n) return WG_ERR_PARSE;
  while (nd > 0 && sig[nd - 1] == '0') {
    nd--;
    dexp++;
  }
  v = wg__decimal_to_double(sig, nd, (int)(ex + dexp), &overflow);
  if (overflow) return WG_ERR_NONFINITE;
  *out = neg ? -v : v;
  return WG_OK;
}

/* ---- text input: tokens, locale-independent numbers --------------------- */

typedef struct wg__text {
  const char *begin, *p, *end;
  long line;        /* physical line of p, 1-based */
  const char *name; /* file or buffer name for errors */
  int skipped;      /* OBJ statements skipped as unknown */
  long first_skipped_line;
} wg__text;

/* The current locale's decimal point, found by printing 0.5: printf
 * follows LC_NUMERIC, files always use '.'. */
WG__PRIV void wg__locale_point(char *dp, size_t cap, size_t *len) {
  char buf[32];
  int n = snprintf(buf, sizeof buf, "%.1f", 0.5);
  size_t k = (n >= 3 && (size_t)n < sizeof buf) ? (size_t)n - 2 : 0;
  if (k == 0 || k >= cap) {
    dp[0] = '.';
    *len = 1;
    return;
  }
  memcpy(dp, buf + 1, k);
  *len = k;
}

WG__PRIV void wg__text_init(wg__text *t, const char *data, size_t size,
                            const char *name) {
  t->begin = t->p = data;
  t->end = data + size;
  t->line = 1;
  t->name = name ? name : "<memory>";
  t->skipped = 0;
  t->first_skipped_line = 0;
}

/* Line of the end of input: the last line, not the empty one after the
 * final newline. */
WG__PRIV long wg__text_last_line(const wg__text *t) {
  if (t->p == t->end && t->p > t->begin && t->p[-1] == '\n' && t->line > 1)
    return t->line - 1;
  return t->line;
}

WG__PRIV int wg__is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

/* If q starts a line continuation (backslash, optional \r, newline), the
 * position after it; else NULL. */
WG__PRIV const char *wg__text_continuation(const wg__text *t, const char *q) {
  if (q >= t->end || *q != '\\') return NULL;
  q++;
  while (q < t->end && *q == '\r') q++;
  if (q < t->end && *q == '\n') return q + 1;
  return NULL;
}

/* Next token of the current (logical, when cont) line: its length, 0 at a
 * newline, a '#' comment or the end. The newline is not consumed. */
WG__PRIV size_t wg__text_token(wg__text *t, int cont, const char **tok) {
  const char *q;
  for (;;) {
    while (t->p < t->end && wg__is_blank(*t->p)) t->p++;
    if (cont && (q = wg__text_continuation(t, t->p)) != NULL) {
      t->p = q;
      t->line++;
      continue;
    }
    break;
  }
  if (t->p >= t->end || *t->p == '\n' || *t->p == '#') return 0;
  *tok = t->p;
  while (t->p < t->end && !wg__is_blank(*t->p) && *t->p != '\n' &&
         *t->p != '#' && !(cont && wg__text_continuation(t, t->p)))
    t->p++;
  return (size_t)(t->p - *tok);
}

/* Skip the rest of the line (its tokens and a comment) and the newline. */
WG__PRIV void wg__text_end_line(wg__text *t, int cont) {
  const char *tok;
  while (wg__text_token(t, cont, &tok) > 0) {
  }
  while (t->p < t->end && *t->p != '\n') t->p++;
  if (t->p < t->end) {
    t->p++;
    t->line++;
  }
}

/* Next token anywhere (OFF): skips newlines and comments. */
WG__PRIV size_t wg__text_token_any(wg__text *t, const char **tok) {
  for (;;) {
    size_t n = wg__text_token(t, 0, tok);
    if (n) return n;
    if (t->p >= t->end) return 0;
    wg__text_end_line(t, 0);
  }
}

WG__PRIV int wg__token_is(const char *tok, size_t n, const char *word) {
  size_t k = strlen(word);
  return n == k && memcmp(tok, word, k) == 0;
}

/* A token for a message: at most 40 characters, unprintables as '?'. */
WG__PRIV const char *wg__token_show(const char *tok, size_t n, char *buf,
                                    size_t cap) {
  size_t i;
  if (n > cap - 1) n = cap - 1;
  if (n > 40) n = 40;
  for (i = 0; i < n; i++)
    buf[i] = (tok[i] >= 32 && tok[i] < 127) ? tok[i] : '?';
  buf[n] = '\0';
  return buf;
}

WG__PRIV int wg__lower(char c) {
  return (c >= 'A' && c <= 'Z') ? c - 'A' + 'a' : c;
}
/* Case-insensitive: does tok[0..n) equal word, or start with it when
 * prefix is set? */
WG__PRIV int wg__token_is_ci(const char *tok, size_t n, const char *word,
                             int prefix) {
  size_t k = strlen(word), i;
  if (n < k || (!prefix && n != k)) return 0;
  for (i = 0; i < k; i++)
    if (wg__lower(tok[i]) != word[i]) return 0;
  return 1;
}

/* A decimal number token, with a message naming the problem. */
WG__PRIV wg_status wg__text_number(wg__text *t, const char *tok, size_t n,
                                   long line, double *out, wg_error *err) {
  char show[48];
  size_t i = 0;
  wg_status s;
  if (memchr(tok, '\0', n))
    return wg__fail(err, WG_ERR_PARSE, t->name, line, -1, "NUL byte");
  if (n > 255)
    return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                    "number of %lu characters (at most 255)",
                    (unsigned long)n);
  if (i < n && (tok[i] == '+' || tok[i] == '-')) i++;
  if (wg__token_is_ci(tok + i, n - i, "inf", 0) ||
      wg__token_is_ci(tok + i, n - i, "infinity", 0) ||
      wg__token_is_ci(tok + i, n - i, "nan", 1))
    return wg__fail(err, WG_ERR_NONFINITE, t->name, line, -1,
                    "'%s' is not a finite number",
                    wg__token_show(tok, n, show, sizeof show));
  s = wg_parse_double(tok, n, out);
  if (s == WG_ERR_NONFINITE)
    return wg__fail(err, WG_ERR_NONFINITE, t->name, line, -1,
                    "'%s' is beyond the range of double",
                    wg__token_show(tok, n, show, sizeof show));
  if (s != WG_OK)
    return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                    "'%s' is not a number",
                    wg__token_show(tok, n, show, sizeof show));
  return WG_OK;
}

/* A decimal integer: 1 ok, 0 bad syntax, 2 beyond int. */
WG__PRIV int wg__parse_int(const char *tok, size_t n, int *out) {
  size_t i = 0;
  int neg = 0, v = 0;
  if (i < n && (tok[i] == '+' || tok[i] == '-')) neg = tok[i++] == '-';
  if (i == n) return 0;
  for (; i < n; i++) {
    int d;
    if (!wg__is_digit(tok[i])) return 0;
    d = tok[i] - '0';
    if (v > (0x7fffffff - d) / 10) {
      for (; i < n; i++)
        if (!wg__is_digit(tok[i])) return 0;
      return 2;
    }
    v = 10 * v + d;
  }
  *out = neg ? -v : v;
  return 1;
}

/* ---- mesh under construction (readers) -------------------------------------- */

typedef struct wg__meshbuf {
  wg__buf pos;   /* double, 3 per vertex */
  wg__buf vline; /* long, line of each vertex */
  wg__buf off;   /* int, face offsets (starting with 0) */
  wg__buf fv;    /* int, corners */
  wg__buf fline; /* long, line of each face */
} wg__meshbuf;

WG__PRIV void wg__meshbuf_init(wg__meshbuf *b) {
  wg__buf_init(&b->pos, sizeof(double));
  wg__buf_init(&b->vline, sizeof(long));
  wg__buf_init(&b->off, sizeof(int));
  wg__buf_init(&b->fv, sizeof(int));
  wg__buf_init(&b->fline, sizeof(long));
}
WG__PRIV void wg__meshbuf_free(wg__meshbuf *b, const wg_allocator *a) {
  wg__buf_free(&b->pos, a);
  wg__buf_free(&b->vline, a);
  wg__buf_free(&b->off, a);
  wg__buf_free(&b->fv, a);
  wg__buf_free(&b->fline, a);
}
WG__PRIV int wg__meshbuf_vertices(const wg__meshbuf *b) {
  return (int)b->vline.len;
}

WG__PRIV wg_status wg__meshbuf_add_vertex(wg__meshbuf *b,
                                          const wg_allocator *a,
                                          const double xyz[3], long line,
                                          const wg__text *t, wg_error *err) {
  int k;
  if (b->vline.len >= (size_t)(0x7fffffff / 3 - 1))
    return wg__fail(err, WG_ERR_OVERFLOW, t->name, line, -1,
                    "too many vertices");
  if (!wg__buf_reserve(&b->pos, a, 3) || !wg__buf_push(&b->vline, a, &line))
    return wg__fail(err, WG_ERR_NOMEM, t->name, line, -1, "out of memory");
  for (k = 0; k < 3; k++) wg__buf_push(&b->pos, a, &xyz[k]);
  return WG_OK;
}

/* Start a face: pushes the initial 0 offset the first time. */
WG__PRIV wg_status wg__meshbuf_begin_face(wg__meshbuf *b,
                                          const wg_allocator *a, long line,
                                          const wg__text *t, wg_error *err) {
  int zero = 0;
  if (b->off.len == 0 && !wg__buf_push(&b->off, a, &zero))
    return wg__fail(err, WG_ERR_NOMEM, t->name, line, -1, "out of memory");
  if (!wg__buf_push(&b->fline, a, &line))
    return wg__fail(err, WG_ERR_NOMEM, t->name, line, -1, "out of memory");
  return WG_OK;
}
WG__PRIV wg_status wg__meshbuf_add_corner(wg__meshbuf *b,
                                          const wg_allocator *a, int v,
                                          long line, const wg__text *t,
                                          wg_error *err) {
  if (b->fv.len >= (size_t)0x7ffffffe)
    return wg__fail(err, WG_ERR_OVERFLOW, t->name, line, -1,
                    "too many face corners");
  if (!wg__buf_push(&b->fv, a, &v))
    return wg__fail(err, WG_ERR_NOMEM, t->name, line, -1, "out of memory");
  return WG_OK;
}
WG__PRIV wg_status wg__meshbuf_end_face(wg__meshbuf *b, const wg_allocator *a,
                                        long line, const wg__text *t,
                                        wg_error *err) {
  int n = (int)b->fv.len;
  if (!wg__buf_push(&b->off, a, &n))
    return wg__fail(err, WG_ERR_NOMEM, t->name, line, -1, "out of memory");
  return WG_OK;
}

/* Hand the arrays to the validating builder, with the lines of faces and
 * vertices so its errors name them. */
WG__PRIV wg_status wg__meshbuf_finish(wg__meshbuf *b, const wg_allocator *a,
                                      const wg__text *t, int base,
                                      wg_mesh **out, wg_error *err) {
  wg__mesh_src src;
  int zero = 0;
  int nv = wg__meshbuf_vertices(b);
  if (nv == 0)
    return wg__fail(err, WG_ERR_EMPTY, t->name, 0, -1,
                    "no vertices in the input");
  if (b->off.len == 0 && !wg__buf_push(&b->off, a, &zero))
    return wg__fail(err, WG_ERR_NOMEM, t->name, 0, -1, "out of memory");
  src.file = t->name;
  src.face_line = (const long *)b->fline.data;
  src.vertex_line = (const long *)b->vline.data;
  src.base = base;
  return wg__mesh_build((const double *)b->pos.data, nv,
                        (const int *)b->off.data, (const int *)b->fv.data,
                        (int)b->fline.len, a, &src, out, err);
}

/* ---- OBJ -------------------------------------------------------------------- */

WG__PRIV wg_status wg__obj_vertex(wg__text *t, wg__meshbuf *b,
                                  const wg_allocator *a, long line,
                                  wg_error *err) {
  double xyz[3];
  const char *tok;
  size_t n;
  int k;
  wg_status s;
  for (k = 0; k < 3; k++) {
    n = wg__text_token(t, 1, &tok);
    if (!n)
      return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                      "vertex with %d coordinates (3 needed)", k);
    s = wg__text_number(t, tok, n, line, &xyz[k], err);
    if (s != WG_OK) return s;
  }
  return wg__meshbuf_add_vertex(b, a, xyz, line, t, err);
}

/* One corner "v", "v/vt", "v//vn" or "v/vt/vn" to a 0-based vertex; the
 * texture and normal indices may be left empty ("v/", "v//", as some
 * exporters write). */
WG__PRIV wg_status wg__obj_corner(const wg__text *t, const char *tok,
                                  size_t n, int nv, long line, int *out,
                                  wg_error *err) {
  char show[48];
  size_t start[3], len[3], i;
  int parts = 1, k, idx = 0, r;
  start[0] = 0;
  if (memchr(tok, '\0', n))
    return wg__fail(err, WG_ERR_PARSE, t->name, line, -1, "NUL byte");
  for (i = 0; i < n; i++)
    if (tok[i] == '/') {
      if (parts == 3) goto bad;
      len[parts - 1] = i - start[parts - 1];
      start[parts++] = i + 1;
    }
  len[parts - 1] = n - start[parts - 1];
  if (len[0] == 0) goto bad;
  for (k = 1; k < parts; k++) {
    int dummy;
    if (len[k] == 0) continue; /* an empty vt or vn: v//vn, v/, v// */
    if (wg__parse_int(tok + start[k], len[k], &dummy) == 0) goto bad;
  }
  r = wg__parse_int(tok, len[0], &idx);
  if (r == 0) goto bad;
  if (r == 2 || idx == 0 || (idx < 0 && -(long)idx > (long)nv))
    return wg__fail(err, WG_ERR_INDEX_RANGE, t->name, line, -1,
                    "vertex index '%s' %s",
                    wg__token_show(tok, len[0], show, sizeof show),
                    idx == 0 && r == 1 ? "(OBJ indices start at 1)"
                    : r == 2           ? "is too large"
                                       : "reaches before the first vertex");
  *out = idx > 0 ? idx - 1 : nv + idx;
  return WG_OK;
bad:
  return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                  "'%s' is not a face corner (v, v/vt, v//vn or v/vt/vn)",
                  wg__token_show(tok, n, show, sizeof show));
}

WG__PRIV wg_status wg__obj_face(wg__text *t, wg__meshbuf *b,
                                const wg_allocator *a, long line,
                                wg_error *err) {
  const char *tok;
  size_t n;
  wg_status s = wg__meshbuf_begin_face(b, a, line, t, err);
  while (s == WG_OK && (n = wg__text_token(t, 1, &tok)) > 0) {
    int v = -1;
    s = wg__obj_corner(t, tok, n, wg__meshbuf_vertices(b), line, &v, err);
    if (s == WG_OK) s = wg__meshbuf_add_corner(b, a, v, line, t, err);
  }
  if (s == WG_OK) s = wg__meshbuf_end_face(b, a, line, t, err);
  return s;
}

WG__PRIV int wg__obj_in(const char *tok, size_t n, const char *const *words,
                        size_t count) {
  size_t i;
  for (i = 0; i < count; i++)
    if (wg__token_is(tok, n, words[i])) return 1;
  return 0;
}

/* Statements that carry no surface geometry: accepted and ignored
 * (texture/normal data, grouping, materials, display, loose lines and
 * points). */
WG__PRIV int wg__obj_ignored(const char *tok, size_t n) {
  static const char *const words[] = {
      "o",      "g",        "s",        "usemtl",     "mtllib",    "vn",
      "vt",     "vp",       "l",        "p",          "mg",        "lod",
      "bevel",  "c_interp", "d_interp", "shadow_obj", "trace_obj", "maplib",
      "usemap"};
  return wg__obj_in(tok, n, words, sizeof words / sizeof words[0]);
}

/* Free-form geometry and external commands: surfaces we cannot read, so
 * the file is refused rather than silently read without them. */
WG__PRIV int wg__obj_unsupported(const char *tok, size_t n) {
  static const char *const words[] = {
      "cstype", "deg",  "bmat", "step", "curv", "curv2", "surf", "parm",
      "trim",   "hole", "scrv", "sp",   "end",  "con",   "call", "csh"};
  return wg__obj_in(tok, n, words, sizeof words / sizeof words[0]);
}

WG__PRIV wg_status wg__obj_parse(wg__text *t, wg__meshbuf *b,
                                 const wg_allocator *a, wg_error *err) {
  while (t->p < t->end) {
    const char *tok;
    char show[48];
    long line = t->line;
    size_t n = wg__text_token(t, 1, &tok);
    wg_status s = WG_OK;
    if (n == 0) {
      if (t->p < t->end && *t->p == '\0')
        return wg__fail(err, WG_ERR_PARSE, t->name, t->line, -1, "NUL byte");
    } else if (memchr(tok, '\0', n)) {
      return wg__fail(err, WG_ERR_PARSE, t->name, line, -1, "NUL byte");
    } else if (wg__token_is(tok, n, "v")) {
      s = wg__obj_vertex(t, b, a, line, err);
    } else if (wg__token_is(tok, n, "f")) {
      s = wg__obj_face(t, b, a, line, err);
    } else if (wg__obj_unsupported(tok, n)) {
      return wg__fail(err, WG_ERR_UNSUPPORTED, t->name, line, -1,
                      "OBJ statement '%s' (free-form geometry or a command) "
                      "is not supported",
                      wg__token_show(tok, n, show, sizeof show));
    } else if (!wg__obj_ignored(tok, n)) {
      /* an unknown statement: skipped and counted (wg info reports it) */
      if (t->skipped++ == 0) t->first_skipped_line = line;
    }
    if (s != WG_OK) return s;
    wg__text_end_line(t, 1);
  }
  return WG_OK;
}

/* A format's parser: fills b from t; *base is its index base (OBJ 1,
 * OFF as detected, PLY and STL 0). */
typedef wg_status (*wg__parse_fn)(wg__text *t, wg__meshbuf *b,
                                  const wg_allocator *a,
                                  const wg_mesh_options *desc, int *base,
                                  wg_error *err);

/* The readers' common frame: the options resolved, the arguments checked,
 * the data parsed into a meshbuf and handed to the validating builder; the
 * statements an OBJ reader skipped are recorded on the mesh. */
WG__PRIV wg_status wg__read_mesh_with(wg__parse_fn parse, const char *data,
                                      size_t size, const char *name,
                                      const wg_mesh_options *desc, wg_mesh **out,
                                      wg_error *err) {
  wg_allocator a;
  wg__text t;
  wg__meshbuf b;
  int base = 0;
  wg_status s = wg__mesh_options_resolve(desc, &a, err);
  if (s != WG_OK) return s;
  if (!out || (!data && size))
    return wg__fail(err, WG_ERR_INVALID_ARG, name, 0, -1, "NULL data or out");
  wg__text_init(&t, data, size, name);
  wg__meshbuf_init(&b);
  s = parse(&t, &b, &a, desc, &base, err);
  if (s == WG_OK) s = wg__meshbuf_finish(&b, &a, &t, base, out, err);
  if (s == WG_OK) {
    (*out)->num_skipped_statements = t.skipped;
    (*out)->first_skipped_line = t.first_skipped_line;
  }
  wg__meshbuf_free(&b, &a);
  return s;
}

WG__PRIV wg_status wg__obj_reader(wg__text *t, wg__meshbuf *b,
                                  const wg_allocator *a,
                                  const wg_mesh_options *desc, int *base,
                                  wg_error *err) {
  (void)desc;
  *base = 1;
  return wg__obj_parse(t, b, a, err);
}

WGDEF wg_status wg_mesh_read_obj_memory(const char *data, size_t size,
                                        const char *name,
                                        const wg_mesh_options *desc,
                                        wg_mesh **out, wg_error *err) {
  return wg__read_mesh_with(wg__obj_reader, data, size, name, desc, out, err);
}

/* ---- OFF -------------------------------------------------------------------- */

/* Next OFF token as a number / an integer, failing at the end of input. */
WG__PRIV wg_status wg__off_need(wg__text *t, const char *what, long *line,
                                const char **tok, size_t *n, wg_error *err) {
  *n = wg__text_token_any(t, tok);
  *line = t->line;
  if (*n == 0) {
    *line = wg__text_last_line(t);
    return wg__fail(err, WG_ERR_PARSE, t->name, *line, -1,
                    "input ends where %s was expected", what);
  }
  if (memchr(*tok, '\0', *n))
    return wg__fail(err, WG_ERR_PARSE, t->name, t->line, -1, "NUL byte");
  return WG_OK;
}
WG__PRIV wg_status wg__off_int(wg__text *t, const char *what, long *line,
                               int *out, wg_error *err) {
  const char *tok;
  char show[48];
  size_t n;
  int r;
  wg_status s = wg__off_need(t, what, line, &tok, &n, err);
  if (s != WG_OK) return s;
  r = wg__parse_int(tok, n, out);
  if (r == 1 && *out >= 0) return WG_OK;
  return wg__fail(err, r == 2 ? WG_ERR_OVERFLOW : WG_ERR_PARSE, t->name,
                  *line, -1, "'%s' is not a valid %s",
                  wg__token_show(tok, n, show, sizeof show), what);
}

WG__PRIV wg_status wg__off_header(wg__text *t, int *nv, int *nf,
                                  long *count_line, wg_error *err) {
  const char *tok;
  char show[48];
  size_t n;
  long line;
  wg_status s = wg__off_need(t, "the keyword OFF", &line, &tok, &n, err);
  if (s != WG_OK) return s;
  if (!wg__token_is(tok, n, "OFF") && !wg__token_is(tok, n, "COFF") &&
      !wg__token_is(tok, n, "NOFF") && !wg__token_is(tok, n, "CNOFF"))
    return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                    "'%s' where the keyword OFF was expected",
                    wg__token_show(tok, n, show, sizeof show));
  s = wg__off_int(t, "vertex count", &line, nv, err);
  if (s == WG_OK) s = wg__off_int(t, "face count", &line, nf, err);
  *count_line = line;
  if (s == WG_OK) wg__text_end_line(t, 0); /* the edge count, if any */
  return s;
}

/* 1-based when the largest index is num_vertices and none is 0: tools in
 * the wild write both. */
WG__PRIV int wg__off_fix_base(wg__meshbuf *b) {
  int *fv = (int *)b->fv.data, nv = wg__meshbuf_vertices(b), lo, hi;
  size_t i, n = b->fv.len;
  if (n == 0) return 0;
  lo = hi = fv[0];
  for (i = 1; i < n; i++) {
    if (fv[i] < lo) lo = fv[i];
    if (fv[i] > hi) hi = fv[i];
  }
  if (hi != nv || lo < 1) return 0;
  for (i = 0; i < n; i++) fv[i]--;
  return 1;
}

WG__PRIV wg_status wg__off_parse(wg__text *t, wg__meshbuf *b,
                                 const wg_allocator *a, int *base,
                                 wg_error *err) {
  int nv, nf, i, k;
  long line;
  wg_status s = wg__off_header(t, &nv, &nf, &line, err);
  if (s != WG_OK) return s;
  if (nv == 0)
    return wg__fail(err, WG_ERR_EMPTY, t->name, line, -1,
                    "the OFF header declares no vertices");
  for (i = 0; i < nv && s == WG_OK; i++) {
    double xyz[3];
    long first = 0;
    for (k = 0; k < 3 && s == WG_OK; k++) {
      const char *tok;
      size_t n;
      s = wg__off_need(t, "a vertex coordinate", &line, &tok, &n, err);
      if (s == WG_OK) s = wg__text_number(t, tok, n, line, &xyz[k], err);
      if (k == 0) first = line;
    }
    if (s == WG_OK) s = wg__meshbuf_add_vertex(b, a, xyz, first, t, err);
    wg__text_end_line(t, 0); /* colours, normals */
  }
  for (i = 0; i < nf && s == WG_OK; i++) {
    int size = 0, v = 0;
    long first;
    s = wg__off_int(t, "face size", &first, &size, err);
    if (s == WG_OK) s = wg__meshbuf_begin_face(b, a, first, t, err);
    for (k = 0; k < size && s == WG_OK; k++) {
      s = wg__off_int(t, "vertex index", &line, &v, err);
      if (s == WG_OK) s = wg__meshbuf_add_corner(b, a, v, line, t, err);
    }
    if (s == WG_OK) s = wg__meshbuf_end_face(b, a, first, t, err);
    wg__text_end_line(t, 0); /* colours */
  }
  if (s == WG_OK) *base = wg__off_fix_base(b);
  return s;
}

WG__PRIV wg_status wg__off_reader(wg__text *t, wg__meshbuf *b,
                                  const wg_allocator *a,
                                  const wg_mesh_options *desc, int *base,
                                  wg_error *err) {
  (void)desc;
  return wg__off_parse(t, b, a, base, err);
}

WGDEF wg_status wg_mesh_read_off_memory(const char *data, size_t size,
                                        const char *name,
                                        const wg_mesh_options *desc,
                                        wg_mesh **out, wg_error *err) {
  return wg__read_mesh_with(wg__off_reader, data, size, name, desc, out, err);
}

/* ---- PLY (Turk 1994, "The PLY polygon file format"; the header grammar as
 * Paul Bourke's description of it) --------------------------------------------
 * Header: "ply", "format ascii|binary_little_endian|binary_big_endian
 * 1.0", comments, then per element "element NAME COUNT" and its
 * "property TYPE NAME" / "property list COUNTTYPE ITEMTYPE NAME" lines,
 * "end_header". The vertex element's x, y, z (any numeric type) and the
 * face element's vertex_indices (or vertex_index) list are read; every
 * other element and property (colours, normals, texture coordinates,
 * edges, materials) is read past. */

#define WG__PLY_MAX_PROPS 64
#define WG__PLY_MAX_ELEMS 16

enum { WG__PLY_ASCII = 0, WG__PLY_LE = 1, WG__PLY_BE = 2 };
enum { WG__PLY_OTHER = 0, WG__PLY_X, WG__PLY_Y, WG__PLY_Z, WG__PLY_INDICES };

typedef struct wg__ply_prop {
  int type;       /* scalar type: size in bytes, negative for float types */
  int count_type; /* list: the count's type, 0 for a scalar property */
  int is_signed;  /* of type (integer types) */
  int role;       /* WG__PLY_X .. WG__PLY_INDICES */
} wg__ply_prop;

typedef struct wg__ply_elem {
  int kind; /* 0 other, 1 vertex, 2 face */
  long count;
  int num_props;
  long line;
  wg__ply_prop props[WG__PLY_MAX_PROPS];
} wg__ply_elem;

typedef struct wg__ply {
  int format, num_elems;
  wg__ply_elem elems[WG__PLY_MAX_ELEMS];
} wg__ply;

/* A PLY type name: its size (negative for float and double), 0 if
 * unknown; *is_signed for the integer types. */
WG__PRIV int wg__ply_type(const char *tok, size_t n, int *is_signed) {
  static const struct {
    const char *name;
    int size, is_signed;
  } types[] = {{"char", 1, 1},   {"int8", 1, 1},     {"uchar", 1, 0},
               {"uint8", 1, 0},  {"short", 2, 1},    {"int16", 2, 1},
               {"ushort", 2, 0}, {"uint16", 2, 0},   {"int", 4, 1},
               {"int32", 4, 1},  {"uint", 4, 0},     {"uint32", 4, 0},
               {"float", -4, 1}, {"float32", -4, 1}, {"double", -8, 1},
               {"float64", -8, 1}};
  size_t i;
  for (i = 0; i < sizeof types / sizeof types[0]; i++)
    if (wg__token_is(tok, n, types[i].name)) {
      *is_signed = types[i].is_signed;
      return types[i].size;
    }
  return 0;
}

/* One "property ..." line of element e. */
WG__PRIV wg_status wg__ply_property(wg__text *t, wg__ply_elem *e, long line,
                                    wg_error *err) {
  const char *tok;
  char show[48];
  size_t n = wg__text_token(t, 0, &tok);
  wg__ply_prop *p;
  int sgn = 0;
  if (e->num_props == WG__PLY_MAX_PROPS)
    return wg__fail(err, WG_ERR_UNSUPPORTED, t->name, line, -1,
                    "more than %d properties in one element",
                    WG__PLY_MAX_PROPS);
  p = &e->props[e->num_props++];
  memset(p, 0, sizeof *p);
  if (n && wg__token_is(tok, n, "list")) {
    n = wg__text_token(t, 0, &tok);
    p->count_type = n ? wg__ply_type(tok, n, &sgn) : 0;
    if (p->count_type <= 0)
      return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                      "'%s' is not an integer type for a list count",
                      n ? wg__token_show(tok, n, show, sizeof show) : "");
    n = wg__text_token(t, 0, &tok);
  }
  p->type = n ? wg__ply_type(tok, n, &p->is_signed) : 0;
  if (!p->type)
    return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                    "'%s' is not a PLY type",
                    n ? wg__token_show(tok, n, show, sizeof show) : "");
  n = wg__text_token(t, 0, &tok);
  if (!n)
    return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                    "property without a name");
  if (e->kind == 1 && !p->count_type)
    p->role = wg__token_is(tok, n, "x")   ? WG__PLY_X
              : wg__token_is(tok, n, "y") ? WG__PLY_Y
              : wg__token_is(tok, n, "z") ? WG__PLY_Z
                                          : WG__PLY_OTHER;
  if (e->kind == 2 && p->count_type && p->type > 0 &&
      (wg__token_is(tok, n, "vertex_indices") ||
       wg__token_is(tok, n, "vertex_index")))
    p->role = WG__PLY_INDICES;
  return WG_OK;
}

/* One "element NAME COUNT" line. */
WG__PRIV wg_status wg__ply_element(wg__text *t, wg__ply *ply, long line,
                                   wg_error *err) {
  const char *tok, *name;
  char show[48];
  size_t n, nn = wg__text_token(t, 0, &name);
  wg__ply_elem *e;
  int count = 0, r;
  if (ply->num_elems == WG__PLY_MAX_ELEMS)
    return wg__fail(err, WG_ERR_UNSUPPORTED, t->name, line, -1,
                    "more than %d elements", WG__PLY_MAX_ELEMS);
  n = nn ? wg__text_token(t, 0, &tok) : 0;
  r = n ? wg__parse_int(tok, n, &count) : 0;
  if (r != 1 || count < 0)
    return wg__fail(err, r == 2 ? WG_ERR_OVERFLOW : WG_ERR_PARSE, t->name,
                    line, -1, "element '%s' without a valid count",
                    nn ? wg__token_show(name, nn, show, sizeof show) : "");
  e = &ply->elems[ply->num_elems++];
  memset(e, 0, sizeof *e);
  e->kind = wg__token_is(name, nn, "vertex") ? 1
            : wg__token_is(name, nn, "face") ? 2
                                              : 0;
  e->count = count;
  e->line = line;
  return WG_OK;
}

/* The header up to and including end_header; t is left after it. */
WG__PRIV wg_status wg__ply_header(wg__text *t, wg__ply *ply, wg_error *err) {
  const char *tok;
  char show[48];
  size_t n;
  long line;
  wg_status s = WG_OK;
  memset(ply, 0, sizeof *ply);
  ply->format = -1;
  n = wg__text_token(t, 0, &tok);
  if (!wg__token_is(tok, n, "ply"))
    return wg__fail(err, WG_ERR_PARSE, t->name, 1, -1,
                    "a PLY file starts with the line 'ply'");
  wg__text_end_line(t, 0);
  for (;;) {
    line = t->line;
    if (t->p >= t->end)
      return wg__fail(err, WG_ERR_PARSE, t->name, wg__text_last_line(t), -1,
                      "the PLY header has no end_header");
    n = wg__text_token(t, 0, &tok);
    if (n && wg__token_is(tok, n, "end_header")) break;
    if (!n || wg__token_is(tok, n, "comment") ||
        wg__token_is(tok, n, "obj_info")) {
      /* blank, comment or information line */
    } else if (wg__token_is(tok, n, "format")) {
      n = wg__text_token(t, 0, &tok);
      ply->format = wg__token_is(tok, n, "ascii") ? WG__PLY_ASCII
                    : wg__token_is(tok, n, "binary_little_endian") ? WG__PLY_LE
                    : wg__token_is(tok, n, "binary_big_endian") ? WG__PLY_BE
                                                                 : -2;
      if (ply->format == -2)
        return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                        "unknown PLY format '%s'",
                        wg__token_show(tok, n, show, sizeof show));
    } else if (wg__token_is(tok, n, "element")) {
      s = wg__ply_element(t, ply, line, err);
    } else if (wg__token_is(tok, n, "property")) {
      if (ply->num_elems == 0)
        return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                        "property before any element");
      s = wg__ply_property(t, &ply->elems[ply->num_elems - 1], line, err);
    } else {
      return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                      "unknown PLY header line '%s'",
                      wg__token_show(tok, n, show, sizeof show));
    }
    if (s != WG_OK) return s;
    wg__text_end_line(t, 0);
  }
  /* the data start after end_header's line: one newline (\n or \r\n) */
  while (t->p < t->end && *t->p != '\n') t->p++;
  if (t->p < t->end) {
    t->p++;
    t->line++;
  }
  if (ply->format < 0)
    return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                    "the PLY header has no format line");
  return WG_OK;
}

/* Next value of PLY type `type` (sign is_signed) from the body: a token of
 * an ASCII file or the bytes of a binary one. */
WG__PRIV wg_status wg__ply_value(wg__text *t, int format, int type,
                                 int is_signed, double *out, wg_error *err) {
  unsigned char b[8];
  int size = type < 0 ? -type : type, i;
  if (format == WG__PLY_ASCII) {
    const char *tok;
    size_t n = wg__text_token_any(t, &tok);
    if (!n)
      return wg__fail(err, WG_ERR_PARSE, t->name, wg__text_last_line(t), -1,
                      "the PLY data end early");
    return wg__text_number(t, tok, n, t->line, out, err);
  }
  if ((size_t)(t->end - t->p) < (size_t)size)
    return wg__fail(err, WG_ERR_PARSE, t->name, 0, -1,
                    "the PLY data end early (at byte %lu)",
                    (unsigned long)(t->p - t->begin));
  for (i = 0; i < size; i++) /* to little-endian order */
    b[i] = (unsigned char)t->p[format == WG__PLY_LE ? i : size - 1 - i];
  t->p += size;
  if (type == -4) {
    float f;
    memcpy(&f, b, 4);
    *out = f;
  } else if (type == -8) {
    memcpy(out, b, 8);
  } else {
    uint32_t u = 0;
    for (i = size - 1; i >= 0; i--) u = (u << 8) | b[i];
    if (is_signed && size < 4 && (u >> (8 * size - 1)))
      *out = (double)u - (double)(1u << (8 * size));
    else if (is_signed && size == 4)
      *out = u >= 0x80000000u ? (double)u - 4294967296.0 : (double)u;
    else
      *out = (double)u;
  }
  if (!(*out - *out == 0.0))
    return wg__fail(err, WG_ERR_NONFINITE, t->name, 0, -1,
                    "NaN or infinite value in the PLY data");
  return WG_OK;
}

/* The roles an element needs: x, y, z of vertices, the index list of
 * faces. */
WG__PRIV wg_status wg__ply_check_elem(const wg__text *t, const wg__ply_elem *e,
                                      wg_error *err) {
  int i, have = 0;
  if (e->kind == 0) return WG_OK;
  for (i = 0; i < e->num_props; i++)
    if (e->props[i].role) have |= 1 << e->props[i].role;
  if (e->kind == 1 && (have & 14) != 14)
    return wg__fail(err, WG_ERR_PARSE, t->name, e->line, -1,
                    "the vertex element has no x, y and z properties");
  if (e->kind == 2 && !(have & (1 << WG__PLY_INDICES)))
    return wg__fail(err, WG_ERR_PARSE, t->name, e->line, -1,
                    "the face element has no vertex_indices list of an "
                    "integer type");
  return WG_OK;
}

/* One list property: its count, then the items (corners of a face when
 * it is the index list). */
WG__PRIV wg_status wg__ply_list(wg__text *t, int format, const wg__ply_prop *p,
                                wg__meshbuf *b, const wg_allocator *a,
                                long line, wg_error *err) {
  double c, v;
  long k;
  wg_status s = wg__ply_value(t, format, p->count_type, 0, &c, err);
  if (s != WG_OK) return s;
  if (c < 0 || c > 65536.0 || c != (double)(long)c)
    return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                    "list of %g items", c);
  for (k = 0; k < (long)c && s == WG_OK; k++) {
    s = wg__ply_value(t, format, p->type, p->is_signed, &v, err);
    if (s != WG_OK || p->role != WG__PLY_INDICES) continue;
    if (v != (double)(long)v || v < -2147483647.0 || v > 2147483647.0)
      return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                      "vertex index %g", v);
    s = wg__meshbuf_add_corner(b, a, (int)v, line, t, err);
  }
  return s;
}

/* Record r of element e: a vertex, a face, or read past. */
WG__PRIV wg_status wg__ply_record(wg__text *t, int format,
                                  const wg__ply_elem *e, wg__meshbuf *b,
                                  const wg_allocator *a, wg_error *err) {
  double xyz[3] = {0, 0, 0}, v;
  long line = format == WG__PLY_ASCII ? t->line : 0;
  int i;
  wg_status s = WG_OK;
  if (e->kind == 2) s = wg__meshbuf_begin_face(b, a, line, t, err);
  for (i = 0; i < e->num_props && s == WG_OK; i++) {
    const wg__ply_prop *p = &e->props[i];
    if (p->count_type) {
      s = wg__ply_list(t, format, p, b, a, line, err);
      continue;
    }
    s = wg__ply_value(t, format, p->type, p->is_signed, &v, err);
    if (p->role >= WG__PLY_X && p->role <= WG__PLY_Z) xyz[p->role - 1] = v;
  }
  if (s == WG_OK && e->kind == 1)
    s = wg__meshbuf_add_vertex(b, a, xyz, line, t, err);
  if (s == WG_OK && e->kind == 2) s = wg__meshbuf_end_face(b, a, line, t, err);
  return s;
}

WG__PRIV wg_status wg__ply_parse(wg__text *t, wg__meshbuf *b,
                                 const wg_allocator *a, wg_error *err) {
  wg__ply ply;
  int i;
  long r;
  wg_status s = wg__ply_header(t, &ply, err);
  for (i = 0; i < ply.num_elems && s == WG_OK; i++)
    s = wg__ply_check_elem(t, &ply.elems[i], err);
  for (i = 0; i < ply.num_elems && s == WG_OK; i++) {
    const wg__ply_elem *e = &ply.elems[i];
    if (e->num_props == 0) continue; /* nothing stored per record */
    for (r = 0; r < e->count && s == WG_OK; r++)
      s = wg__ply_record(t, ply.format, e, b, a, err);
  }
  return s;
}

WG__PRIV wg_status wg__ply_reader(wg__text *t, wg__meshbuf *b,
                                  const wg_allocator *a,
                                  const wg_mesh_options *desc, int *base,
                                  wg_error *err) {
  (void)desc;
  *base = 0;
  return wg__ply_parse(t, b, a, err);
}

WGDEF wg_status wg_mesh_read_ply_memory(const char *data, size_t size,
                                        const char *name,
                                        const wg_mesh_options *desc,
                                        wg_mesh **out, wg_error *err) {
  return wg__read_mesh_with(wg__ply_reader, data, size, name, desc, out, err);
}

/* ---- STL (3D Systems 1989, "StereoLithography Interface Specification")
 * ASCII: solid / facet normal n / outer loop / vertex x y z (3) / endloop /
 * endfacet ... endsolid. Binary: an 80-byte header, a little-endian
 * uint32 triangle count, 50 bytes per triangle (normal and three corners
 * as float32, a uint16 attribute). Corners are one vertex per position
 * (welded, wg_mesh_options.weld_tolerance). ---------------------------------- */

/* Binary when the size is exactly that of its triangle count (ASCII files
 * start with "solid", but so do some binary headers). */
WG__PRIV int wg__stl_is_binary(const char *data, size_t size) {
  uint32_t n;
  const unsigned char *p = (const unsigned char *)data + 80;
  if (size < 84) return 0;
  n = (uint32_t)p[0] | (uint32_t)p[1] << 8 | (uint32_t)p[2] << 16 |
      (uint32_t)p[3] << 24;
  return (size - 84) / 50 == n && (size - 84) % 50 == 0;
}

WG__PRIV wg_status wg__stl_binary(wg__text *t, wg__meshbuf *b,
                                  const wg_allocator *a, wg_error *err) {
  size_t n = ((size_t)(t->end - t->begin) - 84) / 50, f;
  int k, c;
  wg_status s = WG_OK;
  t->p = t->begin + 84;
  for (f = 0; f < n && s == WG_OK; f++) {
    t->p += 12; /* the normal: recomputed from the corners */
    s = wg__meshbuf_begin_face(b, a, 0, t, err);
    for (c = 0; c < 3 && s == WG_OK; c++) {
      double xyz[3];
      for (k = 0; k < 3 && s == WG_OK; k++)
        s = wg__ply_value(t, WG__PLY_LE, -4, 1, &xyz[k], err);
      if (s == WG_OK) s = wg__meshbuf_add_vertex(b, a, xyz, 0, t, err);
      if (s == WG_OK)
        s = wg__meshbuf_add_corner(b, a, wg__meshbuf_vertices(b) - 1, 0, t, err);
    }
    if (s == WG_OK) s = wg__meshbuf_end_face(b, a, 0, t, err);
    t->p += 2; /* attribute byte count */
  }
  return s;
}

WG__PRIV wg_status wg__stl_ascii(wg__text *t, wg__meshbuf *b,
                                 const wg_allocator *a, wg_error *err) {
  const char *tok;
  char show[48];
  size_t n;
  int corners = 0, in_facet = 0, k;
  long facet_line = 0;
  wg_status s = WG_OK;
  n = wg__text_token_any(t, &tok);
  if (!wg__token_is_ci(tok, n, "solid", 0))
    return wg__fail(err, WG_ERR_PARSE, t->name, t->line, -1,
                    "an ASCII STL file starts with 'solid'");
  wg__text_end_line(t, 0); /* the solid's name */
  while (s == WG_OK && (n = wg__text_token_any(t, &tok)) > 0) {
    long line = t->line;
    if (wg__token_is_ci(tok, n, "facet", 0)) {
      if (in_facet)
        return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                        "facet inside a facet (endfacet missing)");
      in_facet = 1;
      corners = 0;
      facet_line = line;
      s = wg__meshbuf_begin_face(b, a, line, t, err);
      wg__text_end_line(t, 0); /* normal nx ny nz */
    } else if (wg__token_is_ci(tok, n, "vertex", 0)) {
      double xyz[3];
      if (!in_facet || corners == 3)
        return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                        in_facet ? "a facet with more than 3 vertices"
                                 : "vertex outside a facet");
      for (k = 0; k < 3 && s == WG_OK; k++) {
        n = wg__text_token(t, 0, &tok);
        if (!n)
          return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                          "vertex with %d coordinates (3 needed)", k);
        s = wg__text_number(t, tok, n, line, &xyz[k], err);
      }
      if (s == WG_OK) s = wg__meshbuf_add_vertex(b, a, xyz, line, t, err);
      if (s == WG_OK)
        s = wg__meshbuf_add_corner(b, a, wg__meshbuf_vertices(b) - 1, line,
                                   t, err);
      corners++;
    } else if (wg__token_is_ci(tok, n, "endfacet", 0)) {
      if (!in_facet || corners != 3)
        return in_facet ? wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                                   "a facet with %d vertices (3 needed)",
                                   corners)
                        : wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                                   "endfacet without facet");
      in_facet = 0;
      s = wg__meshbuf_end_face(b, a, facet_line, t, err);
    } else if (wg__token_is_ci(tok, n, "endsolid", 0)) {
      break;
    } else if (!wg__token_is_ci(tok, n, "outer", 0) &&
               !wg__token_is_ci(tok, n, "loop", 0) &&
               !wg__token_is_ci(tok, n, "endloop", 0)) {
      return wg__fail(err, WG_ERR_PARSE, t->name, line, -1,
                      "'%s' in an ASCII STL file",
                      wg__token_show(tok, n, show, sizeof show));
    }
  }
  if (s == WG_OK && in_facet)
    return wg__fail(err, WG_ERR_PARSE, t->name, facet_line, -1,
                    "the file ends inside a facet");
  return s;
}

/* A point for welding: its cell (tol > 0) or its coordinates (tol = 0). */
typedef struct wg__weld_pt {
  double key[3];
  int index;
} wg__weld_pt;

WG__PRIV int wg__weld_same(const double a[3], const double b[3]) {
  return a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
}

static int wg__weld_cmp(const void *pa, const void *pb) {
  const wg__weld_pt *p = (const wg__weld_pt *)pa, *q = (const wg__weld_pt *)pb;
  int k;
  for (k = 0; k < 3; k++)
    if (p->key[k] != q->key[k]) return p->key[k] < q->key[k] ? -1 : 1;
  return p->index < q->index ? -1 : (p->index > q->index);
}

/* First sorted position whose key is >= key (lower bound). */
WG__PRIV size_t wg__weld_find(const wg__weld_pt *s, size_t n,
                              const double key[3]) {
  size_t lo = 0, hi = n;
  wg__weld_pt probe;
  memcpy(probe.key, key, sizeof probe.key);
  probe.index = -1;
  while (lo < hi) {
    size_t mid = lo + (hi - lo) / 2;
    if (wg__weld_cmp(&s[mid], &probe) < 0) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

/* rep[i]: the point i is welded to (a point of smaller or equal index).
 * tol = 0: equal coordinates (sorted runs). tol > 0: greedily, in index
 * order, every point not yet welded becomes a representative and takes
 * the unwelded points within tol of it, looked up in the 27 grid cells of
 * side tol around it. */
WG__PRIV void wg__weld_classes(const double *pos, int n, double tol,
                               wg__weld_pt *s, int *rep) {
  int i, k, dx, dy, dz;
  for (i = 0; i < n; i++) {
    for (k = 0; k < 3; k++)
      s[i].key[k] = tol > 0 ? floor(pos[3 * i + k] / tol) : pos[3 * i + k];
    s[i].index = i;
    rep[i] = -1;
  }
  qsort(s, (size_t)n, sizeof *s, wg__weld_cmp);
  if (tol <= 0) {
    for (i = 0; i < n; i++)
      rep[s[i].index] = (i > 0 && wg__weld_same(s[i - 1].key, s[i].key))
                            ? rep[s[i - 1].index]
                            : s[i].index;
    return;
  }
  for (i = 0; i < n; i++) {
    const double *p = pos + 3 * i;
    double c[3];
    if (rep[i] >= 0) continue;
    rep[i] = i;
    for (k = 0; k < 3; k++) c[k] = floor(p[k] / tol);
    for (dx = -1; dx <= 1; dx++)
      for (dy = -1; dy <= 1; dy++)
        for (dz = -1; dz <= 1; dz++) {
          double cell[3];
          size_t j;
          cell[0] = c[0] + dx;
          cell[1] = c[1] + dy;
          cell[2] = c[2] + dz;
          for (j = wg__weld_find(s, (size_t)n, cell);
               j < (size_t)n && wg__weld_same(s[j].key, cell); j++) {
            int q = s[j].index;
            double d[3];
            if (rep[q] >= 0) continue;
            wg__sub3(d, pos + 3 * q, p);
            if (wg__norm3(d) <= tol) rep[q] = i;
          }
        }
  }
}

/* Weld b's points (wg__weld_classes) and renumber the corners: each
 * class becomes one vertex at its representative's position, in the
 * order of first appearance. */
WG__PRIV wg_status wg__meshbuf_weld(wg__meshbuf *b, const wg_allocator *a,
                                    double tol, const wg__text *t,
                                    wg_error *err) {
  int n = wg__meshbuf_vertices(b), i, m = 0;
  double *pos = (double *)b->pos.data;
  long *vline = (long *)b->vline.data;
  int *fv = (int *)b->fv.data, *rep, *id;
  size_t c;
  wg__weld_pt *s;
  if (n == 0) return WG_OK;
  s = WG__ALLOC(a, wg__weld_pt, (size_t)n);
  rep = WG__ALLOC(a, int, (size_t)n);
  id = WG__ALLOC(a, int, (size_t)n);
  if (!s || !rep || !id) {
    wg__free(a, s);
    wg__free(a, rep);
    wg__free(a, id);
    return wg__fail(err, WG_ERR_NOMEM, t->name, 0, -1,
                    "out of memory welding %d points", n);
  }
  wg__weld_classes(pos, n, tol, s, rep);
  for (i = 0; i < n; i++) {
    if (rep[i] != i) {
      id[i] = id[rep[i]];
      continue;
    }
    id[i] = m;
    memmove(pos + 3 * m, pos + 3 * i, 3 * sizeof(double));
    vline[m++] = vline[i];
  }
  for (c = 0; c < b->fv.len; c++) fv[c] = id[fv[c]];
  b->pos.len = 3 * (size_t)m;
  b->vline.len = (size_t)m;
  wg__free(a, s);
  wg__free(a, rep);
  wg__free(a, id);
  return WG_OK;
}

/* Binary or ASCII (by wg__stl_is_binary), then the corners welded. */
WG__PRIV wg_status wg__stl_reader(wg__text *t, wg__meshbuf *b,
                                  const wg_allocator *a,
                                  const wg_mesh_options *desc, int *base,
                                  wg_error *err) {
  size_t size = (size_t)(t->end - t->begin);
  wg_status s = wg__stl_is_binary(t->begin, size) ? wg__stl_binary(t, b, a, err)
                                                  : wg__stl_ascii(t, b, a, err);
  *base = 0;
  if (s != WG_OK) return s;
  return wg__meshbuf_weld(b, a, desc ? desc->weld_tolerance : 0.0, t, err);
}

WGDEF wg_status wg_mesh_read_stl_memory(const char *data, size_t size,
                                        const char *name,
                                        const wg_mesh_options *desc,
                                        wg_mesh **out, wg_error *err) {
  return wg__read_mesh_with(wg__stl_reader, data, size, name, desc, out, err);
}

/* Does the name end in ".ext" (ext lower case, compared without case)? */
WG__PRIV int wg__name_has_ext(const char *name, const char *ext) {
  size_t len = name ? strlen(name) : 0, k = strlen(ext);
  return len > k && name[len - k - 1] == '.' &&
         wg__token_is_ci(name + len - k, k, ext, 0);
}

/* .off at the end of the name, or an OFF keyword as the first token. */
WG__PRIV int wg__looks_like_off(const char *data, size_t size,
                                const char *name) {
  wg__text t;
  const char *tok;
  size_t n;
  if (wg__name_has_ext(name, "off")) return 1;
  wg__text_init(&t, data, size, name);
  n = wg__text_token_any(&t, &tok);
  return wg__token_is(tok, n, "OFF") || wg__token_is(tok, n, "COFF") ||
         wg__token_is(tok, n, "NOFF") || wg__token_is(tok, n, "CNOFF");
}

/* PLY: .ply, or the line "ply" first. STL: .stl, a binary STL's exact
 * size, or the keyword "solid" first. */
WG__PRIV int wg__looks_like_ply(const char *data, size_t size,
                                const char *name) {
  if (wg__name_has_ext(name, "ply")) return 1;
  return size >= 4 && memcmp(data, "ply", 3) == 0 &&
         (data[3] == '\n' || data[3] == '\r');
}
WG__PRIV int wg__looks_like_stl(const char *data, size_t size,
                                const char *name) {
  wg__text t;
  const char *tok;
  size_t n;
  if (wg__name_has_ext(name, "stl") || wg__stl_is_binary(data, size)) return 1;
  wg__text_init(&t, data, size, name);
  n = wg__text_token_any(&t, &tok);
  return wg__token_is_ci(tok, n, "solid", 0);
}

WGDEF wg_status wg_mesh_read_memory(const char *data, size_t size,
                                    const char *name,
                                    const wg_mesh_options *desc, wg_mesh **out,
                                    wg_error *err) {
  if (data && wg__looks_like_off(data, size, name))
    return wg_mesh_read_off_memory(data, size, name, desc, out, err);
  if (data && wg__looks_like_ply(data, size, name))
    return wg_mesh_read_ply_memory(data, size, name, desc, out, err);
  if (data && wg__looks_like_stl(data, size, name))
    return wg_mesh_read_stl_memory(data, size, name, desc, out, err);
  return wg_mesh_read_obj_memory(data, size, name, desc, out, err);
}

/* ---- output ------------------------------------------------------------------ */

/* Where text goes: a FILE or a caller's buffer (snprintf-style). */
typedef struct wg__sink {
  char *buf;
  size_t cap, len;
  void *file; /* FILE *, NULL for memory */
  int failed;
  char dp[8];
  size_t dplen;
} wg__sink;

WG__PRIV void wg__sink_init(wg__sink *s, char *buf, size_t cap, void *file) {
  s->buf = buf;
  s->cap = cap;
  s->len = 0;
  s->file = file;
  s->failed = 0;
  wg__locale_point(s->dp, sizeof s->dp, &s->dplen);
}

WG__PRIV void wg__sink_put(wg__sink *s, const char *str, size_t n) {
#ifndef WG_NO_STDIO
  if (s->file) {
    if (fwrite(str, 1, n, (FILE *)s->file) != n) s->failed = 1;
    s->len += n;
    return;
  }
#endif
  if (s->buf && s->cap > 0 && s->len < s->cap - 1) {
    size_t room = s->cap - 1 - s->len;
    memcpy(s->buf + s->len, str, n < room ? n : room);
  }
  s->len += n;
}
WG__PRIV void wg__sink_str(wg__sink *s, const char *str) {
  wg__sink_put(s, str, strlen(str));
}
WG__PRIV void wg__sink_int(wg__sink *s, long v) {
  char b[32];
  int n = snprintf(b, sizeof b, "%ld", v);
  wg__sink_put(s, b, (size_t)n);
}
/* %.17g with '.' whatever the locale: 17 significant digits identify a
 * double uniquely (IEEE 754-2008, 5.12.2). */
WG__PRIV void wg__sink_num(wg__sink *s, double v) {
  char b[64], c[64];
  int n = snprintf(b, sizeof b, "%.17g", v), i, k = 0;
  for (i = 0; i < n && k < 63; i++) {
    if (s->dplen && (size_t)(n - i) >= s->dplen &&
        memcmp(b + i, s->dp, s->dplen) == 0) {
      c[k++] = '.';
      i += (int)s->dplen - 1;
    } else {
      c[k++] = b[i];
    }
  }
  wg__sink_put(s, c, (size_t)k);
}

WG__PRIV wg_status wg__check_writable(const wg_mesh *m, wg_error *err) {
  int v;
  if (!m) return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "NULL mesh");
  for (v = 0; v < 3 * m->num_vertices; v++)
    if (!wg__isfinite(m->positions[v]))
      return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, v / 3,
                      "vertex %d has a NaN or infinite coordinate", v / 3);
  return WG_OK;
}

WG__PRIV void wg__emit_obj(const wg_mesh *m, wg__sink *s) {
  int v, f, k;
  wg__sink_str(s, "# weingarten.h " WG_VERSION_STRING ": ");
  wg__sink_int(s, m->num_vertices);
  wg__sink_str(s, " vertices, ");
  wg__sink_int(s, m->num_faces);
  wg__sink_str(s, " faces\n");
  for (v = 0; v < m->num_vertices; v++) {
    wg__sink_str(s, "v");
    for (k = 0; k < 3; k++) {
      wg__sink_str(s, " ");
      wg__sink_num(s, m->positions[3 * v + k]);
    }
    wg__sink_str(s, "\n");
  }
  for (f = 0; f < m->num_faces; f++) {
    wg__sink_str(s, "f");
    for (k = m->face_offsets[f]; k < m->face_offsets[f + 1]; k++) {
      wg__sink_str(s, " ");
      wg__sink_int(s, (long)m->face_vertices[k] + 1);
    }
    wg__sink_str(s, "\n");
  }
}

WG__PRIV void wg__emit_ply(const wg_mesh *m, const unsigned char *rgb,
                           wg__sink *s) {
  int v, f, k, big = 0;
  for (f = 0; f < m->num_faces; f++)
    if (wg_mesh_face_size(m, f) > 255) big = 1;
  wg__sink_str(s, "ply\nformat ascii 1.0\ncomment weingarten.h "
                  WG_VERSION_STRING "\nelement vertex ");
  wg__sink_int(s, m->num_vertices);
  wg__sink_str(s, "\nproperty double x\nproperty double y\n"
                  "property double z\nelement face ");
  wg__sink_int(s, m->num_faces);
  wg__sink_str(s, big ? "\nproperty list int int vertex_indices\n"
                      : "\nproperty list uchar int vertex_indices\n");
  wg__sink_str(s, "property uchar red\nproperty uchar green\n"
                  "property uchar blue\nend_header\n");
  for (v = 0; v < m->num_vertices; v++) {
    for (k = 0; k < 3; k++) {
      if (k) wg__sink_str(s, " ");
      wg__sink_num(s, m->positions[3 * v + k]);
    }
    wg__sink_str(s, "\n");
  }
  for (f = 0; f < m->num_faces; f++) {
    wg__sink_int(s, wg_mesh_face_size(m, f));
    for (k = m->face_offsets[f]; k < m->face_offsets[f + 1]; k++) {
      wg__sink_str(s, " ");
      wg__sink_int(s, m->face_vertices[k]);
    }
    for (k = 0; k < 3; k++) {
      wg__sink_str(s, " ");
      wg__sink_int(s, rgb ? rgb[3 * f + k] : 200);
    }
    wg__sink_str(s, "\n");
  }
}

/* NUL-terminate the caller's buffer and report the length. */
WG__PRIV wg_status wg__sink_finish_memory(wg__sink *s, size_t *length,
                                          wg_error *err) {
  if (length) *length = s->len;
  if (!s->buf) return WG_OK;
  if (s->cap == 0)
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1,
                    "buffer of 0 bytes: %lu needed",
                    (unsigned long)s->len + 1);
  s->buf[s->len < s->cap ? s->len : s->cap - 1] = '\0';
  if (s->len >= s->cap)
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1,
                    "buffer of %lu bytes too small: %lu needed",
                    (unsigned long)s->cap, (unsigned long)s->len + 1);
  return WG_OK;
}

WGDEF wg_status wg_mesh_write_obj_memory(const wg_mesh *m, char *buf,
                                         size_t capacity, size_t *length,
                                         wg_error *err) {
  wg__sink s;
  wg_status st = wg__check_writable(m, err);
  if (st != WG_OK) return st;
  wg__sink_init(&s, buf, capacity, NULL);
  wg__emit_obj(m, &s);
  return wg__sink_finish_memory(&s, length, err);
}

WGDEF wg_status wg_mesh_write_ply_memory(const wg_mesh *m,
                                         const unsigned char *face_rgb,
                                         char *buf, size_t capacity,
                                         size_t *length, wg_error *err) {
  wg__sink s;
  wg_status st = wg__check_writable(m, err);
  if (st != WG_OK) return st;
  wg__sink_init(&s, buf, capacity, NULL);
  wg__emit_ply(m, face_rgb, &s);
  return wg__sink_finish_memory(&s, length, err);
}

#ifndef WG_NO_STDIO
/* The whole file in one allocated buffer. */
WG__PRIV wg_status wg__read_whole_file(const char *path, const wg_allocator *a,
                                       wg__buf *b, wg_error *err) {
  FILE *f;
  wg__buf_init(b, 1);
  if (!path)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "NULL path");
  f = fopen(path, "rb");
  if (!f)
    return wg__fail(err, WG_ERR_IO, path, 0, -1, "cannot open for reading");
  for (;;) {
    size_t got;
    if (!wg__buf_reserve(b, a, 65536)) {
      fclose(f);
      wg__buf_free(b, a);
      return wg__fail(err, WG_ERR_NOMEM, path, 0, -1, "out of memory");
    }
    got = fread((char *)b->data + b->len, 1, 65536, f);
    b->len += got;
    if (got < 65536) break;
  }
  if (ferror(f)) {
    fclose(f);
    wg__buf_free(b, a);
    return wg__fail(err, WG_ERR_IO, path, 0, -1, "read error");
  }
  fclose(f);
  return WG_OK;
}

typedef wg_status (*wg__reader_fn)(const char *, size_t, const char *,
                                   const wg_mesh_options *, wg_mesh **,
                                   wg_error *);

WG__PRIV wg_status wg__read_file_with(wg__reader_fn reader, const char *path,
                                      const wg_mesh_options *desc, wg_mesh **out,
                                      wg_error *err) {
  wg_allocator a;
  wg__buf b;
  wg_status s = wg__mesh_options_resolve(desc, &a, err);
  if (s != WG_OK) return s;
  s = wg__read_whole_file(path, &a, &b, err);
  if (s != WG_OK) return s;
  s = reader((const char *)b.data, b.len, path, desc, out, err);
  wg__buf_free(&b, &a);
  return s;
}

WGDEF wg_status wg_mesh_read_obj_file(const char *path,
                                      const wg_mesh_options *desc, wg_mesh **out,
                                      wg_error *err) {
  return wg__read_file_with(wg_mesh_read_obj_memory, path, desc, out, err);
}
WGDEF wg_status wg_mesh_read_off_file(const char *path,
                                      const wg_mesh_options *desc, wg_mesh **out,
                                      wg_error *err) {
  return wg__read_file_with(wg_mesh_read_off_memory, path, desc, out, err);
}
WGDEF wg_status wg_mesh_read_file(const char *path, const wg_mesh_options *desc,
                                  wg_mesh **out, wg_error *err) {
  return wg__read_file_with(wg_mesh_read_memory, path, desc, out, err);
}

WG__PRIV wg_status wg__sink_finish_file(wg__sink *s, wg_error *err) {
  if (s->failed || ferror((FILE *)s->file))
    return wg__fail(err, WG_ERR_IO, NULL, 0, -1, "write error");
  return WG_OK;
}

WGDEF wg_status wg_mesh_write_obj(const wg_mesh *m, FILE *f, wg_error *err) {
  wg__sink s;
  wg_status st = wg__check_writable(m, err);
  if (st != WG_OK) return st;
  if (!f) return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "NULL FILE");
  wg__sink_init(&s, NULL, 0, f);
  wg__emit_obj(m, &s);
  return wg__sink_finish_file(&s, err);
}

WGDEF wg_status wg_mesh_write_ply(const wg_mesh *m,
                                  const unsigned char *face_rgb, FILE *f,
                                  wg_error *err) {
  wg__sink s;
  wg_status st = wg__check_writable(m, err);
  if (st != WG_OK) return st;
  if (!f) return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "NULL FILE");
  wg__sink_init(&s, NULL, 0, f);
  wg__emit_ply(m, face_rgb, &s);
  return wg__sink_finish_file(&s, err);
}

/* Open, write with `obj` or PLY, close; the path names any failure. */
WG__PRIV wg_status wg__write_file(const wg_mesh *m, int obj,
                                  const unsigned char *rgb, const char *path,
                                  wg_error *err) {
  FILE *f;
  wg_status s = wg__check_writable(m, err);
  if (s != WG_OK) return s;
  if (!path) return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "NULL path");
  f = fopen(path, "wb");
  if (!f)
    return wg__fail(err, WG_ERR_IO, path, 0, -1, "cannot open for writing");
  s = obj ? wg_mesh_write_obj(m, f, err) : wg_mesh_write_ply(m, rgb, f, err);
  if (fclose(f) != 0 && s == WG_OK)
    s = wg__fail(err, WG_ERR_IO, path, 0, -1, "write error on close");
  if (s == WG_ERR_IO && err && !err->file[0])
    wg__fail(err, WG_ERR_IO, path, 0, -1, "write error");
  return s;
}

WGDEF wg_status wg_mesh_write_obj_file(const wg_mesh *m, const char *path,
                                       wg_error *err) {
  return wg__write_file(m, 1, NULL, path, err);
}
WGDEF wg_status wg_mesh_write_ply_file(const wg_mesh *m,
                                       const unsigned char *face_rgb,
                                       const char *path, wg_error *err) {
  return wg__write_file(m, 0, face_rgb, path, err);
}
#endif /* WG_NO_STDIO */

/* ---- checks ------------------------------------------------------------------ */

WG__PRIV double wg__dist3(const double *a, const double *b) {
  double d[3];
  wg__sub3(d, a, b);
  return wg__norm3(d);
}

/* 1 unless a corner turns against the Newell normal n (each corner's
 * (p - q) x (r - p) for its neighbours q, r). */
WG__PRIV int wg__check_face_convex(const wg_mesh *m, int f, const double *n) {
  int b = m->face_offsets[f], e = m->face_offsets[f + 1], k;
  for (k = b; k < e; k++) {
    const double *p = m->positions + 3 * m->face_vertices[k];
    const double *q = m->positions + 3 * m->face_vertices[m->he_prev[k]];
    const double *r = m->positions + 3 * m->face_vertices[m->he_next[k]];
    double a[3], c[3], x[3];
    wg__sub3(a, p, q);
    wg__sub3(c, r, p);
    wg__cross3(x, a, c);
    if (wg__dot3(x, n) < 0.0) return 0;
  }
  return 1;
}

/* Distance between the lines of the diagonals v0 v2 and v1 v3 over the
 * quad's mean edge length (the distance of two skew lines: |(b - a) .
 * (u x w)| / |u x w|, Hill, Graphics Gems 1990; parallel diagonals: the
 * quad is degenerate, 0). */
WG__PRIV double wg__check_quad_planarity(const wg_mesh *m, int f) {
  const int *v = m->face_vertices + m->face_offsets[f];
  const double *p0 = m->positions + 3 * v[0], *p1 = m->positions + 3 * v[1];
  const double *p2 = m->positions + 3 * v[2], *p3 = m->positions + 3 * v[3];
  double u[3], w[3], d[3], x[3], len, mean;
  wg__sub3(u, p2, p0);
  wg__sub3(w, p3, p1);
  wg__sub3(d, p1, p0);
  wg__cross3(x, u, w);
  len = wg__norm3(x);
  mean = 0.25 * (wg__norm3(d) + wg__dist3(p2, p1) + wg__dist3(p3, p2) +
                 wg__dist3(p0, p3));
  if (!(len > 0.0) || !(mean > 0.0)) return 0.0;
  return fabs(wg__dot3(d, x)) / len / mean;
}

/* Connected components of faces through twins: union-find with path
 * halving (Tarjan 1975). parent has num_faces entries. */
WG__PRIV int wg__check_components(const wg_mesh *m, int *parent) {
  int f, h, n = 0;
  for (f = 0; f < m->num_faces; f++) parent[f] = f;
  for (h = 0; h < m->num_halfedges; h++) {
    int a = m->he_face[h], b, t = m->he_twin[h];
    if (t < 0) continue;
    b = m->he_face[t];
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    while (parent[b] != b) b = parent[b] = parent[parent[b]];
    if (a != b) parent[a < b ? b : a] = a < b ? a : b;
  }
  for (f = 0; f < m->num_faces; f++) n += parent[f] == f;
  return n;
}

WG__PRIV int wg__check_cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

WG__PRIV int wg__check_cmp_x(const void *a, const void *b) {
  const double *x = (const double *)a, *y = (const double *)b;
  return x[0] < y[0] ? -1 : (x[0] > y[0] ? 1 : (x[1] < y[1] ? -1 : x[1] > y[1]));
}

/* Vertices within tol of an earlier one (in index order): sorted by x,
 * each compared with those at most tol further in x. keys: 2 doubles per
 * vertex (x, index). */
WG__PRIV int wg__check_duplicates(const wg_mesh *m, double tol, double *keys) {
  int i, j, n = m->num_vertices, dup = 0;
  for (i = 0; i < n; i++) {
    keys[2 * i] = m->positions[3 * i];
    keys[2 * i + 1] = i;
  }
  qsort(keys, (size_t)n, 2 * sizeof(double), wg__check_cmp_x);
  for (i = 0; i < n; i++) {
    const double *p = m->positions + 3 * (int)keys[2 * i + 1];
    for (j = i - 1; j >= 0 && keys[2 * i] - keys[2 * j] <= tol; j--) {
      const double *q = m->positions + 3 * (int)keys[2 * j + 1];
      double d[3];
      wg__sub3(d, p, q);
      if (wg__dot3(d, d) <= tol * tol) {
        dup++;
        break;
      }
    }
  }
  return dup;
}

/* The sum of the fan triangles' unsigned areas from the first corner: 0
 * only when the face is degenerate (its vector area may cancel). */
WG__PRIV double wg__check_fan_area(const wg_mesh *m, int f) {
  int b = m->face_offsets[f], e = m->face_offsets[f + 1], k;
  const double *p0 = m->positions + 3 * m->face_vertices[b];
  double s = 0.0;
  for (k = b + 1; k + 1 < e; k++) {
    double u[3], w[3], x[3];
    wg__sub3(u, m->positions + 3 * m->face_vertices[k], p0);
    wg__sub3(w, m->positions + 3 * m->face_vertices[k + 1], p0);
    wg__cross3(x, u, w);
    s += 0.5 * wg__norm3(x);
  }
  return s;
}

/* The faces' normals and areas into nrm (3 per face) and area; convexity,
 * zero area and planarity counted into c. */
WG__PRIV void wg__check_faces(const wg_mesh *m, double *nrm, double *area,
                              double *plan, wg_mesh_checks *c) {
  double e2 = 0.0;
  int f, h;
  for (h = 0; h < m->num_halfedges; h++) {
    double d[3];
    wg__sub3(d, m->positions + 3 * m->face_vertices[m->he_next[h]],
             m->positions + 3 * m->face_vertices[h]);
    e2 += wg__norm3(d) / (m->num_halfedges ? m->num_halfedges : 1);
  }
  e2 *= e2;
  for (f = 0; f < m->num_faces; f++) {
    double fan = wg__check_fan_area(m, f);
    area[f] = wg_mesh_face_normal(m, f, nrm + 3 * f);
    if (fan <= 1e-12 * e2) {
      if (c->zero_area_faces++ == 0) c->first_zero_area_face = f;
      area[f] = 0.0;
    } else if (area[f] <= 1e-9 * fan || !wg__check_face_convex(m, f, nrm + 3 * f)) {
      /* a vector area that cancels (a symmetric bow-tie) folds too */
      if (c->folded_faces++ == 0) c->first_folded_face = f;
    }
    if (m->face_offsets[f + 1] - m->face_offsets[f] == 4) {
      double p = wg__check_quad_planarity(m, f);
      plan[c->quads++] = p;
      if (p > c->planarity_max || c->planarity_max_face < 0) {
        c->planarity_max = p;
        c->planarity_max_face = f;
      }
    }
  }
}

WGDEF wg_status wg_mesh_check(const wg_mesh *m, double weld_tolerance,
                              wg_mesh_checks *c, wg_error *err) {
  wg_mesh_stats st;
  double *work, diag, *nrm, *area, *plan;
  int e, *parent;
  size_t nf, nv;
  wg__clear_error(err);
  if (!m || !c || !(weld_tolerance >= 0.0 && weld_tolerance < HUGE_VAL))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "mesh check: NULL argument or a bad weld tolerance");
  memset(c, 0, sizeof *c);
  c->planarity_max_face = c->first_folded_face = -1;
  c->first_zero_area_face = c->first_folded_edge = -1;
  nf = (size_t)m->num_faces;
  nv = (size_t)m->num_vertices;
  work = WG__ALLOC(&m->allocator, double, 5 * nf + 2 * nv + 1);
  parent = WG__ALLOC(&m->allocator, int, nf + 1);
  if (!work || !parent) {
    wg__free(&m->allocator, work);
    wg__free(&m->allocator, parent);
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "mesh check: out of memory");
  }
  nrm = work;
  area = work + 3 * nf;
  plan = work + 4 * nf;
  wg__check_faces(m, nrm, area, plan, c);
  for (e = 0; e < m->num_edges; e++) {
    int h = m->edge_halfedge[e], t = m->he_twin[h];
    if (t < 0 || area[m->he_face[h]] <= 0.0 || area[m->he_face[t]] <= 0.0) continue;
    if (wg__dot3(nrm + 3 * m->he_face[h], nrm + 3 * m->he_face[t]) < 0.0)
      if (c->folded_edges++ == 0) c->first_folded_edge = e;
  }
  qsort(plan, (size_t)c->quads, sizeof(double), wg__check_cmp_d);
  c->planarity_median =
      c->quads ? 0.5 * (plan[(c->quads - 1) / 2] + plan[c->quads / 2]) : 0.0;
  c->components = wg__check_components(m, parent);
  wg_mesh_get_stats(m, &st);
  diag = sqrt((st.bbox_max[0] - st.bbox_min[0]) * (st.bbox_max[0] - st.bbox_min[0]) +
              (st.bbox_max[1] - st.bbox_min[1]) * (st.bbox_max[1] - st.bbox_min[1]) +
              (st.bbox_max[2] - st.bbox_min[2]) * (st.bbox_max[2] - st.bbox_min[2]));
  c->weld_tolerance = weld_tolerance > 0.0 ? weld_tolerance : 1e-9 * diag;
  c->duplicate_vertices = wg__check_duplicates(m, c->weld_tolerance, work + 5 * nf);
  wg__free(&m->allocator, work);
  wg__free(&m->allocator, parent);
  return WG_OK;
}
/* WG-SECTION mesh implementation END */

/* ==========================================================================
 * 3. sparse (implementation)
 * ========================================================================== */

/* WG-SECTION sparse implementation BEGIN */
/* ---- compressed-column matrices ------------------------------------------ */

WGDEF void wg_sparse_free(wg_sparse *a) {
  wg_allocator al;
  if (!a) return;
  al = a->allocator;
  wg__free(&al, a->colptr);
  wg__free(&al, a->rowind);
  wg__free(&al, a->values);
  wg__free(&al, a);
}

/* Reject bad triplets before any allocation. */
WG__PRIV wg_status wg__sparse_check_triplets(int nrows, int ncols, int nnz,
                                             const int *rows, const int *cols,
                                             const double *values,
                                             wg_error *err) {
  int k;
  if (nrows < 0 || ncols < 0 || nnz < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "negative size (nrows %d, ncols %d, nnz %d)", nrows,
                    ncols, nnz);
  if (nnz > 0 && (!rows || !cols || !values))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "NULL triplet array");
  for (k = 0; k < nnz; k++) {
    if (rows[k] < 0 || rows[k] >= nrows || cols[k] < 0 || cols[k] >= ncols)
      return wg__fail(err, WG_ERR_INDEX_RANGE, NULL, 0, k,
                      "triplet %d: (%d, %d) outside %d x %d", k, rows[k],
                      cols[k], nrows, ncols);
    if (!wg__isfinite(values[k]))
      return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, k,
                      "triplet %d: value is not finite", k);
  }
  return WG_OK;
}

/* Triplets -> compressed rows in input order (rp, cj, vx), then duplicates
 * summed row by row, then a transpose, which leaves every column's rows
 * sorted (Davis 2006, sections 2.4-2.5: two counting passes). */
WGDEF wg_status wg_sparse_from_triplets(int nrows, int ncols, int nnz,
                                        const int *rows, const int *cols,
                                        const double *values,
                                        const wg_allocator *allocator,
                                        wg_sparse **out, wg_error *err) {
  wg_allocator al;
  wg_sparse *a = NULL;
  int *rp = NULL, *cj = NULL, *w = NULL;
  double *vx = NULL;
  int i, k, q, nz;
  wg_status st;
  wg__clear_error(err);
  if (!out) return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "out is NULL");
  *out = NULL;
  if (!wg__resolve_allocator(allocator, &al))
    return wg__fail_allocator(err, NULL, "sparse");
  st = wg__sparse_check_triplets(nrows, ncols, nnz, rows, cols, values, err);
  if (st != WG_OK) return st;
  rp = WG__CALLOC(&al, int, (size_t)nrows + 1);
  cj = WG__ALLOC(&al, int, nnz);
  vx = WG__ALLOC(&al, double, nnz);
  w = WG__ALLOC(&al, int, (size_t)(ncols > nrows ? ncols : nrows) + 1);
  a = WG__CALLOC(&al, wg_sparse, 1);
  if (!rp || !cj || !vx || !w || !a) goto nomem;
  a->allocator = al;
  a->nrows = nrows;
  a->ncols = ncols;
  for (k = 0; k < nnz; k++) rp[rows[k] + 1]++;
  for (i = 0; i < nrows; i++) rp[i + 1] += rp[i];
  for (i = 0; i < nrows; i++) w[i] = rp[i];
  for (k = 0; k < nnz; k++) {
    q = w[rows[k]]++;
    cj[q] = cols[k];
    vx[q] = values[k];
  }
  /* sum duplicates within each row: w[j] = slot of column j in this row */
  for (k = 0; k < ncols; k++) w[k] = -1;
  nz = 0;
  for (i = 0; i < nrows; i++) {
    int start = nz;
    for (q = rp[i]; q < rp[i + 1]; q++) {
      int j = cj[q];
      if (w[j] >= start) {
        vx[w[j]] += vx[q];
      } else {
        w[j] = nz;
        cj[nz] = j;
        vx[nz] = vx[q];
        nz++;
      }
    }
    rp[i] = start;
  }
  rp[nrows] = nz;
  a->colptr = WG__CALLOC(&al, int, (size_t)ncols + 1);
  a->rowind = WG__ALLOC(&al, int, nz);
  a->values = WG__ALLOC(&al, double, nz);
  if (!a->colptr || !a->rowind || !a->values) goto nomem;
  for (q = 0; q < nz; q++) a->colptr[cj[q] + 1]++;
  for (k = 0; k < ncols; k++) a->colptr[k + 1] += a->colptr[k];
  for (k = 0; k < ncols; k++) w[k] = a->colptr[k];
  for (i = 0; i < nrows; i++) {
    for (q = rp[i]; q < rp[i + 1]; q++) {
      int slot = w[cj[q]]++;
      a->rowind[slot] = i;
      a->values[slot] = vx[q];
    }
  }
  wg__free(&al, rp);
  wg__free(&al, cj);
  wg__free(&al, vx);
  wg__free(&al, w);
  *out = a;
  return WG_OK;
nomem:
  wg__free(&al, rp);
  wg__free(&al, cj);
  wg__free(&al, vx);
  wg__free(&al, w);
  wg_sparse_free(a);
  return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                  "out of memory assembling a %d x %d matrix", nrows, ncols);
}

/* A matrix handed in by the caller: square, colptr monotone from 0, rows
 * in range, sorted and unique in each column. */
WG__PRIV wg_status wg__sparse_check_square(const wg_sparse *a, wg_error *err) {
  int j, q, n;
  if (!a)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "matrix is NULL");
  n = a->ncols;
  if (a->nrows != a->ncols || n < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "matrix is %d x %d, not square", a->nrows, a->ncols);
  if (!a->colptr || (a->colptr[n] > 0 && (!a->rowind || !a->values)))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "matrix arrays are NULL");
  if (a->colptr[0] != 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, 0, "colptr[0] != 0");
  for (j = 0; j < n; j++)
    if (a->colptr[j + 1] < a->colptr[j])
      return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, j,
                      "colptr decreases at column %d", j);
  for (j = 0; j < n; j++) {
    for (q = a->colptr[j]; q < a->colptr[j + 1]; q++) {
      int r = a->rowind[q];
      if (r < 0 || r >= n)
        return wg__fail(err, WG_ERR_INDEX_RANGE, NULL, 0, j,
                        "column %d: row %d out of range", j, r);
      if (q > a->colptr[j] && r <= a->rowind[q - 1])
        return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, j,
                        "column %d: rows not sorted and unique", j);
    }
  }
  return WG_OK;
}
WG__PRIV int wg__cmp_int(const void *x, const void *y) {
  int a = *(const int *)x, b = *(const int *)y;
  return (a > b) - (a < b);
}
/* ---- approximate minimum degree ordering ---------------------------------
 * Amestoy, Davis, Duff, "An approximate minimum degree ordering algorithm",
 * SIAM J. Matrix Anal. Appl. 17(4), 1996; Davis 2006, chapter 7. Written
 * from the paper: a quotient graph of variables and elements; the pivot of
 * least approximate external degree becomes an element whose variable list
 * L_p is the union of its adjacent elements' lists (which it absorbs) and
 * its adjacent variables; the degree of each i in L_p is bounded by
 *   min(n - k, d_i + |L_p \ i|, |A_i \ i| + |L_p \ i| + sum |L_e \ L_p|)
 * (the paper's equation (4)), with |L_e \ L_p| found for all e at once;
 * elements with L_e inside L_p are absorbed (aggressive absorption);
 * indistinguishable variables are merged into supervariables found by
 * hashing their lists, and are eliminated together (mass elimination).
 * Element lists are appended to one growing array (no garbage collection:
 * the total is the factor's nonzero count of the quotient graph, which the
 * factorisation needs anyway). */

typedef struct wg__amd {
  const wg_allocator *al;
  int n;
  int *iw;      /* the lists */
  size_t iwlen, iwcap;
  size_t *pe;   /* start of node i's list in iw */
  int *len;     /* length of the list */
  int *elen;    /* variables: number of elements at the front */
  int *nv;      /* supervariable weight; 0 = absorbed; < 0 while in L_p */
  int *kind;    /* 0 variable, 1 element, 2 dead */
  int *degree;  /* variables: approximate external degree */
  int *esize;   /* elements: weighted |L_e| */
  int *head, *next, *prev; /* degree buckets */
  int *wstamp, *wval;      /* |L_e \ L_p| of the current pivot */
  int *member_next, *member_last; /* variables merged into a supervariable */
  int *hhead, *hnext, *hval;      /* hash buckets of supervariable detection */
  int stamp, mindeg;
} wg__amd;

WG__PRIV void wg__amd_bucket_insert(wg__amd *m, int i) {
  int d = m->degree[i];
  m->prev[i] = -1;
  m->next[i] = m->head[d];
  if (m->head[d] >= 0) m->prev[m->head[d]] = i;
  m->head[d] = i;
  if (d < m->mindeg) m->mindeg = d;
}
WG__PRIV void wg__amd_bucket_remove(wg__amd *m, int i) {
  if (m->prev[i] >= 0) m->next[m->prev[i]] = m->next[i];
  else m->head[m->degree[i]] = m->next[i];
  if (m->next[i] >= 0) m->prev[m->next[i]] = m->prev[i];
}

WG__PRIV void wg__amd_free(wg__amd *m) {
  const wg_allocator *al = m->al;
  wg__free(al, m->iw);
  wg__free(al, m->pe);
  wg__free(al, m->len);
  wg__free(al, m->elen);
  wg__free(al, m->nv);
  wg__free(al, m->kind);
  wg__free(al, m->degree);
  wg__free(al, m->esize);
  wg__free(al, m->head);
  wg__free(al, m->next);
  wg__free(al, m->prev);
  wg__free(al, m->wstamp);
  wg__free(al, m->wval);
  wg__free(al, m->member_next);
  wg__free(al, m->member_last);
  wg__free(al, m->hhead);
  wg__free(al, m->hnext);
  wg__free(al, m->hval);
}

/* Room for `extra` more entries at the end of iw (pointers are offsets, so
 * a move is harmless). */
WG__PRIV int wg__amd_reserve(wg__amd *m, size_t extra) {
  size_t need = m->iwlen + extra, cap;
  int *p;
  if (need <= m->iwcap) return 1;
  cap = m->iwcap + m->iwcap / 2 + extra + 16;
  p = (int *)wg__realloc_array(m->al, m->iw, cap, sizeof(int));
  if (!p) return 0;
  m->iw = p;
  m->iwcap = cap;
  return 1;
}

/* Build L_p for pivot p at the end of iw, absorbing p's elements. Returns
 * the weighted size of L_p, or -1 when out of memory. */
WG__PRIV int wg__amd_build_element(wg__amd *m, int p) {
  size_t start, q;
  int k, degme = 0, nlist = 0;
  /* the new list is at most the sum of p's list lengths */
  size_t bound = (size_t)m->len[p];
  for (k = 0; k < m->elen[p]; k++) {
    int e = m->iw[m->pe[p] + (size_t)k];
    if (m->kind[e] == 1) bound += (size_t)m->len[e];
  }
  if (!wg__amd_reserve(m, bound)) return -1;
  start = m->iwlen;
  for (k = 0; k < m->len[p]; k++) {
    int e = m->iw[m->pe[p] + (size_t)k], r, rlen;
    const int *list;
    if (k < m->elen[p]) {
      if (m->kind[e] != 1) continue;
      list = m->iw + m->pe[e];
      rlen = m->len[e];
      m->kind[e] = 2; /* absorbed into p */
    } else {
      list = &m->iw[m->pe[p] + (size_t)k];
      rlen = 1;
    }
    for (r = 0; r < rlen; r++) {
      int v = list[r];
      if (m->kind[v] != 0 || m->nv[v] <= 0) continue;
      degme += m->nv[v];
      m->nv[v] = -m->nv[v];
      wg__amd_bucket_remove(m, v);
      m->iw[start + (size_t)nlist++] = v;
    }
  }
  q = start;
  m->pe[p] = q;
  m->len[p] = nlist;
  m->elen[p] = 0;
  m->iwlen = start + (size_t)nlist;
  return degme;
}

/* |L_e \ L_p| for every element e adjacent to a variable of L_p. */
WG__PRIV void wg__amd_outside_counts(wg__amd *m, int p) {
  int k, r;
  m->stamp++;
  for (k = 0; k < m->len[p]; k++) {
    int i = m->iw[m->pe[p] + (size_t)k], nvi = -m->nv[i];
    for (r = 0; r < m->elen[i]; r++) {
      int e = m->iw[m->pe[i] + (size_t)r];
      if (m->kind[e] != 1) continue;
      if (m->wstamp[e] != m->stamp) {
        m->wstamp[e] = m->stamp;
        m->wval[e] = m->esize[e];
      }
      m->wval[e] -= nvi;
    }
  }
}

/* Prune i's lists (drop dead elements, absorbed ones, variables of L_p),
 * add element p, and bound i's degree; returns the hash of the lists. */
WG__PRIV unsigned wg__amd_update_variable(wg__amd *m, int i, int p, int degme,
                                          int remaining) {
  size_t base = m->pe[i];
  int *list = m->iw + base;
  int k, we = 0, na = 0, deg = 0, nvi = -m->nv[i], d;
  unsigned h = (unsigned)p;
  for (k = 0; k < m->elen[i]; k++) {
    int e = list[k];
    if (m->kind[e] != 1) continue;
    if (m->wval[e] == 0) { /* L_e inside L_p: aggressive absorption */
      m->kind[e] = 2;
      continue;
    }
    deg += m->wval[e];
    h += (unsigned)e;
    list[we++] = e;
  }
  for (k = m->elen[i]; k < m->len[i]; k++) {
    int v = list[k];
    if (m->kind[v] != 0 || m->nv[v] <= 0) continue;
    deg += m->nv[v];
    h += (unsigned)v;
    list[we + na++] = v;
  }
  /* the list lost p (from A_i) or an absorbed element: there is room (the
     test only guards the invariant; the ordering stays a permutation) */
  if (we + na < m->len[i]) {
    if (na > 0) list[we + na] = list[we];
    list[we] = p;
    we++;
  }
  m->elen[i] = we;
  m->len[i] = we + na;
  d = m->degree[i] + degme - nvi;
  if (deg + degme - nvi < d) d = deg + degme - nvi;
  if (remaining - nvi < d) d = remaining - nvi;
  if (d < 0) d = 0;
  m->degree[i] = d;
  return h;
}

/* Two variables with the same lists (as sets) are indistinguishable. */
WG__PRIV int wg__amd_same_lists(wg__amd *m, int i, int j) {
  int k;
  if (m->len[i] != m->len[j] || m->elen[i] != m->elen[j]) return 0;
  m->stamp++;
  for (k = 0; k < m->len[i]; k++) m->wstamp[m->iw[m->pe[i] + (size_t)k]] = m->stamp;
  for (k = 0; k < m->len[j]; k++)
    if (m->wstamp[m->iw[m->pe[j] + (size_t)k]] != m->stamp) return 0;
  return 1;
}

/* Merge indistinguishable variables of L_p (hashes in hval). */
WG__PRIV void wg__amd_supervariables(wg__amd *m, int p) {
  int k, n = m->n;
  const int *lp = m->iw + m->pe[p];
  for (k = 0; k < m->len[p]; k++) {
    int i = lp[k], hb = (int)((unsigned)m->hval[i] % (unsigned)n);
    m->hnext[i] = m->hhead[hb];
    m->hhead[hb] = i;
  }
  for (k = 0; k < m->len[p]; k++) {
    int i = lp[k], hb = (int)((unsigned)m->hval[i] % (unsigned)n), a;
    if (m->hhead[hb] < 0) continue;
    for (a = m->hhead[hb]; a >= 0; a = m->hnext[a]) {
      int prevb = a, b;
      if (m->nv[a] == 0) continue;
      for (b = m->hnext[a]; b >= 0; b = m->hnext[b]) {
        if (m->nv[b] != 0 && m->hval[b] == m->hval[a] &&
            wg__amd_same_lists(m, a, b)) {
          int wb = -m->nv[b];
          m->nv[a] -= wb; /* both negative while in L_p */
          m->nv[b] = 0;
          m->kind[b] = 2;
          m->degree[a] -= wb;
          if (m->degree[a] < 0) m->degree[a] = 0;
          m->member_next[m->member_last[a]] = b;
          m->member_last[a] = m->member_last[b];
          m->hnext[prevb] = m->hnext[b];
        } else {
          prevb = b;
        }
      }
    }
    m->hhead[hb] = -1;
  }
}

/* Order the n nodes of the symmetric graph (adjacency xadj/adj, no self
 * loops, both directions); order[k] = node eliminated k-th. 0 = no memory. */
WG__PRIV int wg__amd_order(const wg_allocator *al, int n, const int *xadj,
                           const int *adj, int *order) {
  wg__amd m;
  int i, k = 0, nout = 0, dense, ndense = 0;
  memset(&m, 0, sizeof m);
  m.al = al;
  m.n = n;
  m.iwcap = (size_t)xadj[n] + (size_t)n + 16;
  m.iw = WG__ALLOC(al, int, m.iwcap);
  m.pe = WG__ALLOC(al, size_t, n);
  m.len = WG__ALLOC(al, int, n);
  m.elen = WG__ALLOC(al, int, n);
  m.nv = WG__ALLOC(al, int, n);
  m.kind = WG__ALLOC(al, int, n);
  m.degree = WG__ALLOC(al, int, n);
  m.esize = WG__ALLOC(al, int, n);
  m.head = WG__ALLOC(al, int, (size_t)n + 1);
  m.next = WG__ALLOC(al, int, n);
  m.prev = WG__ALLOC(al, int, n);
  m.wstamp = WG__CALLOC(al, int, n);
  m.wval = WG__ALLOC(al, int, n);
  m.member_next = WG__ALLOC(al, int, n);
  m.member_last = WG__ALLOC(al, int, n);
  m.hhead = WG__ALLOC(al, int, n);
  m.hnext = WG__ALLOC(al, int, n);
  m.hval = WG__ALLOC(al, int, n);
  if (!m.iw || !m.pe || !m.len || !m.elen || !m.nv || !m.kind || !m.degree ||
      !m.esize || !m.head || !m.next || !m.prev || !m.wstamp || !m.wval ||
      !m.member_next || !m.member_last || !m.hhead || !m.hnext || !m.hval) {
    wg__amd_free(&m);
    return 0;
  }
  if (xadj[n] > 0) memcpy(m.iw, adj, sizeof(int) * (size_t)xadj[n]);
  m.iwlen = (size_t)xadj[n];
  for (i = 0; i <= n; i++) {
    if (i < n) m.head[i] = -1;
  }
  m.head[n] = -1;
  m.mindeg = n;
  /* dense rows (degree above 10 sqrt(n), at least 16) are left out and
     ordered last, as in the paper's section 5, so that they cannot make
     every elimination step cost O(n) */
  dense = (int)(10.0 * sqrt((double)n));
  if (dense < 16) dense = 16;
  for (i = 0; i < n; i++) {
    m.pe[i] = (size_t)xadj[i];
    m.len[i] = xadj[i + 1] - xadj[i];
    m.elen[i] = 0;
    m.nv[i] = 1;
    m.kind[i] = 0;
    m.member_next[i] = -1;
    m.member_last[i] = i;
    m.hhead[i] = -1;
    if (m.len[i] > dense) {
      m.kind[i] = 2;
      m.nv[i] = 0;
      ndense++;
    }
  }
  for (i = 0; i < n; i++) {
    int q, d = 0;
    if (m.kind[i] != 0) continue;
    for (q = xadj[i]; q < xadj[i + 1]; q++) d += m.kind[adj[q]] == 0;
    m.degree[i] = d;
    wg__amd_bucket_insert(&m, i);
  }
  while (k < n - ndense) {
    int p, degme, nvp, j, r;
    while (m.mindeg < n && m.head[m.mindeg] < 0) m.mindeg++;
    p = m.head[m.mindeg];
    if (p < 0) break; /* cannot happen; the rest is appended below */
    wg__amd_bucket_remove(&m, p);
    nvp = m.nv[p];
    m.nv[p] = -nvp; /* p is not part of its own L_p */
    degme = wg__amd_build_element(&m, p);
    if (degme < 0) {
      wg__amd_free(&m);
      return 0;
    }
    k += nvp;
    for (j = p; j >= 0; j = m.member_next[j]) order[nout++] = j;
    wg__amd_outside_counts(&m, p);
    for (r = 0; r < m.len[p]; r++) {
      int v = m.iw[m.pe[p] + (size_t)r];
      m.hval[v] = (int)(wg__amd_update_variable(&m, v, p, degme,
                                                n - ndense - k) &
                        0x7fffffffu);
    }
    wg__amd_supervariables(&m, p);
    /* restore weights, drop merged variables from L_p, back to buckets */
    {
      int w = 0, *lp = m.iw + m.pe[p];
      for (r = 0; r < m.len[p]; r++) {
        int v = lp[r];
        if (m.nv[v] == 0) continue;
        m.nv[v] = -m.nv[v];
        lp[w++] = v;
        wg__amd_bucket_insert(&m, v);
      }
      m.len[p] = w;
    }
    m.nv[p] = nvp;
    m.kind[p] = 1;
    m.esize[p] = degme;
  }
  if (nout + ndense < n) { /* only if the invariants broke: stay valid */
    for (i = 0; i < n; i++) m.wstamp[i] = 0;
    for (i = 0; i < nout; i++) m.wstamp[order[i]] = 1;
    for (i = 0; i < n; i++)
      if (!m.wstamp[i] && xadj[i + 1] - xadj[i] <= dense) order[nout++] = i;
  }
  for (i = 0; i < n; i++)
    if (xadj[i + 1] - xadj[i] > dense) order[nout++] = i; /* dense, last */
  wg__amd_free(&m);
  return nout == n;
}

/* Adjacency (both directions, no diagonal, no duplicates) of the graph of
 * a's lower-triangle pattern compressed by blocks of bs consecutive
 * variables (node = variable / bs). Each pair (I > J) is found once per
 * block column J with a marker, so nothing needs removing afterwards. */
WG__PRIV int wg__block_graph(const wg_allocator *al, const wg_sparse *a,
                             int bs, int nb, int **xadj_out, int **adj_out) {
  int j, q, J, r, pass, *xadj, *adj = NULL, *mark, *fill;
  size_t total = 0;
  xadj = WG__CALLOC(al, int, (size_t)nb + 1);
  mark = WG__ALLOC(al, int, (size_t)nb + 1);
  fill = WG__ALLOC(al, int, (size_t)nb + 1);
  if (!xadj || !mark || !fill) goto fail;
  for (pass = 0; pass < 2; pass++) {
    for (J = 0; J < nb; J++) mark[J] = -1;
    for (J = 0; J < nb; J++)
      for (r = 0; r < bs; r++) {
        j = J * bs + r;
        for (q = a->colptr[j]; q < a->colptr[j + 1]; q++) {
          int I = a->rowind[q] / bs;
          if (I <= J || mark[I] == J) continue;
          mark[I] = J;
          if (pass == 0) {
            xadj[I + 1]++;
            xadj[J + 1]++;
          } else {
            adj[fill[I]++] = J;
            adj[fill[J]++] = I;
          }
        }
      }
    if (pass == 0) {
      for (J = 0; J < nb; J++) {
        total += (size_t)xadj[J + 1];
        if (total > (size_t)0x7fffffff) goto fail;
        xadj[J + 1] = (int)total;
      }
      adj = WG__ALLOC(al, int, total);
      if (!adj) goto fail;
      for (J = 0; J < nb; J++) fill[J] = xadj[J];
    }
  }
  wg__free(al, mark);
  wg__free(al, fill);
  *xadj_out = xadj;
  *adj_out = adj;
  return 1;
fail:
  wg__free(al, xadj);
  wg__free(al, mark);
  wg__free(al, fill);
  wg__free(al, adj);
  return 0;
}

/* ---- dense kernels of the supernodal factorisation -----------------------
 * Column-major blocks; no BLAS. The update kernel computes the lower part of
 * C -= A A(0:nc,:)^T for an m x k panel A (leading dimension lda) whose first
 * nc rows are the target columns, in register tiles, writing each tile
 * through row and column maps:
 *   C[rmap[r] + cmap[c]] -= sum_t A[r + t lda] A[c + t lda]
 * so the same kernel serves the update of a supernode by a descendant
 * (scattered rows, relative indices: Ng & Peyton 1993) and the trailing
 * update inside a supernode (identity maps). Rows whose map is consecutive
 * are written as vectors.
 * Tiles: 4 x 4 in portable C; on x86 with GCC or Clang also 8 x 4 with
 * AVX2/FMA and 16 x 4 with AVX-512, compiled through target attributes and
 * chosen at run time from the CPU (so no -march flag is needed). */

#ifdef WG__SP_X86
/* Keep a loaded vector in a register: some -mtune settings would fold the
   load into each of the four FMAs that use it, quadrupling the loads. */
#define WG__SP_IN_REGISTER(v) __asm__("" : "+v"(v))
#define WG__SP_AVX2_FN \
  __attribute__((target("avx2,fma"), noinline)) WG__PRIV
#define WG__SP_AVX512_FN \
  __attribute__((target("avx512f,avx2,fma"), noinline)) WG__PRIV
#endif

/* k-blocking keeps a strip of KB columns of a tile in L1 */
#define WG__SP_KB 256
/* rows of the panel per L2 block (a multiple of 16) */
#define WG__SP_MC 192
/* padded edge tiles: up to 8 rows + 4 columns */
#define WG__SP_PAD ((8 + 4) * WG__SP_KB)

/* 0 portable, 1 AVX2 + FMA, 2 AVX-512 */
WG__PRIV int wg__sp_simd_level(void) {
#ifdef WG__SP_X86
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma")) {
    if (__builtin_cpu_supports("avx512f")) return 2;
    return 1;
  }
#endif
  return 0;
}

WG__PRIV void wg__sp_tile4x4(int k, const double *a, const double *b, int lda,
                             double *c, const int *rmap, const int *cmap,
                             int mr, int nr) {
  double c00 = 0, c10 = 0, c20 = 0, c30 = 0, c01 = 0, c11 = 0, c21 = 0,
         c31 = 0, c02 = 0, c12 = 0, c22 = 0, c32 = 0, c03 = 0, c13 = 0,
         c23 = 0, c33 = 0;
  double acc[4][4];
  int t, r, cc;
  for (t = 0; t < k; t++) {
    const double *at = a + (size_t)t * lda, *bt = b + (size_t)t * lda;
    double a0 = at[0], a1 = at[1], a2 = at[2], a3 = at[3];
    double b0 = bt[0], b1 = bt[1], b2 = bt[2], b3 = bt[3];
    c00 += a0 * b0; c10 += a1 * b0; c20 += a2 * b0; c30 += a3 * b0;
    c01 += a0 * b1; c11 += a1 * b1; c21 += a2 * b1; c31 += a3 * b1;
    c02 += a0 * b2; c12 += a1 * b2; c22 += a2 * b2; c32 += a3 * b2;
    c03 += a0 * b3; c13 += a1 * b3; c23 += a2 * b3; c33 += a3 * b3;
  }
  acc[0][0] = c00; acc[0][1] = c10; acc[0][2] = c20; acc[0][3] = c30;
  acc[1][0] = c01; acc[1][1] = c11; acc[1][2] = c21; acc[1][3] = c31;
  acc[2][0] = c02; acc[2][1] = c12; acc[2][2] = c22; acc[2][3] = c32;
  acc[3][0] = c03; acc[3][1] = c13; acc[3][2] = c23; acc[3][3] = c33;
  for (cc = 0; cc < nr; cc++)
    for (r = 0; r < mr; r++) c[rmap[r] + cmap[cc]] -= acc[cc][r];
}

#ifdef WG__SP_X86
WG__SP_AVX2_FN void wg__sp_tile8x4_avx2(int k, const double *a,
                                        const double *b, int lda, double *c,
                                        const int *rmap, const int *cmap,
                                        int mr, int nr) {
  __m256d c00 = _mm256_setzero_pd(), c01 = _mm256_setzero_pd();
  __m256d c10 = _mm256_setzero_pd(), c11 = _mm256_setzero_pd();
  __m256d c20 = _mm256_setzero_pd(), c21 = _mm256_setzero_pd();
  __m256d c30 = _mm256_setzero_pd(), c31 = _mm256_setzero_pd();
  double acc[4][8];
  int t, r, cc;
  for (t = 0; t < k; t++) {
    const double *at = a + (size_t)t * lda, *bt = b + (size_t)t * lda;
    __m256d a0 = _mm256_loadu_pd(at), a1 = _mm256_loadu_pd(at + 4), bb;
    WG__SP_IN_REGISTER(a0);
    WG__SP_IN_REGISTER(a1);
    bb = _mm256_broadcast_sd(bt);
    c00 = _mm256_fmadd_pd(a0, bb, c00);
    c01 = _mm256_fmadd_pd(a1, bb, c01);
    bb = _mm256_broadcast_sd(bt + 1);
    c10 = _mm256_fmadd_pd(a0, bb, c10);
    c11 = _mm256_fmadd_pd(a1, bb, c11);
    bb = _mm256_broadcast_sd(bt + 2);
    c20 = _mm256_fmadd_pd(a0, bb, c20);
    c21 = _mm256_fmadd_pd(a1, bb, c21);
    bb = _mm256_broadcast_sd(bt + 3);
    c30 = _mm256_fmadd_pd(a0, bb, c30);
    c31 = _mm256_fmadd_pd(a1, bb, c31);
  }
  if (mr == 8 && rmap[7] - rmap[0] == 7) {
    __m256d v[8];
    v[0] = c00; v[1] = c01; v[2] = c10; v[3] = c11;
    v[4] = c20; v[5] = c21; v[6] = c30; v[7] = c31;
    for (cc = 0; cc < nr; cc++) {
      double *dst = c + rmap[0] + cmap[cc];
      _mm256_storeu_pd(dst, _mm256_sub_pd(_mm256_loadu_pd(dst), v[2 * cc]));
      _mm256_storeu_pd(dst + 4,
                       _mm256_sub_pd(_mm256_loadu_pd(dst + 4), v[2 * cc + 1]));
    }
    return;
  }
  _mm256_storeu_pd(acc[0], c00); _mm256_storeu_pd(acc[0] + 4, c01);
  _mm256_storeu_pd(acc[1], c10); _mm256_storeu_pd(acc[1] + 4, c11);
  _mm256_storeu_pd(acc[2], c20); _mm256_storeu_pd(acc[2] + 4, c21);
  _mm256_storeu_pd(acc[3], c30); _mm256_storeu_pd(acc[3] + 4, c31);
  for (cc = 0; cc < nr; cc++)
    for (r = 0; r < mr; r++) c[rmap[r] + cmap[cc]] -= acc[cc][r];
}

/* 16 x 4 tile in eight 512-bit accumulators (full tiles only). */
WG__SP_AVX512_FN void wg__sp_tile16x4_avx512(int k, const double *a,
                                             const double *b, int lda,
                                             double *c, const int *rmap,
                                             const int *cmap) {
  __m512d c00 = _mm512_setzero_pd(), c01 = _mm512_setzero_pd();
  __m512d c10 = _mm512_setzero_pd(), c11 = _mm512_setzero_pd();
  __m512d c20 = _mm512_setzero_pd(), c21 = _mm512_setzero_pd();
  __m512d c30 = _mm512_setzero_pd(), c31 = _mm512_setzero_pd();
  double acc[4][16];
  int t, r, cc;
  for (t = 0; t < k; t++) {
    const double *at = a + (size_t)t * lda, *bt = b + (size_t)t * lda;
    __m512d a0 = _mm512_loadu_pd(at), a1 = _mm512_loadu_pd(at + 8), bb;
    WG__SP_IN_REGISTER(a0);
    WG__SP_IN_REGISTER(a1);
    bb = _mm512_set1_pd(bt[0]);
    c00 = _mm512_fmadd_pd(a0, bb, c00);
    c01 = _mm512_fmadd_pd(a1, bb, c01);
    bb = _mm512_set1_pd(bt[1]);
    c10 = _mm512_fmadd_pd(a0, bb, c10);
    c11 = _mm512_fmadd_pd(a1, bb, c11);
    bb = _mm512_set1_pd(bt[2]);
    c20 = _mm512_fmadd_pd(a0, bb, c20);
    c21 = _mm512_fmadd_pd(a1, bb, c21);
    bb = _mm512_set1_pd(bt[3]);
    c30 = _mm512_fmadd_pd(a0, bb, c30);
    c31 = _mm512_fmadd_pd(a1, bb, c31);
  }
  if (rmap[15] - rmap[0] == 15) {
    __m512d v[8];
    v[0] = c00; v[1] = c01; v[2] = c10; v[3] = c11;
    v[4] = c20; v[5] = c21; v[6] = c30; v[7] = c31;
    for (cc = 0; cc < 4; cc++) {
      double *dst = c + rmap[0] + cmap[cc];
      _mm512_storeu_pd(dst, _mm512_sub_pd(_mm512_loadu_pd(dst), v[2 * cc]));
      _mm512_storeu_pd(dst + 8,
                       _mm512_sub_pd(_mm512_loadu_pd(dst + 8), v[2 * cc + 1]));
    }
    return;
  }
  _mm512_storeu_pd(acc[0], c00); _mm512_storeu_pd(acc[0] + 8, c01);
  _mm512_storeu_pd(acc[1], c10); _mm512_storeu_pd(acc[1] + 8, c11);
  _mm512_storeu_pd(acc[2], c20); _mm512_storeu_pd(acc[2] + 8, c21);
  _mm512_storeu_pd(acc[3], c30); _mm512_storeu_pd(acc[3] + 8, c31);
  for (cc = 0; cc < 4; cc++)
    for (r = 0; r < 16; r++) c[rmap[r] + cmap[cc]] -= acc[cc][r];
}

WG__SP_AVX2_FN void wg__sp_axpy_neg_avx2(int n, double f, const double *x,
                                         double *y) {
  int i = 0;
  __m256d vf = _mm256_set1_pd(f);
  for (; i + 4 <= n; i += 4)
    _mm256_storeu_pd(y + i, _mm256_fnmadd_pd(vf, _mm256_loadu_pd(x + i),
                                             _mm256_loadu_pd(y + i)));
  for (; i < n; i++) y[i] -= f * x[i];
}

WG__SP_AVX2_FN double wg__sp_dot_avx2(int n, const double *x, const double *y) {
  int i = 0;
  double acc[4], s;
  __m256d v0 = _mm256_setzero_pd(), v1 = _mm256_setzero_pd();
  for (; i + 8 <= n; i += 8) {
    v0 = _mm256_fmadd_pd(_mm256_loadu_pd(x + i), _mm256_loadu_pd(y + i), v0);
    v1 = _mm256_fmadd_pd(_mm256_loadu_pd(x + i + 4),
                         _mm256_loadu_pd(y + i + 4), v1);
  }
  _mm256_storeu_pd(acc, _mm256_add_pd(v0, v1));
  s = (acc[0] + acc[1]) + (acc[2] + acc[3]);
  for (; i < n; i++) s += x[i] * y[i];
  return s;
}
#endif

/* One tile of at most mr_full x 4 (mr_full = 4 portable, 8 with AVX2);
 * edge tiles go through a zero-padded copy so the kernel never reads past
 * the panel. */
WG__PRIV void wg__sp_tile(int level, int k, const double *a, const double *b,
                          int lda, double *c, const int *rmap, const int *cmap,
                          int mr, int nr, double *pad) {
  int mfull = level > 0 ? 8 : 4;
  if (mr < mfull || nr < 4) {
    int t, r, ld = mfull + 4;
    for (t = 0; t < k; t++) {
      const double *at = a + (size_t)t * lda, *bt = b + (size_t)t * lda;
      double *pt = pad + (size_t)t * ld;
      for (r = 0; r < mfull; r++) pt[r] = r < mr ? at[r] : 0.0;
      for (r = 0; r < 4; r++) pt[mfull + r] = r < nr ? bt[r] : 0.0;
    }
    a = pad;
    b = pad + mfull;
    lda = ld;
  }
#ifdef WG__SP_X86
  if (level > 0) {
    wg__sp_tile8x4_avx2(k, a, b, lda, c, rmap, cmap, mr, nr);
    return;
  }
#endif
  wg__sp_tile4x4(k, a, b, lda, c, rmap, cmap, mr, nr);
}

/* Lower part of C -= A A(0:nc,:)^T (see above); pad holds WG__SP_PAD
 * doubles. */
WG__PRIV void wg__sp_update(int level, int m, int nc, int k, const double *a,
                            int lda, double *c, const int *rmap,
                            const int *cmap, double *pad) {
  int t0, c0, r0, rb, mstep = level > 0 ? 8 : 4;
  for (t0 = 0; t0 < k; t0 += WG__SP_KB) {
    int kb = k - t0 < WG__SP_KB ? k - t0 : WG__SP_KB;
    const double *ak = a + (size_t)t0 * lda;
    /* row blocks of WG__SP_MC rows: a block of the panel stays in L2 while
       every column tile passes over it */
    for (rb = 0; rb < m; rb += WG__SP_MC) {
      int rend = m - rb < WG__SP_MC ? m : rb + WG__SP_MC;
      for (c0 = 0; c0 < nc && c0 < rend; c0 += 4) {
        int nr = nc - c0 < 4 ? nc - c0 : 4;
        /* rows from the tile containing the diagonal: the strictly upper
           part of a diagonal tile is computed but lands in unused storage */
        r0 = c0 - c0 % mstep;
        if (r0 < rb) r0 = rb;
        while (r0 < rend) {
          int mr = rend - r0 < mstep ? rend - r0 : mstep;
#ifdef WG__SP_X86
          if (level == 2 && rend - r0 >= 16 && nr == 4) {
            wg__sp_tile16x4_avx512(kb, ak + r0, ak + c0, lda, c, rmap + r0,
                                   cmap + c0);
            r0 += 16;
            continue;
          }
#endif
          wg__sp_tile(level, kb, ak + r0, ak + c0, lda, c, rmap + r0,
                      cmap + c0, mr, nr, pad);
          r0 += mstep;
        }
      }
    }
  }
}

/* y[0:n] -= f x[0:n]: the level-2 step of the panels. */
WG__PRIV void wg__sp_axpy_neg(int level, int n, double f, const double *x,
                              double *y) {
  int i;
#ifdef WG__SP_X86
  if (level > 0) {
    wg__sp_axpy_neg_avx2(n, f, x, y);
    return;
  }
#endif
  (void)level;
  for (i = 0; i < n; i++) y[i] -= f * x[i];
}

WG__PRIV double wg__sp_dot(int level, int n, const double *x,
                           const double *y) {
  int i;
  double s = 0;
#ifdef WG__SP_X86
  if (level > 0) return wg__sp_dot_avx2(n, x, y);
#endif
  (void)level;
  for (i = 0; i < n; i++) s += x[i] * y[i];
  return s;
}

/* Lower part of the trailing block (rows and columns from col0 + k) minus
 * the product of columns col0 .. col0+k-1 with their own rows: a call of
 * wg__sp_update on the supernode's own block. */
WG__PRIV void wg__sp_trailing(int level, double *x, int nr, int col0, int k,
                              int ncend, int *rmap, int *cmap, double *pad) {
  int i, first = col0 + k, m = nr - first, ntc = ncend - first;
  if (ntc <= 0) return;
  for (i = 0; i < m; i++) rmap[i] = i;
  for (i = 0; i < ntc; i++) cmap[i] = i * nr;
  wg__sp_update(level, m, ntc, k, x + (size_t)col0 * nr + first, nr,
                x + (size_t)first * nr + first, rmap, cmap, pad);
}

/* Dense Cholesky of the nr x nc supernode block x (ld nr): the nc x nc
 * diagonal block is factored and the rows below are solved against it
 * (L21 = A21 L11^-T). Right-looking by panels of WG__SP_NB columns, each
 * panel by sub-panels of 4 columns: the columns of a sub-panel unblocked
 * (scale, rank-1 updates inside the sub-panel), then the rest of the panel
 * and, at the panel's end, the trailing block through wg__sp_update (Golub
 * & Van Loan, Matrix Computations, 4th ed., 4.2.9 / 4.2.10). Returns the
 * failing column, or -1. */
#define WG__SP_NB 64
WG__PRIV int wg__sp_dense_factor(int level, double *x, int nr, int nc,
                                 int *rmap, int *cmap, double *pad) {
  int jb, jj, j, j2, i;
  for (jb = 0; jb < nc; jb += WG__SP_NB) {
    int b = nc - jb < WG__SP_NB ? nc - jb : WG__SP_NB;
    for (jj = jb; jj < jb + b; jj += 4) {
      int bb = jb + b - jj < 4 ? jb + b - jj : 4;
      for (j = jj; j < jj + bb; j++) {
        double *xj = x + (size_t)j * nr, d = xj[j], inv;
        if (!(d > 0) || !wg__isfinite(d)) return j;
        d = sqrt(d);
        xj[j] = d;
        inv = 1.0 / d;
        for (i = j + 1; i < nr; i++) xj[i] *= inv;
        for (j2 = j + 1; j2 < jj + bb; j2++)
          wg__sp_axpy_neg(level, nr - j2, xj[j2], xj + j2,
                          x + (size_t)j2 * nr + j2);
      }
      wg__sp_trailing(level, x, nr, jj, bb, jb + b, rmap, cmap, pad);
    }
    wg__sp_trailing(level, x, nr, jb, b, nc, rmap, cmap, pad);
  }
  return -1;
}
/* ---- supernodal Cholesky --------------------------------------------------
 * Symbolic analysis (once per pattern): ordering; elimination tree (Liu
 * 1990) and its postorder, folded into the permutation so that every
 * supernode is a range of consecutive columns; column counts; fundamental
 * supernodes (Liu, Ng, Peyton 1993) merged into relaxed supernodes (Ashcraft
 * & Grimes 1989) when few explicit zeros result; the row pattern of each
 * supernode as the union of its columns of P A P^T and its children's rows;
 * the map from every entry of A to its slot in L.
 * Numeric factorisation: left-looking supernodal (Ng & Peyton 1993; Rothberg
 * & Gupta 1993): supernode J receives the updates of every descendant K
 * whose rows meet J's columns (K waits in a linked list of J until then),
 * then is factored densely. */

struct wg_cholesky {
  wg_allocator allocator;
  int n;
  int block_size;
  wg_ordering ordering;
  int *perm;  /* perm[k] = original column eliminated k-th */
  int *iperm; /* iperm[perm[k]] = k */
  int *a_colptr, *a_rowind; /* analysed pattern */
  /* assembly of A into L, grouped by supernode: entry asrc[t] of A goes
     to slot adst[t] of lx, for t in [sap[s], sap[s+1]) */
  int *sap, *asrc;
  size_t *adst;
  int ns;       /* supernodes */
  int *sfirst;  /* ns + 1: columns sfirst[s] .. sfirst[s+1]-1 */
  int *snode;   /* n: supernode of a column */
  int *srowp;   /* ns + 1: rows of s are srows[srowp[s] .. srowp[s+1]) */
  int *srows;   /* sorted; the first ncols are the supernode's columns */
  size_t *sxp;  /* ns + 1: block of s is lx[sxp[s] ..), nrows x ncols */
  double *lx;
  /* numeric workspace, allocated in analyze */
  int *relmap, *rmap, *cmap, *lhead, *lnext, *lpos;
  double *pad, *x, *tmp;
  int valid;
  int simd; /* kernel level: 0 portable, 1 AVX2, 2 AVX-512 */
  size_t factor_nnz, factor_storage;
  double flops;
};

/* The options as the analysis uses them. An unknown ordering or a
 * negative block size is WG_ERR_INVALID_ARG (not coerced to a default:
 * a caller's typo must not pass silently); block size 0 and 1 are scalar. */
WG__PRIV wg_status wg__cholesky_resolve_options(const wg_cholesky_options *in,
                                                wg_ordering *ordering,
                                                int *block_size,
                                                wg_error *err) {
  *ordering = in ? in->ordering : WG_ORDERING_DEFAULT;
  *block_size = in ? in->block_size : 0;
  if ((int)*ordering < (int)WG_ORDERING_DEFAULT ||
      (int)*ordering > (int)WG_ORDERING_NESTED_DISSECTION)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "cholesky: unknown ordering %d", (int)*ordering);
  if (*block_size < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "cholesky: block size %d (0 or 1: scalar, >= 2: blocks)",
                    *block_size);
  if (*block_size < 1) *block_size = 1;
  return WG_OK;
}

WGDEF void wg_cholesky_free(wg_cholesky *c) {
  wg_allocator al;
  if (!c) return;
  al = c->allocator;
  wg__free(&al, c->perm);
  wg__free(&al, c->iperm);
  wg__free(&al, c->a_colptr);
  wg__free(&al, c->a_rowind);
  wg__free(&al, c->sap);
  wg__free(&al, c->asrc);
  wg__free(&al, c->adst);
  wg__free(&al, c->sfirst);
  wg__free(&al, c->snode);
  wg__free(&al, c->srowp);
  wg__free(&al, c->srows);
  wg__free(&al, c->sxp);
  wg__free(&al, c->lx);
  wg__free(&al, c->relmap);
  wg__free(&al, c->rmap);
  wg__free(&al, c->cmap);
  wg__free(&al, c->lhead);
  wg__free(&al, c->lnext);
  wg__free(&al, c->lpos);
  wg__free(&al, c->pad);
  wg__free(&al, c->x);
  wg__free(&al, c->tmp);
  wg__free(&al, c);
}

WGDEF void wg_cholesky_get_info(const wg_cholesky *c, wg_cholesky_info *info) {
  if (!info) return;
  memset(info, 0, sizeof *info);
  if (!c) return;
  info->n = c->n;
  info->factor_nnz = c->factor_nnz;
  info->flops = c->flops;
  info->supernodes = c->ns;
  info->factor_storage = c->factor_storage;
}

WGDEF const int *wg_cholesky_permutation(const wg_cholesky *c) {
  return c ? c->perm : NULL;
}

/* One triangle of P A P^T by columns, from the lower triangle of A:
 * upper = 1 gives column j = rows i <= j (the rows of L's row j), upper = 0
 * column j = rows i >= j. Rows are not sorted. */
WG__PRIV int wg__permuted_triangle(const wg_allocator *al, const wg_sparse *a,
                                   const int *iperm, int upper, int **pp,
                                   int **pi) {
  int n = a->ncols, j, q, *cp, *ci, *w;
  cp = WG__CALLOC(al, int, (size_t)n + 1);
  w = WG__ALLOC(al, int, (size_t)n + 1);
  ci = NULL;
  if (!cp || !w) goto fail;
  for (j = 0; j < n; j++)
    for (q = a->colptr[j]; q < a->colptr[j + 1]; q++) {
      int i = a->rowind[q], u, v;
      if (i < j) continue;
      u = iperm[i];
      v = iperm[j];
      cp[((u > v) == (upper != 0) ? u : v) + 1]++;
    }
  for (j = 0; j < n; j++) cp[j + 1] += cp[j];
  for (j = 0; j < n; j++) w[j] = cp[j];
  ci = WG__ALLOC(al, int, cp[n]);
  if (!ci) goto fail;
  for (j = 0; j < n; j++)
    for (q = a->colptr[j]; q < a->colptr[j + 1]; q++) {
      int i = a->rowind[q], u, v, col, row;
      if (i < j) continue;
      u = iperm[i];
      v = iperm[j];
      col = (u > v) == (upper != 0) ? u : v;
      row = col == u ? v : u;
      ci[w[col]++] = row;
    }
  wg__free(al, w);
  *pp = cp;
  *pi = ci;
  return 1;
fail:
  wg__free(al, cp);
  wg__free(al, w);
  wg__free(al, ci);
  return 0;
}

/* Elimination tree from the upper triangle by columns (Liu 1990: for each
 * k, follow each i < k of column k up through the path-compressed ancestors
 * to its root, which becomes a child of k; Davis 2006, 4.1). */
WG__PRIV void wg__etree(int n, const int *cp, const int *ci, int *parent,
                        int *ancestor) {
  int k, q;
  for (k = 0; k < n; k++) {
    parent[k] = -1;
    ancestor[k] = -1;
    for (q = cp[k]; q < cp[k + 1]; q++) {
      int i = ci[q];
      while (i != -1 && i < k) {
        int next = ancestor[i];
        ancestor[i] = k;
        if (next == -1) parent[i] = k;
        i = next;
      }
    }
  }
}

/* Postorder of a forest by depth-first search (Liu 1990; Davis 2006, 4.3):
 * post[k] = node numbered k. head/next/stack: n ints each. */
WG__PRIV void wg__postorder(int n, const int *parent, int *post, int *head,
                            int *next, int *stack) {
  int j, k = 0;
  for (j = 0; j < n; j++) head[j] = -1;
  for (j = n - 1; j >= 0; j--) {
    if (parent[j] < 0) continue;
    next[j] = head[parent[j]];
    head[parent[j]] = j;
  }
  for (j = 0; j < n; j++) {
    int top = 0;
    if (parent[j] >= 0) continue;
    stack[top++] = j;
    while (top > 0) {
      int p = stack[top - 1], child = head[p];
      if (child < 0) {
        top--;
        post[k++] = p;
      } else {
        head[p] = next[child];
        stack[top++] = child;
      }
    }
  }
}

/* Column counts of L (diagonal included) in almost linear time (Gilbert,
 * Ng & Peyton, "An efficient algorithm to compute row and column counts
 * for sparse Cholesky factorization", SIAM J. Matrix Anal. Appl. 15,
 * 1994; Davis 2006, 4.5). Needs a postordered tree (parent[j] > j).
 * count(j) = number of row subtrees T_i holding j. Each T_i is the union of
 * the tree paths from its leaves up to i; with weight +1 at every leaf, -1
 * at the least common ancestor of consecutive leaves (in postorder) and -1
 * at parent(i), the weights summed over the subtree of j count 1 for each
 * T_i holding j. A node j is a leaf of T_i when first(j), the first
 * descendant of j, comes after the previous entry of row i; the least
 * common ancestors come from Tarjan's offline disjoint sets (path halving).
 * lp/li: the lower triangle by columns (rows i > j of column j); w: 4n ints
 * of workspace. */
WG__PRIV void wg__colcounts(int n, const int *lp, const int *li,
                            const int *parent, int *count, int *w) {
  int *first = w, *prevnbr = w + n, *prevleaf = w + 2 * (size_t)n;
  int *anc = w + 3 * (size_t)n, j, q;
  for (j = 0; j < n; j++) {
    first[j] = j;
    prevnbr[j] = -1;
    prevleaf[j] = -1;
    anc[j] = j;
    count[j] = 0;
  }
  for (j = 0; j < n; j++) {
    if (parent[j] >= 0 && first[j] < first[parent[j]])
      first[parent[j]] = first[j];
    if (parent[j] >= 0) count[parent[j]]--; /* -1 at parent(i), i = j */
  }
  for (j = 0; j < n; j++) {
    /* rows i >= j with an entry in column j: those below, then i = j */
    for (q = lp[j]; q <= lp[j + 1]; q++) {
      int i = q < lp[j + 1] ? li[q] : j;
      if (i < j) continue;
      if (first[j] > prevnbr[i]) { /* j is a leaf of T_i */
        count[j]++;
        if (prevleaf[i] >= 0) {
          int a = prevleaf[i];
          while (anc[a] != a) { /* find with path halving */
            anc[a] = anc[anc[a]];
            a = anc[a];
          }
          count[a]--;
        }
        prevleaf[i] = j;
      }
      prevnbr[i] = j;
    }
    if (parent[j] >= 0) anc[j] = parent[j];
  }
  for (j = 0; j < n; j++)
    if (parent[j] >= 0) count[parent[j]] += count[j];
}

/* Fundamental supernodes: j+1 continues j's supernode when it is j's
 * parent, j is its only child, and count[j] = count[j+1] + 1. Then relaxed
 * amalgamation of a supernode with its parent supernode when that is the
 * next one (so the columns stay consecutive) and the explicit zeros stay
 * few (size limits 4 / 16 / 48 columns with zero fractions 0.8 / 0.1 /
 * 0.05, the usual relaxation parameters). Writes sfirst (ns + 1 entries)
 * and the row count of each supernode; returns ns. nchild: n ints. */
#ifndef WG__SP_R1
#define WG__SP_R1 4
#define WG__SP_R2 16
#define WG__SP_R3 48
#define WG__SP_Z3 0.1
#define WG__SP_Z4 0.05
#endif
WG__PRIV int wg__supernodes(int n, const int *parent, const int *count,
                            int *nchild, int *sfirst, int *scount) {
  int j, ns = 0, g;
  double gtrue = 0;
  for (j = 0; j < n; j++) nchild[j] = 0;
  for (j = 0; j < n; j++)
    if (parent[j] >= 0) nchild[parent[j]]++;
  for (j = 0; j < n; j++) {
    if (j > 0 && parent[j - 1] == j && nchild[j] == 1 &&
        count[j - 1] == count[j] + 1)
      continue;
    sfirst[ns++] = j;
  }
  sfirst[ns] = n;
  /* relaxed amalgamation, left to right: group g absorbs the next
     supernode when that one holds the parent of g's last column */
  g = 0;
  if (ns > 0) {
    int gf = sfirst[0], gl = sfirst[1] - 1, s;
    gtrue = 0;
    for (j = gf; j <= gl; j++) gtrue += count[j];
    for (s = 1; s <= ns; s++) {
      int merged = 0;
      if (s < ns && parent[gl] == sfirst[s]) {
        int tf = sfirst[s], tl = sfirst[s + 1] - 1;
        double ttrue = 0, ncols = tl - gf + 1, below = count[tf] - (tl - tf + 1);
        double nrows = ncols + below, entries, zfrac;
        for (j = tf; j <= tl; j++) ttrue += count[j];
        entries = ncols * nrows - ncols * (ncols - 1) / 2;
        zfrac = (entries - gtrue - ttrue) / entries;
        if (ncols <= WG__SP_R1 || (ncols <= WG__SP_R2 && zfrac < 0.8) ||
            (ncols <= WG__SP_R3 && zfrac < WG__SP_Z3) || zfrac < WG__SP_Z4) {
          merged = 1;
          gl = tl;
          gtrue += ttrue;
        }
      }
      if (!merged) {
        /* close group g = [gf, gl] */
        sfirst[g] = gf;
        scount[g] = (gl - gf + 1) + count[gl] - 1;
        g++;
        if (s < ns) {
          gf = sfirst[s];
          gl = sfirst[s + 1] - 1;
          gtrue = 0;
          for (j = gf; j <= gl; j++) gtrue += count[j];
        }
      }
    }
  }
  sfirst[g] = n;
  return g;
}

/* Row pattern of every supernode: its columns, then the rows > its last
 * column of P A P^T's lower triangle in its columns and of its children
 * supernodes, sorted. lp/li: lower triangle by columns. Returns 0 when a
 * count disagrees with the column counts (cannot happen). */
WG__PRIV int wg__supernode_rows(wg_cholesky *c, const int *lp, const int *li,
                                const int *sparent, int *mark, int *chead,
                                int *cnext) {
  int s, j, q, ns = c->ns;
  for (j = 0; j < c->n; j++) mark[j] = -1;
  for (s = 0; s < ns; s++) chead[s] = -1;
  for (s = ns - 1; s >= 0; s--)
    if (sparent[s] >= 0) {
      cnext[s] = chead[sparent[s]];
      chead[sparent[s]] = s;
    }
  for (s = 0; s < ns; s++) {
    int f = c->sfirst[s], l = c->sfirst[s + 1] - 1, *rows = c->srows + c->srowp[s];
    int nr = 0, want = c->srowp[s + 1] - c->srowp[s], ch;
    for (j = f; j <= l; j++) {
      rows[nr++] = j;
      mark[j] = s;
    }
    for (j = f; j <= l; j++)
      for (q = lp[j]; q < lp[j + 1]; q++) {
        int i = li[q];
        if (mark[i] == s) continue;
        if (nr >= want) return 0;
        mark[i] = s;
        rows[nr++] = i;
      }
    for (ch = chead[s]; ch >= 0; ch = cnext[ch]) {
      const int *cr = c->srows + c->srowp[ch];
      int cn = c->srowp[ch + 1] - c->srowp[ch];
      for (q = c->sfirst[ch + 1] - c->sfirst[ch]; q < cn; q++) {
        int i = cr[q];
        if (mark[i] == s) continue;
        if (nr >= want) return 0;
        mark[i] = s;
        rows[nr++] = i;
      }
    }
    if (nr != want) return 0;
    /* sort the rows below the columns (insertion sort on short lists,
       otherwise a counting pass over the marks is not cheaper) */
    {
      int a, b, ncol = l - f + 1;
      if (nr - ncol > 32) {
        qsort(rows + ncol, (size_t)(nr - ncol), sizeof(int), wg__cmp_int);
      } else {
        for (a = ncol + 1; a < nr; a++) {
          int v = rows[a];
          for (b = a - 1; b >= ncol && rows[b] > v; b--) rows[b + 1] = rows[b];
          rows[b + 1] = v;
        }
      }
    }
  }
  return 1;
}

/* ---- nested dissection ----------------------------------------------------
 * George's automatic nested dissection (A. George, "Nested dissection of a
 * regular finite element mesh", SIAM J. Numer. Anal. 10, 1973; George & Liu,
 * Computer Solution of Large Sparse Positive Definite Systems, 1981, ch. 8):
 * a rooted level structure from a pseudo-peripheral node (found by repeated
 * breadth-first search, George & Liu 1979); the level that halves the nodes
 * is the separator, trimmed to its nodes that touch the next level; the two
 * sides are ordered first, recursively, the separator last. Parts of at
 * most WG__ND_LEAF nodes are ordered by approximate minimum degree. */

#ifndef WG__ND_BALANCE
#define WG__ND_BALANCE 0.3
#endif
#ifndef WG__ND_LEAF
#define WG__ND_LEAF 200
#endif

typedef struct wg__nd {
  const wg_allocator *al;
  const int *xadj, *adj;
  int *nodes;  /* the order being built: ranges of it are subgraphs */
  int *inset;  /* inset[v] == cur: v is in the current subgraph */
  int *seen;   /* seen[v] == bstamp: reached by the current search */
  int *level, *queue, *ranges, *flag;
  int cur, bstamp;
} wg__nd;

/* BFS from r inside the current subgraph; levels into nd->level, visit
 * order into queue. Returns the number reached; *height = last level. */
WG__PRIV int wg__nd_bfs(wg__nd *nd, int r, int *height) {
  int head = 0, tail = 0, q;
  nd->bstamp++;
  nd->queue[tail++] = r;
  nd->seen[r] = nd->bstamp;
  nd->level[r] = 0;
  while (head < tail) {
    int v = nd->queue[head++];
    for (q = nd->xadj[v]; q < nd->xadj[v + 1]; q++) {
      int u = nd->adj[q];
      if (nd->inset[u] != nd->cur || nd->seen[u] == nd->bstamp) continue;
      nd->seen[u] = nd->bstamp;
      nd->level[u] = nd->level[v] + 1;
      nd->queue[tail++] = u;
    }
  }
  *height = nd->level[nd->queue[tail - 1]];
  return tail;
}

/* Order the leaf range by AMD on its induced subgraph. 0 = no memory. */
WG__PRIV int wg__nd_leaf(wg__nd *nd, int lo, int hi) {
  int m = hi - lo, k, q, *lx, *la, *ord, cnt = 0, ok;
  const wg_allocator *al = nd->al;
  for (k = lo; k < hi; k++) nd->level[nd->nodes[k]] = k - lo; /* local id */
  for (k = lo; k < hi; k++) {
    int v = nd->nodes[k];
    for (q = nd->xadj[v]; q < nd->xadj[v + 1]; q++)
      cnt += nd->inset[nd->adj[q]] == nd->cur;
  }
  lx = WG__ALLOC(al, int, (size_t)m + 1);
  la = WG__ALLOC(al, int, cnt);
  ord = WG__ALLOC(al, int, m);
  ok = lx && la && ord;
  if (ok) {
    cnt = 0;
    for (k = lo; k < hi; k++) {
      int v = nd->nodes[k];
      lx[k - lo] = cnt;
      for (q = nd->xadj[v]; q < nd->xadj[v + 1]; q++)
        if (nd->inset[nd->adj[q]] == nd->cur) la[cnt++] = nd->level[nd->adj[q]];
    }
    lx[m] = cnt;
    ok = wg__amd_order(al, m, lx, la, ord);
    if (ok) {
      for (k = 0; k < m; k++) ord[k] = nd->nodes[lo + ord[k]];
      memcpy(nd->nodes + lo, ord, sizeof(int) * (size_t)m);
    }
  }
  wg__free(al, lx);
  wg__free(al, la);
  wg__free(al, ord);
  return ok;
}

/* Split range [lo, hi) (its nodes marked in-set with nd->cur): into a
 * connected component and the rest, or into side A, side B and separator.
 * Pushes the parts to order next; returns 0 when out of memory. */
WG__PRIV int wg__nd_split(wg__nd *nd, int lo, int hi, int *nranges) {
  int m = hi - lo, cnt, h, r, k, q, pass, j, acc, na, nb;
  int *tmp;
  if (m <= WG__ND_LEAF) return wg__nd_leaf(nd, lo, hi);
  r = nd->nodes[lo];
  cnt = wg__nd_bfs(nd, r, &h);
  if (cnt < m) { /* disconnected: the component first, then the rest */
    int w = lo;
    tmp = nd->queue + cnt; /* free scratch: n + 1 - cnt >= m - cnt */
    acc = 0;
    for (k = lo; k < hi; k++) {
      int v = nd->nodes[k];
      if (nd->seen[v] == nd->bstamp) nd->nodes[w++] = v;
      else tmp[acc++] = v;
    }
    memcpy(nd->nodes + w, tmp, sizeof(int) * (size_t)acc);
    nd->ranges[2 * *nranges] = lo;
    nd->ranges[2 * *nranges + 1] = w;
    nd->ranges[2 * *nranges + 2] = w;
    nd->ranges[2 * *nranges + 3] = hi;
    *nranges += 2;
    return 1;
  }
  /* pseudo-peripheral node: restart from a least-degree node of the last
     level while the height grows */
  for (pass = 0; pass < 8; pass++) {
    int best = -1, bestdeg = 0, h2;
    for (k = cnt - 1; k >= 0 && nd->level[nd->queue[k]] == h; k--) {
      int v = nd->queue[k], d = nd->xadj[v + 1] - nd->xadj[v];
      if (best < 0 || d < bestdeg) {
        best = v;
        bestdeg = d;
      }
    }
    cnt = wg__nd_bfs(nd, best, &h2);
    if (h2 <= h) {
      cnt = wg__nd_bfs(nd, r, &h);
      break;
    }
    r = best;
    h = h2;
  }
  if (h < 2) return wg__nd_leaf(nd, lo, hi); /* nearly complete: no cut */
  /* separator level: the smallest level whose sides both hold at least
     WG__ND_BALANCE of the nodes (the queue lists the levels in order) */
  {
    int lv = 0, start = 0, bestsize = -1, middle = -1;
    while (start < cnt) {
      int end = start;
      while (end < cnt && nd->level[nd->queue[end]] == lv) end++;
      if (lv >= 1 && lv <= h - 1 && start >= (int)(WG__ND_BALANCE * m) &&
          cnt - end >= (int)(WG__ND_BALANCE * m) &&
          (bestsize < 0 || end - start < bestsize)) {
        bestsize = end - start;
        j = lv;
      }
      if (middle < 0 && end >= m / 2 && lv >= 1 && lv <= h - 1) middle = lv;
      start = end;
      lv++;
    }
    if (bestsize < 0) j = middle >= 1 ? middle : 1; /* no balanced level */
  }
  /* the separator: the nodes of level j that touch level j + 1, or those
     of level j + 1 that touch level j, whichever are fewer; classes
     0 side A, 1 side B, 2 separator */
  {
    int s1 = 0, s2 = 0, use2;
    for (k = 0; k < cnt; k++) {
      int v = nd->queue[k], lv = nd->level[v], other;
      nd->flag[v] = 0;
      if (lv != j && lv != j + 1) continue;
      other = lv == j ? j + 1 : j;
      for (q = nd->xadj[v]; q < nd->xadj[v + 1]; q++) {
        int u = nd->adj[q];
        if (nd->inset[u] == nd->cur && nd->level[u] == other) {
          nd->flag[v] = 1;
          if (lv == j) s1++;
          else s2++;
          break;
        }
      }
    }
    use2 = s2 < s1;
    for (k = 0; k < cnt; k++) {
      int v = nd->queue[k], lv = nd->level[v], cls = lv <= j ? 0 : 1;
      if (nd->flag[v] && (lv == j) != use2) cls = 2;
      nd->flag[v] = cls;
    }
    for (k = 0; k < cnt; k++) nd->level[nd->queue[k]] = nd->flag[nd->queue[k]];
  }
  na = nb = 0;
  for (k = lo; k < hi; k++) {
    int cls = nd->level[nd->nodes[k]];
    na += cls == 0;
    nb += cls == 1;
  }
  {
    int wa = lo, wb = lo + na, wsep = lo + na + nb;
    tmp = nd->queue; /* cnt == m entries of scratch */
    for (k = lo; k < hi; k++) tmp[k - lo] = nd->nodes[k];
    for (k = 0; k < m; k++) {
      int v = tmp[k], cls = nd->level[v];
      if (cls == 0) nd->nodes[wa++] = v;
      else if (cls == 1) nd->nodes[wb++] = v;
      else nd->nodes[wsep++] = v;
    }
  }
  if (na > 0) {
    nd->ranges[2 * *nranges] = lo;
    nd->ranges[2 * *nranges + 1] = lo + na;
    (*nranges)++;
  }
  if (nb > 0) {
    nd->ranges[2 * *nranges] = lo + na;
    nd->ranges[2 * *nranges + 1] = lo + na + nb;
    (*nranges)++;
  }
  return 1;
}

/* order[k] = node eliminated k-th. 0 = no memory. */
WG__PRIV int wg__nd_order(const wg_allocator *al, int n, const int *xadj,
                          const int *adj, int *order) {
  wg__nd nd;
  int k, nranges = 0, ok = 1;
  memset(&nd, 0, sizeof nd);
  nd.al = al;
  nd.xadj = xadj;
  nd.adj = adj;
  nd.nodes = order;
  nd.inset = WG__CALLOC(al, int, (size_t)n + 1);
  nd.seen = WG__CALLOC(al, int, (size_t)n + 1);
  nd.flag = WG__ALLOC(al, int, (size_t)n + 1);
  nd.level = WG__ALLOC(al, int, (size_t)n + 1);
  nd.queue = WG__ALLOC(al, int, (size_t)n + 1);
  nd.ranges = WG__ALLOC(al, int, 4 * (size_t)n + 8);
  if (!nd.inset || !nd.seen || !nd.flag || !nd.level || !nd.queue || !nd.ranges) ok = 0;
  for (k = 0; k < n; k++) order[k] = k;
  if (ok && n > 0) {
    nd.ranges[0] = 0;
    nd.ranges[1] = n;
    nranges = 1;
  }
  while (ok && nranges > 0) {
    int lo, hi;
    nranges--;
    lo = nd.ranges[2 * nranges];
    hi = nd.ranges[2 * nranges + 1];
    if (hi - lo < 1) continue;
    nd.cur++;
    for (k = lo; k < hi; k++) nd.inset[order[k]] = nd.cur;
    ok = wg__nd_split(&nd, lo, hi, &nranges);
  }
  wg__free(al, nd.inset);
  wg__free(al, nd.seen);
  wg__free(al, nd.flag);
  wg__free(al, nd.level);
  wg__free(al, nd.queue);
  wg__free(al, nd.ranges);
  return ok;
}
/* Predicted cost of an ordering of a graph: sum of squared column counts
 * of its Cholesky factor (proportional to the flops), from the elimination
 * tree and the row-subtree counts. 0 = out of memory. */
WG__PRIV int wg__order_cost(const wg_allocator *al, int n, const int *xadj,
                            const int *adj, const int *order, double *cost) {
  int *inv = WG__ALLOC(al, int, (size_t)n + 1);
  int *cp = WG__ALLOC(al, int, (size_t)n + 1);
  int *ci = WG__ALLOC(al, int, (size_t)xadj[n] + 1);
  int *parent = WG__ALLOC(al, int, (size_t)n + 1);
  int *pparent = WG__ALLOC(al, int, (size_t)n + 1);
  int *w = WG__ALLOC(al, int, 4 * (size_t)n + 1);
  int *post = WG__ALLOC(al, int, (size_t)n + 1);
  int k, q, nz = 0;
  int ok = inv && cp && ci && parent && pparent && w && post;
  if (ok) {
    int *ip = w + 3 * (size_t)n;
    for (k = 0; k < n; k++) inv[order[k]] = k;
    for (k = 0; k < n; k++) { /* column k: its neighbours ordered before */
      int v = order[k];
      cp[k] = nz;
      for (q = xadj[v]; q < xadj[v + 1]; q++)
        if (inv[adj[q]] < k) ci[nz++] = inv[adj[q]];
    }
    cp[n] = nz;
    wg__etree(n, cp, ci, parent, w);
    /* the counts need a postordered tree; a postorder of the elimination
       tree is an equivalent ordering (same counts), and it keeps every
       entry below the diagonal */
    wg__postorder(n, parent, post, w, w + n, w + 2 * (size_t)n);
    for (k = 0; k < n; k++) ip[post[k]] = k;
    nz = 0;
    for (k = 0; k < n; k++) { /* column k: its neighbours ordered after */
      int v = order[post[k]];
      cp[k] = nz;
      for (q = xadj[v]; q < xadj[v + 1]; q++) {
        int u = ip[inv[adj[q]]];
        if (u > k) ci[nz++] = u;
      }
      pparent[k] = parent[post[k]] < 0 ? -1 : ip[parent[post[k]]];
    }
    cp[n] = nz;
    wg__colcounts(n, cp, ci, pparent, post, w);
    *cost = 0;
    for (k = 0; k < n; k++) *cost += (double)post[k] * (double)post[k];
  }
  wg__free(al, inv);
  wg__free(al, cp);
  wg__free(al, ci);
  wg__free(al, parent);
  wg__free(al, pparent);
  wg__free(al, w);
  wg__free(al, post);
  return ok;
}

/* The block ordering: AMD, nested dissection, or (default) whichever of
 * the two predicts fewer flops. 0 = out of memory. */
WG__PRIV int wg__graph_order(const wg_allocator *al, wg_ordering ord, int nb,
                             const int *xadj, const int *adj, int *border) {
  int *other, ok;
  double camd, cnd;
  if (ord == WG_ORDERING_AMD || nb <= WG__ND_LEAF)
    return wg__amd_order(al, nb, xadj, adj, border);
  if (ord == WG_ORDERING_NESTED_DISSECTION)
    return wg__nd_order(al, nb, xadj, adj, border);
  other = WG__ALLOC(al, int, nb);
  if (!other) return 0;
  ok = wg__amd_order(al, nb, xadj, adj, border) &&
       wg__nd_order(al, nb, xadj, adj, other) &&
       wg__order_cost(al, nb, xadj, adj, border, &camd) &&
       wg__order_cost(al, nb, xadj, adj, other, &cnd);
  if (ok && cnd < camd) memcpy(border, other, sizeof(int) * (size_t)nb);
  wg__free(al, other);
  return ok;
}
/* perm for the chosen ordering; block_size b > 1 (n a multiple of b):
 * order the graph of b-blocks and expand each block to its b variables in
 * their natural order. 0 = out of memory. */
WG__PRIV int wg__cholesky_ordering(const wg_allocator *al, const wg_sparse *a,
                                   wg_ordering ord, int bs, int *perm) {
  int n = a->ncols, nb, k, *xadj = NULL, *adj = NULL, *border;
  int ok;
  if (ord == WG_ORDERING_NATURAL || n == 0) {
    for (k = 0; k < n; k++) perm[k] = k;
    return 1;
  }
  if (bs < 1 || n % bs != 0) bs = 1;
  nb = n / bs;
  border = WG__ALLOC(al, int, nb);
  if (!border) return 0;
  if (!wg__block_graph(al, a, bs, nb, &xadj, &adj)) {
    wg__free(al, border);
    return 0;
  }
  ok = wg__graph_order(al, ord, nb, xadj, adj, border);
  if (ok)
    for (k = 0; k < n; k++) perm[k] = border[k / bs] * bs + k % bs;
  wg__free(al, border);
  wg__free(al, xadj);
  wg__free(al, adj);
  return ok;
}

WG__PRIV wg_status wg__cholesky_analyze_nomem(wg_cholesky *c, wg_error *err) {
  wg_cholesky_free(c);
  return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                  "out of memory in the symbolic analysis");
}

/* Ordering, then the postorder of its elimination tree folded into it.
 * Leaves the final etree in parent and the column counts in count. */
WG__PRIV int wg__cholesky_tree(wg_cholesky *c, const wg_sparse *a, int *parent,
                               int *count, int *w1, int *w2, int *w3) {
  const wg_allocator *al = &c->allocator;
  int n = c->n, k, *cp = NULL, *ci = NULL, *w4;
  if (!wg__cholesky_ordering(al, a, c->ordering, c->block_size, c->perm))
    return 0;
  for (k = 0; k < n; k++) c->iperm[c->perm[k]] = k;
  if (!wg__permuted_triangle(al, a, c->iperm, 1, &cp, &ci)) return 0;
  wg__etree(n, cp, ci, parent, w1);
  wg__postorder(n, parent, count, w1, w2, w3);
  for (k = 0; k < n; k++) w1[k] = c->perm[count[k]];
  memcpy(c->perm, w1, sizeof(int) * (size_t)n);
  for (k = 0; k < n; k++) c->iperm[c->perm[k]] = k;
  wg__free(al, cp);
  wg__free(al, ci);
  if (!wg__permuted_triangle(al, a, c->iperm, 1, &cp, &ci)) return 0;
  wg__etree(n, cp, ci, parent, w1);
  wg__free(al, cp);
  wg__free(al, ci);
  cp = ci = NULL;
  w4 = WG__ALLOC(al, int, 4 * (size_t)n + 1);
  if (!w4 || !wg__permuted_triangle(al, a, c->iperm, 0, &cp, &ci)) {
    wg__free(al, w4);
    return 0;
  }
  wg__colcounts(n, cp, ci, parent, count, w4);
  wg__free(al, w4);
  wg__free(al, cp);
  wg__free(al, ci);
  return 1;
}

/* Supernode partition, row patterns, storage offsets. 0 = out of memory,
 * -1 = too large. */
WG__PRIV int wg__cholesky_symbolic(wg_cholesky *c, const wg_sparse *a,
                                   const int *parent, const int *count,
                                   int *w1, int *w2, int *w3) {
  const wg_allocator *al = &c->allocator;
  int n = c->n, s, j, ns, *lp = NULL, *li = NULL, *sparent;
  size_t tot = 0, nnz = 0, rows_total = 0;
  double flops = 0;
  ns = wg__supernodes(n, parent, count, w1, c->sfirst, w2);
  c->ns = ns;
  c->srowp[0] = 0;
  for (s = 0; s < ns; s++) {
    rows_total += (size_t)w2[s];
    if (rows_total > (size_t)0x7fffffff) return -1;
    c->srowp[s + 1] = (int)rows_total;
  }
  for (s = 0; s < ns; s++)
    for (j = c->sfirst[s]; j < c->sfirst[s + 1]; j++) c->snode[j] = s;
  c->srows = WG__ALLOC(al, int, rows_total);
  c->sxp = WG__ALLOC(al, size_t, (size_t)ns + 1);
  if (!c->srows || !c->sxp) return 0;
  c->sxp[0] = 0;
  for (s = 0; s < ns; s++) {
    size_t blk;
    int nc = c->sfirst[s + 1] - c->sfirst[s], nr = w2[s];
    /* one block is indexed by int (relative offsets in the kernels) */
    if (!wg__mul_size((size_t)nr, (size_t)nc, &blk) ||
        blk > (size_t)0x7fffffff || !wg__add_size(tot, blk, &tot))
      return -1;
    c->sxp[s + 1] = tot;
  }
  for (j = 0; j < n; j++) {
    nnz += (size_t)count[j];
    flops += (double)count[j] * (double)count[j];
  }
  c->factor_nnz = nnz;
  c->factor_storage = tot;
  c->flops = flops;
  sparent = w2;
  for (s = 0; s < ns; s++) {
    int p = parent[c->sfirst[s + 1] - 1];
    sparent[s] = p < 0 ? -1 : c->snode[p];
  }
  if (!wg__permuted_triangle(al, a, c->iperm, 0, &lp, &li)) return 0;
  j = wg__supernode_rows(c, lp, li, sparent, w1, w3, c->lnext);
  wg__free(al, lp);
  wg__free(al, li);
  WG_ASSERT(j);
  return j ? 1 : -1;
}

/* The map from A's entries to L's slots, grouped by supernode, and the
 * numeric workspace. */
WG__PRIV int wg__cholesky_workspace(wg_cholesky *c, const wg_sparse *a) {
  const wg_allocator *al = &c->allocator;
  int n = c->n, j, q, s, maxr = 1, nl = 0, *tu, *tv;
  c->sap = WG__CALLOC(al, int, (size_t)c->ns + 1);
  if (!c->sap) return 0;
  for (j = 0; j < n; j++)
    for (q = a->colptr[j]; q < a->colptr[j + 1]; q++) {
      int i = a->rowind[q], u, v;
      if (i < j) continue;
      u = c->iperm[i];
      v = c->iperm[j];
      c->sap[c->snode[u < v ? u : v] + 1]++;
      nl++;
    }
  for (s = 0; s < c->ns; s++) c->sap[s + 1] += c->sap[s];
  c->asrc = WG__ALLOC(al, int, nl);
  c->adst = WG__ALLOC(al, size_t, nl);
  c->lx = WG__ALLOC(al, double, c->factor_storage);
  c->lpos = WG__ALLOC(al, int, (size_t)c->ns + 1);
  if (!c->asrc || !c->adst || !c->lx || !c->lpos) return 0;
  tu = WG__ALLOC(al, int, nl);
  tv = WG__ALLOC(al, int, nl);
  if (!tu || !tv) {
    wg__free(al, tu);
    wg__free(al, tv);
    return 0;
  }
  for (s = 0; s < c->ns; s++) c->lpos[s] = c->sap[s];
  for (j = 0; j < n; j++)
    for (q = a->colptr[j]; q < a->colptr[j + 1]; q++) {
      int i = a->rowind[q], u, v, t;
      if (i < j) continue;
      u = c->iperm[i];
      v = c->iperm[j];
      if (u < v) {
        int sw = u;
        u = v;
        v = sw;
      }
      t = c->lpos[c->snode[v]]++;
      c->asrc[t] = q;
      tu[t] = u;
      tv[t] = v;
    }
  /* slots through the relative row index of each supernode */
  for (s = 0; s < c->ns; s++) {
    const int *rows = c->srows + c->srowp[s];
    int nr = c->srowp[s + 1] - c->srowp[s], i, t;
    for (i = 0; i < nr; i++) c->relmap[rows[i]] = i;
    for (t = c->sap[s]; t < c->sap[s + 1]; t++)
      c->adst[t] = c->sxp[s] + (size_t)(tv[t] - c->sfirst[s]) * (size_t)nr +
                   (size_t)c->relmap[tu[t]];
  }
  wg__free(al, tu);
  wg__free(al, tv);
  for (s = 0; s < c->ns; s++)
    if (c->srowp[s + 1] - c->srowp[s] > maxr) maxr = c->srowp[s + 1] - c->srowp[s];
  c->rmap = WG__ALLOC(al, int, maxr);
  c->cmap = WG__ALLOC(al, int, maxr);
  c->pad = WG__ALLOC(al, double, WG__SP_PAD);
  c->x = WG__CALLOC(al, double, n);
  c->tmp = WG__ALLOC(al, double, maxr);
  return c->rmap && c->cmap && c->lpos && c->pad && c->x && c->tmp;
}

WGDEF wg_status wg_cholesky_analyze(const wg_sparse *a,
                                    const wg_cholesky_options *options,
                                    wg_cholesky **out, wg_error *err) {
  wg_allocator al;
  wg_cholesky *c;
  wg_status st;
  wg_ordering ordering;
  int n, r, *parent, *count, *w1, *w2, *w3, block_size;
  wg__clear_error(err);
  if (!out) return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "out is NULL");
  *out = NULL;
  st = wg__sparse_check_square(a, err);
  if (st != WG_OK) return st;
  if (!wg__resolve_allocator(options ? &options->allocator : NULL, &al))
    return wg__fail_allocator(err, NULL, "cholesky");
  st = wg__cholesky_resolve_options(options, &ordering, &block_size, err);
  if (st != WG_OK) return st;
  n = a->ncols;
  c = WG__CALLOC(&al, wg_cholesky, 1);
  if (!c) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  c->allocator = al;
  c->n = n;
  c->ordering = ordering;
  c->block_size = block_size;
  c->simd = options && options->portable_kernels ? 0 : wg__sp_simd_level();
  c->perm = WG__ALLOC(&al, int, n);
  c->iperm = WG__ALLOC(&al, int, n);
  c->a_colptr = WG__ALLOC(&al, int, (size_t)n + 1);
  c->a_rowind = WG__ALLOC(&al, int, a->colptr[n]);
  c->sfirst = WG__ALLOC(&al, int, (size_t)n + 1);
  c->snode = WG__ALLOC(&al, int, n);
  c->srowp = WG__ALLOC(&al, int, (size_t)n + 1);
  c->relmap = WG__ALLOC(&al, int, n);
  c->lhead = WG__ALLOC(&al, int, (size_t)n + 1);
  c->lnext = WG__ALLOC(&al, int, (size_t)n + 1);
  /* temporaries of the analysis live in relmap/lhead and these: */
  parent = WG__ALLOC(&al, int, n);
  count = WG__ALLOC(&al, int, n);
  w3 = WG__ALLOC(&al, int, (size_t)n + 1);
  w1 = c->relmap;
  w2 = c->lhead;
  if (!c->perm || !c->iperm || !c->a_colptr || !c->a_rowind || !c->sfirst ||
      !c->snode || !c->srowp || !c->relmap || !c->lhead || !c->lnext ||
      !parent || !count || !w3) {
    wg__free(&al, parent);
    wg__free(&al, count);
    wg__free(&al, w3);
    return wg__cholesky_analyze_nomem(c, err);
  }
  memcpy(c->a_colptr, a->colptr, sizeof(int) * ((size_t)n + 1));
  if (a->colptr[n] > 0)
    memcpy(c->a_rowind, a->rowind, sizeof(int) * (size_t)a->colptr[n]);
  r = wg__cholesky_tree(c, a, parent, count, w1, w2, w3);
  if (r == 1) r = wg__cholesky_symbolic(c, a, parent, count, w1, w2, w3);
  wg__free(&al, parent);
  wg__free(&al, count);
  wg__free(&al, w3);
  if (r == -1) {
    wg_cholesky_free(c);
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1,
                    "the factor is too large to index");
  }
  if (r == 0 || !wg__cholesky_workspace(c, a))
    return wg__cholesky_analyze_nomem(c, err);
  *out = c;
  return WG_OK;
}

/* The matrix given to factor must have the analysed pattern. */
WG__PRIV wg_status wg__cholesky_check_values(const wg_cholesky *c,
                                             const wg_sparse *a,
                                             wg_error *err) {
  int n = c->n, j, q;
  if (!a || a->nrows != n || a->ncols != n || !a->colptr ||
      memcmp(a->colptr, c->a_colptr, sizeof(int) * ((size_t)n + 1)) != 0 ||
      (a->colptr[n] > 0 &&
       (!a->rowind || !a->values ||
        memcmp(a->rowind, c->a_rowind, sizeof(int) * (size_t)a->colptr[n]))))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "matrix pattern differs from the analysed one");
  for (j = 0; j < n; j++)
    for (q = a->colptr[j]; q < a->colptr[j + 1]; q++)
      if (a->rowind[q] >= j && !wg__isfinite(a->values[q]))
        return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, j,
                        "column %d: value is not finite", j);
  return WG_OK;
}

/* Apply the update of descendant K to supernode s (its rows from lpos[K]
 * on that fall in s's columns); K then waits for its next ancestor. */
WG__PRIV void wg__cholesky_update_from(wg_cholesky *c, int K, int s) {
  const int *rk = c->srows + c->srowp[K];
  int nrk = c->srowp[K + 1] - c->srowp[K];
  int nck = c->sfirst[K + 1] - c->sfirst[K];
  int p0 = c->lpos[K], p1 = p0, i, f = c->sfirst[s], l = c->sfirst[s + 1] - 1;
  int nrs = c->srowp[s + 1] - c->srowp[s];
  const double *xk = c->lx + c->sxp[K];
  while (p1 < nrk && rk[p1] <= l) p1++;
  for (i = p0; i < nrk; i++) c->rmap[i - p0] = c->relmap[rk[i]];
  for (i = p0; i < p1; i++) c->cmap[i - p0] = (rk[i] - f) * nrs;
  wg__sp_update(c->simd, nrk - p0, p1 - p0, nck, xk + p0, nrk, c->lx + c->sxp[s],
                c->rmap, c->cmap, c->pad);
  c->lpos[K] = p1;
  if (p1 < nrk) {
    int t = c->snode[rk[p1]];
    c->lnext[K] = c->lhead[t];
    c->lhead[t] = K;
  }
}

WGDEF wg_status wg_cholesky_factor(wg_cholesky *c, const wg_sparse *a,
                                   wg_error *err) {
  int s;
  wg_status st;
  wg__clear_error(err);
  if (!c) return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "factor is NULL");
  c->valid = 0;
  st = wg__cholesky_check_values(c, a, err);
  if (st != WG_OK) return st;
  for (s = 0; s < c->ns; s++) c->lhead[s] = -1;
  for (s = 0; s < c->ns; s++) {
    const int *rows = c->srows + c->srowp[s];
    int nr = c->srowp[s + 1] - c->srowp[s], nc = c->sfirst[s + 1] - c->sfirst[s];
    int i, K, bad, t;
    /* A's entries of s are assembled just before s is needed, so its
       block is in cache for the updates (no pass over all of L) */
    memset(c->lx + c->sxp[s], 0, sizeof(double) * (c->sxp[s + 1] - c->sxp[s]));
    for (t = c->sap[s]; t < c->sap[s + 1]; t++)
      c->lx[c->adst[t]] += a->values[c->asrc[t]];
    for (i = 0; i < nr; i++) c->relmap[rows[i]] = i;
    K = c->lhead[s];
    c->lhead[s] = -1;
    while (K >= 0) {
      int next = c->lnext[K];
      wg__cholesky_update_from(c, K, s);
      K = next;
    }
    bad = wg__sp_dense_factor(c->simd, c->lx + c->sxp[s], nr, nc, c->rmap,
                              c->cmap, c->pad);
    if (bad >= 0) {
      int k = c->sfirst[s] + bad;
      return wg__fail(err, WG_ERR_NOT_POSDEF, NULL, 0, c->perm[k],
                      "not positive definite at pivot %d (column %d of the "
                      "matrix)", k, c->perm[k]);
    }
    if (nc < nr) {
      int up = c->snode[rows[nc]];
      c->lpos[s] = nc;
      c->lnext[s] = c->lhead[up];
      c->lhead[up] = s;
    }
  }
  c->valid = 1;
  return WG_OK;
}

/* x = P^T L^-T L^-1 P b, supernode by supernode: the triangular block
 * densely, the rows below as one dense matrix-vector product into a
 * contiguous buffer followed by one scatter (forward) or one gather
 * followed by dot products (backward). */
WGDEF wg_status wg_cholesky_solve(const wg_cholesky *c, const double *b,
                                  double *x) {
  int n, s, i, j;
  double *y, *t;
  if (!c || !c->valid || !b || !x) return WG_ERR_INVALID_ARG;
  n = c->n;
  y = c->x;
  t = c->tmp;
  for (j = 0; j < n; j++) y[j] = b[c->perm[j]];
  for (s = 0; s < c->ns; s++) {
    const int *rows = c->srows + c->srowp[s];
    int nr = c->srowp[s + 1] - c->srowp[s], nc = c->sfirst[s + 1] - c->sfirst[s];
    int f = c->sfirst[s], nb = nr - nc;
    const double *xs = c->lx + c->sxp[s];
    for (i = 0; i < nb; i++) t[i] = 0;
    for (j = 0; j < nc; j++) {
      const double *col = xs + (size_t)j * nr;
      double yj = y[f + j] / col[j];
      y[f + j] = yj;
      for (i = j + 1; i < nc; i++) y[f + i] -= col[i] * yj;
      wg__sp_axpy_neg(c->simd, nb, -yj, col + nc, t);
    }
    for (i = 0; i < nb; i++) y[rows[nc + i]] -= t[i];
  }
  for (s = c->ns - 1; s >= 0; s--) {
    const int *rows = c->srows + c->srowp[s];
    int nr = c->srowp[s + 1] - c->srowp[s], nc = c->sfirst[s + 1] - c->sfirst[s];
    int f = c->sfirst[s], nb = nr - nc;
    const double *xs = c->lx + c->sxp[s];
    for (i = 0; i < nb; i++) t[i] = y[rows[nc + i]];
    for (j = nc - 1; j >= 0; j--) {
      const double *col = xs + (size_t)j * nr;
      double acc = y[f + j];
      acc -= wg__sp_dot(c->simd, nb, col + nc, t);
      for (i = j + 1; i < nc; i++) acc -= col[i] * y[f + i];
      y[f + j] = acc / col[j];
    }
  }
  for (j = 0; j < n; j++) x[c->perm[j]] = y[j];
  return WG_OK;
}
/* WG-SECTION sparse implementation END */

/* ==========================================================================
 * 4. lm (implementation)
 * ========================================================================== */

/* WG-SECTION lm implementation BEGIN */
/* Levenberg-Marquardt over residual blocks. Sources:
 *   Marquardt 1963 (damping D = diag(J^T J)); Moré 1978, "The
 *   Levenberg-Marquardt algorithm: implementation and theory" (scaling as
 *   the running maximum of the column norms); Nielsen 1999 and Madsen,
 *   Nielsen, Tingleff 2004, "Methods for non-linear least squares
 *   problems" sec. 3.2 (gain ratio, damping update, stopping tests);
 *   Transtrum & Sethna 2012, "Improvements to the Levenberg-Marquardt
 *   algorithm for nonlinear least-squares minimization" (geodesic
 *   acceleration); Transtrum, Machta, Sethna 2011 (delayed gratification).
 * The normal equations (J^T J + lambda D) h = -J^T r are solved with the
 * sparse section's Cholesky: the pattern and symbolic analysis are made
 * once at create, and each block's products are scattered through a map
 * made once, so an iteration assembles without searching. */

#define WG__LM_LAMBDA_MAX 1e32
#define WG__LM_LAMBDA_MIN 1e-100
#define WG__LM_PROBE_LAMBDA 1e-12 /* wg__lm_probe's damping, relative */
#define WG__LM_PROBES 1           /* probes in a run: one is enough (more
                                    made bends crawl to their cap) */

struct wg_lm_solver {
  wg_allocator allocator;
  wg_lm_options opt; /* resolved */
  const wg_lm_block *blocks; /* the caller's: eval, user, has_jacobian */
  int num_blocks, num_vars, nu;
  int *unk;    /* num_vars: unknown index, -1 = fixed */
  int *var_of; /* nu: variable of each unknown */
  int *bnres, *bnvar;
  size_t *voff, *roff, *joff, *moff; /* num_blocks + 1 each */
  int *vars;   /* copy of every block's vars */
  int *map;    /* scatter positions into A->values */
  int *diag;   /* nu: position of each diagonal entry */
  int maxres, maxvar;
  size_t nres, njac, jac_nnz;
  wg_sparse *A;
  wg_cholesky *chol;
  size_t factor_nnz;
  double *r, *rt, *rg, *jv, *J;             /* residual space, Jacobians */
  double *g, *v, *a, *step, *D, *jd, *rhs;  /* unknown space */
  double *xt, *xo, *xe, *re;                /* trial points */
  double *xb, *fp, *fm;                     /* one block */
  double *tri, *tri_g; /* one block's J^T J (packed lower) and J^T r */
  double t_eval;
};

WGDEF const char *wg_lm_stop_string(wg_lm_stop stop) {
  static const char *const names[] = {"none", "gradient", "step", "cost",
                                      "max_iterations", "callback",
                                      "lambda"};
  if ((int)stop < 0 || (int)stop > (int)WG_LM_STOP_LAMBDA) return "unknown";
  return names[stop];
}

WGDEF int wg_lm_stop_converged(wg_lm_stop stop) {
  return stop == WG_LM_STOP_GRADIENT || stop == WG_LM_STOP_STEP ||
         stop == WG_LM_STOP_COST;
}

/* ---- options and validation --------------------------------------------- */

WG__PRIV int wg__lm_bad_double(double v) { return !(v == v); }

/* The one place where zero-means-default is resolved. */
WGDEF wg_status wg_lm_resolve_options(const wg_lm_options *in,
                                          wg_lm_options *out,
                                          wg_error *err) {
  wg_lm_options o;
  if (!out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "lm: NULL out for the resolved options");
  if (in)
    o = *in;
  else
    memset(&o, 0, sizeof o);
  if (o.max_iterations < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "lm: max_iterations %d is negative", o.max_iterations);
  if (wg__lm_bad_double(o.gradient_tol) || wg__lm_bad_double(o.step_tol) ||
      wg__lm_bad_double(o.cost_tol) || wg__lm_bad_double(o.initial_lambda) ||
      wg__lm_bad_double(o.geodesic_alpha) ||
      wg__lm_bad_double(o.geodesic_h) || wg__lm_bad_double(o.min_diagonal) ||
      wg__lm_bad_double(o.fd_step) || wg__lm_bad_double(o.accept_ratio) ||
      o.initial_lambda < 0 || o.geodesic_alpha < 0 || o.geodesic_h < 0 ||
      o.min_diagonal < 0 || o.fd_step < 0 || o.extrapolate < 0 ||
      o.backtrack < 0 || !wg__isfinite(o.initial_lambda) ||
      !(o.fd_typical >= 0) || !wg__isfinite(o.fd_typical))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "lm: an option is NaN or out of range");
  if ((int)o.damping < 0 || (int)o.damping > (int)WG_LM_DAMPING_DELAYED ||
      (int)o.geodesic < 0 || (int)o.geodesic > (int)WG_LM_GEODESIC_ON ||
      (int)o.scaling < 0 || (int)o.scaling > (int)WG_LM_SCALING_IDENTITY)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "lm: unknown damping or geodesic option");
  if (!wg__resolve_allocator(&o.allocator, &o.allocator))
    return wg__fail_allocator(err, NULL, "lm");
  if (o.max_iterations == 0) o.max_iterations = 100;
  if (o.gradient_tol == 0) o.gradient_tol = 1e-10;
  if (o.step_tol == 0) o.step_tol = 1e-12;
  if (o.cost_tol == 0) o.cost_tol = 1e-12;
  if (o.initial_lambda == 0) o.initial_lambda = 1e-3;
  if (o.damping == WG_LM_DAMPING_DEFAULT) o.damping = WG_LM_DAMPING_NIELSEN;
  if (o.geodesic == WG_LM_GEODESIC_DEFAULT) o.geodesic = WG_LM_GEODESIC_OFF;
  if (o.scaling == WG_LM_SCALING_DEFAULT) o.scaling = WG_LM_SCALING_IDENTITY;
  if (o.geodesic_alpha == 0) o.geodesic_alpha = 0.75;
  if (o.geodesic_h == 0) o.geodesic_h = 0.1;
  if (o.min_diagonal == 0) o.min_diagonal = 1e-12;
  if (o.fd_step == 0) o.fd_step = 6.0554544523933395e-06; /* cbrt(eps) */
  if (o.accept_ratio == 0)
    o.accept_ratio = 1e-4;
  else if (o.accept_ratio < 0)
    o.accept_ratio = 0;
  *out = o;
  return WG_OK;
}

/* Counts, pointers and index ranges of a problem. mark: NULL or num_vars
 * ints of scratch for the repeated-variable test. */
WG__PRIV wg_status wg__lm_validate(const wg_lm_problem *p, int *mark,
                                   wg_error *err) {
  int b, k;
  if (!p) return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "lm: NULL problem");
  if (p->num_vars < 0 || p->num_blocks < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "lm: negative num_vars (%d) or num_blocks (%d)",
                    p->num_vars, p->num_blocks);
  if (p->num_blocks > 0 && !p->blocks)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "lm: NULL blocks");
  if (mark)
    for (k = 0; k < p->num_vars; k++) mark[k] = -1;
  for (b = 0; b < p->num_blocks; b++) {
    const wg_lm_block *blk = &p->blocks[b];
    if (blk->num_residuals < 0 || blk->num_vars < 0)
      return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, b,
                      "lm: block %d has a negative count", b);
    if (!blk->eval || (blk->num_vars > 0 && !blk->vars))
      return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, b,
                      "lm: block %d has no eval or no vars", b);
    for (k = 0; k < blk->num_vars; k++) {
      int v = blk->vars[k];
      if (v < 0 || v >= p->num_vars)
        return wg__fail(err, WG_ERR_INDEX_RANGE, NULL, 0, b,
                        "lm: block %d reads variable %d, outside [0, %d)", b,
                        v, p->num_vars);
      if (mark) {
        if (mark[v] == b)
          return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, b,
                          "lm: block %d reads variable %d twice", b, v);
        mark[v] = b;
      }
    }
  }
  return WG_OK;
}

WG__PRIV int wg__lm_all_finite(const double *x, size_t n) {
  size_t i;
  for (i = 0; i < n; i++)
    if (!wg__isfinite(x[i])) return 0;
  return 1;
}

/* ---- evaluation ------------------------------------------------------- */

WG__PRIV void wg__lm_gather(const int *vars, int nv, const double *x,
                            double *xb) {
  int k;
  for (k = 0; k < nv; k++) xb[k] = x[vars[k]];
}

/* The central-difference step for a variable at x: rel * max(|x|, typ),
 * rel when that is 0 (Dennis & Schnabel 1996, sec. 5.4, with typx = typ;
 * rel = cbrt(eps) balances truncation and rounding for central
 * differences, Nocedal & Wright 2006, sec. 8.1). */
WG__PRIV double wg__fd_step(double x, double rel, double typ) {
  double a = fabs(x);
  if (typ > a) a = typ;
  return rel * (a > 0 ? a : 1.0);
}

/* Central differences of one block at xb (restored on return), step
 * wg__fd_step, taken as the representable difference.
 * Columns whose variable is fixed (unk given, unk[var] < 0) are zeroed.
 * Returns nonzero when an evaluation fails. */
WG__PRIV int wg__lm_block_fd(const wg_lm_block *blk, int nr, int nv,
                             const int *vars, const int *unk, double *xb,
                             double *J, double *fp, double *fm, double rel,
                             double typ) {
  int c, i;
  for (c = 0; c < nv; c++) {
    double x0 = xb[c], h, xp, xm, d;
    if (unk && unk[vars[c]] < 0) {
      for (i = 0; i < nr; i++) J[i * nv + c] = 0;
      continue;
    }
    h = wg__fd_step(x0, rel, typ);
    xp = x0 + h;
    xm = x0 - h;
    d = xp - xm;
    xb[c] = xp;
    if (blk->eval(xb, fp, NULL, blk->user)) { xb[c] = x0; return 1; }
    xb[c] = xm;
    if (blk->eval(xb, fm, NULL, blk->user)) { xb[c] = x0; return 1; }
    xb[c] = x0;
    for (i = 0; i < nr; i++) J[i * nv + c] = (fp[i] - fm[i]) / d;
  }
  return 0;
}

/* Residuals of every block at x into r. Returns the failing block or -1. */
WG__PRIV int wg__lm_eval_residuals(wg_lm_solver *s, const double *x,
                                   double *r) {
  int b;
  double t0 = wg__seconds();
  for (b = 0; b < s->num_blocks; b++) {
    const wg_lm_block *blk = &s->blocks[b];
    double *rb = r + s->roff[b];
    int nr = s->bnres[b];
    wg__lm_gather(s->vars + s->voff[b], s->bnvar[b], x, s->xb);
    if (blk->eval(s->xb, rb, NULL, blk->user) ||
        !wg__lm_all_finite(rb, (size_t)nr)) {
      s->t_eval += wg__seconds() - t0;
      return b;
    }
  }
  s->t_eval += wg__seconds() - t0;
  return -1;
}

/* Residuals and Jacobians of every block at x (analytic or by central
 * differences). Returns the failing block or -1. */
WG__PRIV int wg__lm_eval_jacobian(wg_lm_solver *s, const double *x) {
  int b, bad = -1;
  double t0 = wg__seconds();
  for (b = 0; b < s->num_blocks && bad < 0; b++) {
    const wg_lm_block *blk = &s->blocks[b];
    const int *vars = s->vars + s->voff[b];
    int nr = s->bnres[b], nv = s->bnvar[b];
    double *rb = s->r + s->roff[b], *Jb = s->J + s->joff[b];
    wg__lm_gather(vars, nv, x, s->xb);
    if (blk->has_jacobian) {
      if (blk->eval(s->xb, rb, Jb, blk->user)) bad = b;
    } else if (blk->eval(s->xb, rb, NULL, blk->user) ||
               wg__lm_block_fd(blk, nr, nv, vars, s->unk, s->xb, Jb, s->fp,
                               s->fm, s->opt.fd_step, s->opt.fd_typical)) {
      bad = b;
    }
    if (bad < 0 && (!wg__lm_all_finite(rb, (size_t)nr) ||
                    !wg__lm_all_finite(Jb, (size_t)nr * (size_t)nv)))
      bad = b;
  }
  s->t_eval += wg__seconds() - t0;
  return bad;
}

WG__PRIV double wg__lm_cost(const double *r, size_t n) {
  size_t i;
  double c = 0;
  for (i = 0; i < n; i++) c += r[i] * r[i];
  return 0.5 * c;
}

/* ---- normal equations ---------------------------------------------------- */

/* J^T J into A's values through the scatter map (lower triangle), the
 * gradient g = J^T r, and the undamped diagonal jd. */
WG__PRIV void wg__lm_assemble(wg_lm_solver *s) {
  double *val = s->A->values, *T = s->tri, *gl = s->tri_g;
  size_t nnz = (size_t)s->A->colptr[s->nu];
  int b, j;
  memset(val, 0, nnz * sizeof(double));
  memset(s->g, 0, (size_t)s->nu * sizeof(double));
  for (b = 0; b < s->num_blocks; b++) {
    const int *vars = s->vars + s->voff[b], *mp = s->map + s->moff[b];
    const double *Jb = s->J + s->joff[b], *rb = s->r + s->roff[b];
    int nr = s->bnres[b], nv = s->bnvar[b], a, c, i;
    /* the block's J^T J (lower, packed by rows) and J^T r, row by row so
       that a tall block is read in order; each sum still runs over the
       rows in ascending order */
    memset(T, 0, sizeof(double) * (size_t)nv * (nv + 1) / 2);
    memset(gl, 0, sizeof(double) * (size_t)nv);
    for (i = 0; i < nr; i++) {
      const double *Ji = Jb + (size_t)i * nv;
      double *t = T;
      for (a = 0; a < nv; a++) {
        double x = Ji[a];
        gl[a] += x * rb[i];
        for (c = 0; c <= a; c++) t[c] += x * Ji[c];
        t += a + 1;
      }
    }
    for (a = 0; a < nv; a++) {
      int ua = s->unk[vars[a]];
      const double *t = T + (size_t)a * (a + 1) / 2;
      if (ua < 0) continue;
      s->g[ua] += gl[a];
      for (c = 0; c <= a; c++)
        if (s->unk[vars[c]] >= 0) val[*mp++] += t[c];
    }
  }
  for (j = 0; j < s->nu; j++) s->jd[j] = val[s->diag[j]];
}

/* Moré 1978: the scaling is the running maximum of diag(J^T J);
 * Marquardt 1963: diag(J^T J) itself; Levenberg 1944: the identity. */
WG__PRIV void wg__lm_update_scaling(wg_lm_solver *s) {
  int j;
  if (s->opt.scaling == WG_LM_SCALING_IDENTITY) {
    /* D = c I with c the largest diagonal at the start (MNT 2004 eq.
     * 3.14: mu0 = tau max a_ii), so lambda stays relative */
    double c = 0;
    if (s->D[0] > 0) return;
    for (j = 0; j < s->nu; j++)
      if (s->jd[j] > c) c = s->jd[j];
    if (!(c > 0)) c = 1.0;
    for (j = 0; j < s->nu; j++) s->D[j] = c;
    return;
  }
  for (j = 0; j < s->nu; j++) {
    if (s->opt.scaling == WG_LM_SCALING_CURRENT || s->jd[j] > s->D[j])
      s->D[j] = s->jd[j];
  }
}

WG__PRIV double wg__lm_scale(const wg_lm_solver *s, int j) {
  double d = s->D[j];
  return d > s->opt.min_diagonal ? d : s->opt.min_diagonal;
}

WG__PRIV void wg__lm_set_damping(wg_lm_solver *s, double lambda) {
  int j;
  for (j = 0; j < s->nu; j++)
    s->A->values[s->diag[j]] = s->jd[j] + lambda * wg__lm_scale(s, j);
}

/* out = J w (residual space), w in unknown space. */
WG__PRIV void wg__lm_jac_times(const wg_lm_solver *s, const double *w,
                               double *out) {
  int b;
  for (b = 0; b < s->num_blocks; b++) {
    const int *vars = s->vars + s->voff[b];
    const double *Jb = s->J + s->joff[b];
    double *ob = out + s->roff[b];
    int nr = s->bnres[b], nv = s->bnvar[b], i, a;
    for (i = 0; i < nr; i++) {
      double sum = 0;
      for (a = 0; a < nv; a++) {
        int ua = s->unk[vars[a]];
        if (ua >= 0) sum += Jb[i * nv + a] * w[ua];
      }
      ob[i] = sum;
    }
  }
}

/* out = -J^T y (unknown space). */
WG__PRIV void wg__lm_neg_jac_transpose_times(const wg_lm_solver *s,
                                             const double *y, double *out) {
  int b, j;
  for (j = 0; j < s->nu; j++) out[j] = 0;
  for (b = 0; b < s->num_blocks; b++) {
    const int *vars = s->vars + s->voff[b];
    const double *Jb = s->J + s->joff[b], *yb = y + s->roff[b];
    int nr = s->bnres[b], nv = s->bnvar[b], i, a;
    for (a = 0; a < nv; a++) {
      int ua = s->unk[vars[a]];
      double sum = 0;
      if (ua < 0) continue;
      for (i = 0; i < nr; i++) sum += Jb[i * nv + a] * yb[i];
      out[ua] -= sum;
    }
  }
}

/* ---- create ------------------------------------------------------------ */

WG__PRIV wg_status wg__lm_nomem(wg_error *err) {
  return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "lm: out of memory");
}

/* Position of entry (row, col), row >= col, in A's values; -1 if absent. */
WG__PRIV int wg__lm_find(const wg_sparse *A, int row, int col) {
  int lo = A->colptr[col], hi = A->colptr[col + 1] - 1;
  while (lo <= hi) {
    int mid = lo + (hi - lo) / 2;
    if (A->rowind[mid] == row) return mid;
    if (A->rowind[mid] < row)
      lo = mid + 1;
    else
      hi = mid - 1;
  }
  return -1;
}

/* The pattern of the lower triangle of J^T J over the unknowns, from the
 * blocks' variable lists (every diagonal included), as a wg_sparse. */
WG__PRIV wg_status wg__lm_build_pattern(wg_lm_solver *s, wg_error *err) {
  const wg_allocator *al = &s->allocator;
  int nu = s->nu, b, j, k, pass;
  int *bptr = WG__CALLOC(al, int, (size_t)nu + 1);
  int *mark = WG__ALLOC(al, int, nu);
  int *blist = NULL, *rows = NULL, *cols = NULL;
  double *vals = NULL;
  size_t nentries = 0, nnz = 0, pos;
  wg_status st = WG_OK;
  if (!bptr || !mark) { st = wg__lm_nomem(err); goto done; }
  /* blocks of every unknown (CSR) */
  for (b = 0; b < s->num_blocks; b++)
    for (k = 0; k < s->bnvar[b]; k++) {
      int u = s->unk[s->vars[s->voff[b] + (size_t)k]];
      if (u >= 0) { bptr[u + 1]++; nentries++; }
    }
  for (j = 0; j < nu; j++) bptr[j + 1] += bptr[j];
  blist = WG__ALLOC(al, int, nentries);
  if (!blist) { st = wg__lm_nomem(err); goto done; }
  for (j = 0; j < nu; j++) mark[j] = bptr[j];
  for (b = 0; b < s->num_blocks; b++)
    for (k = 0; k < s->bnvar[b]; k++) {
      int u = s->unk[s->vars[s->voff[b] + (size_t)k]];
      if (u >= 0) blist[mark[u]++] = b;
    }
  /* pass 0 counts the entries of each column, pass 1 writes them */
  for (pass = 0; pass < 2; pass++) {
    pos = 0;
    for (j = 0; j < nu; j++) mark[j] = -1;
    for (j = 0; j < nu; j++) {
      int e;
      mark[j] = j;
      if (pass) { rows[pos] = j; cols[pos] = j; }
      pos++;
      for (e = bptr[j]; e < bptr[j + 1]; e++) {
        int bb = blist[e];
        const int *vars = s->vars + s->voff[bb];
        for (k = 0; k < s->bnvar[bb]; k++) {
          int u = s->unk[vars[k]];
          if (u > j && mark[u] != j) {
            mark[u] = j;
            if (pass) { rows[pos] = u; cols[pos] = j; }
            pos++;
          }
        }
      }
    }
    if (!pass) {
      nnz = pos;
      if (nnz > (size_t)0x7fffffff) {
        st = wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1,
                      "lm: J^T J has more than 2^31 nonzeros");
        goto done;
      }
      rows = WG__ALLOC(al, int, nnz);
      cols = WG__ALLOC(al, int, nnz);
      vals = WG__CALLOC(al, double, nnz);
      if (!rows || !cols || !vals) { st = wg__lm_nomem(err); goto done; }
    }
  }
  st = wg_sparse_from_triplets(nu, nu, (int)nnz, rows, cols, vals, al, &s->A,
                               err);
done:
  wg__free(al, bptr);
  wg__free(al, mark);
  wg__free(al, blist);
  wg__free(al, rows);
  wg__free(al, cols);
  wg__free(al, vals);
  return st;
}

/* Scatter map: for each block, for each free local pair (a, c <= a) in the
 * order wg__lm_assemble visits them, the position in A's values. */
WG__PRIV wg_status wg__lm_build_map(wg_lm_solver *s, wg_error *err) {
  const wg_allocator *al = &s->allocator;
  size_t total = 0;
  int b, j;
  s->moff = WG__ALLOC(al, size_t, (size_t)s->num_blocks + 1);
  if (!s->moff) return wg__lm_nomem(err);
  for (b = 0; b < s->num_blocks; b++) {
    size_t f = 0, pairs;
    int k;
    for (k = 0; k < s->bnvar[b]; k++)
      if (s->unk[s->vars[s->voff[b] + (size_t)k]] >= 0) f++;
    s->moff[b] = total;
    if (!wg__mul_size(f, f + 1, &pairs) ||
        !wg__add_size(total, pairs / 2, &total))
      return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, b, "lm: too many pairs");
  }
  s->moff[s->num_blocks] = total;
  s->map = WG__ALLOC(al, int, total);
  s->diag = WG__ALLOC(al, int, s->nu);
  if (!s->map || !s->diag) return wg__lm_nomem(err);
  for (b = 0; b < s->num_blocks; b++) {
    const int *vars = s->vars + s->voff[b];
    int *mp = s->map + s->moff[b], a, c;
    for (a = 0; a < s->bnvar[b]; a++) {
      int ua = s->unk[vars[a]];
      if (ua < 0) continue;
      for (c = 0; c <= a; c++) {
        int uc = s->unk[vars[c]];
        if (uc < 0) continue;
        *mp = ua > uc ? wg__lm_find(s->A, ua, uc) : wg__lm_find(s->A, uc, ua);
        WG_ASSERT(*mp >= 0);
        mp++;
      }
    }
  }
  for (j = 0; j < s->nu; j++) {
    s->diag[j] = wg__lm_find(s->A, j, j);
    WG_ASSERT(s->diag[j] >= 0);
  }
  return WG_OK;
}

/* Blocks of 3 survive the removal of fixed variables only when each
 * triple is all free or all fixed. */
WG__PRIV int wg__lm_block_size(const wg_lm_problem *p, const int *unk) {
  int k, bs = p->var_block_size;
  if (bs <= 1 || p->num_vars % bs != 0) return 1;
  for (k = 0; k < p->num_vars; k += bs) {
    int i;
    for (i = 1; i < bs; i++)
      if ((unk[k] < 0) != (unk[k + i] < 0)) return 1;
  }
  return bs;
}

WG__PRIV wg_status wg__lm_alloc_work(wg_lm_solver *s, wg_error *err) {
  const wg_allocator *al = &s->allocator;
  size_t nr = s->nres, nu = (size_t)s->nu, nv = (size_t)s->num_vars;
  s->r = WG__ALLOC(al, double, nr);
  s->rt = WG__ALLOC(al, double, nr);
  s->rg = WG__ALLOC(al, double, nr);
  s->jv = WG__ALLOC(al, double, nr);
  s->J = WG__ALLOC(al, double, s->njac);
  s->g = WG__ALLOC(al, double, nu);
  s->v = WG__ALLOC(al, double, nu);
  s->a = WG__ALLOC(al, double, nu);
  s->step = WG__ALLOC(al, double, nu);
  s->D = WG__ALLOC(al, double, nu);
  s->jd = WG__ALLOC(al, double, nu);
  s->rhs = WG__ALLOC(al, double, nu);
  s->xt = WG__ALLOC(al, double, nv);
  s->xo = WG__ALLOC(al, double, nv);
  s->xe = WG__ALLOC(al, double, nv);
  s->re = WG__ALLOC(al, double, nr);
  s->xb = WG__ALLOC(al, double, s->maxvar);
  s->fp = WG__ALLOC(al, double, s->maxres);
  s->fm = WG__ALLOC(al, double, s->maxres);
  s->tri = WG__ALLOC(al, double, (size_t)s->maxvar * (s->maxvar + 1) / 2 + 1);
  s->tri_g = WG__ALLOC(al, double, (size_t)s->maxvar + 1);
  if (!s->r || !s->rt || !s->rg || !s->jv || !s->J || !s->g || !s->v ||
      !s->a || !s->step || !s->D || !s->jd || !s->rhs || !s->xt || !s->xo || !s->xe || !s->re ||
      !s->xb || !s->fp || !s->fm || !s->tri || !s->tri_g)
    return wg__lm_nomem(err);
  return WG_OK;
}

/* Copy the structure of the blocks: counts, offsets, variables. */
WG__PRIV wg_status wg__lm_copy_blocks(wg_lm_solver *s, const wg_lm_problem *p,
                                      wg_error *err) {
  const wg_allocator *al = &s->allocator;
  size_t nb = (size_t)p->num_blocks, vtot = 0, rtot = 0, jtot = 0, jnz = 0;
  int b, k;
  s->bnres = WG__ALLOC(al, int, nb);
  s->bnvar = WG__ALLOC(al, int, nb);
  s->voff = WG__ALLOC(al, size_t, nb + 1);
  s->roff = WG__ALLOC(al, size_t, nb + 1);
  s->joff = WG__ALLOC(al, size_t, nb + 1);
  if (!s->bnres || !s->bnvar || !s->voff || !s->roff || !s->joff)
    return wg__lm_nomem(err);
  for (b = 0; b < p->num_blocks; b++) {
    const wg_lm_block *blk = &p->blocks[b];
    size_t nj, f = 0;
    s->bnres[b] = blk->num_residuals;
    s->bnvar[b] = blk->num_vars;
    s->voff[b] = vtot;
    s->roff[b] = rtot;
    s->joff[b] = jtot;
    for (k = 0; k < blk->num_vars; k++)
      if (s->unk[blk->vars[k]] >= 0) f++;
    if (!wg__mul_size((size_t)blk->num_residuals, (size_t)blk->num_vars, &nj) ||
        !wg__add_size(jtot, nj, &jtot) ||
        !wg__add_size(vtot, (size_t)blk->num_vars, &vtot) ||
        !wg__add_size(rtot, (size_t)blk->num_residuals, &rtot) ||
        !wg__add_size(jnz, f * (size_t)blk->num_residuals, &jnz))
      return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, b,
                      "lm: the problem is too large");
    if (blk->num_residuals > s->maxres) s->maxres = blk->num_residuals;
    if (blk->num_vars > s->maxvar) s->maxvar = blk->num_vars;
  }
  s->voff[nb] = vtot;
  s->roff[nb] = rtot;
  s->joff[nb] = jtot;
  if (rtot > (size_t)0x7fffffff)
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1,
                    "lm: more than 2^31 residuals");
  s->nres = rtot;
  s->njac = jtot;
  s->jac_nnz = jnz;
  s->vars = WG__ALLOC(al, int, vtot);
  if (!s->vars) return wg__lm_nomem(err);
  for (b = 0; b < p->num_blocks; b++)
    for (k = 0; k < p->blocks[b].num_vars; k++)
      s->vars[s->voff[b] + (size_t)k] = p->blocks[b].vars[k];
  return WG_OK;
}

WGDEF void wg_lm_solver_free(wg_lm_solver *s) {
  wg_allocator al;
  if (!s) return;
  al = s->allocator;
  wg_cholesky_free(s->chol);
  wg_sparse_free(s->A);
  wg__free(&al, s->unk);
  wg__free(&al, s->var_of);
  wg__free(&al, s->bnres);
  wg__free(&al, s->bnvar);
  wg__free(&al, s->voff);
  wg__free(&al, s->roff);
  wg__free(&al, s->joff);
  wg__free(&al, s->moff);
  wg__free(&al, s->vars);
  wg__free(&al, s->map);
  wg__free(&al, s->diag);
  wg__free(&al, s->r);
  wg__free(&al, s->rt);
  wg__free(&al, s->rg);
  wg__free(&al, s->jv);
  wg__free(&al, s->J);
  wg__free(&al, s->g);
  wg__free(&al, s->v);
  wg__free(&al, s->a);
  wg__free(&al, s->step);
  wg__free(&al, s->D);
  wg__free(&al, s->jd);
  wg__free(&al, s->tri);
  wg__free(&al, s->tri_g);
  wg__free(&al, s->rhs);
  wg__free(&al, s->xt);
  wg__free(&al, s->xo);
  wg__free(&al, s->xe);
  wg__free(&al, s->re);
  wg__free(&al, s->xb);
  wg__free(&al, s->fp);
  wg__free(&al, s->fm);
  wg__free(&al, s);
}

WGDEF wg_status wg_lm_solver_create(const wg_lm_problem *p,
                                    const wg_lm_options *o,
                                    wg_lm_solver **out, wg_error *err) {
  wg_lm_options opt;
  wg_lm_solver *s;
  wg_status st;
  int k;
  wg__clear_error(err);
  if (!out) return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "lm: NULL out");
  *out = NULL;
  st = wg_lm_resolve_options(o, &opt, err);
  if (st) return st;
  st = wg__lm_validate(p, NULL, err);
  if (st) return st;
  s = WG__CALLOC(&opt.allocator, wg_lm_solver, 1);
  if (!s) return wg__lm_nomem(err);
  s->allocator = opt.allocator;
  s->opt = opt;
  s->blocks = p->blocks;
  s->num_blocks = p->num_blocks;
  s->num_vars = p->num_vars;
  s->unk = WG__ALLOC(&s->allocator, int, p->num_vars);
  if (!s->unk) { st = wg__lm_nomem(err); goto fail; }
  /* the repeated-variable test borrows unk as scratch */
  st = wg__lm_validate(p, s->unk, err);
  if (st) goto fail;
  for (k = 0; k < p->num_vars; k++)
    s->unk[k] = (p->fixed && p->fixed[k]) ? -1 : s->nu++;
  s->var_of = WG__ALLOC(&s->allocator, int, s->nu);
  if (!s->var_of) { st = wg__lm_nomem(err); goto fail; }
  for (k = 0; k < p->num_vars; k++)
    if (s->unk[k] >= 0) s->var_of[s->unk[k]] = k;
  st = wg__lm_copy_blocks(s, p, err);
  if (st) goto fail;
  st = wg__lm_alloc_work(s, err);
  if (st) goto fail;
  if (s->nu > 0) {
    wg_cholesky_options co;
    wg_cholesky_info info;
    st = wg__lm_build_pattern(s, err);
    if (st) goto fail;
    st = wg__lm_build_map(s, err);
    if (st) goto fail;
    memset(&co, 0, sizeof co);
    co.block_size = wg__lm_block_size(p, s->unk);
    co.allocator = s->allocator;
    st = wg_cholesky_analyze(s->A, &co, &s->chol, err);
    if (st) goto fail;
    wg_cholesky_get_info(s->chol, &info);
    s->factor_nnz = info.factor_nnz;
  }
  *out = s;
  return WG_OK;
fail:
  wg_lm_solver_free(s);
  return st;
}

/* ---- run ------------------------------------------------------------- */

typedef struct wg__lm_state {
  double lambda, nu_factor;
} wg__lm_state;

/* Nielsen 1999 (MNT 2004 eq. 3.16) or delayed gratification. */
WG__PRIV void wg__lm_raise(const wg_lm_solver *s, wg__lm_state *t) {
  if (s->opt.damping == WG_LM_DAMPING_DELAYED) {
    t->lambda *= 2.0;
  } else {
    t->lambda *= t->nu_factor;
    if (t->nu_factor < 1e30) t->nu_factor *= 2.0;
  }
  if (t->lambda > 10 * WG__LM_LAMBDA_MAX) t->lambda = 10 * WG__LM_LAMBDA_MAX;
}
WG__PRIV void wg__lm_lower(const wg_lm_solver *s, wg__lm_state *t,
                           double rho) {
  if (s->opt.damping == WG_LM_DAMPING_DELAYED) {
    t->lambda /= 3.0;
  } else {
    double q = 2.0 * rho - 1.0, f = 1.0 - q * q * q;
    t->lambda *= f > 1.0 / 3.0 ? f : 1.0 / 3.0;
    t->nu_factor = 2.0;
  }
  if (t->lambda < WG__LM_LAMBDA_MIN) t->lambda = WG__LM_LAMBDA_MIN;
}

WG__PRIV double wg__lm_norm(const double *v, int n) {
  double s2 = 0;
  int j;
  for (j = 0; j < n; j++) s2 += v[j] * v[j];
  return sqrt(s2);
}
WG__PRIV double wg__lm_scaled_norm(const wg_lm_solver *s, const double *v) {
  double s2 = 0;
  int j;
  for (j = 0; j < s->nu; j++) s2 += wg__lm_scale(s, j) * v[j] * v[j];
  return sqrt(s2);
}
WG__PRIV double wg__lm_inf_norm(const double *v, int n) {
  double m = 0;
  int j;
  for (j = 0; j < n; j++)
    if (fabs(v[j]) > m) m = fabs(v[j]);
  return m;
}

/* dst = x + t*w over the free variables (the fixed ones copied). */
WG__PRIV void wg__lm_move(const wg_lm_solver *s, const double *x,
                          const double *w, double t, double *dst) {
  int j;
  memcpy(dst, x, (size_t)s->num_vars * sizeof(double));
  for (j = 0; j < s->nu; j++) dst[s->var_of[j]] += t * w[j];
}

/* Geodesic acceleration (Transtrum & Sethna 2012, eqs. 13-15): the second
 * directional derivative r_vv ~ (2/h)((r(x + h v) - r(x))/h - J v), and
 * a = -(J^T J + lambda D)^-1 J^T r_vv with the same factor. Returns 1 when
 * the acceleration is usable (2|a|_D/|v|_D <= alpha), 0 when the step must
 * be rejected; a = 0 when the probe could not be evaluated. */
WG__PRIV int wg__lm_geodesic(wg_lm_solver *s, const double *x,
                             wg_lm_report *rep) {
  double h = s->opt.geodesic_h, vn;
  size_t i;
  int j;
  wg__lm_move(s, x, s->v, h, s->xt);
  rep->residual_evaluations++;
  if (wg__lm_eval_residuals(s, s->xt, s->rg) >= 0) {
    for (j = 0; j < s->nu; j++) s->a[j] = 0;
    return 1;
  }
  wg__lm_jac_times(s, s->v, s->jv);
  for (i = 0; i < s->nres; i++)
    s->rg[i] = (2.0 / h) * ((s->rg[i] - s->r[i]) / h - s->jv[i]);
  wg__lm_neg_jac_transpose_times(s, s->rg, s->a);
  wg_cholesky_solve(s->chol, s->a, s->a);
  vn = wg__lm_scaled_norm(s, s->v);
  if (!(2.0 * wg__lm_scaled_norm(s, s->a) <= s->opt.geodesic_alpha * vn))
    return 0;
  return 1;
}

/* Predicted decrease of the linear model for the step: for the plain LM
 * step 1/2 h^T (lambda D h - g) (MNT 2004 eq. 3.14); with acceleration
 * -g^T h - 1/2 |J h|^2 evaluated directly. */
WG__PRIV double wg__lm_predicted(wg_lm_solver *s, double lambda, int accel) {
  double pred = 0;
  int j;
  if (!accel) {
    for (j = 0; j < s->nu; j++)
      pred += s->step[j] * (lambda * wg__lm_scale(s, j) * s->step[j] - s->g[j]);
    return 0.5 * pred;
  }
  wg__lm_jac_times(s, s->step, s->jv);
  for (j = 0; j < s->nu; j++) pred -= s->g[j] * s->step[j];
  return pred - wg__lm_cost(s->jv, s->nres);
}

WG__PRIV void wg__lm_finish_report(const wg_lm_solver *s, wg_lm_report *rep,
                                   double t0) {
  rep->num_residuals = (int)s->nres;
  rep->jacobian_nnz = s->jac_nnz;
  rep->factor_nnz = s->factor_nnz;
  rep->num_unknowns = s->nu;
  rep->normal_nnz = s->A ? (size_t)s->A->colptr[s->nu] : 0;
  rep->seconds_evaluate = s->t_eval;
  rep->seconds_total = wg__seconds() - t0;
}

/* Accept the trial point: x <- xt, then residuals and Jacobian there.
 * Returns 0 when the Jacobian there is not finite (x restored). */
WG__PRIV int wg__lm_accept(wg_lm_solver *s, double *x, wg_lm_report *rep) {
  size_t nv = (size_t)s->num_vars * sizeof(double);
  memcpy(s->xo, x, nv);
  memcpy(x, s->xt, nv);
  rep->jacobian_evaluations++;
  if (wg__lm_eval_jacobian(s, x) < 0) return 1;
  /* back to the previous point, whose Jacobian was finite */
  memcpy(x, s->xo, nv);
  rep->jacobian_evaluations++;
  wg__lm_eval_jacobian(s, x);
  return 0;
}

/* After an accepted trial xt = x + h, try x + 2h, x + 4h, ... (one
 * residual evaluation each, no factorisation) while the cost falls; the
 * best becomes xt/rt. Returns the factor taken. */
WG__PRIV double wg__lm_extrapolate(wg_lm_solver *s, const double *x,
                                  double *cnew, wg_lm_report *rep) {
  double t = 1.0;
  int k;
  for (k = 0; k < s->opt.extrapolate; k++) {
    double c, *tmp;
    wg__lm_move(s, x, s->step, 2.0 * t, s->xe);
    rep->residual_evaluations++;
    if (wg__lm_eval_residuals(s, s->xe, s->re) >= 0) break;
    c = wg__lm_cost(s->re, s->nres);
    if (!(c < *cnew)) break;
    *cnew = c;
    t *= 2.0;
    tmp = s->xt; s->xt = s->xe; s->xe = tmp;
    tmp = s->rt; s->rt = s->re; s->re = tmp;
  }
  rep->extrapolated += t > 1.0;
  return t;
}

/* After a rejected trial x + h, try x + h/2, x + h/4, ... (residual
 * evaluations only). Returns 1 with xt/rt/cnew set when one lowers the
 * cost below `cost`. */
WG__PRIV int wg__lm_backtrack(wg_lm_solver *s, const double *x, double cost,
                              double *cnew, double *step_norm,
                              wg_lm_report *rep) {
  double t = 1.0;
  int k;
  for (k = 0; k < s->opt.backtrack; k++) {
    double c, *tmp;
    t *= 0.5;
    wg__lm_move(s, x, s->step, t, s->xe);
    rep->residual_evaluations++;
    if (wg__lm_eval_residuals(s, s->xe, s->re) >= 0) continue;
    c = wg__lm_cost(s->re, s->nres);
    if (c < cost) {
      *cnew = c;
      *step_norm *= t;
      tmp = s->xt; s->xt = s->xe; s->xe = tmp;
      tmp = s->rt; s->rt = s->re; s->re = tmp;
      rep->backtracked++;
      return 1;
    }
  }
  return 0;
}

/* The state of one run. */
typedef struct wg__lm_run {
  wg_lm_report rep;
  wg__lm_state t;
  double cost, gnorm, noise_prev, step_norm;
  int probed; /* 1: the trials since the last accepted step are
                 wg__lm_probe's nearly undamped ones; 2: given up (the
                 damped matrix would not factor) */
  double probe_from; /* lambda before the probe */
  int probes;        /* probes made in this run */
} wg__lm_run;

/* Before the step or the cost test ends a run, one nearly undamped
 * (Gauss-Newton) trial: under heavy damping a tiny step or a tiny
 * decrease says that lambda D is too strong for some direction, not that
 * x has converged. With D = c I a column 1e8 smaller than the largest
 * (Powell's badly scaled function from 10 x0, MGH 1981 problem 3) gets
 * steps of 1e-12 |x| and stopped the run at f = 4e-9 after 3 steps.
 * The probe's lambda leaves even the weakest column all but undamped;
 * one probe per run (a second sent an arc-length bend to its cap).
 * Returns 1 when the probe is set up (the run goes on), 0 when the test
 * may stop the run: the probe was just tried or already spent, or lambda
 * is already that small. Our own safeguard, measured in docs/lm.md. */
WG__PRIV int wg__lm_probe(const wg_lm_solver *s, wg__lm_run *u,
                          int was_probe) {
  double lp = HUGE_VAL;
  int j;
  /* lambda D_j <= 1e-12 (J^T J)_jj for every column that J reaches, so the
     weakest column too is all but undamped */
  for (j = 0; j < s->nu; j++)
    if (s->jd[j] > 0 && s->jd[j] / wg__lm_scale(s, j) < lp)
      lp = s->jd[j] / wg__lm_scale(s, j);
  lp = lp < HUGE_VAL ? WG__LM_PROBE_LAMBDA * lp : WG__LM_PROBE_LAMBDA;
  if (lp < WG__LM_LAMBDA_MIN) lp = WG__LM_LAMBDA_MIN;
  if (was_probe || u->probes >= WG__LM_PROBES || u->t.lambda <= lp) return 0;
  u->probes++;
  u->probed = 1;
  u->probe_from = u->t.lambda;
  u->t.lambda = lp;
  return 1;
}

/* The gradient test of MINPACK's lmder (Moré, Garbow, Hillstrom 1980,
 * User guide for MINPACK-1, sec. 2.3 "gtol"): the largest cosine between
 * r and a column of J, |(J^T r)_j| / (|J_j| |r|) <= gradient_tol. Unlike
 * |J^T r| itself it does not change when the residuals or the variables
 * are rescaled, so the same default serves any unit. Columns with J_j = 0
 * have (J^T r)_j = 0 and are left out; r = 0 passes. */
WG__PRIV int wg__lm_gradient_small(const wg_lm_solver *s, const wg__lm_run *u) {
  double rnorm = sqrt(2.0 * u->cost), worst = 0;
  int j;
  if (!(s->opt.gradient_tol > 0) || !wg__isfinite(rnorm)) return 0;
  for (j = 0; j < s->nu; j++) {
    double c = s->jd[j] > 0 ? fabs(s->g[j]) / sqrt(s->jd[j]) : 0.0;
    if (c > worst) worst = c;
  }
  return worst <= s->opt.gradient_tol * rnorm;
}

/* x has moved (after wg__lm_accept): new cost, normal equations, scaling,
 * gradient, and the stopping tests on the accepted step. */
WG__PRIV void wg__lm_moved(wg_lm_solver *s, wg__lm_run *u) {
  double old = u->cost;
  int was_probe = u->probed;
  u->probed = 0;
  u->cost = wg__lm_cost(s->r, s->nres);
  u->rep.accepted_iterations++;
  wg__lm_assemble(s);
  wg__lm_update_scaling(s);
  u->gnorm = wg__lm_inf_norm(s->g, s->nu);
  if (s->opt.cost_tol > 0 && old - u->cost <= s->opt.cost_tol * old &&
      !wg__lm_probe(s, u, was_probe))
    u->rep.stop = WG_LM_STOP_COST;
  if (wg__lm_gradient_small(s, u)) u->rep.stop = WG_LM_STOP_GRADIENT;
}

/* Evaluate the trial x + step and accept or reject it (gain ratio, MNT
 * 2004 sec. 3.2). accel: the step carries the geodesic acceleration. */
WG__PRIV void wg__lm_trial(wg_lm_solver *s, double *x, wg__lm_run *u,
                           int accel) {
  double cnew, pred, rho;
  int bad, usable, noise;
  wg__lm_move(s, x, s->step, 1.0, s->xt);
  u->rep.residual_evaluations++;
  bad = wg__lm_eval_residuals(s, s->xt, s->rt);
  cnew = bad >= 0 ? 0 : wg__lm_cost(s->rt, s->nres);
  pred = wg__lm_predicted(s, u->t.lambda, accel);
  rho = (u->cost - cnew) / pred;
  usable = bad < 0 && wg__isfinite(cnew) && pred > 0;
  /* Below the rounding of the cost the gain ratio is noise: a step whose
   * predicted and actual changes are both within 1e-14 of the cost is a
   * Gauss-Newton step near the minimum; take it while such steps keep
   * contracting, so that rounding noise cannot walk forever. */
  noise = usable && pred <= 1e-14 * u->cost &&
          fabs(u->cost - cnew) <= 1e-14 * u->cost;
  if (noise) {
    rho = u->step_norm < 0.9 * u->noise_prev ? 1.0 : -1.0;
    if (rho == 1.0) u->noise_prev = u->step_norm;
  }
  if (usable && ((cnew < u->cost && rho > s->opt.accept_ratio) || rho == 1.0)) {
    u->step_norm *= wg__lm_extrapolate(s, x, &cnew, &u->rep);
    if (wg__lm_accept(s, x, &u->rep)) {
      if (accel) u->rep.geodesic_accepted++;
      wg__lm_moved(s, u);
      wg__lm_lower(s, &u->t, rho);
      return;
    }
  } else if (usable &&
             wg__lm_backtrack(s, x, u->cost, &cnew, &u->step_norm, &u->rep) &&
             wg__lm_accept(s, x, &u->rep)) {
    /* a shorter step along the same direction lowered the cost: take it,
     * but damp the next step more, as after a rejection */
    wg__lm_moved(s, u);
  }
  wg__lm_raise(s, &u->t);
}

/* One iteration: factor, solve, test the step, try it. */
WG__PRIV wg_status wg__lm_iterate(wg_lm_solver *s, double *x, wg__lm_run *u,
                                  wg_error *err) {
  double tf = wg__seconds(), xnorm = 0;
  wg_status fst;
  int j, accel = 0;
  u->step_norm = 0;
  wg__lm_set_damping(s, u->t.lambda);
  fst = wg_cholesky_factor(s->chol, s->A, NULL);
  u->rep.seconds_factor += wg__seconds() - tf;
  if (fst == WG_ERR_NOT_POSDEF) {
    /* not an error: more damping makes it definite; a probe too weakly
       damped to factor goes back to the damping it left (the next stop
       test then ends the run) */
    if (u->probed == 1) {
      u->t.lambda = u->probe_from;
      u->probed = 2;
    }
    wg__lm_raise(s, &u->t);
    return WG_OK;
  }
  if (fst != WG_OK)
    return wg__fail(err, fst, NULL, 0, -1, "lm: factorisation failed: %s",
                    wg_status_string(fst));
  for (j = 0; j < s->nu; j++) {
    s->v[j] = -s->g[j];
    xnorm += x[s->var_of[j]] * x[s->var_of[j]];
  }
  wg_cholesky_solve(s->chol, s->v, s->v);
  u->step_norm = wg__lm_norm(s->v, s->nu);
  if (s->opt.step_tol > 0 &&
      u->step_norm <= s->opt.step_tol * (sqrt(xnorm) + s->opt.step_tol)) {
    if (!wg__lm_probe(s, u, u->probed))
      u->rep.stop = WG_LM_STOP_STEP; /* MNT 2004 eq. 3.15b */
    return WG_OK;
  }
  if (s->opt.geodesic == WG_LM_GEODESIC_ON) {
    if (!wg__lm_geodesic(s, x, &u->rep)) {
      u->rep.geodesic_rejected++;
      wg__lm_raise(s, &u->t);
      return WG_OK;
    }
    accel = 1;
  }
  for (j = 0; j < s->nu; j++)
    s->step[j] = accel ? s->v[j] + 0.5 * s->a[j] : s->v[j];
  if (accel) u->step_norm = wg__lm_norm(s->step, s->nu);
  wg__lm_trial(s, x, u, accel);
  return WG_OK;
}

/* Residuals, Jacobian, normal equations and scaling at the start. */
WG__PRIV wg_status wg__lm_start(wg_lm_solver *s, const double *x,
                                wg__lm_run *u, wg_error *err) {
  int bad;
  memset(u, 0, sizeof *u);
  s->t_eval = 0;
  u->rep.jacobian_evaluations = 1;
  bad = wg__lm_eval_jacobian(s, x);
  if (bad >= 0)
    return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, bad,
                    "lm: block %d cannot be evaluated at the start", bad);
  u->cost = wg__lm_cost(s->r, s->nres);
  u->rep.initial_cost = u->cost;
  u->t.lambda = s->opt.initial_lambda;
  u->t.nu_factor = 2.0;
  u->noise_prev = HUGE_VAL;
  if (s->nu > 0) {
    memset(s->D, 0, (size_t)s->nu * sizeof(double));
    wg__lm_assemble(s);
    wg__lm_update_scaling(s);
    u->gnorm = wg__lm_inf_norm(s->g, s->nu);
  }
  if (s->nu == 0 || wg__lm_gradient_small(s, u))
    u->rep.stop = WG_LM_STOP_GRADIENT;
  return WG_OK;
}

WGDEF wg_status wg_lm_solver_run(wg_lm_solver *s, double *x,
                                 wg_lm_report *report, wg_error *err) {
  wg__lm_run u;
  double t0 = wg__seconds();
  wg_status st;
  wg__clear_error(err);
  if (!s || !x)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "lm: NULL solver or x");
  if (!wg__lm_all_finite(x, (size_t)s->num_vars))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "lm: the start x is not finite");
  st = wg__lm_start(s, x, &u, err);
  if (st) return st;
  while (u.rep.stop == WG_LM_STOP_NONE) {
    wg_lm_iteration it;
    if (u.rep.iterations >= s->opt.max_iterations) {
      u.rep.stop = WG_LM_STOP_MAX_ITERATIONS;
      break;
    }
    u.rep.iterations++;
    st = wg__lm_iterate(s, x, &u, err);
    if (st) return st;
    it.iteration = u.rep.iterations;
    it.cost = u.cost;
    it.lambda = u.t.lambda;
    it.step_norm = u.step_norm;
    it.seconds = wg__seconds() - t0;
    if (s->opt.progress && s->opt.progress(&it, s->opt.progress_user) &&
        u.rep.stop == WG_LM_STOP_NONE)
      u.rep.stop = WG_LM_STOP_CALLBACK;
    if (u.rep.stop == WG_LM_STOP_NONE && u.t.lambda > WG__LM_LAMBDA_MAX)
      u.rep.stop = WG_LM_STOP_LAMBDA;
  }
  u.rep.final_cost = u.cost;
  u.rep.final_lambda = u.t.lambda;
  u.rep.gradient_norm = u.gnorm;
  wg__lm_finish_report(s, &u.rep, t0);
  if (report) *report = u.rep;
  return WG_OK;
}

WGDEF wg_status wg_lm_solve(const wg_lm_problem *p, double *x,
                            const wg_lm_options *o, wg_lm_report *report,
                            wg_error *err) {
  wg_lm_solver *s = NULL;
  wg_status st;
  double t0 = wg__seconds();
  if (!x) return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "lm: NULL x");
  if (p && p->num_vars > 0 && !wg__lm_all_finite(x, (size_t)p->num_vars))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "lm: the start x is not finite");
  st = wg_lm_solver_create(p, o, &s, err);
  if (st) return st;
  st = wg_lm_solver_run(s, x, report, err);
  if (!st && report) report->seconds_total = wg__seconds() - t0;
  wg_lm_solver_free(s);
  return st;
}

/* ---- Jacobian checker ------------------------------------------------- */

WGDEF wg_status wg_lm_check_jacobian(const wg_lm_problem *p, const double *x,
                                     double *max_rel_error, int *worst_block,
                                     wg_error *err) {
  wg_allocator al;
  wg_status st;
  int b, maxres = 0, maxvar = 0, worst = -1;
  size_t maxj = 0;
  double *xb = NULL, *r = NULL, *J = NULL, *Jfd = NULL, *fp = NULL, *fm = NULL;
  double emax = 0;
  wg__clear_error(err);
  wg__resolve_allocator(NULL, &al);
  if (!x || !max_rel_error || !worst_block)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "lm: NULL argument");
  st = wg__lm_validate(p, NULL, err);
  if (st) return st;
  if (!wg__lm_all_finite(x, (size_t)p->num_vars))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "lm: x is not finite");
  for (b = 0; b < p->num_blocks; b++) {
    size_t nj;
    if (p->blocks[b].num_residuals > maxres) maxres = p->blocks[b].num_residuals;
    if (p->blocks[b].num_vars > maxvar) maxvar = p->blocks[b].num_vars;
    if (!wg__mul_size((size_t)p->blocks[b].num_residuals,
                      (size_t)p->blocks[b].num_vars, &nj))
      return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, b, "lm: block too large");
    if (nj > maxj) maxj = nj;
  }
  xb = WG__ALLOC(&al, double, maxvar);
  r = WG__ALLOC(&al, double, maxres);
  fp = WG__ALLOC(&al, double, maxres);
  fm = WG__ALLOC(&al, double, maxres);
  J = WG__ALLOC(&al, double, maxj);
  Jfd = WG__ALLOC(&al, double, maxj);
  if (!xb || !r || !fp || !fm || !J || !Jfd) {
    st = wg__lm_nomem(err);
    goto done;
  }
  for (b = 0; b < p->num_blocks; b++) {
    const wg_lm_block *blk = &p->blocks[b];
    size_t n = (size_t)blk->num_residuals * (size_t)blk->num_vars, i;
    if (!blk->has_jacobian) continue;
    wg__lm_gather(blk->vars, blk->num_vars, x, xb);
    if (blk->eval(xb, r, J, blk->user) ||
        wg__lm_block_fd(blk, blk->num_residuals, blk->num_vars, blk->vars,
                        NULL, xb, Jfd, fp, fm, 6.0554544523933395e-06, 0.0) ||
        !wg__lm_all_finite(J, n) || !wg__lm_all_finite(Jfd, n)) {
      st = wg__fail(err, WG_ERR_NONFINITE, NULL, 0, b,
                    "lm: block %d cannot be evaluated at or near x", b);
      goto done;
    }
    if (worst < 0) worst = b;
    for (i = 0; i < n; i++) {
      double scale = fabs(J[i]) > 1.0 ? fabs(J[i]) : 1.0;
      double e = fabs(J[i] - Jfd[i]) / scale;
      if (e > emax) { emax = e; worst = b; }
    }
  }
  *max_rel_error = emax;
  *worst_block = worst;
done:
  wg__free(&al, xb);
  wg__free(&al, r);
  wg__free(&al, fp);
  wg__free(&al, fm);
  wg__free(&al, J);
  wg__free(&al, Jfd);
  return st;
}
/* WG-SECTION lm implementation END */

/* ==========================================================================
 * 5. curvature (implementation)
 * ========================================================================== */

/* WG-SECTION curvature implementation BEGIN */

/* Jet fitting after Cazals & Pouget (CAGD 2005), in the variant described
 * in docs/curvature.md:
 *  - initial normal: sum over the corners at v of (next - v) x (prev - v)
 *    (area-weighted, oriented by the winding);
 *  - tangent frame (t1, t2, n); every neighbour q gives a sample
 *    (x, y, z) = ((q-p).t1, (q-p).t2, (q-p).n);
 *  - least squares z ~ sum c_ab x^a y^b over 1 <= a+b <= degree (vertex:
 *    the graph passes through the vertex) or 0 <= a+b <= degree (face
 *    centroid: a constant term too), x and y scaled by the inverse RMS
 *    neighbour distance so the columns are of order one (column scaling),
 *    normal equations from the weighted moments, solved by LDL^T; the
 *    smallest pivot relative to its diagonal entry (= pivot of the
 *    Jacobi-scaled matrix) measures the conditioning;
 *  - too few samples or an ill-conditioned fit: one more ring, up to
 *    WG__CURV_GROW; then degree 2 the same way; then a basic solution
 *    (unknowns the samples do not determine set to 0) on the first
 *    neighbourhood. Boundary vertices start one ring larger: a one-sided
 *    2-ring holds only 3 rows of samples across the boundary, on which
 *    y^3 is a combination of y and y^2 (y (y-h) (y-2h) vanishes there);
 *  - curvature of the fitted graph at the centre from its fundamental
 *    forms (do Carmo, "Differential Geometry of Curves and Surfaces",
 *    sec. 3-3, graph z = f(x,y)): I = [1+fx^2, fx fy; fx fy, 1+fy^2],
 *    II = Hess f / sqrt(1+fx^2+fy^2), shape operator -I^-1 II (the minus
 *    gives the sign convention: a sphere seen from outside is positive),
 *    symmetrised in an orthonormal tangent basis (QR of [X_u X_v]);
 *  - the fitted normal (-fx, -fy, 1)/|.| is the output normal. One fit
 *    suffices: the Monge form above is exact for the fitted graph in any
 *    frame not too far from the tangent plane (Cazals & Pouget sec. 5 refit
 *    in the fitted frame; measured here, that changes the errors by less
 *    than 1%, so the default skips it). */

#define WG__CURV_MAX_RINGS 8  /* largest rings option */
#define WG__CURV_GROW 4       /* extra rings allowed to condition a fit */
#define WG__CURV_MAX_P 15     /* unknowns of a quartic jet with constant */
#define WG__CURV_CHUNK 32     /* samples per block of the fit's sums */
#define WG__CURV_PIVOT 1e-7   /* smallest pivot of the unit-diagonal normal
                                 matrix accepted as well conditioned */

/* Complete unrolling of the fixed-size loops (gcc -O2 does not unroll by
 * itself; clang does, and warns on the pragma when it cannot). */
#if defined(__GNUC__) && !defined(__clang__) && __GNUC__ >= 8
#define WG__CURV_UNROLL _Pragma("GCC unroll 16")
#define WG__CURV_INLINE __inline__ __attribute__((always_inline))
#else
#define WG__CURV_UNROLL
#define WG__CURV_INLINE
#endif

typedef struct wg__curv_cfg {
  int rings, degree, weighting, general_fit;
} wg__curv_cfg;

/* The one function resolving wg_curvature_options (zero = defaults). */
WG__PRIV wg_status wg__curvature_resolve_options(const wg_curvature_options *o,
                                                 wg__curv_cfg *cfg,
                                                 wg_allocator *a,
                                                 wg_error *err) {
  cfg->rings = 2;
  cfg->degree = 3;
  cfg->weighting = WG_CURVATURE_WEIGHT_UNIFORM;
  cfg->general_fit = o && o->general_fit ? 1 : 0;
  if (!wg__resolve_allocator(o ? &o->allocator : NULL, a))
    return wg__fail_allocator(err, NULL, "curvature");
  if (!o) return WG_OK;
  if (o->rings < 0 || o->rings > WG__CURV_MAX_RINGS)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "curvature: rings %d out of range 0..%d", o->rings,
                    WG__CURV_MAX_RINGS);
  if (o->degree != 0 && (o->degree < 2 || o->degree > 4))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "curvature: degree %d is not 2, 3 or 4", o->degree);
  if (o->weighting < 0 || o->weighting > WG_CURVATURE_WEIGHT_INVERSE)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "curvature: unknown weighting %d", o->weighting);
  if (o->rings) cfg->rings = o->rings;
  if (o->degree) cfg->degree = o->degree;
  if (o->weighting) cfg->weighting = o->weighting;
  return WG_OK;
}

/* Workspace of one estimation, allocated once. The face rings are walked
 * on the mesh's half-edges; visited vertices and faces are marked in byte
 * arrays that are cleared after each query (only the entries touched), so
 * the workspace stays small: its large arrays are touched only as far as
 * the biggest neighbourhood reaches. */
typedef struct wg__curv_ws {
  const wg_mesh *m;
  wg__curv_cfg cfg;
  unsigned char *vmark, *fmark; /* visited in the current query */
  int *list;                    /* neighbourhood being gathered (nv) */
  int *flist;                   /* faces visited (nf) */
  int count, level_start;       /* size; start of the outermost ring */
  int nfaces_seen;
  int nlev, lev_count[16], lev_faces[16]; /* sizes before each ring */
  unsigned char *bnd;           /* nv, 1 = boundary vertex */
} wg__curv_ws;

WG__PRIV void wg__curv_ws_free(wg__curv_ws *w, const wg_allocator *a) {
  wg__free(a, w->vmark);
  wg__free(a, w->fmark);
  wg__free(a, w->list);
  wg__free(a, w->flist);
  wg__free(a, w->bnd);
  memset(w, 0, sizeof *w);
}

/* The faces around v are met through its outgoing half-edges,
 * counter-clockwise from vertex_halfedge[v] (h -> twin(prev(h))) and, if
 * that meets the boundary, clockwise from it (h -> next(twin(h))), so
 * every face of v is met once whichever outgoing half-edge the mesh
 * stores. wg__curv_fan_next gives the half-edge after h (state: *dir = 0
 * counter-clockwise, 1 clockwise), or -1 at the end. */
WG__PRIV int wg__curv_fan_next(const wg_mesh *m, int h0, int h, int *dir) {
  if (*dir == 0) {
    int t = m->he_twin[m->he_prev[h]];
    if (t >= 0) return t == h0 ? -1 : t;
    *dir = 1; /* boundary: go the other way from the start */
    h = h0;
  }
  {
    int t = m->he_twin[h];
    if (t < 0) return -1;
    t = m->he_next[t];
    return t == h0 ? -1 : t;
  }
}

/* Corner-weighted normal of v (unnormalised): (next - v) x (prev - v)
 * summed over the corners at v is twice the area vector of the corner
 * triangles, so it follows the winding (counter-clockwise seen from the
 * normal side). */
WG__PRIV void wg__curv_corner_normal(const wg__curv_ws *w, int v, double *out) {
  const wg_mesh *m = w->m;
  const double *P = m->positions;
  int h0 = m->vertex_halfedge[v], h = h0, dir = 0, steps = 0;
  out[0] = out[1] = out[2] = 0;
  while (h >= 0 && steps++ < m->num_halfedges) {
    double e1[3], e2[3], x[3];
    wg__sub3(e1, P + 3 * m->face_vertices[m->he_next[h]], P + 3 * v);
    wg__sub3(e2, P + 3 * m->face_vertices[m->he_prev[h]], P + 3 * v);
    wg__cross3(x, e1, e2);
    out[0] += x[0];
    out[1] += x[1];
    out[2] += x[2];
    h = wg__curv_fan_next(m, h0, h, &dir);
  }
}

/* Boundary vertices: the ends of half-edges without a twin. */
WG__PRIV void wg__curv_boundary(wg__curv_ws *w) {
  const wg_mesh *m = w->m;
  int h;
  memset(w->bnd, 0, (size_t)m->num_vertices);
  for (h = 0; h < m->num_halfedges; h++)
    if (m->he_twin[h] < 0) {
      w->bnd[m->face_vertices[h]] = 1;
      w->bnd[m->face_vertices[m->he_next[h]]] = 1;
    }
}

WG__PRIV wg_status wg__curv_ws_init(wg__curv_ws *w, const wg_mesh *m,
                                    const wg__curv_cfg *cfg,
                                    const wg_allocator *a, wg_error *err) {
  size_t nv = (size_t)m->num_vertices, nf = (size_t)m->num_faces;
  memset(w, 0, sizeof *w);
  w->m = m;
  w->cfg = *cfg;
  w->vmark = WG__CALLOC(a, unsigned char, nv);
  w->fmark = WG__CALLOC(a, unsigned char, nf);
  w->list = WG__ALLOC(a, int, nv);
  w->flist = WG__ALLOC(a, int, nf);
  w->bnd = WG__ALLOC(a, unsigned char, nv);
  if (!w->vmark || !w->fmark || !w->list || !w->flist || !w->bnd) {
    wg__curv_ws_free(w, a);
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                    "curvature: out of memory for the workspace");
  }
  wg__curv_boundary(w);
  return WG_OK;
}

/* ---- neighbourhoods (face rings) ----------------------------------------- */

/* Start a query: clear the marks the previous one left. */
WG__PRIV void wg__curv_begin(wg__curv_ws *w) {
  unsigned char *vmark = w->vmark, *fmark = w->fmark; /* locals: see grow */
  const int *list = w->list, *flist = w->flist;
  int k, nv = w->count, nf = w->nfaces_seen;
  for (k = 0; k + 4 <= nv; k += 4) { /* four at a time: half the loop */
    vmark[list[k]] = 0;
    vmark[list[k + 1]] = 0;
    vmark[list[k + 2]] = 0;
    vmark[list[k + 3]] = 0;
  }
  for (; k < nv; k++) vmark[list[k]] = 0;
  for (k = 0; k + 4 <= nf; k += 4) {
    fmark[flist[k]] = 0;
    fmark[flist[k + 1]] = 0;
    fmark[flist[k + 2]] = 0;
    fmark[flist[k + 3]] = 0;
  }
  for (; k < nf; k++) fmark[flist[k]] = 0;
  w->count = 0;
  w->level_start = 0;
  w->nfaces_seen = 0;
  w->nlev = 0;
}

/* Back to the seeds and the first L rings (L <= rings gathered). */
WG__PRIV void wg__curv_truncate(wg__curv_ws *w, int L) {
  int k;
  if (L >= w->nlev) return;
  for (k = w->lev_count[L]; k < w->count; k++) w->vmark[w->list[k]] = 0;
  for (k = w->lev_faces[L]; k < w->nfaces_seen; k++) w->fmark[w->flist[k]] = 0;
  w->count = w->lev_count[L];
  w->nfaces_seen = w->lev_faces[L];
  w->level_start = L > 0 ? w->lev_count[L - 1] : 0;
  w->nlev = L;
}

WG__PRIV void wg__curv_add(wg__curv_ws *w, int v) {
  if (!w->vmark[v]) {
    w->vmark[v] = 1;
    w->list[w->count++] = v;
  }
}

/* Corner (next - v) x (prev - v) of the half-edge h out of v, added to
 * cn (see wg__curv_corner_normal). */
WG__PRIV WG__CURV_INLINE void wg__curv_add_corner(const double *P,
                                                  const int *fv,
                                                  const int *he_next,
                                                  const int *he_prev, int v,
                                                  int h, double *cn) {
  double e1[3], e2[3], x[3];
  wg__sub3(e1, P + 3 * fv[he_next[h]], P + 3 * v);
  wg__sub3(e2, P + 3 * fv[he_prev[h]], P + 3 * v);
  wg__cross3(x, e1, e2);
  cn[0] += x[0];
  cn[1] += x[1];
  cn[2] += x[2];
}

/* Adds u to the list unless it is marked; returns the new count. */
WG__PRIV WG__CURV_INLINE int wg__curv_take_vertex(unsigned char *vmark,
                                                  int *list, int count,
                                                  int u) {
  if (!vmark[u]) {
    vmark[u] = 1;
    list[count++] = u;
  }
  return count;
}

/* Adds one face ring around the outermost ring gathered so far: every
 * vertex of the not yet visited faces of its vertices. Returns how many
 * vertices came in. corner (the first ring of a single seed, a constant
 * where inlined): also the seed's corner-weighted normal into cn, as
 * wg__curv_corner_normal. The arrays and counters live in locals here:
 * the marks are bytes, and a byte store may alias anything, so through w
 * every store would force the compiler to reload them. */
WG__PRIV WG__CURV_INLINE int wg__curv_grow_impl(wg__curv_ws *w, double *cn,
                                                const int corner) {
  const wg_mesh *m = w->m;
  const int *he_face = m->he_face, *he_prev = m->he_prev, *he_twin = m->he_twin;
  const int *he_next = m->he_next, *fo = m->face_offsets;
  const int *fv = m->face_vertices, *vh = m->vertex_halfedge;
  const double *P = m->positions;
  unsigned char *vmark = w->vmark, *fmark = w->fmark;
  int *list = w->list, *flist = w->flist;
  int a = w->level_start, b = w->count, count = w->count;
  int nfs = w->nfaces_seen, nh = m->num_halfedges, i, c;
  double acc[3] = {0, 0, 0}; /* the corner normal, in registers */
  if (w->nlev >= 16) return 0;
  w->lev_count[w->nlev] = count;
  w->lev_faces[w->nlev] = nfs;
  w->nlev++;
  if (corner) {
    acc[0] = cn[0];
    acc[1] = cn[1];
    acc[2] = cn[2];
  }
  for (i = a; i < b; i++) {
    int v = list[i], h0 = vh[v], h = h0, dir = 0;
    int steps = 0;
    while (h >= 0 && steps++ < nh) {
      int f = he_face[h], t;
      if (corner) wg__curv_add_corner(P, fv, he_next, he_prev, v, h, acc);
      if (!fmark[f]) {
        int c1 = fo[f + 1];
        c = fo[f];
        fmark[f] = 1;
        flist[nfs++] = f;
        if (c1 - c == 4) { /* quads written out */
          count = wg__curv_take_vertex(vmark, list, count, fv[c]);
          count = wg__curv_take_vertex(vmark, list, count, fv[c + 1]);
          count = wg__curv_take_vertex(vmark, list, count, fv[c + 2]);
          count = wg__curv_take_vertex(vmark, list, count, fv[c + 3]);
        } else {
          for (; c < c1; c++)
            count = wg__curv_take_vertex(vmark, list, count, fv[c]);
        }
      }
      /* the steps of wg__curv_fan_next, with dir in a register */
      if (dir == 0) {
        t = he_twin[he_prev[h]];
        if (t >= 0) {
          h = t == h0 ? -1 : t;
          continue;
        }
        dir = 1; /* boundary: go the other way from the start */
        h = h0;
      }
      t = he_twin[h];
      h = t < 0 || he_next[t] == h0 ? -1 : he_next[t];
    }
  }
  w->count = count;
  w->nfaces_seen = nfs;
  w->level_start = b;
  if (corner) {
    cn[0] = acc[0];
    cn[1] = acc[1];
    cn[2] = acc[2];
  }
  return count - b;
}

/* The first ring of a single seed, with its corner normal; the others. */
WG__PRIV int wg__curv_grow_n(wg__curv_ws *w, double *cn) {
  return wg__curv_grow_impl(w, cn, 1);
}

WG__PRIV int wg__curv_grow(wg__curv_ws *w) {
  return wg__curv_grow_impl(w, NULL, 0);
}

/* ---- the fit --------------------------------------------------------------- */

/* Orthonormal frame fr = (t1, t2, n) with t1 x t2 = n; n unit. */
WG__PRIV void wg__curv_frame(const double *n, double *fr) {
  double a[3] = {0, 0, 0}, d;
  a[fabs(n[0]) < 0.6 ? 0 : 1] = 1.0;
  d = wg__dot3(a, n);
  fr[0] = a[0] - d * n[0];
  fr[1] = a[1] - d * n[1];
  fr[2] = a[2] - d * n[2];
  wg__normalize3(fr);
  wg__cross3(fr + 3, n, fr);
  fr[6] = n[0];
  fr[7] = n[1];
  fr[8] = n[2];
}


WG__PRIV double wg__curv_dot4(const double *a, const double *b, int n4) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int k;
  for (k = 0; k < n4; k += 4) {
    s0 += a[k] * b[k];
    s1 += a[k + 1] * b[k + 1];
    s2 += a[k + 2] * b[k + 2];
    s3 += a[k + 3] * b[k + 3];
  }
  return (s0 + s1) + (s2 + s3);
}

/* LDL^T of the p x p symmetric A (lower triangle used and overwritten by
 * L below the diagonal and D on it), in place. Returns the smallest pivot
 * relative to its diagonal entry, d_j / A_jj: the pivot of the
 * Jacobi-scaled (unit-diagonal) matrix, so a scale-free measure of
 * conditioning, without the square roots of the scaling (Golub & Van
 * Loan, Matrix Computations, 4th ed., sec. 4.1 and 3.5.2). A column the
 * samples never excite (A_jj = 0) counts as pivot 0. drop != NULL: a
 * relative pivot at or below WG__CURV_PIVOT drops its unknown instead
 * (drop[j] = 1, column of L zeroed): the later unknowns are then fitted
 * without it and it is set to 0 -- a basic least-squares solution that
 * keeps what the samples determine (lower-degree terms come first, so
 * they are kept). */
WG__PRIV double wg__curv_ldlt(double A[WG__CURV_MAX_P + 1][WG__CURV_MAX_P + 1],
                              int p, unsigned char *drop) {
  int i, j, k;
  double dmin = 1e300, t[WG__CURV_MAX_P];
  for (j = 0; j < p; j++) {
    double a = A[j][j], d = a, rel;
    for (k = 0; k < j; k++) {
      t[k] = A[j][k] * A[k][k]; /* L_jk D_k */
      d -= A[j][k] * t[k];
    }
    rel = a > 0 ? d / a : 0.0;
    if (rel < dmin) dmin = rel;
    if (!(rel > WG__CURV_PIVOT)) {
      if (!drop) return dmin; /* rejected: the caller needs no factor */
      drop[j] = 1;
      A[j][j] = 1.0; /* factor on without this unknown */
      for (i = j + 1; i < p; i++) A[i][j] = 0.0;
      continue;
    }
    if (drop) drop[j] = 0;
    A[j][j] = d;
    d = 1.0 / d; /* one division per column */
    for (i = j + 1; i < p; i++) {
      double s = A[i][j];
      for (k = 0; k < j; k++) s -= A[i][k] * t[k];
      A[i][j] = s * d;
    }
  }
  return dmin;
}

/* dst = src * f over n4 entries (a multiple of 4); returns the sum of
 * dst, in four independent lanes (all loads before the stores, so the
 * compiler vectorises it). */
WG__PRIV double wg__curv_column(double *dst, const double *src,
                                const double *f, int n4) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int k;
  for (k = 0; k < n4; k += 4) {
    double t0 = src[k] * f[k], t1 = src[k + 1] * f[k + 1];
    double t2 = src[k + 2] * f[k + 2], t3 = src[k + 3] * f[k + 3];
    dst[k] = t0;
    dst[k + 1] = t1;
    dst[k + 2] = t2;
    dst[k + 3] = t3;
    s0 += t0;
    s1 += t1;
    s2 += t2;
    s3 += t3;
  }
  return (s0 + s1) + (s2 + s3);
}

/* Offsets q - o of the samples list[0..nk) in columns, zero rows up to
 * n4 (a multiple of 4). */
WG__PRIV void wg__curv_offsets(const double *P, const int *list,
                               const double *o, int nk, int n4, double *Dx,
                               double *Dy, double *Dz) {
  int k;
  for (k = 0; k < nk; k++) {
    const double *q = P + 3 * list[k];
    Dx[k] = q[0] - o[0];
    Dy[k] = q[1] - o[1];
    Dz[k] = q[2] - o[2];
  }
  for (; k < n4; k++) Dx[k] = Dy[k] = Dz[k] = 0;
}

/* Sample weights (docs/curvature.md) from the offsets, 0 on the padding. */
WG__PRIV void wg__curv_weights(const double *Dx, const double *Dy,
                               const double *Dz, int weighting, double inv_r2,
                               int nk, int n4, double *wt) {
  int k;
  for (k = 0; k < nk && weighting == WG_CURVATURE_WEIGHT_UNIFORM; k++)
    wt[k] = 1.0;
  for (; k < nk; k++) {
    double d2 = Dx[k] * Dx[k] + Dy[k] * Dy[k] + Dz[k] * Dz[k];
    if (weighting == WG_CURVATURE_WEIGHT_GAUSSIAN)
      wt[k] = exp(-0.5 * d2 * inv_r2);
    else if (weighting == WG_CURVATURE_WEIGHT_INVERSE)
      wt[k] = 1.0 / (1.0 + d2 * inv_r2);
    else
      wt[k] = 1.0;
  }
  for (; k < n4; k++) wt[k] = 0;
}

/* out = (Dx a0 + Dy a1 + Dz a2) s: a frame coordinate of every sample,
 * four lanes with all loads before the stores (vectorised). */
WG__PRIV void wg__curv_combine(double *out, const double *Dx, const double *Dy,
                               const double *Dz, const double *a, double s,
                               int n4) {
  double a0 = a[0], a1 = a[1], a2 = a[2];
  int k;
  for (k = 0; k < n4; k += 4) {
    double t0 = (Dx[k] * a0 + Dy[k] * a1 + Dz[k] * a2) * s;
    double t1 = (Dx[k + 1] * a0 + Dy[k + 1] * a1 + Dz[k + 1] * a2) * s;
    double t2 = (Dx[k + 2] * a0 + Dy[k + 2] * a1 + Dz[k + 2] * a2) * s;
    double t3 = (Dx[k + 3] * a0 + Dy[k + 3] * a1 + Dz[k + 3] * a2) * s;
    out[k] = t0;
    out[k + 1] = t1;
    out[k + 2] = t2;
    out[k + 3] = t3;
  }
}

/* Fitted height function at the centre: f, fx, fy, fxx, fxy, fyy. */
typedef struct wg__curv_jet {
  double f, fx, fy, fxx, fxy, fyy;
} wg__curv_jet;

/* Monomials in unknown order [1,] X, Y, X2, XY, Y2, X3, X2Y, XY2, Y3, X4,
 * X3Y, X2Y2, XY3, Y4; the
 * moment index of X^a Y^b is (a+b)(a+b+1)/2 + b, so monomial u is moment
 * u. wg__curv_mom_of[u][v]: the moment of the product of monomials u and
 * v, the entry (u, v) of the normal matrix. */
static const unsigned char wg__curv_mom_of[15][15] = {
    {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14},
    {1, 3, 4, 6, 7, 8, 10, 11, 12, 13, 15, 16, 17, 18, 19},
    {2, 4, 5, 7, 8, 9, 11, 12, 13, 14, 16, 17, 18, 19, 20},
    {3, 6, 7, 10, 11, 12, 15, 16, 17, 18, 21, 22, 23, 24, 25},
    {4, 7, 8, 11, 12, 13, 16, 17, 18, 19, 22, 23, 24, 25, 26},
    {5, 8, 9, 12, 13, 14, 17, 18, 19, 20, 23, 24, 25, 26, 27},
    {6, 10, 11, 15, 16, 17, 21, 22, 23, 24, 28, 29, 30, 31, 32},
    {7, 11, 12, 16, 17, 18, 22, 23, 24, 25, 29, 30, 31, 32, 33},
    {8, 12, 13, 17, 18, 19, 23, 24, 25, 26, 30, 31, 32, 33, 34},
    {9, 13, 14, 18, 19, 20, 24, 25, 26, 27, 31, 32, 33, 34, 35},
    {10, 15, 16, 21, 22, 23, 28, 29, 30, 31, 36, 37, 38, 39, 40},
    {11, 16, 17, 22, 23, 24, 29, 30, 31, 32, 37, 38, 39, 40, 41},
    {12, 17, 18, 23, 24, 25, 30, 31, 32, 33, 38, 39, 40, 41, 42},
    {13, 18, 19, 24, 25, 26, 31, 32, 33, 34, 39, 40, 41, 42, 43},
    {14, 19, 20, 25, 26, 27, 32, 33, 34, 35, 40, 41, 42, 43, 44}};

/* The normal matrix of a polynomial basis only holds the weighted moments
 * sum w X^a Y^b, a+b <= 2 degree (28 numbers for a cubic instead of 55
 * products; 45 for a quartic), and the right-hand side sum w z X^a Y^b:
 * both are summed over the samples in chunks of WG__CURV_CHUNK stored by
 * columns, with loops of four independent lanes (chunks padded with
 * zero-weight rows),
 * so the per-vertex work is small, fixed-size and allocation-free.
 * Here the moments mom[0..nmom) and right-hand sides rhs[0..p) of the
 * fit below (unknown 0 is monomial off: 1 without a constant); s =
 * 1/sqrt(r2) scales x and y. */
WG__PRIV void wg__curv_fit_moments(const wg__curv_ws *w, const double *o,
                                   const double *fr, double r2, int first,
                                   int nmom, int p, int off, double *mom,
                                   double *rhs) {
  /* wg__curv_src[q], wg__curv_by_y[q]: column q of the moments is column
   * src times X (X^a Y^b from X^(a-1) Y^b) or, for a = 0, times Y. */
  static const unsigned char wg__curv_src[45] = {
      0,  0,  0,  1,  2,  2,  3,  4,  5,  5,  6,  7,  8,  9,  9,
      10, 11, 12, 13, 14, 14, 15, 16, 17, 18, 19, 20, 20, 21, 22,
      23, 24, 25, 26, 27, 27, 28, 29, 30, 31, 32, 33, 34, 35, 35};
  static const unsigned char wg__curv_by_y[45] = {
      0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0,
      0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 0, 0, 0, 1};
  const double *P = w->m->positions;
  /* column blocks: 45 moment columns (a quartic's; a cubic uses 28), X,
   * Y, Z; on the stack (so the compiler knows they alias nothing else) but
   * 64-byte aligned by hand, not as the caller's frame happens to fall */
  double raw[48 * WG__CURV_CHUNK + 8];
  double *buf = raw + ((64 - ((uintptr_t)raw & 63)) & 63) / sizeof(double);
  /* moment column q at buf + q WG__CURV_CHUNK, then X, Y, Z */
  double *M0 = buf, *Xc = buf + 45 * WG__CURV_CHUNK;
  /* the offsets q - o borrow moment columns 1-3 (made later from them) */
  double *Dx = buf + WG__CURV_CHUNK, *Dy = Dx + WG__CURV_CHUNK;
  double *Dz = Dy + WG__CURV_CHUNK;
  double *Yc = Xc + WG__CURV_CHUNK, *Zc = Yc + WG__CURV_CHUNK;
  double s = 1.0 / sqrt(r2), inv_r2 = 1.0 / r2;
  int i, k, k0, q, weighting = w->cfg.weighting;
  for (i = 0; i < nmom; i++) mom[i] = 0;
  for (i = 0; i < p; i++) rhs[i] = 0;
  for (k0 = first; k0 < w->count; k0 += WG__CURV_CHUNK) {
    int nk = w->count - k0, n4;
    if (nk > WG__CURV_CHUNK) nk = WG__CURV_CHUNK;
    n4 = (nk + 3) & ~3;
    wg__curv_offsets(P, w->list + k0, o, nk, n4, Dx, Dy, Dz);
    wg__curv_weights(Dx, Dy, Dz, weighting, inv_r2, nk, n4, M0);
    wg__curv_combine(Xc, Dx, Dy, Dz, fr, s, n4);
    wg__curv_combine(Yc, Dx, Dy, Dz, fr + 3, s, n4);
    wg__curv_combine(Zc, Dx, Dy, Dz, fr + 6, 1.0, n4);
    /* column of X^a Y^b from X^(a-1) Y^b (b < d) or X^0 Y^(d-1) (b = d),
     * summed as it is made */
    {
      double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
      for (k = 0; k < n4; k += 4) {
        s0 += M0[k];
        s1 += M0[k + 1];
        s2 += M0[k + 2];
        s3 += M0[k + 3];
      }
      mom[0] += (s0 + s1) + (s2 + s3);
    }
    for (q = 1; q < nmom; q++) /* column q = its source column times X or Y */
      mom[q] += wg__curv_column(buf + q * WG__CURV_CHUNK,
                                buf + wg__curv_src[q] * WG__CURV_CHUNK,
                                wg__curv_by_y[q] ? Yc : Xc, n4);
    for (i = 0; i < p; i++) /* unknown i is monomial i + off = moment i + off */
      rhs[i] += wg__curv_dot4(buf + (i + off) * WG__CURV_CHUNK, Zc, n4);
  }
}

/* Monomials of degree 1..degree (2, 3 or 4): the unknowns of a vertex jet. */
WG__PRIV int wg__curv_terms(int degree) {
  return (degree + 1) * (degree + 2) / 2 - 1;
}

/* Least-squares jet of the samples list[first..count) around the point o
 * in the frame fr; r2 = their mean squared distance to o (> 0), which
 * scales x and y. basic = 0: returns 1 if the fit is well conditioned
 * (and fills *jet), 0 if not; basic = 1: the last resort, a basic
 * solution that always succeeds (coefficient 0 for every unknown the
 * samples do not determine, see wg__curv_ldlt). */
WG__PRIV int wg__curv_fit(const wg__curv_ws *w, const double *o,
                          const double *fr, double r2, int first, int degree,
                          int constant, int basic, wg__curv_jet *jet) {
  double A[WG__CURV_MAX_P + 1][WG__CURV_MAX_P + 1];
  double mom[45], rhs[WG__CURV_MAX_P];
  double y[WG__CURV_MAX_P];
  double s = 1.0 / sqrt(r2), dmin;
  unsigned char drop[WG__CURV_MAX_P];
  int p = (constant ? 1 : 0) + wg__curv_terms(degree), c0 = constant ? 1 : 0;
  int top = 2 * degree, nmom = (top + 1) * (top + 2) / 2;
  int off = 1 - c0; /* monomial of unknown 0: X, or 1 with a constant */
  int i, j, k;
  wg__curv_fit_moments(w, o, fr, r2, first, nmom, p, off, mom, rhs);
  for (i = 0; i < p; i++) {
    const unsigned char *row = wg__curv_mom_of[i + off] + off;
    for (j = 0; j <= i; j++) /* lower half: all LDL^T reads */
      A[i][j] = mom[row[j]];
    y[i] = rhs[i];
  }
  dmin = wg__curv_ldlt(A, p, basic ? drop : NULL);
  if (!basic && !(dmin > WG__CURV_PIVOT)) return 0;
  for (i = 0; i < p; i++) /* L z = b */
    for (k = 0; k < i; k++) y[i] -= A[i][k] * y[k];
  for (i = 0; i < p; i++) y[i] = basic && drop[i] ? 0.0 : y[i] / A[i][i];
  for (i = p - 1; i >= 0; i--) /* L^T c = z */
    for (k = i + 1; k < p; k++) y[i] -= A[k][i] * y[k];
  for (i = 0; i < p; i++)
    if (!wg__isfinite(y[i])) return 0;
  jet->f = constant ? y[0] : 0.0;
  jet->fx = s * y[c0];
  jet->fy = s * y[c0 + 1];
  jet->fxx = 2.0 * s * s * y[c0 + 2];
  jet->fxy = s * s * y[c0 + 3];
  jet->fyy = 2.0 * s * s * y[c0 + 4];
  return 1;
}

/* Result at one point. */
typedef struct wg__curv_pt {
  double k1, k2, d1[3], d2[3], n[3];
} wg__curv_pt;

WG__PRIV void wg__curv_to_world(const double *fr, double a, double b, double c,
                                double *out) {
  int i;
  for (i = 0; i < 3; i++) out[i] = a * fr[i] + b * fr[3 + i] + c * fr[6 + i];
}

/* Principal curvatures and directions of the graph z = f(x, y) at the
 * origin of frame fr (do Carmo sec. 3-3), with the sign of DESIGN.md. */
WG__PRIV void wg__curv_monge(const double *fr, const wg__curv_jet *j,
                             wg__curv_pt *r) {
  double fx = j->fx, fy = j->fy;
  double iw = 1.0 / sqrt(1.0 + fx * fx + fy * fy);
  double L = j->fxx * iw, M = j->fxy * iw, N = j->fyy * iw;
  double a = sqrt(1.0 + fx * fx), ia = 1.0 / a, r12 = fx * fy * ia;
  double e2x, e2z, ib, c, T11, T12, T21, T22, W11, W12, W22, half, rad;
  double v0, v1, u0, u1, nv2, inv;
  /* X_u = (1,0,fx) = a e1 with e1 = (1,0,fx)/a; X_v = (0,1,fy) =
   * r12 e1 + b e2, e2 = (X_v - r12 e1)/b, |e2 unnormalised|^2 = 1 + ... */
  e2x = -r12 * ia;
  e2z = fy - r12 * fx * ia;
  ib = 1.0 / sqrt(e2x * e2x + 1.0 + e2z * e2z);
  e2x *= ib;
  e2z *= ib;
  /* W = -R^-T II R^-1, R = [a r12; 0 b] (ib = 1/b) */
  c = -r12 * ia * ib;
  T11 = L * ia;
  T12 = L * c + M * ib;
  T21 = M * ia;
  T22 = M * c + N * ib;
  W11 = -T11 * ia;
  W12 = -0.5 * (T12 * ia + c * T11 + T21 * ib);
  W22 = -(c * T12 + T22 * ib);
  half = 0.5 * (W11 - W22);
  rad = sqrt(half * half + W12 * W12);
  r->k1 = 0.5 * (W11 + W22) + rad;
  r->k2 = 0.5 * (W11 + W22) - rad;
  /* eigenvector of k1: the larger of two candidate columns of W - k2 I */
  v0 = rad + half; /* = k1 - W22 */
  v1 = W12;
  u0 = W12;
  u1 = rad - half; /* = k1 - W11 */
  if (u0 * u0 + u1 * u1 > v0 * v0 + v1 * v1) {
    v0 = u0;
    v1 = u1;
  }
  nv2 = v0 * v0 + v1 * v1;
  if (!(nv2 > 0) || !wg__isfinite(nv2)) { /* umbilic: any direction */
    v0 = 1.0;
    v1 = 0.0;
    nv2 = 1.0;
  }
  inv = 1.0 / sqrt(nv2);
  v0 *= inv;
  v1 *= inv;
  /* d1 = v0 e1 + v1 e2 in the frame (orthonormal, so unit), n = fitted
   * normal (-fx, -fy, 1)/w, d2 = n x d1 */
  wg__curv_to_world(fr, v0 * ia + v1 * e2x, v1 * ib, v0 * fx * ia + v1 * e2z,
                    r->d1);
  wg__curv_to_world(fr, -fx * iw, -fy * iw, iw, r->n);
  wg__cross3(r->d2, r->n, r->d1);
}

/* Zero curvature in the frame fr: the last resort. */
WG__PRIV void wg__curv_flat(const double *fr, wg__curv_pt *r) {
  int i;
  r->k1 = r->k2 = 0.0;
  for (i = 0; i < 3; i++) {
    r->d1[i] = fr[i];
    r->d2[i] = fr[3 + i];
    r->n[i] = fr[6 + i];
  }
}

/* Mean squared distance of the samples list[first..count) to o. */
WG__PRIV double wg__curv_spread(const wg__curv_ws *w, const double *o,
                                int first) {
  const double *P = w->m->positions;
  double r2 = 0;
  int k;
  for (k = first; k < w->count; k++) {
    double d[3];
    wg__sub3(d, P + 3 * w->list[k], o);
    r2 += wg__dot3(d, d);
  }
  return w->count > first ? r2 / (w->count - first) : 0.0;
}

/* Unit normal from an (unnormalised) estimate whose length is compared
 * with the neighbourhood's spread r2; when that is degenerate, from the
 * vertex normals of the neighbourhood, else any direction perpendicular
 * to the farthest neighbour. Returns 0 when it had to fall back. */
WG__PRIV int wg__curv_pick_normal(const wg__curv_ws *w, const double *est,
                                  const double *o, double r2, double *n) {
  const double *P = w->m->positions;
  double len, far[3] = {0, 0, 0}, best = 0;
  int k;
  n[0] = est[0];
  n[1] = est[1];
  n[2] = est[2];
  len = wg__norm3(n);
  if (len > 1e-12 * r2 && len > 0) {
    wg__normalize3(n);
    return 1;
  }
  n[0] = n[1] = n[2] = 0;
  for (k = 0; k < w->count; k++) {
    double u[3], d[3], dd;
    wg__curv_corner_normal(w, w->list[k], u);
    if (wg__normalize3(u) > 0) {
      n[0] += u[0];
      n[1] += u[1];
      n[2] += u[2];
    }
    wg__sub3(d, P + 3 * w->list[k], o);
    dd = wg__dot3(d, d);
    if (dd > best) {
      best = dd;
      memcpy(far, d, sizeof far);
    }
  }
  if (wg__normalize3(n) > 1e-6) return 0;
  if (wg__normalize3(far) > 0) { /* nothing oriented around */
    double fr[9];
    wg__curv_frame(far, fr);
    memcpy(n, fr, 3 * sizeof(double));
  } else {
    n[0] = 0;
    n[1] = 0;
    n[2] = 1;
  }
  return 0;
}

/* Turns t1, t2 of the frame fr about its normal so that t1 is the main
 * direction of the samples' spread in the tangent plane (the major axis of
 * their 2 x 2 second-moment matrix). On samples spread along one line (a
 * strip), the monomials across it are then the ones the basic solution
 * drops, so the curvature along the line survives. */
WG__PRIV void wg__curv_align_frame(const wg__curv_ws *w, const double *o,
                                   int first, double *fr) {
  const double *P = w->m->positions;
  double sxx = 0, sxy = 0, syy = 0, th, c, s, t1[3], t2[3];
  int k, i;
  for (k = first; k < w->count; k++) {
    double d[3], x, y;
    wg__sub3(d, P + 3 * w->list[k], o);
    x = wg__dot3(d, fr);
    y = wg__dot3(d, fr + 3);
    sxx += x * x;
    sxy += x * y;
    syy += y * y;
  }
  th = 0.5 * atan2(2 * sxy, sxx - syy);
  c = cos(th);
  s = sin(th);
  for (i = 0; i < 3; i++) {
    t1[i] = c * fr[i] + s * fr[3 + i];
    t2[i] = -s * fr[i] + c * fr[3 + i];
  }
  memcpy(fr, t1, sizeof t1);
  memcpy(fr + 3, t2, sizeof t2);
}

/* ---- fixed-size kernels of the vertex fits ------------------------------ */

/* The vertex fits of degree 3 and 2 (no constant term: 9 or 5 unknowns),
 * the default estimator's whole work, again with every size fixed: the
 * sample set-up and all moments in one pass over the samples in 4-lane
 * blocks, the normal matrix's LDL^T and its solves unrolled and done for
 * four vertices at once (wg__curv_batch). Every
 * floating-point operation is the one wg__curv_fit and wg__curv_estimate
 * do, in the same order (offsets, spread, weights, frame coordinates,
 * each weighted monomial from its source monomial, the lane sums per
 * block of WG__CURV_CHUNK, the factorisation), only without the
 * intermediate columns, loops and tables, so the results are the same
 * bit for bit; tests/test_curvature_fast.c compares the two (option
 * general_fit) on jittered meshes. Whatever the fast path does not
 * handle (a degenerate normal, too few samples, an ill-conditioned fit,
 * a non-finite result) goes to the general path, which starts the
 * vertex again from scratch. */

#define WG__CURV_FAST_MAX 128 /* most samples the fixed-size path takes */

/* Samples of one vertex in columns (offsets, then frame coordinates;
 * weights), padded with zero rows to n4 (a multiple of 4): a zero row
 * adds nothing to any moment of degree >= 1, which is all a fit without
 * constant term uses. */
typedef struct wg__curv_samples {
  double x[WG__CURV_FAST_MAX], y[WG__CURV_FAST_MAX], z[WG__CURV_FAST_MAX];
  double w[WG__CURV_FAST_MAX];
  int n, n4;
} wg__curv_samples;

/* Offsets q - o of the samples list[first..count) (in x, y, z), zero
 * padding; returns their mean squared length (as wg__curv_spread). */
WG__PRIV double wg__curv_fast_offsets(const wg__curv_ws *w, const double *o,
                                      int first, wg__curv_samples *S) {
  const double *P = w->m->positions;
  const int *list = w->list + first;
  double ox = o[0], oy = o[1], oz = o[2], r2 = 0;
  int n = w->count - first, n4 = (n + 3) & ~3, k;
  for (k = 0; k < n; k++) {
    const double *q = P + 3 * list[k];
    double dx = q[0] - ox, dy = q[1] - oy, dz = q[2] - oz;
    S->x[k] = dx;
    S->y[k] = dy;
    S->z[k] = dz;
    r2 += dx * dx + dy * dy + dz * dz;
  }
  for (; k < n4; k++) S->x[k] = S->y[k] = S->z[k] = 0;
  S->n = n;
  S->n4 = n4;
  return r2 / n;
}

/* Offsets -> frame coordinates in place: X = s (d.t1), Y = s (d.t2),
 * Z = d.n (the expressions of wg__curv_combine). */
WG__PRIV void wg__curv_fast_frame(wg__curv_samples *S, const double *fr,
                                  double s) {
  double a0 = fr[0], a1 = fr[1], a2 = fr[2], b0 = fr[3], b1 = fr[4];
  double b2 = fr[5], c0 = fr[6], c1 = fr[7], c2 = fr[8];
  int k, l;
  for (k = 0; k < S->n4; k += 4)
    for (l = 0; l < 4; l++) {
      double dx = S->x[k + l], dy = S->y[k + l], dz = S->z[k + l];
      S->x[k + l] = (dx * a0 + dy * a1 + dz * a2) * s;
      S->y[k + l] = (dx * b0 + dy * b1 + dz * b2) * s;
      S->z[k + l] = (dx * c0 + dy * c1 + dz * c2) * 1.0;
    }
}

/* Weighted moments sum w X^a Y^b, 2 <= a+b <= 6, in mom[3..27] (moment
 * index (a+b)(a+b+1)/2 + b), and right-hand sides sum w X^a Y^b Z of the
 * 9 cubic-jet monomials, from the samples k0..k0+n4 (one block of
 * WG__CURV_CHUNK, or the last, padded one). Exactly the products and sums
 * of wg__curv_fit: each weighted monomial is its source monomial
 * (wg__curv_src) times X or Y, each sum runs in four lanes (sample k in
 * lane k % 4) added as (0 + 1) + (2 + 3) per block. */
WG__PRIV WG__CURV_INLINE void wg__curv_moments3(const wg__curv_samples *S,
                                                int k0, int n4, double *mom,
                                                double *rhs, int stride,
                                                const int weighted) {
  double acc[34][4];
  int k, l, q;
  memset(acc, 0, sizeof acc);
  for (k = k0; k < k0 + n4; k += 4)
    for (l = 0; l < 4; l++) {
      double x = S->x[k + l], y = S->y[k + l], z = S->z[k + l];
      double m0 = weighted ? S->w[k + l] : 1.0; /* times 1: exact */
      double m1 = m0 * x, m2 = m0 * y, m3 = m1 * x, m4 = m2 * x, m5 = m2 * y;
      double m6 = m3 * x, m7 = m4 * x, m8 = m5 * x, m9 = m5 * y;
      double m10 = m6 * x, m11 = m7 * x, m12 = m8 * x, m13 = m9 * x;
      double m14 = m9 * y, m15 = m10 * x, m16 = m11 * x, m17 = m12 * x;
      double m18 = m13 * x, m19 = m14 * x, m20 = m14 * y;
      acc[0][l] += m3;
      acc[1][l] += m4;
      acc[2][l] += m5;
      acc[3][l] += m6;
      acc[4][l] += m7;
      acc[5][l] += m8;
      acc[6][l] += m9;
      acc[7][l] += m10;
      acc[8][l] += m11;
      acc[9][l] += m12;
      acc[10][l] += m13;
      acc[11][l] += m14;
      acc[12][l] += m15;
      acc[13][l] += m16;
      acc[14][l] += m17;
      acc[15][l] += m18;
      acc[16][l] += m19;
      acc[17][l] += m20;
      acc[18][l] += m15 * x; /* degree 6 */
      acc[19][l] += m16 * x;
      acc[20][l] += m17 * x;
      acc[21][l] += m18 * x;
      acc[22][l] += m19 * x;
      acc[23][l] += m20 * x;
      acc[24][l] += m20 * y;
      acc[25][l] += m1 * z;
      acc[26][l] += m2 * z;
      acc[27][l] += m3 * z;
      acc[28][l] += m4 * z;
      acc[29][l] += m5 * z;
      acc[30][l] += m6 * z;
      acc[31][l] += m7 * z;
      acc[32][l] += m8 * z;
      acc[33][l] += m9 * z;
    }
  WG__CURV_UNROLL
  for (q = 0; q < 25; q++)
    mom[(q + 3) * stride] += (acc[q][0] + acc[q][1]) + (acc[q][2] + acc[q][3]);
  WG__CURV_UNROLL
  for (q = 0; q < 9; q++)
    rhs[q * stride] += (acc[25 + q][0] + acc[25 + q][1]) +
                       (acc[25 + q][2] + acc[25 + q][3]);
}

/* The same for the quadratic jet: moments of degree 2-4 in mom[3..14],
 * right-hand sides of its 5 monomials. */
WG__PRIV WG__CURV_INLINE void wg__curv_moments2(const wg__curv_samples *S,
                                                int k0, int n4, double *mom,
                                                double *rhs, int stride,
                                                const int weighted) {
  double acc[17][4];
  int k, l, q;
  memset(acc, 0, sizeof acc);
  for (k = k0; k < k0 + n4; k += 4)
    for (l = 0; l < 4; l++) {
      double x = S->x[k + l], y = S->y[k + l], z = S->z[k + l];
      double m0 = weighted ? S->w[k + l] : 1.0;
      double m1 = m0 * x, m2 = m0 * y, m3 = m1 * x, m4 = m2 * x, m5 = m2 * y;
      double m6 = m3 * x, m7 = m4 * x, m8 = m5 * x, m9 = m5 * y;
      acc[0][l] += m3;
      acc[1][l] += m4;
      acc[2][l] += m5;
      acc[3][l] += m6;
      acc[4][l] += m7;
      acc[5][l] += m8;
      acc[6][l] += m9;
      acc[7][l] += m6 * x; /* degree 4 */
      acc[8][l] += m7 * x;
      acc[9][l] += m8 * x;
      acc[10][l] += m9 * x;
      acc[11][l] += m9 * y;
      acc[12][l] += m1 * z;
      acc[13][l] += m2 * z;
      acc[14][l] += m3 * z;
      acc[15][l] += m4 * z;
      acc[16][l] += m5 * z;
    }
  WG__CURV_UNROLL
  for (q = 0; q < 12; q++)
    mom[(q + 3) * stride] += (acc[q][0] + acc[q][1]) + (acc[q][2] + acc[q][3]);
  WG__CURV_UNROLL
  for (q = 0; q < 5; q++)
    rhs[q * stride] += (acc[12 + q][0] + acc[12 + q][1]) +
                       (acc[12 + q][2] + acc[12 + q][3]);
}

/* Moments and right-hand sides of the vertex jet of the given degree
 * (3 or 2), weighted or not (unit weights: the same numbers), into
 * mom[q * stride], rhs[i * stride] (a lane of a batch). */
WG__PRIV void wg__curv_fast_moments(const wg__curv_samples *S, int degree,
                                    int weighted, double *mom, double *rhs,
                                    int stride) {
  int k0, i;
  WG__CURV_UNROLL
  for (i = 3; i < 28; i++) mom[i * stride] = 0;
  WG__CURV_UNROLL
  for (i = 0; i < 9; i++) rhs[i * stride] = 0;
  for (k0 = 0; k0 < S->n; k0 += WG__CURV_CHUNK) {
    int n4 = S->n4 - k0 < WG__CURV_CHUNK ? S->n4 - k0 : WG__CURV_CHUNK;
    if (degree == 3 && weighted)
      wg__curv_moments3(S, k0, n4, mom, rhs, stride, 1);
    else if (degree == 3)
      wg__curv_moments3(S, k0, n4, mom, rhs, stride, 0);
    else if (weighted)
      wg__curv_moments2(S, k0, n4, mom, rhs, stride, 1);
    else
      wg__curv_moments2(S, k0, n4, mom, rhs, stride, 0);
  }
}

/* ---- batches of vertex fits -------------------------------------------- */

/* The LDL^T of one small normal matrix is a chain of dependent operations
 * (each column needs the previous ones, each pivot a division), so on its
 * own it keeps the processor mostly waiting. The fast path therefore
 * collects the moments of WG__CURV_LANES vertices and factors and solves
 * their systems together, one vertex per vector lane: the operations of
 * each lane are exactly the scalar ones. */
#define WG__CURV_LANES 4

typedef struct wg__curv_batch {
  double mom[28][WG__CURV_LANES], rhs[9][WG__CURV_LANES]; /* lane-minor */
  double fr[WG__CURV_LANES][9], s[WG__CURV_LANES];
  int v[WG__CURV_LANES];
  unsigned char flags[WG__CURV_LANES];
  int n;
} wg__curv_batch;

/* wg__curv_ldlt (without the basic-solution branch) and the solves of
 * wg__curv_fit, for p known where it is inlined (the loops unroll), on
 * every lane: the same operations in the same order. y: right-hand sides
 * in, solutions out. ok[l] = 0 where a relative pivot is at or below
 * WG__CURV_PIVOT (wg__curv_fit would reject the fit) or a coefficient is
 * not finite; such a lane's numbers are meaningless. */
WG__PRIV WG__CURV_INLINE void wg__curv_solve_lanes(
    double mom[28][WG__CURV_LANES], double y[9][WG__CURV_LANES],
    int *ok, const int p) {
  double A[9][9][WG__CURV_LANES], t[9][WG__CURV_LANES];
  double d[WG__CURV_LANES], rel[WG__CURV_LANES], fin[WG__CURV_LANES];
  int i, j, k, l;
  for (l = 0; l < WG__CURV_LANES; l++) ok[l] = 1;
  WG__CURV_UNROLL
  for (i = 0; i < p; i++) { /* unknown i is monomial i + 1 */
    WG__CURV_UNROLL
    for (j = 0; j <= i; j++)
      for (l = 0; l < WG__CURV_LANES; l++)
        A[i][j][l] = mom[wg__curv_mom_of[i + 1][j + 1]][l];
  }
  WG__CURV_UNROLL
  for (j = 0; j < p; j++) {
    for (l = 0; l < WG__CURV_LANES; l++) d[l] = A[j][j][l];
    WG__CURV_UNROLL
    for (k = 0; k < j; k++)
      for (l = 0; l < WG__CURV_LANES; l++) {
        t[k][l] = A[j][k][l] * A[k][k][l]; /* L_jk D_k */
        d[l] -= A[j][k][l] * t[k][l];
      }
    for (l = 0; l < WG__CURV_LANES; l++) {
      rel[l] = A[j][j][l] > 0 ? d[l] / A[j][j][l] : 0.0;
      A[j][j][l] = d[l];
      d[l] = 1.0 / d[l]; /* one division per column */
    }
    for (l = 0; l < WG__CURV_LANES; l++) ok[l] &= rel[l] > WG__CURV_PIVOT;
    WG__CURV_UNROLL
    for (i = j + 1; i < p; i++) {
      double sl[WG__CURV_LANES];
      for (l = 0; l < WG__CURV_LANES; l++) sl[l] = A[i][j][l];
      WG__CURV_UNROLL
      for (k = 0; k < j; k++)
        for (l = 0; l < WG__CURV_LANES; l++) sl[l] -= A[i][k][l] * t[k][l];
      for (l = 0; l < WG__CURV_LANES; l++) A[i][j][l] = sl[l] * d[l];
    }
  }
  WG__CURV_UNROLL
  for (i = 0; i < p; i++) { /* L z = b */
    WG__CURV_UNROLL
    for (k = 0; k < i; k++)
      for (l = 0; l < WG__CURV_LANES; l++) y[i][l] -= A[i][k][l] * y[k][l];
  }
  WG__CURV_UNROLL
  for (i = 0; i < p; i++)
    for (l = 0; l < WG__CURV_LANES; l++) y[i][l] = y[i][l] / A[i][i][l];
  WG__CURV_UNROLL
  for (i = p - 1; i >= 0; i--) { /* L^T c = z */
    WG__CURV_UNROLL
    for (k = i + 1; k < p; k++)
      for (l = 0; l < WG__CURV_LANES; l++) y[i][l] -= A[k][i][l] * y[k][l];
  }
  for (l = 0; l < WG__CURV_LANES; l++) fin[l] = 0;
  WG__CURV_UNROLL
  for (i = 0; i < p; i++) /* NaN where a coefficient is not finite */
    for (l = 0; l < WG__CURV_LANES; l++) fin[l] += y[i][l] * 0.0;
  for (l = 0; l < WG__CURV_LANES; l++) ok[l] &= fin[l] == 0.0;
}

WG__PRIV void wg__curv_solve_lanes3(double mom[28][WG__CURV_LANES],
                                    double y[9][WG__CURV_LANES], int *ok) {
  wg__curv_solve_lanes(mom, y, ok, 9);
}

WG__PRIV void wg__curv_solve_lanes2(double mom[28][WG__CURV_LANES],
                                    double y[9][WG__CURV_LANES], int *ok) {
  wg__curv_solve_lanes(mom, y, ok, 5);
}

/* The fast path's share of the gathered vertex v (samples list[1..count),
 * initial normal n0): offsets, normal, frame, samples, moments, into the
 * next lane of b -- the steps of wg__curv_estimate and wg__curv_fit up to
 * the factorisation. Returns 0 (b unchanged) when the vertex must go the
 * general way. */
WG__PRIV int wg__curv_fast_setup(const wg__curv_ws *w, int v, const double *n0,
                                 unsigned char flags, wg__curv_batch *b) {
  const double *o = w->m->positions + 3 * v;
  wg__curv_samples S;
  double n[3], r2;
  int degree = w->cfg.degree, nk = w->count - 1, l = b->n;
  int weighted = w->cfg.weighting != WG_CURVATURE_WEIGHT_UNIFORM;
  if (nk > WG__CURV_FAST_MAX || nk < (degree == 3 ? 9 : 5) + 2) return 0;
  r2 = wg__curv_fast_offsets(w, o, 1, &S);
  if (!(r2 > 0) || !wg__curv_pick_normal(w, n0, o, r2, n)) return 0;
  wg__curv_frame(n, b->fr[l]);
  if (weighted)
    wg__curv_weights(S.x, S.y, S.z, w->cfg.weighting, 1.0 / r2, S.n, S.n4, S.w);
  b->s[l] = 1.0 / sqrt(r2);
  wg__curv_fast_frame(&S, b->fr[l], b->s[l]);
  wg__curv_fast_moments(&S, degree, weighted, &b->mom[0][l], &b->rhs[0][l],
                        WG__CURV_LANES);
  b->v[l] = v;
  b->flags[l] = flags;
  b->n++;
  return 1;
}

/* The fit with its fallbacks around the gathered neighbourhood (the seed
 * vertices and `levels` rings around them in the list; samples from index
 * `first`): grow ring by ring while the samples are too few or the fit is
 * ill conditioned, then lower the degree, then regularise. One fit in the
 * frame of the initial normal suffices: the curvatures are those of the
 * fitted graph including its gradient, so a tilted frame does not bias
 * them (measured: a second fit in the fitted normal's frame changes the
 * errors by less than 1%, docs/curvature.md). */
WG__PRIV unsigned char wg__curv_estimate(wg__curv_ws *w, const double *o,
                                         const double *n0, int first,
                                         int constant, int levels,
                                         wg__curv_pt *r) {
  unsigned char flags = 0;
  double fr[9], n[3], r2 = wg__curv_spread(w, o, first);
  wg__curv_jet jet;
  int deg, done = 0, base = levels;
  if (!wg__curv_pick_normal(w, n0, o, r2, n)) flags |= WG_CURVATURE_DEGENERATE;
  wg__curv_frame(n, fr);
  if (!(r2 > 0)) { /* every sample on the centre */
    wg__curv_flat(fr, r);
    return (unsigned char)(flags | WG_CURVATURE_DEGENERATE);
  }
  /* the requested degree, then degree 2, each from the base neighbourhood
   * grown ring by ring until the fit is well conditioned */
  for (deg = w->cfg.degree; deg >= 2 && !done; deg--) {
    int p = (constant ? 1 : 0) + wg__curv_terms(deg), grew = 0;
    if (deg < w->cfg.degree) {
      flags |= WG_CURVATURE_DEGENERATE;
      wg__curv_truncate(w, base);
      levels = base;
      r2 = wg__curv_spread(w, o, first);
    }
    for (;;) {
      if (w->count - first >= p + 2 &&
          wg__curv_fit(w, o, fr, r2, first, deg, constant, 0, &jet)) {
        done = 1;
        if (grew) flags |= WG_CURVATURE_GREW;
        break;
      }
      if (levels >= base + WG__CURV_GROW || wg__curv_grow(w) == 0) break;
      levels++;
      grew = 1;
      r2 = wg__curv_spread(w, o, first);
    }
  }
  if (!done) { /* last resort on the base neighbourhood */
    flags |= WG_CURVATURE_DEGENERATE;
    wg__curv_truncate(w, base);
    r2 = wg__curv_spread(w, o, first);
    if (!(r2 > 0)) {
      wg__curv_flat(fr, r);
      return flags;
    }
    wg__curv_align_frame(w, o, first, fr);
    wg__curv_fit(w, o, fr, r2, first, 2, constant, 1, &jet);
    if (!wg__isfinite(jet.fx + jet.fy + jet.fxx + jet.fxy + jet.fyy)) {
      wg__curv_flat(fr, r);
      return flags;
    }
  }
  wg__curv_monge(fr, &jet, r);
  if (!wg__isfinite(r->k1 + r->k2 + r->d1[0] + r->d1[1] + r->d1[2] +
                    r->n[0] + r->n[1] + r->n[2])) {
    wg__curv_flat(fr, r);
    flags |= WG_CURVATURE_DEGENERATE;
  }
  return flags;
}

/* The ring (0 = the seed) of the first boundary vertex gathered, or -1. */
WG__PRIV int wg__curv_boundary_level(const wg__curv_ws *w) {
  int k, r = 0;
  for (k = 0; k < w->count; k++) {
    while (r < w->nlev && k >= w->lev_count[r]) r++;
    if (w->bnd[w->list[k]]) return r;
  }
  return -1;
}

/* Gathers the neighbourhood of v: the vertex, its rings (one more at a
 * boundary), the corner normal into n0; *levels = rings gathered.
 * Returns the flags so far. */
WG__PRIV unsigned char wg__curv_gather_vertex(wg__curv_ws *w, int v, double *n0,
                                              int *levels) {
  unsigned char flags = w->bnd[v] ? WG_CURVATURE_BOUNDARY : 0;
  int lv = 0;
  n0[0] = n0[1] = n0[2] = 0;
  wg__curv_begin(w);
  wg__curv_add(w, v);
  if (wg__curv_grow_n(w, n0) > 0) lv++; /* and the corner normal */
  while (lv > 0 && lv < w->cfg.rings && wg__curv_grow(w) > 0) lv++;
  /* a one-sided neighbourhood needs rings more to hold as many rows of
   * samples across the boundary as the fit has degree + 1: rings + L + 1
   * rows when the boundary is met at ring L. Degree 2 and 3: one ring more
   * at a boundary vertex (L = 0); degree 4: degree - rings - L more */
  if (lv == w->cfg.rings) {
    int extra = w->bnd[v] ? 1 : 0;
    if (w->cfg.degree > 3) {
      int L = wg__curv_boundary_level(w);
      extra = L >= 0 ? w->cfg.degree - w->cfg.rings - L : 0;
    }
    while (extra-- > 0 && wg__curv_grow(w) > 0) {
      lv++;
      flags |= WG_CURVATURE_GREW;
    }
  }
  *levels = lv;
  return flags;
}

/* The general estimate of the gathered vertex v. */
WG__PRIV unsigned char wg__curv_vertex_gathered(wg__curv_ws *w, int v,
                                                const double *n0, int levels,
                                                unsigned char flags,
                                                wg__curv_pt *r) {
  if (w->count == 1) { /* isolated vertex */
    double fr[9], z[3] = {0, 0, 1};
    wg__curv_frame(z, fr);
    wg__curv_flat(fr, r);
    return (unsigned char)(flags | WG_CURVATURE_DEGENERATE);
  }
  return (unsigned char)(flags | wg__curv_estimate(w, w->m->positions + 3 * v,
                                                   n0, 1, 0, levels, r));
}

/* Vertex v by the general code alone. */
WG__PRIV unsigned char wg__curv_vertex(wg__curv_ws *w, int v, wg__curv_pt *r) {
  double n0[3];
  int levels;
  unsigned char flags = wg__curv_gather_vertex(w, v, n0, &levels);
  return wg__curv_vertex_gathered(w, v, n0, levels, flags, r);
}

WG__PRIV unsigned char wg__curv_face(wg__curv_ws *w, int f, wg__curv_pt *r) {
  const wg_mesh *m = w->m;
  const double *P = m->positions;
  int c0 = m->face_offsets[f], nc = m->face_offsets[f + 1] - c0, c;
  int levels = 0, rings = w->cfg.rings > 1 ? w->cfg.rings - 1 : 1;
  unsigned char flags = 0;
  double o[3] = {0, 0, 0}, an[3] = {0, 0, 0};
  wg__curv_begin(w);
  for (c = 0; c < nc; c++) {
    int v = m->face_vertices[c0 + c];
    const double *a = P + 3 * v;
    const double *b = P + 3 * m->face_vertices[c0 + (c + 1) % nc];
    double x[3];
    wg__curv_add(w, v);
    if (w->bnd[v]) flags |= WG_CURVATURE_BOUNDARY;
    o[0] += a[0];
    o[1] += a[1];
    o[2] += a[2];
    wg__cross3(x, a, b); /* Newell: area vector of the polygon */
    an[0] += x[0];
    an[1] += x[1];
    an[2] += x[2];
  }
  o[0] /= nc;
  o[1] /= nc;
  o[2] /= nc;
  while (levels < rings && wg__curv_grow(w) > 0) levels++;
  /* as at a boundary vertex: a one-sided neighbourhood needs one ring more
   * to hold degree + 1 rows of samples across the boundary (without it a
   * boundary face's cubic was fitted to 3 rows: k1 0.61 for 0.18 on a
   * hyperbolic paraboloid) */
  if ((flags & WG_CURVATURE_BOUNDARY) && levels == rings) {
    int extra = w->cfg.degree > 3 ? 2 : 1;
    while (extra-- > 0 && wg__curv_grow(w) > 0) {
      levels++;
      flags |= WG_CURVATURE_GREW;
    }
  }
  return (unsigned char)(flags | wg__curv_estimate(w, o, an, 0, 1, levels, r));
}

/* ---- results --------------------------------------------------------------- */

WGDEF void wg_curvature_free(wg_curvature *c) {
  wg_allocator a;
  if (!c) return;
  a = c->allocator;
  wg__free(&a, c->k1);
  wg__free(&a, c->k2);
  wg__free(&a, c->H);
  wg__free(&a, c->K);
  wg__free(&a, c->d1);
  wg__free(&a, c->d2);
  wg__free(&a, c->normal);
  wg__free(&a, c->mean_k1);
  wg__free(&a, c->mean_k2);
  wg__free(&a, c->flags);
  wg__free(&a, c);
}

WG__PRIV wg_status wg__curv_alloc_result(const wg_allocator *a, int count,
                                         int faces, wg_curvature **out,
                                         wg_error *err) {
  wg_curvature *c = WG__CALLOC(a, wg_curvature, 1);
  size_t n = (size_t)count, n3;
  if (!wg__mul_size(n, 3, &n3))
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1, "curvature: too many elements");
  if (!c) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "curvature: out of memory");
  c->allocator = *a;
  c->count = count;
  c->k1 = WG__ALLOC(a, double, n);
  c->k2 = WG__ALLOC(a, double, n);
  c->H = WG__ALLOC(a, double, n);
  c->K = WG__ALLOC(a, double, n);
  c->d1 = WG__ALLOC(a, double, n3);
  c->d2 = WG__ALLOC(a, double, n3);
  c->normal = WG__ALLOC(a, double, n3);
  c->flags = WG__CALLOC(a, unsigned char, n);
  if (faces) {
    c->mean_k1 = WG__ALLOC(a, double, n);
    c->mean_k2 = WG__ALLOC(a, double, n);
  }
  if (!c->k1 || !c->k2 || !c->H || !c->K || !c->d1 || !c->d2 || !c->normal ||
      !c->flags || (faces && (!c->mean_k1 || !c->mean_k2))) {
    wg_curvature_free(c);
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "curvature: out of memory");
  }
  *out = c;
  return WG_OK;
}

WG__PRIV void wg__curv_store(wg_curvature *c, int i, const wg__curv_pt *r,
                             unsigned char flags) {
  int k;
  c->k1[i] = r->k1;
  c->k2[i] = r->k2;
  c->H[i] = 0.5 * (r->k1 + r->k2);
  c->K[i] = r->k1 * r->k2;
  for (k = 0; k < 3; k++) {
    c->d1[3 * i + k] = r->d1[k];
    c->d2[3 * i + k] = r->d2[k];
    c->normal[3 * i + k] = r->n[k];
  }
  c->flags[i] = flags;
}

/* Checks shared by both entry points. */
WG__PRIV wg_status wg__curv_check_mesh(const wg_mesh *m, wg_error *err) {
  int v;
  if (m->num_vertices < 0 || m->num_faces < 0 ||
      (m->num_vertices > 0 && (!m->positions || !m->vertex_halfedge)) ||
      !m->face_offsets ||
      (m->num_faces > 0 && (!m->face_vertices || !m->he_face ||
                            !m->he_next || !m->he_prev || !m->he_twin)))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "curvature: mesh arrays or connectivity missing (make "
                    "the mesh with wg_mesh_create)");
  for (v = 0; v < 3 * m->num_vertices; v++)
    if (!wg__isfinite(m->positions[v]))
      return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, v / 3,
                      "curvature: vertex %d has a NaN or infinite coordinate",
                      v / 3);
  return WG_OK;
}

/* Checks and options shared by the entry points; out: the result
 * pointer of the allocating ones, or NULL (the _into ones check c). */
WG__PRIV wg_status wg__curv_begin_call(const wg_mesh *m,
                                       const wg_curvature_options *o,
                                       const void *out, wg__curv_cfg *cfg,
                                       wg_allocator *a, wg_error *err) {
  wg_status s;
  wg__clear_error(err);
  if (!m || !out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "curvature: mesh and result must not be NULL");
  s = wg__curvature_resolve_options(o, cfg, a, err);
  if (s != WG_OK) return s;
  return wg__curv_check_mesh(m, err);
}

/* Where the vertex estimates of a pass go: a result, or the k1, k2 pairs
 * the face means need. */
typedef struct wg__curv_sink {
  wg_curvature *c;
  double *vk;
} wg__curv_sink;

WG__PRIV void wg__curv_put(wg__curv_sink *out, int v, const wg__curv_pt *r,
                           unsigned char flags) {
  if (out->c) {
    wg__curv_store(out->c, v, r, flags);
  } else {
    out->vk[2 * v] = r->k1;
    out->vk[2 * v + 1] = r->k2;
  }
}

/* Solves the batch and puts its vertices out: the jet and the Monge form
 * as wg__curv_fit and wg__curv_estimate make them; a lane whose fit
 * wg__curv_fit would reject, or whose result is not finite, is done again
 * by the general code (its neighbourhood gathered anew). */
WG__PRIV void wg__curv_flush(wg__curv_ws *w, wg__curv_batch *b,
                             wg__curv_sink *out) {
  int ok[WG__CURV_LANES], l;
  if (b->n == 0) return;
  for (l = b->n; l < WG__CURV_LANES; l++) { /* idle lanes: a copy of lane 0 */
    int q;
    for (q = 3; q < 28; q++) b->mom[q][l] = b->mom[q][0];
    for (q = 0; q < 9; q++) b->rhs[q][l] = b->rhs[q][0];
  }
  if (w->cfg.degree == 3)
    wg__curv_solve_lanes3(b->mom, b->rhs, ok);
  else
    wg__curv_solve_lanes2(b->mom, b->rhs, ok);
  for (l = 0; l < b->n; l++) {
    double s = b->s[l];
    wg__curv_jet jet;
    wg__curv_pt r;
    unsigned char flags = b->flags[l];
    jet.f = 0.0;
    jet.fx = s * b->rhs[0][l];
    jet.fy = s * b->rhs[1][l];
    jet.fxx = 2.0 * s * s * b->rhs[2][l];
    jet.fxy = s * s * b->rhs[3][l];
    jet.fyy = 2.0 * s * s * b->rhs[4][l];
    if (ok[l]) wg__curv_monge(b->fr[l], &jet, &r);
    if (!ok[l] || !wg__isfinite(r.k1 + r.k2 + r.d1[0] + r.d1[1] + r.d1[2] +
                                r.n[0] + r.n[1] + r.n[2]))
      flags = wg__curv_vertex(w, b->v[l], &r);
    wg__curv_put(out, b->v[l], &r, flags);
  }
  b->n = 0;
}

/* Every vertex of the mesh into out: the fast path in batches where it
 * applies (unless general_fit), the general code elsewhere. */
WG__PRIV void wg__curv_vertices_pass(wg__curv_ws *w, wg__curv_sink *out) {
  wg__curv_batch b;
  wg__curv_pt r;
  int v, fast = !w->cfg.general_fit && w->cfg.degree <= 3;
  b.n = 0;
  for (v = 0; v < w->m->num_vertices; v++) {
    double n0[3];
    int levels;
    unsigned char flags = wg__curv_gather_vertex(w, v, n0, &levels);
    if (fast && w->count > 1 && wg__curv_fast_setup(w, v, n0, flags, &b)) {
      if (b.n == WG__CURV_LANES) wg__curv_flush(w, &b, out);
      continue;
    }
    wg__curv_put(out, v, &r,
                 wg__curv_vertex_gathered(w, v, n0, levels, flags, &r));
  }
  wg__curv_flush(w, &b, out);
}

/* Every vertex of m into c (count == num_vertices); allocates only the
 * workspace. */
WG__PRIV wg_status wg__curv_fill_vertices(const wg_mesh *m,
                                          const wg__curv_cfg *cfg,
                                          const wg_allocator *a,
                                          wg_curvature *c, wg_error *err) {
  wg__curv_ws w;
  wg__curv_sink out;
  wg_status s = wg__curv_ws_init(&w, m, cfg, a, err);
  if (s != WG_OK) return s;
  out.c = c;
  out.vk = NULL;
  wg__curv_vertices_pass(&w, &out);
  wg__curv_ws_free(&w, a);
  return WG_OK;
}

/* Every face of m into c (count == num_faces, mean arrays present). */
WG__PRIV wg_status wg__curv_fill_faces(const wg_mesh *m,
                                       const wg__curv_cfg *cfg,
                                       const wg_allocator *a, wg_curvature *c,
                                       wg_error *err) {
  wg__curv_ws w;
  wg__curv_pt r;
  wg__curv_sink out;
  double *vk = WG__ALLOC(a, double, 2 * (size_t)m->num_vertices);
  wg_status s;
  int f, k;
  if (!vk)
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "curvature: out of memory");
  s = wg__curv_ws_init(&w, m, cfg, a, err);
  if (s != WG_OK) {
    wg__free(a, vk);
    return s;
  }
  out.c = NULL;
  out.vk = vk;
  wg__curv_vertices_pass(&w, &out);
  for (f = 0; f < m->num_faces; f++) {
    int c0 = m->face_offsets[f], nc = m->face_offsets[f + 1] - c0;
    double s1 = 0, s2 = 0;
    wg__curv_store(c, f, &r, wg__curv_face(&w, f, &r));
    for (k = 0; k < nc; k++) {
      s1 += vk[2 * m->face_vertices[c0 + k]];
      s2 += vk[2 * m->face_vertices[c0 + k] + 1];
    }
    c->mean_k1[f] = nc > 0 ? s1 / nc : 0.0;
    c->mean_k2[f] = nc > 0 ? s2 / nc : 0.0;
  }
  wg__curv_ws_free(&w, a);
  wg__free(a, vk);
  return WG_OK;
}

/* A fresh result for the vertices (faces = 0) or the faces of m. */
WG__PRIV wg_status wg__curv_new(const wg_mesh *m, const wg_curvature_options *o,
                                int faces, wg_curvature **out, wg_error *err) {
  wg__curv_cfg cfg;
  wg_allocator a;
  wg_curvature *c = NULL;
  wg_status s = wg__curv_begin_call(m, o, out, &cfg, &a, err);
  if (s != WG_OK) return s;
  s = wg__curv_alloc_result(&a, faces ? m->num_faces : m->num_vertices, faces,
                            &c, err);
  if (s != WG_OK) return s;
  s = faces ? wg__curv_fill_faces(m, &cfg, &a, c, err)
            : wg__curv_fill_vertices(m, &cfg, &a, c, err);
  if (s != WG_OK) {
    wg_curvature_free(c);
    return s;
  }
  *out = c;
  return WG_OK;
}

WGDEF wg_status wg_curvature_vertices(const wg_mesh *m,
                                      const wg_curvature_options *o,
                                      wg_curvature **out, wg_error *err) {
  return wg__curv_new(m, o, 0, out, err);
}

WGDEF wg_status wg_curvature_faces(const wg_mesh *m,
                                   const wg_curvature_options *o,
                                   wg_curvature **out, wg_error *err) {
  return wg__curv_new(m, o, 1, out, err);
}

/* c fits m for an _into call: the size and kind, and its arrays. */
WG__PRIV wg_status wg__curv_check_into(const wg_mesh *m, const wg_curvature *c,
                                       int faces, wg_error *err) {
  int n = faces ? m->num_faces : m->num_vertices;
  if (c->count != n)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "curvature: result holds %d %s, the mesh has %d",
                    c->count, faces ? "faces" : "vertices", n);
  if (faces != (c->mean_k1 != NULL))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "curvature: result is a %s result, not a %s one",
                    faces ? "vertex" : "face", faces ? "face" : "vertex");
  if (!c->k1 || !c->k2 || !c->H || !c->K || !c->d1 || !c->d2 || !c->normal ||
      !c->flags || (faces && !c->mean_k2))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "curvature: result arrays missing");
  return WG_OK;
}

WGDEF wg_status wg_curvature_vertices_into(const wg_mesh *m,
                                           const wg_curvature_options *o,
                                           wg_curvature *c, wg_error *err) {
  wg__curv_cfg cfg;
  wg_allocator a;
  wg_status s = wg__curv_begin_call(m, o, c, &cfg, &a, err);
  if (s == WG_OK) s = wg__curv_check_into(m, c, 0, err);
  if (s == WG_OK) s = wg__curv_fill_vertices(m, &cfg, &a, c, err);
  return s;
}

WGDEF wg_status wg_curvature_faces_into(const wg_mesh *m,
                                        const wg_curvature_options *o,
                                        wg_curvature *c, wg_error *err) {
  wg__curv_cfg cfg;
  wg_allocator a;
  wg_status s = wg__curv_begin_call(m, o, c, &cfg, &a, err);
  if (s == WG_OK) s = wg__curv_check_into(m, c, 1, err);
  if (s == WG_OK) s = wg__curv_fill_faces(m, &cfg, &a, c, err);
  return s;
}
/* WG-SECTION curvature implementation END */

/* ==========================================================================
 * 6. isometry (implementation)
 * ========================================================================== */

/* WG-SECTION isometry implementation BEGIN */

/* ---- residual blocks ------------------------------------------------------
 * Jiang et al. 2020 (ACM TOG 39(4) 128), Sec. 3 (PAPER.md Sec. 3.2, eqs.
 * 2-3): a quad keeps its diagonal lengths and the angle between its
 * diagonals. All constraints are quadratic, so their Jacobians are exact
 * and cheap. Variables: 3 per vertex (xyz). */

typedef struct wg__bend_quad {
  double d13, d24, dot; /* reference |v1-v3|^2, |v2-v4|^2, (v1-v3).(v2-v4) */
  double scale;         /* isometry weight / L2 */
  double e[4];          /* reference |v1-v2|^2, |v2-v3|^2, |v3-v4|^2,
                           |v4-v1|^2 (the edge block) */
  double edge_scale;    /* edge weight / L2 */
} wg__bend_quad;

/* r = scale * (|x1-x3|^2 - d13, |x2-x4|^2 - d24, (x1-x3).(x2-x4) - dot) */
WG__PRIV int wg__bend_eval_quad(const double *xb, double *r, double *jac,
                                void *user) {
  const wg__bend_quad *q = (const wg__bend_quad *)user;
  double a[3], b[3], s = q->scale;
  int k;
  wg__sub3(a, xb, xb + 6);
  wg__sub3(b, xb + 3, xb + 9);
  r[0] = s * (wg__dot3(a, a) - q->d13);
  r[1] = s * (wg__dot3(b, b) - q->d24);
  r[2] = s * (wg__dot3(a, b) - q->dot);
  if (jac) {
    memset(jac, 0, 36 * sizeof(double));
    for (k = 0; k < 3; k++) {
      jac[k] = 2.0 * s * a[k]; /* row 0: d/dx1, d/dx3 */
      jac[6 + k] = -2.0 * s * a[k];
      jac[12 + 3 + k] = 2.0 * s * b[k]; /* row 1: d/dx2, d/dx4 */
      jac[12 + 9 + k] = -2.0 * s * b[k];
      jac[24 + k] = s * b[k]; /* row 2: a.b */
      jac[24 + 6 + k] = -s * b[k];
      jac[24 + 3 + k] = s * a[k];
      jac[24 + 9 + k] = -s * a[k];
    }
  }
  return 0;
}

/* Edge lengths of a quad, a regulariser beside Jiang's constraints: the
 * diagonals v1v3 and v2v4 join vertices of the same parity (i + j on a
 * grid), so the two diagonal half-lattices are tied only by the angle
 * and can drift apart in a smooth offset field (the checkerboard modes
 * Jiang et al. 2020, Sec. 3, control with fairness). An edge joins the
 * two. Like the diagonals, the edges of a sampled smooth isometry keep
 * their lengths to O(h^2) (chord against arc), so the term is consistent;
 * it is the membrane term of discrete shells (Grinspun et al. 2003).
 * r_k = edge_scale * (|x_k - x_k+1|^2 - e_k), k = 0..3 around the quad. */
WG__PRIV int wg__bend_eval_edges(const double *xb, double *r, double *jac,
                                 void *user) {
  const wg__bend_quad *q = (const wg__bend_quad *)user;
  double d[3], s = q->edge_scale;
  int k, i, j;
  if (jac) memset(jac, 0, 48 * sizeof(double));
  for (k = 0; k < 4; k++) {
    int a = k, b = (k + 1) & 3;
    wg__sub3(d, xb + 3 * a, xb + 3 * b);
    r[k] = s * (wg__dot3(d, d) - q->e[k]);
    if (!jac) continue;
    for (i = 0; i < 3; i++) {
      j = 12 * k;
      jac[j + 3 * a + i] = 2.0 * s * d[i];
      jac[j + 3 * b + i] = -2.0 * s * d[i];
    }
  }
  return 0;
}

/* Arc-length residuals (wg_bend_options.arc_length). A chord c across an
 * arc s of a curve of curvature k is c = 2 sin(k s / 2) / k, so
 * s^2 = c^2 (1 + k^2 c^2 / 12) + O(c^6) with k at the chord's midpoint.
 * An isometry keeps the length of every curve on the surface, so it keeps
 * S = c^2 (1 + k^2 c^2 / 12) to O(h^6) where it changes the chord's c^2
 * at O(h^4) (the normal curvature changes): the discrete constraints of a
 * sampled smooth isometry become consistent two orders higher. k^2 is a
 * combination sum cf_t k_t^2 of Menger curvatures k = 4 area / (product
 * of the sides) of mesh triples on the polyline through the chord or on
 * parallel ones (wg__bend_arc_stencil places them). */
#define WG__ARC_MAXV 11 /* the chord's 2 vertices + 3 triples */

typedef struct wg__bend_arc {
  double ref;          /* S at the reference */
  double scale;        /* isometry weight / L2 */
  int nv, nt;          /* block vertices (the chord's first), samples */
  int t[3][3];         /* the samples' triples, as block vertex indices */
  double cf[3];
} wg__bend_arc;

/* k^2 = 4 |u x v|^2 / (|u|^2 |v|^2 |w|^2), u = b - a, v = c - b,
 * w = c - a (Menger's curvature of three points, squared); with g its
 * gradient by a, b, c (9 doubles), from d|u x v|^2 = 2 du.(v x n) +
 * 2 dv.(n x u), n = u x v. 0 when two points coincide. */
WG__PRIV double wg__menger2(const double *a, const double *b, const double *c,
                            double *g) {
  double u[3], v[3], w[3], n[3], t1[3], t2[3], lu, lv, lw, den, k2;
  int i;
  wg__sub3(u, b, a);
  wg__sub3(v, c, b);
  wg__sub3(w, c, a);
  wg__cross3(n, u, v);
  lu = wg__dot3(u, u);
  lv = wg__dot3(v, v);
  lw = wg__dot3(w, w);
  den = lu * lv * lw;
  if (g) memset(g, 0, 9 * sizeof(double));
  if (!(den > 0.0)) return 0.0;
  k2 = 4.0 * wg__dot3(n, n) / den;
  if (!g) return k2;
  wg__cross3(t1, v, n);
  wg__cross3(t2, n, u);
  for (i = 0; i < 3; i++) {
    double gu = 8.0 * t1[i] / den - 2.0 * k2 * u[i] / lu;
    double gv = 8.0 * t2[i] / den - 2.0 * k2 * v[i] / lv;
    double gw = -2.0 * k2 * w[i] / lw;
    g[i] = -gu - gw;
    g[3 + i] = gu - gv;
    g[6 + i] = gv + gw;
  }
  return k2;
}

/* S of the block's chord (vertices 0 and 1); with g (3 per block vertex,
 * zeroed by the caller) its gradient: dS = (1 + k2 c^2/6) dc^2 +
 * (c^4/12) dk2. */
WG__PRIV double wg__bend_arc_value(const wg__bend_arc *a, const double *xb,
                                   double *g) {
  double d[3], c2, k2 = 0.0, gk[3 * WG__ARC_MAXV], gm[9], f;
  int t, i, j;
  wg__sub3(d, xb, xb + 3);
  c2 = wg__dot3(d, d);
  if (g) memset(gk, 0, sizeof gk);
  for (t = 0; t < a->nt; t++) {
    const int *q = a->t[t];
    k2 += a->cf[t] * wg__menger2(xb + 3 * q[0], xb + 3 * q[1],
                                 xb + 3 * q[2], g ? gm : NULL);
    if (g)
      for (j = 0; j < 3; j++)
        for (i = 0; i < 3; i++) gk[3 * q[j] + i] += a->cf[t] * gm[3 * j + i];
  }
  if (g) {
    f = 2.0 * (1.0 + k2 * c2 / 6.0);
    for (i = 0; i < 3; i++) {
      g[i] += f * d[i];
      g[3 + i] -= f * d[i];
    }
    for (i = 0; i < 3 * a->nv; i++) g[i] += c2 * c2 / 12.0 * gk[i];
  }
  return c2 * (1.0 + k2 * c2 / 12.0);
}

/* r = scale * (S(x) - S(reference)) */
WG__PRIV int wg__bend_eval_arc(const double *xb, double *r, double *jac,
                               void *user) {
  const wg__bend_arc *a = (const wg__bend_arc *)user;
  double s = a->scale;
  int i;
  if (jac) memset(jac, 0, (size_t)(3 * a->nv) * sizeof(double));
  r[0] = s * (wg__bend_arc_value(a, xb, jac) - a->ref);
  if (jac)
    for (i = 0; i < 3 * a->nv; i++) jac[i] *= s;
  return 0;
}

/* A face with m != 4 corners keeps all m(m-1)/2 squared pairwise
 * distances (a point set is determined up to a rigid motion by them). */
typedef struct wg__bend_poly {
  int m;
  const double *d2; /* reference squared distances, pairs i<j in order */
  double scale;     /* isometry weight / L2 */
} wg__bend_poly;

WG__PRIV int wg__bend_eval_poly(const double *xb, double *r, double *jac,
                                void *user) {
  const wg__bend_poly *p = (const wg__bend_poly *)user;
  int m = p->m, nv = 3 * p->m, i, j, k, row = 0;
  if (jac) memset(jac, 0, (size_t)(nv * m * (m - 1) / 2) * sizeof(double));
  for (i = 0; i < m; i++)
    for (j = i + 1; j < m; j++, row++) {
      double d[3];
      wg__sub3(d, xb + 3 * i, xb + 3 * j);
      r[row] = p->scale * (wg__dot3(d, d) - p->d2[row]);
      if (jac)
        for (k = 0; k < 3; k++) {
          jac[row * nv + 3 * i + k] = 2.0 * p->scale * d[k];
          jac[row * nv + 3 * j + k] = -2.0 * p->scale * d[k];
        }
    }
  return 0;
}

/* Soft handle or closeness to a point: r = scale * (x - target). */
typedef struct wg__bend_point {
  double target[3];
  double scale; /* weight / length scale */
} wg__bend_point;

WG__PRIV int wg__bend_eval_point(const double *xb, double *r, double *jac,
                                 void *user) {
  const wg__bend_point *p = (const wg__bend_point *)user;
  int k;
  for (k = 0; k < 3; k++) r[k] = p->scale * (xb[k] - p->target[k]);
  if (jac) {
    memset(jac, 0, 9 * sizeof(double));
    jac[0] = jac[4] = jac[8] = p->scale;
  }
  return 0;
}

/* Fairness along a polyline a-v-b: r = scale * (x_a - 2 x_v + x_b), the
 * second difference (Jiang et al. 2020 use it to regularise the
 * underdetermined bending). user: the current scale (weight / length). */
WG__PRIV int wg__bend_eval_fair(const double *xb, double *r, double *jac,
                                void *user) {
  double s = *(const double *)user;
  int k;
  for (k = 0; k < 3; k++) r[k] = s * (xb[k] - 2.0 * xb[3 + k] + xb[6 + k]);
  if (jac) {
    memset(jac, 0, 27 * sizeof(double));
    for (k = 0; k < 3; k++) {
      jac[k * 9 + k] = s;
      jac[k * 9 + 3 + k] = -2.0 * s;
      jac[k * 9 + 6 + k] = s;
    }
  }
  return 0;
}

/* Closeness to a surface given by a projection: r = scale*(x - P(x)).
 * The solver differentiates it by finite differences (P is the user's). */
typedef struct wg__bend_project {
  wg_bend_project_fn fn;
  void *user;
  double scale;
} wg__bend_project;

WG__PRIV int wg__bend_eval_project(const double *xb, double *r, double *jac,
                                   void *user) {
  const wg__bend_project *p = (const wg__bend_project *)user;
  double q[3];
  int k;
  (void)jac;
  q[0] = q[1] = q[2] = 0.0;
  p->fn(xb, p->user, q);
  for (k = 0; k < 3; k++) {
    if (!wg__isfinite(q[k])) return 1;
    r[k] = p->scale * (xb[k] - q[k]);
  }
  return 0;
}

/* Fairness polylines through v, from the ordered one-ring: a vertex of
 * valence 4 inside the mesh carries two (across opposite edges), a vertex
 * of valence 3 on the boundary carries the boundary polyline, which goes
 * straight on there. Writes up to 2 triples (a, v, b) into tri[6]; returns
 * how many. */
WG__PRIV int wg__bend_vertex_triples(const wg_mesh *m, int v, int *tri) {
  int nb[5], n = wg_mesh_vertex_ring(m, v, nb, 5);
  int boundary = wg_mesh_vertex_is_boundary(m, v);
  if (!boundary && n == 4) {
    tri[0] = nb[0]; tri[1] = v; tri[2] = nb[2];
    tri[3] = nb[1]; tri[4] = v; tri[5] = nb[3];
    return 2;
  }
  if (boundary && n == 3) {
    tri[0] = nb[0]; tri[1] = v; tri[2] = nb[2];
    return 1;
  }
  return 0;
}

/* ---- arc stencils: the polylines through a chord ----------------------- */

/* The vertex after v on the polyline u -> v going straight on through v
 * (the fairness polylines: v of valence 4 inside, or of valence 3 on the
 * boundary along the boundary), or -1. */
WG__PRIV int wg__bend_straight_on(const wg_mesh *m, int u, int v) {
  int nb[5], n = wg_mesh_vertex_ring(m, v, nb, 5), k;
  int boundary = wg_mesh_vertex_is_boundary(m, v);
  if (!(n == 4 && !boundary) && !(n == 3 && boundary)) return -1;
  for (k = 0; k < n && nb[k] != u; k++) {
  }
  if (k == n) return -1;
  if (!boundary) return nb[(k + 2) & 3];
  return k == 0 ? nb[2] : k == 2 ? nb[0] : -1;
}

/* h: the corner half-edge of X in a quad, Y the corner opposite X there.
 * The diagonal polyline Y -> X goes on to Z, the corner opposite X in the
 * quad across X (X inside, of valence 4); returns Z's corner half-edge in
 * that quad, or -1. */
WG__PRIV int wg__bend_diag_step(const wg_mesh *m, int h) {
  int x = m->face_vertices[h], g;
  if (wg_mesh_face_size(m, m->he_face[h]) != 4 ||
      wg_mesh_vertex_is_boundary(m, x) || wg_mesh_vertex_valence(m, x) != 4)
    return -1;
  g = wg__mesh_rotate_ccw(m, wg__mesh_rotate_ccw(m, h));
  if (g < 0 || wg_mesh_face_size(m, m->he_face[g]) != 4) return -1;
  return m->he_next[m->he_next[g]];
}

WG__PRIV int wg__bend_corner_vertex(const wg_mesh *m, int h) {
  return h < 0 ? -1 : m->face_vertices[h];
}

/* A stencil under construction: the block's vertices and its samples. */
typedef struct wg__bend_stencil {
  int v[WG__ARC_MAXV];
  wg__bend_arc *a;
} wg__bend_stencil;

WG__PRIV int wg__bend_stencil_vertex(wg__bend_stencil *s, int id) {
  int k;
  for (k = 0; k < s->a->nv; k++)
    if (s->v[k] == id) return k;
  s->v[s->a->nv] = id;
  return s->a->nv++;
}

/* Add the sample cf * k^2 of the triple p, q, r (distinct vertices, the
 * caller checks); returns 1. */
WG__PRIV int wg__bend_stencil_sample(wg__bend_stencil *s, int p, int q,
                                     int r, double cf) {
  int t = s->a->nt++;
  s->a->t[t][0] = wg__bend_stencil_vertex(s, p);
  s->a->t[t][1] = wg__bend_stencil_vertex(s, q);
  s->a->t[t][2] = wg__bend_stencil_vertex(s, r);
  s->a->cf[t] = cf;
  return 1;
}

WG__PRIV int wg__bend_distinct3(int p, int q, int r) {
  return p >= 0 && q >= 0 && r >= 0 && p != q && q != r && p != r;
}

/* The polyline through X (corner half-edge hx of a quad) parallel to that
 * quad's diagonal not through X: X's opposite corners in the two quads
 * beside it at X (X inside, of valence 4). Writes the triple; 0 if none. */
WG__PRIV int wg__bend_parallel(const wg_mesh *m, int hx, int out[3]) {
  int x = m->face_vertices[hx], t, u;
  if (wg_mesh_vertex_is_boundary(m, x) || wg_mesh_vertex_valence(m, x) != 4)
    return 0;
  t = m->he_twin[hx];
  u = m->he_twin[m->he_prev[hx]];
  if (t < 0 || u < 0 || wg_mesh_face_size(m, m->he_face[t]) != 4 ||
      wg_mesh_face_size(m, m->he_face[u]) != 4)
    return 0;
  out[0] = m->face_vertices[m->he_prev[t]]; /* X's corner there: next(t) */
  out[1] = x;
  out[2] = m->face_vertices[m->he_next[m->he_next[u]]];
  return wg__bend_distinct3(out[0], out[1], out[2]);
}

/* The next parallel beyond X, as two triples through the corners qa, qb
 * beside X in the quad across X (their polylines qb -> qa -> .. and
 * qa -> qb -> ..); their mean sits twice as far from the chord as X. */
WG__PRIV int wg__bend_parallel2(const wg_mesh *m, int hx, int t1[3],
                                int t2[3]) {
  int g = wg__mesh_rotate_ccw(m, wg__mesh_rotate_ccw(m, hx)), ha, hb;
  if (g < 0 || wg_mesh_face_size(m, m->he_face[g]) != 4) return 0;
  ha = m->he_next[g];
  hb = m->he_prev[g];
  t1[0] = m->face_vertices[hb];
  t1[1] = m->face_vertices[ha];
  t1[2] = wg__bend_corner_vertex(m, wg__bend_diag_step(m, ha));
  t2[0] = t1[1];
  t2[1] = t1[0];
  t2[2] = wg__bend_corner_vertex(m, wg__bend_diag_step(m, hb));
  return wg__bend_distinct3(t1[0], t1[1], t1[2]) &&
         wg__bend_distinct3(t2[0], t2[1], t2[2]);
}

/* Samples from the parallels of a diagonal chord (hx, hy: the quad's other
 * corners): both first parallels, their mean (second order); one, and
 * the next beyond it, extrapolated 2 k(X)^2 - k(next)^2 to the chord
 * (second order); with one_ok, the one alone (first order). */
WG__PRIV int wg__bend_stencil_parallel(wg__bend_stencil *s, const wg_mesh *m,
                                       int hx, int hy, int one_ok) {
  int p[3], q[3], t1[3], t2[3], hp = wg__bend_parallel(m, hx, p);
  int hq = wg__bend_parallel(m, hy, q);
  if (hp && hq)
    return wg__bend_stencil_sample(s, p[0], p[1], p[2], 0.5) &&
           wg__bend_stencil_sample(s, q[0], q[1], q[2], 0.5);
  if (!hp && hq) {
    memcpy(p, q, sizeof p);
    hx = hy;
  }
  if (!hp && !hq) return 0;
  if (wg__bend_parallel2(m, hx, t1, t2))
    return wg__bend_stencil_sample(s, p[0], p[1], p[2], 2.0) &&
           wg__bend_stencil_sample(s, t1[0], t1[1], t1[2], -0.5) &&
           wg__bend_stencil_sample(s, t2[0], t2[1], t2[2], -0.5);
  return one_ok && wg__bend_stencil_sample(s, p[0], p[1], p[2], 1.0);
}

/* The stencil of the chord A B of quad f (corner half-edges ha, hb; for a
 * diagonal, hx and hy are the other corners, else -1). k^2 at the chord's
 * midpoint, best first: the mean of the polyline's curvature at A and B
 * (second order); at B and the next vertex, extrapolated
 * 1.5 k(B)^2 - 0.5 k(next)^2 (second order), or the same before A; the
 * parallels (diagonals); one end alone (first order); none (the chord,
 * S = c^2). Returns the block's vertex count. */
WG__PRIV int wg__bend_arc_stencil(const wg_mesh *m, int ha, int hb, int hx,
                                  int hy, int *v, wg__bend_arc *a) {
  int A = m->face_vertices[ha], B = m->face_vertices[hb], fw[2], bk[2];
  wg__bend_stencil s;
  s.a = a;
  a->nv = a->nt = 0;
  wg__bend_stencil_vertex(&s, A);
  wg__bend_stencil_vertex(&s, B);
  if (hx >= 0) {
    int h = wg__bend_diag_step(m, hb), g = wg__bend_diag_step(m, ha);
    fw[0] = wg__bend_corner_vertex(m, h);
    fw[1] = h < 0 ? -1 : wg__bend_corner_vertex(m, wg__bend_diag_step(m, h));
    bk[0] = wg__bend_corner_vertex(m, g);
    bk[1] = g < 0 ? -1 : wg__bend_corner_vertex(m, wg__bend_diag_step(m, g));
  } else {
    fw[0] = wg__bend_straight_on(m, A, B);
    fw[1] = fw[0] < 0 ? -1 : wg__bend_straight_on(m, B, fw[0]);
    bk[0] = wg__bend_straight_on(m, B, A);
    bk[1] = bk[0] < 0 ? -1 : wg__bend_straight_on(m, A, bk[0]);
  }
  if (wg__bend_distinct3(bk[0], A, B) && wg__bend_distinct3(A, B, fw[0]) &&
      bk[0] != fw[0]) {
    wg__bend_stencil_sample(&s, bk[0], A, B, 0.5);
    wg__bend_stencil_sample(&s, A, B, fw[0], 0.5);
  } else if (wg__bend_distinct3(A, B, fw[0]) &&
             wg__bend_distinct3(B, fw[0], fw[1])) {
    wg__bend_stencil_sample(&s, A, B, fw[0], 1.5);
    wg__bend_stencil_sample(&s, B, fw[0], fw[1], -0.5);
  } else if (wg__bend_distinct3(bk[0], A, B) &&
             wg__bend_distinct3(bk[1], bk[0], A)) {
    wg__bend_stencil_sample(&s, bk[0], A, B, 1.5);
    wg__bend_stencil_sample(&s, bk[1], bk[0], A, -0.5);
  } else if (hx >= 0 && wg__bend_stencil_parallel(&s, m, hx, hy, 0)) {
  } else if (wg__bend_distinct3(A, B, fw[0])) {
    wg__bend_stencil_sample(&s, A, B, fw[0], 1.0);
  } else if (wg__bend_distinct3(bk[0], A, B)) {
    wg__bend_stencil_sample(&s, bk[0], A, B, 1.0);
  } else if (hx >= 0) {
    wg__bend_stencil_parallel(&s, m, hx, hy, 1);
  }
  memcpy(v, s.v, (size_t)a->nv * sizeof(int));
  return a->nv;
}

/* The six chords of quad f (corner half-edges from h0): its edges, then
 * its diagonals. */
WG__PRIV int wg__bend_quad_stencil(const wg_mesh *m, int h0, int k, int *v,
                                   wg__bend_arc *a) {
  if (k < 4)
    return wg__bend_arc_stencil(m, h0 + k, h0 + ((k + 1) & 3), -1, -1, v, a);
  return wg__bend_arc_stencil(m, h0 + k - 4, h0 + k - 2, h0 + k - 3,
                              h0 + ((k - 1) & 3), v, a);
}

/* ---- handle files -------------------------------------------------------- */

WGDEF void wg_handle_set_free(wg_handle_set *s) {
  wg_allocator a;
  if (!s) return;
  a = s->allocator;
  wg__free(&a, s->handles);
  wg__free(&a, s);
}

/* Next whitespace-separated token of [*pos, end) (spaces, tabs, '\r'). */
WG__PRIV int wg__iso_token(const char **pos, const char *end,
                           const char **tok, size_t *len) {
  const char *p = *pos;
  while (p < end && (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\f' ||
                     *p == '\v'))
    p++;
  if (p >= end) {
    *pos = p;
    return 0;
  }
  *tok = p;
  while (p < end && !(*p == ' ' || *p == '\t' || *p == '\r' || *p == '\f' ||
                      *p == '\v'))
    p++;
  *len = (size_t)(p - *tok);
  *pos = p;
  return 1;
}

/* Parse one number token (copied so the text need not end in '\0').
 * Returns 1 if the whole token is a number. */
WG__PRIV int wg__iso_number(const char *tok, size_t len, int integer,
                            double *out) {
  char buf[80];
  char *endp;
  if (len == 0 || len >= sizeof buf) return 0;
  memcpy(buf, tok, len);
  buf[len] = '\0';
  if (integer) {
    long v = strtol(buf, &endp, 10);
    if (*endp || v < -2147483647L || v > 2147483647L) return 0;
    *out = (double)v;
  } else {
    /* locale-independent and correctly rounded (mesh section); a value
     * beyond the double range comes back as infinity (WG_ERR_NONFINITE
     * later), NaN/inf words are not numbers */
    wg_status st = wg_parse_double(tok, len, out);
    if (st == WG_ERR_NONFINITE)
      *out = HUGE_VAL;
    else if (st != WG_OK)
      return 0;
  }
  return 1;
}

/* Parse one non-blank line into h (fields i x y z). */
WG__PRIV wg_status wg__iso_parse_line(const char *p, const char *end,
                                      const char *name, long line,
                                      int num_vertices, wg_handle *h,
                                      wg_error *err) {
  const char *tok;
  size_t len;
  double v[4];
  int n = 0;
  while (wg__iso_token(&p, end, &tok, &len)) {
    if (n == 4)
      return wg__fail(err, WG_ERR_PARSE, name, line, -1,
                      "expected 'i x y z', found more than 4 fields");
    if (!wg__iso_number(tok, len, n == 0, &v[n]))
      return wg__fail(err, WG_ERR_PARSE, name, line, -1,
                      n == 0 ? "vertex index is not an integer: '%.*s'"
                             : "coordinate is not a number: '%.*s'",
                      (int)(len > 40 ? 40 : len), tok);
    n++;
  }
  if (n != 4)
    return wg__fail(err, WG_ERR_PARSE, name, line, -1,
                    "expected 'i x y z', found %d field%s", n,
                    n == 1 ? "" : "s");
  if (v[0] < 0 || (num_vertices >= 0 && v[0] >= (double)num_vertices))
    return wg__fail(err, WG_ERR_INDEX_RANGE, name, line, (long)v[0],
                    "vertex index %ld out of range (mesh has %d vertices)",
                    (long)v[0], num_vertices);
  if (!wg__isfinite(v[1]) || !wg__isfinite(v[2]) || !wg__isfinite(v[3]))
    return wg__fail(err, WG_ERR_NONFINITE, name, line, (long)v[0],
                    "target of vertex %ld is not finite", (long)v[0]);
  h->vertex = (int)v[0];
  h->target[0] = v[1];
  h->target[1] = v[2];
  h->target[2] = v[3];
  h->weight = 0.0;
  h->fixed = 0;
  return WG_OK;
}

WGDEF wg_status wg_handles_parse(const char *text, size_t length,
                                 const char *name, int num_vertices,
                                 const wg_allocator *allocator,
                                 wg_handle_set **out, wg_error *err) {
  wg_allocator al;
  wg__buf buf;
  wg_handle_set *set;
  const char *p = text, *end = text + length;
  long line = 0;
  wg__clear_error(err);
  if (!out || (!text && length))
    return wg__fail(err, WG_ERR_INVALID_ARG, name, 0, -1,
                    "wg_handles_parse: NULL argument");
  if (!wg__resolve_allocator(allocator, &al))
    return wg__fail_allocator(err, name, "handles");
  wg__buf_init(&buf, sizeof(wg_handle));
  while (p < end) {
    const char *eol = p, *stop;
    wg_handle h;
    wg_status st;
    size_t i;
    line++;
    while (eol < end && *eol != '\n') eol++;
    stop = p;
    while (stop < eol && *stop != '#') stop++;
    {
      const char *q = p, *tok;
      size_t len;
      if (!wg__iso_token(&q, stop, &tok, &len)) { /* blank or comment */
        p = eol < end ? eol + 1 : end;
        continue;
      }
    }
    st = wg__iso_parse_line(p, stop, name, line, num_vertices, &h, err);
    if (st != WG_OK) {
      wg__buf_free(&buf, &al);
      return st;
    }
    for (i = 0; i < buf.len; i++)
      if (((const wg_handle *)buf.data)[i].vertex == h.vertex) {
        wg__buf_free(&buf, &al);
        return wg__fail(err, WG_ERR_PARSE, name, line, h.vertex,
                        "vertex %d already has a handle", h.vertex);
      }
    if (!wg__buf_push(&buf, &al, &h)) {
      wg__buf_free(&buf, &al);
      return wg__fail(err, WG_ERR_NOMEM, name, line, -1,
                      "out of memory reading handles");
    }
    p = eol < end ? eol + 1 : end;
  }
  if (buf.len == 0) {
    wg__buf_free(&buf, &al);
    return wg__fail(err, WG_ERR_EMPTY, name, 0, -1, "no handle in the file");
  }
  if (buf.len > 2147483647u) {
    wg__buf_free(&buf, &al);
    return wg__fail(err, WG_ERR_OVERFLOW, name, 0, -1, "too many handles");
  }
  set = WG__ALLOC(&al, wg_handle_set, 1);
  if (!set) {
    wg__buf_free(&buf, &al);
    return wg__fail(err, WG_ERR_NOMEM, name, 0, -1,
                    "out of memory reading handles");
  }
  set->count = (int)buf.len;
  set->handles = (wg_handle *)buf.data;
  set->allocator = al;
  *out = set;
  return WG_OK;
}

#ifndef WG_NO_STDIO
WGDEF wg_status wg_handles_read_file(const char *path, int num_vertices,
                                     const wg_allocator *allocator,
                                     wg_handle_set **out, wg_error *err) {
  wg_allocator al;
  wg__buf buf;
  FILE *f;
  wg_status st;
  char chunk[4096];
  size_t n;
  wg__clear_error(err);
  if (!path || !out)
    return wg__fail(err, WG_ERR_INVALID_ARG, path, 0, -1,
                    "wg_handles_read_file: NULL argument");
  if (!wg__resolve_allocator(allocator, &al))
    return wg__fail_allocator(err, path, "handles");
  f = fopen(path, "rb");
  if (!f) return wg__fail(err, WG_ERR_IO, path, 0, -1, "cannot open");
  wg__buf_init(&buf, 1);
  while ((n = fread(chunk, 1, sizeof chunk, f)) > 0) {
    if (!wg__buf_reserve(&buf, &al, n)) {
      fclose(f);
      wg__buf_free(&buf, &al);
      return wg__fail(err, WG_ERR_NOMEM, path, 0, -1,
                      "out of memory reading the file");
    }
    memcpy((char *)buf.data + buf.len, chunk, n);
    buf.len += n;
  }
  if (ferror(f)) {
    fclose(f);
    wg__buf_free(&buf, &al);
    return wg__fail(err, WG_ERR_IO, path, 0, -1, "read error");
  }
  fclose(f);
  st = wg_handles_parse((const char *)buf.data, buf.len, path, num_vertices,
                        &al, out, err);
  wg__buf_free(&buf, &al);
  return st;
}
#endif

/* ---- measured isometry error --------------------------------------------- */

/* Angle between a and b in radians, accurate near 0 and pi. */
WG__PRIV double wg__iso_angle(const double *a, const double *b) {
  double c[3];
  wg__cross3(c, a, b);
  return atan2(wg__norm3(c), wg__dot3(a, b));
}

/* Norm of the vector area of face f at positions p. */
WG__PRIV double wg__iso_face_area(const wg_mesh *m, int f, const double *p) {
  int s = m->face_offsets[f], e = m->face_offsets[f + 1], k;
  double area[3] = {0.0, 0.0, 0.0}, c[3];
  for (k = s; k < e; k++) {
    const double *a = p + 3 * m->face_vertices[k];
    const double *b = p + 3 * m->face_vertices[k + 1 < e ? k + 1 : s];
    wg__cross3(c, a, b);
    area[0] += c[0];
    area[1] += c[1];
    area[2] += c[2];
  }
  return 0.5 * wg__norm3(area);
}

/* | |x_a - x_b| / |p_a - p_b| - 1 |; -1 if the reference length is 0. */
WG__PRIV double wg__iso_rel_dist(const double *p, const double *x, int a,
                                 int b) {
  double d[3], dx[3], l;
  wg__sub3(d, p + 3 * a, p + 3 * b);
  wg__sub3(dx, x + 3 * a, x + 3 * b);
  l = wg__norm3(d);
  if (!(l > 0.0)) return -1.0;
  return fabs(wg__norm3(dx) / l - 1.0);
}

WG__PRIV wg_status wg__iso_measure_face(const wg_mesh *m, int f,
                                        const double *x, double *fe,
                                        wg_isometry_error *o, wg_error *err) {
  const double *p = m->positions;
  const int *c = m->face_vertices + m->face_offsets[f];
  int n = m->face_offsets[f + 1] - m->face_offsets[f], i, j;
  double a0, a1;
  if (n == 4) {
    double r13 = wg__iso_rel_dist(p, x, c[0], c[2]);
    double r24 = wg__iso_rel_dist(p, x, c[1], c[3]);
    double a[3], b[3], ax[3], bx[3], dang;
    if (r13 < 0 || r24 < 0)
      return wg__fail(err, WG_ERR_SINGULAR, NULL, 0, f,
                      "face %d: reference diagonal of length 0", f);
    wg__sub3(a, p + 3 * c[0], p + 3 * c[2]);
    wg__sub3(b, p + 3 * c[1], p + 3 * c[3]);
    wg__sub3(ax, x + 3 * c[0], x + 3 * c[2]);
    wg__sub3(bx, x + 3 * c[1], x + 3 * c[3]);
    dang = fabs(wg__iso_angle(ax, bx) - wg__iso_angle(a, b)) *
           (180.0 / 3.14159265358979323846);
    o->quads++;
    o->diag_rel_mean += r13 + r24;
    if (r13 > o->diag_rel_max) o->diag_rel_max = r13;
    if (r24 > o->diag_rel_max) o->diag_rel_max = r24;
    o->angle_mean_deg += dang;
    if (dang > o->angle_max_deg) o->angle_max_deg = dang;
    if (fe) {
      fe[3 * f] = r13;
      fe[3 * f + 1] = r24;
      fe[3 * f + 2] = dang;
    }
  } else {
    double worst = 0.0;
    for (i = 0; i < n; i++)
      for (j = i + 1; j < n; j++) {
        double r = wg__iso_rel_dist(p, x, c[i], c[j]);
        if (r < 0)
          return wg__fail(err, WG_ERR_SINGULAR, NULL, 0, f,
                          "face %d: two corners coincide", f);
        if (r > worst) worst = r;
      }
    if (worst > o->pair_rel_max) o->pair_rel_max = worst;
    if (fe) {
      fe[3 * f] = fe[3 * f + 1] = worst;
      fe[3 * f + 2] = 0.0;
    }
  }
  a0 = wg__iso_face_area(m, f, p);
  a1 = wg__iso_face_area(m, f, x);
  if (!(a0 > 0.0))
    return wg__fail(err, WG_ERR_SINGULAR, NULL, 0, f,
                    "face %d: reference area 0", f);
  a1 = fabs(a1 / a0 - 1.0);
  o->area_rel_mean += a1;
  if (a1 > o->area_rel_max) o->area_rel_max = a1;
  return WG_OK;
}

WGDEF wg_status wg_isometry_measure(const wg_mesh *reference,
                                    const double *positions,
                                    double *face_errors,
                                    wg_isometry_error *out, wg_error *err) {
  const wg_mesh *m = reference;
  wg_isometry_error o;
  int f, e, v;
  wg__clear_error(err);
  if (!m || !positions || !out || !m->positions || !m->face_offsets ||
      !m->face_vertices)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_isometry_measure: NULL argument");
  for (v = 0; v < 3 * m->num_vertices; v++)
    if (!wg__isfinite(positions[v]))
      return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, v / 3,
                      "position of vertex %d is not finite", v / 3);
  memset(&o, 0, sizeof o);
  for (f = 0; f < m->num_faces; f++) {
    wg_status st = wg__iso_measure_face(m, f, positions, face_errors, &o, err);
    if (st != WG_OK) return st;
  }
  if (m->edge_halfedge && m->he_next)
    for (e = 0; e < m->num_edges; e++) {
      int h = m->edge_halfedge[e];
      double r = wg__iso_rel_dist(m->positions, positions,
                                  m->face_vertices[h],
                                  m->face_vertices[m->he_next[h]]);
      if (r < 0)
        return wg__fail(err, WG_ERR_SINGULAR, NULL, 0, e,
                        "edge %d of length 0", e);
      o.edge_rel_mean += r;
      if (r > o.edge_rel_max) o.edge_rel_max = r;
    }
  if (o.quads) {
    o.diag_rel_mean /= 2.0 * o.quads;
    o.angle_mean_deg /= o.quads;
  }
  if (m->num_edges > 0) o.edge_rel_mean /= m->num_edges;
  if (m->num_faces > 0) o.area_rel_mean /= m->num_faces;
  *out = o;
  return WG_OK;
}

WGDEF wg_status wg_isometry_gauss_change(const wg_mesh *reference,
                                         const double *positions,
                                         const wg_curvature_options *o,
                                         int interior_only,
                                         double *per_vertex,
                                         wg_gauss_change *out, wg_error *err) {
  wg_mesh view;
  wg_curvature *c0 = NULL, *c1 = NULL;
  wg_gauss_change g;
  wg_status st;
  int v;
  wg__clear_error(err);
  if (!reference || !positions || !out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_isometry_gauss_change: NULL argument");
  /* the same connectivity with the new points (read only) */
  view = *reference;
  view.positions = (double *)positions;
  st = wg_curvature_vertices(reference, o, &c0, err);
  if (st == WG_OK) st = wg_curvature_vertices(&view, o, &c1, err);
  if (st != WG_OK) {
    wg_curvature_free(c0);
    return st;
  }
  memset(&g, 0, sizeof g);
  for (v = 0; v < c0->count; v++) {
    double d = c1->K[v] - c0->K[v];
    if (per_vertex) per_vertex[v] = d;
    if (interior_only && ((c0->flags[v] | c1->flags[v]) &
                          WG_CURVATURE_BOUNDARY))
      continue;
    g.vertices++;
    g.mean_abs += fabs(d);
    if (fabs(d) > g.max_abs) g.max_abs = fabs(d);
    if (fabs(c0->K[v]) > g.ref_max_abs) g.ref_max_abs = fabs(c0->K[v]);
  }
  if (g.vertices) g.mean_abs /= g.vertices;
  wg_curvature_free(c0);
  wg_curvature_free(c1);
  *out = g;
  return WG_OK;
}

/* ---- the bending object -------------------------------------------------- */

struct wg_bend {
  wg_allocator allocator;
  wg_mesh view; /* the reference: connectivity copies below, positions ref */
  int *face_offsets, *face_vertices, *he_next, *edge_halfedge;
  double *ref;           /* 3 per vertex */
  double *x;             /* 3 per vertex: the state */
  unsigned char *fixed;  /* 3 per vertex */
  int num_handles;
  wg_handle *handles;
  int *handle_point;     /* per handle: index into points, -1 fixed */
  wg__bend_point *points; /* soft handles, then closeness to points */
  wg__bend_quad *quads;
  wg__bend_poly *polys;
  double *poly_d2;
  wg__bend_arc *arcs;     /* arc_length: 6 per quad */
  int arc_length;
  wg_lm_block *arc_blocks; /* the arc phase's problem: the arc blocks, then
                             every block but Jiang's and the edges' */
  wg_lm_problem arc_problem;
  wg_lm_solver *arc_solver;
  wg__bend_project project;
  wg_lm_block *blocks;
  int *vars;
  double l2, length_scale;
  int has_fairness, rounds;
  double fairness, decay, fair_scale;
  wg_lm_options lm;
  wg_lm_problem problem;
  wg_lm_solver *solver;
  struct wg__bend_frozen *frozen; /* wg_bend_resolve_frozen's state */
  double resolve_tol, anchor_weight;
  int resolve_mode;
};

typedef struct wg__bend_counts {
  int quads, polys, pairs, triples, soft, close, blocks, arcs;
  size_t vars;
} wg__bend_counts;

/* Resolve the options (the one place where zero becomes a default). */
WG__PRIV wg_status wg__bend_resolve_options(const wg_bend_options *in,
                                            wg_bend_options *o,
                                            wg_error *err) {
  if (in)
    *o = *in;
  else
    memset(o, 0, sizeof *o);
  if (o->fairness == 0.0) o->fairness = WG_BEND_DEFAULT_FAIRNESS;
  if (o->fairness_rounds == 0) o->fairness_rounds = 1;
  if (o->fairness_decay == 0.0) o->fairness_decay = 10.0;
  if (o->isometry_weight == 0.0) o->isometry_weight = 1.0;
  if (o->anchor_weight == 0.0) o->anchor_weight = 1e-4;
  if (!wg__isfinite(o->fairness) || o->fairness_rounds < 0 ||
      !(o->fairness_decay > 0.0) || !wg__isfinite(o->fairness_decay) ||
      !(o->isometry_weight > 0.0) || !wg__isfinite(o->isometry_weight) ||
      !(o->length_scale >= 0.0) || !wg__isfinite(o->length_scale) ||
      !(o->closeness >= 0.0) || !wg__isfinite(o->closeness) ||
      !(o->resolve_tol >= 0.0) || !wg__isfinite(o->resolve_tol) ||
      o->resolve_mode < 0 || o->resolve_mode > 1 ||
      !(o->anchor_weight >= 0.0) || !wg__isfinite(o->anchor_weight) ||
      !(o->edge_weight >= 0.0) || !wg__isfinite(o->edge_weight) ||
      o->arc_length < 0 || o->arc_length > 1)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_bend_options: a weight, decay, round count, "
                    "length scale, resolve mode or arc_length is out of "
                    "range");
  return WG_OK;
}

/* L2 = mean over quads of (|p1-p3|^2 + |p2-p4|^2)/2 (ISO.md); without
 * quads, the mean squared edge length of the faces. */
WG__PRIV double wg__bend_mean_l2(const wg_mesh *m) {
  double sum = 0.0, esum = 0.0;
  long quads = 0, corners = 0;
  int f, k;
  for (f = 0; f < m->num_faces; f++) {
    const int *c = m->face_vertices + m->face_offsets[f];
    int n = m->face_offsets[f + 1] - m->face_offsets[f];
    double d[3];
    if (n == 4) {
      wg__sub3(d, m->positions + 3 * c[0], m->positions + 3 * c[2]);
      sum += 0.5 * wg__dot3(d, d);
      wg__sub3(d, m->positions + 3 * c[1], m->positions + 3 * c[3]);
      sum += 0.5 * wg__dot3(d, d);
      quads++;
    }
    for (k = 0; k < n; k++) {
      wg__sub3(d, m->positions + 3 * c[k], m->positions + 3 * c[(k + 1) % n]);
      esum += wg__dot3(d, d);
      corners++;
    }
  }
  if (quads) return sum / (double)quads;
  return corners ? esum / (double)corners : 0.0;
}

/* Check the handles and flag the fixed coordinates. */
WG__PRIV wg_status wg__bend_check_handles(const wg_mesh *m,
                                          const wg_handle *h, int n,
                                          unsigned char *fixed,
                                          wg_error *err) {
  int k;
  for (k = 0; k < n; k++) {
    int v = h[k].vertex;
    if (v < 0 || v >= m->num_vertices)
      return wg__fail(err, WG_ERR_INDEX_RANGE, NULL, 0, k,
                      "handle %d: vertex %d out of range (%d vertices)", k, v,
                      m->num_vertices);
    if (!wg__isfinite(h[k].target[0]) || !wg__isfinite(h[k].target[1]) ||
        !wg__isfinite(h[k].target[2]) || !wg__isfinite(h[k].weight))
      return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, k,
                      "handle %d: target or weight not finite", k);
    if (h[k].weight < 0.0)
      return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, k,
                      "handle %d: negative weight", k);
    if (h[k].fixed) {
      if (fixed[3 * v])
        return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, k,
                        "handle %d: vertex %d is fixed twice", k, v);
      fixed[3 * v] = fixed[3 * v + 1] = fixed[3 * v + 2] = 1;
    }
  }
  return WG_OK;
}

/* Count the blocks (and flag isolated vertices fixed: no block reads them,
 * so they would make the normal equations singular). */
WG__PRIV void wg__bend_count(const wg_mesh *m, const wg_handle *h, int nh,
                             const wg_bend_options *o, unsigned char *fixed,
                             wg__bend_counts *c) {
  int f, v, tri[6];
  memset(c, 0, sizeof *c);
  for (f = 0; f < m->num_faces; f++) {
    int n = m->face_offsets[f + 1] - m->face_offsets[f], k, sv[WG__ARC_MAXV];
    wg__bend_arc a;
    if (n == 4) {
      c->quads++;
      c->vars += o->edge_weight > 0.0 ? 24 : 12;
      for (k = 0; o->arc_length && k < 6; k++) {
        c->arcs++;
        c->vars += (size_t)(3 * wg__bend_quad_stencil(m, m->face_offsets[f],
                                                      k, sv, &a));
      }
    } else {
      c->polys++;
      c->pairs += n * (n - 1) / 2;
      c->vars += (size_t)(3 * n);
    }
  }
  for (v = 0; v < m->num_vertices; v++) {
    if (m->vertex_halfedge[v] < 0)
      fixed[3 * v] = fixed[3 * v + 1] = fixed[3 * v + 2] = 1;
    if (o->fairness > 0.0) c->triples += wg__bend_vertex_triples(m, v, tri);
    if (o->closeness > 0.0 && !fixed[3 * v]) c->close++;
  }
  for (f = 0; f < nh; f++)
    if (!h[f].fixed) c->soft++;
  c->vars += (size_t)9 * (size_t)c->triples +
             (size_t)3 * (size_t)(c->soft + c->close);
  c->blocks = c->quads * (o->edge_weight > 0.0 ? 2 : 1) + c->polys +
              c->triples + c->soft + c->close;
}

WG__PRIV void wg__bend_frozen_free(wg_bend *b);
WG__PRIV void wg__bend_forget_drag(wg_bend *b);
WG__PRIV void wg__bend_forget_fair(wg_bend *b);
WG__PRIV void wg__bend_frozen_fix(wg_bend *b, int v, const double *p);
WG__PRIV void wg__bend_free_parts(wg_bend *b) {
  wg_allocator a = b->allocator;
  wg__bend_frozen_free(b);
  wg_lm_solver_free(b->solver);
  wg_lm_solver_free(b->arc_solver);
  wg__free(&a, b->face_offsets);
  wg__free(&a, b->face_vertices);
  wg__free(&a, b->he_next);
  wg__free(&a, b->edge_halfedge);
  wg__free(&a, b->ref);
  wg__free(&a, b->x);
  wg__free(&a, b->fixed);
  wg__free(&a, b->handles);
  wg__free(&a, b->handle_point);
  wg__free(&a, b->points);
  wg__free(&a, b->quads);
  wg__free(&a, b->polys);
  wg__free(&a, b->poly_d2);
  wg__free(&a, b->arcs);
  wg__free(&a, b->arc_blocks);
  wg__free(&a, b->blocks);
  wg__free(&a, b->vars);
  wg__free(&a, b);
}

WGDEF void wg_bend_free(wg_bend *b) {
  if (b) wg__bend_free_parts(b);
}

/* Copy the reference (what the measure needs) into b->view. */
WG__PRIV int wg__bend_copy_mesh(wg_bend *b, const wg_mesh *m) {
  const wg_allocator *a = &b->allocator;
  size_t nc = (size_t)m->face_offsets[m->num_faces];
  int has_edges = m->edge_halfedge && m->he_next && m->num_edges > 0;
  b->face_offsets = WG__ALLOC(a, int, (size_t)m->num_faces + 1);
  b->face_vertices = WG__ALLOC(a, int, nc);
  b->ref = WG__ALLOC(a, double, (size_t)3 * (size_t)m->num_vertices);
  b->x = WG__ALLOC(a, double, (size_t)3 * (size_t)m->num_vertices);
  if (has_edges) {
    b->he_next = WG__ALLOC(a, int, nc);
    b->edge_halfedge = WG__ALLOC(a, int, (size_t)m->num_edges);
  }
  if (!b->face_offsets || !b->face_vertices || !b->ref || !b->x ||
      (has_edges && (!b->he_next || !b->edge_halfedge)))
    return 0;
  memcpy(b->face_offsets, m->face_offsets,
         ((size_t)m->num_faces + 1) * sizeof(int));
  memcpy(b->face_vertices, m->face_vertices, nc * sizeof(int));
  memcpy(b->ref, m->positions, (size_t)3 * m->num_vertices * sizeof(double));
  memcpy(b->x, m->positions, (size_t)3 * m->num_vertices * sizeof(double));
  memset(&b->view, 0, sizeof b->view);
  b->view.num_vertices = m->num_vertices;
  b->view.num_faces = m->num_faces;
  b->view.positions = b->ref;
  b->view.face_offsets = b->face_offsets;
  b->view.face_vertices = b->face_vertices;
  b->view.num_halfedges = (int)nc;
  if (has_edges) {
    memcpy(b->he_next, m->he_next, nc * sizeof(int));
    memcpy(b->edge_halfedge, m->edge_halfedge,
           (size_t)m->num_edges * sizeof(int));
    b->view.he_next = b->he_next;
    b->view.edge_halfedge = b->edge_halfedge;
    b->view.num_edges = m->num_edges;
  }
  b->view.allocator = b->allocator;
  return 1;
}

/* Append a block to blocks[*nb] reading the vertices vs[0..nv) (3
 * variables each, after the others in b->vars). */
WG__PRIV void wg__bend_add_block(wg_bend *b, wg_lm_block *blocks, int *nb,
                                 size_t *nvars, const int *vs, int nv,
                                 int nres, wg_lm_eval_fn fn, void *user,
                                 int has_jac) {
  wg_lm_block *blk = &blocks[(*nb)++];
  int *vars = b->vars + *nvars, k;
  for (k = 0; k < nv; k++) {
    vars[3 * k] = 3 * vs[k];
    vars[3 * k + 1] = 3 * vs[k] + 1;
    vars[3 * k + 2] = 3 * vs[k] + 2;
  }
  *nvars += (size_t)(3 * nv);
  blk->num_residuals = nres;
  blk->num_vars = 3 * nv;
  blk->vars = vars;
  blk->eval = fn;
  blk->user = user;
  blk->has_jacobian = has_jac;
}

/* A quad's reference squared edge lengths, for its edge block. */
WG__PRIV void wg__bend_quad_edges(wg__bend_quad *q, const double *p,
                                  const int *c, double edge_scale) {
  double d[3];
  int k;
  for (k = 0; k < 4; k++) {
    wg__sub3(d, p + 3 * c[k], p + 3 * c[(k + 1) & 3]);
    q->e[k] = wg__dot3(d, d);
  }
  q->edge_scale = edge_scale;
}

/* Quad f's six arc blocks (the nq-th quad) at the head of the arc
 * problem's blocks, their S at the reference. */
WG__PRIV void wg__bend_fill_arcs(wg_bend *b, const wg_mesh *m, int f, int nq,
                                 double scale, size_t *nvars) {
  int k, i, v[WG__ARC_MAXV], nb;
  double xb[3 * WG__ARC_MAXV];
  for (k = 0; k < 6; k++) {
    wg__bend_arc *a = &b->arcs[6 * nq + k];
    int n = wg__bend_quad_stencil(m, m->face_offsets[f], k, v, a);
    for (i = 0; i < n; i++)
      memcpy(xb + 3 * i, m->positions + 3 * v[i], 3 * sizeof(double));
    a->ref = wg__bend_arc_value(a, xb, NULL);
    a->scale = scale;
    nb = 6 * nq + k;
    wg__bend_add_block(b, b->arc_blocks, &nb, nvars, v, n, 1,
                       wg__bend_eval_arc, a, 1);
  }
}

/* The arc phase's problem: its arc blocks (filled), then the chord
 * problem's blocks but Jiang's and the edges'. */
WG__PRIV void wg__bend_arc_problem(wg_bend *b, int narcs) {
  int k, n = narcs;
  for (k = 0; k < b->problem.num_blocks; k++) {
    const wg_lm_block *bl = &b->blocks[k];
    if (bl->eval != wg__bend_eval_quad && bl->eval != wg__bend_eval_edges)
      b->arc_blocks[n++] = *bl;
  }
  b->arc_problem = b->problem;
  b->arc_problem.num_blocks = n;
  b->arc_problem.blocks = b->arc_blocks;
}

/* The isometry blocks, one per face, and with edge_scale > 0 each quad's
 * edge block after it, and with arc_length its arc blocks. */
WG__PRIV void wg__bend_fill_faces(wg_bend *b, const wg_mesh *m, double scale,
                                  double edge_scale, int *nb, size_t *nvars) {
  int f, nq = 0, np = 0, i, j;
  size_t pairs = 0;
  const double *p = m->positions;
  for (f = 0; f < m->num_faces; f++) {
    const int *c = m->face_vertices + m->face_offsets[f];
    int n = m->face_offsets[f + 1] - m->face_offsets[f];
    double a[3], d[3];
    if (n == 4) {
      wg__bend_quad *q = &b->quads[nq++];
      wg__sub3(a, p + 3 * c[0], p + 3 * c[2]);
      wg__sub3(d, p + 3 * c[1], p + 3 * c[3]);
      q->d13 = wg__dot3(a, a);
      q->d24 = wg__dot3(d, d);
      q->dot = wg__dot3(a, d);
      q->scale = scale;
      wg__bend_add_block(b, b->blocks, nb, nvars, c, 4, 3, wg__bend_eval_quad, q, 1);
      if (edge_scale > 0.0) {
        wg__bend_quad_edges(q, p, c, edge_scale);
        wg__bend_add_block(b, b->blocks, nb, nvars, c, 4, 4, wg__bend_eval_edges, q, 1);
      }
      if (b->arc_length) wg__bend_fill_arcs(b, m, f, nq - 1, scale, nvars);
    } else {
      wg__bend_poly *pl = &b->polys[np++];
      pl->m = n;
      pl->d2 = b->poly_d2 + pairs;
      pl->scale = scale;
      for (i = 0; i < n; i++)
        for (j = i + 1; j < n; j++) {
          wg__sub3(d, p + 3 * c[i], p + 3 * c[j]);
          b->poly_d2[pairs++] = wg__dot3(d, d);
        }
      wg__bend_add_block(b, b->blocks, nb, nvars, c, n, n * (n - 1) / 2,
                         wg__bend_eval_poly, pl, 1);
    }
  }
}

/* Fairness, handle and closeness blocks. */
WG__PRIV void wg__bend_fill_rest(wg_bend *b, const wg_mesh *m,
                                 const wg_bend_options *o, int *nb,
                                 size_t *nvars) {
  int v, k, np = 0, tri[6];
  if (b->has_fairness)
    for (v = 0; v < m->num_vertices; v++) {
      int t = wg__bend_vertex_triples(m, v, tri);
      for (k = 0; k < t; k++)
        wg__bend_add_block(b, b->blocks, nb, nvars, tri + 3 * k, 3, 3,
                           wg__bend_eval_fair, &b->fair_scale, 1);
    }
  for (k = 0; k < b->num_handles; k++) {
    const wg_handle *h = &b->handles[k];
    if (h->fixed) {
      b->handle_point[k] = -1;
      memcpy(b->x + 3 * h->vertex, h->target, 3 * sizeof(double));
      continue;
    }
    b->handle_point[k] = np;
    memcpy(b->points[np].target, h->target, 3 * sizeof(double));
    b->points[np].scale =
        (h->weight > 0.0 ? h->weight : 1.0) / b->length_scale;
    wg__bend_add_block(b, b->blocks, nb, nvars, &h->vertex, 1, 3, wg__bend_eval_point,
                       &b->points[np], 1);
    np++;
  }
  if (!(o->closeness > 0.0)) return;
  b->project.fn = o->project;
  b->project.user = o->project_user;
  b->project.scale = o->closeness / b->length_scale;
  for (v = 0; v < m->num_vertices; v++) {
    if (b->fixed[3 * v]) continue;
    if (o->project) {
      wg__bend_add_block(b, b->blocks, nb, nvars, &v, 1, 3, wg__bend_eval_project,
                         &b->project, 0);
      continue;
    }
    memcpy(b->points[np].target,
           (o->closeness_points ? o->closeness_points : m->positions) + 3 * v,
           3 * sizeof(double));
    b->points[np].scale = b->project.scale;
    wg__bend_add_block(b, b->blocks, nb, nvars, &v, 1, 3, wg__bend_eval_point,
                       &b->points[np], 1);
    np++;
  }
}

WG__PRIV wg_status wg__bend_check_mesh(const wg_mesh *m, wg_error *err) {
  int v;
  if (!m->positions || !m->face_offsets || !m->face_vertices ||
      !m->he_next || !m->he_prev || !m->he_twin || !m->vertex_halfedge ||
      m->num_vertices < 0 || m->num_faces < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_bend_create: mesh without connectivity");
  if (m->num_faces == 0)
    return wg__fail(err, WG_ERR_EMPTY, NULL, 0, -1, "mesh has no face");
  for (v = 0; v < 3 * m->num_vertices; v++)
    if (!wg__isfinite(m->positions[v]))
      return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, v / 3,
                      "position of vertex %d is not finite", v / 3);
  return WG_OK;
}

/* Allocate the block arrays (after counting). */
WG__PRIV int wg__bend_alloc_blocks(wg_bend *b, const wg__bend_counts *c,
                                   int nh) {
  const wg_allocator *a = &b->allocator;
  b->handles = WG__ALLOC(a, wg_handle, nh);
  b->handle_point = WG__ALLOC(a, int, nh);
  b->points = WG__ALLOC(a, wg__bend_point, (size_t)c->soft + c->close);
  b->quads = WG__ALLOC(a, wg__bend_quad, c->quads);
  b->polys = WG__ALLOC(a, wg__bend_poly, c->polys);
  b->poly_d2 = WG__ALLOC(a, double, c->pairs);
  b->arcs = WG__ALLOC(a, wg__bend_arc, c->arcs);
  b->arc_blocks = WG__ALLOC(a, wg_lm_block, c->arcs ? c->arcs + c->polys +
                            c->triples + c->soft + c->close : 0);
  b->blocks = WG__ALLOC(a, wg_lm_block, c->blocks);
  b->vars = WG__ALLOC(a, int, c->vars);
  return b->handles && b->handle_point && b->points && b->quads &&
         b->polys && b->poly_d2 && b->arcs && b->arc_blocks && b->blocks &&
         b->vars;
}

WG__PRIV wg_status wg__bend_build(wg_bend *b, const wg_mesh *m,
                                  const wg_handle *handles, int nh,
                                  const wg_bend_options *o, wg_error *err) {
  wg__bend_counts c;
  wg_status st;
  int nb = 0;
  size_t nvars = 0;
  size_t n3 = (size_t)3 * (size_t)m->num_vertices;
  if (n3 > 2147483647u)
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1, "mesh too large");
  if (!wg__bend_copy_mesh(b, m) ||
      !(b->fixed = WG__CALLOC(&b->allocator, unsigned char, n3)))
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  st = wg__bend_check_handles(m, handles, nh, b->fixed, err);
  if (st != WG_OK) return st;
  b->l2 = wg__bend_mean_l2(m);
  if (!(b->l2 > 0.0) || !wg__isfinite(b->l2))
    return wg__fail(err, WG_ERR_SINGULAR, NULL, 0, -1,
                    "reference mesh has no extent (L2 = %g)", b->l2);
  b->length_scale = o->length_scale > 0.0 ? o->length_scale : sqrt(b->l2);
  wg__bend_count(m, handles, nh, o, b->fixed, &c);
  if (!wg__bend_alloc_blocks(b, &c, nh))
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  if (nh > 0) memcpy(b->handles, handles, (size_t)nh * sizeof(wg_handle));
  b->num_handles = nh;
  b->arc_length = o->arc_length;
  wg__bend_fill_faces(b, m, o->isometry_weight / b->l2, o->edge_weight / b->l2,
                      &nb, &nvars);
  wg__bend_fill_rest(b, m, o, &nb, &nvars);
  WG_ASSERT(nb == c.blocks && nvars == c.vars);
  b->problem.num_vars = (int)n3;
  b->problem.num_blocks = nb;
  b->problem.blocks = b->blocks;
  b->problem.fixed = b->fixed;
  b->problem.var_block_size = 3;
  if (b->arc_length) wg__bend_arc_problem(b, c.arcs);
  return WG_OK;
}

/* The bend's own LM defaults (zero fields only). A bend starts at the
 * reference, where the quad residuals vanish and only the handles pull,
 * so its first steps should be nearly Gauss-Newton: from the LM's
 * initial lambda 1e-3 the damping settled near 0.5 on a strong twist
 * (gain ratios about 0.5) and a 65 x 65 catenoid bent to its associate
 * surface at pi/4 ended on the cap with diagonals 35 % off. From 1e-5
 * it converges, and backtracking (a rejected step halved up to 4 times
 * along its direction before the damping is raised) keeps a long
 * Gauss-Newton step from throwing a large rigid turn into a fold (the
 * torus turned by 2 rad of test_isometry; measured in docs/isometry.md).
 * lm.backtrack -1 switches backtracking off. The cost test is 1e-5: a
 * strong bend's last round ends in a linear tail of about 1e-7 relative
 * decrease a step, where the LM's 1e-12 ran every large bend to its cap
 * (so `wg deform` called them unconverged); at 1e-5 the catenoid's
 * associate bend stops on the test at 33, 65 and 129 with the same or
 * smaller errors (129: diagonals 9.8e-6, distance to the image 1.4e-5 of
 * the diagonal, 3.6 s instead of 18 s on the cap; bench_bend_large). */
WG__PRIV void wg__bend_lm_defaults(wg_lm_options *lm) {
  if (lm->initial_lambda == 0.0) lm->initial_lambda = 1e-5;
  if (lm->cost_tol == 0.0) lm->cost_tol = 1e-5;
  if (lm->backtrack == 0)
    lm->backtrack = 4;
  else if (lm->backtrack == -1)
    lm->backtrack = 0;
}

WGDEF wg_status wg_bend_create(const wg_mesh *reference,
                               const wg_handle *handles, int num_handles,
                               const wg_bend_options *options, wg_bend **out,
                               wg_error *err) {
  wg_bend_options o;
  wg_allocator al;
  wg_bend *b;
  wg_status st;
  wg__clear_error(err);
  if (!reference || !out || num_handles < 0 || (num_handles > 0 && !handles))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_bend_create: NULL argument or negative count");
  st = wg__bend_resolve_options(options, &o, err);
  if (st != WG_OK) return st;
  if (!wg__resolve_allocator(&o.allocator, &al))
    return wg__fail_allocator(err, NULL, "bend");
  st = wg__bend_check_mesh(reference, err);
  if (st != WG_OK) return st;
  if (num_handles == 0 && !(o.closeness > 0.0 && !o.project))
    return wg__fail(err, WG_ERR_UNDERDETERMINED, NULL, 0, -1,
                    "no handle and no closeness to points: nothing pins "
                    "the mesh, the solution would drift");
  b = WG__CALLOC(&al, wg_bend, 1);
  if (!b) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  b->allocator = al;
  b->has_fairness = o.fairness > 0.0;
  b->rounds = b->has_fairness ? o.fairness_rounds : 1;
  if (b->rounds < 1) b->rounds = 1;
  b->fairness = b->has_fairness ? o.fairness : 0.0;
  b->decay = o.fairness_decay;
  b->resolve_tol = o.resolve_tol;
  b->resolve_mode = o.resolve_mode;
  b->anchor_weight = o.anchor_weight;
  st = wg__bend_build(b, reference, handles, num_handles, &o, err);
  if (st == WG_OK) {
    b->fair_scale = b->fairness / b->length_scale;
    b->lm = o.lm;
    b->lm.allocator = al;
    if (b->lm.fd_typical == 0.0) b->lm.fd_typical = b->length_scale;
    wg__bend_lm_defaults(&b->lm);
    st = wg_lm_solver_create(&b->problem, &b->lm, &b->solver, err);
    if (st == WG_OK && b->arc_length)
      st = wg_lm_solver_create(&b->arc_problem, &b->lm, &b->arc_solver, err);
  }
  if (st != WG_OK) {
    wg__bend_free_parts(b);
    return st;
  }
  *out = b;
  return WG_OK;
}

WGDEF wg_status wg_bend_set_target(wg_bend *b, int k, const double *target,
                                   wg_error *err) {
  wg_handle *h;
  wg__clear_error(err);
  if (!b || !target || k < 0 || k >= b->num_handles)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, k,
                    "wg_bend_set_target: no handle %d", k);
  if (!wg__isfinite(target[0]) || !wg__isfinite(target[1]) ||
      !wg__isfinite(target[2]))
    return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, k,
                    "handle %d: target not finite", k);
  h = &b->handles[k];
  memcpy(h->target, target, 3 * sizeof(double));
  if (h->fixed) {
    memcpy(b->x + 3 * h->vertex, target, 3 * sizeof(double));
    wg__bend_frozen_fix(b, h->vertex, target);
  } else
    memcpy(b->points[b->handle_point[k]].target, target, 3 * sizeof(double));
  return WG_OK;
}

WGDEF wg_status wg_bend_set_weight(wg_bend *b, int k, double weight,
                                   wg_error *err) {
  wg__clear_error(err);
  if (!b || k < 0 || k >= b->num_handles || b->handles[k].fixed)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, k,
                    "wg_bend_set_weight: no soft handle %d", k);
  if (!(weight > 0.0) || !wg__isfinite(weight))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, k,
                    "handle %d: weight must be positive and finite", k);
  b->handles[k].weight = weight;
  b->points[b->handle_point[k]].scale = weight / b->length_scale;
  return WG_OK;
}

WGDEF const double *wg_bend_positions(const wg_bend *b) {
  return b ? b->x : NULL;
}

WGDEF wg_status wg_bend_set_positions(wg_bend *b, const double *positions,
                                      wg_error *err) {
  int i, k;
  wg__clear_error(err);
  if (!b || !positions)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_bend_set_positions: NULL argument");
  for (i = 0; i < 3 * b->view.num_vertices; i++)
    if (!wg__isfinite(positions[i]))
      return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, i / 3,
                      "position of vertex %d is not finite", i / 3);
  memcpy(b->x, positions, (size_t)3 * b->view.num_vertices * sizeof(double));
  wg__bend_forget_drag(b);
  for (k = 0; k < b->num_handles; k++)
    if (b->handles[k].fixed)
      memcpy(b->x + 3 * b->handles[k].vertex, b->handles[k].target,
             3 * sizeof(double));
  return WG_OK;
}

WGDEF const wg_lm_problem *wg_bend_arc_problem(const wg_bend *b) {
  return b && b->arc_length ? &b->arc_problem : NULL;
}

WGDEF const wg_lm_problem *wg_bend_problem(const wg_bend *b) {
  return b ? &b->problem : NULL;
}
WGDEF double wg_bend_l2(const wg_bend *b) { return b ? b->l2 : 0.0; }
WGDEF double wg_bend_length_scale(const wg_bend *b) {
  return b ? b->length_scale : 0.0;
}

/* One LM solve with fairness weight w; accumulates into r. */
WG__PRIV wg_status wg__bend_round(wg_bend *b, wg_lm_solver *solver, double w,
                                  wg_bend_report *r, wg_error *err) {
  wg_lm_report lr;
  wg_status st;
  b->fair_scale = w / b->length_scale;
  memset(&lr, 0, sizeof lr);
  st = wg_lm_solver_run(solver, b->x, &lr, err);
  if (st != WG_OK) return st;
  if (r->rounds == 0) r->initial_cost = lr.initial_cost;
  r->rounds++;
  r->iterations += lr.iterations;
  r->cost = lr.final_cost;
  r->fairness = w;
  r->stop = lr.stop;
  r->lm = lr;
  return WG_OK;
}

WG__PRIV wg_status wg__bend_run(wg_bend *b, int first_round,
                                wg_bend_report *report, wg_error *err) {
  wg_bend_report r;
  wg_status st = WG_OK;
  double t0 = wg__seconds(), w;
  int k;
  wg__clear_error(err);
  if (!b)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_bend_solve: NULL bend");
  memset(&r, 0, sizeof r);
  wg__bend_forget_fair(b); /* the LM solve's state is the new fair state */
  w = b->fairness;
  for (k = 0; k < first_round; k++) w /= b->decay;
  for (k = first_round; k < b->rounds && st == WG_OK; k++) {
    st = wg__bend_round(b, b->solver, w, &r, err);
    w /= b->decay;
  }
  /* arc_length: from the chords' solution (the homotopy's end: started
   * from the reference, the arcs' curvature terms can fold a corner), one
   * more solve at the last fairness */
  if (st == WG_OK && b->arc_length)
    st = wg__bend_round(b, b->arc_solver, w * b->decay, &r, err);
  if (st == WG_OK) st = wg_isometry_measure(&b->view, b->x, NULL, &r.error, err);
  r.seconds = wg__seconds() - t0;
  if (st == WG_OK && report) *report = r;
  return st;
}

WGDEF wg_status wg_bend_solve(wg_bend *b, wg_bend_report *report,
                              wg_error *err) {
  return wg__bend_run(b, 0, report, err);
}

WGDEF wg_status wg_bend_resolve(wg_bend *b, wg_bend_report *report,
                                wg_error *err) {
  return wg__bend_run(b, b ? b->rounds - 1 : 0, report, err);
}

/* ---- frozen-matrix re-solve ---------------------------------------------- */

/* wg_bend_resolve_frozen runs up to two stages, each on its own kept
 * factorisation: stage 0 follows the handles with wg_bend_solve's energy
 * (the fair state, fairness at the last round's weight); stage 1 (the
 * isometric mode) projects that state onto the isometry constraints. */
typedef struct wg__bend_stage {
  wg_cholesky *chol;
  int valid, steps; /* factor usable; chord steps since it was made */
} wg__bend_stage;

/* A stage's normal matrix: the triplets of its lower triangle, made once
 * (its blocks' entries in block order, then stage 1's damping entries,
 * then the diagonal), their compressed matrix and each triplet's entry
 * in it. Stage 0 has every block; stage 1 leaves out the fairness and
 * edge blocks, so its pattern is the faces' (no second neighbours along
 * the grid lines): half the factor and a third of the flops at 65 x 65. */
typedef struct wg__bend_normal {
  int ntrip;
  int *row, *col, *slot;
  double *val;
  wg_sparse *A;
} wg__bend_normal;

typedef struct wg__bend_frozen {
  int nfree, max_vars, max_res;
  int have_targets, have_drag; /* tlast set; dprev/tmove from a re-solve */
  int have_fair;          /* xfair: the last re-solve's stage-0 state */
  int have_proj;          /* xproj: its accepted projection */
  int exact0;             /* stage 0 with the fresh gradient J(x)^T r */
  double *tlast, *tmove;  /* 3 per handle: targets at the last re-solve's
                             start, and that re-solve's handle move */
  double *dprev, *xstart; /* num_vars: that re-solve's displacement (of
                             the fair state), and the current one's start */
  double *xfair, *xproj;  /* num_vars: the last re-solve's fair state and
                             its projection (the positions it returned) */
  int *fmap;              /* per variable: free index or -1 */
  wg__bend_normal nm[2];  /* per stage: its normal matrix */
  double *g, *dx, *xold;  /* nfree, nfree, num_vars */
  double *xb, *rb, *jb;   /* one block's gather, residuals, Jacobian */
  double *jfix[2];        /* two stages: per stage, every block's Jacobian
                             at the state where its matrix was factored */
  wg__bend_stage stage[2];
  double *aa;             /* Anderson history: 2 M + 2 vectors of nfree */
  int aa_count, aa_head, aa_prev; /* pairs kept, next slot, f/u kept */
} wg__bend_frozen;

#define WG__BEND_AA_M 5 /* Anderson depth */

WG__PRIV void wg__bend_frozen_free(wg_bend *b) {
  wg__bend_frozen *f = b->frozen;
  const wg_allocator *a = &b->allocator;
  int k;
  if (!f) return;
  wg_cholesky_free(f->stage[0].chol);
  wg_cholesky_free(f->stage[1].chol);
  for (k = 0; k < 2; k++) {
    wg_sparse_free(f->nm[k].A);
    wg__free(a, f->nm[k].row);
    wg__free(a, f->nm[k].col);
    wg__free(a, f->nm[k].slot);
    wg__free(a, f->nm[k].val);
  }
  wg__free(a, f->fmap);
  wg__free(a, f->g);
  wg__free(a, f->dx);
  wg__free(a, f->xold);
  wg__free(a, f->xb);
  wg__free(a, f->rb);
  wg__free(a, f->jb);
  wg__free(a, f->jfix[0]);
  wg__free(a, f->jfix[1]);
  wg__free(a, f->tlast);
  wg__free(a, f->tmove);
  wg__free(a, f->dprev);
  wg__free(a, f->xstart);
  wg__free(a, f->xfair);
  wg__free(a, f->xproj);
  wg__free(a, f->aa);
  wg__free(a, f);
  b->frozen = NULL;
}

WGDEF void wg_bend_refactor(wg_bend *b) {
  if (b && b->frozen) b->frozen->stage[0].valid = b->frozen->stage[1].valid = 0;
}

WG__PRIV void wg__bend_forget_fair(wg_bend *b) {
  if (b->frozen) b->frozen->have_fair = b->frozen->have_proj = 0;
}

WG__PRIV void wg__bend_forget_drag(wg_bend *b) {
  if (b->frozen) b->frozen->have_targets = b->frozen->have_drag = 0;
  wg__bend_forget_fair(b);
}

/* A fixed handle moved: the kept fair state moves with it. */
WG__PRIV void wg__bend_frozen_fix(wg_bend *b, int v, const double *p) {
  if (b->frozen && b->frozen->have_fair)
    memcpy(b->frozen->xfair + 3 * v, p, 3 * sizeof(double));
}

/* Does the re-solve run stage 1? (Without fairness the fair state is
 * the constraints' own least-squares point.) */
WG__PRIV int wg__bend_two_stages(const wg_bend *b) {
  return b->resolve_mode == WG_BEND_RESOLVE_ISOMETRIC && b->has_fairness;
}

/* A stage's triplet arrays, ntrip of each. */
WG__PRIV int wg__bend_normal_alloc(const wg_allocator *a, wg__bend_normal *n,
                                   size_t ntrip) {
  n->row = WG__ALLOC(a, int, ntrip);
  n->col = WG__ALLOC(a, int, ntrip);
  n->slot = WG__ALLOC(a, int, ntrip);
  n->val = WG__CALLOC(a, double, ntrip);
  return n->row && n->col && n->slot && n->val;
}

/* Allocate the frozen state's arrays (sizes counted by the caller). */
WG__PRIV int wg__bend_frozen_alloc(wg_bend *b, const size_t *ntrip,
                                   size_t njac) {
  wg__bend_frozen *f = b->frozen;
  const wg_allocator *a = &b->allocator;
  size_t nv = (size_t)b->problem.num_vars, nt = 3 * (size_t)b->num_handles + 1;
  int two = wg__bend_two_stages(b);
  if (!wg__bend_normal_alloc(a, &f->nm[0], ntrip[0]) ||
      (two && !wg__bend_normal_alloc(a, &f->nm[1], ntrip[1])))
    return 0;
  f->g = WG__ALLOC(a, double, f->nfree);
  f->dx = WG__ALLOC(a, double, f->nfree > f->max_res ? f->nfree : f->max_res);
  f->xold = WG__ALLOC(a, double, nv);
  f->xb = WG__ALLOC(a, double, f->max_vars);
  f->rb = WG__ALLOC(a, double, f->max_res);
  f->jb = WG__ALLOC(a, double, (size_t)f->max_res * (size_t)f->max_vars);
  f->tlast = WG__ALLOC(a, double, nt);
  f->tmove = WG__CALLOC(a, double, nt);
  f->dprev = WG__ALLOC(a, double, nv);
  f->xstart = WG__ALLOC(a, double, nv);
  f->aa = WG__ALLOC(a, double, (size_t)(2 * WG__BEND_AA_M + 2) *
                                   (size_t)(f->nfree > 0 ? f->nfree : 1));
  if (wg__bend_two_stages(b)) {
    f->jfix[0] = WG__ALLOC(a, double, njac);
    f->jfix[1] = WG__ALLOC(a, double, njac);
    f->xfair = WG__ALLOC(a, double, nv);
    f->xproj = WG__ALLOC(a, double, nv);
  }
  return f->g && f->dx && f->xold && f->xb && f->rb && f->jb && f->tlast &&
         f->tmove && f->dprev && f->xstart && f->aa &&
         (!wg__bend_two_stages(b) ||
          (f->jfix[0] && f->jfix[1] && f->xfair && f->xproj));
}

/* Does block bl count in stage `stage`? Stage 1 (the projection) leaves
 * out the fairness and edge blocks: only the constraints and handles. */
WG__PRIV int wg__bend_in_stage(const wg_lm_block *bl, int stage) {
  return !stage ||
         (bl->eval != wg__bend_eval_fair && bl->eval != wg__bend_eval_edges);
}

/* Stage 1's damping: the Laplacian of the step, w^2 |dx_u - dx_v|^2 over
 * every face side uv (interior edges twice): per coordinate the entries
 * (u,u), (v,v) and (u,v) of the free ones, which lie in the faces'
 * pattern. A Levenberg-Marquardt damping D^T D other than the identity
 * (Marquardt 1963, More 1978): it holds back the rough modes the quad
 * constraints barely see (a checkerboard offset changes every edge) and
 * keeps the pattern sparse. layout: write rows/columns from t; else
 * write the values w2, -w2. Returns t past the entries. */
WG__PRIV size_t wg__bend_damping(const wg_bend *b, wg__bend_normal *n,
                                 int layout, size_t t, double w2) {
  const wg_mesh *m = &b->view;
  const int *fm = b->frozen->fmap;
  int f, k, c;
  for (f = 0; f < m->num_faces; f++) {
    int o = m->face_offsets[f], nc = m->face_offsets[f + 1] - o;
    for (k = 0; k < nc; k++) {
      int u = m->face_vertices[o + k], v = m->face_vertices[o + (k + 1) % nc];
      for (c = 0; c < 3; c++) {
        int cu = fm[3 * u + c], cv = fm[3 * v + c], d[3], nd = 0, e;
        if (cu >= 0) d[nd++] = cu;
        if (cv >= 0) d[nd++] = cv;
        for (e = 0; e < nd + (nd == 2); e++, t++) {
          if (!layout) {
            n->val[t] = e < nd ? w2 : -w2;
          } else if (e < nd) {
            n->row[t] = n->col[t] = d[e];
          } else {
            n->row[t] = cu > cv ? cu : cv;
            n->col[t] = cu > cv ? cv : cu;
          }
        }
      }
    }
  }
  return t;
}

/* Lay out stage `stage`'s triplets: its blocks' lower-triangle J^T J
 * entries over the free variables, stage 1's damping, the diagonal.
 * With n NULL only counts them. */
WG__PRIV size_t wg__bend_normal_layout(const wg_bend *b, int stage,
                                       wg__bend_normal *n) {
  const wg__bend_frozen *f = b->frozen;
  const wg_lm_problem *p = &b->problem;
  size_t t = 0;
  int k, i, j;
  for (k = 0; k < p->num_blocks; k++) {
    const wg_lm_block *bl = &p->blocks[k];
    if (!wg__bend_in_stage(bl, stage)) continue;
    for (i = 0; i < bl->num_vars; i++)
      for (j = 0; j < bl->num_vars; j++) {
        int ci = f->fmap[bl->vars[i]], cj = f->fmap[bl->vars[j]];
        if (ci < 0 || cj < 0 || ci < cj || (ci == cj && i < j)) continue;
        if (ci == cj && i != j) continue;
        if (n) {
          n->row[t] = ci;
          n->col[t] = cj;
        }
        t++;
      }
  }
  if (stage) {
    if (n)
      t = wg__bend_damping(b, n, 1, t, 0.0);
    else /* a bound: 3 entries per coordinate of each face side */
      t += 9 * (size_t)b->view.face_offsets[b->view.num_faces];
  }
  for (i = 0; i < f->nfree; i++, t++)
    if (n) n->row[t] = n->col[t] = i;
  return t;
}

/* Allocate the frozen state and the stages' triplet patterns. */
WG__PRIV wg_status wg__bend_frozen_setup(wg_bend *b, wg_error *err) {
  const wg_allocator *a = &b->allocator;
  const wg_lm_problem *p = &b->problem;
  wg__bend_frozen *f = WG__CALLOC(a, wg__bend_frozen, 1);
  size_t ntrip[2], njac = 0;
  int k, i, two = wg__bend_two_stages(b);
  if (!f) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  b->frozen = f;
  f->fmap = WG__ALLOC(a, int, p->num_vars);
  if (!f->fmap) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  for (i = 0; i < p->num_vars; i++)
    f->fmap[i] = p->fixed[i] ? -1 : f->nfree++;
  for (k = 0; k < p->num_blocks; k++) {
    const wg_lm_block *bl = &p->blocks[k];
    njac += (size_t)bl->num_vars * (size_t)bl->num_residuals;
    if (bl->num_vars > f->max_vars) f->max_vars = bl->num_vars;
    if (bl->num_residuals > f->max_res) f->max_res = bl->num_residuals;
  }
  ntrip[0] = wg__bend_normal_layout(b, 0, NULL);
  ntrip[1] = two ? wg__bend_normal_layout(b, 1, NULL) : 0;
  if (ntrip[0] > 2147483647u || ntrip[1] > 2147483647u)
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1, "problem too large");
  if (!wg__bend_frozen_alloc(b, ntrip, njac))
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  for (k = 0; k < 1 + two; k++) /* repeated variables give fewer */
    f->nm[k].ntrip = (int)wg__bend_normal_layout(b, k, &f->nm[k]);
  return WG_OK;
}

/* Residuals of block bl at b->x into f->rb and, when jac, its Jacobian
 * into jac (analytic, or central differences; f->dx is scratch). */
WG__PRIV wg_status wg__bend_frozen_block(wg_bend *b, const wg_lm_block *bl,
                                         int k, double *jac, wg_error *err) {
  wg__bend_frozen *f = b->frozen;
  int nv = bl->num_vars, nr = bl->num_residuals, i, j, r;
  for (i = 0; i < nv; i++) f->xb[i] = b->x[bl->vars[i]];
  if (bl->eval(f->xb, f->rb, jac && bl->has_jacobian ? jac : NULL,
               bl->user) != 0)
    return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, k,
                    "residual block %d cannot be evaluated", k);
  if (!jac || bl->has_jacobian) return WG_OK;
  for (j = 0; j < nv; j++) {
    double s = f->xb[j];
    double h = wg__fd_step(s, b->lm.fd_step > 0.0 ? b->lm.fd_step
                                                  : 6.0554544523933395e-06,
                           b->lm.fd_typical);
    f->xb[j] = s + h;
    bl->eval(f->xb, f->dx, NULL, bl->user);
    for (r = 0; r < nr; r++) jac[r * nv + j] = f->dx[r];
    f->xb[j] = s - h;
    bl->eval(f->xb, f->dx, NULL, bl->user);
    for (r = 0; r < nr; r++)
      jac[r * nv + j] = (jac[r * nv + j] - f->dx[r]) / (2.0 * h);
    f->xb[j] = s;
  }
  return WG_OK;
}

/* Add block bl's lower-triangle J^T J entries to the triplet values. */
WG__PRIV void wg__bend_frozen_normal(const wg__bend_frozen *f,
                                     wg__bend_normal *nm,
                                     const wg_lm_block *bl, const double *jac,
                                     int *t) {
  int nv = bl->num_vars, nr = bl->num_residuals, i, j, r;
  for (i = 0; i < nv; i++)
    for (j = 0; j < nv; j++) {
      int ci = f->fmap[bl->vars[i]], cj = f->fmap[bl->vars[j]];
      double s = 0.0;
      if (ci < 0 || cj < 0 || ci < cj || (ci == cj && i < j)) continue;
      if (ci == cj && i != j) continue;
      for (r = 0; r < nr; r++) s += jac[r * nv + i] * jac[r * nv + j];
      nm->val[(*t)++] = s;
    }
}

/* The fairness weight of the last round, into the blocks' shared scale
 * (the frozen re-solve's stage 0; stage 1 has no fairness blocks). */
WG__PRIV void wg__bend_last_fairness(wg_bend *b) {
  double w = b->fairness;
  int k;
  for (k = 0; k + 1 < b->rounds; k++) w /= b->decay;
  b->fair_scale = w / b->length_scale;
}

/* Evaluate all blocks at b->x: cost and gradient J^T r (free variables)
 * and, when `normal` is set, the triplet values of J^T J.
 * Two stages: between factorisations the gradient uses the Jacobian J0
 * kept at the last one, g = J0^T r(x), which lies in the range of the
 * factored matrix, so a chord step cannot blow up along the near-null
 * modes of the quad constraints (a frozen-Jacobian Newton method: Kelley
 * 1995, ch. 5.4). Its fixed points have J0^T r = 0: for stage 1, r = 0
 * when J0 has full row rank (the minimum-norm Gauss-Newton step of
 * Ben-Israel 1966); for stage 0 a fair state within O(|x - x0| |r|) of
 * the energy's minimiser, which is all the projection needs when the
 * handles allow an isometry (r small).
 * Stage 1 (the projection onto the constraints): the fairness and edge
 * blocks are left out; the matrix gets the damping of the step instead
 * (wg__bend_damping), which is 0 at every iterate. */
WG__PRIV wg_status wg__bend_frozen_eval(wg_bend *b, int stage, int normal,
                                        double *cost, wg_error *err) {
  wg__bend_frozen *f = b->frozen;
  const wg_lm_problem *p = &b->problem;
  int k, i, r, t = 0, frozen_j = wg__bend_two_stages(b);
  int fresh = !frozen_j || (stage == 0 && f->exact0); /* J(x)^T r */
  size_t off = 0;
  double c = 0.0;
  wg_status st;
  memset(f->g, 0, (size_t)f->nfree * sizeof(double));
  for (k = 0; k < p->num_blocks; k++) {
    const wg_lm_block *bl = &p->blocks[k];
    int nv = bl->num_vars, nr = bl->num_residuals;
    double *jac = frozen_j && (normal || !fresh) ? f->jfix[stage] + off
                                                 : f->jb;
    off += (size_t)nv * (size_t)nr;
    if (!wg__bend_in_stage(bl, stage)) continue;
    st = wg__bend_frozen_block(b, bl, k, normal || fresh ? jac : NULL, err);
    if (st != WG_OK) return st;
    if (normal) wg__bend_frozen_normal(f, &f->nm[stage], bl, jac, &t);
    for (r = 0; r < nr; r++) {
      c += 0.5 * f->rb[r] * f->rb[r];
      for (i = 0; i < nv; i++) {
        int ci = f->fmap[bl->vars[i]];
        if (ci >= 0) f->g[ci] += jac[r * nv + i] * f->rb[r];
      }
    }
  }
  if (normal && stage) {
    double w = b->anchor_weight / b->length_scale;
    wg__bend_damping(b, &f->nm[1], 0, (size_t)t, w * w);
  }
  if (!wg__isfinite(c))
    return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, -1, "cost not finite");
  *cost = c;
  return WG_OK;
}

/* The compressed matrix of a stage's triplets, made once, and each
 * triplet's entry in it (rows are sorted in every column: binary
 * search), so that a refactorisation allocates nothing. */
WG__PRIV wg_status wg__bend_frozen_pattern(wg_bend *b, wg__bend_normal *n,
                                           wg_error *err) {
  wg_status st;
  int t;
  memset(n->val, 0, (size_t)n->ntrip * sizeof(double));
  st = wg_sparse_from_triplets(b->frozen->nfree, b->frozen->nfree, n->ntrip,
                               n->row, n->col, n->val, &b->allocator, &n->A,
                               err);
  for (t = 0; st == WG_OK && t < n->ntrip; t++) {
    int lo = n->A->colptr[n->col[t]], hi = n->A->colptr[n->col[t] + 1] - 1;
    while (lo < hi) {
      int mid = (lo + hi) / 2;
      if (n->A->rowind[mid] < n->row[t])
        lo = mid + 1;
      else
        hi = mid;
    }
    n->slot[t] = lo;
  }
  return st;
}

/* Factor J^T J (+ stage 1's damping) + mu max diag I of a stage at b->x
 * (mu = 1e-10 keeps the null modes of the quad constraints from making
 * it singular). */
WG__PRIV wg_status wg__bend_frozen_factor(wg_bend *b, int stage, double *cost,
                                          wg_error *err) {
  wg__bend_frozen *f = b->frozen;
  wg__bend_stage *s = &f->stage[stage];
  wg__bend_normal *n = &f->nm[stage];
  wg_status st = WG_OK;
  int i, t0 = n->ntrip - f->nfree;
  double dmax = 0.0;
  if (!n->A) st = wg__bend_frozen_pattern(b, n, err);
  if (st != WG_OK) return st;
  memset(n->val, 0, (size_t)n->ntrip * sizeof(double));
  st = wg__bend_frozen_eval(b, stage, 1, cost, err);
  if (st != WG_OK) return st;
  for (i = 0; i < t0; i++)
    if (n->row[i] == n->col[i] && n->val[i] > dmax) dmax = n->val[i];
  for (i = 0; i < f->nfree; i++) n->val[t0 + i] = 1e-10 * dmax + 1e-300;
  memset(n->A->values, 0, (size_t)n->A->colptr[f->nfree] * sizeof(double));
  for (i = 0; i < n->ntrip; i++) n->A->values[n->slot[i]] += n->val[i];
  if (!s->chol) {
    wg_cholesky_options co;
    memset(&co, 0, sizeof co);
    co.block_size = 3;
    co.allocator = b->allocator;
    st = wg_cholesky_analyze(n->A, &co, &s->chol, err);
  }
  if (st == WG_OK) st = wg_cholesky_factor(s->chol, n->A, err);
  s->valid = st == WG_OK;
  s->steps = 0;
  return st;
}

/* Largest |x| over the free variables (for the relative step test). */
WG__PRIV double wg__bend_free_norm(const wg_bend *b) {
  const wg__bend_frozen *f = b->frozen;
  double m = 0.0;
  int i;
  for (i = 0; i < b->problem.num_vars; i++)
    if (f->fmap[i] >= 0 && fabs(b->x[i]) > m) m = fabs(b->x[i]);
  return m;
}

/* Solve the m x m system A g = r in place (Gaussian elimination with
 * partial pivoting; A is a small Gram matrix with a ridge added).
 * Returns 0 if a pivot vanishes. */
WG__PRIV int wg__bend_small_solve(double *A, double *r, int m) {
  int i, j, k;
  for (k = 0; k < m; k++) {
    int p = k;
    for (i = k + 1; i < m; i++)
      if (fabs(A[i * m + k]) > fabs(A[p * m + k])) p = i;
    if (!(fabs(A[p * m + k]) > 0.0)) return 0;
    for (j = 0; j < m && p != k; j++) {
      double t = A[k * m + j];
      A[k * m + j] = A[p * m + j];
      A[p * m + j] = t;
    }
    if (p != k) {
      double t = r[k];
      r[k] = r[p];
      r[p] = t;
    }
    for (i = k + 1; i < m; i++) {
      double l = A[i * m + k] / A[k * m + k];
      for (j = k; j < m; j++) A[i * m + j] -= l * A[k * m + j];
      r[i] -= l * r[k];
    }
  }
  for (k = m - 1; k >= 0; k--) {
    for (j = k + 1; j < m; j++) r[k] -= A[k * m + j] * r[j];
    r[k] /= A[k * m + k];
  }
  return 1;
}

WG__PRIV void wg__bend_aa_reset(wg__bend_frozen *f) {
  f->aa_count = f->aa_head = f->aa_prev = 0;
}

/* Anderson acceleration of the chord iteration x <- x + f(x), f the
 * chord step (Anderson 1965; Walker & Ni, SIAM J. Numer. Anal. 49(4),
 * 2011, Sec. 1, "type II"): with the last m updates dX_j and changes
 * dF_j of f, gamma = argmin |f - sum gamma_j dF_j| (normal equations,
 * a ridge of 1e-12 of their trace), and the update is
 * u = f - sum gamma_j (dX_j + dF_j). u holds f on entry, the update on
 * return. A linearly converging chord iteration (the stale matrix)
 * becomes close to superlinear. */
WG__PRIV double wg__bend_dot(const double *a, const double *b, size_t n) {
  double s = 0.0;
  size_t k;
  for (k = 0; k < n; k++) s += a[k] * b[k];
  return s;
}

WG__PRIV int wg__bend_aa(wg__bend_frozen *f, double *u) {
  size_t n = (size_t)f->nfree;
  double *F = f->aa, *U = f->aa + n, *dX = f->aa + 2 * n;
  double *dF = dX + (size_t)WG__BEND_AA_M * n;
  double A[WG__BEND_AA_M * WG__BEND_AA_M], g[WG__BEND_AA_M], tr = 0.0;
  int m, i, j;
  size_t k;
  if (f->aa_prev) { /* push the pair (u_{k-1}, f_k - f_{k-1}) */
    double *x = dX + (size_t)f->aa_head * n, *y = dF + (size_t)f->aa_head * n;
    for (k = 0; k < n; k++) {
      x[k] = U[k];
      y[k] = u[k] - F[k];
    }
    f->aa_head = (f->aa_head + 1) % WG__BEND_AA_M;
    if (f->aa_count < WG__BEND_AA_M) f->aa_count++;
  }
  memcpy(F, u, n * sizeof(double));
  m = f->aa_count;
  for (i = 0; i < m; i++) {
    for (j = 0; j <= i; j++)
      A[i * m + j] = A[j * m + i] =
          wg__bend_dot(dF + (size_t)i * n, dF + (size_t)j * n, n);
    g[i] = wg__bend_dot(dF + (size_t)i * n, u, n);
    tr += A[i * m + i];
  }
  for (i = 0; i < m; i++) A[i * m + i] += 1e-12 * tr + 1e-300;
  if (m > 0 && wg__bend_small_solve(A, g, m))
    for (i = 0; i < m; i++) {
      const double *x = dX + (size_t)i * n, *y = dF + (size_t)i * n;
      for (k = 0; k < n; k++) u[k] -= g[i] * (x[k] + y[k]);
    }
  else
    m = 0;
  memcpy(U, u, n * sizeof(double));
  f->aa_prev = 1;
  return m > 0;
}

/* x = xold + dx over the free variables; returns the largest |dx|. */
WG__PRIV double wg__bend_frozen_move(wg_bend *b, const double *dx) {
  wg__bend_frozen *f = b->frozen;
  double m = 0.0;
  int i;
  for (i = 0; i < b->problem.num_vars; i++)
    if (f->fmap[i] >= 0) {
      double d = dx[f->fmap[i]];
      b->x[i] = f->xold[i] + d;
      if (fabs(d) > m) m = fabs(d);
    }
  return m;
}

/* One chord step from b->x: x += -(frozen normal matrix)^-1 g, Anderson-
 * accelerated (*accel set when the history changed it). Returns the
 * largest |dx|. */
WG__PRIV double wg__bend_frozen_step(wg_bend *b, int stage, int *accel) {
  wg__bend_frozen *f = b->frozen;
  int i;
  for (i = 0; i < f->nfree; i++) f->dx[i] = -f->g[i];
  wg_cholesky_solve(f->stage[stage].chol, f->dx, f->dx);
  f->stage[stage].steps++;
  *accel = wg__bend_aa(f, f->dx);
  memcpy(f->xold, b->x, (size_t)b->problem.num_vars * sizeof(double));
  return wg__bend_frozen_move(b, f->dx);
}

/* The resolve_tol test: every quad's diagonals and angle change, every
 * other face's pairwise distances within tol (as wg_isometry_measure
 * measures them, without its edges and areas, and stopping at the first
 * face out of tolerance: a tenth of its cost when it fails). */
WG__PRIV int wg__bend_within(const wg_bend *b, double tol) {
  const wg_mesh *m = &b->view;
  const double *p = m->positions, *x = b->x;
  int f, i, j;
  for (f = 0; f < m->num_faces; f++) {
    const int *c = m->face_vertices + m->face_offsets[f];
    int n = m->face_offsets[f + 1] - m->face_offsets[f];
    if (n == 4) {
      double a[3], d[3], ax[3], dx[3];
      if (!(wg__iso_rel_dist(p, x, c[0], c[2]) <= tol) ||
          !(wg__iso_rel_dist(p, x, c[1], c[3]) <= tol))
        return 0;
      wg__sub3(a, p + 3 * c[0], p + 3 * c[2]);
      wg__sub3(d, p + 3 * c[1], p + 3 * c[3]);
      wg__sub3(ax, x + 3 * c[0], x + 3 * c[2]);
      wg__sub3(dx, x + 3 * c[1], x + 3 * c[3]);
      if (!(fabs(wg__iso_angle(ax, dx) - wg__iso_angle(a, d)) <= tol))
        return 0;
      continue;
    }
    for (i = 0; i < n; i++)
      for (j = i + 1; j < n; j++)
        if (!(wg__iso_rel_dist(p, x, c[i], c[j]) <= tol)) return 0;
  }
  return 1;
}

/* Back along the last chord step: x = xold + t dx. */
WG__PRIV void wg__bend_frozen_scale(wg_bend *b, double t) {
  wg__bend_frozen *f = b->frozen;
  int i;
  for (i = 0; i < b->problem.num_vars; i++)
    if (f->fmap[i] >= 0) b->x[i] = f->xold[i] + t * f->dx[f->fmap[i]];
}

/* Predictor for a drag: the handles moved by m = t - tlast; if the last
 * re-solve's handle move was m0 and it displaced the free vertices by d0,
 * start from x + a d0 with a = <m, m0>/<m0, m0> (in [-2, 2]): the linear
 * extrapolation of the solution along the drag (a secant predictor of
 * continuation methods, Allgower & Georg, "Introduction to Numerical
 * Continuation Methods", SIAM 2003, ch. 2). Records m for the next call.
 * Returns 1 when it moved the state (a drag is under way). */
WG__PRIV int wg__bend_predict(wg_bend *b) {
  wg__bend_frozen *f = b->frozen;
  int i, nt = 3 * b->num_handles, moved = 0;
  double mm0 = 0.0, m0m0 = 0.0, a = 0.0;
  memcpy(f->xstart, b->x, (size_t)b->problem.num_vars * sizeof(double));
  for (i = 0; i < nt && f->have_targets; i++)
    moved |= b->handles[i / 3].target[i % 3] != f->tlast[i];
  if (moved) {
    for (i = 0; i < nt; i++) {
      double d = b->handles[i / 3].target[i % 3] - f->tlast[i];
      mm0 += d * f->tmove[i];
      m0m0 += f->tmove[i] * f->tmove[i];
      f->tmove[i] = d;
    }
    if (f->have_drag && m0m0 > 0.0) a = mm0 / m0m0;
    if (a > 2.0) a = 2.0;
    if (a < -2.0) a = -2.0;
    if (a != 0.0)
      for (i = 0; i < b->problem.num_vars; i++)
        if (f->fmap[i] >= 0) b->x[i] += a * f->dprev[i];
  }
  for (i = 0; i < nt; i++) f->tlast[i] = b->handles[i / 3].target[i % 3];
  f->have_targets = 1;
  f->have_drag = moved ? -1 : f->have_drag; /* -1: record at the end */
  return a != 0.0;
}

/* After a re-solve that followed a handle move: its displacement. */
WG__PRIV void wg__bend_record_drag(wg_bend *b) {
  wg__bend_frozen *f = b->frozen;
  int i;
  if (f->have_drag != -1) return;
  for (i = 0; i < b->problem.num_vars; i++)
    f->dprev[i] = b->x[i] - f->xstart[i];
  f->have_drag = 1;
}

/* A stage refactors at most this often per call (a drag is interactive:
 * a stage that keeps needing fresh matrices, the projection onto
 * constraints that the handles do not allow, say, stops instead). */
#define WG__BEND_MAX_REFACTORS 3
/* Along a drag whose last re-solve was projected, stage 0 of the
 * isometric mode takes at most this many steps per call: its fair state
 * need not be converged (the projection makes the result isometric, and
 * the next call goes on from it), and each of its steps costs 3-4 ms at
 * 65 x 65 (measured when introduced: the drag's mean re-solve 26-30 ms
 * -> 19-22 ms, docs/isometry.md). */
#define WG__BEND_DRAG_STAGE0_STEPS 2

/* One stage's chord iterations from b->x. */
typedef struct wg__bend_chord_run {
  int stage, max_it, measure; /* measure: the resolve_tol test */
  int it, nfact;              /* added to */
  double step_stop;           /* > 0 (stage 0): also stop on a step below
                                 it, on a relative cost decrease below
                                 1e-6, or on a rise after a decrease
                                 below 1e-3 */
  int lazy;                   /* stage 0: a rise after any accepted step,
                                 or after a step below 1e-3 length scales,
                                 also stops it (the fair state need not be
                                 converged when the projection follows:
                                 the next re-solve goes on from it, and a
                                 refactorisation costs most of a frame) */
  double cost, initial_cost;
  wg_lm_stop stop;
} wg__bend_chord_run;

/* Chord steps (Kelley 1995, ch. 5.4) on the stage's kept matrix, factored
 * here when there is none; a step that raises the cost is undone and the
 * matrix refactored there; a fresh matrix's step that raises it is
 * halved up to 40 times (backtracking, Kelley 1995, 8.1), and if none of
 * them lowers it the stage stops (the descent step is below any step
 * tolerance). Stage 1 refactors once before stopping on a small step
 * after several chord steps: a fixed point of J0 is one of J only if
 * J0 = J there. */
/* The state of one stage's chord loop. */
typedef struct wg__bend_loop {
  double cost, prev, rel, step; /* cost now and at the last accepted
                                   step, its relative decrease, |dx| */
  int refactored, checked, it, nfact0, stall;
} wg__bend_loop;

/* One chord step and its cost; an accelerated step that raises the cost
 * is retried as the plain one, a fresh matrix's step is halved up to 40
 * times while it does (backtracking, Kelley 1995, 8.1). */
WG__PRIV wg_status wg__bend_chord_try(wg_bend *b, wg__bend_chord_run *c,
                                      wg__bend_loop *l, wg_error *err) {
  wg__bend_frozen *f = b->frozen;
  int accel, h;
  double t = 1.0;
  wg_status st;
  l->step = wg__bend_frozen_step(b, c->stage, &accel);
  l->it++;
  st = wg__bend_frozen_eval(b, c->stage, 0, &l->cost, err);
  if (st == WG_OK && accel && !(l->cost <= l->prev * (1.0 + 1e-9))) {
    l->step = wg__bend_frozen_move(b, f->aa); /* the plain step f_k */
    wg__bend_aa_reset(f);
    st = wg__bend_frozen_eval(b, c->stage, 0, &l->cost, err);
  }
  for (h = 0; st == WG_OK && h < (l->refactored ? 40 : 0) &&
              !(l->cost <= l->prev * (1.0 + 1e-9));
       h++) {
    t *= 0.5;
    l->step *= 0.5;
    wg__bend_frozen_scale(b, t);
    wg__bend_aa_reset(f);
    st = wg__bend_frozen_eval(b, c->stage, 0, &l->cost, err);
  }
  return st;
}

/* (Re)factor the stage's matrix at b->x; the loop goes on from there. */
WG__PRIV wg_status wg__bend_chord_refactor(wg_bend *b, wg__bend_chord_run *c,
                                           wg__bend_loop *l, wg_error *err) {
  wg_status st = wg__bend_frozen_factor(b, c->stage, &l->cost, err);
  wg__bend_aa_reset(b->frozen);
  l->refactored = 1;
  l->prev = l->cost;
  c->nfact++;
  return st;
}

/* The step raised the cost: undo it; refactor a stale matrix, or stop
 * (a fresh one's step halved 40 times without descent is below any step
 * tolerance; stage 0 converged enough; the refactorisation cap).
 * Returns 1 when the stage stops. */
WG__PRIV int wg__bend_chord_reject(wg_bend *b, wg__bend_chord_run *c,
                                   wg__bend_loop *l, wg_status *st,
                                   wg_error *err) {
  memcpy(b->x, b->frozen->xold,
         (size_t)b->problem.num_vars * sizeof(double));
  if (l->refactored || l->step <= c->step_stop ||
      (c->step_stop > 0.0 && (l->rel <= 1e-3 || (c->lazy && l->it > 1))) ||
      (c->lazy && l->step <= 1e-3 * b->length_scale) ||
      c->nfact - l->nfact0 >= WG__BEND_MAX_REFACTORS) {
    l->cost = l->prev;
    c->stop = WG_LM_STOP_STEP;
    return 1;
  }
  *st = wg__bend_chord_refactor(b, c, l, err);
  return 0;
}

/* After an accepted step: the stopping tests. Returns 1 when the stage
 * stops (c->stop set); may refactor once (stage 1 before a step stop: a
 * fixed point of J0 is one of J only if J0 = J there). */
WG__PRIV int wg__bend_chord_done(wg_bend *b, wg__bend_chord_run *c,
                                 wg__bend_loop *l, wg_status *st,
                                 wg_error *err) {
  l->refactored = 0;
  l->rel = (l->prev - l->cost) / (l->prev > 0.0 ? l->prev : 1.0);
  l->prev = l->cost;
  /* stage 1 stalling far from r = 0: no isometry near (it would not be
     accepted, wg__bend_projected), so stop early */
  l->stall = c->stage == 1 && l->rel < 0.1 &&
                     l->cost > 1e-3 * c->initial_cost
                 ? l->stall + 1
                 : 0;
  if (l->stall >= 3) {
    c->stop = WG_LM_STOP_STEP;
    return 1;
  }
  if (l->step <= 1e-10 * (1.0 + wg__bend_free_norm(b)) ||
      l->step <= c->step_stop || (c->step_stop > 0.0 && l->rel <= 1e-6)) {
    if (c->stage == 1 && !l->checked && b->frozen->stage[1].steps > 1) {
      l->checked = 1;
      *st = wg__bend_chord_refactor(b, c, l, err);
      return 0;
    }
    c->stop = WG_LM_STOP_STEP;
    return 1;
  }
  if (c->measure && l->step <= 1e-3 * b->length_scale &&
      wg__bend_within(b, b->resolve_tol)) {
    c->stop = WG_LM_STOP_GRADIENT;
    return 1;
  }
  return 0;
}

WG__PRIV wg_status wg__bend_chord(wg_bend *b, wg__bend_chord_run *c,
                                  wg_error *err) {
  wg__bend_loop l;
  wg_status st;
  memset(&l, 0, sizeof l);
  l.rel = 1.0;
  l.nfact0 = c->nfact;
  wg__bend_last_fairness(b);
  c->stop = WG_LM_STOP_MAX_ITERATIONS;
  if (!b->frozen->stage[c->stage].valid) {
    st = wg__bend_chord_refactor(b, c, &l, err);
  } else {
    st = wg__bend_frozen_eval(b, c->stage, 0, &l.cost, err);
    l.prev = l.cost;
    wg__bend_aa_reset(b->frozen);
  }
  c->initial_cost = l.cost;
  while (st == WG_OK && l.it < c->max_it) {
    st = wg__bend_chord_try(b, c, &l, err);
    if (st != WG_OK) break;
    if (!(l.cost <= l.prev * (1.0 + 1e-9))) {
      if (wg__bend_chord_reject(b, c, &l, &st, err)) break;
      continue;
    }
    if (wg__bend_chord_done(b, c, &l, &st, err)) break;
  }
  c->it += l.it;
  c->cost = l.cost;
  return st;
}

/* Stage 1's start: the last projection moved by the fair state's
 * displacement, x = xproj + (xfair' - xfair), a first-order predictor of
 * the new projection that starts the chord steps near the state where
 * stage 1's matrix was factored; the new fair state xfair' = x is kept. */
WG__PRIV void wg__bend_proj_start(wg_bend *b) {
  wg__bend_frozen *f = b->frozen;
  int i;
  for (i = 0; i < b->problem.num_vars; i++) {
    double xf = b->x[i];
    if (f->have_fair && f->have_proj && f->fmap[i] >= 0)
      b->x[i] = f->xproj[i] + (xf - f->xfair[i]);
    f->xfair[i] = xf;
  }
}

/* Did stage 1 converge: stopped on the resolve_tol test, or on a small
 * step with its cost down by 1e-6 (the handles allow an isometry)? */
WG__PRIV int wg__bend_projected(const wg__bend_chord_run *c) {
  return c->stop == WG_LM_STOP_GRADIENT ||
         (c->stop == WG_LM_STOP_STEP && c->cost <= 1e-6 * c->initial_cost);
}

/* No isometry near the fair state: the re-solve returns the fair state,
 * so stage 0 goes on from it, now to convergence and with the fresh
 * gradient (the residual is not small here, so the frozen-Jacobian fixed
 * point would be off by O(|x - x0| |r|)). */
WG__PRIV wg_status wg__bend_fair_again(wg_bend *b, wg__bend_chord_run *c,
                                       wg_error *err) {
  wg__bend_frozen *f = b->frozen;
  wg_status st;
  memcpy(b->x, f->xfair, (size_t)b->problem.num_vars * sizeof(double));
  c->stage = 0;
  c->measure = c->lazy = 0;
  c->step_stop = 1e-5 * b->length_scale;
  f->exact0 = 1; /* the energy's own minimiser, as the energy mode */
  st = wg__bend_chord(b, c, err);
  f->exact0 = 0;
  if (st == WG_OK)
    memcpy(f->xfair, b->x, (size_t)b->problem.num_vars * sizeof(double));
  return st;
}

/* Stage 0 from the kept fair state (moved by the drag predictor); in the
 * isometric mode stage 1 from there, the fair state kept for the next
 * call. */
WG__PRIV wg_status wg__bend_frozen_stages(wg_bend *b, int max_it,
                                          wg_bend_report *r, wg_error *err) {
  wg__bend_frozen *f = b->frozen;
  wg__bend_chord_run c;
  int two = wg__bend_two_stages(b);
  size_t nx = (size_t)b->problem.num_vars * sizeof(double);
  wg_status st;
  memset(&c, 0, sizeof c);
  c.max_it = max_it;
  if (two && f->have_fair) memcpy(b->x, f->xfair, nx);
  if (wg__bend_predict(b) && two && f->have_proj &&
      max_it > WG__BEND_DRAG_STAGE0_STEPS)
    c.max_it = WG__BEND_DRAG_STAGE0_STEPS; /* not after a fallback */
  c.measure = !two && b->resolve_tol > 0.0;
  c.step_stop = two ? 1e-5 * b->length_scale : 0.0;
  c.lazy = two;
  st = wg__bend_chord(b, &c, err);
  r->initial_cost = c.initial_cost;
  if (st == WG_OK) wg__bend_record_drag(b);
  if (st == WG_OK && two) {
    wg__bend_proj_start(b);
    f->have_fair = 1;
    c.stage = 1;
    c.max_it = max_it;
    c.measure = b->resolve_tol > 0.0;
    c.step_stop = 0.0;
    st = wg__bend_chord(b, &c, err);
    f->have_proj = st == WG_OK && wg__bend_projected(&c);
    if (f->have_proj)
      memcpy(f->xproj, b->x, nx);
    else if (st == WG_OK)
      st = wg__bend_fair_again(b, &c, err);
  }
  wg__bend_last_fairness(b); /* the problem's blocks: last round's */
  r->rounds = two && f->have_proj ? 2 : 1;
  r->iterations = r->lm.iterations = c.it;
  r->refactors = c.nfact;
  r->cost = c.cost;
  r->stop = c.stop;
  return st;
}

WGDEF wg_status wg_bend_resolve_frozen(wg_bend *b, int max_iterations,
                                       wg_bend_report *report, wg_error *err) {
  wg_bend_report r;
  wg_status st = WG_OK;
  double t0 = wg__seconds();
  wg__clear_error(err);
  if (!b || max_iterations < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_bend_resolve_frozen: NULL bend or negative count");
  if (max_iterations == 0) max_iterations = 30;
  if (!b->frozen) st = wg__bend_frozen_setup(b, err);
  if (st != WG_OK) {
    wg__bend_frozen_free(b);
    return st;
  }
  memset(&r, 0, sizeof r);
  st = wg__bend_frozen_stages(b, max_iterations, &r, err);
  if (st != WG_OK) {
    wg__bend_forget_drag(b);
    return st;
  }
  st = wg_isometry_measure(&b->view, b->x, NULL, &r.error, err);
  if (st != WG_OK) return st;
  r.fairness = b->fair_scale * b->length_scale;
  r.seconds = wg__seconds() - t0;
  if (report) *report = r;
  return WG_OK;
}
/* WG-SECTION isometry implementation END */

/* ==========================================================================
 * 7. panel (implementation)
 * ========================================================================== */

/* WG-SECTION panel implementation BEGIN */

/* ---- clustering ---------------------------------------------------------- */

WG__PRIV double wg__panel_d2(const double *a, const double *b, int dim) {
  double s = 0;
  int d;
  for (d = 0; d < dim; d++) {
    double t = a[d] - b[d];
    s += t * t;
  }
  return s;
}

typedef struct wg__cluster_opts {
  int k, max_iterations;
  wg_cluster_method method;
  uint64_t seed;
  wg_allocator allocator;
} wg__cluster_opts;

WG__PRIV wg_status wg__cluster_resolve(const wg_cluster_options *o, int n,
                                      int dim, wg__cluster_opts *r,
                                      wg_error *err) {
  wg_cluster_options z;
  if (!o) {
    memset(&z, 0, sizeof z);
    o = &z;
  }
  if (!wg__resolve_allocator(&o->allocator, &r->allocator))
    return wg__fail_allocator(err, NULL, "cluster");
  if (n <= 0)
    return wg__fail(err, WG_ERR_EMPTY, NULL, 0, -1, "no points to cluster");
  if (dim < 1)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "dimension %d < 1", dim);
  if (o->k < 0 || o->k > n)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "k = %d outside [1, %d] (0 = ceil(sqrt(n)))", o->k, n);
  if ((int)o->method < 0 || (int)o->method > (int)WG_CLUSTER_CURVE)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "unknown cluster method %d", (int)o->method);
  if (o->max_iterations < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "max_iterations %d < 0", o->max_iterations);
  r->k = o->k ? o->k : (int)ceil(sqrt((double)n) - 1e-9);
  if (r->k < 1) r->k = 1;
  if (r->k > n) r->k = n;
  r->method = o->method;
  r->seed = o->seed;
  r->max_iterations = o->max_iterations ? o->max_iterations : 100;
  return WG_OK;
}

/* Mean and first principal axis of the cloud (power iteration on the
 * covariance, started from the coordinate axis of largest variance). */
WG__PRIV void wg__cluster_axis(const double *x, int n, int dim, double *mean,
                              double *cov, double *axis, double *tmp) {
  int i, a, b = 0, it;
  double best = -1;
  for (a = 0; a < dim; a++) mean[a] = 0;
  for (i = 0; i < n; i++)
    for (a = 0; a < dim; a++) mean[a] += x[(size_t)i * dim + a];
  for (a = 0; a < dim; a++) mean[a] /= n;
  for (a = 0; a < dim * dim; a++) cov[a] = 0;
  for (i = 0; i < n; i++)
    for (a = 0; a < dim; a++)
      for (b = 0; b < dim; b++)
        cov[a * dim + b] += (x[(size_t)i * dim + a] - mean[a]) *
                            (x[(size_t)i * dim + b] - mean[b]);
  for (a = 0; a < dim; a++) {
    axis[a] = 0;
    if (cov[a * dim + a] > best) {
      best = cov[a * dim + a];
      b = a;
    }
  }
  axis[b] = 1;
  for (it = 0; it < 200; it++) {
    double nn = 0;
    for (a = 0; a < dim; a++) {
      tmp[a] = 0;
      for (b = 0; b < dim; b++) tmp[a] += cov[a * dim + b] * axis[b];
      nn += tmp[a] * tmp[a];
    }
    nn = sqrt(nn);
    if (!(nn > 0)) break;
    for (a = 0; a < dim; a++) axis[a] = tmp[a] / nn;
  }
}

/* k-means++ seeding (Arthur & Vassilvitskii 2007) with the exact
 * triangle-inequality pruning of Raff (2021, "Exact acceleration of
 * k-means++ and k-means||"): the points assigned to centre g cannot move to
 * a new centre c when d(g, c) >= 2 max_i d(x_i, g). Points of each centre
 * are kept in a singly linked list. On return labels[i] is the nearest seed
 * and centers hold the seeds. */
WG__PRIV void wg__kmeanspp(const double *x, int n, int dim, int k,
                          wg_rng *rng, double *centers, int *labels,
                          double *d2, int *next, int *head, double *gsum,
                          double *gmax) {
  int i, c, g;
  int first = (int)wg_rng_below(rng, (uint64_t)n);
  memcpy(centers, x + (size_t)first * dim, sizeof(double) * (size_t)dim);
  gsum[0] = 0;
  gmax[0] = 0;
  for (i = 0; i < n; i++) {
    d2[i] = wg__panel_d2(x + (size_t)i * dim, centers, dim);
    labels[i] = 0;
    next[i] = i + 1 < n ? i + 1 : -1;
    gsum[0] += d2[i];
    if (d2[i] > gmax[0]) gmax[0] = d2[i];
  }
  head[0] = 0;
  for (c = 1; c < k; c++) {
    double total = 0, r, acc = 0;
    int pick = -1;
    double *cc = centers + (size_t)c * dim;
    for (g = 0; g < c; g++) total += gsum[g];
    if (total > 0) {
      r = wg_rng_uniform(rng) * total;
      for (g = 0; g < c && pick < 0; g++) {
        if (acc + gsum[g] < r && g + 1 < c) {
          acc += gsum[g];
          continue;
        }
        for (i = head[g]; i >= 0; i = next[i]) {
          if (d2[i] > 0) pick = i;
          acc += d2[i];
          if (acc >= r && pick >= 0) break;
        }
      }
    }
    if (pick < 0) pick = (int)wg_rng_below(rng, (uint64_t)n);
    memcpy(cc, x + (size_t)pick * dim, sizeof(double) * (size_t)dim);
    head[c] = -1;
    gsum[c] = 0;
    gmax[c] = 0;
    for (g = 0; g < c; g++) {
      int prev = -1, nxt;
      double s = 0, mx = 0;
      if (wg__panel_d2(centers + (size_t)g * dim, cc, dim) >= 4 * gmax[g])
        continue;
      for (i = head[g]; i >= 0; i = nxt) {
        double dn = wg__panel_d2(x + (size_t)i * dim, cc, dim);
        nxt = next[i];
        if (dn < d2[i]) {
          if (prev < 0) head[g] = nxt; else next[prev] = nxt;
          next[i] = head[c];
          head[c] = i;
          labels[i] = c;
          d2[i] = dn;
          gsum[c] += dn;
          if (dn > gmax[c]) gmax[c] = dn;
        } else {
          s += d2[i];
          if (d2[i] > mx) mx = d2[i];
          prev = i;
        }
      }
      gsum[g] = s;
      gmax[g] = mx;
    }
  }
}

/* Cluster means from labels; sizes. Empty clusters keep their centre. */
WG__PRIV void wg__cluster_means(const double *x, int n, int dim, int k,
                               const int *labels, double *centers,
                               int *sizes, double *sums) {
  int i, j, d;
  for (j = 0; j < k; j++) sizes[j] = 0;
  for (j = 0; j < k * dim; j++) sums[j] = 0;
  for (i = 0; i < n; i++) {
    sizes[labels[i]]++;
    for (d = 0; d < dim; d++)
      sums[(size_t)labels[i] * dim + d] += x[(size_t)i * dim + d];
  }
  for (j = 0; j < k; j++)
    if (sizes[j])
      for (d = 0; d < dim; d++)
        centers[(size_t)j * dim + d] = sums[(size_t)j * dim + d] / sizes[j];
}


/* (key, index) pairs sorted by key then index: a total order, so every
 * sort is deterministic. */
typedef struct wg__keyidx {
  double key;
  int idx;
} wg__keyidx;

WG__PRIV int wg__keyidx_cmp(const void *pa, const void *pb) {
  const wg__keyidx *a = (const wg__keyidx *)pa, *b = (const wg__keyidx *)pb;
  if (a->key < b->key) return -1;
  if (a->key > b->key) return 1;
  return (a->idx > b->idx) - (a->idx < b->idx);
}

WG__PRIV double wg__project(const double *x, const double *mean,
                           const double *axis, int dim) {
  double p = 0;
  int d;
  for (d = 0; d < dim; d++) p += (x[d] - mean[d]) * axis[d];
  return p;
}

/* Offer centre j at distance d to the running best pair (ties: the lower
 * index, as a brute-force scan would keep). */
WG__PRIV void wg__offer(int j, double d, int *best, double *b1, double *b2) {
  if (d < *b1 || (d == *b1 && j < *best)) {
    *b2 = *b1;
    *b1 = d;
    *best = j;
  } else if (d < *b2) {
    *b2 = d;
  }
}

/* Nearest and second-nearest centre to xi, searching outwards from xi's
 * place in the centres sorted by their first coordinate (pxi = xi[0]): a
 * coordinate gap is a lower bound of the distance (and exact: no rounding
 * beyond that of the distance itself), so the search stops when the gap
 * exceeds the second-best distance. `skip` is left out (it is the
 * caller's current centre, already in *best / *d1, or -1). Distances in
 * and out; compared squared inside. */
WG__PRIV void wg__nearest2(const double *xi, double pxi, int dim,
                          const double *centers, const wg__keyidx *ck, int k,
                          int skip, int *best, double *d1, double *d2) {
  int lo = 0, hi = k, mid;
  double b1 = *d1 * *d1, b2 = *d2 * *d2; /* squared (HUGE_VAL stays) */
  while (lo < hi) {
    mid = lo + (hi - lo) / 2;
    if (ck[mid].key < pxi) lo = mid + 1; else hi = mid;
  }
  hi = lo;
  lo = lo - 1;
  while (lo >= 0 || hi < k) {
    double gl = lo >= 0 ? pxi - ck[lo].key : HUGE_VAL;
    double gh = hi < k ? ck[hi].key - pxi : HUGE_VAL;
    double gap, d;
    int j;
    if (gl <= gh) {
      j = ck[lo--].idx;
      gap = gl;
    } else {
      j = ck[hi++].idx;
      gap = gh;
    }
    if (gap * gap > b2) break;
    if (j == skip) continue;
    d = wg__panel_d2(xi, centers + (size_t)j * dim, dim);
    wg__offer(j, d, best, &b1, &b2);
  }
  *d1 = sqrt(b1);
  *d2 = sqrt(b2);
}

/* ---- uniform grid over the centres (first two coordinates) ---------------
 * Exact nearest and second-nearest centre queries for 2-D points: cells
 * of side h over the bounding box of the centres in the cloud's principal
 * frame (a rotation: distances are unchanged, and features near a line
 * fill a thin row of cells instead of a diagonal), about one centre per
 * cell, visited in square rings around the query's cell; cells whose box
 * is farther than the second-best distance are skipped, and the search
 * stops once the query's distance to the unvisited part of the plane
 * exceeds it (the cell technique of Bentley, Weide & Yao 1980, "Optimal
 * expected-time algorithms for closest point problems", ACM TOMS 6(4)).
 * Distances themselves are computed in the original coordinates. Within a
 * cell centres are in index order: deterministic. */
#ifndef WG__CGRID_CELLS
#define WG__CGRID_CELLS 1 /* grid cells per centre */
#endif
typedef struct wg__cgrid {
  double x0, y0, h;
  double m[2], a[2]; /* grid frame: origin and first axis (second: a^perp) */
  int nx, ny;
  int *start; /* nx*ny + 1 (at most 3 C k + 2, C = WG__CGRID_CELLS) */
  int *idx;   /* k centre indices, cell by cell */
} wg__cgrid;

WG__PRIV int wg__cgrid_cell(double v, double v0, double h, int m) {
  double c = floor((v - v0) / h);
  if (!(c > 0)) return 0;
  if (c >= m - 1) return m - 1;
  return (int)c;
}

/* Coordinates of a point in the grid's frame (the cloud's principal axes:
 * features near a line then fill a thin row of cells, not a diagonal). */
WG__PRIV void wg__cgrid_frame(const wg__cgrid *g, const double *x,
                             double *pq) {
  double dx = x[0] - g->m[0], dy = x[1] - g->m[1];
  pq[0] = dx * g->a[0] + dy * g->a[1];
  pq[1] = -dx * g->a[1] + dy * g->a[0];
}

WG__PRIV void wg__cgrid_build(wg__cgrid *g, const double *centers, int k,
                             int dim) {
  double xmin = HUGE_VAL, xmax = -HUGE_VAL, ymin = HUGE_VAL, ymax = -HUGE_VAL;
  double wx, wy, h, cj[2];
  int j, c, cells;
  for (j = 0; j < k; j++) {
    wg__cgrid_frame(g, centers + (size_t)j * dim, cj);
    if (cj[0] < xmin) xmin = cj[0];
    if (cj[0] > xmax) xmax = cj[0];
    if (cj[1] < ymin) ymin = cj[1];
    if (cj[1] > ymax) ymax = cj[1];
  }
  wx = xmax - xmin;
  wy = ymax - ymin;
  /* h >= sqrt(area / k) and >= the longer side / k: at most 3k + 1 cells */
  h = sqrt(wx * wy / ((double)WG__CGRID_CELLS * k));
  if (h < (wx > wy ? wx : wy) / ((double)WG__CGRID_CELLS * k))
    h = (wx > wy ? wx : wy) / ((double)WG__CGRID_CELLS * k);
  if (!(h > 0) || !wg__isfinite(h)) h = 1;
  g->x0 = xmin;
  g->y0 = ymin;
  g->h = h;
  g->nx = (int)(wx / h) + 1;
  g->ny = (int)(wy / h) + 1;
  if (g->nx > WG__CGRID_CELLS * k + 1) g->nx = WG__CGRID_CELLS * k + 1;
  if (g->ny > WG__CGRID_CELLS * k + 1) g->ny = WG__CGRID_CELLS * k + 1;
  while ((double)g->nx * g->ny > 3.0 * WG__CGRID_CELLS * k + 1) {
    /* rounding guard */
    if (g->nx >= g->ny) g->nx--; else g->ny--;
  }
  cells = g->nx * g->ny;
  for (c = 0; c <= cells; c++) g->start[c] = 0;
  for (j = 0; j < k; j++) {
    wg__cgrid_frame(g, centers + (size_t)j * dim, cj);
    c = wg__cgrid_cell(cj[1], g->y0, h, g->ny) * g->nx +
        wg__cgrid_cell(cj[0], g->x0, h, g->nx);
    g->start[c + 1]++;
  }
  for (c = 0; c < cells; c++) g->start[c + 1] += g->start[c];
  for (j = 0; j < k; j++) { /* start[c] runs ahead, then is shifted back */
    wg__cgrid_frame(g, centers + (size_t)j * dim, cj);
    c = wg__cgrid_cell(cj[1], g->y0, h, g->ny) * g->nx +
        wg__cgrid_cell(cj[0], g->x0, h, g->nx);
    g->idx[g->start[c]++] = j;
  }
  for (c = cells; c > 0; c--) g->start[c] = g->start[c - 1];
  g->start[0] = 0;
}

/* Scan cell (cx, cy) unless its box is farther than the second-best
 * distance; distances squared. Boxes: column i holds x in
 * [x0 + i h, x0 + (i + 1) h), the last one unbounded above (clamped
 * members), with a small slack for rounding. */
WG__PRIV void wg__cgrid_scan(const wg__cgrid *g, int cx, int cy,
                            const double *pq, const double *xi, int dim,
                            const double *centers, int skip, int *best,
                            double *b1, double *b2) {
  int c = cy * g->nx + cx, q;
  double lo, dx = 0, dy = 0, slack = 1e-9 * g->h;
  if (g->start[c] == g->start[c + 1]) return;
  lo = g->x0 + cx * g->h - slack;
  if (pq[0] < lo) dx = lo - pq[0];
  else if (cx < g->nx - 1 && pq[0] > lo + g->h + 2 * slack)
    dx = pq[0] - (lo + g->h + 2 * slack);
  lo = g->y0 + cy * g->h - slack;
  if (pq[1] < lo) dy = lo - pq[1];
  else if (cy < g->ny - 1 && pq[1] > lo + g->h + 2 * slack)
    dy = pq[1] - (lo + g->h + 2 * slack);
  if (dx * dx + dy * dy > *b2) return;
  for (q = g->start[c]; q < g->start[c + 1]; q++) {
    int j = g->idx[q];
    if (j == skip) continue;
    wg__offer(j, wg__panel_d2(xi, centers + (size_t)j * dim, dim), best, b1,
              b2);
  }
}

/* Same contract as wg__nearest2 (distances, not squared), through the
 * grid. */
WG__PRIV void wg__cgrid_nearest2(const wg__cgrid *g, const double *xi,
                                int dim, const double *centers, int skip,
                                int *best, double *d1, double *d2) {
  int cx, cy, r, i;
  double b1 = *d1 * *d1, b2 = *d2 * *d2; /* squared (HUGE_VAL stays) */
  double pq[2];
  wg__cgrid_frame(g, xi, pq);
  cx = wg__cgrid_cell(pq[0], g->x0, g->h, g->nx);
  cy = wg__cgrid_cell(pq[1], g->y0, g->h, g->ny);
  for (r = 0;; r++) {
    double lb = HUGE_VAL, t;
    int ilo = cx - r, ihi = cx + r, jlo = cy - r, jhi = cy + r;
    int a0 = ilo > 0 ? ilo : 0, a1 = ihi < g->nx - 1 ? ihi : g->nx - 1;
    if (r == 0) {
      wg__cgrid_scan(g, cx, cy, pq, xi, dim, centers, skip, best, &b1,
                         &b2);
    } else {
      if (jlo >= 0)
        for (i = a0; i <= a1; i++)
          wg__cgrid_scan(g, i, jlo, pq, xi, dim, centers, skip, best, &b1,
                         &b2);
      if (jhi < g->ny)
        for (i = a0; i <= a1; i++)
          wg__cgrid_scan(g, i, jhi, pq, xi, dim, centers, skip, best, &b1,
                         &b2);
      for (i = (jlo + 1 > 0 ? jlo + 1 : 0);
           i <= (jhi - 1 < g->ny - 1 ? jhi - 1 : g->ny - 1); i++) {
        if (ilo >= 0)
          wg__cgrid_scan(g, ilo, i, pq, xi, dim, centers, skip, best, &b1,
                         &b2);
        if (ihi < g->nx)
          wg__cgrid_scan(g, ihi, i, pq, xi, dim, centers, skip, best, &b1,
                         &b2);
      }
    }
    /* distance to the unvisited cells (sides at the grid's edge have
       nothing beyond them) */
    if (ilo > 0 && (t = pq[0] - (g->x0 + ilo * g->h)) < lb) lb = t;
    if (ihi < g->nx - 1 && (t = g->x0 + (ihi + 1) * g->h - pq[0]) < lb) lb = t;
    if (jlo > 0 && (t = pq[1] - (g->y0 + jlo * g->h)) < lb) lb = t;
    if (jhi < g->ny - 1 && (t = g->y0 + (jhi + 1) * g->h - pq[1]) < lb) lb = t;
    if (lb == HUGE_VAL) break;
    lb -= 1e-9 * g->h; /* slack: rounding of the cell index */
    if (lb > 0 && lb * lb > b2) break;
  }
  *d1 = sqrt(b1);
  *d2 = sqrt(b2);
}

typedef struct wg__lloyd_ws {
  double *u, *l, *px, *s, *drift, *old, *sums, *mean, *axis;
  wg__keyidx *ck;
  int *sizes;
  wg__cgrid grid; /* used when dim == 2 (start: 3 C k + 2, idx: k) */
} wg__lloyd_ws;

/* Nearest and second-nearest centre: the grid for dim 2, otherwise the
 * centres sorted by their first coordinate (in dim 1 a binary search plus
 * a few steps; K-only features). */
WG__PRIV void wg__nearest_any(const wg__lloyd_ws *w, const double *xi,
                             int dim, const double *centers, int k,
                             int skip, int *best, double *d1, double *d2) {
  if (dim == 2)
    wg__cgrid_nearest2(&w->grid, xi, dim, centers, skip, best, d1, d2);
  else
    wg__nearest2(xi, xi[0], dim, centers, w->ck, k, skip, best, d1, d2);
}

/* Rebuild the search structure of the current centres. */
WG__PRIV void wg__centres_index(wg__lloyd_ws *w, const double *centers,
                               int k, int dim) {
  int j;
  if (dim == 2) {
    w->grid.m[0] = w->mean[0];
    w->grid.m[1] = w->mean[1];
    w->grid.a[0] = w->axis[0];
    w->grid.a[1] = w->axis[1];
    wg__cgrid_build(&w->grid, centers, k, dim);
    return;
  }
  for (j = 0; j < k; j++) {
    w->ck[j].key = centers[(size_t)j * dim];
    w->ck[j].idx = j;
  }
  qsort(w->ck, (size_t)k, sizeof(wg__keyidx), wg__keyidx_cmp);
}


/* Label every point with its nearest centre (exact; ties: lower index). */
WG__PRIV void wg__assign_all(const double *x, int n, int dim, int k,
                            const double *centers, int *labels,
                            wg__lloyd_ws *w) {
  int i;
  wg__centres_index(w, centers, k, dim);
  for (i = 0; i < n; i++) {
    int b = -1;
    double d1 = HUGE_VAL, d2 = HUGE_VAL;
    wg__nearest_any(w, x + (size_t)i * dim, dim, centers, k, -1, &b, &d1,
                    &d2);
    labels[i] = b;
  }
}

/* k-means++ seeds drawn from a uniform random subsample of m points when
 * n > m (Bradley & Fayyad 1998, "Refining initial points for k-means
 * clustering", ICML: initial centres from subsamples); the seeding costs
 * O(m k) instead of O(n k), then every point is labelled with its nearest
 * seed. perm: n ints; sub: m * dim doubles; the others as wg__kmeanspp
 * (sized m). */
WG__PRIV void wg__seed_subsample(const double *x, int n, int dim, int k,
                                int m, wg_rng *rng, double *centers,
                                int *labels, int *perm, double *sub,
                                int *sublab, double *d2, int *next,
                                int *head, double *gsum, double *gmax,
                                wg__lloyd_ws *w) {
  int i;
  for (i = 0; i < n; i++) perm[i] = i;
  for (i = 0; i < m; i++) { /* partial Fisher-Yates */
    int j = i + (int)wg_rng_below(rng, (uint64_t)(n - i)), t = perm[i];
    perm[i] = perm[j];
    perm[j] = t;
  }
  for (i = 0; i < m; i++)
    memcpy(sub + (size_t)i * dim, x + (size_t)perm[i] * dim,
           sizeof(double) * (size_t)dim);
  wg__kmeanspp(sub, m, dim, k, rng, centers, sublab, d2, next, head, gsum,
               gmax);
  wg__assign_all(x, n, dim, k, centers, labels, w);
}

/* Lloyd iterations from the given labels with Hamerly's (2010) upper and
 * lower bounds: a point is looked at only when its upper bound exceeds
 * both half the distance from its centre to the nearest other centre and
 * its lower bound on the second-nearest distance. Returns iterations. */
WG__PRIV int wg__lloyd(const double *x, int n, int dim, int k,
                      double *centers, int *labels, int max_it,
                      wg__lloyd_ws *w) {
  int i, j, it, r1 = -1, d;
  double m1 = 0, m2 = 0;
  for (i = 0; i < n; i++) {
    w->u[i] = HUGE_VAL;
    w->l[i] = 0;
  }
  wg__cluster_means(x, n, dim, k, labels, centers, w->sizes, w->sums);
  for (it = 0; it < max_it; it++) {
    int changed = 0;
    wg__centres_index(w, centers, k, dim);
    for (j = 0; j < k; j++) {
      int b = -1;
      double d1 = HUGE_VAL, d2 = HUGE_VAL;
      const double *cj = centers + (size_t)j * dim;
      wg__nearest_any(w, cj, dim, centers, k, j, &b, &d1, &d2);
      w->s[j] = 0.5 * d1;
    }
    /* one pass: the previous round's drift is applied to the bounds here,
       and the sums of moved points are updated incrementally (Hamerly
       2010, Alg. 2) */
    for (i = 0; i < n; i++) {
      int a = labels[i], b;
      const double *xi = x + (size_t)i * dim;
      double m, d1, d2;
      if (r1 >= 0) {
        w->u[i] += w->drift[a];
        w->l[i] -= a == r1 ? m2 : m1;
      }
      m = w->s[a] > w->l[i] ? w->s[a] : w->l[i];
      if (w->u[i] <= m) continue;
      w->u[i] = sqrt(wg__panel_d2(xi, centers + (size_t)a * dim, dim));
      if (w->u[i] <= m) continue;
      b = a;
      d1 = w->u[i];
      d2 = HUGE_VAL;
      wg__nearest_any(w, xi, dim, centers, k, a, &b, &d1, &d2);
      w->u[i] = d1;
      w->l[i] = d2;
      if (b != a) {
        labels[i] = b;
        w->sizes[a]--;
        w->sizes[b]++;
        for (d = 0; d < dim; d++) {
          w->sums[(size_t)a * dim + d] -= xi[d];
          w->sums[(size_t)b * dim + d] += xi[d];
        }
        changed++;
      }
    }
    if (!changed) break;
    memcpy(w->old, centers, sizeof(double) * (size_t)k * (size_t)dim);
    m1 = m2 = 0;
    r1 = 0;
    for (j = 0; j < k; j++) {
      if (w->sizes[j])
        for (d = 0; d < dim; d++)
          centers[(size_t)j * dim + d] =
              w->sums[(size_t)j * dim + d] / w->sizes[j];
      w->drift[j] = sqrt(wg__panel_d2(w->old + (size_t)j * dim,
                                      centers + (size_t)j * dim, dim));
      if (w->drift[j] > m1) {
        m2 = m1;
        m1 = w->drift[j];
        r1 = j;
      } else if (w->drift[j] > m2) {
        m2 = w->drift[j];
      }
    }
  }
  return it;
}

WG__PRIV int wg__fill_empty(const double *x, int n, int dim, int k,
                           double *centers, int *labels, int *sizes,
                           double *sums);

/* Lloyd, then up to 3 rounds of refilling empty clusters and Lloyd again;
 * centres are the means on return. Returns iterations. */
WG__PRIV int wg__lloyd_full(const double *x, int n, int dim, int k,
                           double *centers, int *labels, int max_it,
                           wg__lloyd_ws *w) {
  int it = wg__lloyd(x, n, dim, k, centers, labels, max_it, w), r;
  for (r = 0; r < 3; r++) {
    if (!wg__fill_empty(x, n, dim, k, centers, labels, w->sizes, w->sums))
      break;
    it += wg__lloyd(x, n, dim, k, centers, labels, max_it, w);
  }
  wg__cluster_means(x, n, dim, k, labels, centers, w->sizes, w->sums);
  return it;
}

/* Give every empty cluster the point farthest from its centre (taken
 * from a cluster of two or more). Returns how many were filled. */
WG__PRIV int wg__fill_empty(const double *x, int n, int dim, int k,
                           double *centers, int *labels, int *sizes,
                           double *sums) {
  int j, i, filled = 0;
  wg__cluster_means(x, n, dim, k, labels, centers, sizes, sums);
  for (j = 0; j < k; j++) {
    int far = -1;
    double dmax = -1;
    if (sizes[j]) continue;
    for (i = 0; i < n; i++) {
      double d;
      if (sizes[labels[i]] < 2) continue;
      d = wg__panel_d2(x + (size_t)i * dim,
                       centers + (size_t)labels[i] * dim, dim);
      if (d > dmax) {
        dmax = d;
        far = i;
      }
    }
    if (far < 0 || dmax <= 0) break;
    sizes[labels[far]]--;
    labels[far] = j;
    sizes[j] = 1;
    memcpy(centers + (size_t)j * dim, x + (size_t)far * dim,
           sizeof(double) * (size_t)dim);
    filled++;
  }
  return filled;
}

WG__PRIV double wg__cluster_sse(const double *x, int n, int dim,
                               const double *centers, const int *labels,
                               double *dmax) {
  double s = 0, m = 0, d;
  int i;
  for (i = 0; i < n; i++) {
    d = wg__panel_d2(x + (size_t)i * dim, centers + (size_t)labels[i] * dim,
                     dim);
    s += d;
    if (d > m) m = d;
  }
  if (dmax) *dmax = sqrt(m);
  return s;
}

/* ---- exact 1-D k-means ----------------------------------------------------
 * Sorted values y; the cost of the segment [j, i) is its sum of squared
 * deviations from its mean, from prefix sums. The optimal split points are
 * monotone in i (the cost is Monge), so each layer of the dynamic program
 * D_m(i) = min_j D_{m-1}(j) + cost(j, i) is computed by divide and conquer
 * in O(n log n) (Wang & Song 2011; Gronlund et al. 2017, Sec. 2). */
typedef struct wg__dp1d {
  const double *s1, *s2, *prev;
  double *cur;
  int *back;
} wg__dp1d;

WG__PRIV double wg__seg_cost(const double *s1, const double *s2, int j,
                            int i) {
  double a = s1[i] - s1[j], c = s2[i] - s2[j] - a * a / (double)(i - j);
  return c > 0 ? c : 0;
}

WG__PRIV void wg__dp1d_layer(const wg__dp1d *p, int ilo, int ihi, int jlo,
                            int jhi) {
  while (ilo <= ihi) {
    int mid = ilo + (ihi - ilo) / 2, j, bj = jlo, top;
    double best = HUGE_VAL;
    top = jhi < mid - 1 ? jhi : mid - 1;
    for (j = jlo; j <= top; j++) {
      double v = p->prev[j] + wg__seg_cost(p->s1, p->s2, j, mid);
      if (v < best) {
        best = v;
        bj = j;
      }
    }
    p->cur[mid] = best;
    p->back[mid] = bj;
    /* recurse on the smaller half, loop on the larger (bounded stack) */
    if (mid - ilo < ihi - mid) {
      wg__dp1d_layer(p, ilo, mid - 1, jlo, bj);
      ilo = mid + 1;
      jlo = bj;
    } else {
      wg__dp1d_layer(p, mid + 1, ihi, bj, jhi);
      ihi = mid - 1;
      jhi = bj;
    }
  }
}

/* Segment labels (in sorted order) of the exact optimum; back has
 * (k-1)*(n+1) ints, rows 2*(n+1) doubles, s1 and s2 n+1 each. */
WG__PRIV void wg__kmeans1d_exact(int n, int k, const double *s1,
                                const double *s2, double *rows, int *back,
                                int *seglab) {
  double *prev = rows, *cur = rows + (n + 1), *t;
  int i, m;
  wg__dp1d p;
  for (i = 1; i <= n; i++) prev[i] = wg__seg_cost(s1, s2, 0, i);
  for (m = 2; m <= k; m++) {
    p.s1 = s1;
    p.s2 = s2;
    p.prev = prev;
    p.cur = cur;
    p.back = back + (size_t)(m - 2) * (size_t)(n + 1);
    wg__dp1d_layer(&p, m, n - (k - m), m - 1, n - (k - m) - 1);
    t = prev;
    prev = cur;
    cur = t;
  }
  i = n;
  for (m = k; m >= 2; m--) {
    int j = back[(size_t)(m - 2) * (size_t)(n + 1) + i], q;
    for (q = j; q < i; q++) seglab[q] = m - 1;
    i = j;
  }
  for (m = 0; m < i; m++) seglab[m] = 0;
}

/* Start of the 1-D Lloyd: boundaries at equal steps of the integral of
 * p^(1/3) (p = density of the values), the point density of optimal
 * high-resolution quantisers (Panter & Dite 1951; Gersho 1979). The
 * density is estimated on blocks of about n/(4k) sorted values. */
WG__PRIV void wg__kmeans1d_init(const double *y, int n, int k, int *b) {
  int blk = n / (4 * k), i, m, nb;
  double total = 0, acc = 0, step;
  if (blk < 1) blk = 1;
  nb = (n + blk - 1) / blk;
  for (i = 0; i < nb; i++) {
    int a = i * blk, e = a + blk < n ? a + blk : n;
    double w = y[e - 1] - y[a] + 1e-300;
    total += pow((double)(e - a), 1.0 / 3.0) * pow(w, 2.0 / 3.0);
  }
  b[0] = 0;
  b[k] = n;
  step = total / k;
  m = 1;
  for (i = 0; i < nb && m < k; i++) {
    int a = i * blk, e = a + blk < n ? a + blk : n;
    double w = y[e - 1] - y[a] + 1e-300;
    double v = pow((double)(e - a), 1.0 / 3.0) * pow(w, 2.0 / 3.0);
    while (m < k && acc + v >= m * step) {
      double f = v > 0 ? (m * step - acc) / v : 0;
      b[m] = a + (int)(f * (e - a));
      m++;
    }
    acc += v;
  }
  for (; m < k; m++) b[m] = n;
  /* keep every segment non-empty */
  for (m = 1; m < k; m++)
    if (b[m] < b[m - 1] + 1) b[m] = b[m - 1] + 1;
  for (m = k - 1; m >= 1; m--)
    if (b[m] > b[m + 1] - 1) b[m] = b[m + 1] - 1;
}

/* 1-D Lloyd on sorted values with prefix sums: each iteration costs
 * O(k log n); boundaries start at the quantiles. b has k+1 ints. */
WG__PRIV void wg__kmeans1d_lloyd(const double *y, int n, int k,
                                const double *s1, int *b, int *seglab) {
  int m, it;
  wg__kmeans1d_init(y, n, k, b);
  for (it = 0; it < 20000; it++) {
    int changed = 0;
    double cprev = (s1[b[1]] - s1[b[0]]) / (double)(b[1] - b[0]);
    for (m = 1; m < k; m++) {
      double c = (s1[b[m + 1]] - s1[b[m]]) / (double)(b[m + 1] - b[m]);
      double mid = 0.5 * (cprev + c);
      int lo = b[m - 1] + 1, hi = b[m + 1] - 1, nb;
      /* first index in [lo, hi] with y >= mid (so both sides stay
         non-empty); earlier boundaries already moved are respected */
      while (lo < hi) {
        int q = lo + (hi - lo) / 2;
        if (y[q] < mid) lo = q + 1; else hi = q;
      }
      nb = lo;
      if (nb != b[m]) {
        b[m] = nb;
        changed = 1;
      }
      cprev = c;
    }
    if (!changed) break;
  }
  for (m = 0; m < k; m++) {
    int q;
    for (q = b[m]; q < b[m + 1]; q++) seglab[q] = m;
  }
}

WGDEF wg_status wg_cluster_assign(const double *points, int n, int dim,
                                  const double *centers, int k, int *labels,
                                  const wg_allocator *allocator,
                                  wg_error *err) {
  wg_allocator al;
  wg__lloyd_ws w;
  wg_allocator z;
  double cov[2 * 3];
  int i, d;
  wg_status st = WG_OK;
  wg__clear_error(err);
  memset(&z, 0, sizeof z);
  if (!wg__resolve_allocator(allocator ? allocator : &z, &al))
    return wg__fail_allocator(err, NULL, "cluster assign");
  if ((!points && n > 0) || !centers || (!labels && n > 0) || n < 0 ||
      k < 1 || dim < 1)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_cluster_assign: NULL array, n < 0, k < 1 or dim < 1");
  for (i = 0; i < n; i++)
    for (d = 0; d < dim; d++)
      if (!wg__isfinite(points[(size_t)i * dim + d]))
        return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, i,
                        "point %d is not finite", i);
  for (i = 0; i < k; i++)
    for (d = 0; d < dim; d++)
      if (!wg__isfinite(centers[(size_t)i * dim + d]))
        return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, -1 - i,
                        "centre %d is not finite", i);
  if (n == 0) return WG_OK;
  memset(&w, 0, sizeof w);
  w.mean = WG__ALLOC(&al, double, dim);
  w.axis = WG__ALLOC(&al, double, dim);
  w.ck = WG__ALLOC(&al, wg__keyidx, k);
  w.grid.start = WG__ALLOC(&al, int, 3 * WG__CGRID_CELLS * (size_t)k + 2);
  w.grid.idx = WG__ALLOC(&al, int, k);
  if (!w.mean || !w.axis || !w.ck || !w.grid.start || !w.grid.idx) {
    st = wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                  "wg_cluster_assign: out of memory");
  } else {
    /* 2-D: the grid's frame is the points' principal frame, as in
       wg_cluster */
    if (dim == 2) wg__cluster_axis(points, n, dim, w.mean, cov, w.axis,
                                   cov + 4);
    wg__assign_all(points, n, dim, k, centers, labels, &w);
  }
  wg__free(&al, w.mean);
  wg__free(&al, w.axis);
  wg__free(&al, w.ck);
  wg__free(&al, w.grid.start);
  wg__free(&al, w.grid.idx);
  return st;
}

WGDEF void wg_clustering_free(wg_clustering *c) {
  wg_allocator a;
  if (!c) return;
  a = c->allocator;
  wg__free(&a, c->labels);
  wg__free(&a, c->centers);
  wg__free(&a, c->sizes);
  wg__free(&a, c);
}

WGDEF wg_status wg_cluster(const double *points, int n, int dim,
                           const wg_cluster_options *options,
                           wg_clustering **out, wg_error *err) {
  wg__cluster_opts o;
  wg_status st;
  memset(&o, 0, sizeof o);
  wg_allocator *al;
  wg_clustering *res = NULL;
  wg__lloyd_ws w;
  int *lab2 = NULL, *next = NULL, *head = NULL, *seglab = NULL,
      *back = NULL, *bnd = NULL, *perm = NULL, msub;
  double *sub = NULL;
  double *gsum = NULL, *gmax = NULL, *cov = NULL,
         *s1 = NULL, *s2 = NULL, *rows = NULL, *y = NULL, *cent2 = NULL;
  wg__keyidx *ord = NULL;
  int i, k, it_a = 0, it_b = 0, run_a, run_b, exact = 0, big;
  double sse_a = -1, sse_b = -1, sse_curve = -1;
  wg_rng rng;

  wg__clear_error(err);
  if (out) *out = NULL;
  if (!out || (!points && n > 0))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_cluster: NULL points or out");
  st = wg__cluster_resolve(options, n, dim, &o, err);
  if (st != WG_OK) return st;
  for (i = 0; i < n; i++) {
    int d;
    for (d = 0; d < dim; d++)
      if (!wg__isfinite(points[(size_t)i * dim + d]))
        return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, i,
                        "point %d is not finite", i);
  }
  k = o.k;
  al = &o.allocator;
  memset(&w, 0, sizeof w);
  /* BEST skips the O(n k) seeding on very large inputs, where the 1-D
     result polished by Lloyd takes its place (docs/panel.md has timings) */
  big = o.method == WG_CLUSTER_BEST &&
        (double)n * (double)k > WG_CLUSTER_SEEDING_LIMIT;
  run_a = o.method != WG_CLUSTER_CURVE;
  run_b = o.method != WG_CLUSTER_KMEANS;
  exact = (double)n * (double)k <= WG_CLUSTER_EXACT_LIMIT;

  res = WG__CALLOC(al, wg_clustering, 1);
  if (!res) goto nomem;
  res->allocator = *al;
  res->labels = WG__ALLOC(al, int, n);
  res->centers = WG__ALLOC(al, double, (size_t)k * (size_t)dim);
  res->sizes = WG__ALLOC(al, int, k);
  lab2 = WG__ALLOC(al, int, n);
  cent2 = WG__ALLOC(al, double, (size_t)k * (size_t)dim);
  w.u = WG__ALLOC(al, double, n);
  w.l = WG__ALLOC(al, double, n);
  w.px = WG__ALLOC(al, double, n);
  w.s = WG__ALLOC(al, double, k);
  w.drift = WG__ALLOC(al, double, k);
  w.old = WG__ALLOC(al, double, (size_t)k * (size_t)dim);
  w.sums = WG__ALLOC(al, double, (size_t)k * (size_t)dim);
  w.mean = WG__ALLOC(al, double, dim);
  w.axis = WG__ALLOC(al, double, dim);
  w.ck = WG__ALLOC(al, wg__keyidx, k);
  w.sizes = WG__ALLOC(al, int, k);
  w.grid.start = WG__ALLOC(al, int, 3 * WG__CGRID_CELLS * (size_t)k + 2);
  w.grid.idx = WG__ALLOC(al, int, k);
  cov = WG__ALLOC(al, double, (size_t)dim * (size_t)(dim + 1));
  if (!res->labels || !res->centers || !res->sizes || !lab2 || !cent2 ||
      !w.u || !w.l || !w.px || !w.s || !w.drift || !w.old || !w.sums ||
      !w.mean || !w.axis || !w.ck || !w.sizes || !w.grid.start ||
      !w.grid.idx || !cov)
    goto nomem;
  wg__cluster_axis(points, n, dim, w.mean, cov, w.axis, cov + dim * dim);
  for (i = 0; i < n; i++)
    w.px[i] = wg__project(points + (size_t)i * dim, w.mean, w.axis, dim);

  if (run_a) {
    /* k-means++ seeding, then Lloyd; result in res->labels/centers */
    next = WG__ALLOC(al, int, n);
    head = WG__ALLOC(al, int, k);
    gsum = WG__ALLOC(al, double, k);
    gmax = WG__ALLOC(al, double, k);
    if (!next || !head || !gsum || !gmax) goto nomem;
    wg_rng_seed(&rng, o.seed);
    msub = (double)WG_CLUSTER_SEED_SAMPLE * k < n
               ? WG_CLUSTER_SEED_SAMPLE * k : n;
    if (msub < n) {
      perm = WG__ALLOC(al, int, n);
      sub = WG__ALLOC(al, double, (size_t)msub * (size_t)dim);
      if (!perm || !sub) goto nomem;
      wg__seed_subsample(points, n, dim, k, msub, &rng, res->centers,
                         res->labels, perm, sub, lab2, w.u, next, head,
                         gsum, gmax, &w);
    } else {
      wg__kmeanspp(points, n, dim, k, &rng, res->centers, res->labels, w.u,
                   next, head, gsum, gmax);
    }
    if (!big)
      it_a = wg__lloyd_full(points, n, dim, k, res->centers, res->labels,
                            o.max_iterations, &w);
    wg__cluster_means(points, n, dim, k, res->labels, res->centers,
                      w.sizes, w.sums);
    sse_a = wg__cluster_sse(points, n, dim, res->centers, res->labels, NULL);
  }
  if (run_b) {
    ord = WG__ALLOC(al, wg__keyidx, n);
    y = WG__ALLOC(al, double, n);
    s1 = WG__ALLOC(al, double, (size_t)n + 1);
    s2 = WG__ALLOC(al, double, (size_t)n + 1);
    seglab = WG__ALLOC(al, int, n);
    if (!ord || !y || !s1 || !s2 || !seglab) goto nomem;
    for (i = 0; i < n; i++) {
      ord[i].key = w.px[i];
      ord[i].idx = i;
    }
    qsort(ord, (size_t)n, sizeof(wg__keyidx), wg__keyidx_cmp);
    s1[0] = s2[0] = 0;
    for (i = 0; i < n; i++) {
      y[i] = ord[i].key;
      s1[i + 1] = s1[i] + y[i];
      s2[i + 1] = s2[i] + y[i] * y[i];
    }
    if (exact && k > 1) {
      rows = WG__ALLOC(al, double, 2 * ((size_t)n + 1));
      back = WG__ALLOC(al, int, (size_t)(k - 1) * ((size_t)n + 1));
      if (!rows || !back) goto nomem;
      wg__kmeans1d_exact(n, k, s1, s2, rows, back, seglab);
    } else if (k > 1) {
      bnd = WG__ALLOC(al, int, (size_t)k + 1);
      if (!bnd) goto nomem;
      wg__kmeans1d_lloyd(y, n, k, s1, bnd, seglab);
    } else {
      for (i = 0; i < n; i++) seglab[i] = 0;
    }
    for (i = 0; i < n; i++) lab2[ord[i].idx] = seglab[i];
    wg__cluster_means(points, n, dim, k, lab2, cent2, w.sizes, w.sums);
    sse_curve = wg__cluster_sse(points, n, dim, cent2, lab2, NULL);
    sse_b = sse_curve;
    if (o.method == WG_CLUSTER_BEST && big) {
      /* very large inputs: only the better of the two starts (seeds or
         1-D) is polished, by at most 20 Lloyd rounds */
      int cap = o.max_iterations < 20 ? o.max_iterations : 20;
      if (sse_a < sse_curve) {
        it_a = wg__lloyd_full(points, n, dim, k, res->centers, res->labels,
                              cap, &w);
        sse_a = wg__cluster_sse(points, n, dim, res->centers, res->labels,
                                NULL);
      } else {
        it_b = wg__lloyd(points, n, dim, k, cent2, lab2, cap, &w);
        wg__cluster_means(points, n, dim, k, lab2, cent2, w.sizes, w.sums);
        sse_b = wg__cluster_sse(points, n, dim, cent2, lab2, NULL);
      }
    } else if (o.method == WG_CLUSTER_BEST) {
      /* polish the 1-D result with Lloyd in full dim */
      it_b = wg__lloyd(points, n, dim, k, cent2, lab2, o.max_iterations, &w);
      wg__cluster_means(points, n, dim, k, lab2, cent2, w.sizes, w.sums);
      sse_b = wg__cluster_sse(points, n, dim, cent2, lab2, NULL);
    }
  }
  if (!run_a || (run_b && sse_b < sse_a)) {
    memcpy(res->labels, lab2, sizeof(int) * (size_t)n);
    memcpy(res->centers, cent2, sizeof(double) * (size_t)k * (size_t)dim);
    res->method = WG_CLUSTER_CURVE;
    res->iterations = it_b;
    res->exact_1d = exact;
  } else {
    res->method = WG_CLUSTER_KMEANS;
    res->iterations = it_a;
  }
  res->n = n;
  res->dim = dim;
  res->k = k;
  wg__cluster_means(points, n, dim, k, res->labels, res->centers, res->sizes,
                    w.sums);
  res->sse = wg__cluster_sse(points, n, dim, res->centers, res->labels,
                             &res->spread_max);
  res->spread_rms = sqrt(res->sse / n);
  res->sse_kmeans = sse_a;
  res->sse_curve = sse_curve;
  st = WG_OK;
  goto done;
nomem:
  st = wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "wg_cluster: out of memory");
  wg_clustering_free(res);
  res = NULL;
done:
  wg__free(al, lab2);
  wg__free(al, cent2);
  wg__free(al, w.u);
  wg__free(al, w.l);
  wg__free(al, w.px);
  wg__free(al, w.s);
  wg__free(al, w.drift);
  wg__free(al, w.old);
  wg__free(al, w.sums);
  wg__free(al, w.mean);
  wg__free(al, w.axis);
  wg__free(al, w.ck);
  wg__free(al, w.sizes);
  wg__free(al, w.grid.start);
  wg__free(al, w.grid.idx);
  wg__free(al, cov);
  wg__free(al, next);
  wg__free(al, perm);
  wg__free(al, sub);
  wg__free(al, head);
  wg__free(al, gsum);
  wg__free(al, gmax);
  wg__free(al, ord);
  wg__free(al, y);
  wg__free(al, s1);
  wg__free(al, s2);
  wg__free(al, seglab);
  wg__free(al, rows);
  wg__free(al, back);
  wg__free(al, bnd);
  *out = res;
  return st;
}

/* ---- molds: evaluation, rigid motions ------------------------------------ */

WG__PRIV int wg__mold_ncoeffs(wg_mold_shape s) {
  return s == WG_MOLD_PARABOLOID ? 3 : 7;
}

/* Basis of the mold polynomial at (x, y): x^2, xy, y^2, x^3, x^2y, xy^2,
 * y^3, and the x and y derivatives of each. */
WG__PRIV void wg__mold_basis(int nc, double x, double y, double *phi,
                            double *px, double *py) {
  phi[0] = x * x; px[0] = 2 * x; py[0] = 0;
  phi[1] = x * y; px[1] = y;     py[1] = x;
  phi[2] = y * y; px[2] = 0;     py[2] = 2 * y;
  if (nc > 3) {
    phi[3] = x * x * x; px[3] = 3 * x * x; py[3] = 0;
    phi[4] = x * x * y; px[4] = 2 * x * y; py[4] = x * x;
    phi[5] = x * y * y; px[5] = y * y;     py[5] = 2 * x * y;
    phi[6] = y * y * y; px[6] = 0;         py[6] = 3 * y * y;
  }
}

WG__PRIV double wg__mold_val(int nc, const double *c, double x, double y,
                            double *gx, double *gy) {
  double phi[7], px[7], py[7], z = 0, a = 0, b = 0;
  int i;
  wg__mold_basis(nc, x, y, phi, px, py);
  for (i = 0; i < nc; i++) {
    z += c[i] * phi[i];
    a += c[i] * px[i];
    b += c[i] * py[i];
  }
  if (gx) *gx = a;
  if (gy) *gy = b;
  return z;
}

WGDEF double wg_mold_eval(wg_mold_shape shape, const double *coeffs, double x,
                          double y, double grad[2]) {
  double gx, gy, z;
  z = wg__mold_val(wg__mold_ncoeffs(shape), coeffs, x, y, &gx, &gy);
  if (grad) {
    grad[0] = gx;
    grad[1] = gy;
  }
  return z;
}

/* Rodrigues' formula: exp([w]x) row-major. */
WG__PRIV void wg__rot_exp(const double *w, double *E) {
  double th2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2], a, b;
  double K[9], K2[9];
  int i, j, l;
  if (th2 < 1e-16) {
    a = 1 - th2 / 6;
    b = 0.5 - th2 / 24;
  } else {
    double th = sqrt(th2);
    a = sin(th) / th;
    b = (1 - cos(th)) / th2;
  }
  K[0] = 0;     K[1] = -w[2]; K[2] = w[1];
  K[3] = w[2];  K[4] = 0;     K[5] = -w[0];
  K[6] = -w[1]; K[7] = w[0];  K[8] = 0;
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++) {
      double s = 0;
      for (l = 0; l < 3; l++) s += K[i * 3 + l] * K[l * 3 + j];
      K2[i * 3 + j] = s;
    }
  for (i = 0; i < 9; i++) E[i] = a * K[i] + b * K2[i];
  E[0] += 1;
  E[4] += 1;
  E[8] += 1;
}

WG__PRIV void wg__mat3_mul(const double *A, const double *B, double *C) {
  double T[9];
  int i, j;
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++)
      T[i * 3 + j] = A[i * 3] * B[j] + A[i * 3 + 1] * B[3 + j] +
                     A[i * 3 + 2] * B[6 + j];
  memcpy(C, T, sizeof T);
}

/* Placement R = R0 exp([w]x), t = t0 + R0 tau: both increments in the
 * mold frame (w[2] spins the panel about its axis, tau[0], tau[1] slide it
 * over its mold), re-based after each solve, so they stay small. */
WG__PRIV void wg__placement(const double *R0, const double *t0,
                           const double *wt, double *R, double *t) {
  double E[9];
  int i;
  wg__rot_exp(wt, E);
  wg__mat3_mul(R0, E, R);
  for (i = 0; i < 3; i++)
    t[i] = t0[i] + R0[3 * i] * wt[3] + R0[3 * i + 1] * wt[4] +
           R0[3 * i + 2] * wt[5];
}

/* World -> mold frame: q = R^T (X - t). */
WG__PRIV void wg__to_local(const double *R, const double *t, const double *X,
                          double *q) {
  double d[3];
  int j;
  wg__sub3(d, X, t);
  for (j = 0; j < 3; j++)
    q[j] = R[j] * d[0] + R[3 + j] * d[1] + R[6 + j] * d[2];
}
WG__PRIV void wg__to_world(const double *R, const double *t, const double *q,
                          double *X) {
  int i;
  for (i = 0; i < 3; i++)
    X[i] = t[i] + R[i * 3] * q[0] + R[i * 3 + 1] * q[1] + R[i * 3 + 2] * q[2];
}

/* First-order signed distance of world point X from a placed mold. */
WG__PRIV double wg__mold_dist(int nc, const double *c, const double *R,
                             const double *t, const double *X) {
  double q[3], gx, gy, z;
  wg__to_local(R, t, X, q);
  z = wg__mold_val(nc, c, q[0], q[1], &gx, &gy);
  return (q[2] - z) / sqrt(1 + gx * gx + gy * gy);
}

/* Foot point of X on a placed mold along the mold axis, and the unit
 * normal there (world). */
WG__PRIV void wg__mold_foot(int nc, const double *c, const double *R,
                           const double *t, const double *X, double *P,
                           double *nrm) {
  double q[3], gx, gy, nl[3];
  wg__to_local(R, t, X, q);
  q[2] = wg__mold_val(nc, c, q[0], q[1], &gx, &gy);
  wg__to_world(R, t, q, P);
  nl[0] = -gx;
  nl[1] = -gy;
  nl[2] = 1;
  wg__normalize3(nl);
  nrm[0] = R[0] * nl[0] + R[1] * nl[1] + R[2] * nl[2];
  nrm[1] = R[3] * nl[0] + R[4] * nl[1] + R[5] * nl[2];
  nrm[2] = R[6] * nl[0] + R[7] * nl[1] + R[8] * nl[2];
}

/* Seam quantities at p: signed distances d_ab (a's foot point from b),
 * d_ba, and the two normals. */
WG__PRIV void wg__seam_eval(int nc, const double *ca, const double *Ra,
                           const double *ta, const double *cb,
                           const double *Rb, const double *tb,
                           const double *p, double *dab, double *dba,
                           double *na, double *nb) {
  double Pa[3], Pb[3];
  wg__mold_foot(nc, ca, Ra, ta, p, Pa, na);
  wg__mold_foot(nc, cb, Rb, tb, p, Pb, nb);
  *dab = wg__mold_dist(nc, cb, Rb, tb, Pa);
  *dba = wg__mold_dist(nc, ca, Ra, ta, Pb);
}

WG__PRIV double wg__angle(const double *a, const double *b) {
  double c[3];
  wg__cross3(c, a, b);
  return atan2(wg__norm3(c), wg__dot3(a, b));
}

WGDEF void wg_mold_seam_measure(wg_mold_shape shape, const double *coeffs_a,
                                const double *rot_a, const double *trans_a,
                                const double *coeffs_b, const double *rot_b,
                                const double *trans_b, const double p[3],
                                double *gap, double *kink) {
  double dab, dba, na[3], nb[3];
  wg__seam_eval(wg__mold_ncoeffs(shape), coeffs_a, rot_a, trans_a, coeffs_b,
                rot_b, trans_b, p, &dab, &dba, na, nb);
  if (gap) *gap = 0.5 * (fabs(dab) + fabs(dba));
  if (kink) *kink = wg__angle(na, nb);
}

/* ---- small dense least squares ---------------------------------------------
 * Cholesky of an n x n SPD matrix in place (lower), then solve; 0 when not
 * positive definite. */
WG__PRIV int wg__chol_solve(double *A, double *b, int n) {
  int i, j, l;
  for (j = 0; j < n; j++) {
    double d = A[j * n + j];
    for (l = 0; l < j; l++) d -= A[j * n + l] * A[j * n + l];
    if (!(d > 0)) return 0;
    d = sqrt(d);
    A[j * n + j] = d;
    for (i = j + 1; i < n; i++) {
      double s = A[i * n + j];
      for (l = 0; l < j; l++) s -= A[i * n + l] * A[j * n + l];
      A[i * n + j] = s / d;
    }
  }
  for (i = 0; i < n; i++) {
    double s = b[i];
    for (l = 0; l < i; l++) s -= A[i * n + l] * b[l];
    b[i] = s / A[i * n + i];
  }
  for (i = n - 1; i >= 0; i--) {
    double s = b[i];
    for (l = i + 1; l < n; l++) s -= A[l * n + i] * b[l];
    b[i] = s / A[i * n + i];
  }
  return 1;
}

typedef void (*wg__resid_fn)(const double *x, double *r, void *user);
#define WG__SMALL_MAXV 16

/* Levenberg-Marquardt for the small per-panel problems (nv <= 16 unknowns)
 * with central-difference Jacobians (Nocedal & Wright 2006, Sec. 10.3).
 * ws: 4*nr + nr*nv doubles. Returns the final cost 1/2 |r|^2. */
WG__PRIV double wg__small_lm(wg__resid_fn f, void *user, double *x, int nv,
                            int nr, int max_it, double *ws) {
  double *r = ws, *rt = ws + nr, *J = ws + 2 * nr;
  double A[WG__SMALL_MAXV * WG__SMALL_MAXV], M[WG__SMALL_MAXV * WG__SMALL_MAXV];
  double g[WG__SMALL_MAXV], dx[WG__SMALL_MAXV], xt[WG__SMALL_MAXV];
  double cost = 0, lambda = 1e-4;
  int it, i, j, l;
  f(x, r, user);
  for (i = 0; i < nr; i++) cost += 0.5 * r[i] * r[i];
  for (it = 0; it < max_it; it++) {
    int accepted = 0, tries;
    for (j = 0; j < nv; j++) {
      double h = 1e-6 * (fabs(x[j]) > 1 ? fabs(x[j]) : 1), s = x[j];
      x[j] = s + h;
      f(x, rt, user);
      for (i = 0; i < nr; i++) J[i * nv + j] = rt[i];
      x[j] = s - h;
      f(x, rt, user);
      for (i = 0; i < nr; i++) J[i * nv + j] = (J[i * nv + j] - rt[i]) / (2 * h);
      x[j] = s;
    }
    for (j = 0; j < nv; j++) {
      g[j] = 0;
      for (i = 0; i < nr; i++) g[j] += J[i * nv + j] * r[i];
      for (l = 0; l <= j; l++) {
        double s = 0;
        for (i = 0; i < nr; i++) s += J[i * nv + j] * J[i * nv + l];
        A[j * nv + l] = A[l * nv + j] = s;
      }
    }
    for (tries = 0; tries < 12 && !accepted; tries++) {
      double ct = 0;
      memcpy(M, A, sizeof(double) * (size_t)(nv * nv));
      for (j = 0; j < nv; j++) {
        M[j * nv + j] += lambda * A[j * nv + j] + 1e-15 * (1 + A[j * nv + j]);
        dx[j] = -g[j];
      }
      if (!wg__chol_solve(M, dx, nv)) {
        lambda *= 10;
        continue;
      }
      for (j = 0; j < nv; j++) xt[j] = x[j] + dx[j];
      f(xt, rt, user);
      for (i = 0; i < nr; i++) ct += 0.5 * rt[i] * rt[i];
      if (ct <= cost && wg__isfinite(ct)) {
        double dec = cost - ct;
        memcpy(x, xt, sizeof(double) * (size_t)nv);
        memcpy(r, rt, sizeof(double) * (size_t)nr);
        accepted = 1;
        lambda = lambda / 3 > 1e-12 ? lambda / 3 : 1e-12;
        if (dec <= 1e-14 * cost) it = max_it;
        cost = ct;
      } else {
        lambda *= 4;
      }
    }
    if (!accepted) break;
  }
  return cost;
}

/* Rotate a mold about its axis by angle phi: coefficients of
 * m(x cos - y sin, x sin + y cos) (the mold seen from a frame turned by
 * phi), by products of homogeneous forms. */
WG__PRIV void wg__poly_mul(const double *a, int da, const double *b, int db,
                          double *c) {
  int i, j;
  for (i = 0; i <= da + db; i++) c[i] = 0;
  for (i = 0; i <= da; i++)
    for (j = 0; j <= db; j++) c[i + j] += a[i] * b[j];
}
WG__PRIV void wg__mold_rotate(int nc, const double *c, double phi,
                             double *out) {
  double X[2], Y[2], X2[3], XY[3], Y2[3], X3[4], X2Y[4], XY2[4], Y3[4];
  int i;
  X[0] = cos(phi); X[1] = -sin(phi); /* x = cos x' - sin y' */
  Y[0] = sin(phi); Y[1] = cos(phi);  /* y = sin x' + cos y' */
  wg__poly_mul(X, 1, X, 1, X2);
  wg__poly_mul(X, 1, Y, 1, XY);
  wg__poly_mul(Y, 1, Y, 1, Y2);
  for (i = 0; i < 3; i++) out[i] = c[0] * X2[i] + c[1] * XY[i] + c[2] * Y2[i];
  if (nc > 3) {
    wg__poly_mul(X2, 2, X, 1, X3);
    wg__poly_mul(X2, 2, Y, 1, X2Y);
    wg__poly_mul(XY, 2, Y, 1, XY2);
    wg__poly_mul(Y2, 2, Y, 1, Y3);
    for (i = 0; i < 4; i++)
      out[3 + i] = c[3] * X3[i] + c[4] * X2Y[i] + c[5] * XY2[i] + c[6] * Y3[i];
  }
}

/* ---- the paneling pipeline ------------------------------------------------ */

#define WG__REF_NB 10 /* cubic height field: 1 u v u2 uv v2 u3 u2v uv2 v3 */

typedef struct wg__pctx {
  const wg_mesh *m;
  wg_allocator al;
  wg_lm_progress_fn progress; /* of the joint fit (NULL for the baseline) */
  void *progress_user;
  int n, nc, nmolds, ns_max;
  double h;                     /* mean edge length */
  double tol_ref, tol_gap, tol_kink, w_prior;
  /* per face: frame (origin, e1, e2, n), scale, local height fit */
  double *frame;                /* 12 per face */
  double *hfit;                 /* WG__REF_NB per face (scaled coords) */
  double *fscale;               /* per face */
  int *ref_off;                 /* n + 1: reference samples per panel */
  double *ref;                  /* 3 per sample, world */
  int nseam;
  int *seam_f;                  /* 2 per sample */
  double *seam_p;               /* 3 per sample */
  /* state: per panel R0 (9), t0 (3); per mold coefficients */
  double *R0, *t0, *coef;
  int *lab;
  double *alone_coef;           /* nc per panel: each panel fitted alone */
  double *alone_R, *alone_t;
  double *ws;                   /* small-LM workspace */
  double *jc;                   /* joint fit: 14 per panel, its contact
                                   point (a, b) on the mold, the world
                                   point tc and the tangent frame Rc0
                                   there (wg__jplace) */
  double *jcache;               /* joint fit: WG__JCACHE per panel, its
                                   last placement (wg__jplace_cached) */
} wg__pctx;

/* Height field value and derivatives of face f's local fit at frame
 * coordinates (x, y): out = h, hx, hy, hxx, hxy, hyy. */
WG__PRIV void wg__hfit_eval(const wg__pctx *c, int f, double x, double y,
                           double *o) {
  const double *a = c->hfit + (size_t)f * WG__REF_NB;
  double s = c->fscale[f], u = x / s, v = y / s;
  o[0] = a[0] + a[1] * u + a[2] * v + a[3] * u * u + a[4] * u * v +
         a[5] * v * v + a[6] * u * u * u + a[7] * u * u * v +
         a[8] * u * v * v + a[9] * v * v * v;
  o[1] = (a[1] + 2 * a[3] * u + a[4] * v + 3 * a[6] * u * u +
          2 * a[7] * u * v + a[8] * v * v) / s;
  o[2] = (a[2] + a[4] * u + 2 * a[5] * v + a[7] * u * u +
          2 * a[8] * u * v + 3 * a[9] * v * v) / s;
  o[3] = (2 * a[3] + 6 * a[6] * u + 2 * a[7] * v) / (s * s);
  o[4] = (a[4] + 2 * a[7] * u + 2 * a[8] * v) / (s * s);
  o[5] = (2 * a[5] + 2 * a[8] * u + 6 * a[9] * v) / (s * s);
}

/* Principal curvatures of a height field z = h(x, y), normal towards +z,
 * in the header's sign convention (positive where the surface bends away
 * from the normal): k = -eig(I^-1 II) (do Carmo 1976, Sec. 3-3). */
WG__PRIV void wg__height_curv(const double *o, double *k1, double *k2) {
  double hx = o[1], hy = o[2], W = sqrt(1 + hx * hx + hy * hy);
  double E = 1 + hx * hx, F = hx * hy, G = 1 + hy * hy;
  double L = o[3] / W, M = o[4] / W, N = o[5] / W, D = E * G - F * F;
  double H = (E * N - 2 * F * M + G * L) / (2 * D), K = (L * N - M * M) / D;
  double q = H * H - K;
  q = q > 0 ? sqrt(q) : 0;
  *k1 = -H + q;
  *k2 = -H - q;
}

WG__PRIV void wg__face_point(const wg__pctx *c, int f, const double *P,
                            double *x, double *y, double *z) {
  const double *fr = c->frame + (size_t)f * 12;
  double d[3];
  wg__sub3(d, P, fr);
  *x = wg__dot3(d, fr + 3);
  *y = wg__dot3(d, fr + 6);
  *z = wg__dot3(d, fr + 9);
}

/* World point of face f's local fit above frame coordinates (x, y). */
WG__PRIV void wg__face_lift(const wg__pctx *c, int f, double x, double y,
                           double *X) {
  const double *fr = c->frame + (size_t)f * 12;
  double o[6];
  int i;
  wg__hfit_eval(c, f, x, y, o);
  for (i = 0; i < 3; i++)
    X[i] = fr[i] + x * fr[3 + i] + y * fr[6 + i] + o[0] * fr[9 + i];
}

/* Frame of each face: centroid, Newell normal (follows the winding),
 * e1 along the first edge projected, e2 = n x e1. */
WG__PRIV void wg__face_frames(wg__pctx *c) {
  const wg_mesh *m = c->m;
  int f, i;
  for (f = 0; f < c->n; f++) {
    int a = m->face_offsets[f], b = m->face_offsets[f + 1], k = b - a;
    double *fr = c->frame + (size_t)f * 12, nn[3] = {0, 0, 0}, e[3], len = 0;
    fr[0] = fr[1] = fr[2] = 0;
    for (i = 0; i < k; i++) {
      const double *p = m->positions + 3 * (size_t)m->face_vertices[a + i];
      const double *q =
          m->positions + 3 * (size_t)m->face_vertices[a + (i + 1) % k];
      nn[0] += (p[1] - q[1]) * (p[2] + q[2]);
      nn[1] += (p[2] - q[2]) * (p[0] + q[0]);
      nn[2] += (p[0] - q[0]) * (p[1] + q[1]);
      fr[0] += p[0] / k;
      fr[1] += p[1] / k;
      fr[2] += p[2] / k;
      wg__sub3(e, q, p);
      len += wg__norm3(e) / k;
    }
    if (wg__normalize3(nn) == 0) nn[2] = 1;
    {
      const double *p0 = m->positions + 3 * (size_t)m->face_vertices[a];
      const double *p1 = m->positions + 3 * (size_t)m->face_vertices[a + 1];
      double d;
      wg__sub3(e, p1, p0);
      d = wg__dot3(e, nn);
      for (i = 0; i < 3; i++) e[i] -= d * nn[i];
      if (wg__normalize3(e) == 0) {
        e[0] = nn[1] - nn[2];
        e[1] = nn[2] - nn[0];
        e[2] = nn[0] - nn[1];
        wg__normalize3(e);
      }
    }
    memcpy(fr + 3, e, sizeof e);
    wg__cross3(fr + 6, nn, e);
    memcpy(fr + 9, nn, sizeof nn);
    c->fscale[f] = len > 0 ? len : 1;
  }
}

/* Degree of a face's fit: the largest of cubic (10 terms), quadratic (6)
 * and plane (3) up to nb_max whose normal matrix (the leading block of A,
 * stride WG__REF_NB) is well conditioned: its Jacobi-scaled (unit
 * diagonal) Cholesky factor keeps every pivot above 1e-3. Points on too
 * few rows (a polygon panel on the mesh border: three rows of vertices
 * cannot fix a cubic) fall back to a lower degree instead of a wild fit.
 * Measured: the cubic fits of a regular quad roof have pivots of 0.16 or
 * more; border panels of two quads, 1e-8 to 2e-5. */
WG__PRIV int wg__fit_degree(const double *A, int nb_max) {
  int nb = nb_max;
  while (nb > 3) {
    double M[WG__REF_NB * WG__REF_NB], d[WG__REF_NB];
    int i, j, l, ok = 1;
    for (i = 0; i < nb; i++) d[i] = 1 / sqrt(A[i * WG__REF_NB + i] + 1e-300);
    for (i = 0; i < nb; i++)
      for (j = 0; j < nb; j++) M[i * nb + j] = A[i * WG__REF_NB + j] * d[i] * d[j];
    for (j = 0; j < nb && ok; j++) {
      double piv = M[j * nb + j];
      for (l = 0; l < j; l++) piv -= M[j * nb + l] * M[j * nb + l];
      if (!(piv > 1e-3)) {
        ok = 0;
        break;
      }
      piv = sqrt(piv);
      M[j * nb + j] = piv;
      for (i = j + 1; i < nb; i++) {
        double t = M[i * nb + j];
        for (l = 0; l < j; l++) t -= M[i * nb + l] * M[j * nb + l];
        M[i * nb + j] = t / piv;
      }
    }
    if (ok) return nb;
    nb = nb == 10 ? 6 : 3;
  }
  return 3;
}

/* Local height field of each face: weighted least squares over the
 * vertices of the faces around it (its own corners weighted 4), cubic
 * when there are 16 or more points, quadratic from 6, else a plane, each
 * as far as the points determine it (wg__fit_degree). The
 * panel's reference surface is this fit over the panel (a local
 * polynomial fit as in Cazals & Pouget 2005, "Estimating differential
 * quantities using polynomial fitting of osculating jets"). */
WG__PRIV void wg__face_fits(wg__pctx *c, const int *vf_off, const int *vf,
                           int *stamp) {
  const wg_mesh *m = c->m;
  int f, i, j, l, q;
  for (f = 0; f < c->n; f++) {
    int a = m->face_offsets[f], b = m->face_offsets[f + 1], cnt = 0, nb, nbm;
    double A[WG__REF_NB * WG__REF_NB], rhs[WG__REF_NB];
    double s = c->fscale[f];
    memset(A, 0, sizeof A);
    memset(rhs, 0, sizeof rhs);
    for (i = a; i < b; i++) {
      int v = m->face_vertices[i];
      for (j = vf_off[v]; j < vf_off[v + 1]; j++) {
        int g = vf[j];
        for (l = m->face_offsets[g]; l < m->face_offsets[g + 1]; l++) {
          int w = m->face_vertices[l];
          if (stamp[w] == f) continue;
          stamp[w] = f;
          cnt++;
        }
      }
    }
    /* a cubic needs four rows of points both ways: the full 4 x 4 stencil
       of an interior quad (16); boundary faces get a quadratic */
    nbm = cnt >= 16 ? 10 : cnt >= 6 ? 6 : 3;
    for (i = a; i < b; i++) {
      int v = m->face_vertices[i];
      for (j = vf_off[v]; j < vf_off[v + 1]; j++) {
        int g = vf[j];
        for (l = m->face_offsets[g]; l < m->face_offsets[g + 1]; l++) {
          int w = m->face_vertices[l], own = 0, t;
          double x, y, z, u, vv, phi[WG__REF_NB], wt;
          if (stamp[w] == -2 - f) continue;
          stamp[w] = -2 - f;
          for (t = a; t < b; t++) own |= m->face_vertices[t] == w;
          wt = own ? 4 : 1;
          wg__face_point(c, f, m->positions + 3 * (size_t)w, &x, &y, &z);
          u = x / s;
          vv = y / s;
          phi[0] = 1; phi[1] = u; phi[2] = vv;
          phi[3] = u * u; phi[4] = u * vv; phi[5] = vv * vv;
          phi[6] = u * u * u; phi[7] = u * u * vv;
          phi[8] = u * vv * vv; phi[9] = vv * vv * vv;
          for (q = 0; q < nbm; q++) {
            int r;
            rhs[q] += wt * phi[q] * z;
            for (r = 0; r < nbm; r++)
              A[q * WG__REF_NB + r] += wt * phi[q] * phi[r];
          }
        }
      }
    }
    nb = wg__fit_degree(A, nbm);
    {
      double M[WG__REF_NB * WG__REF_NB];
      double *h = c->hfit + (size_t)f * WG__REF_NB;
      for (q = 0; q < nb; q++)
        for (l = 0; l < nb; l++) M[q * nb + l] = A[q * WG__REF_NB + l];
      for (q = 0; q < nb; q++) M[q * nb + q] += 1e-10 * (1 + M[q * nb + q]);
      for (q = 0; q < WG__REF_NB; q++) h[q] = 0;
      if (wg__chol_solve(M, rhs, nb))
        for (q = 0; q < nb; q++) h[q] = rhs[q];
    }
  }
}

/* Reference samples of panel f: a g x g grid over a quad (bilinear in
 * its corners), else the centroid and points towards and between the
 * corners; each lifted onto the face's local fit. */
WG__PRIV int wg__ref_count(const wg_mesh *m, int f, int g) {
  int k = m->face_offsets[f + 1] - m->face_offsets[f];
  return k == 4 ? g * g : 1 + 3 * k;
}

WG__PRIV void wg__footprint_point(const wg_mesh *m, const double *pos, int f,
                                 double u, double v, double *X) {
  int a = m->face_offsets[f], k = m->face_offsets[f + 1] - a, i;
  (void)m;
  if (k == 4) {
    const double *p0 = pos + 3 * (size_t)a, *p1 = p0 + 3, *p2 = p0 + 6,
                 *p3 = p0 + 9;
    for (i = 0; i < 3; i++)
      X[i] = (1 - u) * (1 - v) * p0[i] + u * (1 - v) * p1[i] +
             u * v * p2[i] + (1 - u) * v * p3[i];
  } else {
    double cen[3] = {0, 0, 0}, s = u * k, fr;
    int e;
    for (i = 0; i < k; i++) {
      cen[0] += pos[3 * (size_t)(a + i)] / k;
      cen[1] += pos[3 * (size_t)(a + i) + 1] / k;
      cen[2] += pos[3 * (size_t)(a + i) + 2] / k;
    }
    e = (int)floor(s);
    if (e >= k) e = k - 1;
    if (e < 0) e = 0;
    fr = s - e;
    for (i = 0; i < 3; i++) {
      double bnd = (1 - fr) * pos[3 * (size_t)(a + e) + i] +
                   fr * pos[3 * (size_t)(a + (e + 1) % k) + i];
      X[i] = cen[i] + v * (bnd - cen[i]);
    }
  }
}

WG__PRIV void wg__ref_samples(wg__pctx *c, const double *cornerpos, int g) {
  const wg_mesh *m = c->m;
  int f, i, j;
  for (f = 0; f < c->n; f++) {
    double *out = c->ref + 3 * (size_t)c->ref_off[f];
    int k = m->face_offsets[f + 1] - m->face_offsets[f], cnt = 0;
    double X[3], x, y, z;
    if (k == 4) {
      for (j = 0; j < g; j++)
        for (i = 0; i < g; i++) {
          wg__footprint_point(m, cornerpos, f, (double)i / (g - 1),
                              (double)j / (g - 1), X);
          wg__face_point(c, f, X, &x, &y, &z);
          wg__face_lift(c, f, x, y, out + 3 * cnt++);
        }
    } else {
      double vs[3] = {0.0, 0.5, 1.0};
      for (j = 0; j < 3; j++)
        for (i = 0; i < (j ? k : 1); i++) {
          double uu = (double)i / k;
          wg__footprint_point(m, cornerpos, f, uu, vs[j], X);
          wg__face_point(c, f, X, &x, &y, &z);
          wg__face_lift(c, f, x, y, out + 3 * cnt++);
        }
      for (i = 0; i < k; i++) {
        wg__footprint_point(m, cornerpos, f, (i + 0.5) / k, 1.0, X);
        wg__face_point(c, f, X, &x, &y, &z);
        wg__face_lift(c, f, x, y, out + 3 * cnt++);
      }
    }
  }
}

/* Features: mean k1, k2 (or K) of the local fit over the panel's samples. */
WG__PRIV void wg__panel_features(const wg__pctx *c, int gauss, double *feat) {
  int f, i;
  for (f = 0; f < c->n; f++) {
    double s1 = 0, s2 = 0, sk = 0, o[6], x, y, z, k1, k2;
    int a = c->ref_off[f], b = c->ref_off[f + 1];
    for (i = a; i < b; i++) {
      wg__face_point(c, f, c->ref + 3 * (size_t)i, &x, &y, &z);
      wg__hfit_eval(c, f, x, y, o);
      wg__height_curv(o, &k1, &k2);
      s1 += k1;
      s2 += k2;
      sk += k1 * k2;
    }
    if (gauss) {
      feat[f] = sk / (b - a);
    } else {
      feat[2 * f] = s1 / (b - a);
      feat[2 * f + 1] = s2 / (b - a);
    }
  }
}

/* Seam samples: every interior edge (two panels) at regular spacing, each
 * sample lifted to the mean of the two faces' local fits. count_only:
 * return the number of samples without writing. */
WG__PRIV int wg__seam_samples(wg__pctx *c, double spacing, int count_only) {
  const wg_mesh *m = c->m;
  int h, cnt = 0;
  for (h = 0; h < m->num_halfedges; h++) {
    int t = m->he_twin[h], ne, i;
    const double *p0, *p1;
    double e[3], len;
    if (t <= h) continue;
    p0 = m->positions + 3 * (size_t)m->face_vertices[h];
    p1 = m->positions + 3 * (size_t)m->face_vertices[m->he_next[h]];
    wg__sub3(e, p1, p0);
    len = wg__norm3(e);
    ne = (int)floor(len / spacing + 0.5);
    if (ne < 1) ne = 1;
    if (ne > 1000) ne = 1000;
    if (!count_only)
      for (i = 0; i < ne; i++) {
        double s = (i + 0.5) / ne, X[3], A[3], B[3], x, y, z;
        int fa = m->he_face[h], fb = m->he_face[t], d;
        for (d = 0; d < 3; d++) X[d] = p0[d] + s * e[d];
        wg__face_point(c, fa, X, &x, &y, &z);
        wg__face_lift(c, fa, x, y, A);
        wg__face_point(c, fb, X, &x, &y, &z);
        wg__face_lift(c, fb, x, y, B);
        c->seam_f[2 * (cnt + i)] = fa;
        c->seam_f[2 * (cnt + i) + 1] = fb;
        for (d = 0; d < 3; d++) c->seam_p[3 * (cnt + i) + d] = 0.5 * (A[d] + B[d]);
      }
    cnt += ne;
  }
  return cnt;
}

WG__PRIV double wg__seam_length(const wg_mesh *m, int *nint) {
  int h;
  double L = 0;
  *nint = 0;
  for (h = 0; h < m->num_halfedges; h++) {
    double e[3];
    if (m->he_twin[h] <= h) continue;
    wg__sub3(e, m->positions + 3 * (size_t)m->face_vertices[m->he_next[h]],
             m->positions + 3 * (size_t)m->face_vertices[h]);
    L += wg__norm3(e);
    (*nint)++;
  }
  return L;
}

/* Residuals of panel p against its reference samples, placed by (R, t),
 * plus the weak prior on its increments wt (w, tau) or, in the joint fit,
 * (w, s, tau_z) (wg__jplace) that removes the near-gauge freedoms
 * (sliding a panel along a symmetric mold). */
WG__PRIV void wg__ref_resid_at(const wg__pctx *c, int p, const double *R,
                              const double *t, const double *wt,
                              const double *coef, double *r) {
  int a = c->ref_off[p], b = c->ref_off[p + 1], i;
  double w = 1.0 / c->tol_ref;
  for (i = a; i < b; i++)
    r[i - a] = w * wg__mold_dist(c->nc, coef, R, t, c->ref + 3 * (size_t)i);
  for (i = 0; i < 3; i++) {
    r[b - a + i] = c->w_prior * wt[i];
    r[b - a + 3 + i] = c->w_prior * wt[3 + i] / c->h;
  }
}
/* The same, placed by the increment wt = (w, tau) from (R0, t0). */
WG__PRIV void wg__ref_resid(const wg__pctx *c, int p, const double *wt,
                           const double *coef, double *r) {
  double R[9], t[3];
  wg__placement(c->R0 + 9 * (size_t)p, c->t0 + 3 * (size_t)p, wt, R, t);
  wg__ref_resid_at(c, p, R, t, wt, coef, r);
}

/* Seam residuals at sample s: gaps over tol_gap, normal difference over
 * tol_kink (|n_a - n_b| = 2 sin(kink/2)). */
WG__PRIV void wg__seam_resid_at(const wg__pctx *c, int s, const double *Ra,
                               const double *ta, const double *Rb,
                               const double *tb, const double *ca,
                               const double *cb, double *r) {
  double dab, dba, na[3], nb[3];
  wg__seam_eval(c->nc, ca, Ra, ta, cb, Rb, tb, c->seam_p + 3 * (size_t)s,
                &dab, &dba, na, nb);
  r[0] = dab / c->tol_gap;
  r[1] = dba / c->tol_gap;
  r[2] = (na[0] - nb[0]) / c->tol_kink;
  r[3] = (na[1] - nb[1]) / c->tol_kink;
  r[4] = (na[2] - nb[2]) / c->tol_kink;
}
/* The same, the panels placed by increments from (R0, t0). */
WG__PRIV void wg__seam_resid(const wg__pctx *c, int s, const double *wta,
                            const double *wtb, const double *ca,
                            const double *cb, double *r) {
  double Ra[9], ta[3], Rb[9], tb[3];
  int pa = c->seam_f[2 * s], pb = c->seam_f[2 * s + 1];
  wg__placement(c->R0 + 9 * (size_t)pa, c->t0 + 3 * (size_t)pa, wta, Ra, ta);
  wg__placement(c->R0 + 9 * (size_t)pb, c->t0 + 3 * (size_t)pb, wtb, Rb, tb);
  wg__seam_resid_at(c, s, Ra, ta, Rb, tb, ca, cb, r);
}

/* ---- per-panel fits (small LM) ---- */
typedef struct wg__alone_user {
  const wg__pctx *c;
  int p;
  const double *coef; /* NULL: x = (w0, w1, tau2, coefficients): a panel
                         on its own mold neither spins nor slides (the
                         coefficients do that; fixing them removes the
                         gauge freedom) */
} wg__alone_user;

WG__PRIV void wg__own_increment(const double *x, double *wt) {
  wt[0] = x[0];
  wt[1] = x[1];
  wt[2] = 0;
  wt[3] = 0;
  wt[4] = 0;
  wt[5] = x[2];
}

WG__PRIV void wg__alone_fn(const double *x, double *r, void *user) {
  const wg__alone_user *u = (const wg__alone_user *)user;
  if (u->coef) {
    wg__ref_resid(u->c, u->p, x, u->coef, r);
  } else {
    double wt[6];
    wg__own_increment(x, wt);
    wg__ref_resid(u->c, u->p, wt, x + 3, r);
  }
}

WG__PRIV void wg__rebase(wg__pctx *c, int p, const double *wt) {
  double R[9], t[3];
  wg__placement(c->R0 + 9 * (size_t)p, c->t0 + 3 * (size_t)p, wt, R, t);
  memcpy(c->R0 + 9 * (size_t)p, R, sizeof R);
  memcpy(c->t0 + 3 * (size_t)p, t, sizeof t);
}

/* Rotation F (row-major) with columns e1 = the axis projected on the plane
 * normal to the unit n (normalised), e2 = n x e1, n. */
WG__PRIV void wg__frame_of(const double *axis, const double *n, double *F) {
  double e1[3], e2[3], d = wg__dot3(axis, n);
  int i;
  for (i = 0; i < 3; i++) e1[i] = axis[i] - d * n[i];
  wg__normalize3(e1);
  wg__cross3(e2, n, e1);
  for (i = 0; i < 3; i++) {
    F[3 * i] = e1[i];
    F[3 * i + 1] = e2[i];
    F[3 * i + 2] = n[i];
  }
}

/* Each panel alone: start at the local fit's tangent plane over the
 * centroid (its Hessian as the paraboloid), then LM over motion and
 * coefficients against the reference samples. */
WG__PRIV void wg__fit_alone(wg__pctx *c) {
  int p, i;
  for (p = 0; p < c->n; p++) {
    const double *fr = c->frame + 12 * (size_t)p;
    double o[6], nl[3], x[6 + WG_MOLD_MAX_COEFFS], *R = c->R0 + 9 * (size_t)p;
    wg__alone_user u;
    int ns = c->ref_off[p + 1] - c->ref_off[p];
    wg__hfit_eval(c, p, 0, 0, o);
    for (i = 0; i < 3; i++) {
      c->t0[3 * p + i] = fr[i] + o[0] * fr[9 + i];
      nl[i] = -o[1] * fr[3 + i] - o[2] * fr[6 + i] + fr[9 + i];
    }
    wg__normalize3(nl);
    wg__frame_of(fr + 3, nl, R);
    memset(x, 0, sizeof x);
    x[3] = 0.5 * o[3];
    x[4] = o[4];
    x[5] = 0.5 * o[5];
    u.c = c;
    u.p = p;
    u.coef = NULL;
    wg__small_lm(wg__alone_fn, &u, x, 3 + c->nc, ns + 6, 30, c->ws);
    {
      double wt[6];
      wg__own_increment(x, wt);
      wg__rebase(c, p, wt);
    }
    memcpy(c->alone_coef + (size_t)c->nc * p, x + 3,
           sizeof(double) * (size_t)c->nc);
  }
}

/* Turn panel p's frame about its axis into its mold's principal frame
 * (x along the direction of k1, the larger curvature; the half turn
 * chosen so the mean curvature grows along +x), rotating its coefficients
 * to match. */
WG__PRIV void wg__principal_frame(wg__pctx *c, int p, double *coef) {
  double phi, rc[WG_MOLD_MAX_COEFFS], Rz[9], *R = c->R0 + 9 * (size_t)p;
  phi = 0.5 * atan2(coef[1], coef[0] - coef[2]) + 2 * atan(1.0);
  wg__mold_rotate(c->nc, coef, phi, rc);
  if (c->nc > 3 && 6 * rc[3] + 2 * rc[5] < 0) {
    phi += 4 * atan(1.0);
    wg__mold_rotate(c->nc, coef, phi, rc);
  }
  memcpy(coef, rc, sizeof(double) * (size_t)c->nc);
  memset(Rz, 0, sizeof Rz);
  Rz[0] = cos(phi);
  Rz[1] = -sin(phi);
  Rz[3] = sin(phi);
  Rz[4] = cos(phi);
  Rz[8] = 1;
  wg__mat3_mul(R, Rz, R);
}

/* Least-squares coefficients of mold j with its panels' motions fixed
 * (linear: vertical residuals q_z - sum c_i phi_i(q_x, q_y)). */
WG__PRIV void wg__refit_mold(wg__pctx *c, int j) {
  double A[WG_MOLD_MAX_COEFFS * WG_MOLD_MAX_COEFFS], b[WG_MOLD_MAX_COEFFS];
  int nc = c->nc, p, i, q, r, any = 0;
  memset(A, 0, sizeof A);
  memset(b, 0, sizeof b);
  for (p = 0; p < c->n; p++) {
    if (c->lab[p] != j) continue;
    any = 1;
    for (i = c->ref_off[p]; i < c->ref_off[p + 1]; i++) {
      double qv[3], phi[7], px[7], py[7];
      double w = 1.0 / (double)(c->ref_off[p + 1] - c->ref_off[p]);
      wg__to_local(c->R0 + 9 * (size_t)p, c->t0 + 3 * (size_t)p,
                   c->ref + 3 * (size_t)i, qv);
      wg__mold_basis(nc, qv[0], qv[1], phi, px, py);
      for (q = 0; q < nc; q++) {
        b[q] += w * phi[q] * qv[2];
        for (r = 0; r < nc; r++) A[q * nc + r] += w * phi[q] * phi[r];
      }
    }
  }
  if (!any) return;
  for (q = 0; q < nc; q++) A[q * nc + q] += 1e-12 * (1 + A[q * nc + q]);
  if (wg__chol_solve(A, b, nc))
    memcpy(c->coef + (size_t)nc * j, b, sizeof(double) * (size_t)nc);
}

/* Shared molds: the mean of the cluster's coefficients in principal
 * frames, then `rounds` alternations of per-panel motion fits and
 * per-mold coefficient fits. */
WG__PRIV void wg__fit_clusters(wg__pctx *c, int rounds, int *cnt) {
  int p, j, i, k, nc = c->nc;
  double pc[WG_MOLD_MAX_COEFFS];
  memset(c->coef, 0, sizeof(double) * (size_t)nc * (size_t)c->nmolds);
  for (j = 0; j < c->nmolds; j++) cnt[j] = 0;
  for (p = 0; p < c->n; p++) {
    memcpy(c->R0 + 9 * (size_t)p, c->alone_R + 9 * (size_t)p,
           sizeof(double) * 9);
    memcpy(c->t0 + 3 * (size_t)p, c->alone_t + 3 * (size_t)p,
           sizeof(double) * 3);
    memcpy(pc, c->alone_coef + (size_t)nc * p, sizeof(double) * (size_t)nc);
    wg__principal_frame(c, p, pc);
    for (i = 0; i < nc; i++) c->coef[(size_t)nc * c->lab[p] + i] += pc[i];
    cnt[c->lab[p]]++;
  }
  for (j = 0; j < c->nmolds; j++)
    for (i = 0; i < nc; i++)
      if (cnt[j]) c->coef[(size_t)nc * j + i] /= cnt[j];
  for (k = 0; k < rounds; k++) {
    for (p = 0; p < c->n; p++) {
      double x[6] = {0, 0, 0, 0, 0, 0};
      wg__alone_user u;
      u.c = c;
      u.p = p;
      u.coef = c->coef + (size_t)nc * c->lab[p];
      wg__small_lm(wg__alone_fn, &u, x, 6,
                   c->ref_off[p + 1] - c->ref_off[p] + 6, 20, c->ws);
      wg__rebase(c, p, x);
    }
    for (j = 0; j < c->nmolds; j++) wg__refit_mold(c, j);
  }
}

/* ---- report --------------------------------------------------------------- */
WG__PRIV int wg__dcmp(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return (x > y) - (x < y);
}

WG__PRIV double wg__median_sorted(const double *v, int n) {
  if (n <= 0) return 0;
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

/* The seam figures of a report from per-sample gaps and kinks (radians):
 * medians, largest, means, histograms over [0, largest]. tmp: n doubles. */
WG__PRIV void wg__seam_stats(wg_seam_report *rep, const double *gap,
                            const double *kink, int n, double *tmp) {
  double sg = 0, sk = 0, deg = 45.0 / atan(1.0);
  int s;
  rep->seam_samples = n;
  rep->gap_median = rep->gap_max = rep->gap_mean = 0;
  rep->kink_median_deg = rep->kink_max_deg = rep->kink_mean_deg = 0;
  memset(rep->gap_hist, 0, sizeof rep->gap_hist);
  memset(rep->kink_hist, 0, sizeof rep->kink_hist);
  for (s = 0; s < n; s++) {
    sg += gap[s];
    sk += kink[s];
  }
  if (n > 0) {
    memcpy(tmp, gap, sizeof(double) * (size_t)n);
    qsort(tmp, (size_t)n, sizeof(double), wg__dcmp);
    rep->gap_median = wg__median_sorted(tmp, n);
    rep->gap_max = tmp[n - 1];
    memcpy(tmp, kink, sizeof(double) * (size_t)n);
    qsort(tmp, (size_t)n, sizeof(double), wg__dcmp);
    rep->kink_median_deg = deg * wg__median_sorted(tmp, n);
    rep->kink_max_deg = deg * tmp[n - 1];
    rep->gap_mean = sg / n;
    rep->kink_mean_deg = deg * sk / n;
  }
  rep->gap_bin_width = rep->gap_max > 0 ? rep->gap_max / WG_PANEL_HIST_BINS : 1;
  rep->kink_bin_width_deg =
      rep->kink_max_deg > 0 ? rep->kink_max_deg / WG_PANEL_HIST_BINS : 1;
  for (s = 0; s < n; s++) {
    int bg = (int)(gap[s] / rep->gap_bin_width);
    int bk = (int)(deg * kink[s] / rep->kink_bin_width_deg);
    rep->gap_hist[bg < WG_PANEL_HIST_BINS ? bg : WG_PANEL_HIST_BINS - 1]++;
    rep->kink_hist[bk < WG_PANEL_HIST_BINS ? bk : WG_PANEL_HIST_BINS - 1]++;
  }
}

/* Distance of panel p's corner at vertex v from the placed mold, along
 * the mold's axis: the mold point over the corner's footprint (its (x, y)
 * in the panel's frame, as footprints.csv gives it) against the vertex,
 * which is what a rebuild from the fabrication files shows. */
WG__PRIV double wg__corner_dist(const wg__pctx *c, int p, const double *cf,
                                int v) {
  double q[3], gx, gy;
  wg__to_local(c->R0 + 9 * (size_t)p, c->t0 + 3 * (size_t)p,
               c->m->positions + 3 * (size_t)v, q);
  return fabs(q[2] - wg__mold_val(c->nc, cf, q[0], q[1], &gx, &gy));
}

/* Report of the current state (R0, t0, coef); gap/kink per sample into
 * gap and kink (kink in radians), tmp: nseam doubles. */
WG__PRIV void wg__report(const wg__pctx *c, wg_seam_report *rep, double *gap,
                        double *kink, double *tmp) {
  int s, p, i, nc = c->nc;
  double zero[6] = {0, 0, 0, 0, 0, 0}, r[5], cost = 0, rs = 0, rmax = 0;
  long nref = 0;
  memset(rep, 0, sizeof *rep);
  rep->panels = c->n;
  rep->molds = c->nmolds;
  rep->seam_samples = c->nseam;
  for (s = 0; s < c->nseam; s++) {
    int pa = c->seam_f[2 * s], pb = c->seam_f[2 * s + 1];
    double dab, dba, na[3], nb[3];
    const double *ca = c->coef + (size_t)nc * c->lab[pa];
    const double *cb = c->coef + (size_t)nc * c->lab[pb];
    wg__seam_eval(nc, ca, c->R0 + 9 * (size_t)pa, c->t0 + 3 * (size_t)pa, cb,
                  c->R0 + 9 * (size_t)pb, c->t0 + 3 * (size_t)pb,
                  c->seam_p + 3 * (size_t)s, &dab, &dba, na, nb);
    gap[s] = 0.5 * (fabs(dab) + fabs(dba));
    kink[s] = wg__angle(na, nb);
    wg__seam_resid(c, s, zero, zero, ca, cb, r);
    for (i = 0; i < 5; i++) cost += 0.5 * r[i] * r[i];
  }
  for (p = 0; p < c->n; p++) {
    const double *cf = c->coef + (size_t)nc * c->lab[p];
    for (i = c->ref_off[p]; i < c->ref_off[p + 1]; i++) {
      double d = fabs(wg__mold_dist(nc, cf, c->R0 + 9 * (size_t)p,
                                    c->t0 + 3 * (size_t)p,
                                    c->ref + 3 * (size_t)i));
      double w = 1.0 / c->tol_ref;
      cost += 0.5 * (w * d) * (w * d);
      rs += d * d;
      if (d > rmax) rmax = d;
      nref++;
    }
    for (i = c->m->face_offsets[p]; i < c->m->face_offsets[p + 1]; i++) {
      double d = wg__corner_dist(c, p, cf, c->m->face_vertices[i]);
      rs += d * d;
      if (d > rmax) rmax = d;
      nref++;
    }
  }
  rep->cost = cost;
  rep->ref_rms = nref ? sqrt(rs / nref) : 0;
  rep->ref_max = rmax;
  wg__seam_stats(rep, gap, kink, c->nseam, tmp);
}

/* ---- analytic Jacobians of the joint fit's blocks --------------------------
 * With R = R0 E(w), t = t0 + R0 tau and y = R0^T (X - t0), a point's mold
 * coordinates are q = E^T (y - tau); E(w + d) = E(w) exp([J_r(w) d]x) with
 * the right Jacobian of SO(3) J_r(w) = I - (1 - cos th)/th^2 [w]x +
 * (th - sin th)/th^3 [w]x^2 (Chirikjian 2012, Vol. 2, Sec. 10.6), so
 * dq/dw = [q]x J_r and dq/dtau = -E^T. */
WG__PRIV void wg__skew(const double *v, double *S) {
  S[0] = 0;     S[1] = -v[2]; S[2] = v[1];
  S[3] = v[2];  S[4] = 0;     S[5] = -v[0];
  S[6] = -v[1]; S[7] = v[0];  S[8] = 0;
}
WG__PRIV void wg__right_jac(const double *w, double *J) {
  double th2 = wg__dot3(w, w), a, b, S[9], S2[9];
  int i;
  if (th2 < 1e-12) {
    a = 0.5 - th2 / 24;
    b = 1.0 / 6 - th2 / 120;
  } else {
    double th = sqrt(th2);
    a = (1 - cos(th)) / th2;
    b = (th - sin(th)) / (th2 * th);
  }
  wg__skew(w, S);
  wg__mat3_mul(S, S, S2);
  for (i = 0; i < 9; i++) J[i] = -a * S[i] + b * S2[i];
  J[0] += 1;
  J[4] += 1;
  J[8] += 1;
}
WG__PRIV void wg__mat3_vec(const double *A, const double *x, double *y) {
  double t[3];
  int i;
  for (i = 0; i < 3; i++)
    t[i] = A[3 * i] * x[0] + A[3 * i + 1] * x[1] + A[3 * i + 2] * x[2];
  memcpy(y, t, sizeof t);
}
WG__PRIV void wg__mat3_tvec(const double *A, const double *x, double *y) {
  double t[3];
  int i;
  for (i = 0; i < 3; i++) t[i] = A[i] * x[0] + A[3 + i] * x[1] + A[6 + i] * x[2];
  memcpy(y, t, sizeof t);
}

/* Mold value, first and second derivatives at (x, y). */
WG__PRIV void wg__mold_d2(int nc, const double *c, double x, double y,
                         double *o) {
  o[0] = wg__mold_val(nc, c, x, y, &o[1], &o[2]);
  o[3] = 2 * c[0];
  o[4] = c[1];
  o[5] = 2 * c[2];
  if (nc > 3) {
    o[3] += 6 * c[3] * x + 2 * c[4] * y;
    o[4] += 2 * c[4] * x + 2 * c[5] * y;
    o[5] += 2 * c[5] * x + 6 * c[6] * y;
  }
}

/* The panel's state for one block evaluation. */
typedef struct wg__pose {
  double R0[9], t0[3], E[9], J[9], w[3], tau[3];
} wg__pose;

WG__PRIV void wg__pose_init(wg__pose *P, const double *R0, const double *t0,
                           const double *wt) {
  memcpy(P->R0, R0, sizeof P->R0);
  memcpy(P->t0, t0, sizeof P->t0);
  memcpy(P->w, wt, sizeof P->w);
  memcpy(P->tau, wt + 3, sizeof P->tau);
  wg__rot_exp(P->w, P->E);
  wg__right_jac(P->w, P->J);
}

/* Mold coordinates q of world X. */
WG__PRIV void wg__pose_local(const wg__pose *P, const double *X, double *q) {
  double d[3], y[3];
  wg__sub3(d, X, P->t0);
  wg__mat3_tvec(P->R0, d, y);
  wg__sub3(y, y, P->tau);
  wg__mat3_tvec(P->E, y, q);
}

/* Signed first-order distance of world X from the placed mold with its
 * derivatives: gX (d/dX, 3), gv (d/d(w, tau), 6), gc (d/dcoefficients). */
WG__PRIV double wg__dist_jac(int nc, const double *c, const wg__pose *P,
                            const double *X, double *gX, double *gv,
                            double *gc) {
  double q[3], o[6], W, e, gq[3], M[9], S[9], RE[9], phi[7], px[7], py[7];
  int i, j;
  wg__pose_local(P, X, q);
  wg__mold_d2(nc, c, q[0], q[1], o);
  W = sqrt(1 + o[1] * o[1] + o[2] * o[2]);
  e = q[2] - o[0];
  gq[0] = -o[1] / W - e * (o[1] * o[3] + o[2] * o[4]) / (W * W * W);
  gq[1] = -o[2] / W - e * (o[1] * o[4] + o[2] * o[5]) / (W * W * W);
  gq[2] = 1 / W;
  wg__skew(q, S);
  wg__mat3_mul(S, P->J, M); /* dq/dw */
  for (j = 0; j < 3; j++) {
    gv[j] = gq[0] * M[j] + gq[1] * M[3 + j] + gq[2] * M[6 + j];
    /* dq/dtau = -E^T: row gq^T (-E^T) = -(E gq)^T */
    gv[3 + j] = -(P->E[3 * j] * gq[0] + P->E[3 * j + 1] * gq[1] +
                  P->E[3 * j + 2] * gq[2]);
  }
  if (gX) { /* dq/dX = E^T R0^T: gX = R0 E gq */
    wg__mat3_mul(P->R0, P->E, RE);
    wg__mat3_vec(RE, gq, gX);
  }
  wg__mold_basis(nc, q[0], q[1], phi, px, py);
  for (i = 0; i < nc; i++)
    gc[i] = -phi[i] / W - e * (o[1] * px[i] + o[2] * py[i]) / (W * W * W);
  return e / W;
}

/* Foot point F of world p on the placed mold (along its axis) and the unit
 * normal n there, with derivatives with respect to (w, tau, coefficients):
 * dF, dn are 3 x (6 + nc), row-major. */
WG__PRIV void wg__foot_jac(int nc, const double *c, const wg__pose *P,
                          const double *p, double *F, double *n, double *dF,
                          double *dn) {
  double q[3], o[6], f[3], v[3], nl[3], RE[9], Sf[9], Sq[9], Sn[9], A[9];
  double Df[9], Dn[9], T1[9], T2[9], T3[9], phi[7], px[7], py[7], vn;
  int i, j, nv = 6 + WG_MOLD_MAX_COEFFS; /* row stride of dF, dn */
  wg__pose_local(P, p, q);
  wg__mold_d2(nc, c, q[0], q[1], o);
  f[0] = q[0];
  f[1] = q[1];
  f[2] = o[0];
  wg__mat3_mul(P->R0, P->E, RE);
  {
    double g[3];
    wg__mat3_vec(P->R0, P->tau, g);
    wg__mat3_vec(RE, f, F);
    for (i = 0; i < 3; i++) F[i] += P->t0[i] + g[i];
  }
  v[0] = -o[1];
  v[1] = -o[2];
  v[2] = 1;
  vn = wg__norm3(v);
  for (i = 0; i < 3; i++) nl[i] = v[i] / vn;
  wg__mat3_vec(RE, nl, n);
  /* Df = df/dq; Dn = dnl/dq = (I - nl nl^T) dv/dq / |v| */
  memset(Df, 0, sizeof Df);
  Df[0] = 1;
  Df[4] = 1;
  Df[6] = o[1];
  Df[7] = o[2];
  {
    double dvx[3], dvy[3];
    dvx[0] = -o[3]; dvx[1] = -o[4]; dvx[2] = 0;
    dvy[0] = -o[4]; dvy[1] = -o[5]; dvy[2] = 0;
    for (i = 0; i < 3; i++) {
      double ax = dvx[i] - nl[i] * wg__dot3(nl, dvx);
      double ay = dvy[i] - nl[i] * wg__dot3(nl, dvy);
      Dn[3 * i] = ax / vn;
      Dn[3 * i + 1] = ay / vn;
      Dn[3 * i + 2] = 0;
    }
  }
  /* dq/dw = [q]x J, dq/dtau = -E^T */
  wg__skew(q, Sq);
  wg__mat3_mul(Sq, P->J, A);
  /* dF/dw = RE (-[f]x J + Df A) */
  wg__skew(f, Sf);
  wg__mat3_mul(Sf, P->J, T1);
  wg__mat3_mul(Df, A, T2);
  for (i = 0; i < 9; i++) T3[i] = T2[i] - T1[i];
  wg__mat3_mul(RE, T3, T1);
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++) dF[i * nv + j] = T1[3 * i + j];
  /* dF/dtau = R0 (I - E Df E^T) */
  {
    double Et[9];
    for (i = 0; i < 3; i++)
      for (j = 0; j < 3; j++) Et[3 * i + j] = P->E[3 * j + i];
    wg__mat3_mul(Df, Et, T1);
    wg__mat3_mul(P->E, T1, T2);
    for (i = 0; i < 9; i++) T2[i] = -T2[i];
    T2[0] += 1;
    T2[4] += 1;
    T2[8] += 1;
    wg__mat3_mul(P->R0, T2, T1);
    for (i = 0; i < 3; i++)
      for (j = 0; j < 3; j++) dF[i * nv + 3 + j] = T1[3 * i + j];
    /* dn/dw = RE (-[nl]x J + Dn A); dn/dtau = RE Dn (-E^T) */
    wg__skew(nl, Sn);
    wg__mat3_mul(Sn, P->J, T1);
    wg__mat3_mul(Dn, A, T2);
    for (i = 0; i < 9; i++) T3[i] = T2[i] - T1[i];
    wg__mat3_mul(RE, T3, T1);
    for (i = 0; i < 3; i++)
      for (j = 0; j < 3; j++) dn[i * nv + j] = T1[3 * i + j];
    wg__mat3_mul(Dn, Et, T1);
    wg__mat3_mul(RE, T1, T2);
    for (i = 0; i < 3; i++)
      for (j = 0; j < 3; j++) dn[i * nv + 3 + j] = -T2[3 * i + j];
  }
  /* coefficients: df/dc_i = (0, 0, phi_i); dv/dc_i = (-px_i, -py_i, 0) */
  wg__mold_basis(nc, q[0], q[1], phi, px, py);
  for (j = 0; j < nc; j++) {
    double dv[3], dnl[3], d = 0;
    dv[0] = -px[j];
    dv[1] = -py[j];
    dv[2] = 0;
    d = wg__dot3(nl, dv);
    for (i = 0; i < 3; i++) dnl[i] = (dv[i] - nl[i] * d) / vn;
    for (i = 0; i < 3; i++) {
      dF[i * nv + 6 + j] = RE[3 * i + 2] * phi[j];
      dn[i * nv + 6 + j] =
          RE[3 * i] * dnl[0] + RE[3 * i + 1] * dnl[1] + RE[3 * i + 2] * dnl[2];
    }
  }
}

/* ---- the joint fit's placement: contact point and slide ----------------- */
/* Tangent frame of a height field with gradient g: columns e1 (the x axis
 * projected on the tangent plane), e2 = n x e1, n = (-g_x, -g_y, 1) / W;
 * row-major, F[3 i + j] = component i of column j. */
WG__PRIV void wg__tangent_frame(const double *g, double *F) {
  double n[3], x[3] = {1, 0, 0};
  n[0] = -g[0];
  n[1] = -g[1];
  n[2] = 1;
  wg__normalize3(n);
  wg__frame_of(x, n, F);
}

/* Angular velocity Om of the tangent frame F (wg__tangent_frame) per unit
 * change of g_k: de_i = Om x e_i, so Om = 1/2 sum_i e_i x de_i, with
 * dn = (dv - n (n . dv)) / |v| for v = (-g_x, -g_y, 1), de1 likewise from
 * u = x - n_x n, de2 = dn x e1 + n x de1. */
WG__PRIV void wg__tangent_rate(const double *g, const double *F, int k,
                              double *Om) {
  double n[3], e1[3], e2[3], v[3], dv[3], dn[3], u[3], du[3], de1[3];
  double de2[3], a[3], b[3], vn, un, d;
  int i;
  for (i = 0; i < 3; i++) {
    e1[i] = F[3 * i];
    e2[i] = F[3 * i + 1];
    n[i] = F[3 * i + 2];
  }
  v[0] = -g[0];
  v[1] = -g[1];
  v[2] = 1;
  vn = wg__norm3(v);
  dv[0] = k == 0 ? -1 : 0;
  dv[1] = k == 1 ? -1 : 0;
  dv[2] = 0;
  d = wg__dot3(n, dv);
  for (i = 0; i < 3; i++) dn[i] = (dv[i] - n[i] * d) / vn;
  for (i = 0; i < 3; i++) {
    u[i] = (i == 0) - n[0] * n[i];
    du[i] = -dn[0] * n[i] - n[0] * dn[i];
  }
  un = wg__norm3(u);
  d = wg__dot3(e1, du);
  for (i = 0; i < 3; i++) de1[i] = (du[i] - e1[i] * d) / un;
  wg__cross3(a, dn, e1);
  wg__cross3(b, n, de1);
  for (i = 0; i < 3; i++) de2[i] = a[i] + b[i];
  wg__cross3(a, e1, de1);
  wg__cross3(b, e2, de2);
  wg__cross3(v, n, dn);
  for (i = 0; i < 3; i++) Om[i] = 0.5 * (a[i] + b[i] + v[i]);
}

/* The twist Jacobian G of wg__jplace at the placement R with contact o
 * (o[0], o[1] = a, b), mold derivatives d2 = (m, m_x, m_y, m_xx, m_xy,
 * m_yy) there, tangent frame F and start normal n0. */
WG__PRIV void wg__jplace_twist(int nc, const double *x, const double *F,
                              const double *R, const double *n0,
                              const double *o, const double *d2,
                              double *G) {
  double Jr[9], FJ[9], Om[2][3], phi[7], px[7], py[7], dg[2], dw[3];
  double dtau[3], q[3];
  int i, j, k, nv = 6 + nc;
  memset(G, 0, sizeof(double) * 6 * (size_t)nv);
  wg__right_jac(x, Jr);
  wg__mat3_mul(F, Jr, FJ);
  for (j = 0; j < 3; j++) { /* w */
    for (i = 0; i < 3; i++) dw[i] = FJ[3 * i + j];
    wg__cross3(dtau, o, dw);
    for (i = 0; i < 3; i++) {
      G[i * nv + j] = dw[i];
      G[(3 + i) * nv + j] = dtau[i];
    }
  }
  wg__mat3_tvec(R, n0, q); /* tau_z */
  for (i = 0; i < 3; i++) G[(3 + i) * nv + 5] = q[i];
  wg__tangent_rate(d2 + 1, F, 0, Om[0]);
  wg__tangent_rate(d2 + 1, F, 1, Om[1]);
  wg__mold_basis(nc, o[0], o[1], phi, px, py);
  for (k = 0; k < 2 + nc; k++) { /* a, b, then the coefficients */
    double dO[3];
    int col = k < 2 ? 3 + k : 6 + k - 2;
    if (k < 2) {
      dg[0] = k == 0 ? d2[3] : d2[4];
      dg[1] = k == 0 ? d2[4] : d2[5];
      dO[0] = k == 0;
      dO[1] = k == 1;
      dO[2] = d2[1 + k];
    } else {
      dg[0] = px[k - 2];
      dg[1] = py[k - 2];
      dO[0] = dO[1] = 0;
      dO[2] = phi[k - 2];
    }
    for (i = 0; i < 3; i++) dw[i] = -(Om[0][i] * dg[0] + Om[1][i] * dg[1]);
    wg__cross3(dtau, o, dw);
    for (i = 0; i < 3; i++) {
      G[i * nv + col] = dw[i];
      G[(3 + i) * nv + col] = dtau[i] - dO[i];
    }
  }
}

/* In the joint fit a panel is placed through its contact point o = (a, b,
 * m(a, b)) on its mold, the mold point under the panel's centre, and the
 * mold's tangent frame F there: x = (w, s, tau_z), (a, b) = (a0, b0) + s,
 * the contact frame Rc = Rc0 exp([w]x) at the world point tc + tau_z n0
 * (n0 = Rc0 e_z, the start normal), so R = Rc F^T, t = tc + tau_z n0 -
 * R o. Sliding a panel over its mold is then the straight line s (the
 * mold keeps touching the same tangent plane at the same point), rotations
 * turn about the contact point, and new coefficients leave the panel
 * touching there. With the former increments (translations in the mold
 * frame, rotations about its origin) the slide follows a curve (tau_z =
 * m(s), the tilt atan(m_x)), and a shared cubic mold's panels, which find
 * their curvature by sliding, crept along that curved valley by a few per
 * cent of cost per iteration (docs/panel.md, "Joint fit").
 * G (6 x (6 + nc), row-major, NULL: not wanted) is the twist (dw, dtau) of
 * the placement (R exp([dw]x), t + R dtau) per unit change of x and of the
 * coefficients: for w, dw = F J_r(w) e_j, dtau = o x dw; for tau_z,
 * dtau = R^T n0; for a, b, c_i, which move o by do and turn F by Om
 * (wg__tangent_rate through the gradient), dw = -Om, dtau = o x dw - do. */
WG__PRIV void wg__jplace(const wg__pctx *c, int p, const double *x,
                        const double *coef, double *R, double *t,
                        double *G) {
  const double *jc = c->jc + 14 * (size_t)p, *Rc0 = jc + 5;
  double E[9], Rc[9], F[9], Ft[9], o[3], Ro[3], d2[6], n0[3];
  double a = jc[0] + x[3], b = jc[1] + x[4];
  int i, j;
  wg__rot_exp(x, E);
  wg__mat3_mul(Rc0, E, Rc);
  wg__mold_d2(c->nc, coef, a, b, d2);
  wg__tangent_frame(d2 + 1, F);
  for (i = 0; i < 3; i++)
    for (j = 0; j < 3; j++) Ft[3 * i + j] = F[3 * j + i];
  wg__mat3_mul(Rc, Ft, R);
  o[0] = a;
  o[1] = b;
  o[2] = d2[0];
  wg__mat3_vec(R, o, Ro);
  for (i = 0; i < 3; i++) {
    n0[i] = Rc0[3 * i + 2];
    t[i] = jc[2 + i] + n0[i] * x[5] - Ro[i];
  }
  if (G) wg__jplace_twist(c->nc, x, F, R, n0, o, d2, G);
}

/* wg__jplace through a per-panel cache of the last call: a panel is in
 * its reference block and in about 20 seam blocks, which one pass of the
 * LM evaluates at the same x. Entry: state (0 empty, 1 R and t, 2 also
 * G), x (6), the coefficients, R, t, G; a hit needs the same bits. */
#define WG__JCACHE (1 + 6 + WG_MOLD_MAX_COEFFS + 12 + \
                    6 * (6 + WG_MOLD_MAX_COEFFS))
WG__PRIV void wg__jplace_cached(const wg__pctx *c, int p, const double *x,
                               const double *coef, double *R, double *t,
                               double *G) {
  double *e = c->jcache + WG__JCACHE * (size_t)p, *ex = e + 1;
  double *ec = ex + 6, *eR = ec + WG_MOLD_MAX_COEFFS, *eG = eR + 12;
  int nc = c->nc;
  size_t ng = sizeof(double) * 6 * (size_t)(6 + nc);
  if (e[0] >= (G ? 2 : 1) && memcmp(ex, x, 6 * sizeof(double)) == 0 &&
      memcmp(ec, coef, (size_t)nc * sizeof(double)) == 0) {
    memcpy(R, eR, 9 * sizeof(double));
    memcpy(t, eR + 9, 3 * sizeof(double));
    if (G) memcpy(G, eG, ng);
    return;
  }
  wg__jplace(c, p, x, coef, R, t, G);
  e[0] = G ? 2 : 1;
  memcpy(ex, x, 6 * sizeof(double));
  memcpy(ec, coef, (size_t)nc * sizeof(double));
  memcpy(eR, R, 9 * sizeof(double));
  memcpy(eR + 9, t, 3 * sizeof(double));
  if (G) memcpy(eG, G, ng);
}

/* Chain rule through the placement: tw = d r / d(twist) (6) of one panel,
 * Jm = tw G[:, 0..6) (its motion columns, set), Jc += tw G[:, 6..6+nc)
 * (its mold's coefficient columns). */
WG__PRIV void wg__jchain(const double *tw, const double *G, int nc,
                        double *Jm, double *Jc) {
  int k, l, nv = 6 + nc;
  for (k = 0; k < nv; k++) {
    double v = 0;
    for (l = 0; l < 6; l++) v += tw[l] * G[l * nv + k];
    if (k < 6)
      Jm[k] = v;
    else
      Jc[k - 6] += v;
  }
}

/* The contact points of the joint fit from the current state (14 per
 * panel): (a, b) = the panel's centre in its mold frame, tc = its mold's
 * point there in the world, Rc0 = R0 F (the tangent frame there). */
WG__PRIV void wg__jcontact(wg__pctx *c) {
  int p;
  for (p = 0; p < c->n; p++) {
    const double *R0 = c->R0 + 9 * (size_t)p, *t0 = c->t0 + 3 * (size_t)p;
    const double *coef = c->coef + (size_t)c->nc * c->lab[p];
    double q[3], o[3], d2[6], F[9], *jc = c->jc + 14 * (size_t)p;
    wg__to_local(R0, t0, c->frame + 12 * (size_t)p, q);
    wg__mold_d2(c->nc, coef, q[0], q[1], d2);
    o[0] = q[0];
    o[1] = q[1];
    o[2] = d2[0];
    jc[0] = o[0];
    jc[1] = o[1];
    wg__to_world(R0, t0, o, jc + 2);
    wg__tangent_frame(d2 + 1, F);
    wg__mat3_mul(R0, F, jc + 5);
  }
}

WG__PRIV void wg__jref_jac(const wg__pctx *c, int p, const double *xb,
                          double *r, double *J) {
  enum { M = 6 * (6 + WG_MOLD_MAX_COEFFS) };
  wg__pose P;
  int a = c->ref_off[p], b = c->ref_off[p + 1], i, j, nc = c->nc;
  int nv = 6 + nc, ns = b - a;
  double w = 1.0 / c->tol_ref, gv[6], gc[WG_MOLD_MAX_COEFFS], G[M], R[9];
  double t[3], zero[6] = {0, 0, 0, 0, 0, 0};
  wg__jplace_cached(c, p, xb, xb + 6, R, t, G);
  wg__pose_init(&P, R, t, zero);
  memset(J, 0, sizeof(double) * (size_t)(ns + 6) * (size_t)nv);
  for (i = 0; i < ns; i++) {
    double d = wg__dist_jac(nc, xb + 6, &P, c->ref + 3 * (size_t)(a + i),
                            NULL, gv, gc);
    r[i] = w * d;
    for (j = 0; j < 6; j++) gv[j] *= w;
    for (j = 0; j < nc; j++) J[i * nv + 6 + j] = w * gc[j];
    wg__jchain(gv, G, nc, J + i * nv, J + i * nv + 6);
  }
  for (j = 0; j < 3; j++) {
    r[ns + j] = c->w_prior * xb[j];
    r[ns + 3 + j] = c->w_prior * xb[3 + j] / c->h;
    J[(ns + j) * nv + j] = c->w_prior;
    J[(ns + 3 + j) * nv + 3 + j] = c->w_prior / c->h;
  }
}

WG__PRIV void wg__jseam_jac(const wg__pctx *c, int s, int same,
                           const double *xb, double *r, double *J) {
  enum { M = 6 + WG_MOLD_MAX_COEFFS };
  wg__pose A, B;
  int nc = c->nc, pa = c->seam_f[2 * s], pb = c->seam_f[2 * s + 1];
  int nv = 12 + (same ? nc : 2 * nc), ka = 12, kb = same ? 12 : 12 + nc;
  int i, j;
  const double *ca = xb + 12, *cb = xb + kb, *p = c->seam_p + 3 * (size_t)s;
  double Fa[3], na[3], dFa[3 * M], dna[3 * M], Fb[3], nb[3], dFb[3 * M],
      dnb[3 * M];
  double gX[3], gv[6], gc[WG_MOLD_MAX_COEFFS], d, ig = 1 / c->tol_gap,
      ik = 1 / c->tol_kink;
  double Ga[6 * M], Gb[6 * M], R[9], tr[3], zero[6] = {0, 0, 0, 0, 0, 0};
  wg__jplace_cached(c, pa, xb, ca, R, tr, Ga);
  wg__pose_init(&A, R, tr, zero);
  wg__jplace_cached(c, pb, xb + 6, cb, R, tr, Gb);
  wg__pose_init(&B, R, tr, zero);
  wg__foot_jac(nc, ca, &A, p, Fa, na, dFa, dna);
  wg__foot_jac(nc, cb, &B, p, Fb, nb, dFb, dnb);
  memset(J, 0, sizeof(double) * 5 * (size_t)nv);
  /* r0: a's foot point from b */
  d = wg__dist_jac(nc, cb, &B, Fa, gX, gv, gc);
  r[0] = ig * d;
  for (j = 0; j < 6 + nc; j++) {
    double t = gX[0] * dFa[j] + gX[1] * dFa[M + j] + gX[2] * dFa[2 * M + j];
    J[j < 6 ? j : ka + j - 6] += ig * t;
  }
  for (j = 0; j < 6; j++) J[6 + j] += ig * gv[j];
  for (j = 0; j < nc; j++) J[kb + j] += ig * gc[j];
  /* r1: b's foot point from a */
  d = wg__dist_jac(nc, ca, &A, Fb, gX, gv, gc);
  r[1] = ig * d;
  for (j = 0; j < 6 + nc; j++) {
    double t = gX[0] * dFb[j] + gX[1] * dFb[M + j] + gX[2] * dFb[2 * M + j];
    J[nv + (j < 6 ? 6 + j : kb + j - 6)] += ig * t;
  }
  for (j = 0; j < 6; j++) J[nv + j] += ig * gv[j];
  for (j = 0; j < nc; j++) J[nv + ka + j] += ig * gc[j];
  /* r2..4: normals */
  for (i = 0; i < 3; i++) {
    double *row = J + (2 + i) * nv;
    r[2 + i] = ik * (na[i] - nb[i]);
    for (j = 0; j < 6 + nc; j++) {
      row[j < 6 ? j : ka + j - 6] += ik * dna[i * M + j];
      row[j < 6 ? 6 + j : kb + j - 6] -= ik * dnb[i * M + j];
    }
  }
  /* the twists of a and b through their placements (wg__jplace) */
  for (i = 0; i < 5; i++) {
    double *row = J + i * nv, twa[6], twb[6];
    memcpy(twa, row, sizeof twa);
    memcpy(twb, row + 6, sizeof twb);
    wg__jchain(twa, Ga, nc, row, row + ka);
    wg__jchain(twb, Gb, nc, row + 6, row + kb);
  }
}

/* ---- joint Levenberg-Marquardt over molds and motions ---------------------- */
typedef struct wg__jblk {
  const wg__pctx *c;
  int index;      /* panel (reference block) or sample (seam block) */
  int same_mold;  /* seam block: both panels on one mold */
} wg__jblk;

WG__PRIV int wg__jref_eval(const double *xb, double *r, double *J,
                          void *user) {
  const wg__jblk *b = (const wg__jblk *)user;
  double R[9], t[3];
  if (J) {
    wg__jref_jac(b->c, b->index, xb, r, J);
  } else {
    wg__jplace_cached(b->c, b->index, xb, xb + 6, R, t, NULL);
    wg__ref_resid_at(b->c, b->index, R, t, xb, xb + 6, r);
  }
  return 0;
}
WG__PRIV int wg__jseam_eval(const double *xb, double *r, double *J,
                           void *user) {
  const wg__jblk *b = (const wg__jblk *)user;
  int nc = b->c->nc;
  const double *ca = xb + 12, *cb = b->same_mold ? xb + 12 : xb + 12 + nc;
  double Ra[9], ta[3], Rb[9], tb[3];
  if (J) {
    wg__jseam_jac(b->c, b->index, b->same_mold, xb, r, J);
  } else {
    wg__jplace_cached(b->c, b->c->seam_f[2 * b->index], xb, ca, Ra, ta,
                      NULL);
    wg__jplace_cached(b->c, b->c->seam_f[2 * b->index + 1], xb + 6, cb, Rb,
                      tb, NULL);
    wg__seam_resid_at(b->c, b->index, Ra, ta, Rb, tb, ca, cb, r);
  }
  return 0;
}

/* Worst |J - J_fd| / max(1, |J|) of the analytic block Jacobians against
 * central differences with steps 1e-6 max(1, |x|) (the check of
 * options.check_jacobian; scratch on the stack: blocks are small). */
WG__PRIV double wg__jac_check(const wg__pctx *c, const wg_lm_block *blocks,
                             int nb, const double *x) {
  enum { MV = 12 + 2 * WG_MOLD_MAX_COEFFS };
  double xb[MV], worst = 0;
  int b;
  for (b = 0; b < nb; b++) {
    const wg_lm_block *bl = blocks + b;
    int nv = bl->num_vars, nr = bl->num_residuals, i, j;
    double *Ja, *rp, *rm, *r0;
    size_t need = (size_t)nr * (size_t)(nv + 3);
    double *buf = WG__ALLOC(&c->al, double, need);
    if (!buf) return -1;
    Ja = buf;
    r0 = buf + (size_t)nr * nv;
    rp = r0 + nr;
    rm = rp + nr;
    for (j = 0; j < nv; j++) xb[j] = x[bl->vars[j]];
    bl->eval(xb, r0, Ja, bl->user);
    for (j = 0; j < nv; j++) {
      double s = xb[j], h = 1e-6 * (fabs(s) > 1 ? fabs(s) : 1);
      xb[j] = s + h;
      bl->eval(xb, rp, NULL, bl->user);
      xb[j] = s - h;
      bl->eval(xb, rm, NULL, bl->user);
      xb[j] = s;
      for (i = 0; i < nr; i++) {
        double fd = (rp[i] - rm[i]) / (2 * h), a = Ja[i * nv + j];
        double e = fabs(a - fd) / (fabs(a) > 1 ? fabs(a) : 1);
        if (e > worst) worst = e;
      }
    }
    wg__free(&c->al, buf);
  }
  return worst;
}

/* The joint fit's plateau test, on the LM's progress (chained before the
 * caller's callback): the run stops, as a cost test, when the cost fell
 * by less than WG__JOINT_PLATEAU_TOL relative over the last
 * WG__JOINT_PLATEAU_WINDOW iterations. The LM's own cost test looks at one
 * step (1e-12); the joint fit's valley of slides (panels finding their
 * curvature on a shared cubic mold) keeps yielding a few parts in 10^4
 * per iteration for hundreds of iterations, measured in docs/panel.md. */
#define WG__JOINT_PLATEAU_WINDOW 10
#define WG__JOINT_PLATEAU_TOL 3e-3
typedef struct wg__jprog {
  wg_lm_progress_fn fn; /* the caller's, or NULL */
  void *user;
  double cost[WG__JOINT_PLATEAU_WINDOW];
  int count, plateau;
} wg__jprog;

WG__PRIV int wg__joint_progress(const wg_lm_iteration *it, void *user) {
  wg__jprog *g = (wg__jprog *)user;
  double *old = g->cost + g->count % WG__JOINT_PLATEAU_WINDOW;
  if (g->fn && g->fn(it, g->user)) return 1;
  if (g->count >= WG__JOINT_PLATEAU_WINDOW &&
      *old - it->cost <= WG__JOINT_PLATEAU_TOL * *old)
    g->plateau = 1;
  *old = it->cost;
  g->count++;
  return g->plateau;
}

/* One solve over all coefficients and motions from the current state;
 * the state is updated (motions re-based) on success. */
WG__PRIV wg_status wg__joint(wg__pctx *c, int max_it, int *iters,
                            wg_lm_stop *stop, double *jac_error,
                            wg_error *err) {
  int n = c->n, nc = c->nc, nm = c->nmolds, p, j, s, nv = 0, nvi = 0;
  int *pvar = NULL, *mvar = NULL, *cnt = NULL, *vars = NULL;
  double *x = NULL;
  wg_lm_block *blocks = NULL;
  wg__jblk *ub = NULL;
  wg_lm_problem prob;
  wg_lm_options lo;
  wg_lm_report rep;
  wg__jprog prog;
  wg_status st = WG_OK;
  size_t nvars_total;
  pvar = WG__ALLOC(&c->al, int, n);
  mvar = WG__ALLOC(&c->al, int, nm);
  cnt = WG__CALLOC(&c->al, int, nm);
  nvars_total = (size_t)n * (6 + (size_t)nc) +
                (size_t)c->nseam * (12 + 2 * (size_t)nc);
  vars = WG__ALLOC(&c->al, int, nvars_total);
  x = WG__ALLOC(&c->al, double, (size_t)n * 6 + (size_t)nm * nc);
  blocks = WG__ALLOC(&c->al, wg_lm_block, (size_t)n + (size_t)c->nseam);
  ub = WG__ALLOC(&c->al, wg__jblk, (size_t)n + (size_t)c->nseam);
  c->jc = WG__ALLOC(&c->al, double, 14 * (size_t)n);
  c->jcache = WG__CALLOC(&c->al, double, WG__JCACHE * (size_t)n);
  if (!pvar || !mvar || !cnt || !vars || !x || !blocks || !ub || !c->jc ||
      !c->jcache) {
    st = wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "panel: out of memory");
    goto done;
  }
  /* variable order for the fill of the factor: a mold used by one panel
     sits next to that panel, shared molds come last */
  for (p = 0; p < n; p++) cnt[c->lab[p]]++;
  for (j = 0; j < nm; j++) mvar[j] = -1;
  for (p = 0; p < n; p++) {
    pvar[p] = nv;
    nv += 6;
    if (cnt[c->lab[p]] == 1) {
      mvar[c->lab[p]] = nv;
      nv += nc;
    }
  }
  for (j = 0; j < nm; j++)
    if (mvar[j] < 0) {
      mvar[j] = nv;
      nv += nc;
    }
  for (p = 0; p < n; p++)
    for (j = 0; j < 6; j++) x[pvar[p] + j] = 0;
  for (j = 0; j < nm; j++)
    memcpy(x + mvar[j], c->coef + (size_t)nc * j, sizeof(double) * (size_t)nc);
  for (p = 0; p < n; p++) {
    int *v = vars + nvi;
    for (j = 0; j < 6; j++) v[j] = pvar[p] + j;
    for (j = 0; j < nc; j++) v[6 + j] = mvar[c->lab[p]] + j;
    ub[p].c = c;
    ub[p].index = p;
    ub[p].same_mold = 0;
    blocks[p].num_residuals = c->ref_off[p + 1] - c->ref_off[p] + 6;
    blocks[p].num_vars = 6 + nc;
    blocks[p].vars = v;
    blocks[p].eval = wg__jref_eval;
    blocks[p].user = &ub[p];
    blocks[p].has_jacobian = 1;
    nvi += 6 + nc;
  }
  for (s = 0; s < c->nseam; s++) {
    int pa = c->seam_f[2 * s], pb = c->seam_f[2 * s + 1], *v = vars + nvi;
    int same = c->lab[pa] == c->lab[pb], k = 12;
    wg_lm_block *bl = blocks + n + s;
    for (j = 0; j < 6; j++) {
      v[j] = pvar[pa] + j;
      v[6 + j] = pvar[pb] + j;
    }
    for (j = 0; j < nc; j++) v[k++] = mvar[c->lab[pa]] + j;
    if (!same)
      for (j = 0; j < nc; j++) v[k++] = mvar[c->lab[pb]] + j;
    ub[n + s].c = c;
    ub[n + s].index = s;
    ub[n + s].same_mold = same;
    bl->num_residuals = 5;
    bl->num_vars = k;
    bl->vars = v;
    bl->eval = wg__jseam_eval;
    bl->user = &ub[n + s];
    bl->has_jacobian = 1;
    nvi += k;
  }
  /* every motion stays free, also of a panel alone on its mold, where
     spin and slide are only nearly a gauge (the weak prior settles it):
     fixing them costs a paraboloid panel real freedom */
  memset(&prob, 0, sizeof prob);
  prob.num_vars = nv;
  prob.num_blocks = n + c->nseam;
  prob.blocks = blocks;
  memset(&lo, 0, sizeof lo);
  lo.max_iterations = max_it;
  lo.allocator = c->al;
  memset(&prog, 0, sizeof prog);
  prog.fn = c->progress;
  prog.user = c->progress_user;
  lo.progress = wg__joint_progress;
  lo.progress_user = &prog;
  memset(&rep, 0, sizeof rep);
  wg__jcontact(c);
  if (jac_error) *jac_error = wg__jac_check(c, blocks, n + c->nseam, x);
  st = wg_lm_solve(&prob, x, &lo, &rep, err);
  if (st == WG_OK) {
    for (p = 0; p < n; p++) {
      double R[9], t[3];
      wg__jplace(c, p, x + pvar[p], x + mvar[c->lab[p]], R, t, NULL);
      memcpy(c->R0 + 9 * (size_t)p, R, sizeof R);
      memcpy(c->t0 + 3 * (size_t)p, t, sizeof t);
    }
    for (j = 0; j < nm; j++)
      memcpy(c->coef + (size_t)nc * j, x + mvar[j],
             sizeof(double) * (size_t)nc);
    *iters = rep.iterations;
    if (rep.stop == WG_LM_STOP_CALLBACK && prog.plateau)
      rep.stop = WG_LM_STOP_COST;
    if (stop) *stop = rep.stop;
  }
done:
  wg__free(&c->al, pvar);
  wg__free(&c->al, mvar);
  wg__free(&c->al, cnt);
  wg__free(&c->al, vars);
  wg__free(&c->al, x);
  wg__free(&c->al, blocks);
  wg__free(&c->al, ub);
  wg__free(&c->al, c->jc);
  wg__free(&c->al, c->jcache);
  c->jc = NULL;
  c->jcache = NULL;
  return st;
}

/* ---- options, result, the solve -------------------------------------------- */
typedef struct wg__panel_opts {
  int molds, max_it, base_it, refit, skip_baseline, gauss, g;
  wg_mold_shape shape;
  double tol_ref, tol_gap, tol_kink, spacing;
  wg_allocator al;
} wg__panel_opts;

WG__PRIV wg_status wg__panel_resolve(const wg_panel_options *o,
                                    const wg_mesh *m, wg__panel_opts *r,
                                    wg_error *err) {
  int n = m->num_faces, i;
  memset(r, 0, sizeof *r);
  if (!wg__resolve_allocator(&o->allocator, &r->al))
    return wg__fail_allocator(err, NULL, "panel");
  if (o->molds < 0 || o->molds > n)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "molds = %d outside [1, %d] (0 = ceil(sqrt(N)))",
                    o->molds, n);
  if ((int)o->shape < 0 || (int)o->shape > (int)WG_MOLD_CUBIC)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "unknown mold shape %d", (int)o->shape);
  if ((int)o->feature < 0 || (int)o->feature > (int)WG_FEATURE_GAUSS)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "unknown feature %d", (int)o->feature);
  if ((int)o->cluster_method < 0 ||
      (int)o->cluster_method > (int)WG_CLUSTER_CURVE)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "unknown cluster method %d", (int)o->cluster_method);
  if (!(o->tol_ref >= 0) || !(o->tol_gap >= 0) || !(o->tol_kink >= 0) ||
      !(o->seam_spacing >= 0) || !wg__isfinite(o->tol_ref) ||
      !wg__isfinite(o->tol_gap) || !wg__isfinite(o->tol_kink) ||
      !wg__isfinite(o->seam_spacing))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "tolerances and spacing must be finite and >= 0");
  if (o->ref_grid < 0 || o->ref_grid == 1 || o->ref_grid > 64)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "ref_grid %d outside [2, 64] (0 = 5)", o->ref_grid);
  if (o->max_iterations < -1 || o->refit_rounds < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "max_iterations < -1 or refit_rounds < 0");
  if ((o->face_k1 == NULL) != (o->face_k2 == NULL))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "give both face_k1 and face_k2 or neither");
  r->molds = o->molds;
  if (o->labels) {
    int mx = -1;
    for (i = 0; i < n; i++) {
      if (o->labels[i] < 0 || (o->molds && o->labels[i] >= o->molds))
        return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, i,
                        "label %d of panel %d out of range", o->labels[i], i);
      if (o->labels[i] > mx) mx = o->labels[i];
    }
    if (!o->molds) r->molds = mx + 1;
  } else if (!r->molds) {
    r->molds = (int)ceil(sqrt((double)n) - 1e-9);
  }
  if (o->face_k1)
    for (i = 0; i < n; i++)
      if (!wg__isfinite(o->face_k1[i]) || !wg__isfinite(o->face_k2[i]))
        return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, i,
                        "curvature of face %d is not finite", i);
  r->shape = o->shape == WG_MOLD_PARABOLOID ? WG_MOLD_PARABOLOID : WG_MOLD_CUBIC;
  r->gauss = o->feature == WG_FEATURE_GAUSS;
  r->g = o->ref_grid ? o->ref_grid : 5;
  /* caps measured on the demo surface (docs/panel.md): the shared molds
     stop on the joint fit's plateau test after about 65 iterations, one
     mold per panel is settled after 10-20 */
  r->max_it = o->max_iterations == 0 ? WG_PANEL_JOINT_ITERATIONS
                                     : o->max_iterations;
  r->base_it = o->max_iterations == 0 ? WG_PANEL_BASELINE_ITERATIONS
                                      : o->max_iterations;
  r->refit = o->refit_rounds ? o->refit_rounds : 3;
  r->skip_baseline = o->skip_baseline;
  r->tol_ref = o->tol_ref;
  r->tol_gap = o->tol_gap;
  r->tol_kink = o->tol_kink ? o->tol_kink : 2e-3;
  r->spacing = o->seam_spacing;
  return WG_OK;
}

WGDEF void wg_panel_result_free(wg_panel_result *r) {
  wg_allocator a;
  if (!r) return;
  a = r->allocator;
  wg__free(&a, r->labels);
  wg__free(&a, r->coeffs);
  wg__free(&a, r->rotation);
  wg__free(&a, r->translation);
  wg__free(&a, r->features);
  wg__free(&a, r->seam_faces);
  wg__free(&a, r->seam_points);
  wg__free(&a, r->seam_gap);
  wg__free(&a, r->seam_kink);
  wg__free(&a, r->face_offsets);
  wg__free(&a, r->corners);
  wg__free(&a, r->baseline_coeffs);
  wg__free(&a, r->baseline_rotation);
  wg__free(&a, r->baseline_translation);
  wg__free(&a, r);
}

/* The point (u, v) of a panel's footprint lifted onto a placed mold:
 * into the mold frame (R, t), the mold's height, back to the world. */
WG__PRIV void wg__panel_point_on(const wg_panel_result *r, int panel,
                                 const double *coeffs, const double *R,
                                 const double *t, double u, double v,
                                 double out[3]) {
  wg_mesh fake;
  double X[3], q[3];
  memset(&fake, 0, sizeof fake);
  fake.face_offsets = r->face_offsets;
  wg__footprint_point(&fake, r->corners, panel, u, v, X);
  wg__to_local(R, t, X, q);
  q[2] = wg__mold_val(r->num_coeffs, coeffs, q[0], q[1], NULL, NULL);
  wg__to_world(R, t, q, out);
}

WGDEF void wg_panel_point(const wg_panel_result *r, int panel, double u,
                          double v, double out[3]) {
  if (!r || panel < 0 || panel >= r->num_panels) {
    out[0] = out[1] = out[2] = 0;
    return;
  }
  wg__panel_point_on(r, panel,
                     r->coeffs + (size_t)r->num_coeffs * r->labels[panel],
                     r->rotation + 9 * (size_t)panel,
                     r->translation + 3 * (size_t)panel, u, v, out);
}

WGDEF void wg_panel_point_baseline(const wg_panel_result *r, int panel,
                                   double u, double v, double out[3]) {
  if (!r || !r->have_baseline || !r->baseline_coeffs || panel < 0 ||
      panel >= r->num_panels) {
    out[0] = out[1] = out[2] = 0;
    return;
  }
  wg__panel_point_on(r, panel,
                     r->baseline_coeffs + (size_t)r->num_coeffs * panel,
                     r->baseline_rotation + 9 * (size_t)panel,
                     r->baseline_translation + 3 * (size_t)panel, u, v, out);
}

WG__PRIV void wg__pctx_free(wg__pctx *c) {
  wg__free(&c->al, c->frame);
  wg__free(&c->al, c->hfit);
  wg__free(&c->al, c->fscale);
  wg__free(&c->al, c->ref_off);
  wg__free(&c->al, c->ref);
  wg__free(&c->al, c->seam_f);
  wg__free(&c->al, c->seam_p);
  wg__free(&c->al, c->R0);
  wg__free(&c->al, c->t0);
  wg__free(&c->al, c->coef);
  wg__free(&c->al, c->lab);
  wg__free(&c->al, c->alone_coef);
  wg__free(&c->al, c->alone_R);
  wg__free(&c->al, c->alone_t);
  wg__free(&c->al, c->ws);
}

/* Mean edge length h of a mesh (each edge once); 1 when there is none. */
WG__PRIV double wg__panel_mean_edge(const wg_mesh *m) {
  double hsum = 0;
  long ne = 0;
  int i;
  for (i = 0; i < m->num_halfedges; i++) {
    double e[3];
    int t = m->he_twin[i];
    if (t >= 0 && t < i) continue;
    wg__sub3(e, m->positions + 3 * (size_t)m->face_vertices[m->he_next[i]],
             m->positions + 3 * (size_t)m->face_vertices[i]);
    hsum += wg__norm3(e);
    ne++;
  }
  return ne && hsum > 0 ? hsum / ne : 1;
}

WG__PRIV wg_status wg__panel_solve_unit(const wg_mesh *m,
                                        const wg_panel_options *options,
                                        wg_panel_result **out, wg_error *err);

/* A report measured on the mesh scaled by 1/s, in the mesh's units. */
WG__PRIV void wg__seam_report_scale(wg_seam_report *r, double s) {
  r->gap_median *= s;
  r->gap_max *= s;
  r->gap_mean *= s;
  r->ref_rms *= s;
  r->ref_max *= s;
  r->gap_bin_width *= s;
}

/* A result solved on the mesh scaled by 1/s, back in the mesh's units:
 * lengths times s, curvature coefficients (1/length) over s, cubic ones
 * (1/length^2) over s^2, features by their dimension. */
WG__PRIV void wg__panel_result_scale(wg_panel_result *r, double s) {
  double fs = r->feature_dim == 1 ? 1.0 / (s * s) : 1.0 / s;
  size_t k, nc = (size_t)r->num_coeffs, n = (size_t)r->num_panels;
  for (k = 0; k < (size_t)r->num_molds * nc; k++)
    r->coeffs[k] /= (k % nc) < 3 ? s : s * s;
  for (k = 0; k < 3 * n; k++) r->translation[k] *= s;
  for (k = 0; r->baseline_coeffs && k < n * nc; k++)
    r->baseline_coeffs[k] /= (k % nc) < 3 ? s : s * s;
  for (k = 0; r->baseline_translation && k < 3 * n; k++)
    r->baseline_translation[k] *= s;
  for (k = 0; k < n * (size_t)r->feature_dim; k++) r->features[k] *= fs;
  r->cluster_spread_rms *= fs;
  r->cluster_spread_max *= fs;
  for (k = 0; k < (size_t)r->num_seam_samples; k++) r->seam_gap[k] *= s;
  for (k = 0; k < 3 * (size_t)r->num_seam_samples; k++)
    r->seam_points[k] *= s;
  for (k = 0; k < 3 * (size_t)r->face_offsets[n]; k++) r->corners[k] *= s;
  wg__seam_report_scale(&r->report, s);
  wg__seam_report_scale(&r->initial, s);
  wg__seam_report_scale(&r->baseline, s);
  r->tol_ref *= s;
  r->tol_gap *= s;
  r->seam_spacing *= s;
}

/* The solve runs on the mesh scaled by 1/s, s its mean edge length, so
 * that every constant inside (finite-difference steps, ridges, the LM's
 * damping of lengths against curvatures) sees the same numbers in any
 * unit: a roof in millimetres gets the clusters, the fits and the
 * iteration counts it gets in metres (issue: results used to depend on the
 * unit, a largest kink of 15.6 deg at 0.001 against 0.52). s is the mean
 * edge itself, not the power of two nearest it: a power of two scales
 * without rounding but leaves a factor in [0.7, 1.4] between units, and
 * the fits' path is not invariant under it (the 30-panel Enneper patch of
 * test_units took 60 / 59 / 56 joint iterations at 1e-3 / 0.37 / 1e3);
 * with the mean edge the scaled meshes differ by rounding only. */
/* The features in the caller's unit, exactly: k1, k2 per face (or their
 * product), not the scaled solve's values scaled back with rounding. */
WG__PRIV void wg__panel_features_restore(wg_panel_result *r, const double *k1,
                                         const double *k2) {
  int p;
  for (p = 0; p < r->num_panels; p++) {
    if (r->feature_dim == 1) {
      r->features[p] = k1[p] * k2[p];
    } else {
      r->features[2 * p] = k1[p];
      r->features[2 * p + 1] = k2[p];
    }
  }
}

/* The clusters' spread from the restored features (in the caller's unit,
 * where equal features give a spread of exactly 0). 0 when out of memory. */
WG__PRIV int wg__panel_spread_restore(wg_panel_result *r,
                                      const wg_allocator *al) {
  int k = r->num_molds, dim = r->feature_dim;
  double *cen = WG__ALLOC(al, double, 2 * (size_t)k * (size_t)dim);
  int *sz = WG__ALLOC(al, int, k);
  if (cen && sz) {
    wg__cluster_means(r->features, r->num_panels, dim, k, r->labels, cen, sz,
                      cen + (size_t)k * dim);
    r->cluster_spread_rms =
        sqrt(wg__cluster_sse(r->features, r->num_panels, dim, cen, r->labels,
                             &r->cluster_spread_max) / r->num_panels);
  }
  wg__free(al, cen);
  wg__free(al, sz);
  return cen && sz;
}

WGDEF wg_status wg_panel_solve(const wg_mesh *m,
                               const wg_panel_options *options,
                               wg_panel_result **out, wg_error *err) {
  wg_panel_options o;
  wg_allocator al;
  wg_mesh ms;
  wg_curvature *cv = NULL;
  const double *k1u, *k2u;
  double s, *buf = NULL;
  size_t nv3, nf, i;
  wg_status st;
  if (!m || !out || m->num_faces <= 0 || !m->positions)
    return wg__panel_solve_unit(m, options, out, err);
  s = wg__panel_mean_edge(m);
  s = wg__isfinite(s) && s > 0 ? s : 1.0;
  if (s == 1.0) return wg__panel_solve_unit(m, options, out, err);
  if (options)
    o = *options;
  else
    memset(&o, 0, sizeof o);
  if (!wg__resolve_allocator(&o.allocator, &al) || !o.face_k1 != !o.face_k2)
    return wg__panel_solve_unit(m, options, out, err); /* reports it */
  *out = NULL;
  k1u = o.face_k1 && o.face_k2 ? o.face_k1 : NULL;
  k2u = k1u ? o.face_k2 : NULL;
  if (!k1u) {
    /* the features from the caller's mesh, as wg_curvature_faces gives
       them to the caller (the scaled mesh's would differ by rounding);
       when it cannot estimate the mesh, the solve falls back itself */
    wg_curvature_options cvo;
    memset(&cvo, 0, sizeof cvo);
    cvo.allocator = al;
    st = wg_curvature_faces(m, &cvo, &cv, NULL);
    if (st == WG_ERR_NOMEM)
      return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "panel: out of memory");
    if (st == WG_OK) {
      k1u = cv->mean_k1;
      k2u = cv->mean_k2;
    }
  }
  nv3 = 3 * (size_t)m->num_vertices;
  nf = k1u ? (size_t)m->num_faces : 0;
  buf = WG__ALLOC(&al, double, nv3 + 2 * nf);
  if (!buf) {
    wg_curvature_free(cv);
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "panel: out of memory");
  }
  ms = *m;
  ms.positions = buf;
  for (i = 0; i < nv3; i++) buf[i] = m->positions[i] / s;
  if (nf) {
    double *k1 = buf + nv3, *k2 = k1 + nf;
    for (i = 0; i < nf; i++) {
      k1[i] = k1u[i] * s;
      k2[i] = k2u[i] * s;
    }
    o.face_k1 = k1;
    o.face_k2 = k2;
  }
  o.tol_ref /= s;
  o.tol_gap /= s;
  o.seam_spacing /= s;
  st = wg__panel_solve_unit(&ms, &o, out, err);
  if (st == WG_OK) {
    wg__panel_result_scale(*out, s);
    if (nf) {
      wg__panel_features_restore(*out, k1u, k2u);
      if (!wg__panel_spread_restore(*out, &al)) {
        wg_panel_result_free(*out);
        *out = NULL;
        st = wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "panel: out of memory");
      }
    }
  }
  wg_curvature_free(cv);
  wg__free(&al, buf);
  return st;
}

WG__PRIV wg_status wg__panel_solve_unit(const wg_mesh *m,
                                        const wg_panel_options *options,
                                        wg_panel_result **out, wg_error *err) {
  wg_panel_options zero;
  wg__panel_opts o;
  wg__pctx c;
  wg_panel_result *res = NULL;
  wg_clustering *cl = NULL;
  int *vf_off = NULL, *vf = NULL, *stamp = NULL, *cnt = NULL;
  double *tmp = NULL, *gtmp = NULL, *ktmp = NULL;
  int n, i, p, nv, ncorner, dim, iters = 0, nint, maxmc;
  double t_start, t_mark, L;
  wg_status st = WG_OK;

  wg__clear_error(err);
  memset(&c, 0, sizeof c);
  if (out) *out = NULL;
  if (!m || !out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_panel_solve: NULL mesh or out");
  if (m->num_faces <= 0)
    return wg__fail(err, WG_ERR_EMPTY, NULL, 0, -1, "mesh has no faces");
  if (!options) {
    memset(&zero, 0, sizeof zero);
    options = &zero;
  }
  st = wg__panel_resolve(options, m, &o, err);
  if (st != WG_OK) return st;
  t_start = wg__seconds();
  n = m->num_faces;
  nv = m->num_vertices;
  ncorner = m->face_offsets[n];
  c.m = m;
  c.al = o.al;
  c.n = n;
  c.nc = wg__mold_ncoeffs(o.shape);
  c.nmolds = o.molds;
  c.h = wg__panel_mean_edge(m);
  c.tol_ref = o.tol_ref > 0 ? o.tol_ref : 1e-3 * c.h;
  c.tol_gap = o.tol_gap > 0 ? o.tol_gap : 1e-3 * c.h;
  c.tol_kink = o.tol_kink;
  c.w_prior = 0.1;
  maxmc = (n > c.nmolds ? n : c.nmolds) * c.nc;

  res = WG__CALLOC(&c.al, wg_panel_result, 1);
  c.frame = WG__ALLOC(&c.al, double, (size_t)n * 12);
  c.hfit = WG__ALLOC(&c.al, double, (size_t)n * WG__REF_NB);
  c.fscale = WG__ALLOC(&c.al, double, n);
  c.ref_off = WG__ALLOC(&c.al, int, (size_t)n + 1);
  vf_off = WG__CALLOC(&c.al, int, (size_t)nv + 1);
  vf = WG__ALLOC(&c.al, int, ncorner);
  stamp = WG__ALLOC(&c.al, int, nv);
  c.R0 = WG__ALLOC(&c.al, double, (size_t)n * 9);
  c.t0 = WG__ALLOC(&c.al, double, (size_t)n * 3);
  c.coef = WG__ALLOC(&c.al, double, maxmc);
  c.lab = WG__ALLOC(&c.al, int, n);
  c.alone_coef = WG__ALLOC(&c.al, double, (size_t)n * c.nc);
  c.alone_R = WG__ALLOC(&c.al, double, (size_t)n * 9);
  c.alone_t = WG__ALLOC(&c.al, double, (size_t)n * 3);
  cnt = WG__ALLOC(&c.al, int, maxmc);
  if (res) res->allocator = c.al;
  if (!res || !c.frame || !c.hfit || !c.fscale || !c.ref_off || !vf_off ||
      !vf || !stamp || !c.R0 || !c.t0 || !c.coef || !c.lab ||
      !c.alone_coef || !c.alone_R || !c.alone_t || !cnt)
    goto nomem;
  /* vertex -> faces */
  for (i = 0; i < ncorner; i++) vf_off[m->face_vertices[i] + 1]++;
  for (i = 0; i < nv; i++) vf_off[i + 1] += vf_off[i];
  for (i = 0; i < nv; i++) stamp[i] = vf_off[i];
  for (p = 0; p < n; p++)
    for (i = m->face_offsets[p]; i < m->face_offsets[p + 1]; i++)
      vf[stamp[m->face_vertices[i]]++] = p;
  for (i = 0; i < nv; i++) stamp[i] = -1;
  wg__face_frames(&c);
  wg__face_fits(&c, vf_off, vf, stamp);
  c.ref_off[0] = 0;
  c.ns_max = 0;
  for (p = 0; p < n; p++) {
    int k = wg__ref_count(m, p, o.g);
    if (k > c.ns_max) c.ns_max = k;
    c.ref_off[p + 1] = c.ref_off[p] + k;
  }
  res->face_offsets = WG__ALLOC(&c.al, int, (size_t)n + 1);
  res->corners = WG__ALLOC(&c.al, double, 3 * (size_t)ncorner);
  c.ref = WG__ALLOC(&c.al, double, 3 * (size_t)c.ref_off[n]);
  c.ws = WG__ALLOC(&c.al, double,
                   (size_t)(c.ns_max + 6) * (4 + 6 + WG_MOLD_MAX_COEFFS));
  if (!res->face_offsets || !res->corners || !c.ref || !c.ws) goto nomem;
  memcpy(res->face_offsets, m->face_offsets, sizeof(int) * ((size_t)n + 1));
  for (i = 0; i < ncorner; i++)
    memcpy(res->corners + 3 * (size_t)i,
           m->positions + 3 * (size_t)m->face_vertices[i], sizeof(double) * 3);
  wg__ref_samples(&c, res->corners, o.g);

  /* seam samples */
  L = wg__seam_length(m, &nint);
  res->seam_spacing = o.spacing > 0 ? o.spacing : (L > 0 ? L / (10.0 * n) : 1);
  c.nseam = nint ? wg__seam_samples(&c, res->seam_spacing, 1) : 0;
  c.seam_f = WG__ALLOC(&c.al, int, 2 * (size_t)c.nseam);
  c.seam_p = WG__ALLOC(&c.al, double, 3 * (size_t)c.nseam);
  tmp = WG__ALLOC(&c.al, double, c.nseam);
  gtmp = WG__ALLOC(&c.al, double, c.nseam);
  ktmp = WG__ALLOC(&c.al, double, c.nseam);
  if (!c.seam_f || !c.seam_p || !tmp || !gtmp || !ktmp) goto nomem;
  if (c.nseam) wg__seam_samples(&c, res->seam_spacing, 0);
  res->seconds_setup = wg__seconds() - t_start;

  /* every panel alone */
  t_mark = wg__seconds();
  wg__fit_alone(&c);
  memcpy(c.alone_R, c.R0, sizeof(double) * 9 * (size_t)n);
  memcpy(c.alone_t, c.t0, sizeof(double) * 3 * (size_t)n);

  /* features and clusters */
  dim = o.gauss ? 1 : 2;
  res->feature_dim = dim;
  res->features = WG__ALLOC(&c.al, double, (size_t)n * dim);
  if (!res->features) goto nomem;
  if (options->face_k1) {
    for (p = 0; p < n; p++) {
      if (o.gauss) {
        res->features[p] = options->face_k1[p] * options->face_k2[p];
      } else {
        res->features[2 * p] = options->face_k1[p];
        res->features[2 * p + 1] = options->face_k2[p];
      }
    }
  } else {
    /* the curvature section's per-face means of k1 and k2 (its fits are
       better on the boundary than the panels' own local fits, which stay
       the fallback when it cannot estimate a mesh) */
    wg_curvature_options cvo;
    wg_curvature *cv = NULL;
    memset(&cvo, 0, sizeof cvo);
    cvo.allocator = c.al;
    st = wg_curvature_faces(m, &cvo, &cv, NULL);
    if (st == WG_ERR_NOMEM) goto nomem;
    if (st == WG_OK) {
      for (p = 0; p < n; p++) {
        if (o.gauss) {
          res->features[p] = cv->mean_k1[p] * cv->mean_k2[p];
        } else {
          res->features[2 * p] = cv->mean_k1[p];
          res->features[2 * p + 1] = cv->mean_k2[p];
        }
      }
    } else {
      wg__panel_features(&c, o.gauss, res->features);
    }
    wg_curvature_free(cv);
    st = WG_OK;
  }
  res->cluster_method = options->cluster_method;
  if (options->labels) {
    double *cen = WG__CALLOC(&c.al, double, (size_t)c.nmolds * dim);
    double *sums = WG__ALLOC(&c.al, double, (size_t)c.nmolds * dim);
    int *sz = WG__ALLOC(&c.al, int, c.nmolds);
    if (!cen || !sums || !sz) {
      wg__free(&c.al, cen);
      wg__free(&c.al, sums);
      wg__free(&c.al, sz);
      goto nomem;
    }
    memcpy(c.lab, options->labels, sizeof(int) * (size_t)n);
    wg__cluster_means(res->features, n, dim, c.nmolds, c.lab, cen, sz, sums);
    res->cluster_spread_rms =
        sqrt(wg__cluster_sse(res->features, n, dim, cen, c.lab,
                             &res->cluster_spread_max) / n);
    wg__free(&c.al, cen);
    wg__free(&c.al, sums);
    wg__free(&c.al, sz);
  } else {
    wg_cluster_options co;
    memset(&co, 0, sizeof co);
    co.k = c.nmolds;
    co.method = options->cluster_method;
    co.seed = options->seed;
    co.allocator = c.al;
    st = wg_cluster(res->features, n, dim, &co, &cl, err);
    if (st != WG_OK) goto fail;
    memcpy(c.lab, cl->labels, sizeof(int) * (size_t)n);
    res->cluster_spread_rms = cl->spread_rms;
    res->cluster_spread_max = cl->spread_max;
    res->cluster_method = cl->method;
    wg_clustering_free(cl);
    cl = NULL;
  }
  res->seconds_cluster = wg__seconds() - t_mark;

  /* one shared mold per cluster, then the joint fit */
  t_mark = wg__seconds();
  wg__fit_clusters(&c, o.refit, cnt);
  wg__report(&c, &res->initial, gtmp, ktmp, tmp);
  res->seconds_initial = wg__seconds() - t_mark;
  t_mark = wg__seconds();
  res->lm_status = WG_OK;
  if (o.max_it > 0) {
    c.progress = options->progress;
    c.progress_user = options->progress_user;
    st = wg__joint(&c, o.max_it, &iters, &res->lm_stop,
                   options->check_jacobian ? &res->jacobian_error : NULL, err);
    c.progress = NULL;
    if (st == WG_ERR_NOMEM) goto fail;
    res->lm_status = st;
    st = WG_OK;
    wg__clear_error(err);
  }
  res->lm_iterations = iters;
  wg__report(&c, &res->report, gtmp, ktmp, tmp);
  res->seconds_joint = wg__seconds() - t_mark;

  res->num_panels = n;
  res->num_molds = c.nmolds;
  res->num_coeffs = c.nc;
  res->shape = o.shape;
  res->tol_ref = c.tol_ref;
  res->tol_gap = c.tol_gap;
  res->tol_kink = c.tol_kink;
  res->num_seam_samples = c.nseam;
  res->labels = WG__ALLOC(&c.al, int, n);
  res->coeffs = WG__ALLOC(&c.al, double, (size_t)c.nmolds * c.nc);
  res->rotation = WG__ALLOC(&c.al, double, 9 * (size_t)n);
  res->translation = WG__ALLOC(&c.al, double, 3 * (size_t)n);
  res->seam_faces = WG__ALLOC(&c.al, int, 2 * (size_t)c.nseam);
  res->seam_points = WG__ALLOC(&c.al, double, 3 * (size_t)c.nseam);
  res->seam_gap = WG__ALLOC(&c.al, double, c.nseam);
  res->seam_kink = WG__ALLOC(&c.al, double, c.nseam);
  if (!res->labels || !res->coeffs || !res->rotation || !res->translation ||
      !res->seam_faces || !res->seam_points || !res->seam_gap ||
      !res->seam_kink)
    goto nomem;
  memcpy(res->labels, c.lab, sizeof(int) * (size_t)n);
  memcpy(res->coeffs, c.coef, sizeof(double) * (size_t)c.nmolds * c.nc);
  memcpy(res->rotation, c.R0, sizeof(double) * 9 * (size_t)n);
  memcpy(res->translation, c.t0, sizeof(double) * 3 * (size_t)n);
  memcpy(res->seam_faces, c.seam_f, sizeof(int) * 2 * (size_t)c.nseam);
  memcpy(res->seam_points, c.seam_p, sizeof(double) * 3 * (size_t)c.nseam);
  memcpy(res->seam_gap, gtmp, sizeof(double) * (size_t)c.nseam);
  memcpy(res->seam_kink, ktmp, sizeof(double) * (size_t)c.nseam);

  /* baseline: one mold per panel, each panel's own fit, same joint fit */
  if (!o.skip_baseline) {
    t_mark = wg__seconds();
    c.nmolds = n;
    for (p = 0; p < n; p++) c.lab[p] = p;
    memcpy(c.coef, c.alone_coef, sizeof(double) * (size_t)n * c.nc);
    memcpy(c.R0, c.alone_R, sizeof(double) * 9 * (size_t)n);
    memcpy(c.t0, c.alone_t, sizeof(double) * 3 * (size_t)n);
    if (o.base_it > 0) {
      st = wg__joint(&c, o.base_it, &iters, NULL, NULL, err);
      if (st == WG_ERR_NOMEM) goto fail;
      st = WG_OK;
      wg__clear_error(err);
    }
    wg__report(&c, &res->baseline, gtmp, ktmp, tmp);
    res->baseline_coeffs = WG__ALLOC(&c.al, double, (size_t)n * c.nc);
    res->baseline_rotation = WG__ALLOC(&c.al, double, 9 * (size_t)n);
    res->baseline_translation = WG__ALLOC(&c.al, double, 3 * (size_t)n);
    if (!res->baseline_coeffs || !res->baseline_rotation ||
        !res->baseline_translation)
      goto nomem;
    memcpy(res->baseline_coeffs, c.coef, sizeof(double) * (size_t)n * c.nc);
    memcpy(res->baseline_rotation, c.R0, sizeof(double) * 9 * (size_t)n);
    memcpy(res->baseline_translation, c.t0, sizeof(double) * 3 * (size_t)n);
    res->have_baseline = 1;
    res->seconds_baseline = wg__seconds() - t_mark;
  }
  goto done;
nomem:
  st = wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "panel: out of memory");
fail:
  wg_clustering_free(cl);
  wg_panel_result_free(res);
  res = NULL;
done:
  wg__pctx_free(&c);
  wg__free(&c.al, vf_off);
  wg__free(&c.al, vf);
  wg__free(&c.al, stamp);
  wg__free(&c.al, cnt);
  wg__free(&c.al, tmp);
  wg__free(&c.al, gtmp);
  wg__free(&c.al, ktmp);
  *out = res;
  return st;
}
/* ---- the fewest molds ------------------------------------------------------- */

/* The p-th percentile (nearest rank, p in (0, 100]) of v[0..n) times
 * scale; 0 for n = 0. tmp holds n doubles. */
WG__PRIV double wg__percentile(const double *v, int n, double p, double scale,
                               double *tmp) {
  int r;
  if (n <= 0) return 0.0;
  memcpy(tmp, v, sizeof(double) * (size_t)n);
  qsort(tmp, (size_t)n, sizeof(double), wg__dcmp);
  r = (int)ceil(p / 100.0 * n) - 1;
  return scale * tmp[r < 0 ? 0 : r >= n ? n - 1 : r];
}

typedef struct wg__msearch {
  const wg_mesh *m;
  const wg_molds_search_options *o;
  wg_molds_search_report *rep;
  const wg_allocator *a;
  double pct;
  int probe_iters;
} wg__msearch;

/* Record (k, gap, kink) in the curve, kept sorted by k; a count seen
 * again takes the new figures. */
WG__PRIV void wg__msearch_record(wg_molds_search_report *rep, int k, double gap,
                                 double kink) {
  int i = 0, j;
  while (i < rep->curve_points && rep->curve_molds[i] < k) i++;
  if (i == rep->curve_points || rep->curve_molds[i] != k) {
    if (rep->curve_points == WG_MOLDS_CURVE_MAX) return;
    for (j = rep->curve_points; j > i; j--) {
      rep->curve_molds[j] = rep->curve_molds[j - 1];
      rep->curve_gap[j] = rep->curve_gap[j - 1];
      rep->curve_kink_deg[j] = rep->curve_kink_deg[j - 1];
    }
    rep->curve_points++;
  }
  rep->curve_molds[i] = k;
  rep->curve_gap[i] = gap;
  rep->curve_kink_deg[i] = kink;
}

/* One fit at k molds: a probe (capped joint fit, no baseline) or the full
 * fit; *meets from its figures at the percentile. The result is kept in
 * *keep when keep is not NULL, else freed. */
WG__PRIV wg_status wg__msearch_fit(wg__msearch *s, int k, int full, int *meets,
                                   wg_panel_result **keep, wg_error *err) {
  wg_panel_options po = s->o->panel;
  wg_panel_result *r = NULL;
  double gap, kink, *tmp;
  wg_status st;
  po.molds = k;
  po.labels = NULL;
  if (!full) {
    po.max_iterations = s->probe_iters;
    po.skip_baseline = 1;
  }
  st = wg_panel_solve(s->m, &po, &r, err);
  if (st != WG_OK) return st;
  tmp = WG__ALLOC(s->a, double, (size_t)r->num_seam_samples + 1);
  if (!tmp) {
    wg_panel_result_free(r);
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "out of memory");
  }
  gap = wg__percentile(r->seam_gap, r->num_seam_samples, s->pct, 1.0, tmp);
  kink = wg__percentile(r->seam_kink, r->num_seam_samples, s->pct,
                        45.0 / atan(1.0), tmp);
  wg__free(s->a, tmp);
  *meets = gap <= s->o->gap_tol && kink <= s->o->kink_tol_deg;
  wg__msearch_record(s->rep, k, gap, kink);
  if (full) {
    s->rep->full_fits++;
    s->rep->gap = gap;
    s->rep->kink_deg = kink;
  } else {
    s->rep->probes++;
  }
  if (keep) *keep = r;
  else wg_panel_result_free(r);
  return WG_OK;
}

/* The bracket: lo the largest count that failed (0: none), hi the
 * smallest that met (0: none up to N). */
WG__PRIV wg_status wg__msearch_bracket(wg__msearch *s, int *lo, int *hi,
                                       wg_error *err) {
  int n = s->m->num_faces, k = (int)ceil(sqrt((double)n)), ok;
  wg_status st;
  if (k > n) k = n;
  *lo = *hi = 0;
  for (;;) { /* double while failing, halve while meeting */
    st = wg__msearch_fit(s, k, 0, &ok, NULL, err);
    if (st != WG_OK) return st;
    if (ok) *hi = k;
    else *lo = k;
    if (ok && *lo == 0 && k > 1) k = k / 2;
    else if (!ok && *hi == 0 && k < n) k = 2 * k < n ? 2 * k : n;
    else break;
  }
  while (*hi && *hi - *lo > 1) { /* bisect */
    k = *lo + (*hi - *lo) / 2;
    st = wg__msearch_fit(s, k, 0, &ok, NULL, err);
    if (st != WG_OK) return st;
    if (ok) *hi = k;
    else *lo = k;
  }
  return WG_OK;
}

WG__PRIV wg_status wg__msearch_check(const wg_mesh *m,
                                     const wg_molds_search_options *o,
                                     wg_panel_result **out,
                                     wg_molds_search_report *rep,
                                     wg_error *err) {
  if (!m || !o || !out || !rep)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "fewest molds: NULL mesh, options, out or report");
  if (!(o->gap_tol > 0.0 && o->gap_tol < 1e300) ||
      !(o->kink_tol_deg > 0.0 && o->kink_tol_deg < 90.0))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "fewest molds: gap tolerance %g (> 0) and kink tolerance "
                    "%g deg (> 0, < 90)", o->gap_tol, o->kink_tol_deg);
  if (!(o->percentile >= 0.0 && o->percentile <= 100.0) || o->probe_iterations < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "fewest molds: percentile %g (0 to 100, 0 = 100), probe "
                    "iterations %d (>= 0)", o->percentile, o->probe_iterations);
  if (m->num_faces < 1)
    return wg__fail(err, WG_ERR_EMPTY, NULL, 0, -1, "fewest molds: no panels");
  return WG_OK;
}

WGDEF wg_status wg_panel_fewest_molds(const wg_mesh *m,
                                      const wg_molds_search_options *o,
                                      wg_panel_result **out,
                                      wg_molds_search_report *report,
                                      wg_error *err) {
  wg__msearch s;
  wg_allocator a;
  int lo, hi, k, ok = 0, tries;
  double t0 = wg__seconds();
  wg_status st = wg__msearch_check(m, o, out, report, err);
  if (st != WG_OK) return st;
  if (!wg__resolve_allocator(&o->panel.allocator, &a))
    return wg__fail_allocator(err, NULL, "fewest molds");
  *out = NULL;
  memset(report, 0, sizeof *report);
  s.m = m;
  s.o = o;
  s.rep = report;
  s.pct = o->percentile > 0 ? o->percentile : 100.0;
  s.probe_iters = o->probe_iterations ? o->probe_iterations : 30;
  s.a = &a;
  st = wg__msearch_bracket(&s, &lo, &hi, err);
  k = hi ? hi : m->num_faces;
  for (tries = 0; st == WG_OK; tries++) { /* the full fit, one up if it misses */
    wg_panel_result_free(*out);
    *out = NULL;
    st = wg__msearch_fit(&s, k, 1, &ok, out, err);
    if (st != WG_OK || ok || !hi || k == m->num_faces || tries == 3) break;
    k++;
  }
  if (st != WG_OK) {
    wg_panel_result_free(*out);
    *out = NULL;
    return st;
  }
  report->met = ok;
  report->molds = k;
  report->seconds = wg__seconds() - t0;
  return WG_OK;
}

/* ---- bendable panels ---------------------------------------------------------
 * Patches: bicubic tensor-product Bezier X(x, y) = sum_ij B_i(s) B_j(t)
 * P_ij over a box [x0, x0 + wx] x [y0, y0 + wy] of footprint coordinates,
 * s = (x - x0) / wx, t = (y - y0) / wy (Farin 2002, "Curves and surfaces
 * for CAGD", ch. 15). A cubic height field (x, y, m(x, y)) is exactly such
 * a patch, and rigid motions act on the control points, so a mold panel,
 * its rigid placement and its bent placement are all patches. */

#define WG__BP_CP 16
#define WG__BP_NV 48
#define WG__BP_ROWS 4  /* per sample: 3 metric, 1 distance */
#define WG__BP_PROWS 9 /* per panel: the anchor's three moments */
#define WG__BP_SROWS 3 /* per seam sample: 1 gap, 2 kink */
#define WG__BP_NP_MAX 5

/* Cubic Bernstein polynomials and their first and second derivatives. */
WG__PRIV void wg__bez3(double t, double *b, double *d, double *dd) {
  double u = 1 - t;
  b[0] = u * u * u;
  b[1] = 3 * t * u * u;
  b[2] = 3 * t * t * u;
  b[3] = t * t * t;
  d[0] = -3 * u * u;
  d[1] = 3 * u * u - 6 * t * u;
  d[2] = 6 * t * u - 3 * t * t;
  d[3] = 3 * t * t;
  dd[0] = 6 * u;
  dd[1] = 18 * t - 12;
  dd[2] = 6 - 18 * t;
  dd[3] = 6 * t;
}

/* Tensor basis at (x, y): w (value), wx, wy, and the second derivatives
 * wxx, wxy, wyy (each 16, index 4 j + i), in footprint units. */
typedef struct wg__bp_basis {
  double w[WG__BP_CP], wx[WG__BP_CP], wy[WG__BP_CP];
  double wxx[WG__BP_CP], wxy[WG__BP_CP], wyy[WG__BP_CP];
} wg__bp_basis;

WG__PRIV void wg__bp_basis_at(const double *dom, double x, double y,
                             wg__bp_basis *B) {
  double bs[4], ds[4], es[4], bt[4], dt[4], et[4];
  double sx = 1 / dom[2], sy = 1 / dom[3];
  int i, j;
  wg__bez3((x - dom[0]) * sx, bs, ds, es);
  wg__bez3((y - dom[1]) * sy, bt, dt, et);
  for (j = 0; j < 4; j++)
    for (i = 0; i < 4; i++) {
      int k = 4 * j + i;
      B->w[k] = bs[i] * bt[j];
      B->wx[k] = ds[i] * bt[j] * sx;
      B->wy[k] = bs[i] * dt[j] * sy;
      B->wxx[k] = es[i] * bt[j] * sx * sx;
      B->wxy[k] = ds[i] * dt[j] * sx * sy;
      B->wyy[k] = bs[i] * et[j] * sy * sy;
    }
}

/* X and its derivatives from control points P (16 x 3): out[0..17] =
 * X, Xx, Xy, Xxx, Xxy, Xyy. */
WG__PRIV void wg__bp_eval(const double *P, const wg__bp_basis *B,
                         double *out) {
  int k, d;
  for (d = 0; d < 18; d++) out[d] = 0;
  for (k = 0; k < WG__BP_CP; k++)
    for (d = 0; d < 3; d++) {
      double p = P[3 * k + d];
      out[d] += B->w[k] * p;
      out[3 + d] += B->wx[k] * p;
      out[6 + d] += B->wy[k] * p;
      out[9 + d] += B->wxx[k] * p;
      out[12 + d] += B->wxy[k] * p;
      out[15 + d] += B->wyy[k] * p;
    }
}

/* First and second fundamental forms of a patch from its derivatives
 * (do Carmo 1976, Sec. 2-5 and 3-3): I = (E, F, G), II = (L, M, N) with
 * the unit normal n = Xx x Xy / |Xx x Xy|. */
WG__PRIV void wg__bp_forms(const double *o, double *I, double *II,
                          double *n) {
  double nn[3];
  wg__cross3(nn, o + 3, o + 6);
  if (wg__normalize3(nn) == 0) nn[2] = 1;
  I[0] = wg__dot3(o + 3, o + 3);
  I[1] = wg__dot3(o + 3, o + 6);
  I[2] = wg__dot3(o + 6, o + 6);
  if (II) {
    II[0] = wg__dot3(o + 9, nn);
    II[1] = wg__dot3(o + 12, nn);
    II[2] = wg__dot3(o + 15, nn);
  }
  if (n) memcpy(n, nn, sizeof nn);
}

/* Eigenvalues of the 2 x 2 pencil A^-1 B (A SPD, both symmetric, stored
 * (a11, a12, a22)): the roots of det(B - lambda A) = 0. */
WG__PRIV void wg__pencil2(const double *A, const double *B, double *l1,
                         double *l2) {
  double a = A[0] * A[2] - A[1] * A[1];
  double b = -(A[0] * B[2] + A[2] * B[0] - 2 * A[1] * B[1]);
  double c = B[0] * B[2] - B[1] * B[1], q, disc;
  if (!(a > 0)) {
    *l1 = *l2 = 0;
    return;
  }
  disc = b * b - 4 * a * c;
  disc = disc > 0 ? sqrt(disc) : 0;
  q = -0.5 * (b + (b < 0 ? -disc : disc));
  *l1 = q / a;
  *l2 = q != 0 ? c / q : *l1;
}

/* Strain of metric I against I0: the largest |lambda - 1| over the
 * principal stretches, lambda^2 the eigenvalues of I0^-1 I. */
WG__PRIV double wg__bp_strain(const double *I0, const double *I) {
  double l1, l2, s1, s2;
  wg__pencil2(I0, I, &l1, &l2);
  s1 = fabs(sqrt(l1 > 0 ? l1 : 0) - 1);
  s2 = fabs(sqrt(l2 > 0 ? l2 : 0) - 1);
  return s1 > s2 ? s1 : s2;
}

/* Largest change of normal curvature: the largest |eigenvalue| of
 * I0^-1 (II - II0). */
WG__PRIV double wg__bp_bending(const double *I0, const double *II0,
                              const double *II) {
  double D[3], l1, l2;
  D[0] = II[0] - II0[0];
  D[1] = II[1] - II0[1];
  D[2] = II[2] - II0[2];
  wg__pencil2(I0, D, &l1, &l2);
  return fabs(l1) > fabs(l2) ? fabs(l1) : fabs(l2);
}

/* Least-squares patch through points T at footprint coordinates xy
 * (n >= 16 well spread): (B^T B) P = B^T T, a 16 x 16 SPD solve per
 * coordinate; a small ridge keeps it solvable. 0 when it is not. */
WG__PRIV int wg__bp_fit_points(const double *dom, const double *xy,
                              const double *T, int n, double *P) {
  double A[WG__BP_CP * WG__BP_CP], M[WG__BP_CP * WG__BP_CP];
  double rhs[3][WG__BP_CP];
  int s, i, j, d;
  memset(A, 0, sizeof A);
  memset(rhs, 0, sizeof rhs);
  for (s = 0; s < n; s++) {
    wg__bp_basis B;
    wg__bp_basis_at(dom, xy[2 * s], xy[2 * s + 1], &B);
    for (i = 0; i < WG__BP_CP; i++) {
      for (d = 0; d < 3; d++) rhs[d][i] += B.w[i] * T[3 * s + d];
      for (j = 0; j < WG__BP_CP; j++) A[i * WG__BP_CP + j] += B.w[i] * B.w[j];
    }
  }
  for (i = 0; i < WG__BP_CP; i++) A[i * WG__BP_CP + i] += 1e-12;
  for (d = 0; d < 3; d++) {
    memcpy(M, A, sizeof A);
    if (!wg__chol_solve(M, rhs[d], WG__BP_CP)) return 0;
    for (i = 0; i < WG__BP_CP; i++) P[3 * i + d] = rhs[d][i];
  }
  return 1;
}

/* Eigenvector of the largest eigenvalue of a symmetric 4 x 4 matrix by
 * cyclic Jacobi rotations (Golub & Van Loan 2013, Sec. 8.5.3). */
WG__PRIV void wg__sym4_top(double *A, double *v) {
  double V[16];
  int sweep, p, q, k, best = 0;
  for (k = 0; k < 16; k++) V[k] = (k % 5) == 0;
  for (sweep = 0; sweep < 30; sweep++) {
    double off = 0;
    for (p = 0; p < 4; p++)
      for (q = p + 1; q < 4; q++) off += A[4 * p + q] * A[4 * p + q];
    if (off < 1e-30) break;
    for (p = 0; p < 4; p++)
      for (q = p + 1; q < 4; q++) {
        double apq = A[4 * p + q], th, t, c, s;
        if (fabs(apq) < 1e-300) continue;
        th = (A[4 * q + q] - A[4 * p + p]) / (2 * apq);
        t = (th >= 0 ? 1 : -1) / (fabs(th) + sqrt(th * th + 1));
        c = 1 / sqrt(t * t + 1);
        s = t * c;
        for (k = 0; k < 4; k++) {
          double akp = A[4 * k + p], akq = A[4 * k + q];
          A[4 * k + p] = c * akp - s * akq;
          A[4 * k + q] = s * akp + c * akq;
        }
        for (k = 0; k < 4; k++) {
          double apk = A[4 * p + k], aqk = A[4 * q + k];
          A[4 * p + k] = c * apk - s * aqk;
          A[4 * q + k] = s * apk + c * aqk;
        }
        for (k = 0; k < 4; k++) {
          double vkp = V[4 * k + p], vkq = V[4 * k + q];
          V[4 * k + p] = c * vkp - s * vkq;
          V[4 * k + q] = s * vkp + c * vkq;
        }
      }
  }
  for (k = 1; k < 4; k++)
    if (A[5 * k] > A[5 * best]) best = k;
  for (k = 0; k < 4; k++) v[k] = V[4 * k + best];
}

/* Rigid motion (R row-major, t) minimising sum |R a_i + t - b_i|^2: Horn
 * 1987, "Closed-form solution of absolute orientation using unit
 * quaternions", JOSA A 4(4): the quaternion is the top eigenvector of a
 * 4 x 4 matrix built from the cross-covariance of the centred points. */
WG__PRIV void wg__rigid_fit(const double *a, const double *b, int n,
                           double *R, double *t) {
  double ca[3] = {0, 0, 0}, cb[3] = {0, 0, 0}, S[9], N[16], q[4];
  int i, j, k;
  for (i = 0; i < n; i++)
    for (k = 0; k < 3; k++) {
      ca[k] += a[3 * i + k] / n;
      cb[k] += b[3 * i + k] / n;
    }
  memset(S, 0, sizeof S);
  for (i = 0; i < n; i++)
    for (j = 0; j < 3; j++)
      for (k = 0; k < 3; k++)
        S[3 * j + k] += (a[3 * i + j] - ca[j]) * (b[3 * i + k] - cb[k]);
  N[0] = S[0] + S[4] + S[8];
  N[1] = N[4] = S[5] - S[7];
  N[2] = N[8] = S[6] - S[2];
  N[3] = N[12] = S[1] - S[3];
  N[5] = S[0] - S[4] - S[8];
  N[6] = N[9] = S[1] + S[3];
  N[7] = N[13] = S[6] + S[2];
  N[10] = -S[0] + S[4] - S[8];
  N[11] = N[14] = S[5] + S[7];
  N[15] = -S[0] - S[4] + S[8];
  wg__sym4_top(N, q);
  R[0] = q[0] * q[0] + q[1] * q[1] - q[2] * q[2] - q[3] * q[3];
  R[1] = 2 * (q[1] * q[2] - q[0] * q[3]);
  R[2] = 2 * (q[1] * q[3] + q[0] * q[2]);
  R[3] = 2 * (q[1] * q[2] + q[0] * q[3]);
  R[4] = q[0] * q[0] - q[1] * q[1] + q[2] * q[2] - q[3] * q[3];
  R[5] = 2 * (q[2] * q[3] - q[0] * q[1]);
  R[6] = 2 * (q[1] * q[3] - q[0] * q[2]);
  R[7] = 2 * (q[2] * q[3] + q[0] * q[1]);
  R[8] = q[0] * q[0] - q[1] * q[1] - q[2] * q[2] + q[3] * q[3];
  for (k = 0; k < 3; k++)
    t[k] = cb[k] - (R[3 * k] * ca[0] + R[3 * k + 1] * ca[1] +
                    R[3 * k + 2] * ca[2]);
}

/* The bending context: S (the surface to clad) with its panels' local
 * fits, the samples of every panel, the seam samples, the patches. */
typedef struct wg__bp {
  wg_allocator al;
  const wg_mesh *m;
  wg__pctx fit;          /* S's face frames and local height fits */
  int n, ns_max, seam_max, nseam;
  double h, tau, tau_gap, tau_kink;
  int *s_off;            /* n + 1 */
  double *sxy;           /* 2 per sample: footprint coordinates */
  double *st;            /* 3 per sample: the point of S */
  double *sI;            /* 3 per sample: metric of S's fit (bendable) */
  double *mI, *mII;      /* 3 per sample: the mold panel's I and II */
  double *fc;            /* 3 per corner: footprint (x, y, 0) */
  double *dom;           /* 4 per panel */
  double *P;             /* WG__BP_NV per panel: the patch being fitted */
  double *Pm;            /* WG__BP_NV per panel: the mold panel */
  double *pst;           /* 3 per panel: needed strain, change of normal
                            curvature, strain of the placed panel */
  int *seam_pan;         /* 2 per seam sample */
  double *seam_xy;       /* 4 per seam sample: footprint coords on a, b */
  double *seam_pt;       /* 3 per seam sample: on S */
  double *seam_mid;      /* 6 per seam sample: round target, mean normal */
  int *ps_off, *ps;      /* seam samples of each panel */
  /* bendable molds */
  int *lab;
  wg_bent_mold_kind *kind; /* per panel: its mold's kind */
  double *mold_r;          /* per panel: radius R or a */
  double *mbase;           /* 16 per panel: placement base of its mold */
  double *mq;              /* WG__BP_NP_MAX per panel: placement increment */
} wg__bp;

/* One per-panel solve: which panel, which terms at which weights. */
typedef struct wg__bp_run {
  wg__bp *b;
  int p, onmold, seams;
  double w_iso, w_near, w_pin;
  double floor;     /* the solve stops once the cost is at or below it */
  const double *I0; /* 3 per sample of the panel: the metric to keep */
} wg__bp_run;

/* First-order signed distance of X from S's local fit of panel p (as
 * wg__mold_dist: the height difference over |grad|), and its gradient. */
WG__PRIV double wg__bp_dist_s(const wg__bp *b, int p, const double *X,
                             double *grad) {
  const double *fr = b->fit.frame + (size_t)p * 12;
  double x, y, z, o[6], W;
  int i;
  wg__face_point(&b->fit, p, X, &x, &y, &z);
  wg__hfit_eval(&b->fit, p, x, y, o);
  W = sqrt(1 + o[1] * o[1] + o[2] * o[2]);
  for (i = 0; i < 3; i++)
    grad[i] = (fr[9 + i] - o[1] * fr[3 + i] - o[2] * fr[6 + i]) / W;
  return (z - o[0]) / W;
}

/* Signed distance of X from a placed constant-K mold: base = centre (0-2),
 * axis or normal (3-5), two directions across it (6-8, 9-11), offset
 * (12); q = increments (plane: tilt 2, offset 1; sphere: centre 3;
 * pseudosphere: centre 3, tilt 2). The pseudosphere is the tractrix
 * z = a acosh(a / r) - sqrt(a^2 - r^2), 0 < r <= a, turned about the
 * axis; its distance to first order is (z - z(r)) r / a. 0 when X is
 * off the mold's domain (returns 0 in *ok). */
WG__PRIV double wg__bp_dist_mold(wg_bent_mold_kind kind, double R,
                                const double *base, const double *q,
                                const double *X, int *ok) {
  double c[3], d[3], v[3], z, r2, r;
  int i;
  *ok = 1;
  if (kind == WG_BENT_MOLD_PLANE) {
    for (i = 0; i < 3; i++)
      d[i] = base[3 + i] + q[0] * base[6 + i] + q[1] * base[9 + i];
    wg__normalize3(d);
    return wg__dot3(d, X) - (base[12] + q[2]);
  }
  for (i = 0; i < 3; i++) c[i] = base[i] + q[i];
  wg__sub3(v, X, c);
  if (kind == WG_BENT_MOLD_SPHERE) return wg__norm3(v) - R;
  for (i = 0; i < 3; i++)
    d[i] = base[3 + i] + q[3] * base[6 + i] + q[4] * base[9 + i];
  wg__normalize3(d);
  z = wg__dot3(v, d);
  r2 = wg__dot3(v, v) - z * z;
  r = sqrt(r2 > 0 ? r2 : 0);
  if (!(r > 1e-9 * R) || r >= R) {
    *ok = 0;
    return 0;
  }
  return (z - (R * acosh(R / r) - sqrt(R * R - r * r))) * r / R;
}

WG__PRIV int wg__bp_mold_np(wg_bent_mold_kind kind) {
  return kind == WG_BENT_MOLD_PLANE ? 3 : kind == WG_BENT_MOLD_SPHERE ? 3 : 5;
}

/* Step of the central differences of a mold's distance: lengths move by
 * 1e-6 of the mean edge, tilts by 1e-6 rad. */
WG__PRIV double wg__bp_mold_step(const wg__bp *b, wg_bent_mold_kind kind,
                                int j) {
  int tilt = kind == WG_BENT_MOLD_PLANE ? j < 2
                                        : kind == WG_BENT_MOLD_PSEUDOSPHERE
                                              ? j >= 3
                                              : 0;
  return tilt ? 1e-6 : 1e-6 * b->h;
}

/* The distance row of a sample on its mold: value, gradient in X, and
 * derivatives in the placement increments (central differences). */
WG__PRIV int wg__bp_mold_row(const wg__bp *b, int p, const double *q,
                            const double *X, double *f, double *gX,
                            double *gq) {
  wg_bent_mold_kind kind = b->kind[p];
  const double *base = b->mbase + 16 * (size_t)p;
  double R = b->mold_r[p], Y[3], qq[WG__BP_NP_MAX], hX = 1e-6 * b->h;
  int ok, okp, okm, j, np = wg__bp_mold_np(kind);
  *f = wg__bp_dist_mold(kind, R, base, q, X, &ok);
  if (!ok) return 0;
  for (j = 0; j < 3; j++) {
    double fp, fm;
    memcpy(Y, X, sizeof Y);
    Y[j] = X[j] + hX;
    fp = wg__bp_dist_mold(kind, R, base, q, Y, &okp);
    Y[j] = X[j] - hX;
    fm = wg__bp_dist_mold(kind, R, base, q, Y, &okm);
    if (!okp || !okm) return 0;
    gX[j] = (fp - fm) / (2 * hX);
  }
  for (j = 0; j < np; j++) {
    double s = wg__bp_mold_step(b, kind, j), fp, fm;
    memcpy(qq, q, sizeof(double) * (size_t)np);
    qq[j] = q[j] + s;
    fp = wg__bp_dist_mold(kind, R, base, qq, X, &okp);
    qq[j] = q[j] - s;
    fm = wg__bp_dist_mold(kind, R, base, qq, X, &okm);
    if (!okp || !okm) return 0;
    gq[j] = (fp - fm) / (2 * s);
  }
  return 1;
}

/* Jacobian row of a function of X(x, y): g . dX / dP_k = g w_k. */
WG__PRIV void wg__bp_jrow(double *J, const double *wk, const double *g,
                         double scale) {
  int k, d;
  for (k = 0; k < WG__BP_CP; k++)
    for (d = 0; d < 3; d++) J[3 * k + d] = scale * wk[k] * g[d];
}

/* Metric rows: w (E - E0), w sqrt(2) (F - F0), w (G - G0) (the Frobenius
 * norm of I - I0), with dE = 2 Xx . dXx, dF = Xx . dXy + Xy . dXx,
 * dG = 2 Xy . dXy. */
WG__PRIV void wg__bp_metric_rows(const double *o, const wg__bp_basis *B,
                                const double *I0, double w, int nv, double *r,
                                double *J) {
  double I[3], s2 = sqrt(2.0);
  int k, d;
  wg__bp_forms(o, I, NULL, NULL);
  r[0] = w * (I[0] - I0[0]);
  r[1] = w * s2 * (I[1] - I0[1]);
  r[2] = w * (I[2] - I0[2]);
  if (!J) return;
  for (k = 0; k < WG__BP_CP; k++)
    for (d = 0; d < 3; d++) {
      J[3 * k + d] = w * 2 * B->wx[k] * o[3 + d];
      J[nv + 3 * k + d] =
          w * s2 * (B->wx[k] * o[6 + d] + B->wy[k] * o[3 + d]);
      J[2 * nv + 3 * k + d] = w * 2 * B->wy[k] * o[6 + d];
    }
}

/* Rows of sample s of the run's panel (WG__BP_ROWS of them); adds the
 * sample's share of the anchor's moments to r9 and J9 (WG__BP_PROWS). */
WG__PRIV int wg__bp_sample_rows(const wg__bp_run *u, const double *xb, int s,
                               int nv, double *r, double *J, double *r9,
                               double *J9) {
  const wg__bp *b = u->b;
  int p = u->p, i = b->s_off[p] + s, ns = b->s_off[p + 1] - b->s_off[p], d, m;
  const double *dom = b->dom + 4 * (size_t)p;
  wg__bp_basis B;
  double o[18], g[3], gq[WG__BP_NP_MAX], dist, mw[3], wp;
  wg__bp_basis_at(dom, b->sxy[2 * i], b->sxy[2 * i + 1], &B);
  wg__bp_eval(xb, &B, o);
  wg__bp_metric_rows(o, &B, u->I0 + 3 * (size_t)s, u->w_iso, nv, r, J);
  if (u->onmold) {
    int np = wg__bp_mold_np(b->kind[p]), j;
    if (!wg__bp_mold_row(b, p, xb + WG__BP_NV, o, &dist, g, gq)) return 0;
    if (J)
      for (j = 0; j < np; j++)
        J[3 * nv + WG__BP_NV + j] = u->w_near / b->tau * gq[j];
  } else {
    dist = wg__bp_dist_s(b, p, o, g);
  }
  r[3] = u->w_near * dist / b->tau;
  if (J) wg__bp_jrow(J + 3 * nv, B.w, g, u->w_near / b->tau);
  /* the anchor: moments 1, s - 1/2, t - 1/2 of the displacement from the
     samples' points of S, so that the panel cannot slide along S (a
     gauge that neither the metric nor the distance sees) while the
     displacement's finer shape stays free */
  mw[0] = 1;
  mw[1] = (b->sxy[2 * i] - dom[0]) / dom[2] - 0.5;
  mw[2] = (b->sxy[2 * i + 1] - dom[1]) / dom[3] - 0.5;
  wp = u->w_pin / (b->tau * ns);
  for (m = 0; m < 3; m++)
    for (d = 0; d < 3; d++) {
      int k;
      r9[3 * m + d] += wp * mw[m] * (o[d] - b->st[3 * (size_t)i + d]);
      for (k = 0; J9 && k < WG__BP_CP; k++)
        J9[(3 * m + d) * (size_t)nv + 3 * k + d] += wp * mw[m] * B.w[k];
    }
  return 1;
}

/* Rows of seam sample k towards this round's target (mid point M and
 * mean normal N): 3 N . (X - M) / tau_gap, and N . Xx / |Xx|, N . Xy / |Xy|
 * over tau_kink (the panel's tangents orthogonal to the mean normal).
 * The gap weighs 3: at 1 the bent panels kept to S and to their own
 * shapes, and their gaps stayed 2.7x a joint rigid fit's on a 256-panel
 * catenoid bend; at 3 they are 1.0x (largest 0.57x) with kinks 1.2x and
 * 0.58x, and 0.11x the rigid panels' on the bendable roof; at 10 the
 * kinks grow (1.45x). */
#define WG__BP_W_GAP 3.0
WG__PRIV void wg__bp_seam_rows(const wg__bp_run *u, const double *xb, int k,
                              int nv, double *r, double *J) {
  const wg__bp *b = u->b;
  int p = u->p, side = b->seam_pan[2 * k] == p ? 0 : 1, t;
  const double *M = b->seam_mid + 6 * (size_t)k, *N = M + 3;
  wg__bp_basis B;
  double o[18];
  wg__bp_basis_at(b->dom + 4 * (size_t)p, b->seam_xy[4 * k + 2 * side],
                  b->seam_xy[4 * k + 2 * side + 1], &B);
  wg__bp_eval(xb, &B, o);
  {
    double e[3];
    wg__sub3(e, o, M);
    r[0] = WG__BP_W_GAP * wg__dot3(N, e) / b->tau_gap;
    if (J) wg__bp_jrow(J, B.w, N, WG__BP_W_GAP / b->tau_gap);
  }
  for (t = 0; t < 2; t++) {
    const double *T = o + 3 + 3 * t;
    double len = wg__norm3(T), uu[3], g[3], nu;
    int d;
    if (!(len > 0)) len = 1;
    for (d = 0; d < 3; d++) uu[d] = T[d] / len;
    nu = wg__dot3(N, uu);
    r[1 + t] = nu / b->tau_kink;
    for (d = 0; d < 3; d++) g[d] = (N[d] - nu * uu[d]) / len;
    if (J)
      wg__bp_jrow(J + (1 + t) * (size_t)nv, t ? B.wy : B.wx, g,
                  1 / b->tau_kink);
  }
}

/* The single residual block of a per-panel solve: every sample, the
 * anchor, then the panel's seam samples (with u->seams), zero rows up to
 * the padding. */
WG__PRIV int wg__bp_block(const double *xb, double *r, double *J,
                         void *user) {
  const wg__bp_run *u = (const wg__bp_run *)user;
  const wg__bp *b = u->b;
  int p = u->p, ns = b->s_off[p + 1] - b->s_off[p], s, j;
  int nv = WG__BP_NV + (u->onmold ? wg__bp_mold_np(b->kind[p]) : 0);
  size_t pr = (size_t)WG__BP_ROWS * b->ns_max, sr = pr + WG__BP_PROWS;
  size_t rows = sr + (u->seams ? WG__BP_SROWS * (size_t)b->seam_max : 0);
  memset(r, 0, sizeof(double) * rows);
  if (J) memset(J, 0, sizeof(double) * rows * nv);
  for (s = 0; s < ns; s++)
    if (!wg__bp_sample_rows(u, xb, s, nv, r + WG__BP_ROWS * s,
                            J ? J + (size_t)WG__BP_ROWS * s * nv : NULL,
                            r + pr, J ? J + pr * nv : NULL))
      return 1;
  if (u->seams)
    for (j = b->ps_off[p]; j < b->ps_off[p + 1]; j++) {
      size_t row = sr + (size_t)WG__BP_SROWS * (j - b->ps_off[p]);
      wg__bp_seam_rows(u, xb, b->ps[j], nv, r + row,
                       J ? J + row * nv : NULL);
    }
  return 0;
}

WG__PRIV int wg__bp_nsamples(const wg_mesh *m, int f, int g) {
  int k = m->face_offsets[f + 1] - m->face_offsets[f];
  return k == 4 ? g * g : 1 + (g - 1) * 2 * k;
}

/* Footprint parameter (u, v) of sample i of face f (wg_panel_point's
 * parametrisation): a g x g grid on a quad; else the centroid and g - 1
 * rings of 2k points. */
WG__PRIV void wg__bp_sample_uv(const wg_mesh *m, int f, int g, int i,
                              double *u, double *v) {
  int k = m->face_offsets[f + 1] - m->face_offsets[f];
  if (k == 4) {
    *u = (double)(i % g) / (g - 1);
    *v = (double)(i / g) / (g - 1);
  } else if (i == 0) {
    *u = *v = 0;
  } else {
    *u = (double)((i - 1) % (2 * k)) / (2 * k);
    *v = (double)(1 + (i - 1) / (2 * k)) / (g - 1);
  }
}

WG__PRIV void wg__bp_free(wg__bp *b) {
  wg__pctx_free(&b->fit);
  wg__free(&b->al, b->s_off);
  wg__free(&b->al, b->sxy);
  wg__free(&b->al, b->st);
  wg__free(&b->al, b->sI);
  wg__free(&b->al, b->mI);
  wg__free(&b->al, b->mII);
  wg__free(&b->al, b->fc);
  wg__free(&b->al, b->dom);
  wg__free(&b->al, b->P);
  wg__free(&b->al, b->Pm);
  wg__free(&b->al, b->pst);
  wg__free(&b->al, b->seam_pan);
  wg__free(&b->al, b->seam_xy);
  wg__free(&b->al, b->seam_pt);
  wg__free(&b->al, b->seam_mid);
  wg__free(&b->al, b->ps_off);
  wg__free(&b->al, b->ps);
  wg__free(&b->al, b->lab);
  wg__free(&b->al, b->kind);
  wg__free(&b->al, b->mold_r);
  wg__free(&b->al, b->mbase);
  wg__free(&b->al, b->mq);
}

/* S's face frames and local fits (the panel section's reference surface). */
WG__PRIV int wg__bp_fits(wg__bp *b) {
  const wg_mesh *m = b->m;
  int nv = m->num_vertices, nc = m->face_offsets[b->n], i, p, ok = 0;
  int *vf_off = WG__CALLOC(&b->al, int, (size_t)nv + 1);
  int *vf = WG__ALLOC(&b->al, int, nc);
  int *stamp = WG__ALLOC(&b->al, int, nv);
  b->fit.m = m;
  b->fit.al = b->al;
  b->fit.n = b->n;
  b->fit.frame = WG__ALLOC(&b->al, double, (size_t)b->n * 12);
  b->fit.hfit = WG__ALLOC(&b->al, double, (size_t)b->n * WG__REF_NB);
  b->fit.fscale = WG__ALLOC(&b->al, double, b->n);
  if (vf_off && vf && stamp && b->fit.frame && b->fit.hfit && b->fit.fscale) {
    for (i = 0; i < nc; i++) vf_off[m->face_vertices[i] + 1]++;
    for (i = 0; i < nv; i++) vf_off[i + 1] += vf_off[i];
    for (i = 0; i < nv; i++) stamp[i] = vf_off[i];
    for (p = 0; p < b->n; p++)
      for (i = m->face_offsets[p]; i < m->face_offsets[p + 1]; i++)
        vf[stamp[m->face_vertices[i]]++] = p;
    for (i = 0; i < nv; i++) stamp[i] = -1;
    wg__face_frames(&b->fit);
    wg__face_fits(&b->fit, vf_off, vf, stamp);
    ok = 1;
  }
  wg__free(&b->al, vf_off);
  wg__free(&b->al, vf);
  wg__free(&b->al, stamp);
  return ok;
}

/* Samples of every panel: their (u, v) in sxy for now, and the points of
 * S there (the bilinear or radial footprint point lifted onto the fit). */
WG__PRIV int wg__bp_samples(wg__bp *b, int g, double *cornerpos) {
  const wg_mesh *m = b->m;
  int p, i, total;
  b->s_off = WG__ALLOC(&b->al, int, (size_t)b->n + 1);
  if (!b->s_off) return 0;
  b->s_off[0] = 0;
  b->ns_max = 0;
  for (p = 0; p < b->n; p++) {
    int k = wg__bp_nsamples(m, p, g);
    if (k > b->ns_max) b->ns_max = k;
    b->s_off[p + 1] = b->s_off[p] + k;
  }
  total = b->s_off[b->n];
  b->sxy = WG__ALLOC(&b->al, double, 2 * (size_t)total);
  b->st = WG__ALLOC(&b->al, double, 3 * (size_t)total);
  b->mI = WG__ALLOC(&b->al, double, 3 * (size_t)total);
  b->mII = WG__ALLOC(&b->al, double, 3 * (size_t)total);
  if (!b->sxy || !b->st || !b->mI || !b->mII) return 0;
  for (p = 0; p < b->n; p++)
    for (i = b->s_off[p]; i < b->s_off[p + 1]; i++) {
      double u, v, X[3], x, y, z;
      wg__bp_sample_uv(m, p, g, i - b->s_off[p], &u, &v);
      b->sxy[2 * i] = u;
      b->sxy[2 * i + 1] = v;
      wg__footprint_point(m, cornerpos, p, u, v, X);
      wg__face_point(&b->fit, p, X, &x, &y, &z);
      wg__face_lift(&b->fit, p, x, y, b->st + 3 * (size_t)i);
    }
  return 1;
}

/* Seam samples: every interior edge at the spacing, as wg__seam_samples
 * (the point on S the mean of the two faces' lifts); each keeps its two
 * panels and, until the footprints are known, the edge's local corners
 * and parameter in seam_xy. Then every panel's list of its samples. */
WG__PRIV int wg__bp_seams(wg__bp *b, double spacing) {
  const wg_mesh *m = b->m;
  int pass, h, p, i;
  for (pass = 0; pass < 2; pass++) {
    int cnt = 0;
    for (h = 0; h < m->num_halfedges; h++) {
      int t = m->he_twin[h], ne, fa, fb;
      const double *p0, *p1;
      double e[3];
      if (t <= h) continue;
      fa = m->he_face[h];
      fb = m->he_face[t];
      p0 = m->positions + 3 * (size_t)m->face_vertices[h];
      p1 = m->positions + 3 * (size_t)m->face_vertices[m->he_next[h]];
      wg__sub3(e, p1, p0);
      ne = (int)floor(wg__norm3(e) / spacing + 0.5);
      ne = ne < 1 ? 1 : ne > 1000 ? 1000 : ne;
      for (i = 0; pass && i < ne; i++) {
        double s = (i + 0.5) / ne, X[3], A[3], B[3], x, y, z;
        int d, k = cnt + i;
        for (d = 0; d < 3; d++) X[d] = p0[d] + s * e[d];
        wg__face_point(&b->fit, fa, X, &x, &y, &z);
        wg__face_lift(&b->fit, fa, x, y, A);
        wg__face_point(&b->fit, fb, X, &x, &y, &z);
        wg__face_lift(&b->fit, fb, x, y, B);
        for (d = 0; d < 3; d++) b->seam_pt[3 * k + d] = 0.5 * (A[d] + B[d]);
        b->seam_pan[2 * k] = fa;
        b->seam_pan[2 * k + 1] = fb;
        b->seam_xy[4 * k] = h - m->face_offsets[fa];
        b->seam_xy[4 * k + 1] = s;
        b->seam_xy[4 * k + 2] = t - m->face_offsets[fb];
        b->seam_xy[4 * k + 3] = 1 - s;
      }
      cnt += ne;
    }
    if (pass) break;
    b->nseam = cnt;
    b->seam_pan = WG__ALLOC(&b->al, int, 2 * (size_t)cnt + 1);
    b->seam_xy = WG__ALLOC(&b->al, double, 4 * (size_t)cnt + 1);
    b->seam_pt = WG__ALLOC(&b->al, double, 3 * (size_t)cnt + 1);
    b->seam_mid = WG__ALLOC(&b->al, double, 6 * (size_t)cnt + 1);
    b->ps = WG__ALLOC(&b->al, int, 2 * (size_t)cnt + 1);
    b->ps_off = WG__CALLOC(&b->al, int, (size_t)b->n + 1);
    if (!b->seam_pan || !b->seam_xy || !b->seam_pt || !b->seam_mid ||
        !b->ps || !b->ps_off)
      return 0;
  }
  for (i = 0; i < 2 * b->nseam; i++) b->ps_off[b->seam_pan[i] + 1]++;
  b->seam_max = 0;
  for (p = 0; p < b->n; p++) {
    int c = b->ps_off[p + 1];
    if (c > b->seam_max) b->seam_max = c;
    b->ps_off[p + 1] += b->ps_off[p];
  }
  {
    int *fill = WG__ALLOC(&b->al, int, (size_t)b->n + 1);
    if (!fill) return 0;
    memcpy(fill, b->ps_off, sizeof(int) * (size_t)b->n);
    for (i = 0; i < b->nseam; i++) {
      b->ps[fill[b->seam_pan[2 * i]]++] = i;
      b->ps[fill[b->seam_pan[2 * i + 1]]++] = i;
    }
    wg__free(&b->al, fill);
  }
  return 1;
}

/* With the footprint corners fc known: every sample's and seam sample's
 * footprint coordinates, and each panel's patch domain (their box, 2 %
 * wider each way). */
WG__PRIV void wg__bp_footprints(wg__bp *b) {
  const wg_mesh *m = b->m;
  wg_mesh fake;
  int p, i, k;
  memset(&fake, 0, sizeof fake);
  fake.face_offsets = m->face_offsets;
  for (p = 0; p < b->n; p++)
    for (i = b->s_off[p]; i < b->s_off[p + 1]; i++) {
      double X[3];
      wg__footprint_point(&fake, b->fc, p, b->sxy[2 * i], b->sxy[2 * i + 1],
                          X);
      b->sxy[2 * i] = X[0];
      b->sxy[2 * i + 1] = X[1];
    }
  for (k = 0; k < b->nseam; k++) {
    int side;
    for (side = 0; side < 2; side++) {
      int f = b->seam_pan[2 * k + side], a = m->face_offsets[f];
      int nk = m->face_offsets[f + 1] - a;
      int lc = (int)b->seam_xy[4 * k + 2 * side];
      double s = b->seam_xy[4 * k + 2 * side + 1];
      const double *c0 = b->fc + 3 * (size_t)(a + lc);
      const double *c1 = b->fc + 3 * (size_t)(a + (lc + 1) % nk);
      b->seam_xy[4 * k + 2 * side] = (1 - s) * c0[0] + s * c1[0];
      b->seam_xy[4 * k + 2 * side + 1] = (1 - s) * c0[1] + s * c1[1];
    }
  }
  for (p = 0; p < b->n; p++) {
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, *d;
    for (i = m->face_offsets[p]; i < m->face_offsets[p + 1]; i++)
      for (k = 0; k < 2; k++) {
        double x = b->fc[3 * (size_t)i + k];
        if (x < lo[k]) lo[k] = x;
        if (x > hi[k]) hi[k] = x;
      }
    d = b->dom + 4 * (size_t)p;
    for (k = 0; k < 2; k++) {
      double w = hi[k] - lo[k];
      if (!(w > 0)) w = b->h;
      d[k] = lo[k] - 0.02 * w;
      d[2 + k] = 1.04 * w;
    }
  }
}

/* One reusable LM solver per kind of solve (48 patch unknowns, plus 3 or
 * 5 for a mold's placement; with or without seam rows): one block holds
 * all of a panel's rows, padded to the widest panel, and its user data
 * says which panel. */
typedef struct wg__bp_solvers {
  int vars[WG__BP_NV + WG__BP_NP_MAX];
  wg_lm_block block[4];
  wg_lm_problem problem[4];
  wg_lm_solver *solver[4];
  wg__bp_run run[4];
  wg_lm_options lm;
  int fits, converged;
} wg__bp_solvers;

WG__PRIV void wg__bp_solvers_free(wg__bp_solvers *S) {
  int i;
  for (i = 0; i < 4; i++) wg_lm_solver_free(S->solver[i]);
}

/* The rows a solve of panel u->p really has (the rest is padding). */
WG__PRIV double wg__bp_rows_used(const wg__bp *b, const wg__bp_run *u) {
  int p = u->p;
  return WG__BP_ROWS * (b->s_off[p + 1] - b->s_off[p]) + WG__BP_PROWS +
         (u->seams ? WG__BP_SROWS * (b->ps_off[p + 1] - b->ps_off[p]) : 0);
}

/* The absolute stop of a per-panel solve (through the lm section's
 * progress callback): every row at rms 1e-5 or less in its units (a
 * metric error of 1e-5, a distance of 1e-5 tol). Measured: bending onto
 * a sphere or pseudosphere otherwise creeps on at a few per cent a step
 * from there for 50-80 steps, gaining nothing at the figures' precision. */
WG__PRIV int wg__bp_progress(const wg_lm_iteration *it, void *user) {
  return it->cost <= ((const wg__bp_run *)user)->floor;
}

/* Solve the run's panel from x in place; a failed solve (a start the
 * mold cannot evaluate) keeps x. Only WG_ERR_NOMEM is returned. A solve
 * counts as converged when it stopped on a convergence test or at the
 * absolute stop. */
WG__PRIV wg_status wg__bp_solve(wg__bp *b, wg__bp_solvers *S,
                               const wg__bp_run *u, double *x,
                               wg_error *err) {
  int np = u->onmold ? wg__bp_mold_np(b->kind[u->p]) : 0;
  int slot = u->seams ? 3 : np == 0 ? 0 : np == 3 ? 1 : 2, i;
  wg_lm_report rep;
  wg_status st;
  if (!S->solver[slot]) {
    for (i = 0; i < WG__BP_NV + WG__BP_NP_MAX; i++) S->vars[i] = i;
    S->block[slot].num_residuals = WG__BP_ROWS * b->ns_max + WG__BP_PROWS +
                                   (u->seams ? WG__BP_SROWS * b->seam_max : 0);
    S->block[slot].num_vars = WG__BP_NV + np;
    S->block[slot].vars = S->vars;
    S->block[slot].eval = wg__bp_block;
    S->block[slot].user = &S->run[slot];
    S->block[slot].has_jacobian = 1;
    S->problem[slot].num_vars = WG__BP_NV + np;
    S->problem[slot].num_blocks = 1;
    S->problem[slot].blocks = &S->block[slot];
    S->problem[slot].var_block_size = 3;
    S->lm.progress = wg__bp_progress;
    S->lm.progress_user = &S->run[slot];
    st = wg_lm_solver_create(&S->problem[slot], &S->lm, &S->solver[slot],
                             err);
    if (st != WG_OK) return st;
  }
  S->run[slot] = *u;
  S->run[slot].floor = 0.5 * 1e-10 * wg__bp_rows_used(b, u);
  st = wg_lm_solver_run(S->solver[slot], x, &rep, err);
  S->fits++;
  if (st == WG_ERR_NOMEM) return st;
  if (st == WG_OK && (wg_lm_stop_converged(rep.stop) ||
                      rep.final_cost <= S->run[slot].floor))
    S->converged++;
  wg__clear_error(err);
  return WG_OK;
}

/* The patch of panel p and its fundamental forms at sample i. */
WG__PRIV void wg__bp_forms_at(const wg__bp *b, const double *P, int p, int i,
                             double *X, double *I, double *II, double *n) {
  wg__bp_basis B;
  double o[18];
  wg__bp_basis_at(b->dom + 4 * (size_t)p, b->sxy[2 * i], b->sxy[2 * i + 1],
                  &B);
  wg__bp_eval(P, &B, o);
  if (X) memcpy(X, o, sizeof(double) * 3);
  wg__bp_forms(o, I, II, n);
}

/* Per panel: the largest strain of patch P against metric I0 over the
 * samples and, with II0, the largest change of normal curvature. */
WG__PRIV void wg__bp_measure_strain(const wg__bp *b, const double *P, int p,
                                   const double *I0, const double *II0,
                                   double *strain, double *bend) {
  int i;
  *strain = 0;
  if (bend) *bend = 0;
  for (i = b->s_off[p]; i < b->s_off[p + 1]; i++) {
    double I[3], II[3], s;
    wg__bp_forms_at(b, P, p, i, NULL, I, II, NULL);
    s = wg__bp_strain(I0 + 3 * (size_t)i, I);
    if (s > *strain) *strain = s;
    if (bend) {
      double c = wg__bp_bending(I0 + 3 * (size_t)i, II0 + 3 * (size_t)i, II);
      if (c > *bend) *bend = c;
    }
  }
}

/* A panel's boundary point at seam sample k (side 0: panel a) with its
 * unit normal. */
WG__PRIV void wg__bp_seam_point(const wg__bp *b, const double *P, int k,
                               int side, double *X, double *n) {
  int p = b->seam_pan[2 * k + side];
  wg__bp_basis B;
  double o[18], I[3];
  wg__bp_basis_at(b->dom + 4 * (size_t)p, b->seam_xy[4 * k + 2 * side],
                  b->seam_xy[4 * k + 2 * side + 1], &B);
  wg__bp_eval(P + WG__BP_NV * (size_t)p, &B, o);
  memcpy(X, o, sizeof(double) * 3);
  wg__bp_forms(o, I, NULL, n);
}

/* This round's seam targets: the two boundary points' mid point and the
 * mean of their normals. */
WG__PRIV void wg__bp_seam_targets(wg__bp *b) {
  int k, d;
  for (k = 0; k < b->nseam; k++) {
    double Xa[3], Xb[3], na[3], nb[3], *M = b->seam_mid + 6 * (size_t)k;
    wg__bp_seam_point(b, b->P, k, 0, Xa, na);
    wg__bp_seam_point(b, b->P, k, 1, Xb, nb);
    for (d = 0; d < 3; d++) {
      M[d] = 0.5 * (Xa[d] + Xb[d]);
      M[3 + d] = na[d] + nb[d];
    }
    if (wg__normalize3(M + 3) == 0) memcpy(M + 3, na, sizeof na);
  }
}

/* Gap and kink of placed patches P at every seam sample (as
 * wg_mold_seam_measure: the mean of the two points' first-order distances
 * to the other panel, the angle between the normals), and the Table-1
 * row; ref: distance of the patches to S at the samples. */
WG__PRIV void wg__bp_report(const wg__bp *b, const double *P, int nmolds,
                           wg_seam_report *rep, double *gap, double *kink,
                           double *tmp) {
  int k, p, i;
  double rs = 0, rmax = 0, cost = 0;
  long nref = 0;
  for (k = 0; k < b->nseam; k++) {
    double Xa[3], Xb[3], na[3], nb[3], e[3];
    wg__bp_seam_point(b, P, k, 0, Xa, na);
    wg__bp_seam_point(b, P, k, 1, Xb, nb);
    wg__sub3(e, Xa, Xb);
    gap[k] = 0.5 * (fabs(wg__dot3(nb, e)) + fabs(wg__dot3(na, e)));
    kink[k] = wg__angle(na, nb);
    cost += 0.5 * (gap[k] / b->tau_gap) * (gap[k] / b->tau_gap) +
            0.5 * (kink[k] / b->tau_kink) * (kink[k] / b->tau_kink);
  }
  for (p = 0; p < b->n; p++)
    for (i = b->s_off[p]; i < b->s_off[p + 1]; i++) {
      double X[3], I[3], g[3], d;
      wg__bp_forms_at(b, P + WG__BP_NV * (size_t)p, p, i, X, I, NULL, NULL);
      d = fabs(wg__bp_dist_s(b, p, X, g));
      rs += d * d;
      if (d > rmax) rmax = d;
      cost += 0.5 * (d / b->tau) * (d / b->tau);
      nref++;
    }
  wg__seam_stats(rep, gap, kink, b->nseam, tmp);
  rep->panels = b->n;
  rep->molds = nmolds;
  rep->ref_rms = nref ? sqrt(rs / nref) : 0;
  rep->ref_max = rmax;
  rep->cost = cost;
}

/* The mold panels Pm placed rigidly onto S: per panel the least-squares
 * rigid motion of its samples onto S's (Horn), applied to the control
 * points (Bezier patches are affine invariant), into out. */
WG__PRIV int wg__bp_rigid(const wg__bp *b, double *out) {
  int p, i, k;
  double *a = WG__ALLOC(&b->al, double, 3 * (size_t)b->ns_max);
  if (!a) return 0;
  for (p = 0; p < b->n; p++) {
    const double *Pm = b->Pm + WG__BP_NV * (size_t)p;
    double R[9], t[3], I[3];
    int s0 = b->s_off[p], ns = b->s_off[p + 1] - s0;
    for (i = 0; i < ns; i++)
      wg__bp_forms_at(b, Pm, p, s0 + i, a + 3 * i, I, NULL, NULL);
    wg__rigid_fit(a, b->st + 3 * (size_t)s0, ns, R, t);
    for (k = 0; k < WG__BP_CP; k++)
      wg__to_world(R, t, Pm + 3 * k, out + WG__BP_NV * (size_t)p + 3 * k);
  }
  wg__free(&b->al, a);
  return 1;
}

/* Fit every panel: run u from x = the panel's patch in P (and, on a
 * mold, its placement increment in b->mq), metric I0 (3 per sample). */
WG__PRIV wg_status wg__bp_stage(wg__bp *b, wg__bp_solvers *S, wg__bp_run u,
                               const double *I0, double *P, wg_error *err) {
  int p;
  for (p = 0; p < b->n; p++) {
    double x[WG__BP_NV + WG__BP_NP_MAX];
    int np = u.onmold ? wg__bp_mold_np(b->kind[p]) : 0;
    wg_status st;
    u.p = p;
    u.I0 = I0 + 3 * (size_t)b->s_off[p];
    memcpy(x, P + WG__BP_NV * (size_t)p, sizeof(double) * WG__BP_NV);
    if (np)
      memcpy(x + WG__BP_NV, b->mq + WG__BP_NP_MAX * (size_t)p,
             sizeof(double) * (size_t)np);
    st = wg__bp_solve(b, S, &u, x, err);
    if (st != WG_OK) return st;
    memcpy(P + WG__BP_NV * (size_t)p, x, sizeof(double) * WG__BP_NV);
    if (np)
      memcpy(b->mq + WG__BP_NP_MAX * (size_t)p, x + WG__BP_NV,
             sizeof(double) * (size_t)np);
  }
  return WG_OK;
}

/* Weights of the three kinds of solve (dimensionless: metric rows in
 * units of the metric, distances over the tolerances). Conforming: on
 * the surface (a distance of 1e-3 tol weighs as a metric error of 1e-3;
 * measured: a stronger weight leaves the metric rows unconverged, and
 * the reported strain then grows with the weight), the metric as close
 * as it can be; placing: the metric kept (1e4, isometric to about 1e-6
 * where it can be), near S. The anchor (mean displacement from S's
 * sample points and its two first moments) fixes the slide along S that
 * neither sees; weaker anchors (1e-6 / 1e-3) left 55 % of the solves
 * creeping along that valley to the iteration cap, these (1e-2 / 1)
 * converge all of them on the catenoid bend, with the same seams. */
#define WG__BP_W_CONFORM 1.0
#define WG__BP_W_ISO 1e4
#define WG__BP_PIN_CONFORM 1e-2
#define WG__BP_PIN_PLACE 1.0

WG__PRIV wg_status wg__bp_conform(wg__bp *b, wg__bp_solvers *S, int onmold,
                                 const double *I0, double *P, wg_error *err) {
  wg__bp_run u;
  memset(&u, 0, sizeof u);
  u.b = b;
  u.onmold = onmold;
  u.w_iso = 1;
  u.w_near = WG__BP_W_CONFORM;
  u.w_pin = WG__BP_PIN_CONFORM;
  return wg__bp_stage(b, S, u, I0, P, err);
}

/* Place the mold panels (metric b->mI) onto S from b->P: alone, then
 * `rounds` seam-coupled rounds, each against the last round's seams. */
WG__PRIV wg_status wg__bp_place(wg__bp *b, wg__bp_solvers *S, int rounds,
                               wg_error *err) {
  wg__bp_run u;
  wg_status st;
  int r;
  memset(&u, 0, sizeof u);
  u.b = b;
  u.w_iso = WG__BP_W_ISO;
  u.w_near = 1;
  u.w_pin = WG__BP_PIN_PLACE;
  st = wg__bp_stage(b, S, u, b->mI, b->P, err);
  for (r = 0; st == WG_OK && r < rounds; r++) {
    wg__bp_seam_targets(b);
    u.seams = 1;
    st = wg__bp_stage(b, S, u, b->mI, b->P, err);
  }
  return st;
}

/* Every panel's starting patch: the least-squares patch through its
 * samples' points of S (exact for S's cubic fit over a quad). */
WG__PRIV void wg__bp_start(wg__bp *b, double *P, const double *pts) {
  int p;
  for (p = 0; p < b->n; p++) {
    int s0 = b->s_off[p];
    if (!wg__bp_fit_points(b->dom + 4 * (size_t)p, b->sxy + 2 * (size_t)s0,
                           pts + 3 * (size_t)s0, b->s_off[p + 1] - s0,
                           P + WG__BP_NV * (size_t)p))
      memset(P + WG__BP_NV * (size_t)p, 0, sizeof(double) * WG__BP_NV);
  }
}

typedef struct wg__bent_opts {
  double strain_tol, flat_tol;
  int g, rounds, max_it;
} wg__bent_opts;

WG__PRIV wg_status wg__bent_resolve(const wg_bent_options *o,
                                   wg__bent_opts *r, wg_error *err) {
  if (!(o->strain_tol >= 0) || !wg__isfinite(o->strain_tol) ||
      !(o->flat_tol >= 0) || !wg__isfinite(o->flat_tol))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "bent panels: strain_tol and flat_tol must be finite and "
                    ">= 0");
  if (o->samples != 0 && (o->samples < 4 || o->samples > 16))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "bent panels: samples = %d outside [4, 16] (0 = 5)",
                    o->samples);
  if (o->seam_rounds < -1 || o->seam_rounds > 100)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "bent panels: seam_rounds = %d outside [-1, 100] "
                    "(0 = 2)",
                    o->seam_rounds);
  if (o->max_iterations < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "bent panels: max_iterations = %d is negative",
                    o->max_iterations);
  r->strain_tol = o->strain_tol > 0 ? o->strain_tol : 1e-3;
  r->flat_tol = o->flat_tol > 0 ? o->flat_tol : 1e-6;
  r->g = o->samples ? o->samples : 5;
  r->rounds = o->seam_rounds == 0 ? 2 : o->seam_rounds < 0 ? 0 : o->seam_rounds;
  r->max_it = o->max_iterations ? o->max_iterations : 30;
  return WG_OK;
}

/* The common setup on S: fits, samples, seams; tolerances as the rigid
 * fit resolves them (over S's mean edge). */
WG__PRIV wg_status wg__bp_setup(wg__bp *b, const wg_mesh *S,
                               const wg_panel_options *po, int g,
                               wg_error *err) {
  int nint;
  double L, spacing;
  b->m = S;
  b->n = S->num_faces;
  b->h = wg__panel_mean_edge(S);
  b->tau = po->tol_ref > 0 ? po->tol_ref : 1e-3 * b->h;
  b->tau_gap = po->tol_gap > 0 ? po->tol_gap : 1e-3 * b->h;
  b->tau_kink = po->tol_kink > 0 ? po->tol_kink : 2e-3;
  L = wg__seam_length(S, &nint);
  spacing = po->seam_spacing > 0 ? po->seam_spacing
                                 : (L > 0 ? L / (10.0 * b->n) : 1);
  b->fc = WG__ALLOC(&b->al, double, 3 * (size_t)S->face_offsets[b->n]);
  b->dom = WG__ALLOC(&b->al, double, 4 * (size_t)b->n);
  b->P = WG__ALLOC(&b->al, double, WG__BP_NV * (size_t)b->n);
  b->Pm = WG__ALLOC(&b->al, double, WG__BP_NV * (size_t)b->n);
  b->pst = WG__CALLOC(&b->al, double, 3 * (size_t)b->n);
  b->lab = WG__CALLOC(&b->al, int, b->n);
  if (!b->fc || !b->dom || !b->P || !b->Pm || !b->pst || !b->lab ||
      !wg__bp_fits(b))
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "bent panels: out of memory");
  {
    double *cp = WG__ALLOC(&b->al, double, 3 * (size_t)S->face_offsets[b->n]);
    int i, ok;
    if (!cp)
      return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                      "bent panels: out of memory");
    for (i = 0; i < S->face_offsets[b->n]; i++)
      memcpy(cp + 3 * (size_t)i, S->positions + 3 * (size_t)S->face_vertices[i],
             sizeof(double) * 3);
    ok = wg__bp_samples(b, g, cp);
    wg__free(&b->al, cp);
    if (!ok || !wg__bp_seams(b, spacing))
      return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                      "bent panels: out of memory");
  }
  return WG_OK;
}

WGDEF void wg_bent_result_free(wg_bent_result *r) {
  wg_allocator a;
  if (!r) return;
  a = r->allocator;
  wg__free(&a, r->labels);
  wg__free(&a, r->mold_kind);
  wg__free(&a, r->mold_gauss);
  wg__free(&a, r->face_offsets);
  wg__free(&a, r->footprint);
  wg__free(&a, r->domain);
  wg__free(&a, r->control);
  wg__free(&a, r->strain);
  wg__free(&a, r->curvature_change);
  wg__free(&a, r->placed_strain);
  wg__free(&a, r->seam_panels);
  wg__free(&a, r->seam_points);
  wg__free(&a, r->seam_gap);
  wg__free(&a, r->seam_kink);
  wg__free(&a, r);
}

WGDEF void wg_bent_panel_point(const wg_bent_result *r, int panel, double u,
                               double v, double out[3]) {
  wg_mesh fake;
  wg__bp_basis B;
  double X[3], o[18];
  if (!r || panel < 0 || panel >= r->num_panels) {
    out[0] = out[1] = out[2] = 0;
    return;
  }
  memset(&fake, 0, sizeof fake);
  fake.face_offsets = r->face_offsets;
  wg__footprint_point(&fake, r->footprint, panel, u, v, X);
  wg__bp_basis_at(r->domain + 4 * (size_t)panel, X[0], X[1], &B);
  wg__bp_eval(r->control + WG__BP_NV * (size_t)panel, &B, o);
  memcpy(out, o, sizeof(double) * 3);
}

/* Median and largest of the per-panel strains, and the count over the
 * tolerance. */
WG__PRIV void wg__bent_strain_stats(wg_bent_result *r, double *tmp) {
  int p, n = r->num_panels;
  r->over_strain = 0;
  r->strain_max = r->curvature_change_max = r->placed_strain_max = 0;
  for (p = 0; p < n; p++) {
    if (r->strain[p] > r->strain_tol) r->over_strain++;
    if (r->strain[p] > r->strain_max) r->strain_max = r->strain[p];
    if (r->curvature_change[p] > r->curvature_change_max)
      r->curvature_change_max = r->curvature_change[p];
    if (r->placed_strain[p] > r->placed_strain_max)
      r->placed_strain_max = r->placed_strain[p];
  }
  memcpy(tmp, r->strain, sizeof(double) * (size_t)n);
  qsort(tmp, (size_t)n, sizeof(double), wg__dcmp);
  r->strain_median = wg__median_sorted(tmp, n);
}

/* The result from the context: arrays, the bent and rigid rows. */
WG__PRIV wg_status wg__bent_finish(wg__bp *b, wg__bp_solvers *S,
                                  int nmolds, double strain_tol,
                                  wg_bent_result **out, wg_error *err) {
  wg_bent_result *r = WG__CALLOC(&b->al, wg_bent_result, 1);
  int n = b->n, nc = b->m->face_offsets[n], ns = b->nseam;
  double *rig = NULL, *tmp = NULL, *kk = NULL;
  size_t big = (size_t)(ns > n ? ns : n) + 1;
  if (!r) goto nomem;
  r->allocator = b->al;
  r->num_panels = n;
  r->num_molds = nmolds;
  r->strain_tol = strain_tol;
  r->num_seam_samples = ns;
  r->labels = WG__ALLOC(&b->al, int, n);
  r->mold_kind = WG__CALLOC(&b->al, wg_bent_mold_kind, nmolds);
  r->mold_gauss = WG__CALLOC(&b->al, double, nmolds);
  r->face_offsets = WG__ALLOC(&b->al, int, (size_t)n + 1);
  r->footprint = WG__ALLOC(&b->al, double, 3 * (size_t)nc);
  r->domain = WG__ALLOC(&b->al, double, 4 * (size_t)n);
  r->control = WG__ALLOC(&b->al, double, WG__BP_NV * (size_t)n);
  r->strain = WG__CALLOC(&b->al, double, n);
  r->curvature_change = WG__CALLOC(&b->al, double, n);
  r->placed_strain = WG__CALLOC(&b->al, double, n);
  r->seam_panels = WG__ALLOC(&b->al, int, 2 * (size_t)ns + 1);
  r->seam_points = WG__ALLOC(&b->al, double, 3 * (size_t)ns + 1);
  r->seam_gap = WG__ALLOC(&b->al, double, (size_t)ns + 1);
  r->seam_kink = WG__ALLOC(&b->al, double, (size_t)ns + 1);
  rig = WG__ALLOC(&b->al, double, WG__BP_NV * (size_t)n);
  tmp = WG__ALLOC(&b->al, double, big);
  kk = WG__ALLOC(&b->al, double, 2 * big);
  if (!r->labels || !r->mold_kind || !r->mold_gauss || !r->face_offsets ||
      !r->footprint || !r->domain || !r->control || !r->strain ||
      !r->curvature_change || !r->placed_strain || !r->seam_panels ||
      !r->seam_points || !r->seam_gap || !r->seam_kink || !rig || !tmp ||
      !kk || !wg__bp_rigid(b, rig))
    goto nomem;
  memcpy(r->labels, b->lab, sizeof(int) * (size_t)n);
  memcpy(r->face_offsets, b->m->face_offsets, sizeof(int) * ((size_t)n + 1));
  memcpy(r->footprint, b->fc, sizeof(double) * 3 * (size_t)nc);
  memcpy(r->domain, b->dom, sizeof(double) * 4 * (size_t)n);
  memcpy(r->control, b->P, sizeof(double) * WG__BP_NV * (size_t)n);
  memcpy(r->seam_panels, b->seam_pan, sizeof(int) * 2 * (size_t)ns);
  memcpy(r->seam_points, b->seam_pt, sizeof(double) * 3 * (size_t)ns);
  wg__bp_report(b, b->P, nmolds, &r->report, r->seam_gap, r->seam_kink, tmp);
  wg__bp_report(b, rig, nmolds, &r->rigid, kk, kk + big, tmp);
  {
    int p;
    for (p = 0; p < n; p++) {
      r->strain[p] = b->pst[3 * (size_t)p];
      r->curvature_change[p] = b->pst[3 * (size_t)p + 1];
      r->placed_strain[p] = b->pst[3 * (size_t)p + 2];
    }
  }
  wg__bent_strain_stats(r, tmp);
  r->fits = S->fits;
  r->fits_converged = S->converged;
  wg__free(&b->al, rig);
  wg__free(&b->al, tmp);
  wg__free(&b->al, kk);
  *out = r;
  return WG_OK;
nomem:
  wg__free(&b->al, rig);
  wg__free(&b->al, tmp);
  wg__free(&b->al, kk);
  wg_bent_result_free(r);
  return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "bent panels: out of memory");
}

/* Second derivatives of a mold: m_xx, m_xy, m_yy at (x, y). */
WG__PRIV void wg__mold_hess(int nc, const double *c, double x, double y,
                           double *H) {
  H[0] = 2 * c[0];
  H[1] = c[1];
  H[2] = 2 * c[2];
  if (nc > 3) {
    H[0] += 6 * c[3] * x + 2 * c[4] * y;
    H[1] += 2 * c[4] * x + 2 * c[5] * y;
    H[2] += 2 * c[5] * x + 6 * c[6] * y;
  }
}

/* Forms of a height field z = h(x, y) with gradient (hx, hy) and Hessian
 * H: I = (1 + hx^2, hx hy, 1 + hy^2), II = H / sqrt(1 + hx^2 + hy^2). */
WG__PRIV void wg__height_forms(double hx, double hy, const double *H,
                              double *I, double *II) {
  double W = sqrt(1 + hx * hx + hy * hy);
  I[0] = 1 + hx * hx;
  I[1] = hx * hy;
  I[2] = 1 + hy * hy;
  II[0] = H[0] / W;
  II[1] = H[1] / W;
  II[2] = H[2] / W;
}

WG__PRIV double wg__forms_gauss(const double *I, const double *II) {
  double d = I[0] * I[2] - I[1] * I[1];
  return d > 0 ? (II[0] * II[2] - II[1] * II[1]) / d : 0;
}

/* Needed strain and change of normal curvature of patch P (the panel
 * made to lie on a surface) against forms I0, II0, per panel. */
WG__PRIV void wg__bp_needed(wg__bp *b, const double *P, const double *I0,
                           const double *II0) {
  int p;
  for (p = 0; p < b->n; p++)
    wg__bp_measure_strain(b, P + WG__BP_NV * (size_t)p, p, I0, II0,
                          &b->pst[3 * (size_t)p], &b->pst[3 * (size_t)p + 1]);
}

WG__PRIV void wg__bp_placed_strain(wg__bp *b) {
  int p;
  for (p = 0; p < b->n; p++)
    wg__bp_measure_strain(b, b->P + WG__BP_NV * (size_t)p, p, b->mI, NULL,
                          &b->pst[3 * (size_t)p + 2], NULL);
}

/* S and W must share connectivity: counts and every face's corners. */
WG__PRIV wg_status wg__bent_same_mesh(const wg_mesh *S, const wg_mesh *W,
                                     wg_error *err) {
  int f, i;
  if (S->num_vertices != W->num_vertices || S->num_faces != W->num_faces)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "intrinsic: the mesh has %d vertices and %d faces, the "
                    "reference %d and %d (same connectivity needed)",
                    S->num_vertices, S->num_faces, W->num_vertices,
                    W->num_faces);
  for (f = 0; f < S->num_faces; f++) {
    int ok = S->face_offsets[f + 1] == W->face_offsets[f + 1];
    for (i = S->face_offsets[f]; ok && i < S->face_offsets[f + 1]; i++)
      ok = S->face_vertices[i] == W->face_vertices[i];
    if (!ok)
      return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, f,
                      "intrinsic: face %d has other corners in the "
                      "reference (same connectivity needed)",
                      f);
  }
  return WG_OK;
}

/* Intrinsic: footprints in each panel's mold frame on W, the mold
 * panel's forms at the samples and its patch (placed as on W). 0 when
 * out of memory. */
WG__PRIV int wg__bp_from_rigid(wg__bp *b, const wg_panel_result *rr) {
  int p, i, nc = rr->num_coeffs;
  double *mp = WG__ALLOC(&b->al, double, 3 * (size_t)b->ns_max);
  if (!mp) return 0;
  for (p = 0; p < b->n; p++) {
    const double *R = rr->rotation + 9 * (size_t)p;
    const double *t = rr->translation + 3 * (size_t)p;
    for (i = rr->face_offsets[p]; i < rr->face_offsets[p + 1]; i++) {
      double q[3];
      wg__to_local(R, t, rr->corners + 3 * (size_t)i, q);
      b->fc[3 * (size_t)i] = q[0];
      b->fc[3 * (size_t)i + 1] = q[1];
      b->fc[3 * (size_t)i + 2] = 0;
    }
    b->lab[p] = rr->labels[p];
  }
  wg__bp_footprints(b);
  for (p = 0; p < b->n; p++) {
    const double *c = rr->coeffs + (size_t)nc * rr->labels[p];
    const double *R = rr->rotation + 9 * (size_t)p;
    const double *t = rr->translation + 3 * (size_t)p;
    int s0 = b->s_off[p], ns = b->s_off[p + 1] - s0;
    for (i = s0; i < s0 + ns; i++) {
      double x = b->sxy[2 * i], y = b->sxy[2 * i + 1], gx, gy, H[3], q[3];
      q[0] = x;
      q[1] = y;
      q[2] = wg__mold_val(nc, c, x, y, &gx, &gy);
      wg__mold_hess(nc, c, x, y, H);
      wg__height_forms(gx, gy, H, b->mI + 3 * (size_t)i,
                       b->mII + 3 * (size_t)i);
      wg__to_world(R, t, q, mp + 3 * (size_t)(i - s0));
    }
    if (!wg__bp_fit_points(b->dom + 4 * (size_t)p, b->sxy + 2 * (size_t)s0,
                           mp, ns, b->Pm + WG__BP_NV * (size_t)p))
      memset(b->Pm + WG__BP_NV * (size_t)p, 0, sizeof(double) * WG__BP_NV);
  }
  wg__free(&b->al, mp);
  return 1;
}

/* Each mold's K: the mean over its panels' samples of the mold panel's
 * K = det II / det I. 0 when out of memory. */
WG__PRIV int wg__bp_mold_gauss(const wg__bp *b, wg_bent_result *r) {
  double *cnt = WG__CALLOC(&b->al, double, r->num_molds);
  int p, i, j;
  if (!cnt) return 0;
  for (p = 0; p < b->n; p++)
    for (i = b->s_off[p]; i < b->s_off[p + 1]; i++) {
      r->mold_gauss[b->lab[p]] +=
          wg__forms_gauss(b->mI + 3 * (size_t)i, b->mII + 3 * (size_t)i);
      cnt[b->lab[p]] += 1;
    }
  for (j = 0; j < r->num_molds; j++) {
    r->mold_kind[j] = WG_BENT_MOLD_CUBIC;
    r->mold_gauss[j] = cnt[j] > 0 ? r->mold_gauss[j] / cnt[j] : 0;
  }
  wg__free(&b->al, cnt);
  return 1;
}

/* The common start of both pipelines: the defaults for NULL options,
 * the options resolved, S checked. */
WG__PRIV wg_status wg__bent_begin(const wg_mesh *S,
                                 const wg_bent_options **options,
                                 wg_bent_options *zero, wg__bent_opts *o,
                                 wg_error *err) {
  wg_status st;
  if (!*options) {
    memset(zero, 0, sizeof *zero);
    *options = zero;
  }
  st = wg__bent_resolve(*options, o, err);
  return st != WG_OK ? st : wg__bend_check_mesh(S, err);
}

/* The per-panel solves' options: the cap, a tight relative cost test,
 * Moré's scaling (the unknowns mix lengths and tilts, and a unit change
 * must not change the iterates), initial damping 1e-6: every solve starts
 * near its answer (the patch through S's points, or the last round's),
 * so its first steps should be Gauss-Newton; from the LM's 1e-3 the
 * bending took twice the time for the same figures to 4 digits
 * (bench_bent: 256 panels 1.24 -> 0.67 s, 1024 panels 4.68 -> 2.39 s). */
WG__PRIV void wg__bp_solvers_init(wg__bp_solvers *sv, int max_it,
                                 const wg_allocator *al) {
  memset(sv, 0, sizeof *sv);
  sv->lm.max_iterations = max_it;
  sv->lm.cost_tol = 1e-10;
  sv->lm.allocator = *al;
  sv->lm.scaling = WG_LM_SCALING_RUNNING_MAX;
  sv->lm.initial_lambda = 1e-6;
}

WGDEF wg_status wg_panel_intrinsic(const wg_mesh *S, const wg_mesh *W,
                                   const wg_bent_options *options,
                                   wg_bent_result **out, wg_error *err) {
  wg_bent_options zero;
  wg__bent_opts o;
  wg__bp b;
  wg__bp_solvers sv;
  wg_panel_result *rr = NULL;
  wg_status st;
  double t0 = wg__seconds(), t1;
  wg__clear_error(err);
  memset(&b, 0, sizeof b);
  memset(&sv, 0, sizeof sv);
  if (out) *out = NULL;
  if (!S || !W || !out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_panel_intrinsic: NULL mesh or out");
  st = wg__bent_begin(S, &options, &zero, &o, err);
  if (st != WG_OK) return st;
  st = wg__bent_same_mesh(S, W, err);
  if (st != WG_OK) return st;
  st = wg_panel_solve(W, &options->panel, &rr, err);
  if (st != WG_OK) return st;
  t1 = wg__seconds();
  b.al = rr->allocator;
  st = wg__bp_setup(&b, S, &options->panel, o.g, err);
  if (st == WG_OK && !wg__bp_from_rigid(&b, rr))
    st = wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "bent panels: out of memory");
  if (st == WG_OK) {
    wg__bp_start(&b, b.P, b.st);
    wg__bp_solvers_init(&sv, o.max_it, &b.al);
    st = wg__bp_conform(&b, &sv, 0, b.mI, b.P, err);
  }
  if (st == WG_OK) {
    wg__bp_needed(&b, b.P, b.mI, b.mII);
    st = wg__bp_place(&b, &sv, o.rounds, err);
  }
  if (st == WG_OK) {
    wg__bp_placed_strain(&b);
    st = wg__bent_finish(&b, &sv, rr->num_molds, o.strain_tol, out, err);
  }
  if (st == WG_OK && !wg__bp_mold_gauss(&b, *out)) {
    wg_bent_result_free(*out);
    *out = NULL;
    st = wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "bent panels: out of memory");
  }
  if (st == WG_OK) {
    wg_bent_result *r = *out;
    r->reference = rr->report;
    r->have_reference = 1;
    r->seconds_reference = t1 - t0;
    r->seconds_bend = wg__seconds() - t1;
  }
  wg__bp_solvers_free(&sv);
  wg__bp_free(&b);
  wg_panel_result_free(rr);
  return st;
}

/* Bendable: footprints in each face's own frame, and S's forms there. */
WG__PRIV void wg__bp_from_surface(wg__bp *b) {
  const wg_mesh *m = b->m;
  int p, i;
  for (p = 0; p < b->n; p++)
    for (i = m->face_offsets[p]; i < m->face_offsets[p + 1]; i++) {
      double z;
      wg__face_point(&b->fit, p, m->positions + 3 * (size_t)m->face_vertices[i],
                     &b->fc[3 * (size_t)i], &b->fc[3 * (size_t)i + 1], &z);
      b->fc[3 * (size_t)i + 2] = 0;
    }
  wg__bp_footprints(b);
  for (p = 0; p < b->n; p++)
    for (i = b->s_off[p]; i < b->s_off[p + 1]; i++) {
      double o[6];
      wg__hfit_eval(&b->fit, p, b->sxy[2 * i], b->sxy[2 * i + 1], o);
      wg__height_forms(o[1], o[2], o + 3, b->sI + 3 * (size_t)i,
                       b->mII + 3 * (size_t)i);
    }
}

/* Per-face K: the caller's k1 k2, else the curvature section's per-face
 * means (as wg_panel_solve's WG_FEATURE_GAUSS), else the local fit's K at
 * the face centre. */
WG__PRIV wg_status wg__bp_gauss_features(const wg__bp *b,
                                        const wg_panel_options *po,
                                        double *K, wg_error *err) {
  wg_curvature_options cvo;
  wg_curvature *cv = NULL;
  wg_status st;
  int p;
  if (po->face_k1 && po->face_k2) {
    for (p = 0; p < b->n; p++) {
      if (!wg__isfinite(po->face_k1[p]) || !wg__isfinite(po->face_k2[p]))
        return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, p,
                        "face_k1/face_k2 of face %d is not finite", p);
      K[p] = po->face_k1[p] * po->face_k2[p];
    }
    return WG_OK;
  }
  memset(&cvo, 0, sizeof cvo);
  cvo.allocator = b->al;
  st = wg_curvature_faces(b->m, &cvo, &cv, NULL);
  if (st == WG_ERR_NOMEM)
    return wg__fail(err, st, NULL, 0, -1, "bent panels: out of memory");
  for (p = 0; p < b->n; p++) {
    if (st == WG_OK) {
      K[p] = cv->mean_k1[p] * cv->mean_k2[p];
    } else {
      double o[6], k1, k2;
      wg__hfit_eval(&b->fit, p, 0, 0, o);
      wg__height_curv(o, &k1, &k2);
      K[p] = k1 * k2;
    }
  }
  wg_curvature_free(cv);
  return WG_OK;
}

/* Labels: the caller's, else 1-D clusters of K; each mold's K the mean of
 * its panels'. */
WG__PRIV wg_status wg__bp_gauss_clusters(wg__bp *b, const wg_panel_options *po,
                                        const double *K, int k, double *mk,
                                        wg_error *err) {
  int p, j;
  double *cnt;
  if (po->labels) {
    for (p = 0; p < b->n; p++) {
      if (po->labels[p] < 0 || po->labels[p] >= k)
        return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, p,
                        "label %d of panel %d outside [0, %d)",
                        po->labels[p], p, k);
      b->lab[p] = po->labels[p];
    }
  } else {
    wg_cluster_options co;
    wg_clustering *cl = NULL;
    wg_status st;
    memset(&co, 0, sizeof co);
    co.k = k;
    co.method = po->cluster_method;
    co.seed = po->seed;
    co.allocator = b->al;
    st = wg_cluster(K, b->n, 1, &co, &cl, err);
    if (st != WG_OK) return st;
    memcpy(b->lab, cl->labels, sizeof(int) * (size_t)b->n);
    wg_clustering_free(cl);
  }
  cnt = WG__CALLOC(&b->al, double, k);
  if (!cnt)
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "bent panels: out of memory");
  for (j = 0; j < k; j++) mk[j] = 0;
  for (p = 0; p < b->n; p++) {
    mk[b->lab[p]] += K[p];
    cnt[b->lab[p]] += 1;
  }
  for (j = 0; j < k; j++) mk[j] = cnt[j] > 0 ? mk[j] / cnt[j] : 0;
  wg__free(&b->al, cnt);
  return WG_OK;
}

/* Principal curvatures k1 >= k2 of S's fit at panel p's frame origin and
 * their directions (world), normal n. */
WG__PRIV void wg__bp_centre_curv(const wg__bp *b, int p, double *k,
                                double *d1, double *d2, double *n,
                                double *X) {
  const double *fr = b->fit.frame + (size_t)p * 12;
  double o[6], a, c, e, l1, l2, th, cs, sn;
  int i;
  wg__hfit_eval(&b->fit, p, 0, 0, o);
  wg__face_lift(&b->fit, p, 0, 0, X);
  for (i = 0; i < 3; i++) n[i] = fr[9 + i] - o[1] * fr[3 + i] - o[2] * fr[6 + i];
  wg__normalize3(n);
  /* eigen-pairs of the Hessian [a c; c e]: k = -eigenvalue (normal +z) */
  a = o[3];
  c = o[4];
  e = o[5];
  th = 0.5 * atan2(2 * c, a - e);
  cs = cos(th);
  sn = sin(th);
  l1 = a * cs * cs + 2 * c * cs * sn + e * sn * sn;
  l2 = a * sn * sn - 2 * c * cs * sn + e * cs * cs;
  /* k1 = -min eigenvalue */
  if (l1 <= l2) {
    k[0] = -l1;
    k[1] = -l2;
    for (i = 0; i < 3; i++) {
      d1[i] = cs * fr[3 + i] + sn * fr[6 + i];
      d2[i] = -sn * fr[3 + i] + cs * fr[6 + i];
    }
  } else {
    k[0] = -l2;
    k[1] = -l1;
    for (i = 0; i < 3; i++) {
      d1[i] = -sn * fr[3 + i] + cs * fr[6 + i];
      d2[i] = cs * fr[3 + i] + sn * fr[6 + i];
    }
  }
}

/* A mold of kind `kind` and radius R placed to touch panel p at its
 * centre: the plane and sphere tangent there; the pseudosphere at the
 * parallel radius r = a / sqrt(1 + rho) whose principal curvatures
 * sqrt(a^2 - r^2) / (a r) and -r / (a sqrt(a^2 - r^2)) have the panel's
 * ratio rho = k1 / -k2, the parallel along k1's direction. */
WG__PRIV void wg__bp_mold_base(wg__bp *b, int p) {
  double k[2], d1[3], d2[3], n[3], X[3], *base = b->mbase + 16 * (size_t)p;
  double R = b->mold_r[p];
  int i;
  wg__bp_centre_curv(b, p, k, d1, d2, n, X);
  memset(base, 0, sizeof(double) * 16);
  memset(b->mq + WG__BP_NP_MAX * (size_t)p, 0, sizeof(double) * WG__BP_NP_MAX);
  if (b->kind[p] == WG_BENT_MOLD_PLANE) {
    memcpy(base + 3, n, sizeof n);
    memcpy(base + 6, d1, sizeof d1);
    memcpy(base + 9, d2, sizeof d2);
    base[12] = wg__dot3(n, X);
  } else if (b->kind[p] == WG_BENT_MOLD_SPHERE) {
    double sg = k[0] + k[1] >= 0 ? 1 : -1;
    for (i = 0; i < 3; i++) base[i] = X[i] - sg * R * n[i];
  } else {
    double rho, r, t, sech, tanh_, z, ez[3], er[3];
    if (k[0] + k[1] < 0) { /* look from the other side: k1 > 0 > k2 */
      double tk = k[0];
      k[0] = -k[1];
      k[1] = -tk;
      for (i = 0; i < 3; i++) {
        double td = d1[i];
        n[i] = -n[i];
        d1[i] = d2[i];
        d2[i] = td;
      }
    }
    rho = k[1] < 0 && k[0] > 0 ? k[0] / -k[1] : 1;
    rho = rho < 0.05 ? 0.05 : rho > 20 ? 20 : rho;
    r = R / sqrt(1 + rho);
    t = acosh(R / r);
    sech = r / R;
    tanh_ = sqrt(1 - sech * sech);
    z = R * (t - tanh_);
    for (i = 0; i < 3; i++) {
      ez[i] = sech * n[i] + tanh_ * d2[i];
      er[i] = tanh_ * n[i] - sech * d2[i];
      base[i] = X[i] - r * er[i] - z * ez[i];
    }
    memcpy(base + 3, ez, sizeof ez);
    memcpy(base + 6, er, sizeof er);
    wg__cross3(base + 9, ez, er);
  }
}

WGDEF wg_status wg_panel_bendable(const wg_mesh *S,
                                  const wg_bent_options *options,
                                  wg_bent_result **out, wg_error *err) {
  wg_bent_options zero;
  wg__bent_opts o;
  wg__bp b;
  wg__bp_solvers sv;
  wg_status st;
  double t0 = wg__seconds(), *K = NULL, *mk = NULL;
  int k = 0, p;
  wg__clear_error(err);
  memset(&b, 0, sizeof b);
  memset(&sv, 0, sizeof sv);
  if (out) *out = NULL;
  if (!S || !out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "wg_panel_bendable: NULL mesh or out");
  st = wg__bent_begin(S, &options, &zero, &o, err);
  if (st != WG_OK) return st;
  if (!wg__resolve_allocator(&options->panel.allocator, &b.al))
    return wg__fail_allocator(err, NULL, "bent panels");
  k = options->panel.molds;
  if (k < 0 || k > S->num_faces)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "molds = %d outside [1, %d] (0 = ceil(sqrt(N)))", k,
                    S->num_faces);
  if (k == 0) k = (int)ceil(sqrt((double)S->num_faces));
  st = wg__bp_setup(&b, S, &options->panel, o.g, err);
  K = WG__ALLOC(&b.al, double, b.n);
  mk = WG__ALLOC(&b.al, double, k);
  b.sI = WG__ALLOC(&b.al, double, 3 * (size_t)(b.s_off ? b.s_off[b.n] : 0) + 1);
  b.kind = WG__ALLOC(&b.al, wg_bent_mold_kind, b.n);
  b.mold_r = WG__ALLOC(&b.al, double, b.n);
  b.mbase = WG__ALLOC(&b.al, double, 16 * (size_t)b.n);
  b.mq = WG__ALLOC(&b.al, double, WG__BP_NP_MAX * (size_t)b.n);
  if (st == WG_OK && (!K || !mk || !b.sI || !b.kind || !b.mold_r ||
                      !b.mbase || !b.mq))
    st = wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "bent panels: out of memory");
  if (st == WG_OK) st = wg__bp_gauss_features(&b, &options->panel, K, err);
  if (st == WG_OK) st = wg__bp_gauss_clusters(&b, &options->panel, K, k, mk, err);
  if (st == WG_OK) {
    wg__bp_from_surface(&b);
    for (p = 0; p < b.n; p++) {
      double Kc = mk[b.lab[p]];
      b.kind[p] = fabs(Kc) * b.h * b.h <= o.flat_tol ? WG_BENT_MOLD_PLANE
                  : Kc > 0                           ? WG_BENT_MOLD_SPHERE
                                                     : WG_BENT_MOLD_PSEUDOSPHERE;
      b.mold_r[p] = b.kind[p] == WG_BENT_MOLD_PLANE ? 0 : 1 / sqrt(fabs(Kc));
      wg__bp_mold_base(&b, p);
    }
    /* the mold panel: S's panel bent onto its mold */
    wg__bp_start(&b, b.Pm, b.st);
    wg__bp_solvers_init(&sv, 3 * o.max_it, &b.al); /* the slide on the mold */
    st = wg__bp_conform(&b, &sv, 1, b.sI, b.Pm, err);
    wg__bp_solvers_free(&sv);
    {
      int fits = sv.fits, conv = sv.converged;
      wg__bp_solvers_init(&sv, o.max_it, &b.al);
      sv.fits = fits;
      sv.converged = conv;
    }
  }
  if (st == WG_OK) {
    /* needed strain: mold panel against S's; then its forms are kept */
    double *IIs = b.mII;
    wg__bp_needed(&b, b.Pm, b.sI, IIs);
    for (p = 0; p < b.n; p++) {
      int i;
      for (i = b.s_off[p]; i < b.s_off[p + 1]; i++)
        wg__bp_forms_at(&b, b.Pm + WG__BP_NV * (size_t)p, p, i, NULL,
                        b.mI + 3 * (size_t)i, b.mII + 3 * (size_t)i, NULL);
    }
    wg__bp_start(&b, b.P, b.st);
    st = wg__bp_place(&b, &sv, o.rounds, err);
  }
  if (st == WG_OK) {
    wg__bp_placed_strain(&b);
    st = wg__bent_finish(&b, &sv, k, o.strain_tol, out, err);
  }
  if (st == WG_OK) {
    wg_bent_result *r = *out;
    int j;
    for (j = 0; j < k; j++) {
      r->mold_gauss[j] = mk[j];
      r->mold_kind[j] = fabs(mk[j]) * b.h * b.h <= o.flat_tol
                            ? WG_BENT_MOLD_PLANE
                        : mk[j] > 0 ? WG_BENT_MOLD_SPHERE
                                    : WG_BENT_MOLD_PSEUDOSPHERE;
    }
    r->seconds_bend = wg__seconds() - t0;
  }
  wg__free(&b.al, K);
  wg__free(&b.al, mk);
  wg__bp_solvers_free(&sv);
  wg__bp_free(&b);
  return st;
}
/* WG-SECTION panel implementation END */

/* ==========================================================================
 * 8. weingarten (implementation)
 * ========================================================================== */

/* WG-SECTION weingarten implementation BEGIN */

/* ---- relations ------------------------------------------------------------ */

/* Linear a k1 + b k2 = c as the symmetric product (PAPER.md 3.1 writes the
 * relation in labelled curvatures; the product of both labellings is a
 * polynomial in H and K, smooth at umbilics). a = b: (a + b) H = c. */
WG__PRIV double wg__rel_linear(double a, double b, double c, double H,
                               double K, double *dH, double *dK) {
  if (fabs(a - b) <= 1e-12 * (fabs(a) + fabs(b))) {
    *dH = a + b;
    *dK = 0.0;
    return (a + b) * H - c;
  }
  *dH = 8.0 * a * b * H - 2.0 * c * (a + b);
  *dK = (a - b) * (a - b);
  return 4.0 * a * b * H * H + (a - b) * (a - b) * K - 2.0 * c * (a + b) * H +
         c * c;
}

/* A caller's F by central differences where it has no gradient; the step
 * follows the curvature's own scale (max(|H|, sqrt|K|)), since units are
 * the caller's. */
WG__PRIV double wg__rel_callback(const wg_relation *r, double H, double K,
                                 double *dH, double *dK) {
  double f, sc, hH, hK, fp, fm;
  if (r->has_gradient) {
    *dH = *dK = 0.0;
    return r->fn(H, K, dH, dK, r->user);
  }
  f = r->fn(H, K, NULL, NULL, r->user);
  sc = fabs(H) > sqrt(fabs(K)) ? fabs(H) : sqrt(fabs(K));
  if (!(sc > 0.0)) sc = 1e-8;
  hH = 6.0554544523933395e-06 * sc; /* cbrt(DBL_EPSILON) */
  hK = hH * 2.0 * sc;
  fp = r->fn(H + hH, K, NULL, NULL, r->user);
  fm = r->fn(H - hH, K, NULL, NULL, r->user);
  *dH = (fp - fm) / (2.0 * hH);
  fp = r->fn(H, K + hK, NULL, NULL, r->user);
  fm = r->fn(H, K - hK, NULL, NULL, r->user);
  *dK = (fp - fm) / (2.0 * hK);
  return f;
}

WGDEF double wg_relation_eval(const wg_relation *r, double H, double K,
                              double *dF_dH, double *dF_dK) {
  double dH = 0.0, dK = 0.0, f = 0.0;
  switch (r->kind) {
  case WG_RELATION_MINIMAL: f = H; dH = 1.0; break;
  case WG_RELATION_CMC: f = H - r->c; dH = 1.0; break;
  case WG_RELATION_GAUSS: f = K - r->c; dK = 1.0; break;
  case WG_RELATION_HK:
    f = r->a * H + r->b * K - r->c;
    dH = r->a;
    dK = r->b;
    break;
  case WG_RELATION_LINEAR:
    f = wg__rel_linear(r->a, r->b, r->c, H, K, &dH, &dK);
    break;
  case WG_RELATION_RATIO:
    f = wg__rel_linear(1.0, -r->c, 0.0, H, K, &dH, &dK);
    break;
  case WG_RELATION_TUBE:
    f = K - 2.0 * r->c * H + r->c * r->c;
    dH = -2.0 * r->c;
    dK = 1.0;
    break;
  case WG_RELATION_CALLBACK: f = wg__rel_callback(r, H, K, &dH, &dK); break;
  default: break;
  }
  if (dF_dH) *dF_dH = dH;
  if (dF_dK) *dF_dK = dK;
  return f;
}

/* 2 when F is quadratic in curvature, 1 when linear (callbacks: 1). */
WG__PRIV int wg__rel_degree(const wg_relation *r) {
  if (r->kind == WG_RELATION_GAUSS || r->kind == WG_RELATION_TUBE) return 2;
  if (r->kind == WG_RELATION_HK) return r->b != 0.0 ? 2 : 1;
  if (r->kind == WG_RELATION_LINEAR)
    return fabs(r->a - r->b) <= 1e-12 * (fabs(r->a) + fabs(r->b)) ? 1 : 2;
  if (r->kind == WG_RELATION_RATIO) return r->c == -1.0 ? 1 : 2;
  return 1;
}

/* |grad F| in (k1, k2): dF/dk1 = F_H / 2 + F_K k2 (H = (k1+k2)/2,
 * K = k1 k2), dF/dk2 likewise. */
WG__PRIV double wg__rel_grad_k(double dH, double dK, double k1, double k2) {
  return sqrt((0.5 * dH + dK * k2) * (0.5 * dH + dK * k2) +
              (0.5 * dH + dK * k1) * (0.5 * dH + dK * k1));
}

WGDEF double wg_relation_distance(const wg_relation *r, double k1,
                                  double k2) {
  double dH, dK, f = wg_relation_eval(r, 0.5 * (k1 + k2), k1 * k2, &dH, &dK);
  double g = wg__rel_grad_k(dH, dK, k1, k2);
  if (f == 0.0) return 0.0;
  if (g > 0.0 && wg__isfinite(f / g)) return fabs(f / g);
  return wg__rel_degree(r) == 2 ? sqrt(fabs(f)) : fabs(f);
}

WGDEF wg_status wg_relation_check(const wg_relation *r, wg_error *err) {
  if (!r)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "relation: NULL relation");
  if ((int)r->kind <= (int)WG_RELATION_NONE ||
      (int)r->kind > (int)WG_RELATION_CALLBACK)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "relation: unknown kind %d", (int)r->kind);
  if (!wg__isfinite(r->a) || !wg__isfinite(r->b) || !wg__isfinite(r->c))
    return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, -1,
                    "relation: coefficient a, b or c is NaN or infinite");
  if (r->kind == WG_RELATION_CALLBACK && !r->fn)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "relation: callback relation without a function");
  if ((r->kind == WG_RELATION_HK || r->kind == WG_RELATION_LINEAR) &&
      r->a == 0.0 && r->b == 0.0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "relation: a = b = 0 leaves no curvature term");
  if (r->kind == WG_RELATION_RATIO && r->c == 1.0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "relation: ratio 1 (k1 = k2 everywhere) is a sphere or "
                    "a plane: use cmc");
  return WG_OK;
}

/* Numbers after "name:", comma-separated; *count of them, at most 3. */
WG__PRIV wg_status wg__rel_numbers(const char *s, double *v, int *count,
                                   wg_error *err) {
  *count = 0;
  while (*s) {
    const char *e = s;
    wg_status st;
    while (*e && *e != ',') e++;
    if (*count == 3)
      return wg__fail(err, WG_ERR_PARSE, NULL, 0, -1,
                      "relation: more than 3 values");
    st = wg_parse_double(s, (size_t)(e - s), v + *count);
    if (st != WG_OK)
      return wg__fail(err, st == WG_ERR_NONFINITE ? st : WG_ERR_PARSE, NULL,
                      0, *count, "relation: value %d ('%.*s') is not a "
                      "finite number", *count + 1, (int)(e - s), s);
    (*count)++;
    s = *e ? e + 1 : e;
    if (*e && !*s)
      return wg__fail(err, WG_ERR_PARSE, NULL, 0, -1,
                      "relation: trailing comma");
  }
  return WG_OK;
}

typedef struct wg__rel_name {
  const char *name;
  wg_relation_kind kind;
  int nvalues; /* values the spec carries when complete */
} wg__rel_name;

WGDEF wg_status wg_relation_parse(const char *spec, wg_relation *out,
                                  int *missing, wg_error *err) {
  static const wg__rel_name names[] = {
      {"minimal", WG_RELATION_MINIMAL, 0}, {"cmc", WG_RELATION_CMC, 1},
      {"gauss", WG_RELATION_GAUSS, 1},     {"hk", WG_RELATION_HK, 3},
      {"linear", WG_RELATION_LINEAR, 3},   {"ratio", WG_RELATION_RATIO, 1},
      {"tube", WG_RELATION_TUBE, 1}};
  double v[3] = {0, 0, 0};
  const char *colon;
  size_t len;
  int k, n = 0, miss = 0;
  wg_status st;
  wg__clear_error(err);
  if (!spec || !out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "relation: NULL spec or output");
  colon = strchr(spec, ':');
  len = colon ? (size_t)(colon - spec) : strlen(spec);
  if ((len == 4 && !strncmp(spec, "snet", 4)) ||
      (len == 8 && !strncmp(spec, "emergent", 8)))
    return wg__fail(err, WG_ERR_UNSUPPORTED, NULL, 0, -1,
                    len == 4 ? "relation: 'snet' is not an F(H, K): S-nets "
                               "are wg_snet_design's (wg weingarten "
                               "--relation snet)"
                             : "relation: 'emergent' is found, not given: "
                               "wg_emergent_design (wg weingarten "
                               "--relation emergent)");
  for (k = 0; k < (int)(sizeof names / sizeof names[0]); k++)
    if (strlen(names[k].name) == len && !strncmp(spec, names[k].name, len))
      break;
  if (k == (int)(sizeof names / sizeof names[0]))
    return wg__fail(err, WG_ERR_PARSE, NULL, 0, -1,
                    "relation: unknown relation '%.*s' (minimal, cmc, gauss, "
                    "hk, linear, ratio, tube)", (int)len, spec);
  if (colon) {
    st = wg__rel_numbers(colon + 1, v, &n, err);
    if (st != WG_OK) return st;
  }
  if (n != 0 && n != names[k].nvalues)
    return wg__fail(err, WG_ERR_PARSE, NULL, 0, -1,
                    "relation: %s takes %d value(s), got %d", names[k].name,
                    names[k].nvalues, n);
  if (n == 0 && names[k].nvalues > 0) {
    if (!missing || names[k].kind == WG_RELATION_HK)
      return wg__fail(err, WG_ERR_PARSE, NULL, 0, -1,
                      "relation: %s needs its value(s) here", names[k].name);
    miss = names[k].nvalues == 3 ? 7 : WG_RELATION_MISSING_C;
  }
  memset(out, 0, sizeof *out);
  out->kind = names[k].kind;
  if (names[k].nvalues == 3) {
    out->a = v[0];
    out->b = v[1];
    out->c = v[2];
  } else {
    out->c = v[0];
  }
  if (missing) *missing = miss;
  if (miss) return WG_OK; /* checked once filled */
  return wg_relation_check(out, err);
}

WGDEF int wg_relation_format(const wg_relation *r, char *buf, size_t size) {
  char tmp[160];
  int n;
  if (!r) return 0;
  switch (r->kind) {
  case WG_RELATION_MINIMAL: n = snprintf(tmp, sizeof tmp, "minimal"); break;
  case WG_RELATION_CMC: n = snprintf(tmp, sizeof tmp, "cmc:%.17g", r->c); break;
  case WG_RELATION_GAUSS:
    n = snprintf(tmp, sizeof tmp, "gauss:%.17g", r->c);
    break;
  case WG_RELATION_HK:
  case WG_RELATION_LINEAR:
    n = snprintf(tmp, sizeof tmp, "%s:%.17g,%.17g,%.17g",
                 r->kind == WG_RELATION_HK ? "hk" : "linear", r->a, r->b,
                 r->c);
    break;
  case WG_RELATION_RATIO:
    n = snprintf(tmp, sizeof tmp, "ratio:%.17g", r->c);
    break;
  case WG_RELATION_TUBE: n = snprintf(tmp, sizeof tmp, "tube:%.17g", r->c); break;
  case WG_RELATION_CALLBACK: n = snprintf(tmp, sizeof tmp, "callback"); break;
  default: n = snprintf(tmp, sizeof tmp, "none"); break;
  }
  if (buf && size > 0) {
    size_t c = (size_t)n < size - 1 ? (size_t)n : size - 1;
    memcpy(buf, tmp, c);
    buf[c] = '\0';
  }
  return n;
}

/* Mean and 2x2 covariance of the pairs; the principal axes (Golub & Van
 * Loan 8.5: the symmetric 2x2 eigenproblem by one rotation). e_major,
 * e_minor unit; lam[0] >= lam[1]. With origin != 0 the second moments are
 * about 0 instead of the mean (a line through the origin). */
WG__PRIV void wg__pairs_axes(const double *x, const double *y, int n,
                             int origin, double *mean, double *e_major,
                             double *e_minor, double *lam) {
  double mx = 0, my = 0, sxx = 0, sxy = 0, syy = 0, tr, det, disc, th;
  int i;
  for (i = 0; !origin && i < n; i++) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  for (i = 0; i < n; i++) {
    double dx = x[i] - mx, dy = y[i] - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  sxx /= n;
  sxy /= n;
  syy /= n;
  tr = sxx + syy;
  det = sxx * syy - sxy * sxy;
  disc = sqrt(fmax(0.25 * tr * tr - det, 0.0));
  lam[0] = 0.5 * tr + disc;
  lam[1] = fmax(0.5 * tr - disc, 0.0);
  th = 0.5 * atan2(2.0 * sxy, sxx - syy); /* angle of the major axis */
  e_major[0] = cos(th);
  e_major[1] = sin(th);
  e_minor[0] = -e_major[1];
  e_minor[1] = e_major[0];
  mean[0] = mx;
  mean[1] = my;
}

WGDEF wg_status wg_relation_fill(wg_relation *r, int missing,
                                 const double *k1, const double *k2, int n,
                                 wg_error *err) {
  double mean[2], ea[2], eb[2], lam[2], s1 = 0, s2 = 0, q1 = 0, q2 = 0;
  int i;
  if (!r || (missing && (!k1 || !k2)))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "relation: NULL relation or curvature");
  if (!missing) return wg_relation_check(r, err);
  if (n < 2)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "relation: %d curvature pairs cannot fill a value", n);
  for (i = 0; i < n; i++) {
    double H = 0.5 * (k1[i] + k2[i]), K = k1[i] * k2[i];
    s1 += H;
    s2 += K;
    q1 += k1[i];
    q2 += k2[i];
  }
  switch (r->kind) {
  case WG_RELATION_CMC: r->c = s1 / n; break;
  case WG_RELATION_GAUSS: r->c = s2 / n; break;
  case WG_RELATION_LINEAR:
    if (missing & (WG_RELATION_MISSING_A | WG_RELATION_MISSING_B)) {
      /* total least squares: the normal is the minor axis */
      wg__pairs_axes(k1, k2, n, 0, mean, ea, eb, lam);
      if (eb[0] < 0 || (eb[0] == 0 && eb[1] < 0)) {
        eb[0] = -eb[0];
        eb[1] = -eb[1];
      }
      r->a = eb[0];
      r->b = eb[1];
    }
    r->c = (r->a * q1 + r->b * q2) / n;
    break;
  case WG_RELATION_RATIO:
    wg__pairs_axes(k1, k2, n, 1, mean, ea, eb, lam);
    if (!(fabs(ea[1]) > 1e-12 * fabs(ea[0])))
      return wg__fail(err, WG_ERR_SINGULAR, NULL, 0, -1,
                      "relation: k2 is 0 along the pairs: no ratio k1/k2");
    r->c = ea[0] / ea[1];
    break;
  case WG_RELATION_TUBE: {
    double v1 = 0, v2 = 0;
    for (i = 0; i < n; i++) {
      v1 += (k1[i] - q1 / n) * (k1[i] - q1 / n);
      v2 += (k2[i] - q2 / n) * (k2[i] - q2 / n);
    }
    r->c = v1 <= v2 ? q1 / n : q2 / n;
    break;
  }
  default:
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "relation: %s values cannot be filled from a mesh",
                    r->kind == WG_RELATION_HK ? "hk" : "this relation's");
  }
  return wg_relation_check(r, err);
}

/* ---- measurement ---------------------------------------------------------- */

/* The q-quantile (0..1) of v[0..n), sorting v in place. */
WG__PRIV double wg__quantile_sort(double *v, int n, double q) {
  double pos;
  int i;
  if (n <= 0) return 0.0;
  qsort(v, (size_t)n, sizeof(double), wg__dcmp);
  pos = q * (n - 1);
  i = (int)pos;
  if (i >= n - 1) return v[n - 1];
  return v[i] + (pos - i) * (v[i + 1] - v[i]);
}

/* Least-squares polynomial w = sum c_j (s/ss)^j of degree deg <= 3 (s
 * scaled by ss for conditioning); 0 when the normal matrix is singular. */
WG__PRIV int wg__poly_fit(const double *s, const double *w, int n, int deg,
                          double ss, double *c) {
  double A[16], b[4];
  int i, j, k, p = deg + 1;
  memset(A, 0, sizeof A);
  memset(b, 0, sizeof b);
  for (i = 0; i < n; i++) {
    double t = s[i] / ss, pw[7];
    pw[0] = 1.0;
    for (k = 1; k < 2 * p - 1; k++) pw[k] = pw[k - 1] * t;
    for (j = 0; j < p; j++) {
      b[j] += w[i] * pw[j];
      for (k = 0; k < p; k++) A[j * p + k] += pw[j + k];
    }
  }
  for (j = 0; j < 4; j++) c[j] = 0.0;
  if (!wg__chol_solve(A, b, p)) return 0;
  for (j = 0; j < p; j++) c[j] = b[j];
  return 1;
}

WG__PRIV double wg__poly_val(const double *c, double t) {
  return ((c[3] * t + c[2]) * t + c[1]) * t + c[0];
}
WG__PRIV double wg__poly_der(const double *c, double t) {
  return (3.0 * c[3] * t + 2.0 * c[2]) * t + c[1];
}

/* Arc length of the graph of the fitted polynomial from s = 0 to s (in
 * units of s; the polynomial takes t = s / ss): composite Simpson, 16
 * panels (the integrand sqrt(1 + p'^2) is smooth). */
WG__PRIV double wg__poly_arc(const double *c, double ss, double s) {
  double h = s / 16.0, sum = 0.0;
  int i;
  for (i = 0; i <= 16; i++) {
    double d = wg__poly_der(c, i * h / ss) / ss;
    double f = sqrt(1.0 + d * d);
    sum += (i == 0 || i == 16) ? f : (i % 2 ? 4.0 * f : 2.0 * f);
  }
  return sum * h / 3.0;
}

/* Relation residuals of the pairs into m (median and p90 of the distance
 * over the median |k|). tmp: n doubles. */
WG__PRIV void wg__measure_relation(const double *k1, const double *k2, int n,
                                   const wg_relation *rel, double *tmp,
                                   wg_weingarten_measure *m) {
  int i;
  double km;
  for (i = 0; i < n; i++)
    tmp[i] = sqrt(0.5 * (k1[i] * k1[i] + k2[i] * k2[i]));
  km = wg__quantile_sort(tmp, n, 0.5);
  m->k_median = km;
  if (!rel) return;
  for (i = 0; i < n; i++) tmp[i] = wg_relation_distance(rel, k1[i], k2[i]);
  m->residual = wg__quantile_sort(tmp, n, 0.5);
  m->residual_p90 = wg__quantile_sort(tmp, n, 0.9);
  if (km > 0.0) {
    m->residual /= km;
    m->residual_p90 /= km;
  }
}

/* Width, spread and curve of the pairs in their principal axes (mean, ea,
 * eb). tmp: 3n doubles. */
WG__PRIV void wg__measure_curve(const double *k1, const double *k2, int n,
                                const double *mean, const double *ea,
                                const double *eb, double *tmp,
                                wg_weingarten_measure *m) {
  double *s = tmp, *w = tmp + n, *d = tmp + 2 * n, c[4], ss = 0, sum = 0,
         sum2 = 0, lo, hi;
  int i, deg = n >= 10 ? 3 : 1;
  for (i = 0; i < n; i++) {
    double x = k1[i] - mean[0], y = k2[i] - mean[1];
    s[i] = x * ea[0] + y * ea[1];
    w[i] = x * eb[0] + y * eb[1];
    ss += s[i] * s[i];
  }
  ss = sqrt(ss / n);
  if (!(ss > 0.0)) { /* every pair in one point or on the minor axis */
    for (i = 0; i < n; i++) sum2 += w[i] * w[i];
    m->width = sqrt(sum2 / n);
    m->spread = 0.0;
    m->rho = m->width > 0.0 ? HUGE_VAL : 0.0;
    for (i = 0; i < WG_MEASURE_CURVE_POINTS; i++) {
      m->curve[2 * i] = mean[0];
      m->curve[2 * i + 1] = mean[1];
    }
    for (i = 0; i < n; i++) d[i] = fabs(w[i]);
    m->width_p90 = wg__quantile_sort(d, n, 0.9);
    return;
  }
  while (!wg__poly_fit(s, w, n, deg, ss, c) && deg > 0) deg--;
  for (i = 0; i < n; i++) {
    double t = s[i] / ss, dp = wg__poly_der(c, t) / ss;
    double di = fabs(w[i] - wg__poly_val(c, t)) / sqrt(1.0 + dp * dp);
    double a = wg__poly_arc(c, ss, s[i]);
    sum2 += di * di;
    d[i] = di;
    sum += a;
    w[i] = a; /* w now holds the arc length */
  }
  m->width = sqrt(sum2 / n);
  m->width_p90 = wg__quantile_sort(d, n, 0.9);
  sum /= n;
  sum2 = 0.0;
  for (i = 0; i < n; i++) sum2 += (w[i] - sum) * (w[i] - sum);
  m->spread = sqrt(sum2 / n);
  m->rho = m->spread > 0.0 ? m->width / m->spread : HUGE_VAL;
  lo = wg__quantile_sort(s, n, 0.05);
  hi = wg__quantile_sort(s, n, 0.95);
  for (i = 0; i < WG_MEASURE_CURVE_POINTS; i++) {
    double si = lo + (hi - lo) * i / (WG_MEASURE_CURVE_POINTS - 1);
    double wi = wg__poly_val(c, si / ss);
    m->curve[2 * i] = mean[0] + si * ea[0] + wi * eb[0];
    m->curve[2 * i + 1] = mean[1] + si * ea[1] + wi * eb[1];
  }
}

WGDEF wg_status wg_weingarten_measure_pairs(const double *k1,
                                            const double *k2, int n,
                                            const wg_relation *rel,
                                            wg_weingarten_measure *out,
                                            wg_error *err) {
  wg_allocator a;
  double mean[2], ea[2], eb[2], lam[2], *tmp;
  int i;
  wg_status st;
  wg__clear_error(err);
  if (!k1 || !k2 || !out || n < 3)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "measure: NULL arrays or fewer than 3 pairs (%d)", n);
  for (i = 0; i < n; i++)
    if (!wg__isfinite(k1[i]) || !wg__isfinite(k2[i]))
      return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, i,
                      "measure: curvature pair %d is not finite", i);
  if (rel && (st = wg_relation_check(rel, err)) != WG_OK) return st;
  wg__resolve_allocator(NULL, &a);
  tmp = WG__ALLOC(&a, double, 3 * (size_t)n);
  if (!tmp)
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                    "measure: out of memory for %d pairs", n);
  memset(out, 0, sizeof *out);
  out->vertices_used = n;
  wg__pairs_axes(k1, k2, n, 0, mean, ea, eb, lam);
  if (eb[0] < 0 || (eb[0] == 0 && eb[1] < 0)) {
    eb[0] = -eb[0];
    eb[1] = -eb[1];
  }
  out->linear[0] = eb[0];
  out->linear[1] = eb[1];
  out->linear[2] = eb[0] * mean[0] + eb[1] * mean[1];
  out->linear_width = sqrt(lam[1]);
  wg__measure_curve(k1, k2, n, mean, ea, eb, tmp, out);
  wg__measure_relation(k1, k2, n, rel, tmp, out);
  wg__free(&a, tmp);
  return WG_OK;
}

/* Multi-source breadth-first search over "shares a face" from the
 * boundary vertices, on a vertex -> faces table. */
WG__PRIV wg_status wg__boundary_distance(const wg_mesh *m, int *dist,
                                         wg_allocator a, wg_error *err) {
  int *off, *vf, *queue, v, f, h, head = 0, tail = 0, nv, nf;
  nv = m->num_vertices;
  nf = m->num_faces;
  off = WG__CALLOC(&a, int, (size_t)nv + 1);
  vf = WG__ALLOC(&a, int, (size_t)m->num_halfedges);
  queue = WG__ALLOC(&a, int, (size_t)nv);
  if (!off || !vf || !queue) {
    wg__free(&a, off);
    wg__free(&a, vf);
    wg__free(&a, queue);
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                    "boundary distance: out of memory");
  }
  for (h = 0; h < m->num_halfedges; h++) off[m->face_vertices[h] + 1]++;
  for (v = 0; v < nv; v++) off[v + 1] += off[v];
  for (f = 0; f < nf; f++)
    for (h = m->face_offsets[f]; h < m->face_offsets[f + 1]; h++)
      vf[off[m->face_vertices[h]]++] = f;
  for (v = nv; v > 0; v--) off[v] = off[v - 1];
  off[0] = 0;
  for (v = 0; v < nv; v++) {
    dist[v] = m->vertex_halfedge[v] < 0 ? -1 : INT_MAX;
    if (dist[v] == INT_MAX && wg_mesh_vertex_is_boundary(m, v)) {
      dist[v] = 0;
      queue[tail++] = v;
    }
  }
  while (head < tail) {
    int u = queue[head++], k;
    for (k = off[u]; k < off[u + 1]; k++)
      for (h = m->face_offsets[vf[k]]; h < m->face_offsets[vf[k] + 1]; h++) {
        int w = m->face_vertices[h];
        if (dist[w] == INT_MAX) {
          dist[w] = dist[u] + 1;
          queue[tail++] = w;
        }
      }
  }
  wg__free(&a, off);
  wg__free(&a, vf);
  wg__free(&a, queue);
  return WG_OK;
}

WGDEF wg_status wg_mesh_boundary_distance(const wg_mesh *m, int *dist,
                                          wg_error *err) {
  if (!m || !dist)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "boundary distance: NULL mesh or output");
  return wg__boundary_distance(m, dist, m->allocator, err);
}

WGDEF wg_status wg_weingarten_measure_mesh(const wg_mesh *m,
                                           const wg_curvature_options *o,
                                           int min_rings,
                                           const wg_relation *rel,
                                           wg_weingarten_measure *out,
                                           wg_error *err) {
  wg_curvature *c = NULL;
  wg_allocator a;
  double *k1, *k2;
  int *dist, v, n = 0;
  wg_status st;
  wg__clear_error(err);
  if (!m || !out || min_rings < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "measure: NULL mesh or output, or negative min_rings");
  if (!min_rings) min_rings = 2;
  a = m->allocator;
  st = wg_curvature_vertices(m, o, &c, err);
  if (st != WG_OK) return st;
  k1 = WG__ALLOC(&a, double, (size_t)m->num_vertices);
  k2 = WG__ALLOC(&a, double, (size_t)m->num_vertices);
  dist = WG__ALLOC(&a, int, (size_t)m->num_vertices);
  if (!k1 || !k2 || !dist) {
    st = wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "measure: out of memory");
  } else if ((st = wg_mesh_boundary_distance(m, dist, err)) == WG_OK) {
    for (v = 0; v < m->num_vertices; v++)
      if (dist[v] >= min_rings) {
        k1[n] = c->k1[v];
        k2[n++] = c->k2[v];
      }
    if (n < 3)
      st = wg__fail(err, WG_ERR_EMPTY, NULL, 0, -1,
                    "measure: only %d vertices are %d rings from the "
                    "boundary (3 needed)", n, min_rings);
    else
      st = wg_weingarten_measure_pairs(k1, k2, n, rel, out, err);
  }
  wg__free(&a, k1);
  wg__free(&a, k2);
  wg__free(&a, dist);
  wg_curvature_free(c);
  return st;
}

/* ---- layout-free design: the jet of a neighbourhood ----------------------- */

#define WG__WD_MAXS 96 /* samples of one relation neighbourhood */
#define WG__WD_CLOSE_PER_DIAG 50.0 /* closeness length = diagonal / 50 */

/* The least-squares jet z ~ sum_j c_j phi_j(X, Y) through the centre
 * (Cazals & Pouget 2005; the basis without a constant, X = s u, Y = s v
 * scaled so the columns are of order one; the fit is independent of s). */
typedef struct wg__wd_fit {
  int k, p;
  double s;
  double A[WG__WD_MAXS * 9]; /* k x p, row-major */
  double G[81];              /* A^T A */
  double c[9];
  double jet[5];             /* fx, fy, fxx, fxy, fyy in (u, v) */
} wg__wd_fit;

/* Basis phi(X, Y) (p = 5: degree 2, 9: degree 3) and, with du/dv, its
 * derivatives in X and Y. */
WG__PRIV void wg__wd_basis(double X, double Y, int p, double *phi,
                           double *dX, double *dY) {
  phi[0] = X; phi[1] = Y; phi[2] = X * X; phi[3] = X * Y; phi[4] = Y * Y;
  if (p == 9) {
    phi[5] = X * X * X; phi[6] = X * X * Y; phi[7] = X * Y * Y;
    phi[8] = Y * Y * Y;
  }
  if (!dX) return;
  dX[0] = 1; dX[1] = 0; dX[2] = 2 * X; dX[3] = Y; dX[4] = 0;
  dY[0] = 0; dY[1] = 1; dY[2] = 0; dY[3] = X; dY[4] = 2 * Y;
  if (p == 9) {
    dX[5] = 3 * X * X; dX[6] = 2 * X * Y; dX[7] = Y * Y; dX[8] = 0;
    dY[5] = 0; dY[6] = X * X; dY[7] = 2 * X * Y; dY[8] = 3 * Y * Y;
  }
}

/* Fit to samples (u, v, z) (3 per sample); 0 when the normal matrix is
 * not positive definite. */
WG__PRIV int wg__wd_fit_jet(const double *uvz, int k, int p, wg__wd_fit *f) {
  double r2 = 0.0, L[81], b[9];
  int i, j, l;
  f->k = k;
  f->p = p;
  for (i = 0; i < k; i++)
    r2 += uvz[3 * i] * uvz[3 * i] + uvz[3 * i + 1] * uvz[3 * i + 1];
  if (!(r2 > 0.0)) return 0;
  f->s = 1.0 / sqrt(r2 / k);
  memset(f->G, 0, sizeof f->G);
  memset(b, 0, sizeof b);
  for (i = 0; i < k; i++) {
    double *a = f->A + (size_t)i * p;
    wg__wd_basis(f->s * uvz[3 * i], f->s * uvz[3 * i + 1], p, a, NULL, NULL);
    for (j = 0; j < p; j++) {
      b[j] += a[j] * uvz[3 * i + 2];
      for (l = 0; l <= j; l++) f->G[j * p + l] += a[j] * a[l];
    }
  }
  for (j = 0; j < p; j++)
    for (l = 0; l < j; l++) f->G[l * p + j] = f->G[j * p + l];
  memcpy(L, f->G, sizeof(double) * (size_t)(p * p));
  if (!wg__chol_solve(L, b, p)) return 0;
  memcpy(f->c, b, sizeof(double) * (size_t)p);
  f->jet[0] = f->s * b[0];
  f->jet[1] = f->s * b[1];
  f->jet[2] = 2.0 * f->s * f->s * b[2];
  f->jet[3] = f->s * f->s * b[3];
  f->jet[4] = 2.0 * f->s * f->s * b[4];
  return 1;
}

/* H and K of the graph z = f(u, v) at 0 from its jet (do Carmo 3-3, as
 * the curvature section: H = -((1+q^2) f_uu - 2pq f_uv + (1+p^2) f_vv) /
 * (2 w^3), K = (f_uu f_vv - f_uv^2) / w^4, w^2 = 1 + p^2 + q^2; the minus:
 * positive where the surface bends away from the normal), and with gH, gK
 * their gradients in the jet. */
WG__PRIV void wg__wd_hk(const double *jet, double *H, double *K, double *gH,
                        double *gK) {
  double p = jet[0], q = jet[1], fuu = jet[2], fuv = jet[3], fvv = jet[4];
  double w2 = 1.0 + p * p + q * q, w = sqrt(w2), w3 = w2 * w, w4 = w2 * w2;
  double N = (1.0 + q * q) * fuu - 2.0 * p * q * fuv + (1.0 + p * p) * fvv;
  double D = fuu * fvv - fuv * fuv;
  *H = -N / (2.0 * w3);
  *K = D / w4;
  if (!gH) return;
  gH[0] = -(-2.0 * q * fuv + 2.0 * p * fvv) / (2.0 * w3) +
          3.0 * p * N / (2.0 * w3 * w2);
  gH[1] = -(2.0 * q * fuu - 2.0 * p * fuv) / (2.0 * w3) +
          3.0 * q * N / (2.0 * w3 * w2);
  gH[2] = -(1.0 + q * q) / (2.0 * w3);
  gH[3] = 2.0 * p * q / (2.0 * w3);
  gH[4] = -(1.0 + p * p) / (2.0 * w3);
  gK[0] = -4.0 * p * D / (w4 * w2);
  gK[1] = -4.0 * q * D / (w4 * w2);
  gK[2] = fvv / w4;
  gK[3] = -2.0 * fuv / w4;
  gK[4] = fuu / w4;
}

/* Derivatives of a function r(jet) of the fit with respect to every
 * sample's u, v, z, given g = dr/djet. The fit c = G^-1 A^T z: with
 * beta = dr/dc and gamma = G^-1 beta (one solve),
 *   dr/dz_i = gamma . a_i,
 *   dr/du_i = e_i gamma . a_i,u - (gamma . a_i)(a_i,u . c),
 * e_i = z_i - a_i . c the sample's fit residual and a_i,u the row's
 * derivative (the derivative of a least-squares solution, Golub & Pereyra,
 * SIAM J. Numer. Anal. 10(2), 1973). out: 3 per sample (u, v, z). */
WG__PRIV int wg__wd_fit_deriv(const wg__wd_fit *f, const double *uvz,
                              const double *g, double *out) {
  double beta[9], L[81], s = f->s;
  int i, j, p = f->p;
  memset(beta, 0, sizeof beta);
  beta[0] = s * g[0];
  beta[1] = s * g[1];
  beta[2] = 2.0 * s * s * g[2];
  beta[3] = s * s * g[3];
  beta[4] = 2.0 * s * s * g[4];
  memcpy(L, f->G, sizeof(double) * (size_t)(p * p));
  if (!wg__chol_solve(L, beta, p)) return 0; /* beta is gamma now */
  for (i = 0; i < f->k; i++) {
    const double *a = f->A + (size_t)i * p;
    double phi[9], dX[9], dY[9], ga = 0, gx = 0, gy = 0, ac = 0, xc = 0,
           yc = 0, e;
    wg__wd_basis(s * uvz[3 * i], s * uvz[3 * i + 1], p, phi, dX, dY);
    for (j = 0; j < p; j++) {
      ga += beta[j] * a[j];
      gx += beta[j] * dX[j];
      gy += beta[j] * dY[j];
      ac += a[j] * f->c[j];
      xc += dX[j] * f->c[j];
      yc += dY[j] * f->c[j];
    }
    e = uvz[3 * i + 2] - ac;
    out[3 * i] = s * (e * gx - ga * xc);
    out[3 * i + 1] = s * (e * gy - ga * yc);
    out[3 * i + 2] = ga;
  }
  return 1;
}

/* ---- layout-free design: the problem --------------------------------------- */

typedef struct wg__wd_ref {
  struct wg_design *d;
  int i; /* relation vertex / closeness vertex / handle index */
} wg__wd_ref;

struct wg_design {
  wg_allocator a;
  wg_design_options o;
  wg_relation rel;
  const wg_mesh *mesh_in; /* not kept: only during create */
  int nv, nf;
  int *face_offsets, *face_vertices;
  double *x, *x0, *n0, *xin, *nin, *t; /* 3nv, 3nv, 3nv, 3nv, 3nv, nv */
  unsigned char *fixed;                /* nv */
  unsigned char *has_rel;              /* nv: carries a relation residual */
  int nrel, nprim, *rel_v, *rel_p, *nb_off, *nb; /* relation neighbourhoods:
                                  nb[nb_off[i]] the centre; entries from
                                  nprim on: the cross-check estimator */
  int ntri, *tri;                      /* fairness triples a, v, b */
  int nclose, *close_v;
  int nsoft, *soft_v;
  double *soft_target, *soft_weight;
  wg__wd_ref *refs;                    /* nrel + nclose + nsoft */
  wg_lm_block *blocks;
  int nblocks;
  wg_lm_problem prob;
  wg_lm_solver *solver;
  double ell, diag, kappa, fscale;     /* scales */
  double rel_scale, fair_scale, close_scale, bclose_scale, soft_scale;
  double smooth_scale;
  wg__bend_project proj;
};

/* x_j = x0_j + t_j n0_j. */
WG__PRIV void wg__wd_point(const wg_design *d, int v, double t, double *x) {
  x[0] = d->x0[3 * v] + t * d->n0[3 * v];
  x[1] = d->x0[3 * v + 1] + t * d->n0[3 * v + 1];
  x[2] = d->x0[3 * v + 2] + t * d->n0[3 * v + 2];
}

/* Samples (u, v, z) of relation vertex i in the frame (t1, t2, n0) of its
 * centre, for offsets tb (in the neighbourhood's order); fr gets the frame. */
WG__PRIV int wg__wd_samples(const wg_design *d, int i, const double *tb,
                            double *uvz, double *fr) {
  const int *vs = d->nb + d->nb_off[i];
  int k = d->nb_off[i + 1] - d->nb_off[i], j;
  double o[3];
  wg__curv_frame(d->n0 + 3 * vs[0], fr);
  wg__wd_point(d, vs[0], tb[0], o);
  for (j = 1; j < k; j++) {
    double q[3], e[3];
    wg__wd_point(d, vs[j], tb[j], q);
    wg__sub3(e, q, o);
    uvz[3 * (j - 1)] = wg__dot3(e, fr);
    uvz[3 * (j - 1) + 1] = wg__dot3(e, fr + 3);
    uvz[3 * (j - 1) + 2] = wg__dot3(e, fr + 6);
  }
  return k - 1;
}

/* Relation residual w_F F(H, K) / F_scale at relation vertex i; with jac
 * its exact gradient in the offsets (wg__wd_fit_deriv, chained through
 * d(u, v, z)_j / dt_j = (t1, t2, n) . n0_j, and the centre moving every
 * sample by -n0_c = (0, 0, -1) in its own frame). */
WG__PRIV int wg__wd_eval_rel(const double *tb, double *r, double *jac,
                             void *user) {
  const wg__wd_ref *ref = (const wg__wd_ref *)user;
  const wg_design *d = ref->d;
  const int *vs = d->nb + d->nb_off[ref->i];
  double uvz[3 * WG__WD_MAXS], du[3 * WG__WD_MAXS], fr[9], H, K, gH[5],
         gK[5], g[5], FH, FK, F;
  double sc = d->rel_scale * (ref->i < d->nprim ? 1.0 : d->o.cross_weight);
  wg__wd_fit fit;
  int k = wg__wd_samples(d, ref->i, tb, uvz, fr), j;
  if (!wg__wd_fit_jet(uvz, k, d->rel_p[ref->i], &fit)) return 1;
  wg__wd_hk(fit.jet, &H, &K, gH, gK);
  F = wg_relation_eval(&d->rel, H, K, &FH, &FK);
  r[0] = sc * F;
  if (!wg__isfinite(r[0])) return 1;
  if (!jac) return 0;
  for (j = 0; j < 5; j++) g[j] = sc * (FH * gH[j] + FK * gK[j]);
  if (!wg__wd_fit_deriv(&fit, uvz, g, du)) return 1;
  jac[0] = 0.0;
  for (j = 1; j <= k; j++) {
    const double *nj = d->n0 + 3 * vs[j];
    jac[j] = du[3 * (j - 1)] * wg__dot3(fr, nj) +
             du[3 * (j - 1) + 1] * wg__dot3(fr + 3, nj) +
             du[3 * (j - 1) + 2] * wg__dot3(fr + 6, nj);
    jac[0] -= du[3 * (j - 1) + 2];
  }
  return 0;
}

/* Fairness w (x_a - 2 x_v + x_b) / l along a polyline (as the isometry
 * section's, on offsets). */
WG__PRIV int wg__wd_eval_fair(const double *tb, double *r, double *jac,
                              void *user) {
  const wg__wd_ref *ref = (const wg__wd_ref *)user;
  const wg_design *d = ref->d;
  const int *tri = d->tri + 3 * ref->i;
  double xa[3], xv[3], xb[3], s = d->fair_scale;
  int k;
  wg__wd_point(d, tri[0], tb[0], xa);
  wg__wd_point(d, tri[1], tb[1], xv);
  wg__wd_point(d, tri[2], tb[2], xb);
  for (k = 0; k < 3; k++) r[k] = s * (xa[k] - 2.0 * xv[k] + xb[k]);
  if (jac)
    for (k = 0; k < 3; k++) {
      jac[3 * k] = s * d->n0[3 * tri[0] + k];
      jac[3 * k + 1] = -2.0 * s * d->n0[3 * tri[1] + k];
      jac[3 * k + 2] = s * d->n0[3 * tri[2] + k];
    }
  if (d->smooth_scale > 0) {
    /* smoothness of the displacement from the input along the polyline */
    double q = d->smooth_scale;
    const double *pa = d->xin + 3 * tri[0], *pv = d->xin + 3 * tri[1],
                 *pb = d->xin + 3 * tri[2];
    for (k = 0; k < 3; k++)
      r[3 + k] = q * ((xa[k] - pa[k]) - 2.0 * (xv[k] - pv[k]) + (xb[k] - pb[k]));
    if (jac)
      for (k = 0; k < 3; k++) {
        jac[9 + 3 * k] = q * d->n0[3 * tri[0] + k];
        jac[9 + 3 * k + 1] = -2.0 * q * d->n0[3 * tri[1] + k];
        jac[9 + 3 * k + 2] = q * d->n0[3 * tri[2] + k];
      }
  }
  return 0;
}

/* Closeness to the input's tangent plane at the vertex's input point. */
WG__PRIV int wg__wd_eval_plane(const double *tb, double *r, double *jac,
                               void *user) {
  const wg__wd_ref *ref = (const wg__wd_ref *)user;
  const wg_design *d = ref->d;
  int v = d->close_v[ref->i];
  double x[3], e[3];
  wg__wd_point(d, v, tb[0], x);
  wg__sub3(e, x, d->xin + 3 * v);
  double s = d->has_rel[v] ? d->close_scale : d->bclose_scale;
  r[0] = s * wg__dot3(d->nin + 3 * v, e);
  if (jac) jac[0] = s * wg__dot3(d->nin + 3 * v, d->n0 + 3 * v);
  return 0;
}

/* Closeness to the caller's projection (finite differences). */
WG__PRIV int wg__wd_eval_project(const double *tb, double *r, double *jac,
                                 void *user) {
  const wg__wd_ref *ref = (const wg__wd_ref *)user;
  const wg_design *d = ref->d;
  int v = d->close_v[ref->i], k, st;
  double x[3];
  (void)jac;
  wg__wd_point(d, v, tb[0], x);
  st = wg__bend_eval_project(x, r, NULL, (void *)&d->proj);
  if (!d->has_rel[v])
    for (k = 0; k < 3; k++) r[k] *= d->bclose_scale / d->close_scale;
  return st;
}

/* A soft handle w_h (x - target) / l. */
WG__PRIV int wg__wd_eval_soft(const double *tb, double *r, double *jac,
                              void *user) {
  const wg__wd_ref *ref = (const wg__wd_ref *)user;
  const wg_design *d = ref->d;
  int v = d->soft_v[ref->i], k;
  double x[3], s = d->soft_scale * d->soft_weight[ref->i];
  wg__wd_point(d, v, tb[0], x);
  for (k = 0; k < 3; k++) {
    r[k] = s * (x[k] - d->soft_target[3 * ref->i + k]);
    if (jac) jac[k] = s * d->n0[3 * v + k];
  }
  return 0;
}

/* Unit corner-weighted normals (the curvature section's initial normal:
 * (next - v) x (prev - v) summed over the corners at v); a zero normal
 * where the faces around v are degenerate. */
WG__PRIV void wg__wd_normals(const wg_design *d, const double *X, double *N) {
  int f, h;
  memset(N, 0, sizeof(double) * 3 * (size_t)d->nv);
  for (f = 0; f < d->nf; f++) {
    int b = d->face_offsets[f], n = d->face_offsets[f + 1] - b;
    for (h = 0; h < n; h++) {
      int v = d->face_vertices[b + h];
      int vn = d->face_vertices[b + (h + 1) % n];
      int vp = d->face_vertices[b + (h + n - 1) % n];
      double e1[3], e2[3], c[3];
      wg__sub3(e1, X + 3 * vn, X + 3 * v);
      wg__sub3(e2, X + 3 * vp, X + 3 * v);
      wg__cross3(c, e1, e2);
      N[3 * v] += c[0];
      N[3 * v + 1] += c[1];
      N[3 * v + 2] += c[2];
    }
  }
  for (f = 0; f < d->nv; f++) {
    double l = wg__norm3(N + 3 * f);
    if (l > 0.0) {
      N[3 * f] /= l;
      N[3 * f + 1] /= l;
      N[3 * f + 2] /= l;
    }
  }
}

/* Start a round at the current positions: x0 = x, n0 = their normals,
 * t = 0. */
WG__PRIV void wg__wd_rebase(wg_design *d) {
  memcpy(d->x0, d->x, sizeof(double) * 3 * (size_t)d->nv);
  wg__wd_normals(d, d->x, d->n0);
  memset(d->t, 0, sizeof(double) * (size_t)d->nv);
}

/* x = x0 + t n0 after a round. */
WG__PRIV void wg__wd_apply(wg_design *d) {
  int v;
  for (v = 0; v < d->nv; v++) wg__wd_point(d, v, d->t[v], d->x + 3 * v);
}

/* H and K of design-estimator entry i at offsets t; 0 when its fit is
 * not well posed there. */
WG__PRIV int wg__wd_entry_hk(const wg_design *d, const double *t, int i,
                             double *H, double *K) {
  double tb[WG__WD_MAXS + 1], uvz[3 * WG__WD_MAXS], fr[9];
  wg__wd_fit fit;
  int j, k = d->nb_off[i + 1] - d->nb_off[i];
  for (j = 0; j < k; j++) tb[j] = t[d->nb[d->nb_off[i] + j]];
  k = wg__wd_samples(d, i, tb, uvz, fr);
  if (!wg__wd_fit_jet(uvz, k, d->rel_p[i], &fit)) return 0;
  wg__wd_hk(fit.jet, H, K, NULL, NULL);
  return 1;
}

WGDEF int wg_design_vertex_curvature(const wg_design *d, const double *t,
                                     int v, double *H, double *K) {
  int lo = 0, hi, i = 0;
  if (!d || !t || v < 0 || v >= d->nv) return 0;
  hi = d->nprim - 1;
  while (lo <= hi) { /* rel_v is increasing */
    i = (lo + hi) / 2;
    if (d->rel_v[i] == v) break;
    if (d->rel_v[i] < v) lo = i + 1; else hi = i - 1;
  }
  return lo <= hi && wg__wd_entry_hk(d, t, i, H, K);
}

/* (H, K) of every design-estimator entry whose fit is well posed at t,
 * two per entry into hk; returns how many. */
WG__PRIV int wg__wd_all_hk(const wg_design *d, const double *t, double *hk) {
  int i, n = 0;
  for (i = 0; i < d->nprim; i++)
    n += wg__wd_entry_hk(d, t, i, hk + 2 * n, hk + 2 * n + 1);
  return n;
}

/* Median relation distance over median |k| of n pairs hk (H, K); kappa
 * (may be NULL) gets the median |k| = sqrt(2H^2 - K). tmp: n doubles. */
WG__PRIV double wg__wd_residual(const wg_design *d, const double *hk, int n,
                                double *tmp, double *kappa) {
  double km, dm;
  int i;
  for (i = 0; i < n; i++)
    tmp[i] = sqrt(fmax(2.0 * hk[2 * i] * hk[2 * i] - hk[2 * i + 1], 0.0));
  km = wg__quantile_sort(tmp, n, 0.5);
  if (kappa) *kappa = km;
  for (i = 0; i < n; i++) {
    double H = hk[2 * i], r = sqrt(fmax(H * H - hk[2 * i + 1], 0.0));
    tmp[i] = wg_relation_distance(&d->rel, H + r, H - r);
  }
  dm = wg__quantile_sort(tmp, n, 0.5);
  return km > 0.0 ? dm / km : dm;
}

/* The one place the design options are decided. */
WG__PRIV wg_status wg__design_resolve_options(const wg_design_options *in,
                                              wg_design_options *o,
                                              wg_allocator *a,
                                              wg_error *err) {
  wg_design_options z;
  memset(&z, 0, sizeof z);
  *o = in ? *in : z;
  if (!wg__resolve_allocator(&o->allocator, a))
    return wg__fail_allocator(err, NULL, "design");
  if (o->rings < 0 || o->rings > 3 || (o->degree != 0 && o->degree != 2 &&
                                       o->degree != 3))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "design: rings %d (0..3) or degree %d (0, 2, 3) out of "
                    "range", o->rings, o->degree);
  if (!wg__isfinite(o->fairness) || o->fairness < 0 ||
      !wg__isfinite(o->relation_weight) || o->relation_weight < 0 ||
      !wg__isfinite(o->closeness) || !wg__isfinite(o->fairness_decay) ||
      (o->fairness_decay != 0 && o->fairness_decay < 1) || o->rounds < 0 ||
      o->rounds > 1000 || o->fixed_rings < 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "design: fairness (>= 0), relation weight (>= 0), "
                    "closeness, decay (>= 1), rounds (0..1000) or "
                    "fixed_rings (>= 0) out of range");
  if (!o->degree) o->degree = o->rings == 1 ? 2 : 3;
  if (!o->rings) o->rings = o->degree == 2 ? 1 : 2;
  if (!wg__isfinite(o->cross_weight))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "design: cross_weight is not finite");
  if (o->cross_weight == 0) o->cross_weight = 0.75;
  if (o->relation_weight == 0) o->relation_weight = 1.0;
  if (o->fairness == 0) o->fairness = 0.1;
  if (!o->rounds) o->rounds = 4;
  if (o->fairness_decay == 0) o->fairness_decay = 4.0;
  if (o->closeness == 0) o->closeness = 0.01;
  if (!wg__isfinite(o->boundary_closeness))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "design: boundary_closeness is not finite");
  if (o->boundary_closeness == 0) o->boundary_closeness = 1.0;
  if (o->boundary_closeness < 0) o->boundary_closeness = o->closeness;
  if (o->lm.max_iterations == 0) o->lm.max_iterations = 50;
  o->lm.allocator = *a;
  return WG_OK;
}

WGDEF void wg_design_free(wg_design *d) {
  wg_allocator a;
  if (!d) return;
  a = d->a;
  wg_lm_solver_free(d->solver);
  wg__free(&a, d->face_offsets);
  wg__free(&a, d->face_vertices);
  wg__free(&a, d->x);
  wg__free(&a, d->x0);
  wg__free(&a, d->n0);
  wg__free(&a, d->xin);
  wg__free(&a, d->nin);
  wg__free(&a, d->t);
  wg__free(&a, d->fixed);
  wg__free(&a, d->has_rel);
  wg__free(&a, d->rel_v);
  wg__free(&a, d->rel_p);
  wg__free(&a, d->nb_off);
  wg__free(&a, d->nb);
  wg__free(&a, d->tri);
  wg__free(&a, d->close_v);
  wg__free(&a, d->soft_v);
  wg__free(&a, d->soft_target);
  wg__free(&a, d->soft_weight);
  wg__free(&a, d->refs);
  wg__free(&a, d->blocks);
  wg__free(&a, d);
}

/* Is the jet of degree p well posed on these samples? The smallest pivot
 * of the unit-diagonal normal matrix (wg__curv_ldlt) above the curvature
 * section's threshold. */
WG__PRIV int wg__wd_well_posed(const double *uvz, int k, int p) {
  double A[WG__CURV_MAX_P + 1][WG__CURV_MAX_P + 1];
  wg__wd_fit f;
  int i, j;
  if (k < p + 2 || !wg__wd_fit_jet(uvz, k, p, &f)) return 0;
  for (i = 0; i < p; i++)
    for (j = 0; j < p; j++) A[i][j] = f.G[i * p + j];
  return wg__curv_ldlt(A, p, NULL) > WG__CURV_PIVOT;
}

/* Gather the rings of v and append a relation entry of degree p (9 or 5,
 * dropping to 5 where the cubic is ill-posed); 0 when v cannot carry one,
 * -1 out of memory. */
WG__PRIV int wg__wd_entry(wg_design *d, wg__curv_ws *w, wg__buf *nb,
                          wg__buf *rv, wg__buf *rp, int v, int rings, int p) {
  double cn[3], uvz[3 * WG__WD_MAXS], fr[9], tb[WG__WD_MAXS + 1];
  int j, k, off = (int)nb->len;
  wg__curv_begin(w);
  wg__curv_add(w, v);
  wg__curv_grow_n(w, cn);
  for (j = 1; j < rings; j++) wg__curv_grow(w);
  k = w->count;
  if (k - 1 > WG__WD_MAXS) return 0;
  if (!wg__buf_reserve(nb, &d->a, (size_t)k)) return -1;
  memcpy((int *)nb->data + off, w->list, sizeof(int) * (size_t)k);
  d->nb = (int *)nb->data; /* wg__wd_samples reads it */
  d->nb_off[d->nrel + 1] = off + k;
  memset(tb, 0, sizeof(double) * (size_t)k);
  wg__wd_samples(d, d->nrel, tb, uvz, fr);
  if (p == 9 && !wg__wd_well_posed(uvz, k - 1, p)) p = 5;
  if (!wg__wd_well_posed(uvz, k - 1, p)) return 0;
  if (!wg__buf_push(rv, &d->a, &v) || !wg__buf_push(rp, &d->a, &p)) return -1;
  nb->len += (size_t)k;
  d->nrel++;
  return 1;
}

/* The relation neighbourhoods: every vertex at least one ring inside
 * (dist >= 1) and outside the held zone whose rings hold at most
 * WG__WD_MAXS samples and carry a well-posed fit. The design estimator
 * (entries 0..nprim) has the options' rings and degree (default the
 * 2-ring cubic); with cross_weight > 0 every vertex also gets an entry of
 * an estimator of other support (entries nprim..nrel: the 1-ring quadric,
 * or the 2-ring cubic when the design estimator is the 1-ring quadric),
 * so that the design cannot push the curvature into one estimator's
 * blind spots (measured in docs/weingarten.md). Reads x0, n0 (the
 * input). */
WG__PRIV wg_status wg__wd_neighbourhoods(wg_design *d, const wg_mesh *m,
                                         const int *dist, wg_error *err) {
  wg__curv_ws w;
  wg__curv_cfg cfg;
  wg__buf nb, rv, rp;
  int v, pass, got = 0;
  wg_status st;
  cfg.rings = 3;
  cfg.degree = 3;
  cfg.weighting = WG_CURVATURE_WEIGHT_UNIFORM;
  cfg.general_fit = 0;
  st = wg__curv_ws_init(&w, m, &cfg, &d->a, err);
  if (st != WG_OK) return st;
  wg__buf_init(&nb, sizeof(int));
  wg__buf_init(&rv, sizeof(int));
  wg__buf_init(&rp, sizeof(int));
  d->nb_off = WG__ALLOC(&d->a, int, 2 * (size_t)d->nv + 1);
  if (!d->nb_off) got = -1;
  else d->nb_off[0] = 0;
  for (pass = 0; pass < 2 && got >= 0; pass++) {
    if (pass == 1) {
      d->nprim = d->nrel;
      if (!(d->o.cross_weight > 0)) break;
    }
    for (v = 0; v < d->nv && got >= 0; v++) {
      int quad1, rings, p;
      if (dist[v] < 1 || dist[v] < d->o.fixed_rings ||
          m->vertex_halfedge[v] < 0)
        continue; /* on the boundary, or in the held zone: the caller's */
      /* pass 0: the design estimator; pass 1: the 2-ring cubic if that
       * is the 1-ring quadric, else the 1-ring quadric */
      quad1 = d->o.rings == 1 && d->o.degree == 2;
      rings = pass == 0 ? d->o.rings : quad1 ? 2 : 1;
      p = pass == 0 ? (d->o.degree == 3 ? 9 : 5) : quad1 ? 9 : 5;
      got = wg__wd_entry(d, &w, &nb, &rv, &rp, v, rings, p);
    }
  }
  wg__curv_ws_free(&w, &d->a);
  d->nb = (int *)nb.data;
  d->rel_v = (int *)rv.data;
  d->rel_p = (int *)rp.data;
  if (got < 0 || !d->nb || !d->rel_v || !d->nprim) {
    wg__buf_free(&nb, &d->a);
    wg__buf_free(&rv, &d->a);
    wg__buf_free(&rp, &d->a);
    d->nb = d->rel_v = d->rel_p = NULL;
    if (got < 0)
      return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                      "design: out of memory for the neighbourhoods");
    return wg__fail(err, WG_ERR_EMPTY, NULL, 0, -1,
                    "design: no vertex can carry a relation residual (a "
                    "mesh without interior vertices, or degenerate)");
  }
  return WG_OK;
}

/* Handles: fixed ones move their vertex and hold it; soft ones become
 * blocks. */
WG__PRIV wg_status wg__wd_handles(wg_design *d, const wg_handle *h, int nh,
                                  wg_error *err) {
  int k;
  d->soft_v = WG__ALLOC(&d->a, int, (size_t)nh);
  d->soft_target = WG__ALLOC(&d->a, double, 3 * (size_t)nh);
  d->soft_weight = WG__ALLOC(&d->a, double, (size_t)nh);
  if (!d->soft_v || !d->soft_target || !d->soft_weight)
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                    "design: out of memory for the handles");
  for (k = 0; k < nh; k++) {
    int v = h[k].vertex;
    if (v < 0 || v >= d->nv)
      return wg__fail(err, WG_ERR_INDEX_RANGE, NULL, 0, k,
                      "design: handle %d: vertex %d outside 0..%d", k, v,
                      d->nv - 1);
    if (!wg__isfinite(h[k].target[0]) || !wg__isfinite(h[k].target[1]) ||
        !wg__isfinite(h[k].target[2]) || !wg__isfinite(h[k].weight) ||
        h[k].weight < 0)
      return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, k,
                      "design: handle %d: target or weight not finite (or "
                      "a negative weight)", k);
    if (h[k].fixed) {
      memcpy(d->x + 3 * v, h[k].target, 3 * sizeof(double));
      d->fixed[v] = 1;
      continue;
    }
    d->soft_v[d->nsoft] = v;
    memcpy(d->soft_target + 3 * d->nsoft, h[k].target, 3 * sizeof(double));
    d->soft_weight[d->nsoft++] = h[k].weight > 0 ? h[k].weight : 1.0;
  }
  return WG_OK;
}

/* Fairness triples and closeness vertices. */
WG__PRIV wg_status wg__wd_terms(wg_design *d, const wg_mesh *m,
                                wg_error *err) {
  int v, tri[6];
  d->tri = WG__ALLOC(&d->a, int, 6 * (size_t)d->nv);
  d->close_v = WG__ALLOC(&d->a, int, (size_t)d->nv);
  if (!d->tri || !d->close_v)
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                    "design: out of memory for the fairness terms");
  for (v = 0; v < d->nv; v++) {
    int n = wg__bend_vertex_triples(m, v, tri);
    memcpy(d->tri + 3 * d->ntri, tri, sizeof(int) * 3 * (size_t)n);
    d->ntri += n;
    if (d->o.closeness > 0 && !d->fixed[v]) d->close_v[d->nclose++] = v;
  }
  return WG_OK;
}

/* The LM blocks, in the order relation, fairness, closeness, handles. */
WG__PRIV wg_status wg__wd_blocks(wg_design *d, wg_error *err) {
  int i, b = 0, nref = d->nrel + d->ntri + d->nclose + d->nsoft;
  d->refs = WG__ALLOC(&d->a, wg__wd_ref, (size_t)nref);
  d->blocks = WG__CALLOC(&d->a, wg_lm_block, (size_t)nref);
  if (!d->refs || !d->blocks)
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                    "design: out of memory for the residual blocks");
  for (i = 0; i < nref; i++) d->refs[i].d = d;
  for (i = 0; i < d->nrel; i++, b++) {
    d->refs[b].i = i;
    d->blocks[b].num_residuals = 1;
    d->blocks[b].num_vars = d->nb_off[i + 1] - d->nb_off[i];
    d->blocks[b].vars = d->nb + d->nb_off[i];
    d->blocks[b].eval = wg__wd_eval_rel;
    d->blocks[b].has_jacobian = !d->o.finite_differences;
  }
  for (i = 0; i < d->ntri; i++, b++) {
    d->refs[b].i = i;
    d->blocks[b].num_residuals = d->o.smoothness > 0 ? 6 : 3;
    d->blocks[b].num_vars = 3;
    d->blocks[b].vars = d->tri + 3 * i;
    d->blocks[b].eval = wg__wd_eval_fair;
    d->blocks[b].has_jacobian = 1;
  }
  for (i = 0; i < d->nclose; i++, b++) {
    d->refs[b].i = i;
    d->blocks[b].num_residuals = d->o.project ? 3 : 1;
    d->blocks[b].num_vars = 1;
    d->blocks[b].vars = d->close_v + i;
    d->blocks[b].eval = d->o.project ? wg__wd_eval_project : wg__wd_eval_plane;
    d->blocks[b].has_jacobian = !d->o.project;
  }
  for (i = 0; i < d->nsoft; i++, b++) {
    d->refs[b].i = i;
    d->blocks[b].num_residuals = 3;
    d->blocks[b].num_vars = 1;
    d->blocks[b].vars = d->soft_v + i;
    d->blocks[b].eval = wg__wd_eval_soft;
    d->blocks[b].has_jacobian = 1;
  }
  for (i = 0; i < b; i++) d->blocks[i].user = d->refs + i;
  d->nblocks = b;
  d->prob.num_vars = d->nv;
  d->prob.num_blocks = b;
  d->prob.blocks = d->blocks;
  d->prob.fixed = d->fixed;
  d->prob.var_block_size = 1;
  return WG_OK;
}

/* Scales: l the mean edge length, kappa the median |k| of the input by
 * the design estimator, F_scale = kappa times the median |grad F| there
 * (so the relation residual is about the distance in the curvature plane
 * over kappa), kappa^degree where that is 0. */
WG__PRIV wg_status wg__wd_scales(wg_design *d, const wg_mesh *m,
                                 wg_error *err) {
  wg_mesh_stats s;
  double *tmp, g, kap;
  int i, n = 0;
  wg_mesh_get_stats(m, &s);
  d->ell = s.edge_mean;
  d->diag = sqrt((s.bbox_max[0] - s.bbox_min[0]) * (s.bbox_max[0] - s.bbox_min[0]) +
                 (s.bbox_max[1] - s.bbox_min[1]) * (s.bbox_max[1] - s.bbox_min[1]) +
                 (s.bbox_max[2] - s.bbox_min[2]) * (s.bbox_max[2] - s.bbox_min[2]));
  if (!(d->ell > 0.0) || !(d->diag > 0.0))
    return wg__fail(err, WG_ERR_SINGULAR, NULL, 0, -1,
                    "design: the mesh has no extent (edge lengths 0)");
  tmp = WG__ALLOC(&d->a, double, 3 * (size_t)d->nprim);
  if (!tmp)
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "design: out of memory");
  n = wg__wd_all_hk(d, d->t, tmp + d->nprim);
  wg__wd_residual(d, tmp + d->nprim, n, tmp, &kap);
  if (!(kap > 0.0)) kap = 1.0 / d->diag;
  for (i = 0; i < n; i++) {
    double H = tmp[d->nprim + 2 * i], K = tmp[d->nprim + 2 * i + 1], FH, FK;
    double r = sqrt(fmax(H * H - K, 0.0));
    wg_relation_eval(&d->rel, H, K, &FH, &FK);
    tmp[i] = wg__rel_grad_k(FH, FK, H + r, H - r);
  }
  g = wg__quantile_sort(tmp, n, 0.5);
  wg__free(&d->a, tmp);
  d->kappa = kap;
  d->fscale = kap * g;
  if (!(d->fscale > 0.0) || !wg__isfinite(d->fscale))
    d->fscale = wg__rel_degree(&d->rel) == 2 ? kap * kap : kap;
  d->rel_scale = d->o.relation_weight / d->fscale;
  /* closeness over a fixed fraction of the diagonal, not the edge: a
   * smooth displacement changes the relation residual independently of
   * the resolution, so a closeness over l would grow with it (at 129 x 129
   * 0.01 / l held a 0.5 % bump to 4.7x the exact sampling's |F|) */
  d->close_scale = d->o.closeness * WG__WD_CLOSE_PER_DIAG / d->diag;
  d->bclose_scale = d->o.boundary_closeness * WG__WD_CLOSE_PER_DIAG / d->diag;
  d->soft_scale = 1.0 / d->ell;
  d->fair_scale = d->o.fairness / d->ell;
  d->smooth_scale = d->o.smoothness > 0 ? d->o.smoothness / d->ell : 0;
  d->proj.fn = d->o.project;
  d->proj.user = d->o.project_user;
  d->proj.scale = d->close_scale;
  return WG_OK;
}

/* Copies of the mesh's arrays and the state arrays. */
WG__PRIV wg_status wg__wd_alloc(wg_design *d, const wg_mesh *m,
                                wg_error *err) {
  size_t n3 = 3 * (size_t)d->nv, nc = (size_t)m->face_offsets[m->num_faces];
  d->face_offsets = WG__ALLOC(&d->a, int, (size_t)d->nf + 1);
  d->face_vertices = WG__ALLOC(&d->a, int, nc);
  d->x = WG__ALLOC(&d->a, double, n3);
  d->x0 = WG__ALLOC(&d->a, double, n3);
  d->n0 = WG__ALLOC(&d->a, double, n3);
  d->xin = WG__ALLOC(&d->a, double, n3);
  d->nin = WG__ALLOC(&d->a, double, n3);
  d->t = WG__CALLOC(&d->a, double, (size_t)d->nv);
  d->fixed = WG__CALLOC(&d->a, unsigned char, (size_t)d->nv);
  d->has_rel = WG__CALLOC(&d->a, unsigned char, (size_t)d->nv);
  if (!d->has_rel || !d->face_offsets || !d->face_vertices || !d->x || !d->x0 || !d->n0 ||
      !d->xin || !d->nin || !d->t || !d->fixed)
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                    "design: out of memory for %d vertices", d->nv);
  memcpy(d->face_offsets, m->face_offsets, sizeof(int) * ((size_t)d->nf + 1));
  memcpy(d->face_vertices, m->face_vertices, sizeof(int) * nc);
  memcpy(d->x, m->positions, sizeof(double) * n3);
  memcpy(d->xin, m->positions, sizeof(double) * n3);
  return WG_OK;
}

/* Held vertices: isolated, degenerate normal, within fixed_rings of the
 * boundary. */
WG__PRIV void wg__wd_fix(wg_design *d, const wg_mesh *m, const int *dist) {
  int v;
  for (v = 0; v < d->nv; v++)
    if (m->vertex_halfedge[v] < 0 || dist[v] < d->o.fixed_rings ||
        wg__dot3(d->nin + 3 * v, d->nin + 3 * v) == 0.0)
      d->fixed[v] = 1;
}

WG__PRIV wg_status wg__wd_build(wg_design *d, const wg_mesh *m,
                                const wg_handle *h, int nh, wg_error *err) {
  int *dist = WG__ALLOC(&d->a, int, (size_t)d->nv);
  wg_status st;
  if (!dist)
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "design: out of memory");
  st = wg__boundary_distance(m, dist, d->a, err);
  if (st == WG_OK) {
    wg__wd_normals(d, d->xin, d->nin);
    memcpy(d->x0, d->xin, sizeof(double) * 3 * (size_t)d->nv);
    memcpy(d->n0, d->nin, sizeof(double) * 3 * (size_t)d->nv);
    wg__wd_fix(d, m, dist);
    st = wg__wd_neighbourhoods(d, m, dist, err);
  }
  if (st == WG_OK) {
    int i;
    for (i = 0; i < d->nrel; i++) d->has_rel[d->rel_v[i]] = 1;
  }
  wg__free(&d->a, dist);
  if (st == WG_OK) st = wg__wd_scales(d, m, err);
  if (st == WG_OK) st = wg__wd_handles(d, h, nh, err);
  if (st == WG_OK) st = wg__wd_terms(d, m, err);
  if (st == WG_OK) st = wg__wd_blocks(d, err);
  if (st == WG_OK) {
    if (d->o.lm.fd_typical == 0) d->o.lm.fd_typical = d->ell;
    st = wg_lm_solver_create(&d->prob, &d->o.lm, &d->solver, err);
  }
  if (st == WG_OK) wg__wd_rebase(d); /* fixed handles moved */
  return st;
}

WGDEF wg_status wg_design_create(const wg_mesh *m, const wg_relation *rel,
                                 const wg_handle *handles, int num_handles,
                                 const wg_design_options *o, wg_design **out,
                                 wg_error *err) {
  wg_design_options ro;
  wg_allocator a;
  wg_design *d;
  wg_status st;
  wg__clear_error(err);
  if (!m || !out || num_handles < 0 || (num_handles > 0 && !handles))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "design: NULL mesh or output, or bad handle count");
  *out = NULL;
  st = wg__design_resolve_options(o, &ro, &a, err);
  if (st == WG_OK) st = wg_relation_check(rel, err);
  if (st != WG_OK) return st;
  d = WG__CALLOC(&a, wg_design, 1);
  if (!d) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "design: out of memory");
  d->a = a;
  d->o = ro;
  d->rel = *rel;
  d->nv = m->num_vertices;
  d->nf = m->num_faces;
  st = wg__wd_alloc(d, m, err);
  if (st == WG_OK) st = wg__wd_build(d, m, handles, num_handles, err);
  if (st != WG_OK) {
    wg_design_free(d);
    return st;
  }
  *out = d;
  return WG_OK;
}

/* Largest and rms distance from the input, over the diagonal. */
WG__PRIV void wg__wd_deviation(const wg_design *d, wg_design_report *r) {
  double mx = 0, s = 0;
  int v;
  for (v = 0; v < d->nv; v++) {
    double e[3], l;
    wg__sub3(e, d->x + 3 * v, d->xin + 3 * v);
    l = wg__dot3(e, e);
    s += l;
    if (l > mx) mx = l;
  }
  r->deviation_max = sqrt(mx) / d->diag;
  r->deviation_rms = d->nv ? sqrt(s / d->nv) / d->diag : 0.0;
}

WGDEF wg_status wg_design_solve(wg_design *d, wg_design_report *report,
                                wg_error *err) {
  wg_design_report r;
  wg_lm_report lr;
  double t0 = wg__seconds(), *tmp;
  int k;
  wg_status st = WG_OK;
  wg__clear_error(err);
  if (!d)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "design: NULL design");
  tmp = WG__ALLOC(&d->a, double, 3 * (size_t)d->nprim);
  if (!tmp) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "design: out of memory");
  memset(&r, 0, sizeof r);
  memset(&lr, 0, sizeof lr);
  k = wg__wd_all_hk(d, d->t, tmp + d->nprim);
  r.residual_before = wg__wd_residual(d, tmp + d->nprim, k, tmp, NULL);
  for (k = 0; k < d->o.rounds; k++) {
    d->fair_scale = d->o.fairness * pow(d->o.fairness_decay, -k) / d->ell;
    wg__wd_rebase(d);
    st = wg_lm_solver_run(d->solver, d->t, &lr, err);
    if (st != WG_OK) break;
    wg__wd_apply(d);
    if (k == 0) r.initial_cost = lr.initial_cost;
    r.iterations += lr.iterations;
    r.rounds++;
  }
  wg__wd_rebase(d);
  if (st == WG_OK) {
    r.cost = lr.final_cost;
    r.stop = lr.stop;
    r.converged = wg_lm_stop_converged(lr.stop);
    r.lm = lr;
    r.relation_vertices = d->nprim;
    for (k = 0; k < d->nv; k++) r.free_vertices += !d->fixed[k];
    r.kappa = d->kappa;
    r.length_scale = d->ell;
    k = wg__wd_all_hk(d, d->t, tmp + d->nprim);
    r.residual_after = wg__wd_residual(d, tmp + d->nprim, k, tmp, NULL);
    wg__wd_deviation(d, &r);
    r.seconds = wg__seconds() - t0;
    if (report) *report = r;
  }
  wg__free(&d->a, tmp);
  return st;
}

WGDEF const double *wg_design_positions(const wg_design *d) {
  return d ? d->x : NULL;
}

WGDEF const wg_lm_problem *wg_design_problem(const wg_design *d) {
  return d ? &d->prob : NULL;
}

WGDEF wg_status wg_weingarten_design(const wg_mesh *m, const wg_relation *rel,
                                     const wg_handle *handles,
                                     int num_handles,
                                     const wg_design_options *o, double *out,
                                     wg_design_report *report, wg_error *err) {
  wg_design *d = NULL;
  wg_status st;
  if (!out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "design: NULL output positions");
  st = wg_design_create(m, rel, handles, num_handles, o, &d, err);
  if (st == WG_OK) st = wg_design_solve(d, report, err);
  if (st == WG_OK)
    memcpy(out, d->x, sizeof(double) * 3 * (size_t)d->nv);
  wg_design_free(d);
  return st;
}
/* ---- S-nets -------------------------------------------------------------- */

typedef struct wg__sn {
  const wg_snet_options *o;
  int nv, ns;            /* vertices, sphere vertices */
  int *star;             /* 5 per sphere: v, ring n0..n3 */
  int *vars;             /* 21 per sphere: 15 point vars, b(3), e, a, g */
  double *xin;           /* scaled input points */
  double close_w;
  wg_allocator a;
} wg__sn;

/* Variables: 3 nv scaled points, 4 per sphere (b, e), 2a, cos(angle). */
#define WG__SN_A(s) (3 * (s)->nv + 4 * (s)->ns)
#define WG__SN_G(s) (3 * (s)->nv + 4 * (s)->ns + 1)

/* One star: r[0..5) incidences a|x|^2 + b.x + e (a = K/2, K the common
 * curvature), r[5] |b|^2 - 4ae - 1, r[6] cos(angle) - g; the Jacobian in
 * closed form (d/dx of the incidence 2a x + b; of the cosine of t1 =
 * x2 - x0, t2 = x3 - x1: t2/(|t1||t2|) - cos t1/|t1|^2, and the same
 * with t1, t2 exchanged). xb: the 21 variables of wg__sn.vars. */
WG__PRIV int wg__sn_eval(const double *xb, double *r, double *jac,
                         void *user) {
  const double *b = xb + 15, e = xb[18], a = 0.5 * xb[19], g = xb[20];
  double t1[3], t2[3], l1, l2, c;
  int k, j;
  (void)user;
  if (jac) memset(jac, 0, 7 * 21 * sizeof(double));
  for (k = 0; k < 5; k++) {
    const double *x = xb + 3 * k;
    double xx = wg__dot3(x, x);
    r[k] = a * xx + wg__dot3(b, x) + e;
    if (!jac) continue;
    for (j = 0; j < 3; j++) {
      jac[k * 21 + 3 * k + j] = 2.0 * a * x[j] + b[j];
      jac[k * 21 + 15 + j] = x[j];
    }
    jac[k * 21 + 18] = 1.0;
    jac[k * 21 + 19] = 0.5 * xx;
  }
  r[5] = wg__dot3(b, b) - 4.0 * a * e - 1.0;
  wg__sub3(t1, xb + 9, xb + 3);   /* n2 - n0 */
  wg__sub3(t2, xb + 12, xb + 6);  /* n3 - n1 */
  l1 = wg__norm3(t1);
  l2 = wg__norm3(t2);
  if (!(l1 > 0.0) || !(l2 > 0.0)) return 1;
  c = wg__dot3(t1, t2) / (l1 * l2);
  r[6] = c - g;
  if (!jac) return 0;
  for (j = 0; j < 3; j++) {
    double d1 = t2[j] / (l1 * l2) - c * t1[j] / (l1 * l1);
    double d2 = t1[j] / (l1 * l2) - c * t2[j] / (l2 * l2);
    jac[5 * 21 + 15 + j] = 2.0 * b[j];
    jac[6 * 21 + 3 + j] = -d1;
    jac[6 * 21 + 9 + j] = d1;
    jac[6 * 21 + 6 + j] = -d2;
    jac[6 * 21 + 12 + j] = d2;
  }
  jac[5 * 21 + 18] = -4.0 * a;
  jac[5 * 21 + 19] = -2.0 * e;
  jac[6 * 21 + 20] = -1.0;
  return 0;
}

WGDEF int wg_snet_star_residuals(const double *x21, double *r7, double *jac) {
  return wg__sn_eval(x21, r7, jac, NULL);
}

/* Closeness w (x - x_in) of one point (tie-break of the tangential
 * freedom). user: the wg__sn; the point's index in its vars. */
typedef struct wg__sn_pt {
  const wg__sn *s;
  int v;
} wg__sn_pt;

WG__PRIV int wg__sn_eval_close(const double *xb, double *r, double *jac,
                               void *user) {
  const wg__sn_pt *p = (const wg__sn_pt *)user;
  int k;
  for (k = 0; k < 3; k++) r[k] = p->s->close_w * (xb[k] - p->s->xin[3 * p->v + k]);
  if (jac) {
    memset(jac, 0, 9 * sizeof(double));
    for (k = 0; k < 3; k++) jac[4 * k] = p->s->close_w;
  }
  return 0;
}

/* The stars: interior vertices of valence 4 with their ordered rings. */
WG__PRIV int wg__sn_stars(const wg_mesh *m, int *star) {
  int v, ns = 0;
  for (v = 0; v < m->num_vertices; v++) {
    int nb[5];
    if (wg_mesh_vertex_is_boundary(m, v) ||
        wg_mesh_vertex_ring(m, v, nb, 5) != 4)
      continue;
    if (star) {
      star[5 * ns] = v;
      memcpy(star + 5 * ns + 1, nb, 4 * sizeof(int));
    }
    ns++;
  }
  return ns;
}

/* Start: scaled points; the common curvature K (given, or the median over
 * the stars of the normal curvature along the net, from the curvature
 * section) and the common cosine; each sphere the tangent sphere of K at
 * its vertex: a = K/2, b = n - K x, e = (K/2)|x|^2 - x.n (smooth through
 * K = 0, the tangent plane; |b|^2 - 4ae = 1). */
WG__PRIV wg_status wg__sn_start(wg__sn *s, const wg_mesh *m, double *x,
                                double ell, wg_error *err) {
  wg_curvature *c = NULL;
  wg_curvature_options co;
  double *tmp, K, g;
  int i, k, v;
  wg_status st;
  memset(&co, 0, sizeof co);
  co.allocator = s->a;
  st = wg_curvature_vertices(m, &co, &c, err);
  if (st != WG_OK) return st;
  tmp = WG__ALLOC(&s->a, double, 2 * (size_t)s->ns);
  if (!tmp) {
    wg_curvature_free(c);
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "snet: out of memory");
  }
  for (i = 0; i < s->ns; i++) {
    const int *st5 = s->star + 5 * i;
    double t1[3], t2[3], kn = 0;
    v = st5[0];
    wg__sub3(t1, x + 3 * st5[3], x + 3 * st5[1]);
    wg__sub3(t2, x + 3 * st5[4], x + 3 * st5[2]);
    for (k = 0; k < 2; k++) {
      double *t = k ? t2 : t1, l = wg__norm3(t), c1, c2;
      c1 = wg__dot3(t, c->d1 + 3 * v) / l;
      c2 = wg__dot3(t, c->d2 + 3 * v) / l;
      kn += 0.5 * (c->k1[v] * c1 * c1 + c->k2[v] * c2 * c2);
    }
    tmp[i] = kn * ell; /* scaled curvature */
    tmp[s->ns + i] = wg__dot3(t1, t2) / (wg__norm3(t1) * wg__norm3(t2));
  }
  K = s->o->fix_curvature ? s->o->curvature * ell
                          : wg__quantile_sort(tmp, s->ns, 0.5);
  g = s->o->fix_angle ? cos(s->o->angle_deg * 3.14159265358979323846 / 180.0)
                      : wg__quantile_sort(tmp + s->ns, s->ns, 0.5);
  x[WG__SN_A(s)] = K;
  x[WG__SN_G(s)] = g;
  for (i = 0; i < s->ns; i++) {
    const double *p = x + 3 * s->star[5 * i], *n = c->normal + 3 * s->star[5 * i];
    double *sp = x + 3 * s->nv + 4 * i;
    for (k = 0; k < 3; k++) sp[k] = n[k] - K * p[k];
    sp[3] = 0.5 * K * wg__dot3(p, p) - wg__dot3(p, n);
  }
  wg__free(&s->a, tmp);
  wg_curvature_free(c);
  return WG_OK;
}

/* Figures of the solved net into rep (scaled variables x). */
WG__PRIV void wg__sn_report(const wg__sn *s, const double *x, double ell,
                            wg_snet_report *rep) {
  double K = x[WG__SN_A(s)], a = 0.5 * K, rmin = HUGE_VAL, rmax = 0,
         amin = HUGE_VAL, amax = -HUGE_VAL, dev = 0;
  int i, k;
  rep->incidence_max = 0;
  for (i = 0; i < s->ns; i++) {
    const int *st5 = s->star + 5 * i;
    const double *sp = x + 3 * s->nv + 4 * i;
    double t1[3], t2[3], ang, rr;
    for (k = 0; k < 5; k++) {
      const double *p = x + 3 * st5[k];
      double d = fabs(a * wg__dot3(p, p) + wg__dot3(sp, p) + sp[3]);
      if (d > rep->incidence_max) rep->incidence_max = d;
    }
    rr = a != 0 ? sqrt(fmax(wg__dot3(sp, sp) - 4 * a * sp[3], 0)) / (2 * fabs(a)) : 0;
    if (rr < rmin) rmin = rr;
    if (rr > rmax) rmax = rr;
    wg__sub3(t1, x + 3 * st5[3], x + 3 * st5[1]);
    wg__sub3(t2, x + 3 * st5[4], x + 3 * st5[2]);
    ang = acos(fmax(-1.0, fmin(1.0, wg__dot3(t1, t2) / (wg__norm3(t1) * wg__norm3(t2))))) *
          180.0 / 3.14159265358979323846;
    if (ang < amin) amin = ang;
    if (ang > amax) amax = ang;
  }
  for (i = 0; i < s->nv; i++) {
    double e[3];
    wg__sub3(e, x + 3 * i, s->xin + 3 * i);
    if (wg__norm3(e) > dev) dev = wg__norm3(e);
  }
  rep->spheres = s->ns;
  rep->curvature = K / ell;
  rep->angle_deg = acos(fmax(-1.0, fmin(1.0, x[WG__SN_G(s)]))) * 180.0 /
                   3.14159265358979323846;
  rep->radius_variation = a != 0 && rmax > 0 ? (rmax - rmin) / (0.5 * (rmax + rmin)) : 0;
  rep->angle_spread_deg = s->ns ? amax - amin : 0;
  rep->deviation_max = dev;
}

/* Problem blocks and fixed flags: one star block per sphere, one
 * closeness block per free point. */
WG__PRIV wg_status wg__sn_problem(wg__sn *s, const wg_mesh *m, int nx,
                                  wg_lm_block *blk, wg__sn_pt *pts,
                                  unsigned char *fixed, int *nblk) {
  int i, k, b = 0;
  unsigned char *used = fixed + nx; /* scratch after the flags: nv bytes */
  memset(fixed, 0, (size_t)nx + (size_t)s->nv);
  for (i = 0; i < s->ns; i++) {
    int *vv = s->vars + 21 * i;
    for (k = 0; k < 5; k++) {
      int v = s->star[5 * i + k];
      used[v] = 1;
      vv[3 * k] = 3 * v;
      vv[3 * k + 1] = 3 * v + 1;
      vv[3 * k + 2] = 3 * v + 2;
    }
    for (k = 0; k < 4; k++) vv[15 + k] = 3 * s->nv + 4 * i + k;
    vv[19] = WG__SN_A(s);
    vv[20] = WG__SN_G(s);
    blk[b].num_residuals = 7;
    blk[b].num_vars = 21;
    blk[b].vars = vv;
    blk[b].eval = wg__sn_eval;
    blk[b].user = s;
    blk[b].has_jacobian = 1;
    b++;
  }
  for (i = 0; i < s->nv; i++) {
    int held = !used[i] || (!s->o->free_boundary && wg_mesh_vertex_is_boundary(m, i));
    fixed[3 * i] = fixed[3 * i + 1] = fixed[3 * i + 2] = (unsigned char)held;
    if (held || !(s->close_w > 0)) continue;
    pts[b - s->ns].s = s;
    pts[b - s->ns].v = i;
    s->vars[21 * s->ns + 3 * (b - s->ns)] = 3 * i;
    s->vars[21 * s->ns + 3 * (b - s->ns) + 1] = 3 * i + 1;
    s->vars[21 * s->ns + 3 * (b - s->ns) + 2] = 3 * i + 2;
    blk[b].num_residuals = 3;
    blk[b].num_vars = 3;
    blk[b].vars = s->vars + 21 * s->ns + 3 * (b - s->ns);
    blk[b].eval = wg__sn_eval_close;
    blk[b].user = pts + (b - s->ns);
    blk[b].has_jacobian = 1;
    b++;
  }
  fixed[WG__SN_A(s)] = (unsigned char)(s->o->fix_curvature != 0);
  fixed[WG__SN_G(s)] = (unsigned char)(s->o->fix_angle != 0);
  *nblk = b;
  return WG_OK;
}

WGDEF wg_status wg_snet_design(const wg_mesh *m, const wg_snet_options *o,
                               double *out, wg_snet_report *report,
                               wg_error *err) {
  wg_snet_options z;
  wg__sn s;
  wg_mesh_stats ms;
  wg_lm_problem p;
  wg_lm_options lo;
  wg_lm_report lr;
  wg_lm_block *blk = NULL;
  wg__sn_pt *pts = NULL;
  unsigned char *fixed = NULL;
  double *x = NULL, cen[3] = {0, 0, 0}, ell, t0 = wg__seconds();
  int nx, nblk = 0, i, k;
  wg_status st;
  wg__clear_error(err);
  memset(&z, 0, sizeof z);
  if (!m || !out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "snet: NULL mesh or output");
  if (!o) o = &z;
  memset(&s, 0, sizeof s);
  s.o = o;
  if (!wg__resolve_allocator(&o->allocator, &s.a) ||
      !wg__isfinite(o->curvature) || !wg__isfinite(o->closeness) ||
      (o->fix_angle && !(o->angle_deg > 0 && o->angle_deg < 180)))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "snet: bad options (allocator, curvature, closeness, or "
                    "angle %g outside (0, 180))", o->angle_deg);
  wg_mesh_get_stats(m, &ms);
  ell = ms.edge_mean;
  if (!(ell > 0))
    return wg__fail(err, WG_ERR_SINGULAR, NULL, 0, -1, "snet: edges of length 0");
  s.nv = m->num_vertices;
  s.ns = wg__sn_stars(m, NULL);
  if (!s.ns)
    return wg__fail(err, WG_ERR_EMPTY, NULL, 0, -1,
                    "snet: no interior vertex of valence 4");
  s.close_w = o->closeness == 0 ? 1e-6 : o->closeness > 0 ? o->closeness : 0;
  nx = 3 * s.nv + 4 * s.ns + 2;
  s.star = WG__ALLOC(&s.a, int, 5 * (size_t)s.ns);
  s.vars = WG__ALLOC(&s.a, int, 21 * (size_t)s.ns + 3 * (size_t)s.nv);
  s.xin = WG__ALLOC(&s.a, double, 3 * (size_t)s.nv);
  x = WG__ALLOC(&s.a, double, (size_t)nx);
  fixed = WG__ALLOC(&s.a, unsigned char, (size_t)nx + (size_t)s.nv);
  blk = WG__CALLOC(&s.a, wg_lm_block, (size_t)s.ns + (size_t)s.nv);
  pts = WG__ALLOC(&s.a, wg__sn_pt, (size_t)s.nv);
  if (!s.star || !s.vars || !s.xin || !x || !fixed || !blk || !pts) {
    st = wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "snet: out of memory");
    goto done;
  }
  wg__sn_stars(m, s.star);
  for (i = 0; i < s.nv; i++)
    for (k = 0; k < 3; k++) cen[k] += m->positions[3 * i + k] / s.nv;
  for (i = 0; i < s.nv; i++)
    for (k = 0; k < 3; k++)
      x[3 * i + k] = s.xin[3 * i + k] = (m->positions[3 * i + k] - cen[k]) / ell;
  st = wg__sn_start(&s, m, x, ell, err);
  if (st != WG_OK) goto done;
  wg__sn_problem(&s, m, nx, blk, pts, fixed, &nblk);
  memset(&p, 0, sizeof p);
  p.num_vars = nx;
  p.num_blocks = nblk;
  p.blocks = blk;
  p.fixed = fixed;
  lo = o->lm;
  lo.allocator = s.a;
  /* the constraints are about square (7 per star against 7 unknowns), so
   * Gauss-Newton converges fast from the tangent spheres: a small initial
   * damping; once they hold, only the closeness tie-break is left to
   * minimise along the net's tangential freedom, a plateau the cost test
   * ends (measured: docs/weingarten.md) */
  if (lo.max_iterations == 0) lo.max_iterations = 100;
  if (lo.initial_lambda == 0) lo.initial_lambda = 1e-8;
  if (lo.cost_tol == 0) lo.cost_tol = 1e-3;
  st = wg_lm_solve(&p, x, &lo, &lr, err);
  if (st != WG_OK) goto done;
  for (i = 0; i < s.nv; i++)
    for (k = 0; k < 3; k++) out[3 * i + k] = x[3 * i + k] * ell + cen[k];
  if (report) {
    memset(report, 0, sizeof *report);
    wg__sn_report(&s, x, ell, report);
    report->iterations = lr.iterations;
    report->stop = lr.stop;
    report->converged = wg_lm_stop_converged(lr.stop);
    report->seconds = wg__seconds() - t0;
  }
done:
  wg__free(&s.a, s.star);
  wg__free(&s.a, s.vars);
  wg__free(&s.a, s.xin);
  wg__free(&s.a, x);
  wg__free(&s.a, fixed);
  wg__free(&s.a, blk);
  wg__free(&s.a, pts);
  return st;
}
/* ---- emergent relation ---------------------------------------------------- */

/* Uniform cubic B-spline basis at t in [0, n-3] (n control values): the
 * four weights and the first index (de Boor, "A Practical Guide to
 * Splines", ch. IX; the uniform case in closed form). */
WG__PRIV int wg__bs_basis(double t, int n, double *w, double *dw) {
  int i = (int)floor(t);
  double u, u2, u3;
  if (i < 0) i = 0;
  if (i > n - 4) i = n - 4;
  u = t - i;
  u2 = u * u;
  u3 = u2 * u;
  w[0] = (1 - 3 * u + 3 * u2 - u3) / 6;
  w[1] = (4 - 6 * u2 + 3 * u3) / 6;
  w[2] = (1 + 3 * u + 3 * u2 - 3 * u3) / 6;
  w[3] = u3 / 6;
  if (dw) {
    dw[0] = (-3 + 6 * u - 3 * u2) / 6;
    dw[1] = (-12 * u + 9 * u2) / 6;
    dw[2] = (3 + 6 * u - 9 * u2) / 6;
    dw[3] = 3 * u2 / 6;
  }
  return i;
}

/* The curve: frame, range and control values (in the report). g(k1, k2)
 * = w - B(s), B extended linearly outside [s0, s1]. */
WG__PRIV double wg__em_g(const wg_emergent_report *c, double k1, double k2) {
  double x = k1 - c->frame[0], y = k2 - c->frame[1];
  double s = x * c->frame[2] + y * c->frame[3], w = x * c->frame[4] + y * c->frame[5];
  int n = c->control_points, i, j;
  double h = (c->s1 - c->s0) / (n - 3), t = (s - c->s0) / h, b[4], db[4], B = 0,
         dB = 0, tc = t < 0 ? 0 : t > n - 3 ? n - 3 : t;
  i = wg__bs_basis(tc, n, b, db);
  for (j = 0; j < 4; j++) {
    B += b[j] * c->control[i + j];
    dB += db[j] * c->control[i + j];
  }
  B += (t - tc) * dB; /* linear beyond the ends */
  return w - B;
}

WG__PRIV double wg__em_relation(double H, double K, double *dH, double *dK,
                                void *user) {
  const wg_emergent_report *c = (const wg_emergent_report *)user;
  (void)dH;
  (void)dK;
  return wg__em_g(c, H, (H * H - K) / c->qscale);
}

/* Fit the curve to n pairs: PCA frame, range [min s, max s], control
 * values by least squares with a second-difference penalty lam (normal
 * equations, n_c <= 16: dense Cholesky). tmp: 2n doubles. */
/* The fit below in the plane (H, D^2 / qscale): the pairs converted in
 * place into (x, y) = (H, ((k1 - k2) / 2)^2 / qscale), qscale the median
 * sqrt((k1^2 + k2^2) / 2) so both coordinates are curvatures. */
WG__PRIV void wg__em_to_plane(wg_emergent_report *c, double *k1, double *k2,
                              int n, double *tmp) {
  int i;
  for (i = 0; i < n; i++) tmp[i] = sqrt(0.5 * (k1[i] * k1[i] + k2[i] * k2[i]));
  c->qscale = wg__quantile_sort(tmp, n, 0.5);
  if (!(c->qscale > 0)) c->qscale = 1;
  for (i = 0; i < n; i++) {
    double H = 0.5 * (k1[i] + k2[i]), D = 0.5 * (k1[i] - k2[i]);
    k1[i] = H;
    k2[i] = D * D / c->qscale;
  }
}

WG__PRIV int wg__em_fit(wg_emergent_report *c, const double *k1,
                        const double *k2, int n, double *tmp) {
  double mean[2], ea[2], eb[2], lam[2], A[WG_EMERGENT_MAX_CONTROL * WG_EMERGENT_MAX_CONTROL],
         rhs[WG_EMERGENT_MAX_CONTROL], h, pen;
  int nc = c->control_points, i, j, l;
  wg__pairs_axes(k1, k2, n, 0, mean, ea, eb, lam);
  c->frame[0] = mean[0];
  c->frame[1] = mean[1];
  c->frame[2] = ea[0];
  c->frame[3] = ea[1];
  c->frame[4] = eb[0];
  c->frame[5] = eb[1];
  c->s0 = HUGE_VAL;
  c->s1 = -HUGE_VAL;
  for (i = 0; i < n; i++) {
    double x = k1[i] - mean[0], y = k2[i] - mean[1];
    tmp[i] = x * ea[0] + y * ea[1];
    tmp[n + i] = x * eb[0] + y * eb[1];
    if (tmp[i] < c->s0) c->s0 = tmp[i];
    if (tmp[i] > c->s1) c->s1 = tmp[i];
  }
  if (!(c->s1 > c->s0)) return 0;
  h = (c->s1 - c->s0) / (nc - 3);
  memset(A, 0, sizeof A);
  memset(rhs, 0, sizeof rhs);
  for (i = 0; i < n; i++) {
    double b[4];
    int f = wg__bs_basis((tmp[i] - c->s0) / h, nc, b, NULL);
    for (j = 0; j < 4; j++) {
      rhs[f + j] += b[j] * tmp[n + i];
      for (l = 0; l < 4; l++) A[(f + j) * nc + f + l] += b[j] * b[l];
    }
  }
  pen = 1e-3 * n / nc; /* light: the data dominate, the penalty only fills gaps */
  for (i = 0; i + 2 < nc; i++) {
    static const double d2[3] = {1, -2, 1};
    for (j = 0; j < 3; j++)
      for (l = 0; l < 3; l++) A[(i + j) * nc + i + l] += pen * d2[j] * d2[l];
  }
  if (!wg__chol_solve(A, rhs, nc)) return 0;
  memcpy(c->control, rhs, sizeof(double) * (size_t)nc);
  for (i = 0; i < nc; i++) {
    double s = c->s0 + (c->s1 - c->s0) * i / (nc - 1), w;
    double Hc, D;
    w = -wg__em_g(c, mean[0] + s * ea[0], mean[1] + s * ea[1]); /* w = B(s) */
    Hc = mean[0] + s * ea[0] + w * eb[0];
    D = sqrt(fmax(mean[1] + s * ea[1] + w * eb[1], 0.0) * c->qscale);
    c->curve[2 * i] = Hc + D; /* back to (k1, k2) */
    c->curve[2 * i + 1] = Hc - D;
  }
  return 1;
}

/* The curve to n pairs (k1, k2): converted to the (H, D^2) plane in a
 * copy (tmp: 5n doubles: the copy, then wg__em_fit's 2n). */
WG__PRIV int wg__em_fit_pairs(wg_emergent_report *c, const double *k1,
                              const double *k2, int n, double *tmp) {
  double *x = tmp, *y = tmp + n;
  memcpy(x, k1, sizeof(double) * (size_t)n);
  memcpy(y, k2, sizeof(double) * (size_t)n);
  wg__em_to_plane(c, x, y, n, tmp + 2 * n);
  return wg__em_fit(c, x, y, n, tmp + 2 * n);
}

/* Curvature pairs of the vertices two rings inside (2-ring cubic). */
WG__PRIV wg_status wg__em_pairs(const wg_mesh *m, const int *dist,
                                wg_allocator a, double *k1, double *k2,
                                int *n, wg_error *err) {
  wg_curvature_options co;
  wg_curvature *c = NULL;
  int v;
  wg_status st;
  memset(&co, 0, sizeof co);
  co.allocator = a;
  st = wg_curvature_vertices(m, &co, &c, err);
  if (st != WG_OK) return st;
  *n = 0;
  for (v = 0; v < m->num_vertices; v++)
    if (dist[v] >= 2) {
      k1[*n] = c->k1[v];
      k2[(*n)++] = c->k2[v];
    }
  wg_curvature_free(c);
  return *n >= 3 ? WG_OK
                 : wg__fail(err, WG_ERR_EMPTY, NULL, 0, -1,
                            "emergent: fewer than 3 vertices two rings inside");
}

/* One design of the input m to the report's curve with closeness c,
 * into pos; its report into dr. */
WG__PRIV wg_status wg__em_design(const wg_mesh *m, wg_emergent_report *rep,
                                 const wg_design_options *base, double c,
                                 double *pos, wg_design_report *dr,
                                 wg_error *err) {
  wg_design_options o = *base;
  o.closeness = c;
  return wg_weingarten_design(m, &rep->relation, NULL, 0, &o, pos, dr, err);
}

/* The closeness weight for the budget: designs from the input with c
 * raised (x4) while the largest move exceeds the budget and lowered (/4)
 * while it uses less than 85 % of it (until a lower weight moves the mesh
 * less than 2 % further), then bisected (geometric mean) between the two,
 * at most 6 designs; the lowest weight within the budget wins (into pos,
 * its report dr, *c). work: 3 nv doubles. */
WG__PRIV wg_status wg__em_search(const wg_mesh *m, wg_emergent_report *rep,
                                 const wg_design_options *dopt, double budget,
                                 double *c, double *pos, double *work,
                                 wg_design_report *dr, wg_error *err) {
  double lo = -1, hi = -1, w = *c, prev = -1;
  wg_design_report r;
  size_t n3 = 3 * (size_t)m->num_vertices;
  int t;
  for (t = 0; t < 6; t++) {
    wg_status st = wg__em_design(m, rep, dopt, w, work, &r, err);
    if (st != WG_OK) return st;
    rep->designs++;
    rep->iterations += r.iterations;
    if (r.deviation_max <= budget) {
      int saturated = prev > 0 && fabs(r.deviation_max - prev) < 0.02 * prev;
      hi = w;
      memcpy(pos, work, sizeof(double) * n3);
      *dr = r;
      /* enough of the budget used, or a lower weight no longer moves the
       * mesh further (fairness and smoothness hold it) */
      if (r.deviation_max >= 0.85 * budget || saturated) break;
      prev = r.deviation_max;
    } else {
      lo = w;
      if (hi < 0) { /* keep the latest as the fallback */
        memcpy(pos, work, sizeof(double) * n3);
        *dr = r;
      }
    }
    if (lo > 0 && hi > 0 && hi / lo < 1.5) break;
    w = lo > 0 && hi > 0 ? sqrt(lo * hi) : hi > 0 ? w / 4 : w * 4;
  }
  *c = hi > 0 ? hi : w;
  return WG_OK;
}

WGDEF wg_status wg_emergent_design(const wg_mesh *m,
                                   const wg_emergent_options *o, double *out,
                                   wg_emergent_report *report,
                                   wg_error *err) {
  wg_emergent_options z;
  wg_design_options dopt;
  wg_design_report dr;
  wg_weingarten_measure me;
  wg_allocator a;
  wg_mesh *cur = NULL;
  double *k1 = NULL, *k2 = NULL, *tmp = NULL, *pos = NULL, budget, c, t0 = wg__seconds();
  int *dist = NULL, n = 0, alt, nv;
  wg_status st;
  wg_emergent_report *rep = report;
  wg__clear_error(err);
  memset(&z, 0, sizeof z);
  if (!o) o = &z;
  if (!m || !out || !report || o->max_deviation < 0 || !wg__isfinite(o->max_deviation) ||
      o->control_points < 0 || (o->control_points && o->control_points < 4) ||
      o->control_points > WG_EMERGENT_MAX_CONTROL || o->alternations < 0 ||
      o->alternations > 20)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "emergent: NULL argument, or max_deviation, control_points "
                    "(4..%d) or alternations (0..20) out of range",
                    WG_EMERGENT_MAX_CONTROL);
  memset(rep, 0, sizeof *rep);
  memset(&dr, 0, sizeof dr);
  rep->control_points = o->control_points ? o->control_points : 10;
  rep->relation.kind = WG_RELATION_CALLBACK;
  rep->relation.fn = wg__em_relation;
  rep->relation.user = rep;
  budget = o->max_deviation > 0 ? o->max_deviation : 0.01;
  dopt = o->design;
  if (dopt.smoothness == 0) dopt.smoothness = 10;
  c = dopt.closeness > 0 ? dopt.closeness : 0.01;
  if (!wg__resolve_allocator(&dopt.allocator, &a))
    return wg__fail_allocator(err, NULL, "emergent");
  nv = m->num_vertices;
  k1 = WG__ALLOC(&a, double, (size_t)nv);
  k2 = WG__ALLOC(&a, double, (size_t)nv);
  tmp = WG__ALLOC(&a, double, 5 * (size_t)nv);
  pos = WG__ALLOC(&a, double, 3 * (size_t)nv);
  dist = WG__ALLOC(&a, int, (size_t)nv);
  if (!k1 || !k2 || !tmp || !pos || !dist) {
    st = wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "emergent: out of memory");
    goto done;
  }
  st = wg__boundary_distance(m, dist, a, err);
  if (st == WG_OK) st = wg_mesh_copy(m, &cur, err);
  if (st == WG_OK) st = wg__em_pairs(m, dist, a, k1, k2, &n, err);
  if (st == WG_OK) st = wg_weingarten_measure_pairs(k1, k2, n, NULL, &me, err);
  if (st != WG_OK) goto done;
  rep->rho_before = me.rho;
  rep->spread_before = me.spread;
  for (alt = 0; alt < (o->alternations ? o->alternations : 3); alt++) {
    if (!wg__em_fit_pairs(rep, k1, k2, n, tmp)) {
      st = wg__fail(err, WG_ERR_SINGULAR, NULL, 0, -1,
                    "emergent: the curvature pairs have no spread to fit a curve to");
      goto done;
    }
    st = wg__em_search(m, rep, &dopt, budget, &c, pos, tmp, &dr, err);
    if (st != WG_OK) goto done;
    memcpy(cur->positions, pos, sizeof(double) * 3 * (size_t)nv);
    st = wg__em_pairs(cur, dist, a, k1, k2, &n, err);
    if (st != WG_OK) goto done;
  }
  memcpy(out, pos, sizeof(double) * 3 * (size_t)nv);
  st = wg_weingarten_measure_pairs(k1, k2, n, NULL, &me, err);
  if (st != WG_OK) goto done;
  if (!wg__em_fit_pairs(rep, k1, k2, n, tmp)) {
    st = wg__fail(err, WG_ERR_SINGULAR, NULL, 0, -1, "emergent: no spread left");
    goto done;
  }
  rep->rho_after = me.rho;
  rep->spread_after = me.spread;
  rep->closeness = c;
  rep->deviation_max = dr.deviation_max;
  rep->deviation_rms = dr.deviation_rms;
  rep->seconds = wg__seconds() - t0;
done:
  wg_mesh_free(cur);
  wg__free(&a, k1);
  wg__free(&a, k2);
  wg__free(&a, tmp);
  wg__free(&a, pos);
  wg__free(&a, dist);
  return st;
}
/* WG-SECTION weingarten implementation END */

/* ==========================================================================
 * 9. picture (implementation)
 * ========================================================================== */

/* WG-SECTION picture implementation BEGIN */

WGDEF wg_status wg_image_create(int width, int height,
                                const wg_allocator *allocator,
                                wg_image **out, wg_error *err) {
  wg_allocator a;
  wg_image *img;
  size_t n;
  wg__clear_error(err);
  if (!out)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "image: out is NULL");
  *out = NULL;
  if (width < 1 || height < 1 || width > WG_IMAGE_MAX_SIDE ||
      height > WG_IMAGE_MAX_SIDE)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "image: size %d x %d (each side 1 to %d)", width, height,
                    WG_IMAGE_MAX_SIDE);
  if (!wg__resolve_allocator(allocator, &a))
    return wg__fail_allocator(err, NULL, "image");
  n = (size_t)width * (size_t)height * 4u;
  img = WG__ALLOC(&a, wg_image, 1);
  if (!img) return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1, "image: out of memory");
  img->pixels = WG__ALLOC(&a, unsigned char, n);
  if (!img->pixels) {
    wg__free(&a, img);
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                    "image: out of memory for %d x %d pixels", width, height);
  }
  img->width = width;
  img->height = height;
  img->allocator = a;
  memset(img->pixels, 255, n);
  *out = img;
  return WG_OK;
}

WGDEF void wg_image_free(wg_image *img) {
  wg_allocator a;
  if (!img) return;
  a = img->allocator;
  wg__free(&a, img->pixels);
  wg__free(&a, img);
}

WGDEF void wg_image_fill(wg_image *img, const unsigned char rgba[4]) {
  size_t i, n;
  if (!img || !rgba) return;
  n = (size_t)img->width * (size_t)img->height;
  for (i = 0; i < n; i++) memcpy(img->pixels + 4 * i, rgba, 4);
}

/* ---- font ------------------------------------------------------------------
 * The glyphs of printable ASCII 32..126, drawn for this library: 7 rows of 5
 * columns each, bit 4 the leftmost column. Bits 5..6 of row 0 hold how many
 * rows lower the glyph sits in its cell (2 for g p q y and the comma, 1 for
 * j, whose dot must stay high, and _), so that 7 rows hold every glyph,
 * descenders included. */
/* clang-format off */
static const unsigned char wg__font_glyphs[95][7] = {
    {0x00,0x00,0x00,0x00,0x00,0x00,0x00}, /*   */
    {0x04,0x04,0x04,0x04,0x04,0x00,0x04}, /* ! */
    {0x0a,0x0a,0x0a,0x00,0x00,0x00,0x00}, /* " */
    {0x0a,0x0a,0x1f,0x0a,0x1f,0x0a,0x0a}, /* # */
    {0x04,0x0f,0x14,0x0e,0x05,0x1e,0x04}, /* $ */
    {0x18,0x19,0x02,0x04,0x08,0x13,0x03}, /* % */
    {0x0c,0x12,0x14,0x08,0x15,0x12,0x0d}, /* & */
    {0x04,0x04,0x08,0x00,0x00,0x00,0x00}, /* quote */
    {0x02,0x04,0x08,0x08,0x08,0x04,0x02}, /* ( */
    {0x08,0x04,0x02,0x02,0x02,0x04,0x08}, /* ) */
    {0x00,0x04,0x15,0x0e,0x15,0x04,0x00}, /* * */
    {0x00,0x04,0x04,0x1f,0x04,0x04,0x00}, /* + */
    {0x40,0x00,0x00,0x00,0x0c,0x04,0x08}, /* , */
    {0x00,0x00,0x00,0x1f,0x00,0x00,0x00}, /* - */
    {0x00,0x00,0x00,0x00,0x00,0x0c,0x0c}, /* . */
    {0x00,0x01,0x02,0x04,0x08,0x10,0x00}, /* / */
    {0x0e,0x11,0x13,0x15,0x19,0x11,0x0e}, /* 0 */
    {0x04,0x0c,0x04,0x04,0x04,0x04,0x0e}, /* 1 */
    {0x0e,0x11,0x01,0x02,0x04,0x08,0x1f}, /* 2 */
    {0x1f,0x02,0x04,0x02,0x01,0x11,0x0e}, /* 3 */
    {0x02,0x06,0x0a,0x12,0x1f,0x02,0x02}, /* 4 */
    {0x1f,0x10,0x1e,0x01,0x01,0x11,0x0e}, /* 5 */
    {0x06,0x08,0x10,0x1e,0x11,0x11,0x0e}, /* 6 */
    {0x1f,0x01,0x02,0x04,0x08,0x08,0x08}, /* 7 */
    {0x0e,0x11,0x11,0x0e,0x11,0x11,0x0e}, /* 8 */
    {0x0e,0x11,0x11,0x0f,0x01,0x02,0x0c}, /* 9 */
    {0x00,0x0c,0x0c,0x00,0x0c,0x0c,0x00}, /* : */
    {0x00,0x0c,0x0c,0x00,0x0c,0x04,0x08}, /* ; */
    {0x02,0x04,0x08,0x10,0x08,0x04,0x02}, /* < */
    {0x00,0x00,0x1f,0x00,0x1f,0x00,0x00}, /* = */
    {0x08,0x04,0x02,0x01,0x02,0x04,0x08}, /* > */
    {0x0e,0x11,0x01,0x02,0x04,0x00,0x04}, /* ? */
    {0x0e,0x11,0x17,0x15,0x17,0x10,0x0f}, /* @ */
    {0x0e,0x11,0x11,0x1f,0x11,0x11,0x11}, /* A */
    {0x1e,0x11,0x11,0x1e,0x11,0x11,0x1e}, /* B */
    {0x0e,0x11,0x10,0x10,0x10,0x11,0x0e}, /* C */
    {0x1c,0x12,0x11,0x11,0x11,0x12,0x1c}, /* D */
    {0x1f,0x10,0x10,0x1e,0x10,0x10,0x1f}, /* E */
    {0x1f,0x10,0x10,0x1e,0x10,0x10,0x10}, /* F */
    {0x0e,0x11,0x10,0x17,0x11,0x11,0x0f}, /* G */
    {0x11,0x11,0x11,0x1f,0x11,0x11,0x11}, /* H */
    {0x0e,0x04,0x04,0x04,0x04,0x04,0x0e}, /* I */
    {0x07,0x02,0x02,0x02,0x02,0x12,0x0c}, /* J */
    {0x11,0x12,0x14,0x18,0x14,0x12,0x11}, /* K */
    {0x10,0x10,0x10,0x10,0x10,0x10,0x1f}, /* L */
    {0x11,0x1b,0x15,0x15,0x11,0x11,0x11}, /* M */
    {0x11,0x11,0x19,0x15,0x13,0x11,0x11}, /* N */
    {0x0e,0x11,0x11,0x11,0x11,0x11,0x0e}, /* O */
    {0x1e,0x11,0x11,0x1e,0x10,0x10,0x10}, /* P */
    {0x0e,0x11,0x11,0x11,0x15,0x12,0x0d}, /* Q */
    {0x1e,0x11,0x11,0x1e,0x14,0x12,0x11}, /* R */
    {0x0f,0x10,0x10,0x0e,0x01,0x01,0x1e}, /* S */
    {0x1f,0x04,0x04,0x04,0x04,0x04,0x04}, /* T */
    {0x11,0x11,0x11,0x11,0x11,0x11,0x0e}, /* U */
    {0x11,0x11,0x11,0x11,0x11,0x0a,0x04}, /* V */
    {0x11,0x11,0x11,0x15,0x15,0x15,0x0a}, /* W */
    {0x11,0x11,0x0a,0x04,0x0a,0x11,0x11}, /* X */
    {0x11,0x11,0x0a,0x04,0x04,0x04,0x04}, /* Y */
    {0x1f,0x01,0x02,0x04,0x08,0x10,0x1f}, /* Z */
    {0x0e,0x08,0x08,0x08,0x08,0x08,0x0e}, /* [ */
    {0x00,0x10,0x08,0x04,0x02,0x01,0x00}, /* backslash */
    {0x0e,0x02,0x02,0x02,0x02,0x02,0x0e}, /* ] */
    {0x04,0x0a,0x11,0x00,0x00,0x00,0x00}, /* ^ */
    {0x20,0x00,0x00,0x00,0x00,0x00,0x1f}, /* _ */
    {0x08,0x04,0x00,0x00,0x00,0x00,0x00}, /* ` */
    {0x00,0x00,0x0e,0x01,0x0f,0x11,0x0f}, /* a */
    {0x10,0x10,0x16,0x19,0x11,0x11,0x1e}, /* b */
    {0x00,0x00,0x0e,0x10,0x10,0x11,0x0e}, /* c */
    {0x01,0x01,0x0d,0x13,0x11,0x11,0x0f}, /* d */
    {0x00,0x00,0x0e,0x11,0x1f,0x10,0x0e}, /* e */
    {0x06,0x09,0x08,0x1c,0x08,0x08,0x08}, /* f */
    {0x4f,0x11,0x11,0x11,0x0f,0x01,0x0e}, /* g */
    {0x10,0x10,0x16,0x19,0x11,0x11,0x11}, /* h */
    {0x04,0x00,0x0c,0x04,0x04,0x04,0x0e}, /* i */
    {0x22,0x00,0x06,0x02,0x02,0x12,0x0c}, /* j */
    {0x10,0x10,0x12,0x14,0x18,0x14,0x12}, /* k */
    {0x0c,0x04,0x04,0x04,0x04,0x04,0x0e}, /* l */
    {0x00,0x00,0x1a,0x15,0x15,0x15,0x15}, /* m */
    {0x00,0x00,0x16,0x19,0x11,0x11,0x11}, /* n */
    {0x00,0x00,0x0e,0x11,0x11,0x11,0x0e}, /* o */
    {0x5e,0x11,0x11,0x11,0x1e,0x10,0x10}, /* p */
    {0x4f,0x11,0x11,0x11,0x0f,0x01,0x01}, /* q */
    {0x00,0x00,0x16,0x19,0x10,0x10,0x10}, /* r */
    {0x00,0x00,0x0e,0x10,0x0e,0x01,0x1e}, /* s */
    {0x08,0x08,0x1c,0x08,0x08,0x09,0x06}, /* t */
    {0x00,0x00,0x11,0x11,0x11,0x13,0x0d}, /* u */
    {0x00,0x00,0x11,0x11,0x11,0x0a,0x04}, /* v */
    {0x00,0x00,0x11,0x11,0x15,0x15,0x0a}, /* w */
    {0x00,0x00,0x11,0x0a,0x04,0x0a,0x11}, /* x */
    {0x51,0x11,0x11,0x13,0x0d,0x01,0x0e}, /* y */
    {0x00,0x00,0x1f,0x02,0x04,0x08,0x1f}, /* z */
    {0x02,0x04,0x04,0x08,0x04,0x04,0x02}, /* { */
    {0x04,0x04,0x04,0x04,0x04,0x04,0x04}, /* | */
    {0x08,0x04,0x04,0x02,0x04,0x04,0x08}, /* } */
    {0x00,0x00,0x08,0x15,0x02,0x00,0x00}, /* ~ */
};
/* clang-format on */

/* ---- raster primitives -----------------------------------------------------
 * A clip rectangle [x0, x1) x [y0, y1) inside the image; every primitive
 * takes one, so the plots can keep data inside their frame. */
typedef struct wg__draw_clip {
  int x0, y0, x1, y1;
} wg__draw_clip;

WG__PRIV wg__draw_clip wg__draw_clip_of(const wg_image *img) {
  wg__draw_clip c;
  c.x0 = 0;
  c.y0 = 0;
  c.x1 = img->width;
  c.y1 = img->height;
  return c;
}

/* The clip rectangle narrowed to [x0, x1) x [y0, y1). */
WG__PRIV wg__draw_clip wg__draw_clip_to(wg__draw_clip c, int x0, int y0, int x1,
                                        int y1) {
  if (x0 > c.x0) c.x0 = x0;
  if (y0 > c.y0) c.y0 = y0;
  if (x1 < c.x1) c.x1 = x1;
  if (y1 < c.y1) c.y1 = y1;
  return c;
}

/* Blend rgba over pixel p with coverage cover in 0..255 (source-over).
 * Integer arithmetic, so the result is the same everywhere. */
WG__PRIV void wg__draw_blend(unsigned char *p, const unsigned char rgba[4],
                             int cover) {
  int a = (rgba[3] * cover + 127) / 255, k;
  if (a <= 0) return;
  if (a >= 255) {
    memcpy(p, rgba, 4);
    return;
  }
  for (k = 0; k < 3; k++)
    p[k] = (unsigned char)((rgba[k] * a + p[k] * (255 - a) + 127) / 255);
  p[3] = (unsigned char)(a + (p[3] * (255 - a) + 127) / 255);
}

/* The pixels [x, x + w) x [y, y + h) blended with rgba, inside the clip.
 * long long: a text cell far off the image must not overflow an int. */
WG__PRIV void wg__draw_rect(wg_image *img, wg__draw_clip c, long long x,
                            long long y, long long w, long long h,
                            const unsigned char rgba[4]) {
  long long xa = x < c.x0 ? c.x0 : x, xb = x + w > c.x1 ? c.x1 : x + w;
  long long ya = y < c.y0 ? c.y0 : y, yb = y + h > c.y1 ? c.y1 : y + h;
  long long i, j;
  if (w <= 0 || h <= 0 || xa >= xb || ya >= yb) return;
  for (j = ya; j < yb; j++) {
    unsigned char *row = img->pixels + 4 * ((size_t)j * (size_t)img->width);
    for (i = xa; i < xb; i++) wg__draw_blend(row + 4 * (size_t)i, rgba, 255);
  }
}

/* Coverage 0..1 of the pixel centred at (px, py) by the segment (x0, y0) to
 * (x1, y1) of half-width r: one pixel of ramp around the exact edge at
 * distance r (a box filter's linear approximation); capped by the width
 * for lines thinner than a pixel. */
WG__PRIV double wg__draw_cover(double px, double py, double x0, double y0,
                               double dx, double dy, double len2, double r) {
  double t = 0.0, ex, ey, c;
  if (len2 > 0.0) {
    t = ((px - x0) * dx + (py - y0) * dy) / len2;
    if (t < 0.0) t = 0.0;
    if (t > 1.0) t = 1.0;
  }
  ex = x0 + t * dx - px;
  ey = y0 + t * dy - py;
  c = r + 0.5 - sqrt(ex * ex + ey * ey);
  if (c > 2.0 * r) c = 2.0 * r;
  return c < 0.0 ? 0.0 : (c > 1.0 ? 1.0 : c);
}

/* A clipped double interval [lo, hi] of pixel indices as ints, 0 if empty. */
WG__PRIV int wg__draw_span(double lo, double hi, int c0, int c1, int *a,
                           int *b) {
  if (lo < (double)c0) lo = (double)c0;
  if (hi > (double)(c1 - 1)) hi = (double)(c1 - 1);
  if (!(lo <= hi)) return 0;
  *a = (int)ceil(lo);
  *b = (int)floor(hi);
  return *a <= *b;
}

/* One end of a segment being clipped: its parameter t along p + t d and
 * its point, kept exact on the boundary that cut it. */
typedef struct wg__draw_end {
  double t, x, y;
} wg__draw_end;

/* Clip the ends e0 (start) and e1 (end) of the segment (x, y) + t (dx, dy)
 * to the slab lo <= coordinate <= hi of x (axis 0) or y (axis 1), after
 * Liang and Barsky; the cut end's point lies on the boundary itself, the
 * other coordinate interpolated from there, so that huge coordinates lose
 * no precision. 0 when nothing is left. */
WG__PRIV int wg__draw_clip_slab(double x, double y, double dx, double dy,
                                int axis, double lo, double hi,
                                wg__draw_end *e0, wg__draw_end *e1) {
  double p = axis ? y : x, d = axis ? dy : dx, ta, tb, ba, bb;
  if (d == 0.0) return p >= lo && p <= hi;
  ba = d > 0.0 ? lo : hi; /* the boundary entered through */
  bb = d > 0.0 ? hi : lo;
  ta = (ba - p) / d;
  tb = (bb - p) / d;
  if (ta > e0->t) {
    e0->t = ta;
    e0->x = axis ? x + ta * dx : ba;
    e0->y = axis ? ba : y + ta * dy;
  }
  if (tb < e1->t) {
    e1->t = tb;
    e1->x = axis ? x + tb * dx : bb;
    e1->y = axis ? bb : y + tb * dy;
  }
  return e0->t <= e1->t + 1e-9; /* a hair of slack for rounding */
}

/* The segment cut to the clip rectangle grown by reach, so that far-off
 * or huge coordinates cost nothing; 0: invisible. */
WG__PRIV int wg__draw_clip_segment(wg__draw_clip c, double reach, double *x0,
                                   double *y0, double *x1, double *y1) {
  double dx = *x1 - *x0, dy = *y1 - *y0;
  wg__draw_end e0, e1;
  if (!(dx - dx == 0.0) || !(dy - dy == 0.0)) return 0; /* NaN, inf */
  e0.t = 0.0;
  e0.x = *x0;
  e0.y = *y0;
  e1.t = 1.0;
  e1.x = *x1;
  e1.y = *y1;
  if (!wg__draw_clip_slab(*x0, *y0, dx, dy, 0, c.x0 - reach, c.x1 + reach, &e0,
                          &e1) ||
      !wg__draw_clip_slab(*x0, *y0, dx, dy, 1, c.y0 - reach, c.y1 + reach, &e0,
                          &e1))
    return 0;
  *x0 = e0.x;
  *y0 = e0.y;
  *x1 = e1.x;
  *y1 = e1.y;
  return 1;
}

/* An anti-aliased segment with round caps. Row by row, only the pixels of
 * the band within reach of the infinite line are visited, so a long
 * diagonal costs its length times its width, not its bounding box. */
WG__PRIV void wg__draw_segment(wg_image *img, wg__draw_clip c, double x0,
                               double y0, double x1, double y1, double width,
                               const unsigned char rgba[4]) {
  double r = 0.5 * width, reach = r + 0.5, dx, dy, len2, len;
  double bx0, bx1, by0, by1;
  int ja, jb, j;
  if (!(width > 0.0 && width < 1e6) ||
      !wg__draw_clip_segment(c, reach, &x0, &y0, &x1, &y1))
    return;
  dx = x1 - x0;
  dy = y1 - y0;
  len2 = dx * dx + dy * dy;
  len = sqrt(len2);
  bx0 = (x0 < x1 ? x0 : x1) - reach;
  bx1 = (x0 < x1 ? x1 : x0) + reach;
  by0 = (y0 < y1 ? y0 : y1) - reach;
  by1 = (y0 < y1 ? y1 : y0) + reach;
  if (!wg__draw_span(by0 - 0.5, by1 - 0.5, c.y0, c.y1, &ja, &jb)) return;
  for (j = ja; j <= jb; j++) {
    double py = j + 0.5, lo = bx0 - 0.5, hi = bx1 - 0.5;
    int ia, ib, i;
    unsigned char *row;
    if (fabs(dy) * 1e6 > len) { /* not horizontal: the band's row span */
      double xs = x0 + (py - y0) * dx / dy, half = reach * len / fabs(dy);
      if (xs - half - 0.5 > lo) lo = xs - half - 0.5;
      if (xs + half - 0.5 < hi) hi = xs + half - 0.5;
    }
    if (!wg__draw_span(lo, hi, c.x0, c.x1, &ia, &ib)) continue;
    row = img->pixels + 4 * ((size_t)j * (size_t)img->width);
    for (i = ia; i <= ib; i++) {
      double cov = wg__draw_cover(i + 0.5, py, x0, y0, dx, dy, len2, r);
      if (cov > 0.0)
        wg__draw_blend(row + 4 * (size_t)i, rgba,
                       (int)floor(cov * 255.0 + 0.5));
    }
  }
}

/* ---- text ------------------------------------------------------------------
 */

/* The 7 rows of byte ch's glyph ('?' for bytes outside 32..126). */
WG__PRIV const unsigned char *wg__font_glyph(unsigned char ch) {
  if (ch < 32 || ch > 126) ch = '?';
  return wg__font_glyphs[ch - 32];
}

/* One glyph at upright position (u, v) of a text block whose origin is
 * (x, y). Upright: u to the right, v down. vertical: the block turned a
 * quarter counter-clockwise (reads bottom to top, letter tops to the left),
 * (x, y) then its bottom-left corner. */
WG__PRIV void wg__font_draw_glyph(wg_image *img, wg__draw_clip c, long long x,
                                  long long y, long long u, long long v, int s,
                                  int vertical, const unsigned char rgba[4],
                                  unsigned char ch) {
  const unsigned char *g = wg__font_glyph(ch);
  int shift = (g[0] >> 5) & 3, row, col;
  for (row = 0; row < 7; row++) {
    for (col = 0; col < 5; col++) {
      long long gu, gv;
      if (!((g[row] >> (4 - col)) & 1)) continue;
      gu = u + (long long)col * s;
      gv = v + (long long)(row + shift) * s;
      if (vertical)
        wg__draw_rect(img, c, x + gv, y - gu - s, s, s, rgba);
      else
        wg__draw_rect(img, c, x + gu, y + gv, s, s, rgba);
    }
  }
}

/* The text block, upright or turned (see wg__font_draw_glyph). Glyphs past
 * the clip's far edge are skipped to the next line. */
WG__PRIV void wg__font_draw(wg_image *img, wg__draw_clip c, long long x,
                            long long y, int s, int vertical,
                            const unsigned char rgba[4], const char *text) {
  long long u = 0, v = 0;
  const unsigned char *p = (const unsigned char *)text;
  for (; *p; p++) {
    if (*p == '\n') {
      u = 0;
      v += (long long)WG_FONT_CELL_H * s;
      continue;
    }
    if (vertical ? y - u > c.y0 : x + u < c.x1)
      wg__font_draw_glyph(img, c, x, y, u, v, s, vertical, rgba, *p);
    u += (long long)WG_FONT_CELL_W * s;
  }
}

/* Text scale as drawn: below 1 counts as 1; capped so that cells fit an
 * int even for absurd requests (a 4096-scale cell is already 24576 px). */
WG__PRIV int wg__font_scale(int scale) {
  return scale < 1 ? 1 : (scale > 4096 ? 4096 : scale);
}

WGDEF void wg_image_draw_text(wg_image *img, int x, int y, int scale,
                              const unsigned char rgba[4], const char *text) {
  if (!img || !rgba || !text) return;
  wg__font_draw(img, wg__draw_clip_of(img), x, y, wg__font_scale(scale), 0,
                rgba, text);
}

WGDEF int wg_image_text_width(const char *text, int scale) {
  long long longest = 0, cur = 0, w;
  if (!text) return 0;
  for (; *text; text++) {
    cur = *text == '\n' ? 0 : cur + 1;
    if (cur > longest) longest = cur;
  }
  w = longest * WG_FONT_CELL_W * wg__font_scale(scale);
  return w > 2147483647LL ? 2147483647 : (int)w;
}

WGDEF void wg_image_draw_line(wg_image *img, double x0, double y0, double x1,
                              double y1, double width,
                              const unsigned char rgba[4]) {
  if (!img || !rgba) return;
  wg__draw_segment(img, wg__draw_clip_of(img), x0, y0, x1, y1, width, rgba);
}

WGDEF void wg_image_fill_rect(wg_image *img, int x, int y, int w, int h,
                              const unsigned char rgba[4]) {
  if (!img || !rgba) return;
  wg__draw_rect(img, wg__draw_clip_of(img), x, y, w, h, rgba);
}

/* ---- plots: nice numbers ---------------------------------------------------
 * Tick steps of 1, 2 or 5 times a power of ten, after Paul S. Heckbert,
 * "Nice numbers for graph labels", Graphics Gems (1990) 61-63. Powers of
 * ten come from products and one division instead of pow/log10, so the
 * ticks (and the pixels) do not depend on the platform's libm. */

#define WG__PLOT_MAX_TICKS 64

/* 10^k (k clamped to -330..330): exact up to 10^22, one rounding for
 * 10^-1..10^-300, then on into the subnormals. */
WG__PRIV double wg__plot_pow10(int k) {
  double p = 1.0;
  int i, m = k < 0 ? -k : k;
  if (m > 330) m = 330;
  for (i = 0; i < m && i < 300; i++) p *= 10.0;
  if (k >= 0) {
    for (; i < m; i++) p *= 10.0;
    return p;
  }
  p = 1.0 / p;
  for (; i < m; i++) p /= 10.0;
  return p;
}

/* The decade of x > 0: the largest k with 10^k <= x. */
WG__PRIV int wg__plot_decade(double x) {
  int k = 0;
  if (!(x > 0.0)) return 0;
  while (k < 308 && wg__plot_pow10(k + 1) <= x) k++;
  while (k > -330 && wg__plot_pow10(k) > x) k--;
  return k;
}

/* Heckbert's nicenum: a 1, 2, 5 or 10 times 10^e near x > 0, rounded to the
 * nearest (round) or the next above (not round); *k the decade of the
 * result. */
WG__PRIV double wg__plot_nice(double x, int round, int *k) {
  int e = wg__plot_decade(x);
  double f = x / wg__plot_pow10(e), nf;
  if (round)
    nf = f < 1.5 ? 1.0 : (f < 3.0 ? 2.0 : (f < 7.0 ? 5.0 : 10.0));
  else
    nf = f <= 1.0 ? 1.0 : (f <= 2.0 ? 2.0 : (f <= 5.0 ? 5.0 : 10.0));
  if (nf == 10.0) {
    nf = 1.0;
    e++;
  }
  *k = e;
  return nf * wg__plot_pow10(e);
}

/* The next smaller step of the 1-2-5 ladder (10 -> 5 -> 2 -> 1). */
WG__PRIV void wg__plot_step_down(double *d, int *k) {
  double f = *d / wg__plot_pow10(*k);
  if (f > 4.0)
    *d = 2.0 * wg__plot_pow10(*k);
  else if (f > 1.5)
    *d = wg__plot_pow10(*k);
  else
    *d = 5.0 * wg__plot_pow10(--*k);
}

/* An axis: its range, how values map to pixels, its ticks and labels. */
typedef struct wg__plot_axis {
  double lo, hi;     /* the range in data units */
  int log;           /* base-10 logarithmic */
  double p_lo, p_hi; /* pixel coordinates (continuous) of lo and hi */
  int num_ticks, num_minor;
  double ticks[WG__PLOT_MAX_TICKS], minor[WG__PLOT_MAX_TICKS];
  int tick_k[WG__PLOT_MAX_TICKS]; /* decade a label is printed to */
  int sci;                        /* labels in exponent form ("2e-6") */
} wg__plot_axis;

/* A value's place along the axis, 0 at lo and 1 at hi. */
WG__PRIV double wg__plot_frac(const wg__plot_axis *a, double v) {
  if (a->log) return (log10(v) - log10(a->lo)) / (log10(a->hi) - log10(a->lo));
  return (v - a->lo) / (a->hi - a->lo);
}
WG__PRIV double wg__plot_map(const wg__plot_axis *a, double v) {
  return a->p_lo + wg__plot_frac(a, v) * (a->p_hi - a->p_lo);
}

/* Linear ticks: multiples of a nice step for about `target` ticks over
 * [lo, hi]; loosen widens the range to the ticks around it (Heckbert's
 * loose labelling), integer keeps the step at 1 or more (counts). */
WG__PRIV void wg__plot_ticks_linear(wg__plot_axis *a, int target, int loosen,
                                    int integer) {
  int k, i, first, last;
  double range = wg__plot_nice(a->hi - a->lo, 0, &k);
  double d = wg__plot_nice(range / (target > 1 ? target - 1 : 1), 1, &k);
  if (integer && d < 1.0) {
    d = 1.0;
    k = 0;
  }
  if (loosen) {
    a->lo = floor(a->lo / d) * d;
    a->hi = ceil(a->hi / d) * d;
  }
  a->num_ticks = 0;
  for (;;) {
    if (!(fabs(a->lo / d) <= 1e9 && fabs(a->hi / d) <= 1e9)) { /* far out */
      a->tick_k[0] = a->tick_k[1] = k;
      a->ticks[0] = a->lo;
      a->ticks[1] = a->hi;
      a->num_ticks = 2;
      return;
    }
    first = (int)ceil(a->lo / d - 1e-9);
    last = (int)floor(a->hi / d + 1e-9);
    /* a fixed range may hold a single tick: the next smaller step */
    if (last > first || loosen || (integer && d <= 1.0)) break;
    wg__plot_step_down(&d, &k);
  }
  for (i = first; i <= last && a->num_ticks < WG__PLOT_MAX_TICKS; i++) {
    a->tick_k[a->num_ticks] = k;
    a->ticks[a->num_ticks++] = i * d;
  }
}

/* Decades 10^k inside [lo, hi], every stride-th; 1-2-5 ticks when fewer
 * than two decades fall inside, linear ones when even those are too few.
 * Minor ticks at the decades left out, or at 2..9 x 10^k when every decade
 * is labelled. */
WG__PRIV void wg__plot_ticks_log(wg__plot_axis *a, int target) {
  int k0 = wg__plot_decade(a->lo), k1 = wg__plot_decade(a->hi * (1.0 + 1e-12));
  int k, j, stride;
  if (wg__plot_pow10(k0) < a->lo * (1.0 - 1e-12)) k0++;
  a->num_ticks = a->num_minor = 0;
  if (k1 - k0 + 1 >= 2) {
    stride = (k1 - k0 + target) / (target > 1 ? target : 1);
    if (stride < 1) stride = 1;
    for (k = k0; k <= k1 && a->num_ticks < WG__PLOT_MAX_TICKS; k++) {
      if (((k % stride) + stride) % stride != 0) {
        if (a->num_minor < WG__PLOT_MAX_TICKS) /* an unlabelled decade */
          a->minor[a->num_minor++] = wg__plot_pow10(k);
        continue;
      }
      a->tick_k[a->num_ticks] = k;
      a->ticks[a->num_ticks++] = wg__plot_pow10(k);
    }
    for (k = k0 - 1; stride == 1 && k <= k1; k++)
      for (j = 2; j <= 9 && a->num_minor < WG__PLOT_MAX_TICKS; j++) {
        double v = j * wg__plot_pow10(k);
        if (v >= a->lo && v <= a->hi) a->minor[a->num_minor++] = v;
      }
    return;
  }
  for (k = k0 - 1; k <= k1; k++)
    for (j = 1; j <= 5; j += (j == 1 ? 1 : 3)) { /* 1, 2, 5 */
      double v = j * wg__plot_pow10(k);
      if (v < a->lo * (1.0 - 1e-12) || v > a->hi * (1.0 + 1e-12)) continue;
      if (a->num_ticks >= WG__PLOT_MAX_TICKS) break;
      a->tick_k[a->num_ticks] = k;
      a->ticks[a->num_ticks++] = v;
    }
  if (a->num_ticks < 2) wg__plot_ticks_linear(a, target, 0, 0);
}

/* Whether the labels are printed in exponent form: values of a million and
 * more, or below 1e-4 (linear: steps below 1e-4), would be long otherwise. */
WG__PRIV void wg__plot_choose_sci(wg__plot_axis *a) {
  int i;
  a->sci = 0;
  for (i = 0; i < a->num_ticks; i++) {
    double v = fabs(a->ticks[i]);
    if (v != 0.0 &&
        (wg__plot_decade(v) >= 6 || (a->log && wg__plot_decade(v) <= -4)))
      a->sci = 1;
    if (!a->log && a->tick_k[i] <= -5) a->sci = 1;
  }
}

/* The locale's decimal point (printf follows LC_NUMERIC) in buf turned
 * back into '.', so that a label reads, and measures, the same in every
 * locale, in the pixels and in SVG. */
WG__PRIV void wg__plot_c_point(char *buf) {
  char dp[8];
  size_t len, i = 0, k = 0, n = strlen(buf);
  wg__locale_point(dp, sizeof dp, &len);
  if (len == 1 && dp[0] == '.') return;
  while (i < n) {
    if (i + len <= n && memcmp(buf + i, dp, len) == 0) {
      buf[k++] = '.';
      i += len;
    } else {
      buf[k++] = buf[i++];
    }
  }
  buf[k] = '\0';
}

/* A tick label: v to the decade k ("0.25", "40", "1.5e-6", "1e6"). */
WG__PRIV void wg__plot_format(char *buf, size_t size, double v, int k,
                              int sci) {
  char tmp[64], *e, *m;
  if (v == 0.0) {
    snprintf(buf, size, "0");
    return;
  }
  if (!sci) {
    snprintf(buf, size, "%.*f", k < 0 ? (-k > 20 ? 20 : -k) : 0, v);
    wg__plot_c_point(buf);
    return;
  }
  k = wg__plot_decade(fabs(v)) - k;
  snprintf(tmp, sizeof tmp, "%.*e", k < 0 ? 0 : (k > 15 ? 15 : k), v);
  wg__plot_c_point(tmp);
  e = strchr(tmp, 'e');
  if (!e) {
    snprintf(buf, size, "%s", tmp);
    return;
  }
  *e++ = '\0';
  if (strchr(tmp, '.')) { /* trailing zeros of the mantissa */
    for (m = tmp + strlen(tmp) - 1; *m == '0'; m--) *m = '\0';
    if (*m == '.') *m = '\0';
  }
  m = e + (*e == '+' || *e == '-');
  while (*m == '0' && m[1]) m++;
  if (strcmp(m, "0") == 0) /* 10^0: the mantissa alone */
    snprintf(buf, size, "%s", tmp);
  else
    snprintf(buf, size, "%se%s%s", tmp, *e == '-' ? "-" : "", m);
}

/* The widest label of an axis in pixels at text scale s. */
WG__PRIV int wg__plot_label_width(const wg__plot_axis *a, int s) {
  char buf[64];
  int i, w, widest = 0;
  for (i = 0; i < a->num_ticks; i++) {
    wg__plot_format(buf, sizeof buf, a->ticks[i], a->tick_k[i], a->sci);
    w = wg_image_text_width(buf, s);
    if (w > widest) widest = w;
  }
  return widest;
}

/* Ticks for an axis of `pixels` length: as many as fit with `room` pixels
 * per label (room < 0: the label widths plus two cells, for the x axis). */
WG__PRIV void wg__plot_axis_ticks(wg__plot_axis *a, int pixels, int room, int s,
                                  int loosen, int integer) {
  double lo = a->lo, hi = a->hi;
  int target = pixels / (room > 0 ? room : 14 * WG_FONT_CELL_W * s) + 1;
  if (target > 10) target = 10;
  if (target < 2) target = 2;
  for (; target >= 2; target--) {
    int need;
    a->lo = lo;
    a->hi = hi;
    if (a->log)
      wg__plot_ticks_log(a, target);
    else
      wg__plot_ticks_linear(a, target, loosen, integer);
    wg__plot_choose_sci(a);
    need =
        room > 0 ? room : wg__plot_label_width(a, s) + 2 * WG_FONT_CELL_W * s;
    if (a->num_ticks <= 1 || (double)need * (a->num_ticks - 1) <= pixels) break;
  }
}


/* ---- plots: canvas ---------------------------------------------------------
 * The plots draw through a canvas with two back ends: the pixels of a
 * wg_image (the raster primitives above), or an SVG document written into
 * a wg__sink (the mesh writers' text buffer), shape for shape in the same
 * user units (one unit = one pixel), so that one layout gives both.
 * Rectangles are cut to their clip exactly in both; SVG lines and discs
 * that reach out of their clip get a clipPath. Text: the bitmap font, or
 * monospace text of the cell's height, pinned to the start, the middle or
 * the end of the box the bitmap text would cover, so the layout made with
 * the bitmap font's metrics holds for both. */

#define WG__SVG_MAX_CLIPS 8

typedef struct wg__plot_canvas {
  wg_image *img; /* the pixel back end, or NULL */
  wg__sink *svg; /* the SVG back end, or NULL */
  int width, height;
  int num_clips; /* clipPaths defined so far: ids wg-clip-0, 1, ... */
  wg__draw_clip clips[WG__SVG_MAX_CLIPS];
} wg__plot_canvas;

/* Where SVG text is pinned to its bitmap box: left edge, centre, right. */
enum { WG__PLOT_START, WG__PLOT_MIDDLE, WG__PLOT_END };

WG__PRIV void wg__plot_canvas_image(wg__plot_canvas *cv, wg_image *img) {
  memset(cv, 0, sizeof *cv);
  cv->img = img;
  cv->width = img->width;
  cv->height = img->height;
}

WG__PRIV void wg__plot_canvas_svg(wg__plot_canvas *cv, wg__sink *s, int width,
                                  int height) {
  memset(cv, 0, sizeof *cv);
  cv->svg = s;
  cv->width = width;
  cv->height = height;
}

/* The whole canvas as a clip rectangle. */
WG__PRIV wg__draw_clip wg__plot_clip_all(const wg__plot_canvas *cv) {
  wg__draw_clip c;
  c.x0 = 0;
  c.y0 = 0;
  c.x1 = cv->width;
  c.y1 = cv->height;
  return c;
}

/* ---- plots: SVG text -------------------------------------------------------
 */

/* A coordinate to 1/100 unit, '.' whatever the locale (digits by hand);
 * trailing zeros dropped ("12", "12.5", "-0.25"). The callers clip first,
 * so values stay near the canvas; anything beyond 1e15 prints as 0. */
WG__PRIV void wg__svg_num(wg__sink *s, double v) {
  char b[40];
  int n = (int)sizeof b, neg = v < 0.0;
  unsigned long long c;
  if (!(fabs(v) < 1e15)) v = 0.0;
  c = (unsigned long long)floor(fabs(v) * 100.0 + 0.5);
  if (c % 100) {
    if (c % 10) b[--n] = (char)('0' + c % 10);
    b[--n] = (char)('0' + c / 10 % 10);
    b[--n] = '.';
  }
  c /= 100;
  do {
    b[--n] = (char)('0' + c % 10);
    c /= 10;
  } while (c);
  if (neg && !(n == (int)sizeof b - 1 && b[n] == '0')) b[--n] = '-';
  wg__sink_put(s, b + n, sizeof b - (size_t)n);
}

/* ` name="v"` */
WG__PRIV void wg__svg_attr(wg__sink *s, const char *name, double v) {
  wg__sink_str(s, " ");
  wg__sink_str(s, name);
  wg__sink_str(s, "=\"");
  wg__svg_num(s, v);
  wg__sink_str(s, "\"");
}

/* ` fill="#rrggbb"` (or stroke), with its opacity when not opaque. */
WG__PRIV void wg__svg_paint(wg__sink *s, const char *what,
                            const unsigned char rgba[4]) {
  static const char hex[] = "0123456789abcdef";
  char b[8];
  int k;
  b[0] = '#';
  for (k = 0; k < 3; k++) {
    b[1 + 2 * k] = hex[rgba[k] >> 4];
    b[2 + 2 * k] = hex[rgba[k] & 15];
  }
  wg__sink_str(s, " ");
  wg__sink_str(s, what);
  wg__sink_str(s, "=\"");
  wg__sink_put(s, b, 7);
  wg__sink_str(s, "\"");
  if (rgba[3] == 255) return;
  wg__sink_str(s, " ");
  wg__sink_str(s, what);
  wg__sink_str(s, "-opacity=\"");
  wg__svg_num(s, rgba[3] / 255.0);
  wg__sink_str(s, "\"");
}

/* n bytes of text as XML character data: the five special characters as
 * entities, bytes the bitmap font has no glyph for (outside 32..126) as
 * '?', as it draws them; so the document is well-formed whatever the
 * bytes. */
WG__PRIV void wg__svg_escaped(wg__sink *s, const char *text, size_t n) {
  size_t i;
  for (i = 0; i < n; i++) {
    unsigned char ch = (unsigned char)text[i];
    if (ch == '&')
      wg__sink_str(s, "&amp;");
    else if (ch == '<')
      wg__sink_str(s, "&lt;");
    else if (ch == '>')
      wg__sink_str(s, "&gt;");
    else if (ch == '"')
      wg__sink_str(s, "&quot;");
    else if (ch == '\'')
      wg__sink_str(s, "&apos;");
    else
      wg__sink_put(s, ch < 32 || ch > 126 ? "?" : text + i, 1);
  }
}

/* ---- plots: SVG shapes -----------------------------------------------------
 */

/* Whether the box [x0, x1] x [y0, y1] lies inside clip c. */
WG__PRIV int wg__svg_inside(wg__draw_clip c, double x0, double y0, double x1,
                            double y1) {
  return x0 >= c.x0 && y0 >= c.y0 && x1 <= c.x1 && y1 <= c.y1;
}

/* The id of clip c's clipPath, written out before its first use (the
 * first few are remembered; past them each use gets its own). */
WG__PRIV int wg__svg_clip_id(wg__plot_canvas *cv, wg__draw_clip c) {
  int i, id;
  for (i = 0; i < cv->num_clips && i < WG__SVG_MAX_CLIPS; i++)
    if (memcmp(&cv->clips[i], &c, sizeof c) == 0) return i;
  id = cv->num_clips++;
  if (id < WG__SVG_MAX_CLIPS) cv->clips[id] = c;
  wg__sink_str(cv->svg, "<clipPath id=\"wg-clip-");
  wg__sink_int(cv->svg, id);
  wg__sink_str(cv->svg, "\"><rect");
  wg__svg_attr(cv->svg, "x", c.x0);
  wg__svg_attr(cv->svg, "y", c.y0);
  wg__svg_attr(cv->svg, "width", c.x1 - c.x0);
  wg__svg_attr(cv->svg, "height", c.y1 - c.y0);
  wg__sink_str(cv->svg, "/></clipPath>\n");
  return id;
}

/* The end of an element: its clip-path (id >= 0) and "/>". */
WG__PRIV void wg__svg_close(wg__sink *s, int clip_id) {
  if (clip_id >= 0) {
    wg__sink_str(s, " clip-path=\"url(#wg-clip-");
    wg__sink_int(s, clip_id);
    wg__sink_str(s, ")\"");
  }
  wg__sink_str(s, "/>\n");
}

/* A rectangle cut to the clip, as wg__draw_rect cuts it. */
WG__PRIV void wg__svg_rect(wg__sink *s, wg__draw_clip c, long long x,
                           long long y, long long w, long long h,
                           const unsigned char rgba[4]) {
  long long xa = x < c.x0 ? c.x0 : x, xb = x + w > c.x1 ? c.x1 : x + w;
  long long ya = y < c.y0 ? c.y0 : y, yb = y + h > c.y1 ? c.y1 : y + h;
  if (w <= 0 || h <= 0 || xa >= xb || ya >= yb || rgba[3] == 0) return;
  wg__sink_str(s, "<rect");
  wg__svg_attr(s, "x", (double)xa);
  wg__svg_attr(s, "y", (double)ya);
  wg__svg_attr(s, "width", (double)(xb - xa));
  wg__svg_attr(s, "height", (double)(yb - ya));
  wg__svg_paint(s, "fill", rgba);
  wg__svg_close(s, -1);
}

/* wg__draw_segment's line: round caps, a circle when of zero length; cut
 * first as the pixels are (huge coordinates), then clipped exactly. */
WG__PRIV void wg__svg_segment(wg__plot_canvas *cv, wg__draw_clip c, double x0,
                              double y0, double x1, double y1, double width,
                              const unsigned char rgba[4]) {
  double r = 0.5 * width;
  int id = -1;
  if (!(width > 0.0 && width < 1e6) || rgba[3] == 0 || c.x0 >= c.x1 ||
      c.y0 >= c.y1 || !wg__draw_clip_segment(c, r + 0.5, &x0, &y0, &x1, &y1))
    return;
  if (!wg__svg_inside(c, (x0 < x1 ? x0 : x1) - r, (y0 < y1 ? y0 : y1) - r,
                      (x0 < x1 ? x1 : x0) + r, (y0 < y1 ? y1 : y0) + r))
    id = wg__svg_clip_id(cv, c);
  if (x0 == x1 && y0 == y1) {
    wg__sink_str(cv->svg, "<circle");
    wg__svg_attr(cv->svg, "cx", x0);
    wg__svg_attr(cv->svg, "cy", y0);
    wg__svg_attr(cv->svg, "r", r);
    wg__svg_paint(cv->svg, "fill", rgba);
  } else {
    wg__sink_str(cv->svg, "<line");
    wg__svg_attr(cv->svg, "x1", x0);
    wg__svg_attr(cv->svg, "y1", y0);
    wg__svg_attr(cv->svg, "x2", x1);
    wg__svg_attr(cv->svg, "y2", y1);
    wg__svg_paint(cv->svg, "stroke", rgba);
    wg__svg_attr(cv->svg, "stroke-width", width);
    wg__sink_str(cv->svg, " stroke-linecap=\"round\"");
  }
  wg__svg_close(cv->svg, id);
}

/* One line of text of n bytes, its bitmap box's top-left corner at (u, v)
 * of the text block (x, y), turned as the bitmap text is (vertical). */
WG__PRIV void wg__svg_text_line(wg__sink *s, long long x, long long y,
                                double u, double v, int size, int vertical,
                                int anchor, const unsigned char rgba[4],
                                const char *text, size_t n) {
  static const char *const anchors[3] = {"start", "middle", "end"};
  wg__sink_str(s, "<text");
  if (vertical) {
    wg__sink_str(s, " transform=\"translate(");
    wg__svg_num(s, (double)x);
    wg__sink_str(s, " ");
    wg__svg_num(s, (double)y);
    wg__sink_str(s, ") rotate(-90)\"");
    x = y = 0;
  }
  wg__svg_attr(s, "x", (double)x + u);
  wg__svg_attr(s, "y", (double)y + v);
  wg__sink_str(s, " font-family=\"monospace\"");
  wg__svg_attr(s, "font-size", size);
  wg__sink_str(s, " text-anchor=\"");
  wg__sink_str(s, anchors[anchor]);
  wg__sink_str(s, "\"");
  wg__svg_paint(s, "fill", rgba);
  wg__sink_str(s, ">");
  wg__svg_escaped(s, text, n);
  wg__sink_str(s, "</text>\n");
}

/* wg__font_draw's text block at (x, y), scale sc: a <text> per line on the
 * baseline under the capitals (row 7 of the cell), pinned to the start,
 * middle or end of the glyphs' ink (the cell's last column is blank). */
WG__PRIV void wg__svg_text(wg__sink *s, long long x, long long y, int sc,
                           int vertical, int anchor,
                           const unsigned char rgba[4], const char *text) {
  double v = 7.0 * sc;
  while (*text) {
    size_t n = strcspn(text, "\n");
    double ink = (double)n * WG_FONT_CELL_W * sc - sc;
    double u = anchor == WG__PLOT_START ? 0.0
                                        : (anchor == WG__PLOT_MIDDLE ? 0.5 * ink
                                                                     : ink);
    if (n > 0 && rgba[3] > 0)
      wg__svg_text_line(s, x, y, u, v, WG_FONT_CELL_H * sc, vertical, anchor,
                        rgba, text, n);
    text += n;
    if (*text == '\n') text++;
    v += WG_FONT_CELL_H * sc;
  }
}

/* ---- plots: drawing on the canvas ------------------------------------------
 */

/* The whole canvas in one colour (the background). */
WG__PRIV void wg__plot_fill(wg__plot_canvas *cv, const unsigned char rgba[4]) {
  if (cv->img) {
    wg_image_fill(cv->img, rgba);
    return;
  }
  wg__svg_rect(cv->svg, wg__plot_clip_all(cv), 0, 0, cv->width, cv->height,
               rgba);
}

/* The pixels [x, x + w) x [y, y + h) inside clip c. */
WG__PRIV void wg__plot_rect(wg__plot_canvas *cv, wg__draw_clip c, long long x,
                            long long y, long long w, long long h,
                            const unsigned char rgba[4]) {
  if (cv->img)
    wg__draw_rect(cv->img, c, x, y, w, h, rgba);
  else
    wg__svg_rect(cv->svg, c, x, y, w, h, rgba);
}

/* An anti-aliased line with round caps (zero length: a disc) in clip c. */
WG__PRIV void wg__plot_segment(wg__plot_canvas *cv, wg__draw_clip c, double x0,
                               double y0, double x1, double y1, double width,
                               const unsigned char rgba[4]) {
  if (cv->img)
    wg__draw_segment(cv->img, c, x0, y0, x1, y1, width, rgba);
  else
    wg__svg_segment(cv, c, x0, y0, x1, y1, width, rgba);
}

/* Text in the bitmap font's layout (top-left corner of its first cell at
 * (x, y), or turned, see wg__font_draw), pinned by anchor in SVG. */
WG__PRIV void wg__plot_text(wg__plot_canvas *cv, long long x, long long y,
                            int s, int vertical, int anchor,
                            const unsigned char rgba[4], const char *text) {
  if (cv->img)
    wg__font_draw(cv->img, wg__draw_clip_of(cv->img), x, y, s, vertical, rgba,
                  text);
  else
    wg__svg_text(cv->svg, x, y, s, vertical, anchor, rgba, text);
}

/* A crisp dashed band w wide from its first pixel q across, from `from`
 * towards `to` (either way) along: dashes of `dash`, one every `period`,
 * the first starting at `from`; vertical: x = q, running in y. SVG: one
 * dashed line, so the dashes start at the same places. */
WG__PRIV void wg__plot_dashes(wg__plot_canvas *cv, wg__draw_clip c, int q,
                              int w, int vertical, int from, int to, int dash,
                              int period, const unsigned char rgba[4]) {
  int dir = to >= from ? 1 : -1, a, id = -1, lo = from < to ? from : to;
  int hi = from < to ? to : from;
  if (cv->img) {
    for (a = from; dir > 0 ? a < to : a > to; a += dir * period) {
      int t = dir > 0 ? a : a - dash;
      if (vertical)
        wg__draw_rect(cv->img, c, q, t, w, dash, rgba);
      else
        wg__draw_rect(cv->img, c, t, q, dash, w, rgba);
    }
    return;
  }
  if (from == to || w <= 0 || rgba[3] == 0 || c.x0 >= c.x1 || c.y0 >= c.y1)
    return;
  if (vertical ? !wg__svg_inside(c, q, lo, q + w, hi)
               : !wg__svg_inside(c, lo, q, hi, q + w))
    id = wg__svg_clip_id(cv, c);
  wg__sink_str(cv->svg, "<line");
  wg__svg_attr(cv->svg, "x1", vertical ? q + 0.5 * w : from);
  wg__svg_attr(cv->svg, "y1", vertical ? from : q + 0.5 * w);
  wg__svg_attr(cv->svg, "x2", vertical ? q + 0.5 * w : to);
  wg__svg_attr(cv->svg, "y2", vertical ? to : q + 0.5 * w);
  wg__svg_paint(cv->svg, "stroke", rgba);
  wg__svg_attr(cv->svg, "stroke-width", w);
  wg__sink_str(cv->svg, " stroke-dasharray=\"");
  wg__sink_int(cv->svg, dash);
  wg__sink_str(cv->svg, " ");
  wg__sink_int(cv->svg, period - dash);
  wg__sink_str(cv->svg, "\"");
  wg__svg_close(cv->svg, id);
}

/* The SVG document's start and end around the shapes. xml:space keeps
 * runs of blanks in labels, as the bitmap font does; stroke="none" is
 * SVG's default already, said for ImageMagick's own renderer, which
 * outlines fills otherwise. */
WG__PRIV void wg__svg_begin(wg__sink *s, int width, int height) {
  wg__sink_str(s, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                  "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\"");
  wg__svg_attr(s, "width", width);
  wg__svg_attr(s, "height", height);
  wg__sink_str(s, " viewBox=\"0 0 ");
  wg__sink_int(s, width);
  wg__sink_str(s, " ");
  wg__sink_int(s, height);
  wg__sink_str(s, "\" xml:space=\"preserve\" stroke=\"none\">\n");
}
WG__PRIV void wg__svg_end(wg__sink *s) { wg__sink_str(s, "</svg>\n"); }

/* ---- plots: options, ranges, layout ----------------------------------------
 */

static const unsigned char wg__plot_black[4] = {0, 0, 0, 255};
static const unsigned char wg__plot_white[4] = {255, 255, 255, 255};
static const unsigned char wg__plot_grid[4] = {228, 228, 228, 255};
static const unsigned char wg__plot_marker_rgba[4] = {213, 94, 0, 255};
/* Okabe and Ito's colour-blind-safe palette ("Color universal design"). */
static const unsigned char wg__plot_palette[7][4] = {
    {0, 114, 178, 255},   {213, 94, 0, 255},  {0, 158, 115, 255},
    {204, 121, 167, 255}, {230, 159, 0, 255}, {86, 180, 233, 255},
    {0, 0, 0, 255}};

/* The options with every default filled in for a plot `width` wide, or an
 * error for a bad one. */
WG__PRIV wg_status wg__plot_resolve_options(const wg_plot_options *in,
                                            int width, wg_plot_options *o,
                                            wg_error *err) {
  static const unsigned char zero[4] = {0, 0, 0, 0};
  if (in)
    *o = *in;
  else
    memset(o, 0, sizeof *o);
  if (o->bins < 0 || o->bins > 1000)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "plot: bins %d (0 for 20, or 1 to 1000)", o->bins);
  if (o->scale < 0 || o->scale > 16)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "plot: text scale %d (0 for automatic, or 1 to 16)",
                    o->scale);
  if (o->bins == 0) o->bins = 20;
  if (o->scale == 0) o->scale = width > 1200 ? 2 : 1;
  if (!o->marker_label) o->marker_label = "median";
  if (memcmp(o->bar_rgba, zero, 4) == 0)
    memcpy(o->bar_rgba, wg__plot_palette[0], 4);
  if (!(o->marker - o->marker == 0.0)) o->has_marker = 0;
  if (!(o->tolerance - o->tolerance == 0.0)) o->has_tolerance = 0;
  return WG_OK;
}

/* The common first check: a canvas big enough for a plot. */
WG__PRIV wg_status wg__plot_check_size(int width, int height, wg_error *err) {
  if (width < 120 || height < 80)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "plot: image %d x %d (at least 120 x 80)", width, height);
  return WG_OK;
}

/* A range given in the options (both ends 0: none, *given = 0). */
WG__PRIV wg_status wg__plot_given_range(double lo, double hi, int log,
                                        const char *name, int *given,
                                        wg_error *err) {
  *given = !(lo == 0.0 && hi == 0.0);
  if (!*given) return WG_OK;
  if (!(lo - lo == 0.0) || !(hi - hi == 0.0))
    return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, -1,
                    "plot: %s range is not finite", name);
  if (!(lo < hi))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "plot: %s range [%g, %g] is empty", name, lo, hi);
  if (log && lo <= 0.0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "plot: logarithmic %s range starts at %g <= 0", name, lo);
  return WG_OK;
}

/* A data range [lo, hi] widened when (nearly) empty, so it has ticks:
 * logarithmic axes to whole decades, linear ones by a tenth of the value
 * (or to [0, 1] around zero). */
WG__PRIV void wg__plot_widen(double *lo, double *hi, int log) {
  if (log) {
    int k0 = wg__plot_decade(*lo), k1 = wg__plot_decade(*hi);
    if (wg__plot_pow10(k1) < *hi) k1++;
    if (k1 <= k0) k1 = k0 + 1;
    *lo = wg__plot_pow10(k0);
    if (k1 <= 308) *hi = wg__plot_pow10(k1); /* else keep the largest value */
    return;
  }
  if (*hi - *lo <= 1e-9 * (fabs(*lo) > fabs(*hi) ? fabs(*lo) : fabs(*hi))) {
    double d = fabs(*hi) * 0.1;
    if (d == 0.0) {
      *lo = 0.0;
      *hi = 1.0;
      return;
    }
    *lo -= d;
    *hi += d;
  }
}

/* A range the arithmetic can take: its width and ends finite, positive
 * on a logarithmic axis. */
WG__PRIV wg_status wg__plot_check_span(const wg__plot_axis *a, const char *name,
                                       wg_error *err) {
  double w = a->hi - a->lo;
  if (w - w == 0.0 && w > 0.0 && (!a->log || a->lo > 0.0)) return WG_OK;
  return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                  "plot: %s range [%g, %g] cannot be plotted", name, a->lo,
                  a->hi);
}

/* A plot in progress: the canvas (set once the layout is done), the
 * resolved options, the text scale, the plot area (interior [x0, x1) x
 * [y0, y1), the frame lw pixels around it) and the axes. */
typedef struct wg__plot {
  wg__plot_canvas *cv;
  wg_plot_options o;
  int width, height;
  int s, lw, cell_w, cell_h, tick, gap, pad;
  int x0, y0, x1, y1;
  wg__plot_axis ax, ay;
} wg__plot;

/* The vertical layout: rows for the title, the x tick labels and the x
 * label; then the y ticks for that height. */
WG__PRIV void wg__plot_layout_rows(wg__plot *p) {
  p->y0 = p->pad + (p->o.title ? p->cell_h + 2 * p->gap : p->cell_h / 2);
  p->y1 = p->height - p->pad - p->cell_h - p->gap - p->tick - p->lw -
          (p->o.x_label ? p->cell_h + p->gap : 0);
}

/* The whole layout from the axes' ranges (ticks may widen loose ranges).
 * Returns 0 when the canvas is too small for the text scale. */
WG__PRIV int wg__plot_layout(wg__plot *p, int loose_x, int loose_y,
                             int integer_y) {
  int left;
  wg__plot_layout_rows(p);
  if (p->y1 - p->y0 < 3 * p->cell_h) return 0;
  wg__plot_axis_ticks(&p->ay, p->y1 - p->y0, 3 * p->cell_h, p->s, loose_y,
                      integer_y);
  left = p->pad + (p->o.y_label ? p->cell_h + p->gap : 0) +
         wg__plot_label_width(&p->ay, p->s) + p->gap + p->tick + p->lw;
  p->x0 = left;
  p->x1 = p->width - p->lw - (p->pad > 3 * p->cell_w ? p->pad : 3 * p->cell_w);
  if (p->x1 - p->x0 < 6 * p->cell_w) return 0;
  wg__plot_axis_ticks(&p->ax, p->x1 - p->x0, -1, p->s, loose_x, 0);
  /* lo and hi sit on the centres of the frame lines */
  p->ax.p_lo = p->x0 - 0.5 * p->lw;
  p->ax.p_hi = p->x1 + 0.5 * p->lw;
  p->ay.p_lo = p->y1 + 0.5 * p->lw;
  p->ay.p_hi = p->y0 - 0.5 * p->lw;
  return 1;
}

/* Start a plot of width x height with resolved options: sizes from the
 * text scale. */
WG__PRIV void wg__plot_init(wg__plot *p, int width, int height,
                            const wg_plot_options *o) {
  memset(p, 0, sizeof *p);
  p->o = *o;
  p->width = width;
  p->height = height;
  p->s = o->scale;
  p->lw = o->scale;
  p->cell_w = WG_FONT_CELL_W * o->scale;
  p->cell_h = WG_FONT_CELL_H * o->scale;
  p->tick = 4 * o->scale;
  p->gap = 3 * o->scale;
  p->pad = 6 * o->scale;
  p->ax.log = o->log_x;
  p->ay.log = o->log_y;
}

/* The error of a canvas too small for the text scale. */
WG__PRIV wg_status wg__plot_too_small(const wg__plot *p, wg_error *err) {
  return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                  "plot: image %d x %d too small for text scale %d", p->width,
                  p->height, p->s);
}

/* The first pixel of a crisp line `width` pixels wide centred at p (far
 * off the image, or NaN: a pixel far to the left or top). */
WG__PRIV int wg__plot_snap(double p, int width) {
  p = floor(p - 0.5 * width + 0.5);
  return p >= -1e9 && p <= 1e9 ? (int)p : -1000000000;
}

/* Whether v lies on the axis (within its range, a hair of slack). */
WG__PRIV int wg__plot_on_axis(const wg__plot_axis *a, double v) {
  double slack = 1e-9 * (a->hi - a->lo);
  if (a->log && v <= 0.0) return 0;
  return v >= a->lo - slack && v <= a->hi + slack;
}

/* The plot area as a clip rectangle. */
WG__PRIV wg__draw_clip wg__plot_clip_area(const wg__plot *p) {
  return wg__draw_clip_to(wg__plot_clip_all(p->cv), p->x0, p->y0, p->x1,
                          p->y1);
}

/* ---- plots: axes and labels ------------------------------------------------
 */

/* Grid lines at the major ticks, inside the plot area. */
WG__PRIV void wg__plot_draw_grid(wg__plot *p) {
  wg__draw_clip in = wg__plot_clip_area(p);
  int i;
  for (i = 0; i < p->ax.num_ticks; i++)
    wg__plot_rect(p->cv, in,
                  wg__plot_snap(wg__plot_map(&p->ax, p->ax.ticks[i]), 1), p->y0,
                  1, p->y1 - p->y0, wg__plot_grid);
  for (i = 0; i < p->ay.num_ticks; i++)
    wg__plot_rect(p->cv, in, p->x0,
                  wg__plot_snap(wg__plot_map(&p->ay, p->ay.ticks[i]), 1),
                  p->x1 - p->x0, 1, wg__plot_grid);
}

/* The frame and the outward ticks (minor ones half as long). */
WG__PRIV void wg__plot_draw_frame(wg__plot *p) {
  wg__draw_clip c = wg__plot_clip_all(p->cv);
  int lw = p->lw, i, t;
  wg__plot_rect(p->cv, c, p->x0 - lw, p->y0 - lw, p->x1 - p->x0 + 2 * lw, lw,
                wg__plot_black);
  wg__plot_rect(p->cv, c, p->x0 - lw, p->y1, p->x1 - p->x0 + 2 * lw, lw,
                wg__plot_black);
  wg__plot_rect(p->cv, c, p->x0 - lw, p->y0, lw, p->y1 - p->y0,
                wg__plot_black);
  wg__plot_rect(p->cv, c, p->x1, p->y0, lw, p->y1 - p->y0, wg__plot_black);
  for (i = 0; i < p->ax.num_ticks + p->ax.num_minor; i++) {
    int major = i < p->ax.num_ticks;
    double v = major ? p->ax.ticks[i] : p->ax.minor[i - p->ax.num_ticks];
    t = major ? p->tick : p->tick / 2;
    wg__plot_rect(p->cv, c, wg__plot_snap(wg__plot_map(&p->ax, v), lw),
                  p->y1 + lw, lw, t, wg__plot_black);
  }
  for (i = 0; i < p->ay.num_ticks + p->ay.num_minor; i++) {
    int major = i < p->ay.num_ticks;
    double v = major ? p->ay.ticks[i] : p->ay.minor[i - p->ay.num_ticks];
    t = major ? p->tick : p->tick / 2;
    wg__plot_rect(p->cv, c, p->x0 - lw - t,
                  wg__plot_snap(wg__plot_map(&p->ay, v), lw), t, lw,
                  wg__plot_black);
  }
}

/* Tick labels: centred under the x ticks, right-aligned left of the y
 * ticks and centred on them (on the capitals' height, 7 of the 9 rows). */
WG__PRIV void wg__plot_draw_tick_labels(wg__plot *p) {
  char buf[64];
  int i, w;
  for (i = 0; i < p->ax.num_ticks; i++) {
    double x = wg__plot_map(&p->ax, p->ax.ticks[i]);
    wg__plot_format(buf, sizeof buf, p->ax.ticks[i], p->ax.tick_k[i],
                    p->ax.sci);
    w = wg_image_text_width(buf, p->s);
    wg__plot_text(p->cv, (long long)floor(x - 0.5 * w + 0.5),
                  p->y1 + p->lw + p->tick + p->gap, p->s, 0, WG__PLOT_MIDDLE,
                  wg__plot_black, buf);
  }
  for (i = 0; i < p->ay.num_ticks; i++) {
    double y = wg__plot_map(&p->ay, p->ay.ticks[i]);
    wg__plot_format(buf, sizeof buf, p->ay.ticks[i], p->ay.tick_k[i],
                    p->ay.sci);
    w = wg_image_text_width(buf, p->s);
    wg__plot_text(p->cv, p->x0 - p->lw - p->tick - p->gap - w,
                  (long long)floor(y - 3.5 * p->s + 0.5), p->s, 0,
                  WG__PLOT_END, wg__plot_black, buf);
  }
}

/* Title centred above the plot area, the x label under the tick labels,
 * the y label turned a quarter at the left edge; each centred on the plot
 * area, or moved in to stay inside the canvas. */
WG__PRIV void wg__plot_draw_titles(wg__plot *p) {
  const wg_plot_options *o = &p->o;
  int w, x, y;
  if (o->title) {
    w = wg_image_text_width(o->title, p->s);
    x = (p->x0 + p->x1 - w) / 2;
    if (x + w > p->width - p->pad) x = p->width - p->pad - w;
    if (x < p->pad) x = p->pad;
    wg__plot_text(p->cv, x, p->pad, p->s, 0, WG__PLOT_MIDDLE, wg__plot_black,
                  o->title);
  }
  if (o->x_label) {
    w = wg_image_text_width(o->x_label, p->s);
    x = (p->x0 + p->x1 - w) / 2;
    if (x < p->pad) x = p->pad;
    wg__plot_text(p->cv, x,
                  p->y1 + p->lw + p->tick + p->gap + p->cell_h + p->gap, p->s,
                  0, WG__PLOT_MIDDLE, wg__plot_black, o->x_label);
  }
  if (o->y_label) {
    w = wg_image_text_width(o->y_label, p->s);
    y = (p->y0 + p->y1 + w) / 2;
    if (y > p->height - p->pad) y = p->height - p->pad;
    wg__plot_text(p->cv, p->pad, y, p->s, 1, WG__PLOT_MIDDLE, wg__plot_black,
                  o->y_label);
  }
}

/* Text on an opaque white box (a label over bars or lines), kept inside
 * the plot area where it can be. */
WG__PRIV void wg__plot_draw_boxed_text(wg__plot *p, int x, int y,
                                       const char *text) {
  int w = wg_image_text_width(text, p->s), h = 7 * p->s, m = p->s;
  if (x + w + m > p->x1) x = p->x1 - w - m;
  if (x - m < p->x0) x = p->x0 + m;
  wg__plot_rect(p->cv, wg__plot_clip_all(p->cv), x - m, y - m, w + 2 * m,
                h + 2 * m, wg__plot_white);
  wg__plot_text(p->cv, x, y, p->s, 0, WG__PLOT_MIDDLE, wg__plot_black, text);
}

/* Width of the marker and tolerance lines: two text pixels. */
#define WG__PLOT_MARK_W(p) (2 * (p)->s)

/* A crisp dashed line, vertical at x (vertical) or horizontal at y, across
 * the plot area: dashes 5 and gaps 3 text pixels long, from the x axis
 * (vertical) or the y axis. */
WG__PRIV void wg__plot_draw_dashed(wg__plot *p, double at, int vertical) {
  int w = WG__PLOT_MARK_W(p), q = wg__plot_snap(at, w);
  if (vertical)
    wg__plot_dashes(p->cv, wg__plot_clip_area(p), q, w, 1, p->y1, p->y0,
                    5 * p->s, 8 * p->s, wg__plot_black);
  else
    wg__plot_dashes(p->cv, wg__plot_clip_area(p), q, w, 0, p->x0, p->x1,
                    5 * p->s, 8 * p->s, wg__plot_black);
}

/* Everything around the data: grid, frame, ticks, labels, titles. */
WG__PRIV void wg__plot_draw_axes(wg__plot *p) {
  wg__plot_fill(p->cv, wg__plot_white);
  wg__plot_draw_grid(p);
  wg__plot_draw_frame(p);
  wg__plot_draw_tick_labels(p);
  wg__plot_draw_titles(p);
}

/* ---- plots: histogram ------------------------------------------------------
 */

/* The values' checks: finite, positive on a logarithmic axis. */
WG__PRIV wg_status wg__plot_check_values(const double *v, int n, int log,
                                         const char *what, int series,
                                         wg_error *err) {
  int i;
  for (i = 0; i < n; i++) {
    if (!(v[i] - v[i] == 0.0))
      return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, i,
                      "plot: %s %d of series %d is not finite", what, i,
                      series);
    if (log && v[i] <= 0.0)
      return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, i,
                      "plot: %s %d of series %d is %g, not > 0 on a "
                      "logarithmic axis",
                      what, i, series, v[i]);
  }
  return WG_OK;
}

/* The bin of v among `bins` equal ones of the x axis (equal in log10 on a
 * logarithmic one), v == hi in the last; -1 outside. */
WG__PRIV int wg__plot_bin(const wg__plot_axis *a, double v, int bins) {
  double t;
  int b;
  if (a->log && v <= 0.0) return -1;
  t = wg__plot_frac(a, v);
  if (!(t >= 0.0 && t <= 1.0)) return -1;
  b = (int)floor(t * bins);
  return b >= bins ? bins - 1 : b;
}

/* Count the values per bin; returns the largest count, *outside those
 * not in the range. */
WG__PRIV int wg__plot_count(const wg__plot_axis *a, const double *v, int n,
                            int bins, int *counts, int *outside) {
  int i, b, most = 0;
  memset(counts, 0, sizeof(int) * (size_t)bins);
  *outside = 0;
  for (i = 0; i < n; i++) {
    b = wg__plot_bin(a, v[i], bins);
    if (b < 0) {
      (*outside)++;
      continue;
    }
    if (++counts[b] > most) most = counts[b];
  }
  return most;
}

/* The histogram's x range from the data: [min(0, smallest), max(0,
 * largest)], or [smallest, largest] on a logarithmic axis, widened. */
WG__PRIV void wg__plot_histogram_range(const double *v, int n, int log,
                                       double *lo, double *hi) {
  int i;
  *lo = log ? v[0] : 0.0;
  *hi = log ? v[0] : 0.0;
  for (i = 0; i < n; i++) {
    if (v[i] < *lo) *lo = v[i];
    if (v[i] > *hi) *hi = v[i];
  }
  wg__plot_widen(lo, hi, log);
}

/* A histogram laid out and counted, ready to draw on either canvas. */
typedef struct wg__plot_histogram_job {
  wg__plot p;
  int counts[1000], outside;
} wg__plot_histogram_job;

/* The bars: bin b spans the b-th bins-th of the axis; a one-pixel gap
 * between bars when they are 4 pixels wide or more. */
WG__PRIV void wg__plot_draw_bars(wg__plot *p, const int *counts, int bins) {
  wg__draw_clip in = wg__plot_clip_area(p);
  double span = p->ax.p_hi - p->ax.p_lo;
  int b;
  for (b = 0; b < bins; b++) {
    int c0 = (int)floor(p->ax.p_lo + span * b / bins + 0.5);
    int c1 = (int)floor(p->ax.p_lo + span * (b + 1) / bins + 0.5), top;
    if (counts[b] == 0 || counts[b] < p->ay.lo) continue;
    top = counts[b] > p->ay.hi
              ? p->y0 /* above a given range: cut */
              : (int)floor(wg__plot_map(&p->ay, counts[b]) + 0.5);
    if (c1 - c0 >= 4) c1--;
    wg__plot_rect(p->cv, in, c0, top, c1 - c0, p->y1 - top, p->o.bar_rgba);
  }
}

/* The marker and tolerance lines with their labels, and the number of
 * values outside the range. */
WG__PRIV void wg__plot_draw_histogram_marks(wg__plot *p, int outside) {
  const wg_plot_options *o = &p->o;
  int row = p->y0 + 2 * p->s, step = 7 * p->s + 4 * p->s, col;
  int w = WG__PLOT_MARK_W(p);
  char buf[48];
  if (outside > 0) {
    snprintf(buf, sizeof buf, "%d outside", outside);
    wg__plot_draw_boxed_text(p, p->x1, row, buf);
    row += step;
  }
  if (o->has_marker && wg__plot_on_axis(&p->ax, o->marker)) {
    col = wg__plot_snap(wg__plot_map(&p->ax, o->marker), w);
    wg__plot_rect(p->cv, wg__plot_clip_area(p), col, p->y0, w, p->y1 - p->y0,
                  wg__plot_marker_rgba);
    wg__plot_draw_boxed_text(p, col + w + 2 * p->s, row, o->marker_label);
    row += step;
  }
  if (o->has_tolerance && wg__plot_on_axis(&p->ax, o->tolerance)) {
    double x = wg__plot_map(&p->ax, o->tolerance);
    wg__plot_draw_dashed(p, x, 1);
    wg__plot_draw_boxed_text(p, wg__plot_snap(x, w) + w + 2 * p->s, row, "tol");
  }
}

/* The histogram's checks (the canvas size first, as for an image). */
WG__PRIV wg_status wg__plot_histogram_check(int width, int height,
                                            const double *values, int n,
                                            const wg_plot_options *opt,
                                            wg_plot_options *o, int *given_x,
                                            int *given_y, wg_error *err) {
  wg_status st;
  if ((st = wg__plot_check_size(width, height, err)) != WG_OK) return st;
  if (n < 0 || (n > 0 && !values))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "plot: histogram of %d values at %p", n,
                    (const void *)values);
  if (n == 0)
    return wg__fail(err, WG_ERR_EMPTY, NULL, 0, -1, "plot: no values");
  if ((st = wg__plot_resolve_options(opt, width, o, err)) != WG_OK ||
      (st = wg__plot_check_values(values, n, o->log_x, "value", 0, err)) !=
          WG_OK ||
      (st = wg__plot_given_range(o->x_min, o->x_max, o->log_x, "x", given_x,
                                 err)) != WG_OK)
    return st;
  return wg__plot_given_range(o->y_min, o->y_max, o->log_y, "y", given_y,
                              err);
}

/* Check, lay out and count a histogram of width x height; nothing drawn. */
WG__PRIV wg_status wg__plot_histogram_prepare(wg__plot_histogram_job *h,
                                              int width, int height,
                                              const double *values, int n,
                                              const wg_plot_options *opt,
                                              wg_error *err) {
  wg__plot *p = &h->p;
  wg_plot_options o;
  int given, given_y, most, ok;
  wg_status st = wg__plot_histogram_check(width, height, values, n, opt, &o,
                                          &given, &given_y, err);
  if (st != WG_OK) return st;
  wg__plot_init(p, width, height, &o);
  if (given) {
    p->ax.lo = o.x_min;
    p->ax.hi = o.x_max;
  } else {
    wg__plot_histogram_range(values, n, o.log_x, &p->ax.lo, &p->ax.hi);
  }
  if ((st = wg__plot_check_span(&p->ax, "x", err)) != WG_OK) return st;
  /* first pass: the x range (its ticks) with room for counts up to n;
   * second: the counts' axis, the x range kept */
  p->ay.lo = o.log_y ? 0.5 : 0.0;
  p->ay.hi = n > 1 ? n : 1.0;
  ok = wg__plot_layout(p, !given && !o.log_x, 0, 1);
  if (ok) {
    most = wg__plot_count(&p->ax, values, n, o.bins, h->counts, &h->outside);
    p->ay.lo = given_y ? o.y_min : (o.log_y ? 0.5 : 0.0);
    p->ay.hi = given_y ? o.y_max : (most > p->ay.lo ? most : 1.0);
    ok = wg__plot_layout(p, 0, 0, !given_y);
  }
  return ok ? WG_OK : wg__plot_too_small(p, err);
}

WG__PRIV void wg__plot_histogram_draw(wg__plot_histogram_job *h,
                                      wg__plot_canvas *cv) {
  h->p.cv = cv;
  wg__plot_draw_axes(&h->p);
  wg__plot_draw_bars(&h->p, h->counts, h->p.o.bins);
  wg__plot_draw_histogram_marks(&h->p, h->outside);
}

WGDEF wg_status wg_plot_histogram(wg_image *img, const double *values, int n,
                                  const wg_plot_options *opt, wg_error *err) {
  wg__plot_histogram_job h;
  wg__plot_canvas cv;
  wg_status st;
  wg__clear_error(err);
  if (!img)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "plot: image is NULL");
  st = wg__plot_histogram_prepare(&h, img->width, img->height, values, n, opt,
                                  err);
  if (st != WG_OK) return st;
  wg__plot_canvas_image(&cv, img);
  wg__plot_histogram_draw(&h, &cv);
  return WG_OK;
}

WGDEF wg_status wg_plot_histogram_svg(int width, int height,
                                      const double *values, int n,
                                      const wg_plot_options *opt, char *buf,
                                      size_t capacity, size_t *length,
                                      wg_error *err) {
  wg__plot_histogram_job h;
  wg__plot_canvas cv;
  wg__sink s;
  wg_status st;
  wg__clear_error(err);
  st = wg__plot_histogram_prepare(&h, width, height, values, n, opt, err);
  if (st != WG_OK) return st;
  wg__sink_init(&s, buf, capacity, NULL);
  wg__plot_canvas_svg(&cv, &s, width, height);
  wg__svg_begin(&s, width, height);
  wg__plot_histogram_draw(&h, &cv);
  wg__svg_end(&s);
  return wg__sink_finish_memory(&s, length, err);
}

/* ---- plots: lines ----------------------------------------------------------
 */

/* Point i of a series (x NULL: x = i). */
WG__PRIV double wg__plot_px(const wg_plot_series *s, int i) {
  return s->x ? s->x[i] : (double)i;
}

/* The series' checks: sizes, finite and (log axes) positive coordinates;
 * *points their total. */
WG__PRIV wg_status wg__plot_check_series(const wg_plot_series *series, int num,
                                         const wg_plot_options *o, long *points,
                                         wg_error *err) {
  wg_status st;
  int i;
  *points = 0;
  for (i = 0; i < num; i++) {
    const wg_plot_series *s = &series[i];
    if (s->n < 0 || (s->n > 0 && !s->y))
      return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                      "plot: series %d has %d points at y = %p", i, s->n,
                      (const void *)s->y);
    if (s->x && (st = wg__plot_check_values(s->x, s->n, o->log_x, "x", i,
                                            err)) != WG_OK)
      return st;
    if (!s->x && o->log_x && s->n > 0) /* x = 0, 1, ...: 0 comes first */
      return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, 0,
                      "plot: x 0 of series %d is 0, not > 0 on a "
                      "logarithmic axis",
                      i);
    if ((st = wg__plot_check_values(s->y, s->n, o->log_y, "y", i, err)) !=
        WG_OK)
      return st;
    *points += s->n;
  }
  return WG_OK;
}

/* The data's bounding box over all series. */
WG__PRIV void wg__plot_series_bounds(const wg_plot_series *series, int num,
                                     double *x0, double *x1, double *y0,
                                     double *y1) {
  int i, j, first = 1;
  for (i = 0; i < num; i++)
    for (j = 0; j < series[i].n; j++) {
      double x = wg__plot_px(&series[i], j), y = series[i].y[j];
      if (first || x < *x0) *x0 = x;
      if (first || x > *x1) *x1 = x;
      if (first || y < *y0) *y0 = y;
      if (first || y > *y1) *y1 = y;
      first = 0;
    }
}

/* Series i's colour: its own, or the palette's. */
WG__PRIV const unsigned char *wg__plot_series_rgba(const wg_plot_series *s,
                                                   int i) {
  if (s->rgba[0] || s->rgba[1] || s->rgba[2] || s->rgba[3]) return s->rgba;
  return wg__plot_palette[i % 7];
}

/* One series: its polyline (clipped to the plot area and its frame), then
 * a disc at every point inside the ranges (whole, also on the frame). */
WG__PRIV void wg__plot_draw_series(wg__plot *p, const wg_plot_series *s,
                                   const unsigned char *rgba) {
  wg__draw_clip all = wg__plot_clip_all(p->cv);
  wg__draw_clip line = wg__draw_clip_to(all, p->x0 - p->lw, p->y0 - p->lw,
                                        p->x1 + p->lw, p->y1 + p->lw);
  int j, r = 3 * p->s + 1;
  wg__draw_clip dot =
      wg__draw_clip_to(all, p->x0 - r, p->y0 - r, p->x1 + r, p->y1 + r);
  for (j = 0; j + 1 < s->n; j++)
    wg__plot_segment(p->cv, line, wg__plot_map(&p->ax, wg__plot_px(s, j)),
                     wg__plot_map(&p->ay, s->y[j]),
                     wg__plot_map(&p->ax, wg__plot_px(s, j + 1)),
                     wg__plot_map(&p->ay, s->y[j + 1]), 1.5 * p->s, rgba);
  for (j = 0; j < s->n; j++) {
    double x = wg__plot_px(s, j), y = s->y[j];
    if (!wg__plot_on_axis(&p->ax, x) || !wg__plot_on_axis(&p->ay, y)) continue;
    x = wg__plot_map(&p->ax, x);
    y = wg__plot_map(&p->ay, y);
    wg__plot_segment(p->cv, dot, x, y, x, y, 5.0 * p->s, rgba);
  }
}

/* How many points of the series fall in the box [x, x + w) x [y, y + h). */
WG__PRIV long wg__plot_points_in(const wg__plot *p,
                                 const wg_plot_series *series, int num, int x,
                                 int y, int w, int h) {
  long count = 0;
  int i, j;
  for (i = 0; i < num; i++)
    for (j = 0; j < series[i].n; j++) {
      double px = wg__plot_map(&p->ax, wg__plot_px(&series[i], j));
      double py = wg__plot_map(&p->ay, series[i].y[j]);
      if (px >= x && px < x + w && py >= y && py < y + h) count++;
    }
  return count;
}

/* The legend's box: w x h for the labelled series (*rows of them) at
 * (*bx, *by), the corner of the plot area that covers the fewest points
 * (top right first on a tie). 0 when there is none or it would not fit. */
WG__PRIV int wg__plot_legend_box(const wg__plot *p,
                                 const wg_plot_series *series, int num,
                                 int *bx, int *by, int *w, int *h) {
  int i, k, rows = 0, widest = 0, m = 4 * p->s, inset = 3 * p->s;
  long best = -1;
  for (i = 0; i < num; i++) {
    int tw = series[i].label ? wg_image_text_width(series[i].label, p->s) : 0;
    if (!series[i].label || !series[i].label[0]) continue;
    rows++;
    if (tw > widest) widest = tw;
  }
  *w = m + 3 * p->cell_w + p->gap + widest + m;
  *h = m + rows * (7 * p->s) + (rows - 1) * 4 * p->s + m;
  if (rows == 0 || *w + 2 * inset > p->x1 - p->x0 ||
      *h + 2 * inset > p->y1 - p->y0)
    return 0;
  for (k = 0; k < 4; k++) {
    int x = k % 2 == 0 ? p->x1 - inset - *w : p->x0 + inset;
    int y = k < 2 ? p->y0 + inset : p->y1 - inset - *h;
    long n = wg__plot_points_in(p, series, num, x, y, *w, *h);
    if (best < 0 || n < best) {
      best = n;
      *bx = x;
      *by = y;
    }
  }
  return 1;
}

/* The legend of the labelled series: a grey-bordered white box, each row a
 * sample of the line with its disc, then the label. */
WG__PRIV void wg__plot_draw_legend(wg__plot *p, const wg_plot_series *series,
                                   int num) {
  static const unsigned char border[4] = {150, 150, 150, 255};
  wg__draw_clip c = wg__plot_clip_all(p->cv);
  int i, m = 4 * p->s, sample = 3 * p->cell_w, bx = 0, by = 0, w, h, y;
  if (!wg__plot_legend_box(p, series, num, &bx, &by, &w, &h)) return;
  wg__plot_rect(p->cv, c, bx, by, w, h, border);
  wg__plot_rect(p->cv, c, bx + 1, by + 1, w - 2, h - 2, wg__plot_white);
  for (i = 0, y = by + m; i < num; i++) {
    const unsigned char *rgba = wg__plot_series_rgba(&series[i], i);
    double mid = y + 3.5 * p->s;
    if (!series[i].label || !series[i].label[0]) continue;
    wg__plot_segment(p->cv, c, bx + m, mid, bx + m + sample, mid, 1.5 * p->s,
                     rgba);
    wg__plot_segment(p->cv, c, bx + m + 0.5 * sample, mid,
                     bx + m + 0.5 * sample, mid, 5.0 * p->s, rgba);
    wg__plot_text(p->cv, bx + m + sample + p->gap, y, p->s, 0, WG__PLOT_START,
                  wg__plot_black, series[i].label);
    y += 11 * p->s;
  }
}

/* The horizontal tolerance line and its label at the right end, above the
 * line (below it when there is no room above). */
WG__PRIV void wg__plot_draw_lines_tolerance(wg__plot *p) {
  double yy;
  int row, ty;
  if (!p->o.has_tolerance || !wg__plot_on_axis(&p->ay, p->o.tolerance))
    return;
  yy = wg__plot_map(&p->ay, p->o.tolerance);
  wg__plot_draw_dashed(p, yy, 0);
  row = wg__plot_snap(yy, WG__PLOT_MARK_W(p));
  ty = row - 3 * p->s - 7 * p->s;
  if (ty < p->y0 + 2 * p->s) ty = row + WG__PLOT_MARK_W(p) + 3 * p->s;
  wg__plot_draw_boxed_text(p, p->x1, ty, "tol");
}

/* The line plot's checks (the canvas size first, as for an image). */
WG__PRIV wg_status wg__plot_lines_check(int width, int height,
                                        const wg_plot_series *series,
                                        int num_series,
                                        const wg_plot_options *opt,
                                        wg_plot_options *o, int *given_x,
                                        int *given_y, wg_error *err) {
  long points;
  wg_status st;
  if ((st = wg__plot_check_size(width, height, err)) != WG_OK) return st;
  if (num_series < 0 || (num_series > 0 && !series))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "plot: %d series at %p", num_series, (const void *)series);
  if ((st = wg__plot_resolve_options(opt, width, o, err)) != WG_OK ||
      (st = wg__plot_check_series(series, num_series, o, &points, err)) !=
          WG_OK ||
      (st = wg__plot_given_range(o->x_min, o->x_max, o->log_x, "x", given_x,
                                 err)) != WG_OK ||
      (st = wg__plot_given_range(o->y_min, o->y_max, o->log_y, "y", given_y,
                                 err)) != WG_OK)
    return st;
  if (points == 0)
    return wg__fail(err, WG_ERR_EMPTY, NULL, 0, -1, "plot: no points");
  return WG_OK;
}

/* Check and lay out a line plot of width x height; nothing drawn. */
WG__PRIV wg_status wg__plot_lines_prepare(wg__plot *p, int width, int height,
                                          const wg_plot_series *series,
                                          int num_series,
                                          const wg_plot_options *opt,
                                          wg_error *err) {
  wg_plot_options o;
  int given_x, given_y;
  wg_status st = wg__plot_lines_check(width, height, series, num_series, opt,
                                      &o, &given_x, &given_y, err);
  if (st != WG_OK) return st;
  wg__plot_init(p, width, height, &o);
  wg__plot_series_bounds(series, num_series, &p->ax.lo, &p->ax.hi, &p->ay.lo,
                         &p->ay.hi);
  if (given_x) {
    p->ax.lo = o.x_min;
    p->ax.hi = o.x_max;
  } else {
    wg__plot_widen(&p->ax.lo, &p->ax.hi, o.log_x);
  }
  if (given_y) {
    p->ay.lo = o.y_min;
    p->ay.hi = o.y_max;
  } else {
    wg__plot_widen(&p->ay.lo, &p->ay.hi, o.log_y);
  }
  if ((st = wg__plot_check_span(&p->ax, "x", err)) != WG_OK ||
      (st = wg__plot_check_span(&p->ay, "y", err)) != WG_OK)
    return st;
  return wg__plot_layout(p, !given_x, !given_y, 0) ? WG_OK
                                                   : wg__plot_too_small(p, err);
}

WG__PRIV void wg__plot_lines_draw(wg__plot *p, wg__plot_canvas *cv,
                                  const wg_plot_series *series,
                                  int num_series) {
  int i;
  p->cv = cv;
  wg__plot_draw_axes(p);
  wg__plot_draw_lines_tolerance(p);
  for (i = 0; i < num_series; i++)
    wg__plot_draw_series(p, &series[i], wg__plot_series_rgba(&series[i], i));
  wg__plot_draw_legend(p, series, num_series);
}

WGDEF wg_status wg_plot_lines(wg_image *img, const wg_plot_series *series,
                              int num_series, const wg_plot_options *opt,
                              wg_error *err) {
  wg__plot p;
  wg__plot_canvas cv;
  wg_status st;
  wg__clear_error(err);
  if (!img)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "plot: image is NULL");
  st = wg__plot_lines_prepare(&p, img->width, img->height, series, num_series,
                              opt, err);
  if (st != WG_OK) return st;
  wg__plot_canvas_image(&cv, img);
  wg__plot_lines_draw(&p, &cv, series, num_series);
  return WG_OK;
}

WGDEF wg_status wg_plot_lines_svg(int width, int height,
                                  const wg_plot_series *series, int num_series,
                                  const wg_plot_options *opt, char *buf,
                                  size_t capacity, size_t *length,
                                  wg_error *err) {
  wg__plot p;
  wg__plot_canvas cv;
  wg__sink s;
  wg_status st;
  wg__clear_error(err);
  st = wg__plot_lines_prepare(&p, width, height, series, num_series, opt, err);
  if (st != WG_OK) return st;
  wg__sink_init(&s, buf, capacity, NULL);
  wg__plot_canvas_svg(&cv, &s, width, height);
  wg__svg_begin(&s, width, height);
  wg__plot_lines_draw(&p, &cv, series, num_series);
  wg__svg_end(&s);
  return wg__sink_finish_memory(&s, length, err);
}
/* ---- palette and colour maps ---------------------------------------------- */

/* 64 colours, greedy farthest-point sampling of the sRGB grid (step 15) in
 * CIELAB under D65, lightness 38..88, from (31, 119, 180): each colour is
 * the one farthest (CIE76) from those before it. */
static const unsigned char wg__palette64[64 * 3] = {
    31, 119, 180, 0, 255, 0, 255, 0, 0, 255, 0, 255, 120, 120, 15,
    0, 240, 210, 255, 120, 165, 0, 90, 255, 225, 210, 195, 255, 150, 0,
    195, 225, 0, 0, 105, 90, 0, 165, 45, 165, 60, 30, 150, 60, 165,
    225, 180, 255, 135, 90, 105, 105, 0, 255, 180, 225, 135, 120, 225, 255,
    255, 30, 180, 255, 0, 90, 255, 165, 120, 45, 135, 255, 240, 210, 90,
    30, 105, 30, 255, 135, 255, 150, 30, 210, 0, 240, 150, 180, 0, 105,
    135, 135, 105, 135, 240, 75, 165, 105, 0, 150, 165, 195, 120, 165, 0,
    255, 105, 60, 165, 120, 255, 105, 180, 135, 105, 90, 165, 255, 180, 195,
    180, 75, 90, 165, 105, 75, 180, 105, 165, 75, 105, 120, 0, 180, 180,
    210, 180, 120, 135, 180, 255, 195, 0, 15, 165, 225, 210, 255, 195, 0,
    195, 0, 180, 255, 120, 120, 255, 30, 135, 75, 75, 195, 225, 90, 180,
    105, 165, 75, 0, 165, 210, 15, 180, 105, 195, 30, 60, 225, 90, 255,
    0, 225, 90, 180, 150, 0, 180, 150, 150, 195, 225, 90,
};

WGDEF void wg_palette_color(int index, unsigned char rgb[3]) {
  if (!rgb) return;
  if (index < 0) {
    rgb[0] = rgb[1] = rgb[2] = 200;
    return;
  }
  memcpy(rgb, wg__palette64 + 3 * (index % 64), 3);
}

/* Control points at t = 0, 1/4, 1/2, 3/4, 1, interpolated linearly in
 * sRGB: approximations of viridis (van der Walt and Smith 2015) and of
 * Moreland's cool-warm map ("Diverging color maps for scientific
 * visualization", 2009). */
static const unsigned char wg__cmap_seq[15] = {68,  1,   84,  59,  82,
                                               139, 33,  145, 140, 94,
                                               201, 98,  253, 231, 37};
static const unsigned char wg__cmap_div[15] = {59,  76,  192, 144, 178,
                                               254, 221, 221, 221, 245,
                                               156, 125, 180, 4,   38};

WGDEF void wg_colormap_color(wg_colormap map, double t, unsigned char rgb[3]) {
  const unsigned char *c =
      map == WG_COLORMAP_DIVERGING ? wg__cmap_div : wg__cmap_seq;
  double x;
  int i, k;
  if (!rgb) return;
  if (t != t) {
    rgb[0] = rgb[1] = rgb[2] = 0;
    return;
  }
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  x = 4.0 * t;
  i = x >= 4.0 ? 3 : (int)x;
  x -= i;
  for (k = 0; k < 3; k++)
    rgb[k] = (unsigned char)floor(c[3 * i + k] +
                                  x * (c[3 * i + 3 + k] - c[3 * i + k]) + 0.5);
}

/* ---- mesh rendering: state ------------------------------------------------ */

/* The resolved options, the camera and the workspace of one render. The
 * sample grid is the image's pixels times ss in each direction; the mesh
 * is framed in the viewport (the image minus the legend strip). */
typedef struct wg__rd {
  const wg_mesh *m;
  const wg_render_options *o;
  wg_shading shading;
  wg_colormap cmap;
  int W, H, ss, sw, sh, view_w; /* pixels; samples; viewport width (px) */
  int legend, nlines, ntri, scalar; /* scalar: a colour map is shown */
  double c[3], right[3], up[3], back[3], eye[3];
  double radius, near_z, zebra_period;
  double smin, smax, iso_sp[2];
  unsigned char bg[4], base[3];
  int *tri;      /* 4 per triangle: three vertices, the face */
  double *fn;    /* 3 per face: unit normal */
  double *vn;    /* 3 per vertex: unit area-weighted normal */
  double *proj;  /* 4 per vertex: sample x, y, depth key (larger is
                    nearer), perspective weight 1/z (1 orthographic) */
  float *depth;  /* per sample: the depth key shifted to be >= 1 (0: none) */
  int *tid;      /* per sample: triangle, -1 background */
  float *bary;   /* 2 per sample: barycentrics of the triangle's 2nd and
                    3rd vertex, perspective-correct */
  int *level;    /* 2 per sample: isoline levels (nlines > 0) */
  unsigned char *mark; /* per sample: 0, or 1 outline, 2 / 3 isoline 0 / 1 */
  double *tmp;   /* scalar copies for the percentiles */
  void *block;
  wg_allocator a;
} wg__rd;

/* Resolve the option enums and numbers (zero = default) and check them. */
WG__PRIV wg_status wg__rd_resolve(wg__rd *r, wg_error *err) {
  const wg_render_options *o = r->o;
  const wg_view *v = &o->view;
  if ((int)o->shading < 0 || o->shading >= WG_SHADING_COUNT ||
      (int)o->colormap < 0 || o->colormap >= WG_COLORMAP_COUNT ||
      (int)o->outline < 0 || o->outline >= WG_OUTLINE_COUNT ||
      (int)v->projection < 0 || v->projection >= WG_PROJECTION_COUNT)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "render: shading, colormap, outline or projection out "
                    "of range");
  if (o->supersample < 0 || o->supersample > 4 || o->zebra_stripes < 0 ||
      o->zebra_stripes > 1000)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "render: supersample %d (0 to 4) or zebra_stripes %d "
                    "(0 to 1000)", o->supersample, o->zebra_stripes);
  if (!(v->zoom >= 0.0 && v->zoom <= 1e6) ||
      !(v->fov_deg == 0.0 || (v->fov_deg >= 1.0 && v->fov_deg <= 120.0)) ||
      (v->set && !(fabs(v->azimuth_deg) <= 1e6 &&
                   fabs(v->elevation_deg) <= 90.0)))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "render: view zoom %g (0 to 1e6), fov %g (1 to 120), "
                    "elevation %g (-90 to 90) or azimuth %g", v->zoom,
                    v->fov_deg, v->elevation_deg, v->azimuth_deg);
  if (o->outline == WG_OUTLINE_LABELS && !o->face_labels)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "render: label outlines need face_labels");
  if (!(o->isoline_spacing[0] >= 0.0) || !(o->isoline_spacing[1] >= 0.0) ||
      !(fabs(o->scalar_min) < HUGE_VAL) || !(fabs(o->scalar_max) < HUGE_VAL) ||
      ((o->scalar_min != 0.0 || o->scalar_max != 0.0) &&
       !(o->scalar_min < o->scalar_max)))
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "render: isoline spacing must be >= 0 and the scalar "
                    "range finite with min < max");
  r->shading = o->shading == WG_SHADING_DEFAULT ? WG_SHADING_SMOOTH : o->shading;
  r->ss = o->supersample ? o->supersample : 2;
  if (o->background[0] | o->background[1] | o->background[2] |
      o->background[3])
    memcpy(r->bg, o->background, 4);
  else
    memset(r->bg, 255, 4);
  if (o->base_rgb[0] | o->base_rgb[1] | o->base_rgb[2])
    memcpy(r->base, o->base_rgb, 3);
  else
    memset(r->base, 200, 3);
  return WG_OK;
}

/* Every position finite, and the scalars given: the first bad one named. */
WG__PRIV wg_status wg__rd_check_data(const wg__rd *r, wg_error *err) {
  const wg_mesh *m = r->m;
  const wg_render_options *o = r->o;
  int i, k;
  for (i = 0; i < 3 * m->num_vertices; i++)
    if (!(fabs(m->positions[i]) < HUGE_VAL))
      return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, i / 3,
                      "render: vertex %d has a non-finite coordinate", i / 3);
  for (i = 0; i < m->num_vertices; i++) {
    if (o->vertex_scalar && !(fabs(o->vertex_scalar[i]) < HUGE_VAL))
      return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, i,
                      "render: vertex_scalar of vertex %d is not finite", i);
    for (k = 0; k < 2; k++)
      if (o->isoline_scalar[k] && !(fabs(o->isoline_scalar[k][i]) < HUGE_VAL))
        return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, i,
                        "render: isoline_scalar[%d] of vertex %d is not "
                        "finite", k, i);
  }
  if (o->face_scalar && !o->face_rgb && !o->face_labels && !o->vertex_scalar)
    for (i = 0; i < m->num_faces; i++)
      if (!(fabs(o->face_scalar[i]) < HUGE_VAL))
        return wg__fail(err, WG_ERR_NONFINITE, NULL, 0, i,
                        "render: face_scalar of face %d is not finite", i);
  return WG_OK;
}

/* One allocation for the workspace: the arrays' sizes in bytes, each
 * rounded up to 16, overflow-checked. */
WG__PRIV wg_status wg__rd_alloc(wg__rd *r, wg_error *err) {
  size_t ns = (size_t)r->sw * (size_t)r->sh, nv = (size_t)r->m->num_vertices;
  size_t nf = (size_t)r->m->num_faces, sz[9], off[9], total = 0;
  size_t nl = r->nlines ? 2 : 0;
  int i, ok = 1;
  char *b;
  ok &= wg__mul_size((size_t)r->ntri, 4 * sizeof(int), &sz[0]);
  ok &= wg__mul_size(nf, 3 * sizeof(double), &sz[1]);
  ok &= wg__mul_size(nv, 3 * sizeof(double), &sz[2]);
  ok &= wg__mul_size(nv, 4 * sizeof(double), &sz[3]);
  ok &= wg__mul_size(ns, sizeof(float), &sz[4]);
  ok &= wg__mul_size(ns, sizeof(int), &sz[5]);
  ok &= wg__mul_size(ns, 2 * sizeof(float), &sz[6]);
  ok &= wg__mul_size(ns, nl * sizeof(int) + 1, &sz[7]);
  ok &= wg__mul_size(nv > nf ? nv : nf, sizeof(double), &sz[8]);
  for (i = 0; i < 9 && ok; i++) {
    off[i] = total;
    ok &= wg__add_size(total, (sz[i] + 15) & ~(size_t)15, &total);
  }
  if (!ok)
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1,
                    "render: workspace size overflows");
  r->block = wg__alloc_array(&r->a, total, 1);
  if (!r->block)
    return wg__fail(err, WG_ERR_NOMEM, NULL, 0, -1,
                    "render: out of memory for the %d x %d samples", r->sw,
                    r->sh);
  b = (char *)r->block;
  r->tri = (int *)(void *)(b + off[0]);
  r->fn = (double *)(void *)(b + off[1]);
  r->vn = (double *)(void *)(b + off[2]);
  r->proj = (double *)(void *)(b + off[3]);
  r->depth = (float *)(void *)(b + off[4]);
  r->tid = (int *)(void *)(b + off[5]);
  r->bary = (float *)(void *)(b + off[6]);
  r->level = (int *)(void *)(b + off[7]);
  r->mark = (unsigned char *)(b + off[7] + ns * nl * sizeof(int));
  r->tmp = (double *)(void *)(b + off[8]);
  return WG_OK;
}

/* ---- mesh rendering: geometry --------------------------------------------- */

/* Faces fanned from their first corner; face normals by Newell's method,
 * vertex normals as the area-weighted sum of their faces' normals
 * (Max 1999 compares the weightings; area weighting is the usual). */
WG__PRIV void wg__rd_triangles_normals(wg__rd *r) {
  const wg_mesh *m = r->m;
  int f, k, t = 0;
  memset(r->vn, 0, sizeof(double) * 3 * (size_t)m->num_vertices);
  for (f = 0; f < m->num_faces; f++) {
    int b = m->face_offsets[f], e = m->face_offsets[f + 1];
    double area = wg_mesh_face_normal(m, f, r->fn + 3 * f);
    for (k = b; k < e; k++) {
      double *n = r->vn + 3 * m->face_vertices[k];
      n[0] += area * r->fn[3 * f];
      n[1] += area * r->fn[3 * f + 1];
      n[2] += area * r->fn[3 * f + 2];
    }
    for (k = b + 1; k + 1 < e; k++, t++) {
      r->tri[4 * t] = m->face_vertices[b];
      r->tri[4 * t + 1] = m->face_vertices[k];
      r->tri[4 * t + 2] = m->face_vertices[k + 1];
      r->tri[4 * t + 3] = f;
    }
  }
  for (k = 0; k < m->num_vertices; k++) wg__normalize3(r->vn + 3 * k);
}

/* The camera from the view: centre and radius of the bounding box, the
 * orthonormal frame (right, up, back = towards the eye), the eye at the
 * distance where the bounding sphere fills the field of view. The zebra's eye is the perspective eye even for orthographic
 * pictures, so that reflections vary over a plane. */
WG__PRIV void wg__rd_camera(wg__rd *r) {
  const wg_mesh *m = r->m;
  const wg_view *v = &r->o->view;
  double lo[3], hi[3], az, el, half;
  double fov = v->fov_deg > 0.0 ? v->fov_deg : 30.0, dist;
  int i, k;
  const double deg = 3.14159265358979323846 / 180.0;
  for (k = 0; k < 3; k++) lo[k] = hi[k] = m->num_vertices ? m->positions[k] : 0;
  for (i = 0; i < m->num_vertices; i++)
    for (k = 0; k < 3; k++) {
      double x = m->positions[3 * i + k];
      lo[k] = x < lo[k] ? x : lo[k];
      hi[k] = x > hi[k] ? x : hi[k];
    }
  for (k = 0; k < 3; k++) r->c[k] = 0.5 * (lo[k] + hi[k]);
  r->radius = 0.5 * sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) +
                         (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                         (hi[2] - lo[2]) * (hi[2] - lo[2]));
  if (!(r->radius > 0.0)) r->radius = 1.0;
  az = (v->set ? v->azimuth_deg : -60.0) * deg;
  el = (v->set ? v->elevation_deg : 35.0) * deg;
  r->back[0] = cos(el) * cos(az);
  r->back[1] = cos(el) * sin(az);
  r->back[2] = sin(el);
  r->right[0] = -sin(az);
  r->right[1] = cos(az);
  r->right[2] = 0.0;
  wg__cross3(r->up, r->back, r->right);
  half = 0.5 * fov * deg;
  dist = r->radius / sin(half);
  for (k = 0; k < 3; k++) r->eye[k] = r->c[k] + dist * r->back[k];
  r->near_z = 1e-6 * r->radius;
  r->zebra_period = 2.0 * half /
                    (r->o->zebra_stripes ? r->o->zebra_stripes : 10);
}

/* Vertex v in camera units: x right, y up (orthographic: lengths on the
 * image plane; perspective: the slopes x/z, y/z), a depth key that is
 * linear in screen space (orthographic: the height towards the eye;
 * perspective: 1/z, Foley et al. sec. 15.4) and larger when nearer, and
 * the perspective weight 1/z (1 orthographic; 0 behind the eye). */
WG__PRIV void wg__rd_camera_coords(const wg__rd *r, int v, double *out) {
  double q[3], x, y, z;
  int persp = r->o->view.projection == WG_PROJECTION_PERSPECTIVE;
  wg__sub3(q, r->m->positions + 3 * v, persp ? r->eye : r->c);
  x = wg__dot3(q, r->right);
  y = wg__dot3(q, r->up);
  z = wg__dot3(q, r->back);
  if (persp) {
    double w = -z > r->near_z ? 1.0 / -z : 0.0;
    out[0] = x * w;
    out[1] = y * w;
    out[2] = out[3] = w;
  } else {
    out[0] = x;
    out[1] = y;
    out[2] = z;
    out[3] = 1.0;
  }
}

/* Frame the mesh: at zoom 1 its projected bounding box fills 90 % of the
 * viewport in its tighter direction, centred; then every vertex goes to
 * the sample grid (x right, y down), its depth key to [1, 2]. */
WG__PRIV void wg__rd_project_all(wg__rd *r) {
  double lo[2] = {HUGE_VAL, HUGE_VAL}, hi[2] = {-HUGE_VAL, -HUGE_VAL};
  double zoom = r->o->view.zoom > 0.0 ? r->o->view.zoom : 1.0, sx, sy, sc;
  double kmin = HUGE_VAL, kmax = -HUGE_VAL;
  int v, k;
  for (v = 0; v < r->m->num_vertices; v++) {
    double *p = r->proj + 4 * v;
    wg__rd_camera_coords(r, v, p);
    if (p[3] == 0.0) continue;
    for (k = 0; k < 2; k++) {
      lo[k] = p[k] < lo[k] ? p[k] : lo[k];
      hi[k] = p[k] > hi[k] ? p[k] : hi[k];
    }
    kmin = p[2] < kmin ? p[2] : kmin;
    kmax = p[2] > kmax ? p[2] : kmax;
  }
  if (!(hi[0] >= lo[0])) lo[0] = lo[1] = hi[0] = hi[1] = 0.0;
  sx = hi[0] - lo[0] > 0.0 ? (double)r->view_w * r->ss / (hi[0] - lo[0])
                          : HUGE_VAL;
  sy = hi[1] - lo[1] > 0.0 ? (double)r->sh / (hi[1] - lo[1]) : HUGE_VAL;
  sc = sx < sy ? sx : sy;
  if (!(sc < HUGE_VAL)) sc = 1.0;
  sc *= 0.9 * zoom;
  for (v = 0; v < r->m->num_vertices; v++) {
    double *p = r->proj + 4 * v;
    p[0] = 0.5 * r->view_w * r->ss + sc * (p[0] - 0.5 * (lo[0] + hi[0]));
    p[1] = 0.5 * r->sh - sc * (p[1] - 0.5 * (lo[1] + hi[1]));
    /* depth keys to [1, 2], so that a zeroed buffer means "nothing" and
     * floats keep 2^-23 of the depth range */
    p[2] = 1.0 + (kmax > kmin ? (p[2] - kmin) / (kmax - kmin) : 0.0);
  }
}

/* ---- mesh rendering: rasterisation ---------------------------------------- */

/* Twice the signed area of (a, b, p): the edge function of Pineda (1988),
 * proportional to the barycentric coordinate of the third vertex. It is
 * evaluated from the endpoint of the lower index so that two triangles
 * sharing an edge get exactly opposite values: a sample centre on the edge
 * belongs to both (no cracks; the z-test decides). */
WG__PRIV double wg__rd_edge(const wg__rd *r, int ia, int ib, double px,
                            double py) {
  const double *a = r->proj + 4 * (ia < ib ? ia : ib);
  const double *b = r->proj + 4 * (ia < ib ? ib : ia);
  double e = (b[0] - a[0]) * (py - a[1]) - (b[1] - a[1]) * (px - a[0]);
  return ia < ib ? e : -e;
}

/* The bounding box of the triangle's sample centres, clipped to the grid;
 * 0 when empty. */
WG__PRIV int wg__rd_tri_box(const wg__rd *r, const double *p0,
                            const double *p1, const double *p2, int *box) {
  double x0 = p0[0], x1 = p0[0], y0 = p0[1], y1 = p0[1];
  x0 = p1[0] < x0 ? p1[0] : x0; x0 = p2[0] < x0 ? p2[0] : x0;
  x1 = p1[0] > x1 ? p1[0] : x1; x1 = p2[0] > x1 ? p2[0] : x1;
  y0 = p1[1] < y0 ? p1[1] : y0; y0 = p2[1] < y0 ? p2[1] : y0;
  y1 = p1[1] > y1 ? p1[1] : y1; y1 = p2[1] > y1 ? p2[1] : y1;
  if (!(x1 >= 0.0 && y1 >= 0.0 && x0 < r->sw && y0 < r->sh)) return 0;
  box[0] = (int)ceil((x0 > 0.0 ? x0 : 0.0) - 0.5);
  box[1] = (int)floor((x1 < r->sw ? x1 : r->sw) - 0.5);
  box[2] = (int)ceil((y0 > 0.0 ? y0 : 0.0) - 0.5);
  box[3] = (int)floor((y1 < r->sh ? y1 : r->sh) - 0.5);
  box[0] = box[0] < 0 ? 0 : box[0];
  box[2] = box[2] < 0 ? 0 : box[2];
  box[1] = box[1] >= r->sw ? r->sw - 1 : box[1];
  box[3] = box[3] >= r->sh ? r->sh - 1 : box[3];
  return box[0] <= box[1] && box[2] <= box[3];
}

/* Triangle t into the z-buffer: every sample centre inside it (both
 * windings: surfaces are seen from either side) whose depth key beats the
 * stored one takes the triangle and its perspective-correct barycentrics
 * (b_i w_i / sum_j b_j w_j, w = 1/z). */
WG__PRIV void wg__rd_raster_triangle(wg__rd *r, int t) {
  const int *tv = r->tri + 4 * t;
  const double *p0 = r->proj + 4 * tv[0], *p1 = r->proj + 4 * tv[1];
  const double *p2 = r->proj + 4 * tv[2];
  int i, j, box[4];
  if (p0[3] == 0.0 || p1[3] == 0.0 || p2[3] == 0.0 ||
      !wg__rd_tri_box(r, p0, p1, p2, box))
    return;
  for (j = box[2]; j <= box[3]; j++)
    for (i = box[0]; i <= box[1]; i++) {
      double px = i + 0.5, py = j + 0.5, e0, e1, e2, area, key, q;
      size_t s = (size_t)j * (size_t)r->sw + (size_t)i;
      e0 = wg__rd_edge(r, tv[1], tv[2], px, py);
      e1 = wg__rd_edge(r, tv[2], tv[0], px, py);
      e2 = wg__rd_edge(r, tv[0], tv[1], px, py);
      area = e0 + e1 + e2;
      if (area < 0.0) e0 = -e0, e1 = -e1, e2 = -e2, area = -area;
      if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0 || !(area > 0.0)) continue;
      e0 /= area;
      e1 /= area;
      e2 /= area;
      key = e0 * p0[2] + e1 * p1[2] + e2 * p2[2];
      if (!((float)key > r->depth[s])) continue;
      r->depth[s] = (float)key;
      r->tid[s] = t;
      q = e0 * p0[3] + e1 * p1[3] + e2 * p2[3];
      r->bary[2 * s] = (float)(e1 * p1[3] / q);
      r->bary[2 * s + 1] = (float)(e2 * p2[3] / q);
    }
}

/* ---- mesh rendering: shading ---------------------------------------------- */

/* A value of sample s interpolated from per-vertex data. */
WG__PRIV double wg__rd_interp(const wg__rd *r, size_t s, const double *vals) {
  const int *tv = r->tri + 4 * r->tid[s];
  double b1 = r->bary[2 * s], b2 = r->bary[2 * s + 1];
  return (1.0 - b1 - b2) * vals[tv[0]] + b1 * vals[tv[1]] + b2 * vals[tv[2]];
}

/* Position and unit normal of sample s (flat or interpolated normal,
 * turned towards the viewer). */
WG__PRIV void wg__rd_surface(const wg__rd *r, size_t s, double *p, double *n) {
  const int *tv = r->tri + 4 * r->tid[s];
  double b[3], e[3];
  int k, c;
  b[1] = r->bary[2 * s];
  b[2] = r->bary[2 * s + 1];
  b[0] = 1.0 - b[1] - b[2];
  for (k = 0; k < 3; k++) {
    p[k] = 0.0;
    n[k] = r->shading == WG_SHADING_SMOOTH ? 0.0 : r->fn[3 * tv[3] + k];
    for (c = 0; c < 3; c++) {
      p[k] += b[c] * r->m->positions[3 * tv[c] + k];
      if (r->shading == WG_SHADING_SMOOTH) n[k] += b[c] * r->vn[3 * tv[c] + k];
    }
  }
  if (wg__normalize3(n) == 0.0) memcpy(n, r->fn + 3 * tv[3], sizeof(double) * 3);
  if (r->o->view.projection == WG_PROJECTION_PERSPECTIVE)
    wg__sub3(e, r->eye, p);
  else
    memcpy(e, r->back, sizeof e);
  if (wg__dot3(n, e) < 0.0)
    for (k = 0; k < 3; k++) n[k] = -n[k];
}

/* Zebra stripes: the view ray d from the (perspective) eye reflects to
 * r = d - 2 (d.n) n, which looks up a cylinder of stripes whose axis lies
 * in the image plane at 45 degrees (a = (right + up) / sqrt 2, b = (up -
 * right) / sqrt 2): the stripe coordinate is the angle atan2(r.b, r.back).
 * Over a plane the stripes are straight lines (the angle depends on one
 * combination of the image coordinates); wherever the normal jumps (a
 * kink between panels) they break, whichever way the seam runs, because
 * the jump always has a component across the diagonal stripes. */
WG__PRIV double wg__rd_zebra(const wg__rd *r, const double *p, const double *n) {
  double d[3], rr[3], t, dn, rb;
  int k;
  wg__sub3(d, p, r->eye);
  wg__normalize3(d);
  dn = wg__dot3(d, n);
  for (k = 0; k < 3; k++) rr[k] = d[k] - 2.0 * dn * n[k];
  rb = (wg__dot3(rr, r->up) - wg__dot3(rr, r->right)) * 0.70710678118654752;
  t = atan2(rb, wg__dot3(rr, r->back)) / r->zebra_period;
  return ((long)floor(t) & 1) ? 0.08 : 0.96;
}

/* Base colour of sample s, in 0..1. */
WG__PRIV void wg__rd_base_color(const wg__rd *r, size_t s, double *rgb) {
  const wg_render_options *o = r->o;
  int f = r->tri[4 * r->tid[s] + 3], k;
  unsigned char c[3];
  double v;
  if (o->face_rgb) {
    memcpy(c, o->face_rgb + 3 * f, 3);
  } else if (o->face_labels) {
    wg_palette_color(o->face_labels[f], c);
  } else if (o->vertex_scalar || o->face_scalar) {
    v = o->vertex_scalar ? wg__rd_interp(r, s, o->vertex_scalar)
                         : o->face_scalar[f];
    wg_colormap_color(r->cmap, (v - r->smin) / (r->smax - r->smin), c);
  } else {
    memcpy(c, r->base, 3);
  }
  for (k = 0; k < 3; k++) rgb[k] = c[k] / 255.0;
}

/* Colour of sample s in 0..1: background, a line, the zebra, or the base
 * colour under a Lambert key light from slightly above and left of the
 * camera plus ambient: 0.3 + 0.7 max(0, n.l), for a colour map 0.55 +
 * 0.45 max(0, n.l). */
WG__PRIV void wg__rd_sample_color(const wg__rd *r, size_t s, double *rgb) {
  static const double line_rgb[4][3] = {{0, 0, 0},
                                        {0.16, 0.16, 0.16},
                                        {0.70, 0.08, 0.08},
                                        {0.08, 0.20, 0.70}};
  double p[3], n[3], l[3], shade;
  int k;
  if (r->mark[s]) {
    memcpy(rgb, line_rgb[r->mark[s]], sizeof(double) * 3);
    return;
  }
  if (r->tid[s] < 0) {
    for (k = 0; k < 3; k++) rgb[k] = r->bg[k] / 255.0;
    return;
  }
  if (r->o->zebra || r->shading != WG_SHADING_NONE) wg__rd_surface(r, s, p, n);
  if (r->o->zebra) {
    rgb[0] = rgb[1] = rgb[2] = wg__rd_zebra(r, p, n);
    return;
  }
  wg__rd_base_color(r, s, rgb);
  if (r->shading == WG_SHADING_NONE) return;
  for (k = 0; k < 3; k++)
    l[k] = -0.25 * r->right[k] + 0.35 * r->up[k] + 0.9 * r->back[k];
  wg__normalize3(l);
  shade = wg__dot3(n, l);
  shade = shade > 0.0 ? shade : 0.0;
  /* a colour map keeps most of its colour (the legend must still read) */
  shade = r->scalar ? 0.55 + 0.45 * shade : 0.3 + 0.7 * shade;
  for (k = 0; k < 3; k++) rgb[k] *= shade;
}

/* ---- mesh rendering: lines ------------------------------------------------ */

/* The id a sample shows for outlines: its face, or its face's label. */
WG__PRIV long wg__rd_outline_id(const wg__rd *r, size_t s) {
  int f;
  if (r->tid[s] < 0) return -1;
  f = r->tri[4 * r->tid[s] + 3];
  return r->o->outline == WG_OUTLINE_LABELS ? (long)r->o->face_labels[f] + 1
                                            : (long)f + 1;
}

/* Mark samples where the outline id or an isoline level differs from the
 * sample one pixel (ss samples) to the right or below: lines about a pixel
 * wide, anti-aliased by the box filter. Isoline levels are floor(s /
 * spacing) of the interpolated scalar. */
WG__PRIV void wg__rd_mark_lines(wg__rd *r) {
  size_t ns = (size_t)r->sw * (size_t)r->sh, s;
  int outline = r->o->outline == WG_OUTLINE_FACES ||
                r->o->outline == WG_OUTLINE_LABELS;
  int d = r->ss, i, j, k;
  memset(r->mark, 0, ns);
  for (s = 0; s < ns && r->nlines; s++)
    for (k = 0; k < 2; k++)
      r->level[2 * s + k] =
          r->tid[s] >= 0 && r->o->isoline_scalar[k]
              ? (int)floor(wg__rd_interp(r, s, r->o->isoline_scalar[k]) /
                           r->iso_sp[k])
              : INT_MIN;
  for (j = 0; j < r->sh; j++)
    for (i = 0; i < r->sw; i++) {
      size_t s0 = (size_t)j * (size_t)r->sw + (size_t)i, nb[2];
      int n, has[2];
      has[0] = i + d < r->sw;
      has[1] = j + d < r->sh;
      nb[0] = s0 + (size_t)d;
      nb[1] = s0 + (size_t)d * (size_t)r->sw;
      for (n = 0; n < 2; n++) {
        if (!has[n]) continue;
        for (k = 1; k >= 0 && r->nlines; k--)
          if (r->level[2 * s0 + k] != INT_MIN &&
              r->level[2 * nb[n] + k] != INT_MIN &&
              r->level[2 * s0 + k] != r->level[2 * nb[n] + k] && !r->mark[s0])
            r->mark[s0] = (unsigned char)(2 + k);
        if (outline && (r->tid[s0] >= 0 || r->tid[nb[n]] >= 0) &&
            wg__rd_outline_id(r, s0) != wg__rd_outline_id(r, nb[n]))
          r->mark[s0] = 1;
      }
    }
}

/* ---- mesh rendering: scalar ranges and legend ----------------------------- */

/* The 1st and 99th percentiles of n values (a copy in r->tmp), so that a
 * few outliers (boundary curvature) do not wash the map out. */
WG__PRIV void wg__rd_percentiles(wg__rd *r, const double *v, int n, double *lo,
                                 double *hi) {
  double pos = 0.99 * (n - 1);
  int i = (int)pos;
  memcpy(r->tmp, v, sizeof(double) * (size_t)n);
  *lo = wg__quantile_sort(r->tmp, n, 0.01); /* sorts r->tmp once */
  *hi = i >= n - 1 ? r->tmp[n - 1]
                   : r->tmp[i] + (pos - i) * (r->tmp[i + 1] - r->tmp[i]);
}

/* The colour map's range and kind, and the isoline spacings. */
WG__PRIV void wg__rd_ranges(wg__rd *r) {
  const wg_render_options *o = r->o;
  const wg_mesh *m = r->m;
  int k, scalar = !o->face_rgb && !o->face_labels &&
                  (o->vertex_scalar || o->face_scalar);
  double lo, hi;
  r->smin = 0.0;
  r->smax = 1.0;
  r->cmap = o->colormap;
  r->scalar = scalar;
  if (scalar) {
    if (o->scalar_min != 0.0 || o->scalar_max != 0.0) {
      lo = o->scalar_min;
      hi = o->scalar_max;
    } else if (o->vertex_scalar) {
      wg__rd_percentiles(r, o->vertex_scalar, m->num_vertices, &lo, &hi);
    } else {
      wg__rd_percentiles(r, o->face_scalar, m->num_faces, &lo, &hi);
    }
    if (r->cmap == WG_COLORMAP_DEFAULT)
      r->cmap = lo < 0.0 && hi > 0.0 ? WG_COLORMAP_DIVERGING
                                     : WG_COLORMAP_SEQUENTIAL;
    if (r->cmap == WG_COLORMAP_DIVERGING && o->scalar_min == 0.0 &&
        o->scalar_max == 0.0) {
      hi = fabs(hi) > fabs(lo) ? fabs(hi) : fabs(lo);
      lo = -hi;
    }
    if (!(hi > lo)) {
      double w = fabs(lo) > 0.0 ? 0.5 * fabs(lo) : 1.0;
      lo -= w;
      hi += w;
    }
    r->smin = lo;
    r->smax = hi;
  }
  for (k = 0; k < 2; k++) {
    r->iso_sp[k] = o->isoline_spacing[k];
    if (!o->isoline_scalar[k] || r->iso_sp[k] > 0.0) continue;
    wg__rd_percentiles(r, o->isoline_scalar[k], m->num_vertices, &lo, &hi);
    r->iso_sp[k] = hi > lo ? (hi - lo) / 12.0 : 1.0;
  }
}

/* Width in pixels of the legend strip at the right (0: no legend). */
WG__PRIV int wg__rd_legend_width(const wg__rd *r) {
  const wg_render_options *o = r->o;
  int w;
  if (o->no_legend || o->face_rgb || o->face_labels ||
      !(o->vertex_scalar || o->face_scalar))
    return 0;
  w = r->W / 6 > 70 ? r->W / 6 : 70;
  return w < r->W / 2 ? w : 0;
}

/* The colour bar: rows from the maximum (top) to the minimum (bottom) of
 * the range, each row the map's colour at its centre, with the range's
 * ends and middle printed beside it. */
WG__PRIV void wg__rd_draw_legend(wg__rd *r, wg_image *img) {
  static const unsigned char ink[4] = {40, 40, 40, 255};
  int x0 = r->view_w + 8, bw = 16, y0 = r->H / 8, y1 = r->H - r->H / 8;
  int x, y, k, sc = r->H >= 900 ? 2 : 1;
  char buf[32];
  for (y = y0; y < y1; y++) {
    unsigned char c[3];
    double t = 1.0 - (y - y0 + 0.5) / (double)(y1 - y0);
    wg_colormap_color(r->cmap, t, c);
    for (x = x0; x < x0 + bw && x < r->W; x++) {
      unsigned char *px = img->pixels + 4 * ((size_t)y * (size_t)r->W + x);
      memcpy(px, c, 3);
      px[3] = 255;
    }
  }
  for (k = 0; k < 3; k++) {
    double v = r->smax - 0.5 * k * (r->smax - r->smin);
    int yy = y0 + k * (y1 - y0) / 2 - 4 * sc;
    snprintf(buf, sizeof buf, "%.3g", v);
    wg_image_draw_text(img, x0 + bw + 4, yy, sc, ink, buf);
  }
  if (r->o->legend_label)
    wg_image_draw_text(img, x0, y0 - 14 * sc, sc, ink, r->o->legend_label);
}

/* ---- mesh rendering: the whole picture ------------------------------------ */

/* Each pixel the mean of its ss x ss samples (a box filter), alpha from
 * the background's where no sample hit the mesh. */
WG__PRIV void wg__rd_resolve_pixels(const wg__rd *r, wg_image *img) {
  int x, y, i, j, k, n = r->ss * r->ss;
  for (y = 0; y < r->H; y++)
    for (x = 0; x < r->W; x++) {
      unsigned char *px = img->pixels + 4 * ((size_t)y * (size_t)r->W + x);
      double acc[3] = {0, 0, 0}, c[3];
      int hit = 0;
      if (x >= r->view_w) continue;
      for (j = 0; j < r->ss; j++)
        for (i = 0; i < r->ss; i++) {
          size_t s = (size_t)(y * r->ss + j) * (size_t)r->sw +
                     (size_t)(x * r->ss + i);
          wg__rd_sample_color(r, s, c);
          hit += r->tid[s] >= 0 || r->mark[s];
          for (k = 0; k < 3; k++) acc[k] += c[k];
        }
      for (k = 0; k < 3; k++)
        px[k] = (unsigned char)floor(255.0 * acc[k] / n + 0.5);
      px[3] = (unsigned char)(hit ? 255
                                  : r->bg[3]);
    }
}

/* Count the triangles of the fans (sum of face sizes - 2). */
WG__PRIV int wg__rd_count_triangles(const wg_mesh *m, int *ntri) {
  long t = (long)m->face_offsets[m->num_faces] - 2L * m->num_faces;
  if (t > INT_MAX / 4) return 0;
  *ntri = (int)t;
  return 1;
}

WGDEF wg_status wg_render_mesh(const wg_mesh *m, const wg_render_options *o,
                               wg_image *img, wg_error *err) {
  wg_render_options defaults;
  wg__rd r;
  wg_status st;
  size_t ns;
  int t;
  wg__clear_error(err);
  if (!m || !img || !img->pixels)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "render: mesh or image is NULL");
  if (m->num_faces <= 0)
    return wg__fail(err, WG_ERR_EMPTY, NULL, 0, -1, "render: mesh has no faces");
  memset(&r, 0, sizeof r);
  memset(&defaults, 0, sizeof defaults);
  r.m = m;
  r.o = o ? o : &defaults;
  r.a = img->allocator;
  r.W = img->width;
  r.H = img->height;
  if ((st = wg__rd_resolve(&r, err)) != WG_OK) return st;
  if ((st = wg__rd_check_data(&r, err)) != WG_OK) return st;
  if (!wg__rd_count_triangles(m, &r.ntri))
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1, "render: too many faces");
  r.nlines = (r.o->isoline_scalar[0] != NULL) + (r.o->isoline_scalar[1] != NULL);
  r.legend = wg__rd_legend_width(&r);
  r.view_w = r.W - r.legend;
  r.sw = r.W * r.ss;
  r.sh = r.H * r.ss;
  if ((st = wg__rd_alloc(&r, err)) != WG_OK) return st;
  wg__rd_triangles_normals(&r);
  wg__rd_camera(&r);
  wg__rd_ranges(&r);
  wg__rd_project_all(&r);
  ns = (size_t)r.sw * (size_t)r.sh;
  memset(r.depth, 0, sizeof(float) * ns);
  memset(r.tid, 0xff, sizeof(int) * ns); /* -1: background */
  for (t = 0; t < r.ntri; t++) wg__rd_raster_triangle(&r, t);
  wg__rd_mark_lines(&r);
  wg_image_fill(img, r.bg);
  wg__rd_resolve_pixels(&r, img);
  if (r.legend) wg__rd_draw_legend(&r, img);
  wg__free(&r.a, r.block);
  return WG_OK;
}

/* ---- checksums, zlib, PNG ------------------------------------------------
 * CRC-32 (PNG spec annex D), Adler-32 (RFC 1950 8.2), a deflate compressor
 * (RFC 1951: LZ77 over hash chains, per block the cheapest of stored, fixed
 * and dynamic Huffman codes, the latter length-limited by package-merge),
 * its zlib wrapper (RFC 1950) and the PNG writer (W3C PNG 2nd edition). */

/* CRC of each byte value, reflected polynomial 0xEDB88320 (table generated
 * with the bitwise loop of PNG annex D). */
static const uint32_t wg__png_crc_table[256] = {
    0x00000000u, 0x77073096u, 0xee0e612cu, 0x990951bau, 0x076dc419u, 0x706af48fu,
    0xe963a535u, 0x9e6495a3u, 0x0edb8832u, 0x79dcb8a4u, 0xe0d5e91eu, 0x97d2d988u,
    0x09b64c2bu, 0x7eb17cbdu, 0xe7b82d07u, 0x90bf1d91u, 0x1db71064u, 0x6ab020f2u,
    0xf3b97148u, 0x84be41deu, 0x1adad47du, 0x6ddde4ebu, 0xf4d4b551u, 0x83d385c7u,
    0x136c9856u, 0x646ba8c0u, 0xfd62f97au, 0x8a65c9ecu, 0x14015c4fu, 0x63066cd9u,
    0xfa0f3d63u, 0x8d080df5u, 0x3b6e20c8u, 0x4c69105eu, 0xd56041e4u, 0xa2677172u,
    0x3c03e4d1u, 0x4b04d447u, 0xd20d85fdu, 0xa50ab56bu, 0x35b5a8fau, 0x42b2986cu,
    0xdbbbc9d6u, 0xacbcf940u, 0x32d86ce3u, 0x45df5c75u, 0xdcd60dcfu, 0xabd13d59u,
    0x26d930acu, 0x51de003au, 0xc8d75180u, 0xbfd06116u, 0x21b4f4b5u, 0x56b3c423u,
    0xcfba9599u, 0xb8bda50fu, 0x2802b89eu, 0x5f058808u, 0xc60cd9b2u, 0xb10be924u,
    0x2f6f7c87u, 0x58684c11u, 0xc1611dabu, 0xb6662d3du, 0x76dc4190u, 0x01db7106u,
    0x98d220bcu, 0xefd5102au, 0x71b18589u, 0x06b6b51fu, 0x9fbfe4a5u, 0xe8b8d433u,
    0x7807c9a2u, 0x0f00f934u, 0x9609a88eu, 0xe10e9818u, 0x7f6a0dbbu, 0x086d3d2du,
    0x91646c97u, 0xe6635c01u, 0x6b6b51f4u, 0x1c6c6162u, 0x856530d8u, 0xf262004eu,
    0x6c0695edu, 0x1b01a57bu, 0x8208f4c1u, 0xf50fc457u, 0x65b0d9c6u, 0x12b7e950u,
    0x8bbeb8eau, 0xfcb9887cu, 0x62dd1ddfu, 0x15da2d49u, 0x8cd37cf3u, 0xfbd44c65u,
    0x4db26158u, 0x3ab551ceu, 0xa3bc0074u, 0xd4bb30e2u, 0x4adfa541u, 0x3dd895d7u,
    0xa4d1c46du, 0xd3d6f4fbu, 0x4369e96au, 0x346ed9fcu, 0xad678846u, 0xda60b8d0u,
    0x44042d73u, 0x33031de5u, 0xaa0a4c5fu, 0xdd0d7cc9u, 0x5005713cu, 0x270241aau,
    0xbe0b1010u, 0xc90c2086u, 0x5768b525u, 0x206f85b3u, 0xb966d409u, 0xce61e49fu,
    0x5edef90eu, 0x29d9c998u, 0xb0d09822u, 0xc7d7a8b4u, 0x59b33d17u, 0x2eb40d81u,
    0xb7bd5c3bu, 0xc0ba6cadu, 0xedb88320u, 0x9abfb3b6u, 0x03b6e20cu, 0x74b1d29au,
    0xead54739u, 0x9dd277afu, 0x04db2615u, 0x73dc1683u, 0xe3630b12u, 0x94643b84u,
    0x0d6d6a3eu, 0x7a6a5aa8u, 0xe40ecf0bu, 0x9309ff9du, 0x0a00ae27u, 0x7d079eb1u,
    0xf00f9344u, 0x8708a3d2u, 0x1e01f268u, 0x6906c2feu, 0xf762575du, 0x806567cbu,
    0x196c3671u, 0x6e6b06e7u, 0xfed41b76u, 0x89d32be0u, 0x10da7a5au, 0x67dd4accu,
    0xf9b9df6fu, 0x8ebeeff9u, 0x17b7be43u, 0x60b08ed5u, 0xd6d6a3e8u, 0xa1d1937eu,
    0x38d8c2c4u, 0x4fdff252u, 0xd1bb67f1u, 0xa6bc5767u, 0x3fb506ddu, 0x48b2364bu,
    0xd80d2bdau, 0xaf0a1b4cu, 0x36034af6u, 0x41047a60u, 0xdf60efc3u, 0xa867df55u,
    0x316e8eefu, 0x4669be79u, 0xcb61b38cu, 0xbc66831au, 0x256fd2a0u, 0x5268e236u,
    0xcc0c7795u, 0xbb0b4703u, 0x220216b9u, 0x5505262fu, 0xc5ba3bbeu, 0xb2bd0b28u,
    0x2bb45a92u, 0x5cb36a04u, 0xc2d7ffa7u, 0xb5d0cf31u, 0x2cd99e8bu, 0x5bdeae1du,
    0x9b64c2b0u, 0xec63f226u, 0x756aa39cu, 0x026d930au, 0x9c0906a9u, 0xeb0e363fu,
    0x72076785u, 0x05005713u, 0x95bf4a82u, 0xe2b87a14u, 0x7bb12baeu, 0x0cb61b38u,
    0x92d28e9bu, 0xe5d5be0du, 0x7cdcefb7u, 0x0bdbdf21u, 0x86d3d2d4u, 0xf1d4e242u,
    0x68ddb3f8u, 0x1fda836eu, 0x81be16cdu, 0xf6b9265bu, 0x6fb077e1u, 0x18b74777u,
    0x88085ae6u, 0xff0f6a70u, 0x66063bcau, 0x11010b5cu, 0x8f659effu, 0xf862ae69u,
    0x616bffd3u, 0x166ccf45u, 0xa00ae278u, 0xd70dd2eeu, 0x4e048354u, 0x3903b3c2u,
    0xa7672661u, 0xd06016f7u, 0x4969474du, 0x3e6e77dbu, 0xaed16a4au, 0xd9d65adcu,
    0x40df0b66u, 0x37d83bf0u, 0xa9bcae53u, 0xdebb9ec5u, 0x47b2cf7fu, 0x30b5ffe9u,
    0xbdbdf21cu, 0xcabac28au, 0x53b39330u, 0x24b4a3a6u, 0xbad03605u, 0xcdd70693u,
    0x54de5729u, 0x23d967bfu, 0xb3667a2eu, 0xc4614ab8u, 0x5d681b02u, 0x2a6f2b94u,
    0xb40bbe37u, 0xc30c8ea1u, 0x5a05df1bu, 0x2d02ef8du,
};

WGDEF uint32_t wg_crc32(uint32_t crc, const unsigned char *data, size_t n) {
  size_t i;
  crc ^= 0xffffffffu;
  for (i = 0; i < n; i++)
    crc = wg__png_crc_table[(crc ^ data[i]) & 0xffu] ^ (crc >> 8);
  return crc ^ 0xffffffffu;
}

/* Adler-32 (RFC 1950 8.2): s1 = 1 + sum of bytes, s2 = sum of the s1's, both
 * mod 65521. Reduced every 5552 bytes, the most for which s2 stays below
 * 2^32: 65520 (k + 1) + 255 k (k + 1) / 2 < 2^32. */
WGDEF uint32_t wg_adler32(uint32_t adler, const unsigned char *data,
                          size_t n) {
  uint32_t s1 = adler & 0xffffu, s2 = (adler >> 16) & 0xffffu;
  while (n > 0) {
    size_t k = n < 5552 ? n : 5552;
    n -= k;
    while (k--) {
      s1 += *data++;
      s2 += s1;
    }
    s1 %= 65521u;
    s2 %= 65521u;
  }
  return (s2 << 16) | s1;
}

/* ---- deflate: output bits ------------------------------------------------ */

#define WG__DEFLATE_WSIZE 32768u /* window: distances 1..32768 (3.2.5) */
#define WG__DEFLATE_WMASK (WG__DEFLATE_WSIZE - 1u)
#define WG__DEFLATE_HBITS 15
#define WG__DEFLATE_HSIZE (1u << WG__DEFLATE_HBITS)
#define WG__DEFLATE_MAX_MATCH 258u
#define WG__DEFLATE_BLOCK_SYMS 32768u /* symbols per block */
#define WG__DEFLATE_MAX_STORED 65535u /* bytes per stored block (3.2.4) */
#define WG__DEFLATE_TOO_FAR 4096u /* length-3 matches farther are literals */

/* The growing output and the bits not yet in it, packed from the least
 * significant bit (3.1.1). */
typedef struct wg__deflate_out {
  const wg_allocator *a;
  unsigned char *buf;
  size_t len, cap;
  uint64_t acc;  /* pending bits */
  unsigned nacc; /* how many, < 32 between calls */
} wg__deflate_out;

/* Room for `extra` more bytes (geometric growth). */
WG__PRIV wg_status wg__deflate_reserve(wg__deflate_out *o, size_t extra) {
  size_t need, cap;
  unsigned char *p;
  if (!wg__add_size(o->len, extra, &need) || !wg__add_size(need, 8, &need))
    return WG_ERR_OVERFLOW;
  if (need <= o->cap) return WG_OK;
  cap = o->cap < 4096 ? 4096 : o->cap;
  while (cap < need) cap = cap > (size_t)-1 / 2 ? need : cap * 2;
  p = (unsigned char *)wg__realloc_array(o->a, o->buf, cap, 1);
  if (!p) return WG_ERR_NOMEM;
  o->buf = p;
  o->cap = cap;
  return WG_OK;
}

/* Room for a block of `bits` bits (and the pending ones). */
WG__PRIV wg_status wg__deflate_reserve_bits(wg__deflate_out *o, uint64_t bits) {
  uint64_t bytes = bits / 8 + 16;
  if (bytes > (uint64_t)((size_t)-1)) return WG_ERR_OVERFLOW;
  return wg__deflate_reserve(o, (size_t)bytes);
}

/* Append the n <= 32 low bits of v; room was reserved. */
WG__PRIV void wg__deflate_put(wg__deflate_out *o, uint32_t v, unsigned n) {
  o->acc |= (uint64_t)v << o->nacc;
  o->nacc += n;
  if (o->nacc >= 32) {
    unsigned char *p = o->buf + o->len;
    p[0] = (unsigned char)o->acc;
    p[1] = (unsigned char)(o->acc >> 8);
    p[2] = (unsigned char)(o->acc >> 16);
    p[3] = (unsigned char)(o->acc >> 24);
    o->len += 4;
    o->acc >>= 32;
    o->nacc -= 32;
  }
}

/* Pending bits out, the last byte padded with zero bits (3.2.4). */
WG__PRIV void wg__deflate_align(wg__deflate_out *o) {
  while (o->nacc > 0) {
    o->buf[o->len++] = (unsigned char)o->acc;
    o->acc >>= 8;
    o->nacc = o->nacc > 8 ? o->nacc - 8 : 0;
  }
  o->acc = 0;
}

/* Bits of `bytes` bytes as stored blocks (3.2.4: 3 header bits, padding to
 * a byte, LEN and NLEN, the bytes; 65535 bytes at most per block) starting
 * nacc bits into the output. */
WG__PRIV uint64_t wg__deflate_stored_bits(unsigned nacc, size_t bytes) {
  uint64_t blocks = bytes == 0 ? 1 : ((uint64_t)bytes + 65534u) / 65535u;
  unsigned pad = (8u - (nacc + 3u) % 8u) % 8u;
  return 3u + pad + 32u + (blocks - 1u) * 40u + 8u * (uint64_t)bytes;
}

/* data[0..bytes) as stored blocks, BFINAL on the last if final (3.2.4);
 * room was reserved. */
WG__PRIV void wg__deflate_put_stored(wg__deflate_out *o,
                                     const unsigned char *data, size_t bytes,
                                     int final) {
  do {
    size_t k = bytes < WG__DEFLATE_MAX_STORED ? bytes : WG__DEFLATE_MAX_STORED;
    unsigned char *p;
    wg__deflate_put(o, (final && k == bytes) ? 1u : 0u, 3); /* BTYPE 00 */
    wg__deflate_align(o);
    p = o->buf + o->len;
    p[0] = (unsigned char)k;
    p[1] = (unsigned char)(k >> 8);
    p[2] = (unsigned char)~k;
    p[3] = (unsigned char)(~k >> 8);
    if (k) memcpy(p + 4, data, k);
    o->len += 4 + k;
    data += k;
    bytes -= k;
  } while (bytes > 0);
}

/* ---- deflate: Huffman codes ---------------------------------------------- */

/* Length and distance codes (3.2.5): base value and extra bits. */
static const uint16_t wg__deflate_len_base[29] = {
    3,  4,  5,  6,  7,  8,  9,  10, 11,  13,  15,  17,  19,  23, 27,
    31, 35, 43, 51, 59, 67, 83, 99, 115, 131, 163, 195, 227, 258};
static const unsigned char wg__deflate_len_extra[29] = {
    0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
    2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
static const uint16_t wg__deflate_dist_base[30] = {
    1,    2,    3,    4,    5,    7,     9,     13,    17,  25,
    33,   49,   65,   97,   129,  193,   257,   385,   513, 769,
    1025, 1537, 2049, 3073, 4097, 6145,  8193, 12289, 16385, 24577};
static const unsigned char wg__deflate_dist_extra[30] = {
    0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
    6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
/* Order of the code-length code's lengths in the header (3.2.7). */
static const unsigned char wg__deflate_cl_order[19] = {
    16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};

/* A prefix code: bit length per symbol (0: unused) and the code, bit
 * reversed so that it goes out through wg__deflate_put (3.1.1). */
typedef struct wg__deflate_huff {
  unsigned char len[288];
  uint16_t code[288];
} wg__deflate_huff;

/* Canonical codes from the lengths (3.2.2), n <= 288 symbols. */
WG__PRIV void wg__deflate_codes(wg__deflate_huff *h, int n) {
  unsigned count[16], next[16], c = 0;
  int i, b;
  memset(count, 0, sizeof count);
  for (i = 0; i < n; i++) count[h->len[i]]++;
  count[0] = 0;
  next[0] = 0;
  for (b = 1; b < 16; b++) {
    c = (c + count[b - 1]) << 1;
    next[b] = c;
  }
  for (i = 0; i < n; i++) {
    unsigned len = h->len[i], v, r = 0, k;
    if (!len) continue;
    v = next[len]++;
    for (k = 0; k < len; k++) r |= ((v >> k) & 1u) << (len - 1 - k);
    h->code[i] = (uint16_t)r;
  }
}

/* The fixed codes (3.2.6). */
WG__PRIV void wg__deflate_fixed(wg__deflate_huff *lit, wg__deflate_huff *dist) {
  int i;
  for (i = 0; i < 288; i++)
    lit->len[i] = (unsigned char)(i < 144 ? 8 : i < 256 ? 9 : i < 280 ? 7 : 8);
  for (i = 0; i < 32; i++) dist->len[i] = 5;
  wg__deflate_codes(lit, 288);
  wg__deflate_codes(dist, 32);
}

WG__PRIV int wg__deflate_key_cmp(const void *x, const void *y) {
  uint32_t a = *(const uint32_t *)x, b = *(const uint32_t *)y;
  return a < b ? -1 : a > b;
}

/* Scratch of wg__deflate_lengths: two level lists' weights and, per
 * level, which list entries are packages. */
typedef struct wg__deflate_pm {
  uint32_t key[288];    /* freq << 9 | symbol, sorted */
  uint32_t w[2][576];   /* weights of the current and the next level */
  unsigned char pkg[15][576];
} wg__deflate_pm;

/* Optimal code lengths of at most `limit` bits for freq[0..n) (n <= 288,
 * 2^limit >= n): package-merge (Larmore and Hirschberg 1990). The lists run
 * from the deepest level (the leaves) up; level d's list merges the sorted
 * leaves with the pairs of level d+1's list. The 2m - 2 first entries of
 * the top list are chosen; a chosen package chooses its two entries below;
 * a symbol's length is the number of levels where its leaf is chosen, and
 * the Kraft sum is exactly 1. Fewer than two used symbols get a partner of
 * frequency 0 so that every code is complete (3.2.7 allows one distance
 * code of one bit; two keep every decoder happy at the same cost). */
WG__PRIV void wg__deflate_lengths(wg__deflate_pm *pm, const uint32_t *freq,
                                  int n, int limit, unsigned char *len) {
  int i, m = 0, lev, cur = 0, count, k;
  memset(len, 0, (size_t)n);
  for (i = 0; i < n; i++)
    if (freq[i]) pm->key[m++] = (freq[i] << 9) | (uint32_t)i;
  for (i = 0; m < 2 && i < n; i++)
    if (!freq[i]) pm->key[m++] = (uint32_t)i;
  qsort(pm->key, (size_t)m, sizeof pm->key[0], wg__deflate_key_cmp);
  for (i = 0; i < m; i++) {
    pm->w[cur][i] = pm->key[i] >> 9;
    pm->pkg[limit - 1][i] = 0;
  }
  count = m;
  for (lev = limit - 2; lev >= 0; lev--) {
    int np = count / 2, a = 0, b = 0, o = 0;
    const uint32_t *below = pm->w[cur];
    uint32_t *w = pm->w[1 - cur];
    while (a < m || b < np) {
      uint32_t pw = b < np ? below[2 * b] + below[2 * b + 1] : 0;
      if (b >= np || (a < m && (pm->key[a] >> 9) <= pw)) {
        w[o] = pm->key[a++] >> 9;
        pm->pkg[lev][o++] = 0;
      } else {
        w[o] = pw;
        b++;
        pm->pkg[lev][o++] = 1;
      }
    }
    count = o;
    cur = 1 - cur;
  }
  k = 2 * m - 2;
  for (lev = 0; lev < limit && k > 0; lev++) {
    int leaves = 0;
    for (i = 0; i < k; i++) leaves += !pm->pkg[lev][i];
    for (i = 0; i < leaves; i++) len[pm->key[i] & 511u]++;
    k = 2 * (k - leaves);
  }
  WG_ASSERT(k == 0);
}

/* ---- deflate: blocks ----------------------------------------------------- */

/* Effort per level, in the spirit of zlib's: a match this long halves the
 * lazy search (good), no lazy search after a match this long (lazy; 0:
 * greedy parsing), a match this long ends the search (nice), at most this
 * many chain steps (chain). */
typedef struct wg__deflate_level {
  unsigned good, lazy, nice, chain;
} wg__deflate_level;
static const wg__deflate_level wg__deflate_levels[10] = {
    {0, 0, 0, 0},        {4, 0, 8, 4},         {4, 0, 16, 8},
    {4, 0, 32, 32},      {4, 4, 16, 16},       {8, 16, 32, 32},
    {8, 16, 128, 128},   {8, 32, 128, 256},    {32, 128, 258, 1024},
    {32, 258, 258, 4096}};

/* The compressor: input, hash chains, the current block's symbols and
 * frequencies, codes and scratch (one allocation, about 700 KB). */
typedef struct wg__deflate {
  const unsigned char *data;
  size_t n;
  wg__deflate_level lv;
  wg__deflate_out *out;
  size_t head[WG__DEFLATE_HSIZE]; /* per hash: latest position + 1, 0 none */
  uint16_t prev[WG__DEFLATE_WSIZE]; /* per position mod 32768: distance
                                       back along its hash chain */
  uint16_t sym_a[WG__DEFLATE_BLOCK_SYMS]; /* literal byte or match length */
  uint16_t sym_d[WG__DEFLATE_BLOCK_SYMS]; /* 0 literal, else distance */
  size_t nsym, block_start, block_bytes;
  uint32_t lfreq[286], dfreq[30];
  unsigned char len_sym[256];  /* match length - 3 -> length code - 257 */
  unsigned char dist_sym[512]; /* see wg__deflate_dist_code */
  wg__deflate_huff lit, dist, cl, fixed_lit, fixed_dist;
  int nl, nd, nc, nrle; /* HLIT + 257, HDIST + 1, HCLEN + 4, RLE entries */
  unsigned char rle_sym[286 + 30], rle_extra[286 + 30];
  wg__deflate_pm pm;
} wg__deflate;

/* Distance code of d in 1..32768 (3.2.5): codes 16 and up span multiples
 * of 128, so (d - 1) >> 7 tells them apart. */
WG__PRIV unsigned wg__deflate_dist_code(const wg__deflate *s, unsigned d) {
  return d <= 256 ? s->dist_sym[d - 1] : s->dist_sym[256 + ((d - 1) >> 7)];
}

WG__PRIV void wg__deflate_init(wg__deflate *s, const unsigned char *data,
                               size_t n, int level, wg__deflate_out *out) {
  unsigned c, v;
  s->data = data;
  s->n = n;
  s->lv = wg__deflate_levels[level];
  s->out = out;
  memset(s->head, 0, sizeof s->head);
  s->nsym = s->block_start = s->block_bytes = 0;
  memset(s->lfreq, 0, sizeof s->lfreq);
  memset(s->dfreq, 0, sizeof s->dfreq);
  s->lfreq[256] = 1; /* end of block */
  for (c = 0; c < 29; c++)
    for (v = wg__deflate_len_base[c] - 3u;
         v < 256u && (c == 28 || v < wg__deflate_len_base[c + 1] - 3u); v++)
      s->len_sym[v] = (unsigned char)c;
  s->len_sym[255] = 28; /* 258 is code 285, not 284 + 31 (3.2.5) */
  for (c = 0; c < 30; c++) {
    unsigned lo = wg__deflate_dist_base[c], hi = lo + (1u << wg__deflate_dist_extra[c]);
    for (v = lo; v < hi; v++) {
      if (v <= 256) s->dist_sym[v - 1] = (unsigned char)c;
      else s->dist_sym[256 + ((v - 1) >> 7)] = (unsigned char)c;
    }
  }
  wg__deflate_fixed(&s->fixed_lit, &s->fixed_dist);
}

/* Bits of the block's symbols under the codes lit/dist, extra bits
 * included (3.2.5). */
WG__PRIV uint64_t wg__deflate_data_bits(const wg__deflate *s,
                                        const wg__deflate_huff *lit,
                                        const wg__deflate_huff *dist) {
  uint64_t bits = 0;
  int i;
  for (i = 0; i < 286; i++)
    bits += (uint64_t)s->lfreq[i] *
            (lit->len[i] + (i > 256 ? wg__deflate_len_extra[i - 257] : 0u));
  for (i = 0; i < 30; i++)
    bits += (uint64_t)s->dfreq[i] * (dist->len[i] + wg__deflate_dist_extra[i]);
  return bits;
}

/* Run-length code of the code lengths (3.2.7): 16 repeats the previous
 * length 3-6 times, 17 a zero 3-10 times, 18 a zero 11-138 times; runs
 * may cross from the literal/length to the distance lengths. Counts the
 * code-length symbols into clfreq. */
WG__PRIV void wg__deflate_rle(wg__deflate *s, const unsigned char *lens,
                              int n, uint32_t *clfreq) {
  int i = 0;
  s->nrle = 0;
  memset(clfreq, 0, 19 * sizeof *clfreq);
#define WG__DEFLATE_RLE(sym, extra)                                         \
  (s->rle_sym[s->nrle] = (unsigned char)(sym),                              \
   s->rle_extra[s->nrle++] = (unsigned char)(extra), clfreq[sym]++)
  while (i < n) {
    int v = lens[i], run = 1;
    while (i + run < n && lens[i + run] == v) run++;
    i += run;
    if (v == 0) {
      while (run >= 11) {
        int r = run < 138 ? run : 138;
        WG__DEFLATE_RLE(18, r - 11);
        run -= r;
      }
      if (run >= 3) {
        WG__DEFLATE_RLE(17, run - 3);
        run = 0;
      }
    } else {
      WG__DEFLATE_RLE(v, 0);
      run--;
      while (run >= 3) {
        int r = run < 6 ? run : 6;
        WG__DEFLATE_RLE(16, r - 3);
        run -= r;
      }
    }
    while (run-- > 0) WG__DEFLATE_RLE(v, 0);
  }
#undef WG__DEFLATE_RLE
}

/* The block's dynamic codes (3.2.7): lengths of at most 15 bits for the
 * literal/length and distance alphabets, their run-length code and its
 * code of at most 7 bits. Returns the header's bits after BFINAL/BTYPE. */
WG__PRIV uint64_t wg__deflate_build_dynamic(wg__deflate *s) {
  static const unsigned char rep_bits[3] = {2, 3, 7}; /* of 16, 17, 18 */
  unsigned char all[286 + 30];
  uint32_t clfreq[19];
  uint64_t bits;
  int i;
  wg__deflate_lengths(&s->pm, s->lfreq, 286, 15, s->lit.len);
  wg__deflate_lengths(&s->pm, s->dfreq, 30, 15, s->dist.len);
  wg__deflate_codes(&s->lit, 286);
  wg__deflate_codes(&s->dist, 30);
  for (s->nl = 286; s->nl > 257 && !s->lit.len[s->nl - 1]; s->nl--) {}
  for (s->nd = 30; s->nd > 1 && !s->dist.len[s->nd - 1]; s->nd--) {}
  memcpy(all, s->lit.len, (size_t)s->nl);
  memcpy(all + s->nl, s->dist.len, (size_t)s->nd);
  wg__deflate_rle(s, all, s->nl + s->nd, clfreq);
  wg__deflate_lengths(&s->pm, clfreq, 19, 7, s->cl.len);
  wg__deflate_codes(&s->cl, 19);
  for (s->nc = 19; s->nc > 4 && !s->cl.len[wg__deflate_cl_order[s->nc - 1]];
       s->nc--) {}
  bits = 5 + 5 + 4 + 3 * (uint64_t)s->nc;
  for (i = 0; i < s->nrle; i++) {
    unsigned sym = s->rle_sym[i];
    bits += s->cl.len[sym] + (sym >= 16 ? rep_bits[sym - 16] : 0u);
  }
  return bits;
}

/* The dynamic block's header after BFINAL/BTYPE (3.2.7). */
WG__PRIV void wg__deflate_put_dynamic_header(wg__deflate *s) {
  static const unsigned char rep_bits[3] = {2, 3, 7};
  wg__deflate_out *o = s->out;
  int i;
  wg__deflate_put(o, (uint32_t)(s->nl - 257), 5);
  wg__deflate_put(o, (uint32_t)(s->nd - 1), 5);
  wg__deflate_put(o, (uint32_t)(s->nc - 4), 4);
  for (i = 0; i < s->nc; i++)
    wg__deflate_put(o, s->cl.len[wg__deflate_cl_order[i]], 3);
  for (i = 0; i < s->nrle; i++) {
    unsigned sym = s->rle_sym[i];
    wg__deflate_put(o, s->cl.code[sym], s->cl.len[sym]);
    if (sym >= 16) wg__deflate_put(o, s->rle_extra[i], rep_bits[sym - 16]);
  }
}

/* The block's symbols and its end-of-block code (3.2.5). */
WG__PRIV void wg__deflate_put_symbols(wg__deflate *s,
                                      const wg__deflate_huff *lit,
                                      const wg__deflate_huff *dist) {
  wg__deflate_out *o = s->out;
  size_t i;
  for (i = 0; i < s->nsym; i++) {
    unsigned a = s->sym_a[i], d = s->sym_d[i], lc, dc;
    if (d == 0) {
      wg__deflate_put(o, lit->code[a], lit->len[a]);
      continue;
    }
    lc = s->len_sym[a - 3];
    dc = wg__deflate_dist_code(s, d);
    wg__deflate_put(o, lit->code[257 + lc], lit->len[257 + lc]);
    wg__deflate_put(o, a - wg__deflate_len_base[lc], wg__deflate_len_extra[lc]);
    wg__deflate_put(o, dist->code[dc], dist->len[dc]);
    wg__deflate_put(o, d - wg__deflate_dist_base[dc], wg__deflate_dist_extra[dc]);
  }
  wg__deflate_put(o, lit->code[256], lit->len[256]);
}

/* The block so far out as the smallest of stored, fixed and dynamic
 * Huffman (3.2.3; the exact bits of each are counted), then a new block. */
WG__PRIV wg_status wg__deflate_flush(wg__deflate *s, int final) {
  uint64_t dyn = 3 + wg__deflate_build_dynamic(s) +
                 wg__deflate_data_bits(s, &s->lit, &s->dist);
  uint64_t fix = 3 + wg__deflate_data_bits(s, &s->fixed_lit, &s->fixed_dist);
  uint64_t sto = wg__deflate_stored_bits(s->out->nacc, s->block_bytes);
  uint64_t best = dyn < fix ? dyn : fix;
  wg_status st = wg__deflate_reserve_bits(s->out, best < sto ? best : sto);
  if (st != WG_OK) return st;
  if (sto <= best) {
    wg__deflate_put_stored(s->out, s->data + s->block_start, s->block_bytes,
                           final);
  } else if (fix <= dyn) {
    wg__deflate_put(s->out, (final ? 1u : 0u) | (1u << 1), 3);
    wg__deflate_put_symbols(s, &s->fixed_lit, &s->fixed_dist);
  } else {
    wg__deflate_put(s->out, (final ? 1u : 0u) | (2u << 1), 3);
    wg__deflate_put_dynamic_header(s);
    wg__deflate_put_symbols(s, &s->lit, &s->dist);
  }
  s->block_start += s->block_bytes;
  s->block_bytes = 0;
  s->nsym = 0;
  memset(s->lfreq, 0, sizeof s->lfreq);
  memset(s->dfreq, 0, sizeof s->dfreq);
  s->lfreq[256] = 1;
  return WG_OK;
}

/* One literal or match (length 3..258, distance 1..32768) into the block,
 * the block out first when full. */
WG__PRIV wg_status wg__deflate_symbol(wg__deflate *s, unsigned a, unsigned d) {
  if (s->nsym == WG__DEFLATE_BLOCK_SYMS) {
    wg_status st = wg__deflate_flush(s, 0);
    if (st != WG_OK) return st;
  }
  s->sym_a[s->nsym] = (uint16_t)a;
  s->sym_d[s->nsym++] = (uint16_t)d; /* 32768 fits */
  if (d == 0) {
    s->lfreq[a]++;
    s->block_bytes++;
  } else {
    s->lfreq[257 + s->len_sym[a - 3]]++;
    s->dfreq[wg__deflate_dist_code(s, d)]++;
    s->block_bytes += a;
  }
  return WG_OK;
}

/* ---- deflate: LZ77 ------------------------------------------------------- */

/* Hash of the 3 bytes at p (multiplicative, Knuth TAOCP 6.4). */
WG__PRIV unsigned wg__deflate_hash(const unsigned char *p) {
  uint32_t v = (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16);
  return (unsigned)((uint32_t)(v * 2654435761u) >> (32 - WG__DEFLATE_HBITS));
}

/* Position p (with 3 bytes from it) at the head of its hash chain; the
 * chain link is the distance back to the previous position of the same
 * hash (0: none within the window). */
WG__PRIV void wg__deflate_insert(wg__deflate *s, size_t p) {
  unsigned h = wg__deflate_hash(s->data + p);
  size_t q = s->head[h];
  s->prev[p & WG__DEFLATE_WMASK] =
      (uint16_t)(q && p - (q - 1) <= WG__DEFLATE_WSIZE ? p - (q - 1) : 0);
  s->head[h] = p + 1;
}

/* Common prefix of a and b, at most max bytes (8 at a time first). */
WG__PRIV size_t wg__deflate_common(const unsigned char *a,
                                   const unsigned char *b, size_t max) {
  size_t k = 0;
  while (k + 8 <= max) {
    uint64_t x, y;
    memcpy(&x, a + k, 8);
    memcpy(&y, b + k, 8);
    if (x != y) break;
    k += 8;
  }
  while (k < max && a[k] == b[k]) k++;
  return k;
}

/* Two bytes at p as one number (for comparing them at once). */
WG__PRIV unsigned wg__deflate_two(const unsigned char *p) {
  return (unsigned)p[0] | ((unsigned)p[1] << 8);
}

/* Longest match (4: hash chains of earlier positions within the window)
 * for position p, not yet inserted, with 3 bytes from it: returns its
 * length if longer than `best` (else 0) and its distance in *dist. The
 * walk stops before leaving the window, so every chain link it reads was
 * written by the position it belongs to (that slot is reused only 32768
 * positions later). A candidate is compared in full only when its first
 * two bytes and the two ending a longer match agree. */
WG__PRIV size_t wg__deflate_longest(const wg__deflate *s, size_t p,
                                    size_t best, unsigned chain,
                                    size_t *dist) {
  const unsigned char *d = s->data, *cur = d + p;
  size_t max = s->n - p, nice = s->lv.nice, found = 0, c, back;
  size_t head = s->head[wg__deflate_hash(cur)];
  unsigned start = wg__deflate_two(cur), end;
  if (max > WG__DEFLATE_MAX_MATCH) max = WG__DEFLATE_MAX_MATCH;
  if (nice > max) nice = max;
  if (best >= max || head == 0) return 0;
  end = wg__deflate_two(cur + best - 1);
  c = head - 1;
  while (p - c <= WG__DEFLATE_WSIZE && chain-- > 0) {
    const unsigned char *m = d + c;
    if (wg__deflate_two(m + best - 1) == end && wg__deflate_two(m) == start) {
      size_t len = 2 + wg__deflate_common(m + 2, cur + 2, max - 2);
      if (len > best) {
        best = found = len;
        *dist = p - c;
        if (len >= nice) break;
        end = wg__deflate_two(cur + best - 1);
      }
    }
    back = s->prev[c & WG__DEFLATE_WMASK];
    if (back == 0 || back > c) break;
    c -= back;
  }
  return found;
}

/* A match worth taking at p: longer than `best`, and not a far length 3
 * (its distance code and extra bits cost more than 3 literals). */
WG__PRIV size_t wg__deflate_find(const wg__deflate *s, size_t p, size_t best,
                                 unsigned chain, size_t *dist) {
  size_t len;
  if (s->n - p < 3) return 0;
  len = wg__deflate_longest(s, p, best, chain, dist);
  if (len == 3 && *dist > WG__DEFLATE_TOO_FAR) len = 0;
  return len;
}

/* Positions from..to-1 (those with 3 bytes) into the chains. */
WG__PRIV void wg__deflate_insert_range(wg__deflate *s, size_t from,
                                       size_t to) {
  if (s->n < 3) return;
  if (to > s->n - 2) to = s->n - 2;
  for (; from < to; from++) wg__deflate_insert(s, from);
}

/* Greedy parsing (levels 1-3): the longest match at each position. */
WG__PRIV wg_status wg__deflate_greedy(wg__deflate *s) {
  size_t p = 0;
  wg_status st = WG_OK;
  while (p < s->n && st == WG_OK) {
    size_t dist = 0, len = wg__deflate_find(s, p, 2, s->lv.chain, &dist);
    wg__deflate_insert_range(s, p, p + 1);
    if (len >= 3) {
      st = wg__deflate_symbol(s, (unsigned)len, (unsigned)dist);
      wg__deflate_insert_range(s, p + 1, p + len);
      p += len;
    } else {
      st = wg__deflate_symbol(s, s->data[p], 0);
      p++;
    }
  }
  return st;
}

/* Lazy parsing (levels 4-9): the match found at p - 1 is taken only if p
 * has none longer; otherwise p - 1 goes out as a literal. */
WG__PRIV wg_status wg__deflate_lazy(wg__deflate *s) {
  size_t p = 0, prev_len = 0, prev_dist = 0;
  int pending = 0; /* the byte at p - 1 awaits the decision */
  wg_status st = WG_OK;
  while (p < s->n && st == WG_OK) {
    size_t dist = 0, len = 0;
    if (prev_len < s->lv.lazy) {
      unsigned chain = prev_len >= s->lv.good ? s->lv.chain >> 2 : s->lv.chain;
      len = wg__deflate_find(s, p, prev_len > 2 ? prev_len : 2, chain, &dist);
    }
    wg__deflate_insert_range(s, p, p + 1);
    if (prev_len >= 3 && len <= prev_len) {
      st = wg__deflate_symbol(s, (unsigned)prev_len, (unsigned)prev_dist);
      wg__deflate_insert_range(s, p + 1, p - 1 + prev_len);
      p = p - 1 + prev_len;
      prev_len = 0;
      pending = 0;
    } else {
      if (pending) st = wg__deflate_symbol(s, s->data[p - 1], 0);
      pending = 1;
      prev_len = len;
      prev_dist = dist;
      p++;
    }
  }
  if (pending && st == WG_OK) st = wg__deflate_symbol(s, s->data[p - 1], 0);
  return st;
}

/* Deflate data (RFC 1951) at level 1..9 into o. */
WG__PRIV wg_status wg__deflate_compress(const unsigned char *data, size_t n,
                                        int level, wg__deflate_out *o) {
  wg_status st;
  wg__deflate *s = WG__ALLOC(o->a, wg__deflate, 1);
  if (!s) return WG_ERR_NOMEM;
  wg__deflate_init(s, data, n, level, o);
  st = s->lv.lazy ? wg__deflate_lazy(s) : wg__deflate_greedy(s);
  if (st == WG_OK) st = wg__deflate_flush(s, 1);
  wg__free(o->a, s);
  return st;
}

/* ---- zlib (RFC 1950) ----------------------------------------------------- */

/* zlib stream of data into o: CMF (deflate, 32 KiB window), FLG (FLEVEL
 * and the check bits making CMF * 256 + FLG a multiple of 31), the deflate
 * data, Adler-32 most significant byte first (2.2). Level -1: stored. */
WG__PRIV wg_status wg__zlib_stream(const unsigned char *data, size_t n,
                                   int level, wg__deflate_out *o) {
  unsigned cmf = 0x78, flevel, flg;
  uint32_t adler = wg_adler32(1, data, n);
  wg_status st = wg__deflate_reserve(o, 2);
  if (st != WG_OK) return st;
  flevel = level < 2 ? 0u : level < 6 ? 1u : level == 6 ? 2u : 3u;
  flg = flevel << 6;
  flg += (31u - (cmf * 256u + flg) % 31u) % 31u;
  o->buf[o->len++] = (unsigned char)cmf;
  o->buf[o->len++] = (unsigned char)flg;
  if (level < 0) {
    st = wg__deflate_reserve_bits(o, wg__deflate_stored_bits(0, n));
    if (st == WG_OK) wg__deflate_put_stored(o, data, n, 1);
  } else {
    st = wg__deflate_compress(data, n, level, o);
  }
  if (st != WG_OK) return st;
  wg__deflate_align(o);
  st = wg__deflate_reserve(o, 4);
  if (st != WG_OK) return st;
  o->buf[o->len++] = (unsigned char)(adler >> 24);
  o->buf[o->len++] = (unsigned char)(adler >> 16);
  o->buf[o->len++] = (unsigned char)(adler >> 8);
  o->buf[o->len++] = (unsigned char)adler;
  return WG_OK;
}

/* Message of a compressor failure. */
WG__PRIV wg_status wg__zlib_fail(wg_error *err, wg_status st, const char *who,
                                 size_t n) {
  return wg__fail(err, st, NULL, 0, -1,
                  st == WG_ERR_NOMEM ? "%s: out of memory compressing %lu bytes"
                                     : "%s: output too large for %lu bytes",
                  who, (unsigned long)n);
}

WGDEF wg_status wg_zlib_compress(const unsigned char *data, size_t n,
                                 int level, const wg_allocator *a,
                                 unsigned char **out, size_t *out_size,
                                 wg_error *err) {
  wg_allocator al;
  wg__deflate_out o;
  wg_status st;
  wg__clear_error(err);
  if (!out || !out_size)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "zlib: out or out_size is NULL");
  *out = NULL;
  *out_size = 0;
  if (!data && n > 0)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "zlib: data is NULL with %lu bytes", (unsigned long)n);
  if (level < -1 || level > 9)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "zlib: level %d (-1 to 9)", level);
  if (!wg__resolve_allocator(a, &al))
    return wg__fail_allocator(err, NULL, "zlib");
  memset(&o, 0, sizeof o);
  o.a = &al;
  st = wg__zlib_stream(data, n, level == 0 ? 6 : level, &o);
  if (st != WG_OK) {
    wg__free(&al, o.buf);
    return wg__zlib_fail(err, st, "zlib", n);
  }
  *out = o.buf;
  *out_size = o.len;
  return WG_OK;
}

/* ---- PNG (W3C PNG 2nd edition, ISO/IEC 15948) ----------------------------- */

#define WG__PNG_IDAT_MAX ((size_t)1 << 20) /* compressed bytes per IDAT */

/* Colour type (11.2.2) holding img exactly in the fewest channels: grey
 * (0) when R = G = B everywhere (unless keep_rgb), alpha dropped when it is
 * 255 everywhere (grey + alpha 4, RGB 2, RGBA 6); keep_alpha: always 6. */
WG__PRIV int wg__png_colour_type(const wg_image *img, const wg_png_options *o) {
  size_t i, n = (size_t)img->width * (size_t)img->height;
  int opaque = 1, grey = !(o && o->keep_rgb);
  const unsigned char *p = img->pixels;
  if (o && o->keep_alpha) return 6;
  for (i = 0; i < n && (opaque || grey); i++, p += 4) {
    if (p[3] != 255) opaque = 0;
    if (p[0] != p[1] || p[1] != p[2]) grey = 0;
  }
  return grey ? (opaque ? 0 : 4) : (opaque ? 2 : 6);
}

/* Channels of a colour type (bytes per pixel at 8 bits). */
WG__PRIV size_t wg__png_channels(int colour_type) {
  return colour_type == 0 ? 1 : colour_type == 4 ? 2 : colour_type == 2 ? 3 : 4;
}

/* Paeth predictor (9.4): of left a, above b, upper left c the one nearest
 * to p = a + b - c, ties in the order a, b, c (|p - a| = |b - c|, ...;
 * written for conditional moves). */
WG__PRIV int wg__png_paeth(int a, int b, int c) {
  int pa = b - c, pb = a - c, pc = a + b - 2 * c, r;
  pa = pa < 0 ? -pa : pa;
  pb = pb < 0 ? -pb : pb;
  pc = pc < 0 ? -pc : pc;
  r = pb <= pc ? b : c;
  return ((pa <= pb) & (pa <= pc)) ? a : r;
}

/* Magnitude of a filtered byte read as signed (-128..127): v below 128,
 * else 256 - v = (v ^ 255) + 1, without a branch. */
#define WG__PNG_MAG(v) \
  (((unsigned)(v) ^ (0xffu * ((unsigned)(v) >> 7))) + ((unsigned)(v) >> 7))

/* Row cur (above it prev, zeros for the first row) filtered with type t
 * (9.2: 0 None, 1 Sub, 2 Up, 3 Average, 4 Paeth; bytes left of the row
 * count as 0) into out; returns the sum of the outputs' magnitudes as
 * signed bytes, the selection heuristic of 12.8. */
WG__PRIV uint64_t wg__png_filter_row(int t, const unsigned char *cur,
                                     const unsigned char *prev, size_t len,
                                     size_t bpp, unsigned char *out) {
  uint64_t sum = 0;
  size_t i, lead = bpp < len ? bpp : len;
  unsigned char v;
  for (i = 0; i < lead; i++) { /* no left neighbour: a = c = 0 */
    v = (unsigned char)(cur[i] - (t == 2 || t == 4 ? prev[i]
                                  : t == 3 ? prev[i] >> 1 : 0));
    out[i] = v;
    sum += WG__PNG_MAG(v);
  }
#define WG__PNG_FILTER_LOOP(pred)                                           \
  for (; i < len; i++) {                                                    \
    v = (unsigned char)(cur[i] - (pred));                                   \
    out[i] = v;                                                             \
    sum += WG__PNG_MAG(v);                                                  \
  }
  switch (t) {
  case 0: WG__PNG_FILTER_LOOP(0) break;
  case 1: WG__PNG_FILTER_LOOP(cur[i - bpp]) break;
  case 2: WG__PNG_FILTER_LOOP(prev[i]) break;
  case 3: WG__PNG_FILTER_LOOP((cur[i - bpp] + prev[i]) >> 1) break;
  default:
    WG__PNG_FILTER_LOOP(wg__png_paeth(cur[i - bpp], prev[i], prev[i - bpp]))
    break;
  }
#undef WG__PNG_FILTER_LOOP
  return sum;
}

/* Row y of img packed to bpp channels (1 grey, 2 grey + alpha, 3 RGB, 4
 * RGBA: the pixels themselves). */
WG__PRIV const unsigned char *wg__png_row(const wg_image *img, int y,
                                          size_t bpp, unsigned char *buf) {
  const unsigned char *src = img->pixels + 4 * (size_t)y * (size_t)img->width;
  size_t x, w = (size_t)img->width;
  if (bpp == 4) return src;
  for (x = 0; x < w; x++, src += 4) {
    if (bpp == 3) {
      memcpy(buf + 3 * x, src, 3);
    } else if (bpp == 2) {
      buf[2 * x] = src[0];
      buf[2 * x + 1] = src[3];
    } else {
      buf[x] = src[0];
    }
  }
  return buf;
}

/* The filtered image (7.3, 9): per row a filter-type byte and the row
 * under the filter of least wg__png_filter_row sum (ties: the lower
 * type). scratch holds 5 rows of len bytes. */
WG__PRIV void wg__png_filter_image(const wg_image *img, size_t bpp,
                                   unsigned char *scratch,
                                   unsigned char *filtered) {
  size_t len = bpp * (size_t)img->width;
  unsigned char *zero = scratch, *packed[2], *trial[2];
  const unsigned char *prev = zero;
  int y, t;
  packed[0] = scratch + len;
  packed[1] = scratch + 2 * len;
  trial[0] = scratch + 3 * len;
  trial[1] = scratch + 4 * len;
  memset(zero, 0, len);
  for (y = 0; y < img->height; y++) {
    const unsigned char *cur = wg__png_row(img, y, bpp, packed[y & 1]);
    unsigned char *row = filtered + (size_t)y * (len + 1);
    uint64_t best = 0;
    int best_t = 0, slot = 0;
    for (t = 0; t < 5; t++) {
      uint64_t sum = wg__png_filter_row(t, cur, prev, len, bpp, trial[slot]);
      if (t == 0 || sum < best) {
        best = sum;
        best_t = t;
        slot = 1 - slot; /* keep it; the next trial goes to the other */
      }
    }
    row[0] = (unsigned char)best_t;
    memcpy(row + 1, trial[1 - slot], len);
    prev = cur;
  }
}

WG__PRIV void wg__png_put32(unsigned char *p, uint32_t v) {
  p[0] = (unsigned char)(v >> 24);
  p[1] = (unsigned char)(v >> 16);
  p[2] = (unsigned char)(v >> 8);
  p[3] = (unsigned char)v;
}

/* One chunk at dst (5.3): length, type, data, CRC-32 of type and data.
 * Returns its size. */
WG__PRIV size_t wg__png_chunk(unsigned char *dst, const char *type,
                              const unsigned char *data, size_t len) {
  wg__png_put32(dst, (uint32_t)len);
  memcpy(dst + 4, type, 4);
  if (len) memcpy(dst + 8, data, len);
  wg__png_put32(dst + 8 + len, wg_crc32(0, dst + 4, len + 4));
  return len + 12;
}

/* The file (5.2 signature, 11.2.2 IHDR, IDAT chunks of at most
 * WG__PNG_IDAT_MAX bytes, IEND) around the zlib stream z[0..zn). */
WG__PRIV wg_status wg__png_assemble(const wg_image *img, int colour_type,
                                    const unsigned char *z, size_t zn,
                                    const wg_allocator *a,
                                    unsigned char **png, size_t *size) {
  static const unsigned char signature[8] = {137, 80, 78, 71, 13, 10, 26, 10};
  unsigned char ihdr[13], *p;
  size_t chunks = (zn + WG__PNG_IDAT_MAX - 1) / WG__PNG_IDAT_MAX, total, i, k;
  if (!wg__mul_size(chunks, 12, &total) || !wg__add_size(total, zn, &total) ||
      !wg__add_size(total, 8 + 25 + 12, &total))
    return WG_ERR_OVERFLOW;
  p = WG__ALLOC(a, unsigned char, total);
  if (!p) return WG_ERR_NOMEM;
  wg__png_put32(ihdr, (uint32_t)img->width);
  wg__png_put32(ihdr + 4, (uint32_t)img->height);
  ihdr[8] = 8;                          /* bit depth */
  ihdr[9] = (unsigned char)colour_type; /* 0 grey, 2 RGB, 4 GA, 6 RGBA */
  ihdr[10] = ihdr[11] = ihdr[12] = 0;   /* deflate, filter set 0, no interlace */
  memcpy(p, signature, 8);
  k = 8 + wg__png_chunk(p + 8, "IHDR", ihdr, 13);
  for (i = 0; i < zn; i += WG__PNG_IDAT_MAX)
    k += wg__png_chunk(p + k, "IDAT", z + i,
                       zn - i < WG__PNG_IDAT_MAX ? zn - i : WG__PNG_IDAT_MAX);
  k += wg__png_chunk(p + k, "IEND", NULL, 0);
  WG_ASSERT(k == total);
  *png = p;
  *size = total;
  return WG_OK;
}

/* Arguments of wg_image_encode_png; resolves the image's allocator. */
WG__PRIV wg_status wg__png_check(const wg_image *img, const wg_png_options *o,
                                 unsigned char **png, size_t *size,
                                 wg_allocator *a, wg_error *err) {
  int level = o ? o->level : 0;
  if (!img || !png || !size)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "png: image, png or size is NULL");
  if (level < -1 || level > 9)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "png: level %d (-1 to 9)", level);
  if (img->width < 1 || img->height < 1 || img->width > WG_IMAGE_MAX_SIDE ||
      img->height > WG_IMAGE_MAX_SIDE || !img->pixels)
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1,
                    "png: image of %d x %d with %s pixels", img->width,
                    img->height, img->pixels ? "its" : "NULL");
  if (!wg__resolve_allocator(&img->allocator, a))
    return wg__fail_allocator(err, NULL, "png");
  return WG_OK;
}

WGDEF wg_status wg_image_encode_png(const wg_image *img,
                                    const wg_png_options *o,
                                    unsigned char **png, size_t *size,
                                    wg_error *err) {
  wg_allocator a;
  wg__deflate_out z;
  unsigned char *scratch, *filtered;
  size_t bpp, len, rows;
  int level, colour_type;
  wg_status st;
  wg__clear_error(err);
  if (png) *png = NULL;
  if (size) *size = 0;
  st = wg__png_check(img, o, png, size, &a, err);
  if (st != WG_OK) return st;
  level = o && o->level ? o->level : 6;
  colour_type = wg__png_colour_type(img, o);
  bpp = wg__png_channels(colour_type);
  len = bpp * (size_t)img->width;
  if (!wg__add_size(len, 1, &rows) ||
      !wg__mul_size(rows, (size_t)img->height, &rows))
    return wg__fail(err, WG_ERR_OVERFLOW, NULL, 0, -1,
                    "png: %d x %d image too large", img->width, img->height);
  scratch = WG__ALLOC(&a, unsigned char, 5 * len);
  filtered = WG__ALLOC(&a, unsigned char, rows);
  if (!scratch || !filtered) {
    wg__free(&a, scratch);
    wg__free(&a, filtered);
    return wg__zlib_fail(err, WG_ERR_NOMEM, "png", rows);
  }
  wg__png_filter_image(img, bpp, scratch, filtered);
  wg__free(&a, scratch);
  memset(&z, 0, sizeof z);
  z.a = &a;
  st = wg__zlib_stream(filtered, rows, level, &z);
  wg__free(&a, filtered);
  if (st == WG_OK)
    st = wg__png_assemble(img, colour_type, z.buf, z.len, &a, png, size);
  wg__free(&a, z.buf);
  return st == WG_OK ? WG_OK : wg__zlib_fail(err, st, "png", rows);
}

WGDEF void wg_png_free(const wg_image *img, unsigned char *png) {
  wg_allocator a;
  if (!png || !wg__resolve_allocator(img ? &img->allocator : NULL, &a)) return;
  wg__free(&a, png);
}

#ifndef WG_NO_STDIO
WGDEF wg_status wg_image_write_png(const wg_image *img,
                                   const wg_png_options *o, const char *path,
                                   wg_error *err) {
  unsigned char *png = NULL;
  size_t size = 0;
  FILE *f;
  int bad;
  wg_status st;
  if (!path) {
    wg__clear_error(err);
    return wg__fail(err, WG_ERR_INVALID_ARG, NULL, 0, -1, "png: path is NULL");
  }
  st = wg_image_encode_png(img, o, &png, &size, err);
  if (st != WG_OK) return st;
  f = fopen(path, "wb");
  if (!f) {
    int e = errno;
    wg_png_free(img, png);
    return wg__fail(err, WG_ERR_IO, path, 0, -1, "cannot open for writing: %s",
                    strerror(e));
  }
  errno = 0;
  bad = fwrite(png, 1, size, f) != size;
  if (bad) bad = errno ? errno : EIO;
  errno = 0;
  if (fclose(f) != 0 && !bad) bad = errno ? errno : EIO;
  wg_png_free(img, png);
  if (bad)
    return wg__fail(err, WG_ERR_IO, path, 0, -1, "write error: %s",
                    strerror(bad));
  return WG_OK;
}
#endif

/* WG-SECTION picture implementation END */

#ifdef __cplusplus
}
#endif

#endif /* WEINGARTEN_IMPLEMENTATION_DONE */
#endif /* WEINGARTEN_IMPLEMENTATION */
