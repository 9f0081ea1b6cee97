/* jsonout.c: numbers in the JSON outputs (jsonout.h). */
#include "jsonout.h"

#include <math.h>

void rs_json_num(cJSON *o, const char *key, double v)
{
	if (isfinite(v))
		cJSON_AddNumberToObject(o, key, v);
	else
		cJSON_AddNullToObject(o, key);
}
