/**
 * @file domain.h
 * @brief MPI domain decomposition along a Morton space-filling curve, balanced by measured work, and the
 *        exchanges between ranks: SPH ghosts, gravity targets and partial forces, limiter wake-ups.
 *
 * With one rank every function reduces to local copies, so the serial and parallel code paths are the same.
 */
#ifndef H2GAL_DOMAIN_H
#define H2GAL_DOMAIN_H

#include "sim.h"

/** Redistributes particles (with their gas data) so that each rank holds a contiguous segment of the
 *  Morton curve with equal work (sum of p.work + 1).  Keeps gas first.  Collective.  Unless force is set,
 *  does nothing while the work imbalance max/mean - 1 is below Domain:rebalance_fraction. */
int domain_decompose(struct sim *s, int force, char *err, size_t errlen);

/** Finds the local particles whose Morton key (in the last decomposition's cube) has left this rank's
 *  segment and the ranks that own them now; returns their number (local, not collective).  Particles that
 *  drifted into another domain would make every tree cell along the boundary a node of two trees. */
size_t domain_find_migrants(struct sim *s);

/** Sends the particles found by domain_find_migrants to their owners (call it on every rank when any rank
 *  found some), so that the ranks' particle sets stay disjoint key segments between decompositions.
 *  Reorders the local particles (gas stays first).  Collective. */
int domain_migrate(struct sim *s, char *err, size_t errlen);

/** Builds the SPH set s->sp/s->sg: the local gas followed by copies of the remote gas the active gas
 *  act[0..n_act) of every rank may need: gas j within margin * max(H_i, H_j) of an active i (tested against
 *  boxes of up to 16 active particles in Morton order, with their largest H).  Collective. */
int domain_ghosts_exchange(struct sim *s, double margin, const int *act, size_t n_act, char *err,
                           size_t errlen);

/** After the density pass: re-sends the ghosts whose owners are active with their new gas data. */
int domain_ghosts_refresh(struct sim *s, char *err, size_t errlen);

/** After the kick: sends the new time bins of the ghosts whose owners were active (for the limiter). */
int domain_ghosts_update_bins(struct sim *s, char *err, size_t errlen);

/** Largest H among the local active gas over margin x its H at the last exchange: > 1 means the ghost
 *  set may be incomplete and the exchange must be redone with a larger margin.  Collective (max). */
double domain_ghost_coverage(const struct sim *s, const int *active_gas, size_t n_active_gas);

/** Builds s->grav_tree over p[0..n) (this rank's particles) in the key cube of the last decomposition
 *  (doubled until it holds all ranks' particles, on 1 rank too), and gives the cells that
 *  straddle domain boundaries the multipoles summed over all ranks' parts.  Collective. */
int domain_build_gravity_tree(struct sim *s, const struct part *p, size_t n, char *err, size_t errlen);

/** Gravity on the particles p[act[k]] (this rank's; s->grav_tree built over p): the own tree's walk plus
 *  the walks of the other ranks' trees, to which the targets are sent (gravity_targets) and whose partial
 *  forces come back and are added.  Writes a_grav, pot and work (interactions); collective. */
int domain_gravity_forces(struct sim *s, struct part *p, const int *act, size_t n_act, char *err,
                          size_t errlen);

/** Delivers the wake-up requests in s->wake to the owning ranks and applies them there
 *  (calls the callback on the owner for each (local index, bin)). */
int domain_deliver_wakeups(struct sim *s, void (*apply)(struct sim *, int index, int bin), char *err,
                           size_t errlen);

#endif /* H2GAL_DOMAIN_H */
