/**
 * @file sph.h
 * @brief Density-entropy SPH with grad-h terms (Springel & Hernquist 2002, MNRAS 333, 649), Wendland C4
 *        kernel with the Dehnen & Aly (2012) self-contribution correction, Cullen & Dehnen (2010)
 *        viscosity switch with the Balsara (1995) shear limiter, and Price (2008) artificial conduction.
 *
 * The functions work on one "SPH set": the gas a rank owns (indices [0, n_local)) followed by imported
 * copies of other ranks' gas (ghosts).  Only the listed active particles are updated; all others
 * (ghosts, inactive particles) are read with their predicted values.  Code units throughout.
 */
#ifndef H2GAL_SPH_H
#define H2GAL_SPH_H

#include <stddef.h>

#include "part.h"
#include "tree.h"

struct sph_opts {
  double gamma;
  double n_ngb;                /**< target (4 pi/3) H^3 rho / m */
  double h_min, h_max;         /**< limits on H [kpc] */
  double alpha_min, alpha_max; /**< Cullen & Dehnen range */
  double alpha_fixed;          /**< >= 0: constant alpha (no switch) */
  double beta;                 /**< v_sig = c_i + c_j - beta w_ij (Springel 2005 eq. 14: 3) */
  double alpha_cond;           /**< Price 2008 conduction coefficient, 0 = off */
  double decay_length;         /**< Cullen & Dehnen tau = H / (2 l v_sig), l */
  double u_min;                /**< floor on u [(km/s)^2] */
};

/** Counters of one SPH pass. */
struct sph_stats {
  long long interactions; /**< pair evaluations */
  int n_h_limited;        /**< particles whose H hit h_min/h_max */
  int max_iterations;     /**< most Newton iterations any particle needed */
};

/** Smoothing lengths (Newton iteration on (4 pi/3) H^3 rho_i = N_ngb m_i), densities, grad-h factors,
 *  velocity gradients (Cullen & Dehnen 2010 eq. 18 matrix estimator) and viscosity coefficients of the
 *  active particles.  dt_code[k] is the time step of active[k] (for the alpha decay); NULL on the first
 *  call of a run: alpha is set to its local value and the entropy is initialised from g.u.  The tree is built
 * over p[0..n), g[0..n). */
void sph_density(const struct tree *t, struct part *p, struct gas *g, const int *active, size_t n_active,
                 const double *dt_code, const struct sph_opts *o, struct sph_stats *st);

/** First smoothing lengths for gas without one (g[i].h <= 0, e.g. ICs without SmoothingLength): from the
 *  octree over p[0..n), g[0..n), each particle gets H^3 = 3 N_ngb m / (4 pi rho) with rho = M / l^3 of the
 *  smallest cell holding >= N_ngb particles, clamped to [h_min, h_max].  In uniform gas this is within 5 %
 *  of the converged H (tests/hydro/test_sph_guess.c); where a cell's mass sits away from the particle it errs
 *  either way (up to 2.4x small on the host benchmark's first step), which the density iteration corrects.
 *  Returns 0, or -1 on allocation failure. */
int sph_guess_h(const struct part *p, struct gas *g, size_t n, const struct sph_opts *o);

/** Accelerations, entropy rates (viscosity) and conduction rates of the active particles
 *  (Springel & Hernquist 2002 eq. 15 and Springel 2005 eqs. 13-14; Price 2008 eq. 34).
 *  Needs tree_update_h() after sph_density so that the symmetric search sees the new H. */
void sph_force(const struct tree *t, struct part *p, struct gas *g, const int *active, size_t n_active,
               const struct sph_opts *o, struct sph_stats *st);

/** Neighbour time-step limiter (Saitoh & Makino 2009; Durier & Dalla Vecchia 2012): for every active i and
 *  every j with |x_i - x_j| < max(H_i, H_j) (the force neighbours) whose bin p[j].time_bin exceeds
 *  allowed_i = p[i].time_bin + limiter_bins, sets req[j] = min(req[j], allowed_i).  p, g: the SPH set the
 *  tree t was built on, with the active particles' new bins; req[0..n) indexed as p. */
void sph_limiter_requests(const struct tree *t, const struct part *p, const struct gas *g, const int *active,
                          size_t n_active, int limiter_bins, int *req);

/** Pressure and sound speed from the predicted entropy and density. */
void sph_eos(struct gas *g, double gamma);

/** Specific internal energy u = A rho^(gamma-1) / (gamma-1) and its inverse. */
double sph_u_from_entropy(double A, double rho, double gamma);
double sph_entropy_from_u(double u, double rho, double gamma);

#endif /* H2GAL_SPH_H */
