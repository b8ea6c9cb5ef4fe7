/**
 * @file tree.c
 * @brief Octree build (Morton keys, radix sort, contiguous node ranges), node moments and
 *        neighbour search (open and periodic boundaries).
 */
#include "tree.h"

#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#ifdef __SSE2__
#include <emmintrin.h>
#endif

#define MORTON_BITS 21 /* bits per axis in a 63-bit key */
#define MORTON_CELLS (1u << MORTON_BITS)

#if defined(__GNUC__)
#define TREE_INLINE static inline __attribute__((always_inline))
#else
#define TREE_INLINE static inline
#endif

/* max/min without the libm calls fmax/fmin need for NaN semantics (not inlined without -ffast-math) */
TREE_INLINE double dmax(double a, double b)
{
  return a > b ? a : b;
}
TREE_INLINE double dmin(double a, double b)
{
  return a < b ? a : b;
}

/* ------------------------------------------------------------------ keys and sort */

uint64_t tree_morton_spread3(uint64_t v)
{
  v &= 0x1fffffu;
  v = (v | v << 32) & 0x001f00000000ffffull;
  v = (v | v << 16) & 0x001f0000ff0000ffull;
  v = (v | v << 8) & 0x100f00f00f00f00full;
  v = (v | v << 4) & 0x10c30c30c30c30c3ull;
  v = (v | v << 2) & 0x1249249249249249ull;
  return v;
}

void tree_radix_sort(uint64_t *key, int *idx, uint64_t *tmp_key, int *tmp_idx, size_t n)
{
  if (n == 0) return;
  uint64_t *src_k = key, *dst_k = tmp_key;
  int *src_i = idx, *dst_i = tmp_idx;
  for (int shift = 0; shift < 64; shift += 8) {
    size_t count[256] = {0};
    for (size_t k = 0; k < n; ++k)
      count[(src_k[k] >> shift) & 0xff]++;
    if (count[(src_k[0] >> shift) & 0xff] == n) continue;
    size_t sum = 0;
    for (int b = 0; b < 256; ++b) {
      size_t c = count[b];
      count[b] = sum;
      sum += c;
    }
    for (size_t k = 0; k < n; ++k) {
      size_t pos = count[(src_k[k] >> shift) & 0xff]++;
      dst_k[pos] = src_k[k];
      dst_i[pos] = src_i[k];
    }
    uint64_t *sk = src_k;
    src_k = dst_k;
    dst_k = sk;
    int *si = src_i;
    src_i = dst_i;
    dst_i = si;
  }
  if (src_k != key) {
    memcpy(key, src_k, n * sizeof *key);
    memcpy(idx, src_i, n * sizeof *idx);
  }
}

/* ------------------------------------------------------------------ topology */

struct builder {
  struct tree *t;
  const uint64_t *key;
  int leaf_size;
};

/* Reserve k contiguous nodes; returns the first index or -1. */
static int node_alloc(struct tree *t, int k)
{
  if (t->n_nodes + k > t->cap_nodes) {
    int cap = t->cap_nodes * 2;
    if (cap < t->n_nodes + k) cap = t->n_nodes + k;
    struct tree_node *nn = realloc(t->nodes, (size_t)cap * sizeof *nn);
    if (!nn) return -1;
    t->nodes = nn;
    t->cap_nodes = cap;
  }
  int first = t->n_nodes;
  t->n_nodes += k;
  return first;
}

/* First position in [lo, hi) whose octant digit at `shift` exceeds `oct` (digits ascend there). */
static int octant_end(const uint64_t *key, int lo, int hi, int shift, unsigned oct)
{
  while (lo < hi) {
    int mid = lo + (hi - lo) / 2;
    if (((key[mid] >> shift) & 7u) <= oct)
      lo = mid + 1;
    else
      hi = mid;
  }
  return lo;
}

