/* plot.c: line and bar charts through PLplot's svg driver, their data as CSV.
 *
 * PLplot renders into memory (plsfile() on an open_memstream(); the svg
 * driver closes it at plend1()), and the bytes are then written through
 * outfile.h, so PLplot never touches the file system and a failure leaves
 * no file behind. Every input is checked before PLplot is called: PLplot
 * reports fatal errors through plexit(), which calls exit() even when a
 * plsexit() handler is installed (the handler only chooses the exit status,
 * PLplot 5.15 src/plctrl.c), and an unknown device makes plinit() prompt on
 * stdin; non-fatal errors (plabort) are collected per stream with plsError().
 */
#include "plot.h"

#include <errno.h>
#include <limits.h>
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "outfile.h"
#include "utf8.h"

#define PLOT_TEXT_MAX 200        /* bytes in a label or title */
#define PLOT_MIN_W_PX 200
#define PLOT_MIN_H_PX 150        /* per panel */
#define PLOT_MAX_PX 8000
#define PLOT_DEFAULT_W_PX 640
#define PLOT_DEFAULT_H_PX 360    /* per panel */
#define PLOT_MAX_BARS 200
#define PLOT_MM_PER_PX (25.4 / 72.0) /* the svg driver's page: 1 px is 1 pt */
/* Character height: PLplot's default grows with the page; this one gives
 * 14 px text on every page (the svg driver writes a font size of 4/3 of the
 * character height, measured with PLplot 5.15). */
#define PLOT_CHAR_MM 3.7
#define PLOT_EM_PER_CHAR 1.335

/* cmap0: 0 background, 1 axes and text, 2 grid, 3 notes, then the palette */
enum { COL_BG = 0, COL_FG = 1, COL_GRID = 2, COL_NOTE = 3, COL_SERIES = 4 };

/* Okabe & Ito (2008), "Color Universal Design", without the yellow
 * (#F0E442, too light on white), then black and greys, then darker
 * variants of the first four. */
static const unsigned char palette[PLOT_MAX_SERIES][3] = {
	{0x00, 0x72, 0xB2}, /* blue */
	{0xD5, 0x5E, 0x00}, /* vermillion */
	{0x00, 0x9E, 0x73}, /* bluish green */
	{0xCC, 0x79, 0xA7}, /* reddish purple */
	{0xE6, 0x9F, 0x00}, /* orange */
	{0x56, 0xB4, 0xE9}, /* sky blue */
	{0x00, 0x00, 0x00}, /* black */
	{0x44, 0x44, 0x44},
	{0x66, 0x66, 0x66},
	{0x88, 0x88, 0x88},
	{0x99, 0x99, 0x99},
	{0xAA, 0xAA, 0xAA},
	{0x00, 0x4C, 0x77}, /* the first four again, darker (rotor 13-16 of an */
	{0x8C, 0x3D, 0x00}, /* octocopter-class trace) */
	{0x00, 0x66, 0x4A},
	{0x8A, 0x4F, 0x70},
};

/* Markers for PLOT_MARKERS, one shape per series slot so that series stay
 * apart in grey print: filled circle, square, triangle, diamond. */
static const char *const marker_glyph[4] = {"●", "■", "▲", "◆"};

/* ---- text ---------------------------------------------------------------- */

void plot_text_clean(char *s)
{
	for (unsigned char *p = (unsigned char *)s; *p;) {
		size_t k = utf8_char_len(p);
		if (!k || *p < 0x20 || *p == 0x7F) {
			*p++ = '?';
			continue;
		}
		p += k;
	}
}

/* A label PLplot can draw and XML can hold: short, valid UTF-8, no control
 * characters (the svg driver writes them as &#x1; which XML 1.0 forbids). */
static enum rs_status check_text(const char *s, const char *what, struct rs_error *err)
{
	if (!s)
		return RS_OK;
	size_t len = strlen(s);
	if (len > PLOT_TEXT_MAX)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: %s is longer than %d bytes",
				    what, PLOT_TEXT_MAX);
	for (const unsigned char *p = (const unsigned char *)s; *p;) {
		size_t k = utf8_char_len(p);
		if (!k)
			return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: %s \"%s\" is not valid UTF-8",
					    what, s);
		if (*p < 0x20 || *p == 0x7F)
			return rs_error_set(err, RS_EINVAL, NULL, 0, 0,
					    "plot: %s contains a control character", what);
		p += k;
	}
	return RS_OK;
}

/* Plain text to PLplot text: '#' is PLplot's escape character, "##" a '#'.
 * out holds 2 * PLOT_TEXT_MAX + 1 bytes; s was checked by check_text(). */
static const char *pl_text(char out[2 * PLOT_TEXT_MAX + 1], const char *s)
{
	size_t n = 0;
	for (; s && *s && n + 2 < 2 * PLOT_TEXT_MAX + 1; s++) {
		if (*s == '#')
			out[n++] = '#';
		out[n++] = *s;
	}
	out[n] = '\0';
	return out;
}

/* Width of s in mm when drawn at character height ch_mm: PLplot's own
 * plstrl() is not exported, and the svg text is laid out by the viewer, so
 * this estimates with DejaVu Sans advances (the widest common sans-serif). */
static double text_width_mm(const char *s, double ch_mm)
{
	double em = 0.0;
	for (const unsigned char *p = (const unsigned char *)s; p && *p;) {
		size_t k = utf8_char_len(p);
		if (!k)
			k = 1;
		if (*p >= '0' && *p <= '9')
			em += 0.64;
		else if (strchr(" .,:;'!|il()[]", *p))
			em += 0.34;
		else if (*p >= 'A' && *p <= 'Z')
			em += 0.72;
		else if (strchr("mwMW", *p))
			em += 0.95;
		else
			em += 0.62;
		p += k;
	}
	return em * PLOT_EM_PER_CHAR * ch_mm;
}

static bool has_text(const char *s)
{
	return s && *s;
}

/* ---- CSV ----------------------------------------------------------------- */

