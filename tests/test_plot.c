/* test_plot.c: SVG charts and their CSV data (src/report/plot.c). */
#include <dirent.h>
#include <fcntl.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "csvdb.h"
#include "plot.h"
#include "testutil.h"

static char dir[] = "/tmp/rs_plot_XXXXXX";

static const char *path_in(const char *name)
{
	static char buf[4][512];
	static int k;
	k = (k + 1) % 4;
	snprintf(buf[k], sizeof buf[k], "%s/%s", dir, name);
	return buf[k];
}

static bool exists(const char *path)
{
	struct stat st;
	return stat(path, &st) == 0;
}

/* Files in the test folder (a temporary left behind shows up here). */
static int count_files(void)
{
	DIR *d = opendir(dir);
	int n = 0;
	assert_non_null(d);
	for (struct dirent *e; (e = readdir(d));)
		n += e->d_name[0] != '.';
	closedir(d);
	return n;
}

static void remove_all(void)
{
	DIR *d = opendir(dir);
	assert_non_null(d);
	for (struct dirent *e; (e = readdir(d));)
		if (e->d_name[0] != '.')
			unlink(path_in(e->d_name));
	closedir(d);
}

static char *slurp(const char *path, size_t *len)
{
	size_t n;
	char *buf = rs_read_file(path, len ? len : &n, NULL);
	assert_non_null(buf);
	return buf;
}

/* The text of every <tspan> in an svg file, character references decoded,
 * one per line: what a viewer shows. */
static char *svg_text(const char *path)
{
	char *s = slurp(path, NULL);
	char *out = malloc(strlen(s) + 2), *o = out;
	assert_non_null(out);
	for (char *p = s; (p = strstr(p, "<tspan"));) {
		p = strchr(p, '>');
		assert_non_null(p);
		for (p++; *p && strncmp(p, "</tspan>", 8) != 0;) {
			unsigned long c;
			char *end;
			if (strncmp(p, "&#x", 3) == 0 && (c = strtoul(p + 3, &end, 16), *end == ';')) {
				/* UTF-8 encode */
				if (c < 0x80) {
					*o++ = (char)c;
				} else if (c < 0x800) {
					*o++ = (char)(0xC0 | c >> 6);
					*o++ = (char)(0x80 | (c & 0x3F));
				} else {
					*o++ = (char)(0xE0 | c >> 12);
					*o++ = (char)(0x80 | ((c >> 6) & 0x3F));
					*o++ = (char)(0x80 | (c & 0x3F));
				}
				p = end + 1;
			} else if (*p == '<') {
				p = strchr(p, '>') + 1; /* a nested tag */
			} else {
				*o++ = *p++;
			}
		}
		*o++ = '\n';
	}
	*o = '\0';
	free(s);
	return out;
}

static bool has_line(const char *text, const char *line)
{
	size_t n = strlen(line);
	for (const char *p = text; (p = strstr(p, line)); p++)
		if ((p == text || p[-1] == '\n') && p[n] == '\n')
			return true;
	return false;
}

static void assert_svg_header(const char *path)
{
	size_t len;
	char *s = slurp(path, &len);
	assert_true(len > 1000);
	assert_memory_equal(s, "<?xml version=\"1.0\"", 19);
	assert_non_null(strstr(s, "<svg"));
	assert_non_null(strstr(s, "width=\"640px\""));
	assert_non_null(strstr(s, "viewBox=\"0 0 640 "));
	assert_non_null(strstr(s, "</svg>"));
	free(s);
}

/* xmllint --noout on the file, when xmllint is installed. */
static void assert_well_formed(const char *path)
{
	if (system("command -v xmllint >/dev/null 2>&1") != 0) {
		print_message("xmllint not found: skipping the XML well-formedness check of %s\n", path);
		return;
	}
	char cmd[700];
	snprintf(cmd, sizeof cmd, "xmllint --noout '%s'", path);
	assert_int_equal(system(cmd), 0);
}

/* ---- a 2-panel chart ---------------------------------------------------- */

#define NT 41
static double t_s[NT], alt_m[NT], ref_m[NT], w_rad_s[2][NT];
static double meas_t[5] = {0, 1, 2, 3, 4}, meas_alt[5] = {10, 9.9, NAN, 9.1, 8.4};

