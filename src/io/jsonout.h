/* jsonout.h: numbers in the JSON outputs, and a document written as one
 * line. A value that is not finite (a case without a solution, a quantity
 * that does not apply) is written as null, never as NaN. */
#ifndef RS_JSONOUT_H
#define RS_JSONOUT_H

#include <cjson/cJSON.h>
#include <stdio.h>

#include "error.h"

/* Add key: v to the object o, or key: null when v is not finite. */
void rs_json_num(cJSON *o, const char *key, double v);

/* root unformatted as one line of out: RS_ENOMEM when it cannot be printed,
 * RS_EIO ("cannot write WHAT") when the line cannot be written. root stays
 * the caller's. */
enum rs_status rs_json_write_line(FILE *out, const cJSON *root, const char *what, struct rs_error *err);

#endif