/* One field, quoted as RFC 4180 says when it holds a comma, quote or line break. */
static void csv_field(FILE *f, const char *s)
{
	if (!s)
		s = "";
	if (!strpbrk(s, ",\"\r\n")) {
		fputs(s, f);
		return;
	}
	fputc('"', f);
	for (; *s; s++) {
		if (*s == '"')
			fputc('"', f);
		fputc(*s, f);
	}
	fputc('"', f);
}

static void csv_number(FILE *f, double v)
{
	fprintf(f, "%.9g", v);
}

/* ---- ranges and ticks ---------------------------------------------------- */

struct range {
	double lo, hi;
};

struct extent {
	double min, max;
	bool any;
};

static void extent_add(struct extent *e, double v)
{
	if (!e->any || v < e->min)
		e->min = v;
	if (!e->any || v > e->max)
		e->max = v;
	e->any = true;
}

/* The data's range padded by 5 %, reaching 0 when the nearer end of the data
 * is within 30 % of the span from it (thrust curves start at 0); a flat
 * series gets +-10 % (or +-1 at 0). */
static struct range auto_range(struct extent e)
{
	struct range r = {0.0, 1.0};
	if (!e.any)
		return r;
	double span = e.max - e.min;
	if (span == 0.0) {
		double pad = e.min != 0.0 ? 0.1 * fabs(e.min) : 1.0;
		r.lo = e.min - pad;
		r.hi = e.max + pad;
		return r;
	}
	bool lo0 = e.min >= 0.0 && e.min <= 0.3 * span;
	bool hi0 = e.max <= 0.0 && -e.max <= 0.3 * span;
	if (lo0)
		e.min = 0.0;
	if (hi0)
		e.max = 0.0;
	span = e.max - e.min;
	r.lo = lo0 ? 0.0 : e.min - 0.05 * span;
	r.hi = hi0 ? 0.0 : e.max + 0.05 * span;
	return r;
}

/* The automatic range where lo or hi is NAN, the given value elsewhere. */
static struct range resolve_range(double lo, double hi, struct extent e)
{
	struct range a = auto_range(e), r = {isnan(lo) ? a.lo : lo, isnan(hi) ? a.hi : hi};
	if (r.lo < r.hi)
		return r;
	/* one end given beyond the data: a span of 10 % of it (or 1) */
	double pad = fabs(isnan(lo) ? r.hi : r.lo) > 0.0 ? 0.1 * fabs(isnan(lo) ? r.hi : r.lo) : 1.0;
	if (isnan(lo))
		r.lo = r.hi - pad;
	else
		r.hi = r.lo + pad;
	return r;
}

/* A 1, 2 or 5 times 10^k step giving about target intervals over span. */
static double nice_step(double span, double target)
{
	double raw = span / target;
	double p = pow(10.0, floor(log10(raw)));
	double m = raw / p;
	return (m < 1.5 ? 1.0 : m < 3.5 ? 2.0 : m < 7.5 ? 5.0 : 10.0) * p;
}

struct axis_fmt {
	int decimals;  /* for %.*f, or -1 for %.4g (very large or small numbers) */
	double step;
};

static struct axis_fmt axis_fmt_for(struct range r, double step)
{
	struct axis_fmt a = {0, step};
	double big = fmax(fabs(r.lo), fabs(r.hi));
	if (big >= 1e6 || step < 1e-5)
		a.decimals = -1;
	else
		a.decimals = step >= 1.0 ? 0 : (int)ceil(-log10(step) - 1e-9);
	return a;
}

static void format_tick(char *buf, size_t len, const struct axis_fmt *a, double v)
{
	if (fabs(v) < 1e-9 * a->step)
		v = 0.0; /* no "-0" */
	if (a->decimals < 0)
		snprintf(buf, len, "%.4g", v);
	else
		snprintf(buf, len, "%.*f", a->decimals, v);
}

struct tick_labels {
	struct axis_fmt x, y;
};

/* plslabelfunc() callback: our own tick labels, so that their width is known
 * for the layout and PLplot adds no "x10^n" label. */
static void label_cb(PLINT axis, PLFLT value, char *label, PLINT length, PLPointer data)
{
	const struct tick_labels *t = data;
	format_tick(label, (size_t)length, axis == PL_X_AXIS ? &t->x : &t->y, value);
}

/* Widest tick label of the axis, in mm at character height ch. */
static double tick_width_mm(struct range r, const struct axis_fmt *a, double ch)
{
	double w = 0.0;
	char buf[64];
	for (double v = ceil(r.lo / a->step - 1e-9) * a->step; v <= r.hi + 1e-9 * a->step; v += a->step) {
		format_tick(buf, sizeof buf, a, v);
		w = fmax(w, text_width_mm(buf, ch));
	}
	return w;
}

/* ---- PLplot session ------------------------------------------------------ */

struct session {
	PLINT prev, strm;
	bool made, inited;
	FILE *mem;       /* ours until plinit(), then the svg driver's */
	char *buf;
	size_t len;
	PLINT errcode;   /* set by plabort() through plsError() */
	char errmsg[1024];
};

static bool svg_driver_present(void)
{
	const char *menu[64], *dev[64];
	const char **pm = menu, **pd = dev;
	int n = 64;
	plgDevs(&pm, &pd, &n);
	for (int i = 0; i < n; i++)
		if (strcmp(dev[i], "svg") == 0)
			return true;
	return false;
}

