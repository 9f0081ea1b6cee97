/* airfoil.h: section polars, interpolated in angle of attack and Reynolds
 * number, with post-stall extrapolation to +-180 deg and a compressibility
 * correction (see airfoil.c for the rules and their sources).
 *
 * Ownership: airfoil_load() returns a handle the caller frees with airfoil_free().
 * Lookups are pure and thread-safe.
 */
#ifndef RS_AIRFOIL_H
#define RS_AIRFOIL_H

#include <stdbool.h>
#include <stddef.h>

#include "error.h"

struct airfoil;

/* Viterna-Corrigan maximum drag coefficient at 90 deg used by airfoil_load():
 * the two-dimensional flat plate, cd = 1.98 (Hoerner, Fluid-Dynamic Drag,
 * 1965, ch. 3), because the blade-element model is strip theory whose 3-D
 * tip effect is the Prandtl factor; see doc/prop-model.md. */
#define AIRFOIL_CD_MAX_DEFAULT 2.0

/* Rule for chord Reynolds numbers below the lowest tabulated polar. */
enum airfoil_low_re {
	AIRFOIL_LOW_RE_CLAMP = 0,   /* use the lowest polar as is (qprop.c's rule) */
	AIRFOIL_LOW_RE_CD_SQRT = 1  /* lowest polar, cd scaled by (Re_min/Re)^0.5 (laminar friction) */
};

/* Where the Viterna-Corrigan extrapolation starts on the positive side. */
enum airfoil_viterna_start {
	AIRFOIL_VITERNA_LAST = 0,   /* the last tabulated point (XFOIL's post-stall points kept) */
	AIRFOIL_VITERNA_STALL = 1   /* the stall point, cl_max (Viterna & Corrigan's definition);
				     * XFOIL points beyond cl_max are not used */
};

struct airfoil_opts {
	double cd_max;              /* flat-plate drag at 90 deg for the extrapolation */
	enum airfoil_low_re low_re;
	enum airfoil_viterna_start viterna_start;
};

/* Load every polar of airfoil `id` listed in dir/index.csv (files dir/<file>). */
struct airfoil *airfoil_load(const char *dir, const char *id, struct rs_error *err);
/* The same with explicit options (NULL = defaults). */
struct airfoil *airfoil_load_opts(const char *dir, const char *id,
				  const struct airfoil_opts *opts, struct rs_error *err);
/* An airfoil of one polar at chord Reynolds number re (1e3..1e8), from the
 * CSV text of a polar file in memory (alpha_deg,cl,cd: the checks and the
 * extrapolation of airfoil_load); path names it in messages. opts NULL =
 * defaults. */
struct airfoil *airfoil_parse_polar(const char *id, const char *path, const char *text, size_t len,
				    double re, const struct airfoil_opts *opts, struct rs_error *err);
void airfoil_opts_default(struct airfoil_opts *opts);
void airfoil_free(struct airfoil *af);
const char *airfoil_id(const struct airfoil *af);

struct airfoil_coeffs {
	double cl, cd;
	bool stalled;   /* beyond the tabulated (attached-flow) range */
	double cl_lin;  /* linear (thin-airfoil) lift at this alpha: cl_alpha (alpha - alpha0),
			 * with the compressibility factor applied; for stall-delay models */
	double cd0;     /* minimum drag coefficient of the polar at this Re */
	double alpha0;  /* zero-lift angle (rad) of the polar at this Re */
	double alpha_clmax; /* angle (rad) of the largest tabulated cl at positive alpha */
};

/* Coefficients at alpha (rad, any value), chord Reynolds number re and Mach. */
void airfoil_eval(const struct airfoil *af, double alpha_rad, double re, double mach,
		  struct airfoil_coeffs *out);
/* The same with log_re = log(re) given (the same bits: for evaluating several
 * sections at one Reynolds number); NAN computes it. */
void airfoil_eval_log(const struct airfoil *af, double alpha_rad, double re, double log_re,
		      double mach, struct airfoil_coeffs *out);

/* Attached range (rad) of the polar nearest in Re: [*lo, *hi]. */
void airfoil_range(const struct airfoil *af, double re, double *lo_rad, double *hi_rad);

/* Prandtl-Glauert lift factor 1/sqrt(1 - M^2), Mach clamped to [0, AIRFOIL_MACH_CAP]. */
#define AIRFOIL_MACH_CAP 0.8
double airfoil_pg_factor(double mach);

#endif
