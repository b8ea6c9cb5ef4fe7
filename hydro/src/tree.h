/**
 * @file tree.h
 * @brief Octree over particles: neighbour search for SPH and multipoles for gravity.
 *
 * The tree keeps its own index permutation (Morton order); it never reorders
 * the caller's arrays.  Positions are read from `struct part` at build time
 * and copied, so the tree stays valid until the caller rebuilds it (positions
 * drifted after the build are not seen: rebuild, or call tree_update_moments).
 * A tree is built by one thread and may be queried by many at once.
 */
#ifndef H2GAL_TREE_H
#define H2GAL_TREE_H

#include <stddef.h>
#include <stdint.h>

#include "part.h"

/** Spline softening radius per Plummer-equivalent softening: h = 2.8 eps (Springel 2005, sect. 2.1). */
#define TREE_SPLINE_PER_EPS 2.8
/** A node is opened when the target lies within +-0.6 l of its centre on every axis, i.e. inside the cube
 *  20 per cent larger than the node (Springel 2005, MNRAS 364, 1105, sect. 3.1). */
#define TREE_OPEN_CUBE_HALF 0.6
/** Largest target group of the gravity walk (targets in a group share one conservative tree walk). */
#ifndef TREE_GROUP_MAX
#define TREE_GROUP_MAX 64
#endif

struct tree_node {
  double center[3]; /**< geometric centre of the cubic cell [kpc] */
  double side;      /**< cell side length l [kpc] */
  double bmin[3];   /**< bounding box of the particles in the node [kpc] */
  double bmax[3];
  double com[3];  /**< centre of mass [kpc] */
  double mass;    /**< total mass [1e10 M_sun] */
  double quad[6]; /**< traceless quadrupole about com: xx, yy, zz, xy, xz, yz */
  double h_max;   /**< largest SPH H in the node (0 for a gravity tree without gas) */
  double eps_max; /**< largest softening in the node */
  int first;      /**< first position in the tree's index array */
  int count;      /**< number of particles */
  int child;      /**< index of the first child, -1 for a leaf; children are contiguous */
  int n_child;    /**< number of non-empty children */
  int next;       /**< node to visit after this one when it is not opened (-1: end) */
};

/** Compact copy of a node for the neighbour walks (same index as tree.nodes). */
struct tree_ngb_node {
  double bmin[3], bmax[3]; /**< bounding box of the particles [kpc] */
  double h_max;            /**< largest H in the node */
  int first, count, child, next;
};

/** Compact copy of a node for the gravity walk (same index as tree.nodes); the fields of the opening
 *  test come first (two cache lines), the quadrupole after them. */
struct tree_grav_node {
  double com[3];
  double mass;
  double ml2;       /**< M l^2 (relative criterion, Springel 2005 eq. 18) */
  double l2;        /**< l^2 (Barnes-Hut criterion) */
  double hs_max;    /**< 2.8 eps_max: spline softening radius of the softest member */
  double half_open; /**< 0.6 l: open when the target is inside this half-width (Springel 2005 sect. 3.1) */
  double center[3]; /**< centre of the opening cube */
  int next, child;
  double quad[6]; /**< traceless quadrupole sum m (3 x x - r^2 1) about com */
  int first, count;
  int added_elsewhere; /**< 1: a cell shared with other ranks' trees whose accepted multipole another rank
                            adds (domain_build_gravity_tree); 0 otherwise */
  int pad_;
};

struct tree {
  struct tree_node *nodes;
  int n_nodes, cap_nodes;
  int *index;     /**< permutation: position k in Morton order -> particle index */
  double (*x)[3]; /**< copies of positions in Morton order (x[k] = part[index[k]].x) */
  double *mass;   /**< masses in Morton order */
  double *h;      /**< SPH H in Morton order (NULL without gas) */
  double *eps;    /**< softenings in Morton order */
  size_t n;
  double box_size[3];          /**< periodic box sides for neighbour search (all 0: open boundaries) */
  struct tree_ngb_node *ngb;   /**< walk copies of the nodes for neighbour search */
  struct tree_grav_node *grav; /**< walk copies of the nodes for gravity */
  int *rank;                   /**< inverse of index: rank[i] = Morton position of particle i */
  int *groups; /**< gravity target groups: nodes with count <= TREE_GROUP_MAX whose parent has more */
  int n_groups;
  size_t cap_n;  /**< capacity of the per-particle arrays (kept by tree_rebuild) */
  int cap_walk;  /**< capacity of ngb[] and grav[] */
  void *scratch; /**< build scratch (keys, sort buffers), kept by tree_rebuild */
  /** Key cube [key_lo, key_lo + key_side)^3 for open boundaries when key_side > 0 (set by the caller, e.g.
   *  the cube around all ranks' particles, so that the ranks' trees share the nodes of one global octree);
   *  else the bounding cube of the points. */
  double key_lo[3], key_side;
  size_t scratch_bytes;
};