/* A new PLplot stream drawing a white w x h px svg page into memory. */
static enum rs_status session_begin(struct session *s, int w_px, int h_px, struct rs_error *err)
{
	memset(s, 0, sizeof *s);
	if (!svg_driver_present())
		return rs_error_set(err, RS_EIO, NULL, 0, 0,
				    "plot: PLplot has no svg driver (is libplplot's svg.so installed?)");
	if (!(s->mem = open_memstream(&s->buf, &s->len)))
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "plot: out of memory");
	plgstrm(&s->prev);
	plmkstrm(&s->strm);
	if (s->strm < 0)
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "plot: no free PLplot stream");
	s->made = true;
	plsError(&s->errcode, s->errmsg);
	plsdev("svg");
	plsfile(s->mem);
	plspage(0.0, 0.0, w_px, h_px, 0, 0);
	plscmap0n(COL_SERIES + PLOT_MAX_SERIES);
	plscolbg(255, 255, 255);
	plscol0(COL_FG, 0, 0, 0);
	plscol0(COL_GRID, 0xDD, 0xDD, 0xDD);
	plscol0(COL_NOTE, 0x77, 0x77, 0x77);
	for (int i = 0; i < PLOT_MAX_SERIES; i++)
		plscol0(COL_SERIES + i, palette[i][0], palette[i][1], palette[i][2]);
	plinit();
	s->mem = NULL; /* the driver's plCloseFile() closes it at plend1() */
	s->inited = true;
	if (s->errcode)
		return rs_error_set(err, RS_EIO, NULL, 0, 0, "plot: PLplot: %s", s->errmsg);
	pladv(0);
	plfont(1);
	plschr(PLOT_CHAR_MM, 1.0);
	return RS_OK;
}

/* The svg driver sizes the page in pt (640 px -> width="640pt", 853 px on
 * screen); the viewBox is in px, so the page is given in px, in place.
 * buf is NUL-terminated (open_memstream). */
static void svg_size_in_px(char *buf)
{
	char *svg = strstr(buf, "<svg");
	char *end = svg ? strchr(svg, '>') : NULL;
	for (char *p = svg; p && p + 3 < end; p++)
		if (p[0] >= '0' && p[0] <= '9' && p[1] == 'p' && p[2] == 't' && p[3] == '"')
			p[2] = 'x';
}

/* End the stream (on every path); on success hand over the svg bytes. */
static enum rs_status session_end(struct session *s, enum rs_status st, char **buf, size_t *len,
				  struct rs_error *err)
{
	if (s->made) {
		plend1();
		plsstrm(s->prev);
	}
	if (s->mem)
		fclose(s->mem);
	if (st == RS_OK && s->errcode)
		st = rs_error_set(err, RS_EIO, NULL, 0, 0, "plot: PLplot: %s", s->errmsg);
	if (st == RS_OK && (!s->buf || s->len == 0))
		st = rs_error_set(err, RS_EIO, NULL, 0, 0, "plot: PLplot wrote no svg");
	if (st != RS_OK) {
		free(s->buf);
		return st;
	}
	svg_size_in_px(s->buf);
	*buf = s->buf;
	*len = s->len;
	return RS_OK;
}

/* ---- output files -------------------------------------------------------- */

/* Write the svg bytes and commit, or leave nothing behind. */
static enum rs_status write_bytes(struct outfile *o, const char *buf, size_t len, struct rs_error *err)
{
	if (fwrite(buf, 1, len, o->f) != len) {
		int e = errno;
		outfile_abort(o);
		return rs_error_set(err, RS_EIO, o->path, 0, 0, "cannot write: %s", strerror(e));
	}
	return outfile_commit(o, err);
}

static enum rs_status check_paths(const char *svg_path, const char *csv_path, struct rs_error *err)
{
	if ((svg_path && !*svg_path) || (csv_path && !*csv_path))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: empty output path");
	if (svg_path && csv_path && strcmp(svg_path, csv_path) == 0)
		return rs_error_set(err, RS_EINVAL, svg_path, 0, 0, "plot: the svg and the csv have the same path");
	return RS_OK;
}

/* Open the requested outputs (a missing folder fails here, before PLplot). */
static enum rs_status open_outputs(struct outfile *svg, const char *svg_path, struct outfile *csv,
				   const char *csv_path, struct rs_error *err)
{
	enum rs_status st = RS_OK;
	if (csv_path && (st = outfile_open(csv, csv_path, "w", err)) != RS_OK)
		return st;
	if (svg_path && (st = outfile_open(svg, svg_path, "wb", err)) != RS_OK) {
		if (csv_path)
			outfile_abort(csv);
	}
	return st;
}

/* Finish the outputs opened by open_outputs(): when drawing succeeded (st,
 * the SVG in buf) commit the CSV (its rows already written), then write and
 * commit the SVG; on any failure abort what is still open. Frees buf. */
static enum rs_status finish_outputs(struct outfile *svg, const char *svg_path, struct outfile *csv,
				     const char *csv_path, enum rs_status st, char *buf, size_t len,
				     struct rs_error *err)
{
	if (st == RS_OK && csv_path) {
		st = outfile_commit(csv, err);
		csv_path = NULL; /* committed or, on failure, already removed */
	}
	if (st == RS_OK && svg_path) {
		st = write_bytes(svg, buf, len, err);
		svg_path = NULL;
	}
	if (svg_path)
		outfile_abort(svg);
	if (csv_path)
		outfile_abort(csv);
	free(buf);
	return st;
}

/* ---- line charts: validation --------------------------------------------- */

void plot_chart_init(struct plot_chart *c)
{
	memset(c, 0, sizeof *c);
	c->xmin = c->xmax = NAN;
	for (int p = 0; p < PLOT_MAX_PANELS; p++)
		c->panel[p].ymin = c->panel[p].ymax = NAN;
}

static enum rs_status check_limits(double lo, double hi, const char *what, struct rs_error *err)
{
	if (isinf(lo) || isinf(hi))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: %s range is infinite (NAN for automatic)", what);
	if (!isnan(lo) && !isnan(hi) && !(lo < hi))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: %s range [%g, %g] is empty", what, lo, hi);
	return RS_OK;
}

static enum rs_status check_series(const struct plot_series *s, int p, int k, struct rs_error *err)
{
	char what[64];
	snprintf(what, sizeof what, "panel %d series %d label", p + 1, k + 1);
	if (s->n > 0 && (!s->x || !s->y))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: panel %d series %d: %s is NULL with n = %zu",
				    p + 1, k + 1, !s->x ? "x" : "y", s->n);
	if (s->n > INT_MAX)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: panel %d series %d: too many points (%zu)",
				    p + 1, k + 1, s->n);
	if (s->style != PLOT_LINE && s->style != PLOT_DASHED && s->style != PLOT_MARKERS)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: panel %d series %d: unknown style %d",
				    p + 1, k + 1, (int)s->style);
	if (s->color < 0 || s->color >= PLOT_MAX_SERIES)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0,
				    "plot: panel %d series %d: colour %d is outside 0..%d",
				    p + 1, k + 1, s->color, PLOT_MAX_SERIES - 1);
	return check_text(s->label, what, err);
}