static int build_node(struct builder *b, int no, int level)
{
  struct tree *t = b->t;
  const int first = t->nodes[no].first, count = t->nodes[no].count, next = t->nodes[no].next;
  const double side = t->nodes[no].side;
  double c[3] = {t->nodes[no].center[0], t->nodes[no].center[1], t->nodes[no].center[2]};
  t->nodes[no].child = -1;
  t->nodes[no].n_child = 0;
  if (count <= b->leaf_size || level >= MORTON_BITS) return 0;

  const int shift = 3 * (MORTON_BITS - 1 - level);
  int bound[9];
  bound[0] = first;
  int n_child = 0;
  for (unsigned o = 0; o < 8; ++o) {
    bound[o + 1] = octant_end(b->key, bound[o], first + count, shift, o);
    n_child += bound[o + 1] > bound[o];
  }
  const int c0 = node_alloc(t, n_child);
  if (c0 < 0) return -1;
  t->nodes[no].child = c0;
  t->nodes[no].n_child = n_child;
  const double q = 0.25 * side;
  int k = 0;
  for (unsigned o = 0; o < 8; ++o) {
    if (bound[o + 1] == bound[o]) continue;
    struct tree_node *ch = &t->nodes[c0 + k];
    memset(ch, 0, sizeof *ch);
    ch->center[0] = c[0] + ((o >> 2) & 1u ? q : -q); /* key bit order: x, y, z */
    ch->center[1] = c[1] + ((o >> 1) & 1u ? q : -q);
    ch->center[2] = c[2] + (o & 1u ? q : -q);
    ch->side = 0.5 * side;
    ch->first = bound[o];
    ch->count = bound[o + 1] - bound[o];
    ch->next = (k == n_child - 1) ? next : c0 + k + 1;
    ++k;
  }
  for (k = 0; k < n_child; ++k)
    if (build_node(b, c0 + k, level + 1)) return -1;
  return 0;
}

/* ------------------------------------------------------------------ moments */

/* Bounding boxes, mass, com, quadrupole, h_max, eps_max bottom-up (children have larger indices than
   their parent), then the walk copies.  bbox_geometry: opening cube from the bounding box instead of the
   Morton cell (drifted trees). */
static void compute_moments(struct tree *t, int bbox_geometry)
{
  for (int no = t->n_nodes - 1; no >= 0; --no) {
    struct tree_node *nd = &t->nodes[no];
    double m = 0, s[3] = {0, 0, 0}, bmin[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL},
           bmax[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL}, h_max = 0, eps_max = 0;
    if (nd->child < 0) {
      for (int k = nd->first; k < nd->first + nd->count; ++k) {
        for (int d = 0; d < 3; ++d) {
          s[d] += t->mass[k] * t->x[k][d];
          if (t->x[k][d] < bmin[d]) bmin[d] = t->x[k][d];
          if (t->x[k][d] > bmax[d]) bmax[d] = t->x[k][d];
        }
        m += t->mass[k];
        if (t->h && t->h[k] > h_max) h_max = t->h[k];
        if (t->eps[k] > eps_max) eps_max = t->eps[k];
      }
    } else {
      for (int c = nd->child; c < nd->child + nd->n_child; ++c) {
        const struct tree_node *ch = &t->nodes[c];
        for (int d = 0; d < 3; ++d) {
          s[d] += ch->mass * ch->com[d];
          if (ch->bmin[d] < bmin[d]) bmin[d] = ch->bmin[d];
          if (ch->bmax[d] > bmax[d]) bmax[d] = ch->bmax[d];
        }
        m += ch->mass;
        if (ch->h_max > h_max) h_max = ch->h_max;
        if (ch->eps_max > eps_max) eps_max = ch->eps_max;
      }
    }
    nd->mass = m;
    for (int d = 0; d < 3; ++d) {
      nd->com[d] = m > 0 ? s[d] / m : 0.5 * (bmin[d] + bmax[d]);
      nd->bmin[d] = bmin[d];
      nd->bmax[d] = bmax[d];
    }
    nd->h_max = h_max;
    nd->eps_max = eps_max;

    /* traceless quadrupole about com: sum m (3 d d - d^2 1) (+ the children's own) */
    double qd[6] = {0, 0, 0, 0, 0, 0};
    const int leaf = nd->child < 0;
    const int lo = leaf ? nd->first : nd->child, hi = leaf ? nd->first + nd->count : nd->child + nd->n_child;
    for (int k = lo; k < hi; ++k) {
      const double *pos = leaf ? t->x[k] : t->nodes[k].com;
      const double mk = leaf ? t->mass[k] : t->nodes[k].mass;
      const double *qk = leaf ? NULL : t->nodes[k].quad;
      const double dx = pos[0] - nd->com[0], dy = pos[1] - nd->com[1], dz = pos[2] - nd->com[2];
      const double r2 = dx * dx + dy * dy + dz * dz;
      qd[0] += mk * (3 * dx * dx - r2);
      qd[1] += mk * (3 * dy * dy - r2);
      qd[2] += mk * (3 * dz * dz - r2);
      qd[3] += mk * 3 * dx * dy;
      qd[4] += mk * 3 * dx * dz;
      qd[5] += mk * 3 * dy * dz;
      if (qk)
        for (int j = 0; j < 6; ++j)
          qd[j] += qk[j];
    }
    memcpy(nd->quad, qd, sizeof qd);
  }

  for (int no = 0; no < t->n_nodes; ++no) {
    const struct tree_node *nd = &t->nodes[no];
    struct tree_ngb_node *w = &t->ngb[no];
    struct tree_grav_node *g = &t->grav[no];
    for (int d = 0; d < 3; ++d) {
      w->bmin[d] = nd->bmin[d];
      w->bmax[d] = nd->bmax[d];
      g->com[d] = nd->com[d];
    }
    w->h_max = nd->h_max;
    w->first = g->first = nd->first;
    w->count = g->count = nd->count;
    w->child = g->child = nd->child;
    w->next = g->next = nd->next;
    g->mass = nd->mass;
    memcpy(g->quad, nd->quad, sizeof g->quad);
    double l = nd->side;
    if (bbox_geometry) {
      for (int d = 0; d < 3; ++d) {
        g->center[d] = 0.5 * (nd->bmin[d] + nd->bmax[d]);
        if (nd->bmax[d] - nd->bmin[d] > l) l = nd->bmax[d] - nd->bmin[d];
      }
    } else {
      for (int d = 0; d < 3; ++d)
        g->center[d] = nd->center[d];
    }
    g->half_open = TREE_OPEN_CUBE_HALF * l;
    g->l2 = l * l;
    g->ml2 = nd->mass * l * l;
    g->hs_max = TREE_SPLINE_PER_EPS * nd->eps_max;
    g->added_elsewhere = 0;
  }
}