/** Build over p[0..n-1]; gas may be NULL (gravity tree) or gas[0..n-1] (SPH tree, for h_max).
 *  box_size: NULL or box_size[0] = 0 for open boundaries, else the 3 sides of the periodic box [0, L_k).
 *  leaf_size: maximum particles in a leaf (8 is a good value).  Returns 0, or -1 on allocation failure. */
int tree_build(struct tree *t, const struct part *p, const struct gas *gas, size_t n, const double *box_size,
               int leaf_size);
void tree_free(struct tree *t);

/** Morton interleaving: spreads the low 21 bits of v so that bit b goes to bit 3b (also used by the
 *  domain decomposition, so that both order particles along the same curve). */
uint64_t tree_morton_spread3(uint64_t v);

/** LSD radix sort of (key, idx) by key, 8 bits per pass (passes in which every key has the same digit are
 *  skipped); stable, so equal keys keep their input order.  tmp_key/tmp_idx: scratch of length n. */
void tree_radix_sort(uint64_t *key, int *idx, uint64_t *tmp_key, int *tmp_idx, size_t n);

/** As tree_build, but t must hold a tree (or be zero-initialised): its buffers are reused, so repeated
 *  builds (every step) avoid fresh allocations and page faults. */
int tree_rebuild(struct tree *t, const struct part *p, const struct gas *gas, size_t n,
                 const double *box_size, int leaf_size);

/** Refresh the positions from p (same particles as at the build, e.g. after a drift) and recompute
 *  bounding boxes and moments; the topology is kept, the opening cube becomes each node's bounding cube. */
void tree_update_moments(struct tree *t, const struct part *p);

/** Refresh h (and h_max in all nodes) from gas[] after smoothing lengths changed; positions unchanged. */
void tree_update_h(struct tree *t, const struct gas *gas);

/** All particles j with |x_j - x| < r (nearest periodic image if box_size > 0).
 *  Writes up to cap indices (into the caller's particle array) to idx and, if dx is not NULL, the
 *  separation x_j - x (periodic image) to dx.  Returns the total count (may exceed cap: then
 *  call again with a larger buffer). */
size_t tree_ngb_ball(const struct tree *t, const double x[3], double r, int *idx, double (*dx)[3],
                     size_t cap);

/** All particles j with |x_j - x| < max(h_i, H_j) (symmetric search for SPH forces). */
size_t tree_ngb_sym(const struct tree *t, const double x[3], double h_i, int *idx, double (*dx)[3],
                    size_t cap);

/** Leaves found by a group search (tree_ngb_group_leaves), as arrays; zero-initialise, reuse, then
 *  tree_leaf_set_free. */
struct tree_leaf_set {
  size_t n, cap;         /**< number of leaves, capacity */
  size_t n_part;         /**< particles in the leaves */
  double *lo[3], *hi[3]; /**< bounding boxes of the leaves' particles [kpc] */
  double *h2;            /**< (largest H in the leaf)^2 for a symmetric search, else 0 */
  double *d2;            /**< scratch of tree_ngb_filter */
  int *first, *count;    /**< the leaves' particles: tree positions first .. first + count - 1 */
};

/** Group search, step 1: the leaves whose particles may lie within r of some point of the box [lo, hi]
 *  (the positions of a group of targets, inside [0, box_size) if periodic), i.e. leaves whose bounding box
 *  comes closer than r to it (sym: closer than max(r, leaf h_max), for the symmetric search of targets with
 *  H <= r).  Nodes with skip_key[node] <= key_min are left out with their subtrees (skip_key may be NULL).
 *  Fills ls in tree (Morton) order.  Returns 0, or -1 when out of memory. */
int tree_ngb_group_leaves(const struct tree *t, const double lo[3], const double hi[3], double r, int sym,
                          const int *skip_key, int key_min, struct tree_leaf_set *ls);

/** Group search, step 2, for one target at x with radius h_i: the particles of the leaves ls with
 *  |x_k - x| < h_i (sym: < max(h_i, H_k)), in tree order, as tree positions k (t->index[k] is the particle)
 *  with separations x_k - x (nearest periodic image) and squared distances.  This is the set and order
 *  tree_ngb_ball / tree_ngb_sym return.  The arrays need room for ls->n_part entries (ls->d2 is used as
 *  scratch).  Returns the count. */
size_t tree_ngb_filter(const struct tree *t, struct tree_leaf_set *ls, const double x[3], double h_i, int sym,
                       int *pos, double *dx, double *dy, double *dz, double *r2);

void tree_leaf_set_free(struct tree_leaf_set *ls);

#endif /* H2GAL_TREE_H */
