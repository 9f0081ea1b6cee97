/* validate_prop.h: the propeller models against measured UIUC data.
 *
 * For every propeller with UIUC files in <data_dir>/validation/uiuc/
 * (<id>_static.csv: rpm,CT,CP; <id>_advance.csv: rpm,J,CT,CP,eta) the model
 * is run at the measured rpm (and V = J n D) in the lab atmosphere
 * (validate_prop_lab_atmosphere) and compared point by point:
 *  - static: relative error e = model / measured - 1 for CT and CP; RMS over
 *    all points pooled; per propeller also the mean and the least-squares
 *    slope of the CT error against rpm/1000;
 *  - advance: points with J <= 0.6 and measured CT > 0.25 CT_static (the
 *    measured static CT interpolated at that rpm); the error (model -
 *    measured) divided by the static CT (CP) at that rpm; RMS pooled;
 *  - APC PER3 (computed, a weaker reference; <id>_apc_static.csv): the same
 *    static relative errors against APC's numbers, reported apart.
 * All *_rms and mean values are fractions (0.11 = 11 %); slopes are in
 * percent per 1000 rpm (the key names say pct).
 *
 * Ownership: validate_prop_compute() fills a summary whose rows the caller
 * releases with validate_prop_summary_free().
 */
#ifndef RS_VALIDATE_PROP_H
#define RS_VALIDATE_PROP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdio.h>

#include "error.h"
#include "planet.h"
#include "prop.h"

#define VALIDATE_PROP_J_MAX 0.6          /* advance points used: J <= this */
#define VALIDATE_PROP_CT_FRACTION 0.25   /* ... and CT > this * CT_static */

struct validate_prop_row {
	char id[64];
	char family[32];
	bool research;
	size_t n_static;                 /* UIUC static points */
	double ct_rms, cp_rms;           /* static, relative */
	double ct_mean, cp_mean;         /* mean signed relative error */
	double ct_slope_pct_per_krpm;    /* slope of the CT error, % per 1000 rpm */
	size_t n_advance;                /* advance points used */
	double advance_ct_rms, advance_cp_rms;
	size_t n_apc;                    /* APC PER3 static points (0 = none) */
	double apc_ct_rms, apc_cp_rms;   /* model vs APC PER3 static, relative */
	double apc_ct_mean, apc_cp_mean;
};

struct validate_prop_summary {
	char model[32];                  /* "bemt" or "momentum" */
	size_t n_props;                  /* with UIUC static data */
	size_t n_points;                 /* UIUC static points */
	double ct_rms, cp_rms;
	double commercial_ct_rms, commercial_cp_rms;
	double ct_slope_pct_per_krpm;    /* mean over propellers of the signed slope */
	double ct_slope_abs_pct_per_krpm;/* mean over propellers of |slope| */
	size_t n_advance;
	double advance_ct_rms, advance_cp_rms;
	size_t n_apc;
	double apc_ct_rms, apc_cp_rms;   /* pooled over APC PER3 static points */
	size_t nrows;
	struct validate_prop_row *rows;  /* one per propeller with any reference data */
	double us_per_eval;              /* mean wall time of one prop_eval, microseconds */
};

/* The atmosphere of the comparison: the Urbana laboratory of the UIUC tests,
 * a stated typical condition (the files give none): 220 m elevation (1976
 * standard pressure there, 98.7 kPa) and 22 C, so rho 1.165, mu 1.823e-5
 * (Sutherland), a 344.4. CT and CP are normalised by the measured density,
 * so only Re (rho/mu) and Mach depend on this choice. */
void validate_prop_lab_atmosphere(struct atmosphere *atm);

/* One measured UIUC table: <id>_static.csv (rpm,CT,CP; J = 0) or, with
 * advance, <id>_advance.csv (rpm,J,CT,CP), read strictly (csvdb.h
 * messages). The arrays are the caller's to free with
 * validate_prop_table_free(). */
struct validate_prop_table {
	size_t n;
	double *rpm, *J, *ct, *cp;
};
enum rs_status validate_prop_table_read(const char *path, bool advance, struct validate_prop_table *t,
				       struct rs_error *err);
void validate_prop_table_free(struct validate_prop_table *t);

/* Run model `kind` ("bemt", "momentum"; NULL = "bemt") with BEMT options
 * opts (NULL = defaults) over props; airfoils from <data_dir>/airfoils. */
enum rs_status validate_prop_compute(const struct prop *props, size_t n, const char *data_dir,
				     const char *kind, const struct prop_bemt_opts *opts,
				     struct validate_prop_summary *out, struct rs_error *err);
void validate_prop_summary_free(struct validate_prop_summary *s);

/* Print the per-propeller table and the overall numbers of `s`, with the
 * baseline's overall numbers (may be NULL); or, with json, one object
 * {"overall":{...},"baseline":{...},"props":[...]}. */
enum rs_status validate_prop_print(FILE *out, const struct validate_prop_summary *s,
				   const struct validate_prop_summary *baseline, bool json,
				   struct rs_error *err);

/* compute (bemt and momentum) and print: what `rotorsizer validate props` runs. */
enum rs_status validate_prop_run(const struct prop *props, size_t n, const char *data_dir,
				 bool json, FILE *out, struct rs_error *err);

#endif