/* ------------------------------------------------------------------ build */

/* Reallocate the array whose pointer is at pptr (any object pointer type) to n elements of size sz;
   -1 on failure (the old array is kept). */
static int ensure(void *pptr, size_t n, size_t sz)
{
  void *old;
  memcpy(&old, pptr, sizeof old);
  void *q = realloc(old, (n > 0 ? n : 1) * sz);
  if (!q) return -1;
  memcpy(pptr, &q, sizeof q);
  return 0;
}

/* Sort t->x, mass, eps, h, already filled in input order, into Morton order and build
   the nodes.  The key cube is [0, longest box side)^3 if periodic, else the bounding cube of the points. */
static int build_sorted(struct tree *t, int leaf_size, int bbox_geometry)
{
  const size_t n = t->n;
  if (leaf_size < 1) leaf_size = 1;
  double lo[3], side;
  if (t->box_size[0] > 0) {
    lo[0] = lo[1] = lo[2] = 0;
    side = fmax(t->box_size[0], fmax(t->box_size[1], t->box_size[2]));
  } else if (t->key_side > 0) {
    memcpy(lo, t->key_lo, sizeof lo);
    side = t->key_side;
  } else {
    double mn[3] = {HUGE_VAL, HUGE_VAL, HUGE_VAL}, mx[3] = {-HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
    for (size_t k = 0; k < n; ++k)
      for (int d = 0; d < 3; ++d) {
        if (t->x[k][d] < mn[d]) mn[d] = t->x[k][d];
        if (t->x[k][d] > mx[d]) mx[d] = t->x[k][d];
      }
    side = 0;
    for (int d = 0; d < 3; ++d)
      if (mx[d] - mn[d] > side) side = mx[d] - mn[d];
    side = side > 0 ? side * (1.0 + 1e-6) : 1.0;
    for (int d = 0; d < 3; ++d)
      lo[d] = 0.5 * (mn[d] + mx[d]) - 0.5 * side;
  }

  /* scratch: 2n keys, n ints, 3n doubles */
  const size_t need = n * (2 * sizeof(uint64_t) + 3 * sizeof(double) + sizeof(int)) + 64;
  if (need > t->scratch_bytes) {
    if (ensure(&t->scratch, need, 1)) return -1;
    t->scratch_bytes = need;
  }
  uint64_t *key = t->scratch;
  double *tmp = (double *)(key + 2 * n);
  int *tmp_idx = (int *)(tmp + 3 * n);

  const double scale = MORTON_CELLS / side;
  for (size_t k = 0; k < n; ++k) {
    uint64_t ic[3];
    for (int d = 0; d < 3; ++d) {
      double f = (t->x[k][d] - lo[d]) * scale;
      long v = (long)f;
      if (v < 0) v = 0;
      if (v > (long)MORTON_CELLS - 1) v = MORTON_CELLS - 1;
      ic[d] = (uint64_t)v;
    }
    key[k] = tree_morton_spread3(ic[0]) << 2 | tree_morton_spread3(ic[1]) << 1 | tree_morton_spread3(ic[2]);
    t->index[k] = (int)k;
  }
  tree_radix_sort(key, t->index, key + n, tmp_idx, n);

  /* permute the copies into Morton order (index[] still maps to input positions here) */
  double(*xs)[3] = (double(*)[3])tmp;
  for (size_t k = 0; k < n; ++k)
    memcpy(xs[k], t->x[t->index[k]], sizeof xs[k]);
  memcpy(t->x, xs, n * sizeof *t->x);
  double *arrays[3] = {t->mass, t->eps, t->h};
  for (int a = 0; a < 3; ++a) {
    if (!arrays[a]) continue;
    for (size_t k = 0; k < n; ++k)
      tmp[k] = arrays[a][t->index[k]];
    memcpy(arrays[a], tmp, n * sizeof *tmp);
  }

  t->n_nodes = 0;
  if (n > 0) {
    int guess = (int)(2 * n / (size_t)leaf_size) + 16;
    if (t->cap_nodes < guess) {
      if (ensure(&t->nodes, (size_t)guess, sizeof *t->nodes)) return -1;
      t->cap_nodes = guess;
    }
    int root = node_alloc(t, 1);
    struct tree_node *r = &t->nodes[root];
    memset(r, 0, sizeof *r);
    for (int d = 0; d < 3; ++d)
      r->center[d] = lo[d] + 0.5 * side;
    r->side = side;
    r->first = 0;
    r->count = (int)n;
    r->next = -1;
    struct builder b = {t, key, leaf_size};
    if (build_node(&b, root, 0)) return -1;
  }
  if (t->cap_walk < t->n_nodes || !t->ngb) {
    const int c = t->cap_nodes > 0 ? t->cap_nodes : 1;
    if (ensure(&t->ngb, (size_t)c, sizeof *t->ngb) || ensure(&t->grav, (size_t)c, sizeof *t->grav)) return -1;
    t->cap_walk = c;
  }
  compute_moments(t, bbox_geometry);

  /* inverse permutation and gravity target groups (in Morton order) */
  for (size_t k = 0; k < n; ++k)
    t->rank[t->index[k]] = (int)k;
  int n_groups = 0;
  for (int no = t->n_nodes > 0 ? 0 : -1; no >= 0;) {
    const struct tree_node *nd = &t->nodes[no];
    if (nd->count <= TREE_GROUP_MAX || nd->child < 0) {
      ++n_groups;
      no = nd->next;
    } else {
      no = nd->child;
    }
  }
  if (ensure(&t->groups, (size_t)n_groups, sizeof *t->groups)) return -1;
  t->n_groups = 0;
  for (int no = t->n_nodes > 0 ? 0 : -1; no >= 0;) {
    const struct tree_node *nd = &t->nodes[no];
    if (nd->count <= TREE_GROUP_MAX || nd->child < 0) {
      t->groups[t->n_groups++] = no;
      no = nd->next;
    } else {
      no = nd->child;
    }
  }
  return 0;
}

/* Per-particle arrays for n entries (reused when large enough); h on demand. */
static int alloc_arrays(struct tree *t, size_t n, int with_h)
{
  if (n > t->cap_n || !t->index) {
    const size_t m = n > 0 ? n : 1;
    if (ensure(&t->index, m, sizeof *t->index) || ensure(&t->rank, m, sizeof *t->rank) ||
        ensure(&t->x, m, sizeof *t->x) || ensure(&t->mass, m, sizeof *t->mass) ||
        ensure(&t->eps, m, sizeof *t->eps))
      return -1;
    if (t->h && ensure(&t->h, m, sizeof *t->h)) return -1;
    t->cap_n = m;
  }
  if (with_h && !t->h && ensure(&t->h, t->cap_n, sizeof *t->h)) return -1;
  if (!with_h) {
    free(t->h);
    t->h = NULL;
  }
  return 0;
}

int tree_rebuild(struct tree *t, const struct part *p, const struct gas *gas, size_t n,
                 const double *box_size, int leaf_size)
{
  t->n = n;
  for (int d = 0; d < 3; ++d)
    t->box_size[d] = box_size && box_size[0] > 0 ? box_size[d] : 0;
  if (alloc_arrays(t, n, gas != NULL)) goto fail;
  for (size_t k = 0; k < n; ++k) {
    for (int d = 0; d < 3; ++d) {
      double xd = p[k].x[d];
      if (t->box_size[d] > 0) {
        xd -= t->box_size[d] * floor(xd / t->box_size[d]);
        if (xd >= t->box_size[d]) xd = 0; /* rounding of tiny negatives */
      }
      t->x[k][d] = xd;
    }
    t->mass[k] = p[k].mass;
    t->eps[k] = p[k].eps;
    if (gas) t->h[k] = gas[k].h;
  }
  if (build_sorted(t, leaf_size, 0)) goto fail;
  return 0;
fail:
  tree_free(t);
  return -1;
}

int tree_build(struct tree *t, const struct part *p, const struct gas *gas, size_t n, const double *box_size,
               int leaf_size)
{
  memset(t, 0, sizeof *t);
  return tree_rebuild(t, p, gas, n, box_size, leaf_size);
}

void tree_free(struct tree *t)
{
  free(t->nodes);
  free(t->index);
  free(t->x);
  free(t->mass);
  free(t->h);
  free(t->eps);
  free(t->ngb);
  free(t->grav);
  free(t->scratch);
  free(t->rank);
  free(t->groups);
  memset(t, 0, sizeof *t);
}

void tree_update_h(struct tree *t, const struct gas *gas)
{
  if (!t->h && ensure(&t->h, t->cap_n, sizeof *t->h)) return;
  for (size_t k = 0; k < t->n; ++k)
    t->h[k] = gas[t->index[k]].h;
  for (int no = t->n_nodes - 1; no >= 0; --no) {
    struct tree_node *nd = &t->nodes[no];
    double h_max = 0;
    if (nd->child < 0) {
      for (int k = nd->first; k < nd->first + nd->count; ++k)
        if (t->h[k] > h_max) h_max = t->h[k];
    } else {
      for (int c = nd->child; c < nd->child + nd->n_child; ++c)
        if (t->nodes[c].h_max > h_max) h_max = t->nodes[c].h_max;
    }
    nd->h_max = h_max;
    t->ngb[no].h_max = h_max;
  }
}

void tree_update_moments(struct tree *t, const struct part *p)
{
  for (size_t k = 0; k < t->n; ++k) {
    const struct part *pk = &p[t->index[k]];
    for (int d = 0; d < 3; ++d) {
      double xd = pk->x[d];
      if (t->box_size[d] > 0) {
        xd -= t->box_size[d] * floor(xd / t->box_size[d]);
        if (xd >= t->box_size[d]) xd = 0;
      }
      t->x[k][d] = xd;
    }
    t->mass[k] = pk->mass;
    t->eps[k] = pk->eps;
  }
  compute_moments(t, 1);
}

/* ------------------------------------------------------------------ neighbour search */

/* Squared distance from x to the box [bmin, bmax] (nearest periodic image in the box of sides L). */
TREE_INLINE double box_dist2(const struct tree_ngb_node *nd, const double x[3], const double L[3],
                             int periodic)
{
  double d2 = 0;
  for (int d = 0; d < 3; ++d) {
    double e = dmax(dmax(nd->bmin[d] - x[d], x[d] - nd->bmax[d]), 0.0);
    /* other way round the periodic box: L - width - e (>= 0 as box and x lie in [0, L)) */
    if (periodic) e = dmin(e, L[d] - (nd->bmax[d] - nd->bmin[d]) - e);
    d2 += e * e;
  }
  return d2;
}

TREE_INLINE double wrap(double d, double L, double half_L)
{
  if (d > half_L)
    d -= L;
  else if (d < -half_L)
    d += L;
  return d;
}

/* Stack-free walk; sym: radius max(h_i, H_j) with node pruning on h_max, else radius r = h_i. */
TREE_INLINE size_t ngb_walk(const struct tree *t, const double xin[3], double h_i, int sym, int periodic,
                            int *idx, double (*dxo)[3], size_t cap)
{
  if (t->n == 0 || t->n_nodes == 0) return 0;
  const double *L = t->box_size, half_L[3] = {0.5 * L[0], 0.5 * L[1], 0.5 * L[2]};
  double x[3] = {xin[0], xin[1], xin[2]};
  if (periodic)
    for (int d = 0; d < 3; ++d) {
      x[d] -= L[d] * floor(x[d] / L[d]);
      if (x[d] >= L[d]) x[d] = 0;
    }
  const double h2_i = h_i * h_i;
  const struct tree_ngb_node *nodes = t->ngb;
  const double(*X)[3] = (const double(*)[3])t->x;
  const double *H = t->h;
  size_t n_found = 0;
  int no = 0;
  while (no >= 0) {
    const struct tree_ngb_node *nd = &nodes[no];
    double rn2 = h2_i;
    if (sym && nd->h_max > h_i) rn2 = nd->h_max * nd->h_max;
    if (box_dist2(nd, x, L, periodic) >= rn2) {
      no = nd->next;
      continue;
    }
    /* node entirely inside the h_i ball (direct images; valid periodically as h_i <= L/2): take its
       whole contiguous range without distance tests */
    double far2 = 0;
    for (int d = 0; d < 3; ++d) {
      const double e = dmax(x[d] - nd->bmin[d], nd->bmax[d] - x[d]);
      far2 += e * e;
    }
    if (far2 < h2_i && (!periodic || h_i <= dmin(half_L[0], dmin(half_L[1], half_L[2])))) {
      const int end = nd->first + nd->count;
      for (int k = nd->first; k < end; ++k) {
        if (n_found < cap) {
          idx[n_found] = t->index[k];
          if (dxo) {
            dxo[n_found][0] = X[k][0] - x[0];
            dxo[n_found][1] = X[k][1] - x[1];
            dxo[n_found][2] = X[k][2] - x[2];
          }
        }
        ++n_found;
      }
      no = nd->next;
      continue;
    }
    if (nd->child >= 0) {
      no = nd->child;
      continue;
    }
    const int end = nd->first + nd->count;
    const int room = n_found + (size_t)nd->count <= cap; /* then store unconditionally (no branch) */
    for (int k = nd->first; k < end; ++k) {
      double dx = X[k][0] - x[0], dy = X[k][1] - x[1], dz = X[k][2] - x[2];
      if (periodic) {
        dx = wrap(dx, L[0], half_L[0]);
        dy = wrap(dy, L[1], half_L[1]);
        dz = wrap(dz, L[2], half_L[2]);
      }
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double lim2 = (sym && H) ? dmax(h2_i, H[k] * H[k]) : h2_i;
      const int in = r2 < lim2;
      if (room) {
        idx[n_found] = t->index[k];
        if (dxo) {
          dxo[n_found][0] = dx;
          dxo[n_found][1] = dy;
          dxo[n_found][2] = dz;
        }
      } else if (in && n_found < cap) {
        idx[n_found] = t->index[k];
        if (dxo) {
          dxo[n_found][0] = dx;
          dxo[n_found][1] = dy;
          dxo[n_found][2] = dz;
        }
      }
      n_found += (size_t)in;
    }
    no = nd->next;
  }
  return n_found;
}

size_t tree_ngb_ball(const struct tree *t, const double x[3], double r, int *idx, double (*dx)[3], size_t cap)
{
  if (t->box_size[0] > 0) return ngb_walk(t, x, r, 0, 1, idx, dx, cap);
  return ngb_walk(t, x, r, 0, 0, idx, dx, cap);
}

size_t tree_ngb_sym(const struct tree *t, const double x[3], double h_i, int *idx, double (*dx)[3],
                    size_t cap)
{
  if (t->box_size[0] > 0) return ngb_walk(t, x, h_i, 1, 1, idx, dx, cap);
  return ngb_walk(t, x, h_i, 1, 0, idx, dx, cap);
}

/* ------------------------------------------------------------------ group neighbour search */

/* Gap between the intervals [a0, a1] and [b0, b1] along one axis (0 if they overlap); periodically the
   shorter way round a circle of length L (both intervals inside [0, L)). */
TREE_INLINE double interval_gap(double a0, double a1, double b0, double b1, double L, int periodic)
{
  double e = dmax(dmax(b0 - a1, a0 - b1), 0.0);
  if (periodic) e = dmin(e, dmax(L - (a1 - a0) - (b1 - b0) - e, 0.0));
  return e;
}

static int leaf_set_reserve(struct tree_leaf_set *ls, size_t n)
{
  if (n <= ls->cap) return 0;
  const size_t c = 2 * n + 64;
  double **arr[8] = {&ls->lo[0], &ls->lo[1], &ls->lo[2], &ls->hi[0],
                     &ls->hi[1], &ls->hi[2], &ls->h2,    &ls->d2};
  for (int a = 0; a < 8; ++a)
    if (ensure(arr[a], c, sizeof(double))) return -1;
  if (ensure(&ls->first, c, sizeof *ls->first) || ensure(&ls->count, c, sizeof *ls->count)) return -1;
  ls->cap = c;
  return 0;
}

void tree_leaf_set_free(struct tree_leaf_set *ls)
{
  for (int d = 0; d < 3; ++d) {
    free(ls->lo[d]);
    free(ls->hi[d]);
  }
  free(ls->h2);
  free(ls->d2);
  free(ls->first);
  free(ls->count);
  memset(ls, 0, sizeof *ls);
}

TREE_INLINE int group_leaves(const struct tree *t, const double lo[3], const double hi[3], double r, int sym,
                             const int *skip_key, int key_min, int periodic, struct tree_leaf_set *ls)
{
  ls->n = ls->n_part = 0;
  if (t->n == 0 || t->n_nodes == 0) return 0;
  const double *L = t->box_size, r2 = r * r;
  const struct tree_ngb_node *nodes = t->ngb;
  int no = 0;
  while (no >= 0) {
    const struct tree_ngb_node *nd = &nodes[no];
    if (skip_key && skip_key[no] <= key_min) {
      no = nd->next;
      continue;
    }
    const double rn2 = (sym && nd->h_max > r) ? nd->h_max * nd->h_max : r2;
    double d2 = 0;
    for (int d = 0; d < 3; ++d) {
      const double e = interval_gap(lo[d], hi[d], nd->bmin[d], nd->bmax[d], L[d], periodic);
      d2 += e * e;
    }
    if (d2 >= rn2) {
      no = nd->next;
      continue;
    }
    if (nd->child >= 0) {
      no = nd->child;
      continue;
    }
    if (ls->n == ls->cap && leaf_set_reserve(ls, ls->n + 1)) return -1;
    const size_t l = ls->n++;
    for (int d = 0; d < 3; ++d) {
      ls->lo[d][l] = nd->bmin[d];
      ls->hi[d][l] = nd->bmax[d];
    }
    ls->h2[l] = sym ? nd->h_max * nd->h_max : 0.0;
    ls->first[l] = nd->first;
    ls->count[l] = nd->count;
    ls->n_part += (size_t)nd->count;
    no = nd->next;
  }
  return 0;
}

int tree_ngb_group_leaves(const struct tree *t, const double lo[3], const double hi[3], double r, int sym,
                          const int *skip_key, int key_min, struct tree_leaf_set *ls)
{
  if (t->box_size[0] > 0) return group_leaves(t, lo, hi, r, sym, skip_key, key_min, 1, ls);
  return group_leaves(t, lo, hi, r, sym, skip_key, key_min, 0, ls);
}

TREE_INLINE size_t leaves_filter(const struct tree *t, struct tree_leaf_set *ls, const double xin[3],
                                 double h_i, int sym, int periodic, int *pos, double *dxo, double *dyo,
                                 double *dzo, double *r2o)
{
  const double *L = t->box_size, half_L[3] = {0.5 * L[0], 0.5 * L[1], 0.5 * L[2]};
  double x[3] = {xin[0], xin[1], xin[2]};
  if (periodic)
    for (int d = 0; d < 3; ++d) {
      x[d] -= L[d] * floor(x[d] / L[d]);
      if (x[d] >= L[d]) x[d] = 0;
    }
  const double h2_i = h_i * h_i;
  /* squared distances from x to the leaf boxes minus the squared search radius: < 0 for leaves to scan */
  const size_t n_leaf = ls->n;
  double *d2 = ls->d2;
  const double *lo0 = ls->lo[0], *lo1 = ls->lo[1], *lo2 = ls->lo[2];
  const double *hi0 = ls->hi[0], *hi1 = ls->hi[1], *hi2 = ls->hi[2], *h2 = ls->h2;
  size_t l = 0;
#ifdef __SSE2__
  {
    const __m128d zero = _mm_setzero_pd(), vh2 = _mm_set1_pd(h2_i);
    const __m128d L0 = _mm_set1_pd(L[0]), L1 = _mm_set1_pd(L[1]), L2 = _mm_set1_pd(L[2]);
    const __m128d x0 = _mm_set1_pd(x[0]), x1 = _mm_set1_pd(x[1]), x2 = _mm_set1_pd(x[2]);
    for (; l + 2 <= n_leaf; l += 2) {
      const __m128d a0 = _mm_loadu_pd(lo0 + l), b0 = _mm_loadu_pd(hi0 + l);
      const __m128d a1 = _mm_loadu_pd(lo1 + l), b1 = _mm_loadu_pd(hi1 + l);
      const __m128d a2 = _mm_loadu_pd(lo2 + l), b2 = _mm_loadu_pd(hi2 + l);
      __m128d e0 = _mm_max_pd(_mm_max_pd(_mm_sub_pd(a0, x0), _mm_sub_pd(x0, b0)), zero);
      __m128d e1 = _mm_max_pd(_mm_max_pd(_mm_sub_pd(a1, x1), _mm_sub_pd(x1, b1)), zero);
      __m128d e2 = _mm_max_pd(_mm_max_pd(_mm_sub_pd(a2, x2), _mm_sub_pd(x2, b2)), zero);
      if (periodic) {
        e0 = _mm_min_pd(e0, _mm_sub_pd(_mm_sub_pd(L0, _mm_sub_pd(b0, a0)), e0));
        e1 = _mm_min_pd(e1, _mm_sub_pd(_mm_sub_pd(L1, _mm_sub_pd(b1, a1)), e1));
        e2 = _mm_min_pd(e2, _mm_sub_pd(_mm_sub_pd(L2, _mm_sub_pd(b2, a2)), e2));
      }
      const __m128d rn2 = sym ? _mm_max_pd(vh2, _mm_loadu_pd(h2 + l)) : vh2;
      const __m128d dd = _mm_add_pd(_mm_add_pd(_mm_mul_pd(e0, e0), _mm_mul_pd(e1, e1)), _mm_mul_pd(e2, e2));
      _mm_storeu_pd(d2 + l, _mm_sub_pd(dd, rn2));
    }
  }
#endif
  for (; l < n_leaf; ++l) {
    double e0 = dmax(dmax(lo0[l] - x[0], x[0] - hi0[l]), 0.0);
    double e1 = dmax(dmax(lo1[l] - x[1], x[1] - hi1[l]), 0.0);
    double e2 = dmax(dmax(lo2[l] - x[2], x[2] - hi2[l]), 0.0);
    if (periodic) {
      e0 = dmin(e0, L[0] - (hi0[l] - lo0[l]) - e0);
      e1 = dmin(e1, L[1] - (hi1[l] - lo1[l]) - e1);
      e2 = dmin(e2, L[2] - (hi2[l] - lo2[l]) - e2);
    }
    const double rn2 = sym ? dmax(h2_i, h2[l]) : h2_i;
    d2[l] = e0 * e0 + e1 * e1 + e2 * e2 - rn2;
  }
  const double(*X)[3] = (const double(*)[3])t->x;
  const double *H = t->h;
  size_t n = 0;
  for (l = 0; l < n_leaf; ++l) {
    if (d2[l] >= 0.0) continue;
    const int end = ls->first[l] + ls->count[l];
    for (int k = ls->first[l]; k < end; ++k) {
      double dx = X[k][0] - x[0], dy = X[k][1] - x[1], dz = X[k][2] - x[2];
      if (periodic) {
        dx = wrap(dx, L[0], half_L[0]);
        dy = wrap(dy, L[1], half_L[1]);
        dz = wrap(dz, L[2], half_L[2]);
      }
      const double r2 = dx * dx + dy * dy + dz * dz;
      const double lim2 = (sym && H) ? dmax(h2_i, H[k] * H[k]) : h2_i;
      pos[n] = k; /* stored unconditionally, kept only if inside (no branch) */
      dxo[n] = dx;
      dyo[n] = dy;
      dzo[n] = dz;
      r2o[n] = r2;
      n += (size_t)(r2 < lim2);
    }
  }
  return n;
}

size_t tree_ngb_filter(const struct tree *t, struct tree_leaf_set *ls, const double x[3], double h_i, int sym,
                       int *pos, double *dx, double *dy, double *dz, double *r2)
{
  if (t->box_size[0] > 0) return leaves_filter(t, ls, x, h_i, sym, 1, pos, dx, dy, dz, r2);
  return leaves_filter(t, ls, x, h_i, sym, 0, pos, dx, dy, dz, r2);
}