static void fill_data(void)
{
	for (int i = 0; i < NT; i++) {
		t_s[i] = 0.1 * i;
		alt_m[i] = 10.0 - 0.1 * t_s[i] * t_s[i];
		ref_m[i] = 10.0 - 0.3 * t_s[i];
		w_rad_s[0][i] = 800.0 + 10.0 * i;
		w_rad_s[1][i] = i < 20 ? 800.0 : 0.0;
	}
	alt_m[7] = NAN;      /* a gap */
	w_rad_s[1][3] = INFINITY;
}

static void chart_two_panels(struct plot_chart *c)
{
	fill_data();
	plot_chart_init(c);
	c->title = "Rotor-out trace";
	c->xlabel = "time (s)";
	c->npanels = 2;
	c->panel[0].title = "Altitude";
	c->panel[0].ylabel = "altitude (m)";
	c->panel[0].nseries = 3;
	c->panel[0].series[0] = (struct plot_series){"simulated", t_s, alt_m, NT, PLOT_LINE, 0};
	c->panel[0].series[1] = (struct plot_series){"reference", t_s, ref_m, NT, PLOT_DASHED, 1};
	c->panel[0].series[2] = (struct plot_series){"measured", meas_t, meas_alt, 5, PLOT_MARKERS, 2};
	c->panel[1].ylabel = "rotor speed (rad/s)";
	c->panel[1].nseries = 2;
	c->panel[1].series[0] = (struct plot_series){"rotor 1", t_s, w_rad_s[0], NT, PLOT_LINE, 3};
	c->panel[1].series[1] = (struct plot_series){"rotor 2 (failed)", t_s, w_rad_s[1], NT, PLOT_DASHED, 4};
}

static void test_two_panel_svg(void **state)
{
	(void)state;
	struct plot_chart c;
	struct rs_error err = {0};
	chart_two_panels(&c);
	/* PLplot prints its warnings on stderr: there must be none */
	fflush(stderr);
	int saved = dup(2), fd = open(path_in("stderr.txt"), O_WRONLY | O_CREAT | O_TRUNC, 0600);
	assert_true(saved >= 0 && fd >= 0);
	dup2(fd, 2);
	enum rs_status st = plot_chart_write(&c, path_in("trace.svg"), NULL, &err);
	fflush(stderr);
	dup2(saved, 2);
	close(saved);
	close(fd);
	assert_int_equal(st, RS_OK);
	size_t elen;
	char *e = slurp(path_in("stderr.txt"), &elen);
	if (elen)
		print_error("stderr: %s\n", e);
	assert_int_equal(elen, 0);
	free(e);
	assert_svg_header(path_in("trace.svg"));
	assert_well_formed(path_in("trace.svg"));
	char *text = svg_text(path_in("trace.svg"));
	const char *want[] = {"Rotor-out trace", "time (s)", "altitude (m)", "rotor speed (rad/s)", "Altitude",
			      "simulated", "reference", "measured", "rotor 1", "rotor 2 (failed)"};
	for (size_t i = 0; i < sizeof want / sizeof *want; i++) {
		if (!has_line(text, want[i]))
			print_error("missing text \"%s\"\n", want[i]);
		assert_true(has_line(text, want[i]));
	}
	free(text);
	assert_int_equal(count_files(), 2); /* the svg and stderr.txt: no temporary */
	remove_all();
}

/* The same chart twice in one process: a fresh PLplot stream each time. */
static void test_repeatable(void **state)
{
	(void)state;
	struct plot_chart c;
	struct rs_error err = {0};
	chart_two_panels(&c);
	assert_int_equal(plot_chart_write(&c, path_in("a.svg"), NULL, &err), RS_OK);
	assert_int_equal(plot_chart_write(&c, path_in("b.svg"), NULL, &err), RS_OK);
	size_t la, lb;
	char *a = slurp(path_in("a.svg"), &la), *b = slurp(path_in("b.svg"), &lb);
	assert_true(la > 1000);
	/* the svg driver numbers its clip paths across calls: compare sizes */
	assert_true(la + 64 > lb && lb + 64 > la);
	free(a);
	free(b);
	remove_all();
}

/* ---- CSV ---------------------------------------------------------------- */

struct want_row {
	const char *panel, *series;
	double x, y;
};

