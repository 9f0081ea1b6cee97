/* buildreport.h: the build report of one design (or of the best builds of
 * a sweep or a selection): the document a builder hands to someone.
 *
 * A report folder holds index.html (polyglot XHTML: inline style, no
 * script, no network resource; the plots are files beside it, so the folder
 * is the whole report), report.md (the same content in
 * Markdown), card.json (the summary card's numbers at full precision),
 * plots/NAME.svg (PLplot, plot.h) and data/NAME.csv (the data behind each
 * plot, plus the full time series of every rotor-out simulation).
 *
 * Contents, per planet the design was evaluated on: a summary card (the
 * numbers `rotorsizer point`, `trim` and `sim` print for the same design),
 * the bill of materials, the mass budget, thrust/current/efficiency against
 * throttle, the propeller's CT and CP against rpm with the UIUC measurements
 * where they exist, flight time against payload, the level-flight envelope
 * (tilt and power against speed, from trims), every single rotor failure
 * simulated with the full dynamics (altitude, attitude, rotor speeds), an
 * Earth vs Titan comparison when both were evaluated, the warnings, the
 * models with their measured accuracy (computed afresh from the shipped
 * measurements) and the command that reproduces the report.
 *
 * Nothing a case cannot do stops the report: a design that cannot hover, a
 * trim without a solution or a crashed simulation is reported as such, with
 * the reason, and the plots that need it say why they are not drawn.
 *
 * Ownership: buildreport_collect() returns a handle holding everything
 * computed (buildreport_free()). buildreport_write() writes one or several
 * collected reports into a temporary folder next to dir and moves it into
 * place (outdir.h: only an earlier report is replaced, and only once the
 * new one is complete); a failed run leaves no half report. Not
 * thread-safe (PLplot).
 */
#ifndef RS_BUILDREPORT_H
#define RS_BUILDREPORT_H

#include <stdbool.h>

#include "db.h"
#include "design.h"
#include "error.h"
#include "planet.h"

#define BUILDREPORT_MAX_PLANETS 4

struct buildreport_opts {
	const char *title;      /* NULL: from the components */
	const char *cmdline;    /* the command that reproduces the report (may be NULL) */
	const char *note;       /* a line under the title (the rank in a sweep), may be NULL */
};

struct buildreport;

/* Analyse design d on each of the np planets (the same vehicle: ESCs rated
 * for the largest full-throttle current of any). Errors are bad input
 * (unknown parts, impossible geometry) and out of memory only. */
enum rs_status buildreport_collect(const struct design *d, const struct planet *const *planets, int np,
				   const struct rs_db *db, const struct buildreport_opts *o,
				   struct buildreport **out, struct rs_error *err);
void buildreport_free(struct buildreport *r);

/* n == 1: the report of r[0] in dir. n > 1: dir/index.html and report.md
 * rank the builds (with links), each build's report in dir/build-K/. */
enum rs_status buildreport_write(const struct buildreport *const *r, int n, const char *dir,
				 const char *cmdline, struct rs_error *err);

#endif