static enum rs_status check_panel(const struct plot_panel *pn, int p, struct rs_error *err)
{
	enum rs_status st;
	char what[64];
	if (pn->nseries < 0 || pn->nseries > PLOT_MAX_SERIES)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: panel %d: nseries %d is outside 0..%d",
				    p + 1, pn->nseries, PLOT_MAX_SERIES);
	if (!has_text(pn->ylabel))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0,
				    "plot: panel %d has no ylabel (the quantity and unit, e.g. \"thrust (N)\")", p + 1);
	snprintf(what, sizeof what, "panel %d ylabel", p + 1);
	if ((st = check_text(pn->ylabel, what, err)) != RS_OK)
		return st;
	snprintf(what, sizeof what, "panel %d title", p + 1);
	if ((st = check_text(pn->title, what, err)) != RS_OK)
		return st;
	snprintf(what, sizeof what, "panel %d y", p + 1);
	if ((st = check_limits(pn->ymin, pn->ymax, what, err)) != RS_OK)
		return st;
	for (int k = 0; k < pn->nseries; k++)
		if ((st = check_series(&pn->series[k], p, k, err)) != RS_OK)
			return st;
	return RS_OK;
}

static void chart_size(const struct plot_chart *c, int *w, int *h)
{
	bool wdef = c->width_px <= 0 || c->height_px <= 0;
	*w = wdef ? PLOT_DEFAULT_W_PX : c->width_px;
	*h = wdef ? PLOT_DEFAULT_H_PX * c->npanels : c->height_px;
}

static enum rs_status check_chart(const struct plot_chart *c, struct rs_error *err)
{
	enum rs_status st;
	if (!c)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: no chart");
	if (c->npanels < 1 || c->npanels > PLOT_MAX_PANELS)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: npanels %d is outside 1..%d",
				    c->npanels, PLOT_MAX_PANELS);
	if (!has_text(c->xlabel))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0,
				    "plot: the chart has no xlabel (the quantity and unit, e.g. \"time (s)\")");
	if (!strcmp(c->xlabel, "panel") || !strcmp(c->xlabel, "series") || !strcmp(c->xlabel, "value"))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0,
				    "plot: xlabel \"%s\" would repeat a csv column name", c->xlabel);
	if ((st = check_text(c->xlabel, "xlabel", err)) != RS_OK ||
	    (st = check_text(c->title, "title", err)) != RS_OK ||
	    (st = check_limits(c->xmin, c->xmax, "x", err)) != RS_OK)
		return st;
	int w, h;
	chart_size(c, &w, &h);
	if (w < PLOT_MIN_W_PX || w > PLOT_MAX_PX || h < PLOT_MIN_H_PX * c->npanels || h > PLOT_MAX_PX)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0,
				    "plot: size %d x %d px is outside %d..%d x %d..%d px for %d panel(s)",
				    w, h, PLOT_MIN_W_PX, PLOT_MAX_PX, PLOT_MIN_H_PX * c->npanels, PLOT_MAX_PX,
				    c->npanels);
	for (int p = 0; p < c->npanels; p++)
		if ((st = check_panel(&c->panel[p], p, err)) != RS_OK)
			return st;
	return RS_OK;
}

/* ---- line charts: CSV ---------------------------------------------------- */

static void chart_csv(FILE *f, const struct plot_chart *c)
{
	fputs("panel,series,", f);
	csv_field(f, c->xlabel);
	fputs(",value\n", f);
	for (int p = 0; p < c->npanels; p++) {
		const struct plot_panel *pn = &c->panel[p];
		for (int k = 0; k < pn->nseries; k++) {
			const struct plot_series *s = &pn->series[k];
			for (size_t i = 0; i < s->n; i++) {
				if (!isfinite(s->x[i]) || !isfinite(s->y[i]))
					continue;
				csv_field(f, pn->ylabel);
				fputc(',', f);
				csv_field(f, s->label);
				fputc(',', f);
				csv_number(f, s->x[i]);
				fputc(',', f);
				csv_number(f, s->y[i]);
				fputc('\n', f);
			}
		}
	}
}

/* ---- line charts: drawing ------------------------------------------------ */

/* Page layout in mm (PLplot's subpage units), from the bottom left. */
struct layout {
	double pw, ph;           /* page */
	double ch;               /* label character height */
	double left, right;      /* plot area edges */
	double top[PLOT_MAX_PANELS], bottom[PLOT_MAX_PANELS];
	double ytick_w;          /* widest y tick label */
	double legend_w;         /* widest legend box */
	int corner[PLOT_MAX_PANELS]; /* legend inside at this corner, or CORNER_OUTSIDE */
};

enum { CORNER_TR, CORNER_TL, CORNER_BR, CORNER_BL, CORNER_OUTSIDE };

#define LEGEND_SAMPLE_MM 8.0
#define LEGEND_SPACING 1.6   /* character heights per entry */

static int legend_entries(const struct plot_panel *pn)
{
	int n = 0;
	for (int k = 0; k < pn->nseries; k++)
		n += has_text(pn->series[k].label);
	return n;
}

static double legend_w_mm(const struct plot_panel *pn, double ch)
{
	double w = 0.0;
	for (int k = 0; k < pn->nseries; k++)
		if (has_text(pn->series[k].label))
			w = fmax(w, text_width_mm(pn->series[k].label, ch));
	return w > 0.0 ? w + 2.2 * ch + LEGEND_SAMPLE_MM : 0.0; /* text, offset and pads */
}

static double legend_h_mm(const struct plot_panel *pn, double ch)
{
	return (LEGEND_SPACING * legend_entries(pn) + 0.4) * ch;
}