static void test_csv_rows(void **state)
{
	(void)state;
	struct plot_chart c;
	struct rs_error err = {0};
	chart_two_panels(&c);
	assert_int_equal(plot_chart_write(&c, NULL, path_in("trace.csv"), &err), RS_OK);
	assert_false(exists(path_in("trace.svg")));
	char *raw = slurp(path_in("trace.csv"), NULL);
	assert_memory_equal(raw, "panel,series,time (s),value\n", 28);
	free(raw);
	struct csvdb *t = csvdb_read(path_in("trace.csv"), &err);
	assert_non_null(t);
	assert_int_equal(csvdb_ncols(t), 4);
	/* finite points: 40 + 41 + 4 in panel 1, 41 + 40 in panel 2 */
	assert_int_equal(csvdb_rows(t), 40 + 41 + 4 + 41 + 40);
	int cp = csvdb_col(t, "panel", true, &err), cs = csvdb_col(t, "series", true, &err);
	int cx = csvdb_col(t, "time (s)", true, &err), cv = csvdb_col(t, "value", true, &err);
	assert_true(cp == 0 && cs == 1 && cx == 2 && cv == 3);
	size_t row = 0;
	for (int p = 0; p < c.npanels; p++)
		for (int k = 0; k < c.panel[p].nseries; k++) {
			const struct plot_series *s = &c.panel[p].series[k];
			for (size_t i = 0; i < s->n; i++) {
				if (!isfinite(s->y[i]))
					continue;
				double x, v;
				assert_string_equal(csvdb_str(t, row, cp), c.panel[p].ylabel);
				assert_string_equal(csvdb_str(t, row, cs), s->label);
				assert_int_equal(csvdb_double(t, row, cx, true, -1e9, 1e9, 0, &x, &err), RS_OK);
				assert_int_equal(csvdb_double(t, row, cv, true, -1e9, 1e9, 0, &v, &err), RS_OK);
				assert_close(x, s->x[i], 1e-8, 0);
				assert_close(v, s->y[i], 1e-8, 0);
				row++;
			}
		}
	assert_int_equal(row, csvdb_rows(t));
	/* no "nan" or "inf" anywhere */
	raw = slurp(path_in("trace.csv"), NULL);
	assert_null(strstr(raw, "nan"));
	assert_null(strstr(raw, "inf"));
	free(raw);
	csvdb_free(t);
	remove_all();
}

static const char awkward[] = "a,\"b\" & <c> #1";

static void test_awkward_labels(void **state)
{
	(void)state;
	struct plot_chart c;
	struct rs_error err = {0};
	double x[3] = {0, 1, 2}, y[3] = {1, 4, 9};
	plot_chart_init(&c);
	c.title = "T&C <b> #2 # end #";
	c.xlabel = "x, \"q\" (#)";
	c.npanels = 1;
	c.panel[0].ylabel = "y <m> & #s";
	c.panel[0].nseries = 1;
	c.panel[0].series[0] = (struct plot_series){awkward, x, y, 3, PLOT_LINE, 5};
	assert_int_equal(plot_chart_write(&c, path_in("odd.svg"), path_in("odd.csv"), &err), RS_OK);
	assert_well_formed(path_in("odd.svg"));
	char *text = svg_text(path_in("odd.svg"));
	assert_true(has_line(text, awkward));
	assert_true(has_line(text, c.title));
	assert_true(has_line(text, c.xlabel));
	assert_true(has_line(text, c.panel[0].ylabel));
	free(text);
	char *raw = slurp(path_in("odd.csv"), NULL);
	assert_non_null(strstr(raw, "panel,series,\"x, \"\"q\"\" (#)\",value\n"));
	assert_non_null(strstr(raw, "y <m> & #s,\"a,\"\"b\"\" & <c> #1\",1,4\n"));
	free(raw);
	struct csvdb *t = csvdb_read(path_in("odd.csv"), &err);
	assert_non_null(t);
	assert_int_equal(csvdb_rows(t), 3);
	assert_string_equal(csvdb_colname(t, 2), c.xlabel);
	assert_string_equal(csvdb_str(t, 2, 1), awkward);
	assert_string_equal(csvdb_str(t, 2, 3), "9");
	csvdb_free(t);
	remove_all();
}

/* ---- ranges and empty panels ------------------------------------------- */

