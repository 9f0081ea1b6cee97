/* jsonout.h: numbers in the JSON outputs. A value that is not finite (a
 * case without a solution, a quantity that does not apply) is written as
 * null, never as NaN. */
#ifndef RS_JSONOUT_H
#define RS_JSONOUT_H

#include <cjson/cJSON.h>

/* Add key: v to the object o, or key: null when v is not finite. */
void rs_json_num(cJSON *o, const char *key, double v);

#endif