/* Plot area and panel rows; outside: leave room for the legends on the right. */
static void layout_frame(struct layout *L, const struct plot_chart *c, bool outside)
{
	L->left = L->ytick_w + 3.4 * L->ch;
	L->right = L->pw - (outside ? L->legend_w + 0.8 * L->ch : 1.8 * L->ch);
	double top = L->ph - (has_text(c->title) ? 3.2 : 1.0) * L->ch;
	double bottom = 4.4 * L->ch;
	double gaps = 0.0;
	for (int p = 0; p < c->npanels; p++)
		gaps += (has_text(c->panel[p].title) ? 1.9 : 0.0) * L->ch + (p > 0 ? 1.2 * L->ch : 0.0);
	double h = (top - bottom - gaps) / c->npanels;
	for (int p = 0; p < c->npanels; p++) {
		top -= (has_text(c->panel[p].title) ? 1.9 : 0.0) * L->ch + (p > 0 ? 1.2 * L->ch : 0.0);
		L->top[p] = top;
		L->bottom[p] = top - h;
		top -= h;
		L->corner[p] = CORNER_OUTSIDE;
	}
}

static bool in_corner(double u, double v, int corner, double wf, double hf)
{
	bool right = corner == CORNER_TR || corner == CORNER_BR, top = corner == CORNER_TR || corner == CORNER_TL;
	return (right ? u >= 1.0 - wf : u <= wf) && (top ? v >= 1.0 - hf : v <= hf);
}

/* Points (and, for lines, 8 samples per segment) of the panel that a legend
 * box of wf x hf (fractions of the plot area) at the corner would hide. */
static long corner_hits(const struct plot_panel *pn, struct range xr, struct range yr, int corner,
			double wf, double hf)
{
	long hits = 0;
	for (int k = 0; k < pn->nseries; k++) {
		const struct plot_series *s = &pn->series[k];
		double pu = NAN, pv = NAN;
		for (size_t i = 0; i < s->n; i++) {
			double u = (s->x[i] - xr.lo) / (xr.hi - xr.lo), v = (s->y[i] - yr.lo) / (yr.hi - yr.lo);
			if (!isfinite(u) || !isfinite(v)) {
				pu = pv = NAN;
				continue;
			}
			int m = s->style != PLOT_MARKERS && isfinite(pu) ? 8 : 1;
			for (int j = 1; j <= m; j++) {
				double f = (double)j / m;
				hits += in_corner(pu + f * (u - pu), pv + f * (v - pv), corner, wf, hf) ||
					(m == 1 && in_corner(u, v, corner, wf, hf));
			}
			pu = u;
			pv = v;
		}
	}
	return hits;
}

/* The emptiest inside corner of each panel, or every legend outside on the
 * right when some panel has no empty corner and the legends fit there. */
static void place_legends(struct layout *L, const struct plot_chart *c, struct range xr, const struct range *yr)
{
	bool crowded = false;
	for (int p = 0; p < c->npanels; p++) {
		const struct plot_panel *pn = &c->panel[p];
		if (!legend_entries(pn))
			continue;
		double wf = (legend_w_mm(pn, L->ch) + 0.5 * L->ch) / (L->right - L->left);
		double hf = (legend_h_mm(pn, L->ch) + 0.5 * L->ch) / (L->top[p] - L->bottom[p]);
		long best = -1;
		for (int corner = CORNER_TR; corner <= CORNER_BL; corner++) {
			long h = wf < 0.6 && hf < 0.9 ? corner_hits(pn, xr, yr[p], corner, wf, hf) : LONG_MAX;
			if (best < 0 || h < best) {
				best = h;
				L->corner[p] = corner;
			}
		}
		crowded = crowded || best > 0;
	}
	if (crowded && L->legend_w < 0.36 * L->pw)
		layout_frame(L, c, true);
}

static struct layout chart_layout(const struct plot_chart *c, struct range xr, const struct range *yr,
				  const struct tick_labels *tl)
{
	struct layout L;
	double xmi, xma, ymi, yma, def, ht;
	plgspa(&xmi, &xma, &ymi, &yma);
	plgchr(&def, &ht);
	L.pw = xma - xmi;
	L.ph = yma - ymi;
	L.ch = ht;
	L.ytick_w = 0.0;
	L.legend_w = 0.0;
	for (int p = 0; p < c->npanels; p++) {
		L.ytick_w = fmax(L.ytick_w, tick_width_mm(yr[p], &tl[p].y, L.ch));
		L.legend_w = fmax(L.legend_w, legend_w_mm(&c->panel[p], L.ch));
	}
	layout_frame(&L, c, false);
	place_legends(&L, c, xr, yr);
	return L;
}

/* Clamp a coordinate far outside the window so that PLplot's conversion to
 * device integers cannot overflow (a line there is off the page anyway). */
static double clampw(double v, struct range r)
{
	double span = r.hi - r.lo;
	return fmin(fmax(v, r.lo - 1e3 * span), r.hi + 1e3 * span);
}

static void set_series_pen(const struct plot_series *s)
{
	plcol0(COL_SERIES + s->color);
	plwidth(2.0);
	pllsty(s->style == PLOT_DASHED ? 4 : 1); /* 4: 2 mm dashes, 1 mm gaps */
}

/* One series: runs of finite points as lines (a gap at each non-finite
 * point) or as markers. bx, by hold s->n points. */
static void draw_series(const struct plot_series *s, int k, struct range xr, struct range yr,
			double *bx, double *by)
{
	char glyph[16];
	snprintf(glyph, sizeof glyph, "%s", marker_glyph[k % 4]);
	set_series_pen(s);
	size_t i = 0;
	while (i < s->n) {
		PLINT m = 0;
		while (i < s->n && !(isfinite(s->x[i]) && isfinite(s->y[i])))
			i++;
		while (i < s->n && isfinite(s->x[i]) && isfinite(s->y[i])) {
			bx[m] = clampw(s->x[i], xr);
			by[m] = clampw(s->y[i], yr);
			m++;
			i++;
		}
		if (m == 0)
			continue;
		if (s->style == PLOT_MARKERS) {
			plschr(0.0, 0.9);
			plstring(m, bx, by, glyph);
			plschr(0.0, 1.0);
		} else if (m > 1) {
			plline(m, bx, by);
		}
	}
	pllsty(1);
	plwidth(1.0);
}