static void test_ranges_and_empty_panels(void **state)
{
	(void)state;
	struct plot_chart c;
	struct rs_error err = {0};
	double x[5] = {50, 60, 70, 80, 100}, y[5] = {2, 4, 6, 8, 10}, flat[5] = {5, 5, 5, 5, 5};
	double nan5[5] = {NAN, NAN, NAN, NAN, NAN};
	plot_chart_init(&c);
	c.xlabel = "throttle (%)";
	c.npanels = 4;
	c.width_px = 640;
	c.height_px = 900;
	c.panel[0].ylabel = "thrust (N)";
	c.panel[0].nseries = 1;
	c.panel[0].series[0] = (struct plot_series){NULL, x, y, 5, PLOT_LINE, 0};
	c.panel[1].ylabel = "voltage (V)";
	c.panel[1].nseries = 1;
	c.panel[1].series[0] = (struct plot_series){"", x, flat, 5, PLOT_MARKERS, 1};
	c.panel[2].ylabel = "current (A)";
	c.panel[2].nseries = 1;
	c.panel[2].series[0] = (struct plot_series){"none", x, nan5, 5, PLOT_LINE, 2};
	c.panel[3].ylabel = "power (W)";
	c.panel[3].nseries = 1;
	c.panel[3].series[0] = (struct plot_series){"empty", NULL, NULL, 0, PLOT_LINE, 3};
	assert_int_equal(plot_chart_write(&c, path_in("r.svg"), path_in("r.csv"), &err), RS_OK);
	char *text = svg_text(path_in("r.svg"));
	/* thrust 2..10 N reaches 0 (2 is within 30 % of the span from 0) */
	assert_true(has_line(text, "0"));
	assert_true(has_line(text, "10"));
	assert_false(has_line(text, "-2"));
	/* throttle 50..100 % does not (50 is not near 0): no tick at 0 or 20 */
	assert_true(has_line(text, "50"));
	assert_true(has_line(text, "100"));
	assert_false(has_line(text, "20"));
	/* the flat 5 V series: 4.5 .. 5.5 */
	assert_true(has_line(text, "5.0"));
	/* the two empty panels say so */
	int notes = 0;
	for (const char *p = text; (p = strstr(p, "no data\n")); p++)
		notes++;
	assert_int_equal(notes, 2);
	/* no legend: the labels were NULL or "" in panels 1 and 2, panels 3, 4 have one */
	assert_true(has_line(text, "none"));
	free(text);
	/* the csv holds the 10 finite points only */
	struct csvdb *t = csvdb_read(path_in("r.csv"), &err);
	assert_non_null(t);
	assert_int_equal(csvdb_rows(t), 10);
	csvdb_free(t);
	remove_all();
}

/* ---- bars --------------------------------------------------------------- */

static void test_bars(void **state)
{
	(void)state;
	struct rs_error err = {0};
	const char *labels[] = {"battery", "motors (4)", "frame, arms", "props & <nuts>"};
	double kg[] = {0.62, 0.34, 0.25, 0.06};
	assert_int_equal(plot_bars_write("Mass budget", "mass (kg)", labels, kg, 4, "%.3f kg", path_in("m.svg"),
					 path_in("m.csv"), &err),
			 RS_OK);
	assert_svg_header(path_in("m.svg"));
	assert_well_formed(path_in("m.svg"));
	char *text = svg_text(path_in("m.svg"));
	for (int i = 0; i < 4; i++)
		assert_true(has_line(text, labels[i]));
	assert_true(has_line(text, "0.620 kg"));
	assert_true(has_line(text, "0.060 kg"));
	assert_true(has_line(text, "mass (kg)"));
	assert_true(has_line(text, "Mass budget"));
	free(text);
	char *raw = slurp(path_in("m.csv"), NULL);
	assert_string_equal(raw, "label,mass (kg)\nbattery,0.62\nmotors (4),0.34\n\"frame, arms\",0.25\n"
				 "props & <nuts>,0.06\n");
	free(raw);
	/* no bars: axes and a note */
	assert_int_equal(plot_bars_write(NULL, "mass (kg)", NULL, NULL, 0, NULL, path_in("e.svg"), NULL, &err), RS_OK);
	text = svg_text(path_in("e.svg"));
	assert_true(has_line(text, "no data"));
	free(text);
	assert_int_equal(count_files(), 3);
	remove_all();
}

/* ---- bad input ---------------------------------------------------------- */

