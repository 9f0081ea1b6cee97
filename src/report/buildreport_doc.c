/* buildreport_doc.c: the document writer of the build report: one call writes the
 * same heading, paragraph, list, table, figure or code block into
 * report.md and index.html, each escaped for its format; the two files
 * opened and closed together, and a whole text file written. */
#include "buildreport.h"

#include <errno.h>
#include <limits.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "buildreport_impl.h"
#include "utf8.h"

/* The byte length of the valid UTF-8 character at s that is not a control
 * character (tab and newline allowed), or 0. */
static size_t text_char(const unsigned char *s)
{
	if (s[0] < 0x80)
		return (s[0] >= 0x20 && s[0] != 0x7F) || s[0] == '\t' || s[0] == '\n' ? 1 : 0;
	return utf8_char_len(s);
}

/* Text from data files and the command line, escaped for XHTML; a byte that
 * is not valid UTF-8 or a control character becomes U+FFFD. */
void br_html_text(FILE *f, const char *s)
{
	for (const unsigned char *p = (const unsigned char *)s; *p;) {
		size_t k = text_char(p);
		if (!k) {
			fputs("\xEF\xBF\xBD", f);
			p++;
			continue;
		}
		switch (*p) {
		case '&': fputs("&amp;", f); break;
		case '<': fputs("&lt;", f); break;
		case '>': fputs("&gt;", f); break;
		case '"': fputs("&quot;", f); break;
		default: fwrite(p, 1, k, f);
		}
		p += k;
	}
}