static bool panel_has_data(const struct plot_panel *pn)
{
	for (int k = 0; k < pn->nseries; k++)
		for (size_t i = 0; i < pn->series[k].n; i++)
			if (isfinite(pn->series[k].x[i]) && isfinite(pn->series[k].y[i]))
				return true;
	return false;
}

static void draw_legend(const struct plot_panel *pn, int p, const struct layout *L)
{
	PLINT opt[PLOT_MAX_SERIES], tcol[PLOT_MAX_SERIES], lcol[PLOT_MAX_SERIES], lsty[PLOT_MAX_SERIES];
	PLINT scol[PLOT_MAX_SERIES], snum[PLOT_MAX_SERIES];
	PLFLT lw[PLOT_MAX_SERIES], ssc[PLOT_MAX_SERIES];
	char tbuf[PLOT_MAX_SERIES][2 * PLOT_TEXT_MAX + 1];
	const char *text[PLOT_MAX_SERIES], *sym[PLOT_MAX_SERIES];
	PLINT n = 0;
	for (int k = 0; k < pn->nseries; k++) {
		const struct plot_series *s = &pn->series[k];
		if (!has_text(s->label))
			continue;
		bool mk = s->style == PLOT_MARKERS;
		opt[n] = mk ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE;
		tcol[n] = COL_FG;
		text[n] = pl_text(tbuf[n], s->label);
		lcol[n] = scol[n] = COL_SERIES + s->color;
		lsty[n] = s->style == PLOT_DASHED ? 4 : 1;
		lw[n] = 2.0;
		ssc[n] = 0.9; /* like the data markers */
		snum[n] = 1;
		sym[n] = marker_glyph[k % 4];
		n++;
	}
	if (n == 0)
		return;
	static const PLINT corner_pos[4] = {
		PL_POSITION_RIGHT | PL_POSITION_TOP, PL_POSITION_LEFT | PL_POSITION_TOP,
		PL_POSITION_RIGHT | PL_POSITION_BOTTOM, PL_POSITION_LEFT | PL_POSITION_BOTTOM,
	};
	int corner = L->corner[p];
	bool out = corner == CORNER_OUTSIDE;
	double vp_w = L->right - L->left, vp_h = L->top[p] - L->bottom[p];
	/* outside: right of the plot area, its top at the area's top (y moves
	 * the centre of the legend up from the centre of the side) */
	PLINT pos = out ? PL_POSITION_OUTSIDE | PL_POSITION_RIGHT : PL_POSITION_INSIDE | corner_pos[corner];
	PLINT lopt = PL_LEGEND_BACKGROUND | (out ? 0 : PL_LEGEND_BOUNDING_BOX);
	PLFLT w, h;
	plcol0(COL_FG);
	pllegend(&w, &h, lopt, pos, (out ? 0.6 : 0.4) * L->ch / vp_w,
		 out ? 0.5 - 0.5 * legend_h_mm(pn, L->ch) / vp_h : 0.4 * L->ch / vp_h,
		 LEGEND_SAMPLE_MM / vp_w, COL_BG, COL_GRID, 1, n, 1, n, opt, 1.0, 1.0, LEGEND_SPACING, 0.0, tcol,
		 text, NULL, NULL, NULL, NULL, lcol, lsty, lw, scol, ssc, snum, sym);
}

static void draw_panel(const struct plot_chart *c, int p, const struct layout *L, struct range xr,
		       struct range yr, struct tick_labels *tl, double *bx, double *by)
{
	const struct plot_panel *pn = &c->panel[p];
	char t[2 * PLOT_TEXT_MAX + 1];
	bool bottom = p == c->npanels - 1;
	plvpor(L->left / L->pw, L->right / L->pw, L->bottom[p] / L->ph, L->top[p] / L->ph);
	plwind(xr.lo, xr.hi, yr.lo, yr.hi);
	plslabelfunc(label_cb, tl);
	/* grid under the data, axes over it */
	plcol0(COL_GRID);
	plwidth(0.8);
	plbox("g", tl->x.step, 0, "g", tl->y.step, 0);
	plwidth(1.0);
	for (int k = 0; k < pn->nseries; k++)
		draw_series(&pn->series[k], k, xr, yr, bx, by);
	plcol0(COL_FG);
	plwidth(1.0);
	plbox(bottom ? "bcnto" : "bct", tl->x.step, 0, "bcntvo", tl->y.step, 0);
	plmtex("l", (L->ytick_w + 1.6 * L->ch) / L->ch, 0.5, 0.5, pl_text(t, pn->ylabel));
	if (bottom)
		plmtex("b", 3.0, 0.5, 0.5, pl_text(t, c->xlabel));
	if (has_text(pn->title))
		plmtex("t", 0.8, 0.0, 0.0, pl_text(t, pn->title));
	if (!panel_has_data(pn)) {
		plcol0(COL_NOTE);
		plptex(0.5 * (xr.lo + xr.hi), 0.5 * (yr.lo + yr.hi), 1.0, 0.0, 0.5, "no data");
		plcol0(COL_FG);
	}
	draw_legend(pn, p, L);
}

static void chart_extents(const struct plot_chart *c, struct extent *ex, struct extent *ey)
{
	for (int p = 0; p < c->npanels; p++) {
		const struct plot_panel *pn = &c->panel[p];
		for (int k = 0; k < pn->nseries; k++) {
			const struct plot_series *s = &pn->series[k];
			for (size_t i = 0; i < s->n; i++) {
				if (!isfinite(s->x[i]) || !isfinite(s->y[i]))
					continue;
				extent_add(ex, s->x[i]);
				extent_add(&ey[p], s->y[i]);
			}
		}
	}
}

