/**
 * @file gravity.h
 * @brief Tree gravity: monopole + quadrupole, GADGET relative opening criterion,
 *        GADGET spline softening (Springel 2005, MNRAS 364, 1105, eq. 4 and section 3.1).
 */
#ifndef H2GAL_GRAVITY_H
#define H2GAL_GRAVITY_H

#include <stddef.h>

#include "part.h"
#include "tree.h"

struct gravity_opts {
  double G;           /**< gravitational constant (code units: G_CODE) */
  double alpha;       /**< relative opening criterion: open if G M l^2 / r^4 > alpha |a_old| */
  double theta_first; /**< Barnes-Hut angle used when a_old is unknown (first step), e.g. 0.5 */
};

/** Accelerations and potentials of the particles listed in active[0..n_active-1] (indices into p),
 *  from the tree (built over p).  Writes p[i].a_grav, p[i].pot, p[i].work (interactions).
 *  Thread-safe over disjoint active lists; uses OpenMP if available. */
void gravity_tree_forces(const struct tree *t, struct part *p, const int *active, size_t n_active,
                         const struct gravity_opts *o);

/** Direct summation (reference for tests): all pairs, same softening kernel. */
void gravity_direct_forces(struct part *p, size_t n, const int *active, size_t n_active, double G);

/** One target particle sent to another rank for the walk of that rank's tree (gravity_partial_forces). */
struct gravity_target {
  double x[3];
  double a_old; /**< |a| of the last step (relative opening criterion) */
  double eps;
  int group; /**< target group (consecutive records of one group share it) */
  int unused;
};

/** Force of a remote tree on one target (G included). */
struct gravity_partial {
  double a[3], pot, n_int;
};

/** The active particles as target records grouped as gravity_tree_forces groups them: writes n_active
 *  records to out and their particle indices to order.  Returns the number of groups or -1. */
long gravity_targets(const struct tree *t, const struct part *p, const int *active, size_t n_active,
                     struct gravity_target *out, int *order);

/** Forces of tree t on n target records (another rank's, from gravity_targets) with the same opening
 *  criterion as the owner's own walk: writes out[0..n).  Uses OpenMP if available. */
void gravity_partial_forces(const struct tree *t, const struct gravity_target *tg, size_t n,
                            const struct gravity_opts *o, struct gravity_partial *out);

/** Softened potential and force kernels (GADGET-2 spline, h_s = 2.8 eps): for separation r and softening
 *  eps returns g(r) with a = -G m g(r) r_vec and phi(r) = -G m * value written to *phi_fac. */
double gravity_softened_kernel(double r, double eps, double *phi_fac);

#endif /* H2GAL_GRAVITY_H */
