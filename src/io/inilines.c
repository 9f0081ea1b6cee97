/* inilines.c: the INI line reader (inilines.h). */
#include "inilines.h"

#include <string.h>

void ini_lines_init(struct ini_lines *l, FILE *file)
{
	memset(l, 0, sizeof *l);
	l->file = file;
	l->at_start = true;
}

char *ini_lines_read(char *str, int num, void *stream)
{
	struct ini_lines *l = stream;
	char *s = fgets(str, num, l->file);
	if (!s)
		return NULL;
	if (l->at_start)
		l->line++;
	size_t len = strlen(s);
	bool whole = len > 0 && s[len - 1] == '\n';
	l->limit = num - 2;
	if (!whole && len + 1 >= (size_t)num && !feof(l->file)) {
		int c = fgetc(l->file); /* a line exactly num - 1 long ends here */
		if (c != '\n' && c != EOF) {
			l->too_long = l->line;
			return NULL;
		}
		whole = true;
	}
	l->at_start = whole;
	snprintf(l->text, sizeof l->text, "%.*s", (int)(whole && len && s[len - 1] == '\n' ? len - 1 : len), s);
	return s;
}

enum rs_status ini_lines_check(const struct ini_lines *l, const char *path, struct rs_error *err)
{
	if (l->too_long)
		return rs_error_set(err, RS_EINVAL, path, l->too_long, 0,
				    "line longer than %d characters (the INI reader's limit): shorten it",
				    l->limit);
	return RS_OK;
}

int ini_lines_column(const struct ini_lines *l, const char *text, bool value)
{
	const char *from = l->text;
	if (value) {
		const char *eq = strpbrk(l->text, "=:");
		if (!eq)
			return 0;
		from = eq + 1;
	}
	const char *at = *text ? strstr(from, text) : NULL;
	if (!at && value) { /* an empty value: the column after the separator */
		while (*from == ' ' || *from == '\t')
			from++;
		at = from;
	}
	return at ? (int)(at - l->text) + 1 : 0;
}

enum rs_status ini_lines_key(struct ini_lines *l, const char *section, const char *name, const char *path,
			     struct rs_error *err)
{
	char key[96];
	snprintf(key, sizeof key, "%s\n%s", section, name);
	for (int i = 0; i < l->nkeys; i++) {
		if (strcmp(l->keys[i], key) != 0)
			continue;
		/* inih hands an indented line over as more of the key before it */
		if (l->text[0] == ' ' || l->text[0] == '\t')
			return rs_error_set(err, RS_EINVAL, path, l->line, 1,
					    "an indented line continues the value of '%s' (line %d): "
					    "give each value on one line",
					    name, l->key_line[i]);
		return rs_error_set(err, RS_EINVAL, path, l->line, ini_lines_column(l, name, false),
				    "duplicate key '%s' (first on line %d)", name, l->key_line[i]);
	}
	if (l->nkeys < INI_LINES_MAX_KEYS) {
		snprintf(l->keys[l->nkeys], sizeof l->keys[l->nkeys], "%s", key);
		l->key_line[l->nkeys++] = l->line;
	}
	return RS_OK;
}
