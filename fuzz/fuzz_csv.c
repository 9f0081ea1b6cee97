/* fuzz_csv.c: every CSV database loader on arbitrary bytes. The first byte
 * picks the loader; the rest is the file. A loader must either return a
 * table or fail with a message: never crash, hang or leak. The text is read
 * from memory (motor_parse, prop_parse, planet_parse, frame_parse and
 * csvdb_parse: the loaders' own code on the bytes a file would hold); the
 * battery loader, which has no such entry yet, reads a scratch file. */
#include "battery.h"
#include "csvdb.h"
#include "frame.h"
#include "fuzz_util.h"
#include "motor.h"
#include "planet.h"
#include "prop.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
	static char path[128];
	if (size < 1)
		return 0;
	const char *text = (const char *)data + 1;
	size_t len = size - 1;
	struct rs_error err;
	size_t n = 0;
	void *p = NULL;
	switch (data[0] % 6) {
	case 0: p = motor_parse("motors.csv", text, len, &n, &err); break;
	case 1: p = prop_parse("propellers.csv", text, len, &n, &err); break;
	case 2:
		if (!path[0])
			snprintf(path, sizeof path, "%s/in.csv", fuzz_dir());
		fuzz_write(path, data + 1, len);
		p = battery_load(path, &n, &err);
		break;
	case 3: p = planet_parse("planets.csv", text, len, &n, &err); break;
	case 4: p = frame_parse("frames.csv", text, len, &n, &err); break;
	default: {
		/* the typed getters on every field */
		struct csvdb *t = csvdb_parse("in.csv", text, len, &err);
		if (t) {
			for (size_t r = 0; r < csvdb_rows(t); r++)
				for (int c = 0; c < (int)csvdb_ncols(t); c++) {
					double v;
					long k;
					char buf[16];
					csvdb_double(t, r, c, false, -1e9, 1e9, 0, &v, &err);
					csvdb_int(t, r, c, true, -5, 5, 0, &k, &err);
					csvdb_text(t, r, c, false, buf, sizeof buf, &err);
				}
			if (csvdb_ncols(t))
				csvdb_unique(t, 0, &err);
			csvdb_free(t);
		}
	}
	}
	free(p);
	return 0;
}