/* Every failure: the status, a message containing part, and no file. */
static void expect_chart_error(const struct plot_chart *c, const char *svg, const char *csv,
			       enum rs_status status, const char *part)
{
	struct rs_error err = {0};
	int before = count_files();
	enum rs_status st = plot_chart_write(c, svg, csv, &err);
	if (st != status || !strstr(err.msg, part))
		print_error("status %d, message \"%s\", expected %d and \"%s\"\n", st, err.msg, status, part);
	assert_int_equal(st, status);
	assert_non_null(strstr(err.msg, part));
	assert_int_equal(count_files(), before);
}

static void test_bad_chart(void **state)
{
	(void)state;
	struct plot_chart c;
	const char *svg = path_in("bad.svg"), *csv = path_in("bad.csv");
	chart_two_panels(&c);
	c.panel[1].series[0].x = NULL;
	expect_chart_error(&c, svg, csv, RS_EINVAL, "panel 2 series 1: x is NULL");
	chart_two_panels(&c);
	c.panel[0].series[2].y = NULL;
	expect_chart_error(&c, svg, NULL, RS_EINVAL, "panel 1 series 3: y is NULL");
	chart_two_panels(&c);
	c.npanels = 0;
	expect_chart_error(&c, svg, csv, RS_EINVAL, "npanels 0");
	c.npanels = PLOT_MAX_PANELS + 1;
	expect_chart_error(&c, svg, csv, RS_EINVAL, "npanels 5");
	chart_two_panels(&c);
	c.panel[0].series[1].color = PLOT_MAX_SERIES;
	expect_chart_error(&c, svg, csv, RS_EINVAL, "colour 16 is outside 0..15");
	c.panel[0].series[1].color = -1;
	expect_chart_error(&c, svg, csv, RS_EINVAL, "colour -1");
	chart_two_panels(&c);
	c.panel[0].series[0].style = (enum plot_style)7;
	expect_chart_error(&c, svg, csv, RS_EINVAL, "unknown style 7");
	chart_two_panels(&c);
	c.panel[1].nseries = PLOT_MAX_SERIES + 1;
	expect_chart_error(&c, svg, csv, RS_EINVAL, "nseries 17");
	chart_two_panels(&c);
	c.xmin = 5;
	c.xmax = 5;
	expect_chart_error(&c, svg, csv, RS_EINVAL, "x range [5, 5] is empty");
	chart_two_panels(&c);
	c.panel[1].ymax = INFINITY;
	expect_chart_error(&c, svg, csv, RS_EINVAL, "range is infinite");
	chart_two_panels(&c);
	c.width_px = 20;
	c.height_px = 20;
	expect_chart_error(&c, svg, csv, RS_EINVAL, "size 20 x 20 px");
	chart_two_panels(&c);
	c.xlabel = NULL;
	expect_chart_error(&c, svg, csv, RS_EINVAL, "no xlabel");
	chart_two_panels(&c);
	c.panel[1].ylabel = "";
	expect_chart_error(&c, svg, csv, RS_EINVAL, "panel 2 has no ylabel");
	chart_two_panels(&c);
	c.panel[0].series[0].label = "line\nbreak";
	expect_chart_error(&c, svg, csv, RS_EINVAL, "control character");
	c.panel[0].series[0].label = "bad \xC3(";
	expect_chart_error(&c, svg, csv, RS_EINVAL, "not valid UTF-8");
	chart_two_panels(&c);
	expect_chart_error(NULL, svg, csv, RS_EINVAL, "no chart");
	expect_chart_error(&c, svg, svg, RS_EINVAL, "same path");
	expect_chart_error(&c, "", NULL, RS_EINVAL, "empty output path");
	/* a folder that does not exist: neither file appears */
	expect_chart_error(&c, svg, "/nonexistent-rs-dir/x.csv", RS_EIO, "/nonexistent-rs-dir/x.csv");
	expect_chart_error(&c, "/nonexistent-rs-dir/x.svg", csv, RS_EIO, "/nonexistent-rs-dir/x.svg");
	assert_false(exists(svg));
	assert_false(exists(csv));
	/* nothing to write and nothing to draw is fine */
	plot_chart_init(&c);
	c.xlabel = "x (m)";
	c.npanels = 1;
	c.panel[0].ylabel = "y (m)";
	struct rs_error err;
	assert_int_equal(plot_chart_write(&c, NULL, NULL, &err), RS_OK);
	assert_int_equal(count_files(), 0);
}