/* The whole chart on the open stream; bx, by hold the longest series. */
static void chart_draw(const struct plot_chart *c, int h, double *bx, double *by)
{
	struct extent ex = {0};
	struct extent ey[PLOT_MAX_PANELS] = {{0}};
	struct range yr[PLOT_MAX_PANELS];
	struct tick_labels tl[PLOT_MAX_PANELS];
	char t[2 * PLOT_TEXT_MAX + 1];
	chart_extents(c, &ex, ey);
	struct range xr = resolve_range(c->xmin, c->xmax, ex);
	/* about one y tick per 18 mm of page per panel, one x tick per 28 mm of
	 * plot area (known once the y tick labels and the legends have room) */
	double ph_mm = h * PLOT_MM_PER_PX / c->npanels;
	for (int p = 0; p < c->npanels; p++) {
		yr[p] = resolve_range(c->panel[p].ymin, c->panel[p].ymax, ey[p]);
		tl[p].y = axis_fmt_for(yr[p], nice_step(yr[p].hi - yr[p].lo, fmin(fmax(ph_mm / 18.0, 3.0), 8.0)));
	}
	plschr(0.0, 1.0);
	struct layout L = chart_layout(c, xr, yr, tl);
	double xstep = nice_step(xr.hi - xr.lo, fmin(fmax((L.right - L.left) / 28.0, 3.0), 10.0));
	for (int p = 0; p < c->npanels; p++)
		tl[p].x = axis_fmt_for(xr, xstep);
	for (int p = 0; p < c->npanels; p++)
		draw_panel(c, p, &L, xr, yr[p], &tl[p], bx, by);
	if (has_text(c->title)) {
		plvpor(L.left / L.pw, L.right / L.pw, L.bottom[0] / L.ph, L.top[0] / L.ph);
		plschr(0.0, 1.25);
		plmtex("t", (L.ph - 1.7 * L.ch - L.top[0]) / (1.25 * L.ch), 0.5, 0.5, pl_text(t, c->title));
		plschr(0.0, 1.0);
	}
}

static enum rs_status chart_svg(const struct plot_chart *c, char **buf, size_t *len, struct rs_error *err)
{
	struct session s;
	double *bx = NULL, *by = NULL;
	size_t nmax = 1;
	int w, h;
	chart_size(c, &w, &h);
	for (int p = 0; p < c->npanels; p++)
		for (int k = 0; k < c->panel[p].nseries; k++)
			nmax = c->panel[p].series[k].n > nmax ? c->panel[p].series[k].n : nmax;
	enum rs_status st = session_begin(&s, w, h, err);
	if (st != RS_OK)
		goto done;
	if (!(bx = malloc(nmax * sizeof *bx)) || !(by = malloc(nmax * sizeof *by))) {
		st = rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "plot: out of memory");
		goto done;
	}
	chart_draw(c, h, bx, by);
done:
	free(bx);
	free(by);
	return session_end(&s, st, buf, len, err);
}

enum rs_status plot_chart_write(const struct plot_chart *c, const char *svg_path, const char *csv_path,
				struct rs_error *err)
{
	struct outfile svg, csv;
	char *buf = NULL;
	size_t len = 0;
	enum rs_status st;
	if ((st = check_chart(c, err)) != RS_OK || (st = check_paths(svg_path, csv_path, err)) != RS_OK)
		return st;
	if ((st = open_outputs(&svg, svg_path, &csv, csv_path, err)) != RS_OK)
		return st;
	if (svg_path)
		st = chart_svg(c, &buf, &len, err);
	if (st == RS_OK && csv_path)
		chart_csv(csv.f, c);
	return finish_outputs(&svg, svg_path, &csv, csv_path, st, buf, len, err);
}

/* ---- bar charts ---------------------------------------------------------- */

/* value_fmt must hold exactly one double conversion (%f %e %g, with flags,
 * width and precision) and otherwise only text and "%%": it is a format. */
static enum rs_status check_value_fmt(const char *fmt, struct rs_error *err)
{
	int conv = 0;
	if (strlen(fmt) > 64)
		goto bad;
	for (const char *p = fmt; *p; p++) {
		if (*p != '%')
			continue;
		if (*++p == '%')
			continue;
		p += strspn(p, "-+ #0");
		p += strspn(p, "0123456789");
		if (*p == '.') {
			p++;
			p += strspn(p, "0123456789");
		}
		if (*p == 'l')
			p++;
		if (!*p || !strchr("feEgG", *p))
			goto bad;
		conv++;
	}
	if (conv == 1)
		return RS_OK;
bad:
	return rs_error_set(err, RS_EINVAL, NULL, 0, 0,
			    "plot: value format \"%s\" must hold one %%f, %%e or %%g conversion", fmt);
}

static void format_value(char *buf, size_t len, const char *fmt, double v)
{
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wformat-nonliteral"
	snprintf(buf, len, fmt, v); /* fmt checked by check_value_fmt() */
#pragma GCC diagnostic pop
}

struct bars {
	const char *title, *xlabel;
	const char *const *labels;
	const double *values;
	size_t n;
	const char *fmt;
};

static enum rs_status check_bars(const struct bars *b, struct rs_error *err)
{
	enum rs_status st;
	char what[64];
	if (!has_text(b->xlabel))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0,
				    "plot: the bar chart has no xlabel (the quantity and unit, e.g. \"mass (kg)\")");
	if (!strcmp(b->xlabel, "label"))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: xlabel \"label\" would repeat a csv column name");
	if ((st = check_text(b->xlabel, "xlabel", err)) != RS_OK || (st = check_text(b->title, "title", err)) != RS_OK ||
	    (st = check_value_fmt(b->fmt, err)) != RS_OK)
		return st;
	if (b->n > PLOT_MAX_BARS)
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: %zu bars, at most %d", b->n, PLOT_MAX_BARS);
	if (b->n > 0 && (!b->labels || !b->values))
		return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: bar %s is NULL with n = %zu",
				    !b->labels ? "labels" : "values", b->n);
	for (size_t i = 0; i < b->n; i++) {
		snprintf(what, sizeof what, "bar %zu label", i + 1);
		if (!b->labels[i])
			return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: %s is NULL", what);
		if ((st = check_text(b->labels[i], what, err)) != RS_OK)
			return st;
		if (!isfinite(b->values[i]))
			return rs_error_set(err, RS_EINVAL, NULL, 0, 0, "plot: bar %zu (\"%s\"): value is not finite",
					    i + 1, b->labels[i]);
	}
	return RS_OK;
}

