/* report.h: the results of `point` as terminal text and as a Markdown
 * summary (report.md in a folder, written to a temporary folder and renamed
 * into place so that a failed run leaves no half report). */
#ifndef RS_REPORT_H
#define RS_REPORT_H

#include <stdio.h>

#include "accuracy.h"
#include "error.h"
#include "point.h"

struct report_point {
	const struct design *design;       /* planet field unused: see results */
	const struct point_result *res;    /* one per planet */
	int n;
	const char *name;                  /* mission name, may be NULL */
	const char *cmdline;               /* the command that made it */
	const struct rs_accuracy *accuracy; /* the drive's measured band, NULL: none shown */
};

/* The tables of a point analysis (mass budget, hover, full throttle,
 * battery and flight, trims): label, unit, printf format and one value per
 * planet (NAN: not available, printed "-"). Shared by the text, Markdown
 * and HTML outputs. */
#define REPORT_MAX_PLANETS 4
#define REPORT_MAX_TABLES 10
#define REPORT_MAX_ROWS 48
struct report_row {
	const char *label;
	const char *unit;
	const char *fmt;
	double v[REPORT_MAX_PLANETS];
	char note[64];                     /* the measured accuracy of the figure, "" when none */
};
struct report_table {
	const char *title;
	struct report_row rows[REPORT_MAX_ROWS];
	int n;
};
/* Fills tb[0..REPORT_MAX_TABLES-1] (zeroed by the caller); returns the count. */
int report_point_tables(const struct report_point *rp, struct report_table *tb);
/* One cell: the value with the row's format, or "-". */
/* v with fmt, "-" when not finite; a value that rounds to zero prints
 * without a sign ("0.000", never "-0.000"). Returns buf. */
const char *report_number(char *buf, size_t n, const char *fmt, double v);
void report_cell(char *buf, size_t n, const struct report_row *r, int i);

void report_point_text(FILE *f, const struct report_point *rp);
void report_point_markdown(FILE *f, const struct report_point *rp);
enum rs_status report_point_write(const char *dir, const struct report_point *rp,
				  struct rs_error *err);

/* Momentum-theory ratio of hover induced power between results a and b:
 * P ~ W^1.5 / sqrt(rho) for the same disc area. */
double report_momentum_power_ratio(const struct point_result *a, const struct point_result *b);

#endif