static bool is_alnum(unsigned char c)
{
	return (c >= '0' && c <= '9') || (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c >= 0x80;
}

/* The same for Markdown. Text from data files and the command line must not
 * turn into emphasis, links, HTML or entities: \ ` * [ ] < are escaped, a
 * '_' where it could open or close emphasis (not inside a word such as
 * apce_11x5.5), a '&' that could start an entity. A byte that is not valid
 * UTF-8 or a control character becomes U+FFFD (in code too: the file is
 * text). */
void br_md_text(FILE *f, const char *s, enum md_mode mode)
{
	const unsigned char *start = (const unsigned char *)s;
	for (const unsigned char *p = start; *p;) {
		size_t k = text_char(p);
		unsigned char c = *p, prev = p > start ? p[-1] : ' ', next = k ? p[k] : 0;
		if (!k)
			fputs("\xEF\xBF\xBD", f);
		else if (mode == MD_CODE && c == '\n')
			fputs("\n    ", f);
		else if (mode == MD_CELL && c == '\n')
			fputc(' ', f);
		else if (mode != MD_CODE &&
			 (strchr("\\`*[]<", c) || (mode == MD_CELL && c == '|') ||
			  (c == '_' && !(is_alnum(prev) && is_alnum(next))) ||
			  (c == '&' && (is_alnum(next) || next == '#'))))
			fprintf(f, "\\%c", c);
		else
			fwrite(p, 1, k, f);
		p += k ? k : 1;
	}
}

static void vfmt(char *buf, size_t n, const char *fmt, va_list ap)
{
	vsnprintf(buf, n, fmt, ap);
}

void br_doc_h(struct doc *d, int level, const char *id, const char *fmt, ...)
{
	char buf[512];
	va_list ap;
	va_start(ap, fmt);
	vfmt(buf, sizeof buf, fmt, ap);
	va_end(ap);
	fprintf(d->md, "\n%.*s ", level, "######");
	br_md_text(d->md, buf, MD_TEXT);
	fputs("\n\n", d->md);
	fprintf(d->html, "<h%d id=\"%s\">", level, id);
	br_html_text(d->html, buf);
	fprintf(d->html, "</h%d>\n", level);
}

void br_doc_p(struct doc *d, const char *cls, const char *fmt, ...)
{
	char buf[4096];
	va_list ap;
	va_start(ap, fmt);
	vfmt(buf, sizeof buf, fmt, ap);
	va_end(ap);
	if (cls && !strcmp(cls, "alert"))
		fputs("> **", d->md);
	br_md_text(d->md, buf, MD_TEXT);
	if (cls && !strcmp(cls, "alert"))
		fputs("**", d->md);
	fputs("\n\n", d->md);
	if (cls)
		fprintf(d->html, "<p class=\"%s\">", cls);
	else
		fputs("<p>", d->html);
	br_html_text(d->html, buf);
	fputs("</p>\n", d->html);
}

void br_doc_list(struct doc *d, bool open)
{
	fputs(open ? "<ul>\n" : "</ul>\n", d->html);
	if (!open)
		fputc('\n', d->md);
}

void br_doc_item(struct doc *d, const char *fmt, ...)
{
	char buf[4096];
	va_list ap;
	va_start(ap, fmt);
	vfmt(buf, sizeof buf, fmt, ap);
	va_end(ap);
	fputs("- ", d->md);
	br_md_text(d->md, buf, MD_TEXT);
	fputc('\n', d->md);
	fputs("<li>", d->html);
	br_html_text(d->html, buf);
	fputs("</li>\n", d->html);
}

/* align: one letter per column, 'l' or 'r'. */
void br_doc_table(struct doc *d, const char *cls, const char *align, const char *const *head)
{
	int n = (int)strlen(align);
	fputc('|', d->md);
	for (int i = 0; i < n; i++) {
		fputc(' ', d->md);
		br_md_text(d->md, head[i], MD_CELL);
		fputs(" |", d->md);
	}
	fputs("\n|", d->md);
	for (int i = 0; i < n; i++)
		fputs(align[i] == 'r' ? "---:|" : "---|", d->md);
	fputc('\n', d->md);
	fprintf(d->html, "<table class=\"%s\">\n<thead><tr>", cls ? cls : "data");
	for (int i = 0; i < n; i++) {
		fprintf(d->html, "<th class=\"%s\">", align[i] == 'r' ? "r" : "l");
		br_html_text(d->html, head[i]);
		fputs("</th>", d->html);
	}
	fputs("</tr></thead>\n<tbody>\n", d->html);
}

/* A table row; where hrefs (may be NULL) gives a target, the cell's text
 * links to it. */
void br_doc_row_links(struct doc *d, const char *align, const char *const *cells, const char *const *hrefs)
{
	int n = (int)strlen(align);
	fputc('|', d->md);
	fputs("<tr>", d->html);
	for (int i = 0; i < n; i++) {
		const char *href = hrefs ? hrefs[i] : NULL;
		fputs(href ? " [" : " ", d->md);
		br_md_text(d->md, cells[i], MD_CELL);
		if (href) {
			fputs("](", d->md);
			br_md_text(d->md, href, MD_CELL);
			fputc(')', d->md);
		}
		fputs(" |", d->md);
		fprintf(d->html, "<td class=\"%s\">", align[i] == 'r' ? "r" : "l");
		if (href) {
			fputs("<a href=\"", d->html);
			br_html_text(d->html, href);
			fputs("\">", d->html);
		}
		br_html_text(d->html, cells[i]);
		fputs(href ? "</a></td>" : "</td>", d->html);
	}
	fputc('\n', d->md);
	fputs("</tr>\n", d->html);
}

void br_doc_row(struct doc *d, const char *align, const char *const *cells)
{
	br_doc_row_links(d, align, cells, NULL);
}

void br_doc_table_end(struct doc *d)
{
	fputc('\n', d->md);
	fputs("</tbody>\n</table>\n", d->html);
}

void br_doc_figure(struct doc *d, const char *base, const char *caption)
{
	fputs("![", d->md);
	br_md_text(d->md, caption, MD_CELL);
	fprintf(d->md, "](plots/%s.svg)\n\n*", base);
	br_md_text(d->md, caption, MD_CELL);
	fprintf(d->md, "* (data: [data/%s.csv](data/%s.csv))\n\n", base, base);
	fprintf(d->html, "<figure><img src=\"plots/%s.svg\" alt=\"", base);
	br_html_text(d->html, caption);
	fputs("\"/><figcaption>", d->html);
	br_html_text(d->html, caption);
	fprintf(d->html, " (data: <a href=\"data/%s.csv\">%s.csv</a>)</figcaption></figure>\n", base, base);
}

/* text has nothing that the report must show as U+FFFD. */
static bool shown_exactly(const char *text)
{
	for (const unsigned char *p = (const unsigned char *)text; *p;) {
		size_t k = text_char(p);
		if (!k)
			return false;
		p += k;
	}
	return true;
}

/* A command: as code, with a note when it cannot be shown byte for byte. */
void br_doc_code(struct doc *d, const char *text)
{
	if (!shown_exactly(text))
		br_doc_p(d, "note", "The command holds bytes that are not printable UTF-8 text; they are shown as U+FFFD "
				    "below, so the line does not reproduce the report as it stands.");
	fputs("    ", d->md);
	br_md_text(d->md, text, MD_CODE);
	fputs("\n\n", d->md);
	fputs("<pre>", d->html);
	br_html_text(d->html, text);
	fputs("</pre>\n", d->html);
}

enum rs_status br_write_text_file(const char *path, const char *data, size_t len, struct rs_error *err)
{
	FILE *f = fopen(path, "w");
	if (!f)
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
	size_t w = fwrite(data, 1, len, f);
	if (fclose(f) != 0 || w != len)
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
	return RS_OK;
}

static const char css[] =
	"body{font-family:'DejaVu Sans',Helvetica,Arial,sans-serif;color:#222;background:#fff;max-width:1100px;"
	"margin:2em auto;padding:0 1em;line-height:1.45}"
	"h1{font-size:1.7em;margin-bottom:.2em}h2{border-bottom:2px solid #0072B2;padding-bottom:.2em;margin-top:2em}"
	"h3{margin-top:1.6em;color:#333}"
	"table{border-collapse:collapse;margin:1em 0;font-size:.92em}"
	"th,td{border:1px solid #ccc;padding:.3em .6em;vertical-align:top}th{background:#f0f4f8}"
	"td.r,th.r{text-align:right;font-variant-numeric:tabular-nums}"
	"table.card{font-size:1em;border:2px solid #0072B2}table.card th{background:#dcebf7}"
	"figure{margin:1.2em 0}figure img{max-width:100%;height:auto;border:1px solid #ddd}"
	"figcaption{font-size:.9em;color:#444;margin-top:.3em}"
	"p.alert{background:#fde8e0;border-left:5px solid #D55E00;padding:.6em .8em;font-weight:bold}"
	"p.note{background:#f4f4f4;border-left:5px solid #999;padding:.5em .8em}"
	"p.small{font-size:.88em;color:#444}pre{background:#f6f6f6;padding:.7em;overflow-x:auto;white-space:pre-wrap}"
	"nav ul{columns:2;font-size:.95em}";

static void html_open(FILE *f, const char *title)
{
	fputs("<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\n"
	      "<meta charset=\"utf-8\"/>\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\n<title>",
	      f);
	br_html_text(f, title);
	fprintf(f, "</title>\n<style>%s</style>\n</head>\n<body>\n", css);
}

static void html_close(FILE *f)
{
	fputs("</body>\n</html>\n", f);
}

/* Open dir/report.md and dir/index.html and write their headings. */
enum rs_status br_doc_open(struct doc *d, const char *dir, const char *title, struct rs_error *err)
{
	char path[PATH_MAX + 32];
	snprintf(path, sizeof path, "%s/report.md", dir);
	if (!(d->md = fopen(path, "w")))
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
	snprintf(path, sizeof path, "%s/index.html", dir);
	if (!(d->html = fopen(path, "w")))
		return rs_error_set(err, RS_EIO, path, 0, 0, "cannot write: %s", strerror(errno));
	html_open(d->html, title);
	fputs("# ", d->md);
	br_md_text(d->md, title, MD_TEXT);
	fputs("\n", d->md);
	fputs("<h1 id=\"top\">", d->html);
	br_html_text(d->html, title);
	fputs("</h1>\n", d->html);
	return RS_OK;
}

/* Close both (the HTML closed first); st, or the first write error. */
enum rs_status br_doc_close(struct doc *d, const char *dir, enum rs_status st, struct rs_error *err)
{
	if (d->html && st == RS_OK)
		html_close(d->html);
	if (d->md && (ferror(d->md) | (fclose(d->md) != 0)) && st == RS_OK)
		st = rs_error_set(err, RS_EIO, dir, 0, 0, "cannot write report.md: %s", strerror(errno));
	if (d->html && (ferror(d->html) | (fclose(d->html) != 0)) && st == RS_OK)
		st = rs_error_set(err, RS_EIO, dir, 0, 0, "cannot write index.html: %s", strerror(errno));
	d->md = d->html = NULL;
	return st;
}