static void bars_csv(FILE *f, const struct bars *b)
{
	fputs("label,", f);
	csv_field(f, b->xlabel);
	fputc('\n', f);
	for (size_t i = 0; i < b->n; i++) {
		csv_field(f, b->labels[i]);
		fputc(',', f);
		csv_number(f, b->values[i]);
		fputc('\n', f);
	}
}

static int bars_height_px(size_t n)
{
	return 120 + 30 * (int)(n ? n : 1);
}

/* x range: 0 and every value, with room for the value text past each end. */
static struct range bars_range(const struct bars *b, double plot_w_mm, double text_w_mm, double ch)
{
	struct range r = {0.0, 0.0};
	for (size_t i = 0; i < b->n; i++) {
		r.lo = fmin(r.lo, b->values[i]);
		r.hi = fmax(r.hi, b->values[i]);
	}
	if (r.lo == r.hi) {
		r.hi = 1.0;
		return r;
	}
	/* hi - vmax = t (hi - lo) with t the text's share of the plot width */
	double t = fmin((text_w_mm + 1.5 * ch) / plot_w_mm, 0.5);
	double vlo = r.lo, vhi = r.hi;
	if (vhi > 0.0)
		r.hi = (vhi - t * vlo) / (1.0 - t);
	if (vlo < 0.0)
		r.lo = (vlo - t * r.hi) / (1.0 - t);
	if (vhi == 0.0)
		r.hi = 0.05 * (r.hi - r.lo);
	return r;
}

/* The whole bar chart on the open stream. */
static void bars_draw(const struct bars *b)
{
	char t[2 * PLOT_TEXT_MAX + 1], v[128];
	plschr(0.0, 1.0);
	double xmi, xma, ymi, yma, def, ch, lab_w = 0.0, val_w = 0.0;
	plgspa(&xmi, &xma, &ymi, &yma);
	plgchr(&def, &ch);
	double pw = xma - xmi, ph = yma - ymi;
	for (size_t i = 0; i < b->n; i++) {
		lab_w = fmax(lab_w, text_width_mm(b->labels[i], ch));
		format_value(v, sizeof v, b->fmt, b->values[i]);
		val_w = fmax(val_w, text_width_mm(v, ch));
	}
	double left = fmin(lab_w + 1.8 * ch, 0.45 * pw), right = pw - 1.8 * ch;
	double top = ph - (has_text(b->title) ? 3.2 : 1.2) * ch, bottom = 4.2 * ch;
	struct range xr = bars_range(b, right - left, val_w, ch);
	struct range yr = {0.4, (double)(b->n ? b->n : 1) + 0.6};
	struct tick_labels tl;
	tl.x = axis_fmt_for(xr, nice_step(xr.hi - xr.lo, fmin(fmax((right - left) / 28.0, 3.0), 10.0)));
	tl.y = tl.x;
	plvpor(left / pw, right / pw, bottom / ph, top / ph);
	plwind(xr.lo, xr.hi, yr.lo, yr.hi);
	plslabelfunc(label_cb, &tl);
	plcol0(COL_GRID);
	plwidth(0.8);
	plbox("g", tl.x.step, 0, "", 0.0, 0);
	plwidth(1.0);
	for (size_t i = 0; i < b->n; i++) {
		double y = (double)(b->n - i), x0 = 0.0, x1 = b->values[i];
		PLFLT fx[4] = {x0, x1, x1, x0}, fy[4] = {y - 0.32, y - 0.32, y + 0.32, y + 0.32};
		plcol0(COL_SERIES);
		plfill(4, fx, fy);
		plcol0(COL_FG);
		format_value(v, sizeof v, b->fmt, x1);
		double off = 0.6 * ch * (xr.hi - xr.lo) / (right - left);
		plptex(x1 + (x1 < 0.0 ? -off : off), y, 1.0, 0.0, x1 < 0.0 ? 1.0 : 0.0, pl_text(t, v));
		plmtex("lv", 0.6, (y - yr.lo) / (yr.hi - yr.lo), 1.0, pl_text(t, b->labels[i]));
	}
	plcol0(COL_FG);
	plbox("bcnto", tl.x.step, 0, "bc", 0.0, 0);
	plmtex("b", 3.0, 0.5, 0.5, pl_text(t, b->xlabel));
	if (b->n == 0) {
		plcol0(COL_NOTE);
		plptex(0.5 * (xr.lo + xr.hi), 0.5 * (yr.lo + yr.hi), 1.0, 0.0, 0.5, "no data");
		plcol0(COL_FG);
	}
	if (has_text(b->title)) {
		plschr(0.0, 1.25);
		plmtex("t", (ph - 1.7 * ch - top) / (1.25 * ch), 0.5, 0.5, pl_text(t, b->title));
		plschr(0.0, 1.0);
	}
}

static enum rs_status bars_svg(const struct bars *b, char **buf, size_t *len, struct rs_error *err)
{
	struct session s;
	enum rs_status st = session_begin(&s, PLOT_DEFAULT_W_PX, bars_height_px(b->n), err);
	if (st == RS_OK)
		bars_draw(b);
	return session_end(&s, st, buf, len, err);
}

enum rs_status plot_bars_write(const char *title, const char *xlabel, const char *const *labels,
			       const double *values, size_t n, const char *value_fmt,
			       const char *svg_path, const char *csv_path, struct rs_error *err)
{
	struct bars b = {title, xlabel, labels, values, n, value_fmt ? value_fmt : "%.3g"};
	struct outfile svg, csv;
	char *buf = NULL;
	size_t len = 0;
	enum rs_status st;
	if ((st = check_bars(&b, err)) != RS_OK || (st = check_paths(svg_path, csv_path, err)) != RS_OK)
		return st;
	if ((st = open_outputs(&svg, svg_path, &csv, csv_path, err)) != RS_OK)
		return st;
	if (svg_path)
		st = bars_svg(&b, &buf, &len, err);
	if (st == RS_OK && csv_path)
		bars_csv(csv.f, &b);
	return finish_outputs(&svg, svg_path, &csv, csv_path, st, buf, len, err);
}
