/* jsonout.c: numbers in the JSON outputs, and a document written as one line (jsonout.h). */
#include "jsonout.h"

#include <math.h>

void rs_json_num(cJSON *o, const char *key, double v)
{
	if (isfinite(v))
		cJSON_AddNumberToObject(o, key, v);
	else
		cJSON_AddNullToObject(o, key);
}

enum rs_status rs_json_write_line(FILE *out, const cJSON *root, const char *what, struct rs_error *err)
{
	char *text = cJSON_PrintUnformatted(root);
	enum rs_status st = RS_OK;
	if (!text)
		return rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
	if (fprintf(out, "%s\n", text) < 0)
		st = rs_error_set(err, RS_EIO, NULL, 0, 0, "cannot write %s", what);
	cJSON_free(text);
	return st;
}
