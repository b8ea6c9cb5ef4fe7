/* Fine-structure line cooling of CI, CII, OI, OII, SiI, SiII from level
 * populations in statistical equilibrium (non-equilibrium metal cooling for
 * T < 1e4 K, Sillero et al. 2021 sec. 2.4.2; method of Glover & Jappsen 2007,
 * ApJ 666, 1, sec. 2.3 and Maio et al. 2007, MNRAS 379, 963).
 *
 * Atomic data: libchem/data/fine_structure/fine_structure.dat (levels, A-values,
 * de-excitation rate fits; sources in that file and its README.md), turned
 * into C tables at build time by make_fs_table.py.
 *
 * For coolant X with levels i (energy E_i, weight g_i) and colliders c
 * (H, H+, e-, H2 with ortho:para = 3:1):
 *   R_ul = A_ul + sum_c n_c q^c_ul(T),   R_lu = sum_c n_c q^c_ul (g_u/g_l) exp(-(E_u-E_l)/T)
 *   0 = sum_j x_j R_ji - x_i sum_j R_ij (i >= 1),   sum_i x_i = 1
 *   cooling per X = sum_{u>l} x_u A_ul k_B (E_u - E_l)           [erg s^-1]
 * solved per call: 2 and 3 levels (all coolants of fine_structure.dat) in
 * closed form (Markov chain tree theorem, chem_metal_fs.c), more levels (<= 5)
 * by Gaussian elimination with partial pivoting, where the derivatives over T
 * and the collider densities follow from the same factorisation,
 * M dx/dp = -(dM/dp) x; no allocation.
 * Optically thin; no CMB radiative excitation (the Compton term and the CMB
 * floor of libchem cover T ~ T_cmb).  Pure functions, thread safe. */
#ifndef CHEM_METAL_FS_H
#define CHEM_METAL_FS_H

#define CHEM_FS_MAX_LEVELS 5
#define CHEM_FS_N_COOLANTS 6

/** Fraction of H2 in ortho states used for the o/p-H2 rates (3:1, the
 *  high-temperature statistical ratio; as GA08's H2 cooling in ism16.thermal). */
#define CHEM_FS_ORTHO_H2_FRACTION 0.75

/* Coolants, order of fine_structure.dat. */
enum { CHEM_FS_CI = 0, CHEM_FS_CII, CHEM_FS_OI, CHEM_FS_OII, CHEM_FS_SII, CHEM_FS_SIII };

/* Physical colliders (densities passed in). */
enum { CHEM_FS_H = 0, CHEM_FS_HP = 1, CHEM_FS_E = 2, CHEM_FS_H2 = 3, CHEM_FS_N_COLLIDERS = 4 };

/* Colliders of the data file (o/p H2 separate). */
enum { CHEM_FS_COLL_H = 0, CHEM_FS_COLL_HP, CHEM_FS_COLL_E, CHEM_FS_COLL_OH2, CHEM_FS_COLL_PH2 };

/* Fit forms (T in K): see fine_structure.dat. */
enum { CHEM_FS_FORM_POW = 0, CHEM_FS_FORM_POLYPOW, CHEM_FS_FORM_EXPLOG, CHEM_FS_FORM_H2EXP };

typedef struct chem_fs_rate_row {
  double Tmin; /* the row applies for T > Tmin (first row of a fit: 0) */
  int form;
  double p[7];
} chem_fs_rate_row;

typedef struct chem_fs_transition {
  int collider, u, l; /* de-excitation u -> l by collider (CHEM_FS_COLL_*) */
  int row_begin, n_rows;
} chem_fs_transition;

typedef struct chem_fs_coolant_data {
  const char *name;    /* "CI" ... */
  const char *species; /* network species name ("C", "C+", ...) */
  int nlev;
  double E_K[CHEM_FS_MAX_LEVELS]; /* E_i / k_B [K] */
  double g[CHEM_FS_MAX_LEVELS];
  double A[CHEM_FS_MAX_LEVELS][CHEM_FS_MAX_LEVELS]; /* A[u][l] [s^-1] */
  int trans_begin, n_trans;
} chem_fs_coolant_data;

/* Generated tables (chem_fs_data.c). */
extern const chem_fs_rate_row chem_fs_rate_rows[];
extern const chem_fs_transition chem_fs_transitions[];
extern const chem_fs_coolant_data chem_fs_coolant_table[CHEM_FS_N_COOLANTS];

/* De-excitation coefficient q_ul(T) [cm^3 s^-1] of transition t (index into
   chem_fs_transitions) and dq/dT (optional). */
double chem_fs_transition_rate(int t, double T_K, double *dq_dT);

/* Cooling per coolant particle [erg s^-1] at T for collider densities
   n_coll[CHEM_FS_N_COLLIDERS] [cm^-3].  Optional outputs: dL/dT, dL/dn_c
   [CHEM_FS_N_COLLIDERS], level populations x[nlev] (fractions). */
double chem_fs_cooling(int coolant, double T_K, const double *n_coll, double *dL_dT, double *dL_dn,
                       double *x);
/* The same with lnT = log(T_K) given (one log for all coolants). */
double chem_fs_cooling_lnT(int coolant, double T_K, double lnT, const double *n_coll, double *dL_dT,
                           double *dL_dn, double *x);

/* Temperatures [K] where a piecewise fit changes branch (rates jump there by
   up to 15 %, as published), sorted, duplicates removed; returns the count
   (at most max written). */
int chem_fs_break_temperatures(double *T_K, int max);

#endif /* CHEM_METAL_FS_H */