/* A failed call leaves the old file as it was. */
static void test_old_file_kept(void **state)
{
	(void)state;
	struct plot_chart c;
	struct rs_error err;
	FILE *f = fopen(path_in("keep.svg"), "w");
	assert_non_null(f);
	fputs("old", f);
	fclose(f);
	chart_two_panels(&c);
	c.panel[0].series[0].color = 99;
	assert_int_equal(plot_chart_write(&c, path_in("keep.svg"), NULL, &err), RS_EINVAL);
	char *s = slurp(path_in("keep.svg"), NULL);
	assert_string_equal(s, "old");
	free(s);
	assert_int_equal(count_files(), 1);
	remove_all();
}

static void test_bad_bars(void **state)
{
	(void)state;
	struct rs_error err = {0};
	const char *labels[] = {"a", "b"};
	const char *nulls[] = {"a", NULL};
	double v[] = {1, 2}, bad[] = {1, NAN};
	const char *svg = path_in("b.svg"), *csv = path_in("b.csv");
	struct {
		const char *xlabel, *const *labels;
		const double *values;
		const char *fmt, *svg, *csv;
		enum rs_status st;
		const char *part;
	} cases[] = {
		{"m (kg)", NULL, v, "%.2f", svg, csv, RS_EINVAL, "labels is NULL"},
		{"m (kg)", labels, NULL, "%.2f", svg, csv, RS_EINVAL, "values is NULL"},
		{"m (kg)", nulls, v, "%.2f", svg, csv, RS_EINVAL, "bar 2 label is NULL"},
		{"m (kg)", labels, bad, "%.2f", svg, csv, RS_EINVAL, "bar 2 (\"b\"): value is not finite"},
		{"m (kg)", labels, v, "%s", svg, csv, RS_EINVAL, "value format \"%s\""},
		{"m (kg)", labels, v, "%d", svg, csv, RS_EINVAL, "value format"},
		{"m (kg)", labels, v, "%f %f", svg, csv, RS_EINVAL, "value format"},
		{"m (kg)", labels, v, "%*f", svg, csv, RS_EINVAL, "value format"},
		{"m (kg)", labels, v, "kg", svg, csv, RS_EINVAL, "value format"},
		{NULL, labels, v, "%.2f", svg, csv, RS_EINVAL, "no xlabel"},
		{"m (kg)", labels, v, "%.2f", "/nonexistent-rs-dir/b.svg", csv, RS_EIO, "nonexistent-rs-dir"},
	};
	for (size_t i = 0; i < sizeof cases / sizeof *cases; i++) {
		enum rs_status st = plot_bars_write("t", cases[i].xlabel, cases[i].labels, cases[i].values, 2,
						    cases[i].fmt, cases[i].svg, cases[i].csv, &err);
		if (st != cases[i].st || !strstr(err.msg, cases[i].part))
			print_error("case %zu: status %d, message \"%s\"\n", i, st, err.msg);
		assert_int_equal(st, cases[i].st);
		assert_non_null(strstr(err.msg, cases[i].part));
		assert_int_equal(count_files(), 0);
	}
	/* "%%" and flags are fine */
	assert_int_equal(plot_bars_write("t", "share (%)", labels, v, 2, "%+5.1f %%", svg, NULL, &err), RS_OK);
	char *text = svg_text(svg);
	assert_true(has_line(text, " +2.0 %"));
	free(text);
	remove_all();
}

int main(void)
{
	assert_non_null(mkdtemp(dir));
	const struct CMUnitTest tests[] = {
		cmocka_unit_test(test_two_panel_svg),
		cmocka_unit_test(test_repeatable),
		cmocka_unit_test(test_csv_rows),
		cmocka_unit_test(test_awkward_labels),
		cmocka_unit_test(test_ranges_and_empty_panels),
		cmocka_unit_test(test_bars),
		cmocka_unit_test(test_bad_chart),
		cmocka_unit_test(test_old_file_kept),
		cmocka_unit_test(test_bad_bars),
	};
	int rc = cmocka_run_group_tests(tests, NULL, NULL);
	char cmd[600];
	snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
	if (system(cmd) != 0)
		rc = 1;
	return rc;
}
