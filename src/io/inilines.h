/* inilines.h: the line reader behind inih for rotorsizer's INI files.
 *
 * inih reads through a caller's fgets-like function into a fixed buffer
 * (INI_MAX_LINE bytes in the system library) and silently splits a longer
 * line, whose tail it then parses as a line of its own: `name = <200
 * characters>payload = 9kg` would set the payload. This reader stops the
 * parse at such a line and says so, counts lines exactly (also a last line
 * without a newline), keeps the line for error columns, and remembers the
 * keys seen so that a repeated key (or an indented continuation line, which
 * inih hands over as the same key again) is refused instead of winning.
 *
 * Use: struct ini_lines l; ini_lines_init(&l, file); ini_parse_stream(
 * ini_lines_read, &l, handler, user); then ini_lines_check() for the
 * reader's own errors. A caller-owned value; nothing to free.
 */
#ifndef RS_INILINES_H
#define RS_INILINES_H

#include <stdbool.h>
#include <stdio.h>

#include "error.h"

#define INI_LINES_MAX_KEYS 64
#define INI_LINES_TEXT 512

struct ini_lines {
	FILE *file;
	int line;            /* 1-based number of the line being parsed */
	bool at_start;       /* the next read starts a new line */
	int too_long;        /* the number of a line that did not fit, or 0 */
	int limit;           /* the longest line inih takes, in characters */
	char text[INI_LINES_TEXT]; /* the line being parsed, without its newline */
	int nkeys;
	char keys[INI_LINES_MAX_KEYS][96]; /* "section\nname" of each key seen */
	int key_line[INI_LINES_MAX_KEYS];
};

void ini_lines_init(struct ini_lines *l, FILE *file);
/* inih's reader (ini_reader): fgets into str, ending the parse at a line
 * longer than num - 2 characters. */
char *ini_lines_read(char *str, int num, void *stream);
/* After ini_parse_stream: RS_OK, or the error of a line that was too long. */
enum rs_status ini_lines_check(const struct ini_lines *l, const char *path, struct rs_error *err);
/* 1-based column of text in the current line at or after the first '=' or
 * ':' (value) or from its start (key); 0 when not found. */
int ini_lines_column(const struct ini_lines *l, const char *text, bool value);
/* Record key name of section on the current line: RS_OK when it is new;
 * else an error "file:line:col: duplicate key" naming the first line. */
enum rs_status ini_lines_key(struct ini_lines *l, const char *section, const char *name, const char *path,
			     struct rs_error *err);

#endif
