/* fuzz_csv.c: every CSV database loader on arbitrary bytes. The first byte
 * picks the loader; the rest is the file. A loader must either return a
 * table or fail with a message: never crash, hang or leak. The loaders take
 * a path, so their input goes through a scratch file; the typed getters
 * read the table parsed from memory (csvdb_parse, what csvdb_read runs on
 * the file's bytes). */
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
	if (!path[0])
		snprintf(path, sizeof path, "%s/in.csv", fuzz_dir());
	struct rs_error err;
	size_t n = 0;
	void *p = NULL;
	if (data[0] % 6 < 5)
		fuzz_write(path, data + 1, size - 1);
	switch (data[0] % 6) {
	case 0: p = motor_load(path, &n, &err); break;
	case 1: p = prop_load(path, &n, &err); break;
	case 2: p = battery_load(path, &n, &err); break;
	case 3: p = planet_load(path, &n, &err); break;
	case 4: p = frame_load(path, &n, &err); break;
	default: {
		/* the typed getters on every field */
		struct csvdb *t = csvdb_parse("in.csv", (const char *)data + 1, size - 1, &err);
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
