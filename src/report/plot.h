/* plot.h: line and bar charts as SVG files (PLplot's svg driver), styled
 * for a white page, and the data behind each chart as CSV.
 *
 * A chart is one or more panels stacked vertically that share the x axis
 * (a rotor-out trace: altitude, attitude, rotor speeds), each panel holding
 * up to PLOT_MAX_SERIES series drawn as lines or as markers (measured data),
 * with a legend when any series has a label. Axis ranges are automatic
 * (the data's range, padded, with 0 included when the data come close to
 * it) unless given. Non-finite points are skipped (a gap in a line).
 *
 * The CSV of a chart is in long form, one row per point, with a header:
 *   panel,series,<xlabel>,value
 * e.g. "panel,series,throttle (%),value" then "thrust (N),per rotor,50,5.45":
 * panel is the panel's ylabel (the quantity and unit of value), series the
 * series label (empty when none); fields holding a comma or a quote are
 * quoted as RFC 4180 says; numbers with %.9g. Non-finite points are left out.
 *
 * Input is checked before PLplot is called (PLplot exits the process on a
 * fatal error): RS_EINVAL with a message and nothing written for npanels
 * outside 1..PLOT_MAX_PANELS, nseries outside 0..PLOT_MAX_SERIES, x or y
 * NULL with n > 0, a colour or style out of range, a missing xlabel or
 * ylabel, a text longer than 200 bytes, not UTF-8 or with a control
 * character, a given range infinite or empty, a size outside 200..8000 px
 * wide and 150 px per panel..8000 px high; RS_EIO when an output cannot be
 * created (a missing folder). Texts are plain: '#' is drawn as '#'.
 *
 * PLplot keeps global state: these functions are not thread-safe; they
 * create and end their own PLplot stream on every call.
 *
 * Ownership: every struct here is a caller-owned plain value that the
 * functions only read; the files are written through outfile.h (whole or
 * not at all; with both, the CSV is renamed into place just before the SVG).
 */
#ifndef RS_PLOT_H
#define RS_PLOT_H

#include <stdbool.h>
#include <stddef.h>

#include "error.h"

#define PLOT_MAX_SERIES 16
#define PLOT_MAX_PANELS 4

enum plot_style {
	PLOT_LINE = 0,     /* solid line */
	PLOT_DASHED = 1,   /* dashed line */
	PLOT_MARKERS = 2   /* markers only (measured points) */
};

struct plot_series {
	const char *label;     /* legend text; NULL or "" for none */
	const double *x, *y;
	size_t n;
	enum plot_style style;
	int color;             /* index into the palette, 0..PLOT_MAX_SERIES-1 (colour-blind-safe
				  Okabe-Ito colours, then greys) */
};

struct plot_panel {
	const char *title;     /* may be NULL */
	const char *ylabel;    /* with the unit, e.g. "thrust (N)" */
	double ymin, ymax;     /* NAN: automatic */
	struct plot_series series[PLOT_MAX_SERIES];
	int nseries;
};

struct plot_chart {
	const char *title;     /* chart title, may be NULL */
	const char *xlabel;    /* with the unit */
	double xmin, xmax;     /* NAN: automatic */
	int width_px, height_px; /* either <= 0: 640 x (360 per panel) */
	struct plot_panel panel[PLOT_MAX_PANELS];
	int npanels;
};

/* Replace, in place, every byte of s that is not part of valid UTF-8 and
 * every control character by '?': text from data files made safe for a
 * chart (and for XML). */
void plot_text_clean(char *s);

/* Set every field to its default: no title, automatic ranges, no panels. */
void plot_chart_init(struct plot_chart *c);

/* Write the chart to svg_path and its data to csv_path (either may be NULL). */
enum rs_status plot_chart_write(const struct plot_chart *c, const char *svg_path, const char *csv_path,
				struct rs_error *err);

/* A horizontal bar chart (a mass budget): n bars with labels and values,
 * longest first as given; the value printed at the end of each bar with
 * value_fmt (e.g. "%.3f kg"; NULL: "%.3g"), which must hold exactly one
 * %f, %e or %g conversion. Values must be finite, n at most 200 (0: an
 * empty chart); the page is 640 x (120 + 30 n) px. CSV: label,<xlabel>. */
enum rs_status plot_bars_write(const char *title, const char *xlabel, const char *const *labels,
			       const double *values, size_t n, const char *value_fmt,
			       const char *svg_path, const char *csv_path, struct rs_error *err);

#endif
