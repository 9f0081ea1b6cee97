/* accuracy.c: the shipped error band of the drive model (accuracy.h). */
#include "accuracy.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "csvdb.h"

void accuracy_band(double mean, double rms, char *buf, size_t n)
{
	double m = 100 * mean;
	if (fabs(m) < 0.5)
		m = 0; /* no "-0 %" */
	snprintf(buf, n, "%+.0f %% mean, %.0f %% RMS", m, 100 * rms);
}

enum rs_status accuracy_load(const char *path, struct rs_accuracy *out, struct rs_error *err)
{
	enum rs_status st = RS_OK;
	memset(out, 0, sizeof *out);
	out->power_rms = out->power_mean = out->thrust_rms = out->thrust_mean = NAN;
	if (access(path, R_OK) != 0)
		return RS_OK;
	struct csvdb *t = csvdb_read(path, err);
	if (!t)
		return err ? err->status : RS_EIO;
	int c_fig = csvdb_col(t, "figure", true, err);
	int c_rms = c_fig < 0 ? -1 : csvdb_col(t, "rms_loo", true, err);
	int c_mean = c_rms < 0 ? -1 : csvdb_col(t, "mean_loo", true, err);
	int c_n = c_mean < 0 ? -1 : csvdb_col(t, "n_loo", true, err);
	int c_tab = c_n < 0 ? -1 : csvdb_col(t, "tables", true, err);
	if (c_tab < 0) {
		st = err ? err->status : RS_EINVAL;
		goto done;
	}
	int found = 0;
	for (size_t i = 0; i < csvdb_rows(t); i++) {
		const char *fig = csvdb_str(t, i, c_fig);
		double *rms = NULL, *mean = NULL;
		if (strcmp(fig, "power_at_thrust") == 0)
			rms = &out->power_rms, mean = &out->power_mean;
		else if (strcmp(fig, "thrust_at_full_throttle") == 0)
			rms = &out->thrust_rms, mean = &out->thrust_mean;
		else
			continue;
		long n, tabs;
		if ((st = csvdb_double(t, i, c_rms, true, 0, 10, NAN, rms, err)) ||
		    (st = csvdb_double(t, i, c_mean, true, -10, 10, NAN, mean, err)) ||
		    (st = csvdb_int(t, i, c_n, true, 0, 10000000, 0, &n, err)) ||
		    (st = csvdb_int(t, i, c_tab, true, 0, 100000, 0, &tabs, err)))
			goto done;
		if (rms == &out->power_rms) {
			out->rows = (size_t)n;
			out->tables = (size_t)tabs;
		}
		found++;
	}
	if (found != 2) {
		st = rs_error_set(err, RS_EINVAL, path, 0, 0,
				  "needs the figures 'power_at_thrust' and 'thrust_at_full_throttle'");
		goto done;
	}
	out->known = true;
	snprintf(out->source, sizeof out->source,
		 "rotorsizer validate stand: %zu rows of %zu KDE Direct test tables, leave-one-out",
		 out->rows, out->tables);
done:
	csvdb_free(t);
	return st;
}
