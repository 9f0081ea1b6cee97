/* standprop.h: the propeller model alone against the maker test stands.
 *
 * For every row of the shipped stand tables (stand.h) whose propeller is in
 * the database, the BEMT model of that propeller is run at the measured rpm
 * in the table's test atmosphere (stand_atmosphere) at zero inflow and
 * compared with the measured thrust and shaft torque: e = model/measured - 1.
 * Thrust: every row with measured thrust > 0. Torque: rows with measured
 * torque >= STAND_TORQUE_MIN_NM (KDE prints torque to 0.01 N m). RMS and
 * mean are pooled over rows, overall and per propeller. This isolates the
 * propeller from the motor and ESC models.
 *
 * Power at thrust (standprop_validate_power): on the rows with both
 * figures, the rpm at which the model gives the measured thrust (same
 * atmosphere), and the model's shaft power there against measured torque x
 * measured omega, e = model/measured - 1: the power a builder is told a
 * thrust costs (hover power, flight time).
 *
 * The rows are evaluated in parallel (OpenMP), each into its own slot, and
 * summed in row order: the figures do not depend on the thread count.
 *
 * Ownership: standprop_validate() fills a summary whose per-propeller array
 * the caller releases with standprop_summary_free().
 */
#ifndef RS_STANDPROP_H
#define RS_STANDPROP_H

#include <stddef.h>

#include "error.h"
#include "planet.h"
#include "prop.h"
#include "stand.h"

struct standprop_stats {
	size_t n_thrust, n_torque;         /* rows in each figure */
	double thrust_rms, thrust_mean;    /* relative, 0.05 = 5 % */
	double torque_rms, torque_mean;
	size_t n_power;                    /* power at thrust (0 unless asked for) */
	double power_rms, power_mean;
};

struct standprop_prop {
	const struct prop *prop;           /* the matched propeller (database row) */
	struct standprop_stats s;
};

struct standprop_summary {
	size_t n_rows;                     /* stand rows seen */
	size_t n_unmatched;                /* rows whose propeller is not in the database */
	struct standprop_stats all;        /* pooled over every matched row */
	size_t nprops;
	struct standprop_prop *props;      /* one per distinct propeller, in first-seen order */
};

/* Which rows take part: all (NULL filter), or only those whose propeller
 * the filter accepts (e.g. leave one propeller out of a fit). */
typedef int standprop_filter(const struct prop *p, void *ctx);

/* Run the model over the rows of s. earth: the planet for the test
 * atmosphere; airfoil_dir: the polars; opts: BEMT options (NULL = defaults;
 * opts->family, if set, replaces the planform of every generated blade). */
enum rs_status standprop_validate(const struct stand *s, const struct planet *earth,
				  const char *airfoil_dir, const struct prop_bemt_opts *opts,
				  standprop_filter *filter, void *ctx,
				  struct standprop_summary *out, struct rs_error *err);
void standprop_summary_free(struct standprop_summary *s);

/* standprop_validate() plus the power at the measured thrust (n_power,
 * power_rms, power_mean; the rows with measured thrust > 0 and torque >=
 * STAND_TORQUE_MIN_NM). About four times the model runs. RS_ESOLVE when the
 * model cannot reach a row's thrust. */
enum rs_status standprop_validate_power(const struct stand *s, const struct planet *earth,
					const char *airfoil_dir,
					const struct prop_bemt_opts *opts,
					standprop_filter *filter, void *ctx,
					struct standprop_summary *out, struct rs_error *err);

/* The fit of a family's constants on the stand rows (doc/prop-model.md):
 * the chord scale over the family's planform and the section drag scale
 * (pitch as published), least squares of the thrust and torque relative
 * errors pooled over the rows of the family's propellers (torque rows as
 * above), Gauss-Newton on the row residuals from the family's table record
 * within chord [0.5, 2] x cd [0.5, 4] (standprop.c says why not BOBYQA;
 * within 3.3e-5 of BOBYQA to 1e-6). Rows of `skip` (NULL: none) are left
 * out. *out is the family record with the fitted chord_scale and cd_scale;
 * *evals (may be NULL) the passes over the rows (3 from the shipped kdecf
 * record, 6-9 with a propeller left out). The sections are loaded once per
 * call. RS_ENOTFOUND when the family is
 * not in the table or has no rows. */
enum rs_status standprop_family_fit(const struct stand *s, const struct planet *earth,
				    const char *airfoil_dir, const char *family,
				    const struct prop *skip, struct prop_family *out, int *evals,
				    struct rs_error *err);

/* The family of p refitted with p's own rows left out (for leave-one-out
 * checks). RS_ENOTFOUND when p has a geometry file or its family is not the
 * one fitted on the stands (STAND_PROP_FAMILY). */
enum rs_status standprop_family_loo(const struct stand *s, const struct planet *earth,
				    const char *airfoil_dir, const struct prop *p,
				    struct prop_family *out, struct rs_error *err);

#endif
