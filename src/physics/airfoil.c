/* airfoil.c: section polars from data/airfoils (XFOIL, one file per Reynolds
 * number), looked up in angle of attack and Reynolds number.
 *
 * Rules (doc/prop-model.md gives the reasons):
 *  - alpha: linear interpolation between tabulated points (gaps bridged
 *    linearly), so tabulated points are reproduced exactly;
 *  - Re: linear in log(Re) between the two bracketing polars, each evaluated
 *    at alpha first; above the highest Re the highest polar is used; below the
 *    lowest the lowest polar, with cd optionally scaled by (Re_min/Re)^0.5
 *    (laminar skin friction, Blasius cf ~ Re^-1/2);
 *  - beyond the tabulated alpha range: Viterna-Corrigan extrapolation
 *    (Viterna & Corrigan, "Fixed pitch rotor performance of large horizontal
 *    axis wind turbines", NASA CP-2230, 1982) from the last tabulated point
 *    on each side up to +-90 deg, continuous in cl and cd there; from 90 to
 *    180 deg a flat plate, cl = cd_max/2 sin 2a, cd = cd_max sin^2 a + cd0 cos^2 a;
 *  - compressibility: Prandtl-Glauert, cl / sqrt(1 - M^2) with M capped at
 *    AIRFOIL_MACH_CAP (the polars are at Mach 0).
 */
#include "airfoil.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "csvdb.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#define DEG (M_PI / 180.0)

struct polar {
	double re;
	size_t n;
	double *alpha;          /* rad, strictly increasing */
	double *cl, *cd;
	double cl_alpha;        /* per rad, least squares over -4..6 deg */
	double alpha0;          /* zero-lift angle, rad */
	double cd0;             /* minimum cd */
	size_t khi;             /* last point used on the positive side (n - 1, or cl_max) */
	double alpha_clmax;     /* rad, angle of the largest cl at positive alpha */
	/* Viterna-Corrigan coefficients, positive and negative side */
	double a1p, a2p, b1p, b2p;
	double a1n, a2n, b1n, b2n;
};

struct airfoil {
	char id[64];
	size_t np;
	struct polar *p;        /* sorted by re */
	double *logre;
	double cd_max;
	enum airfoil_low_re low_re;
};

void airfoil_opts_default(struct airfoil_opts *o)
{
	o->cd_max = AIRFOIL_CD_MAX_DEFAULT;
	o->low_re = AIRFOIL_LOW_RE_CLAMP;
	o->viterna_start = AIRFOIL_VITERNA_LAST;
}

double airfoil_pg_factor(double mach)
{
	double m = fabs(mach);
	if (!(m < AIRFOIL_MACH_CAP))
		m = AIRFOIL_MACH_CAP;
	return 1.0 / sqrt(1.0 - m * m);
}

void airfoil_free(struct airfoil *af)
{
	if (!af)
		return;
	for (size_t i = 0; i < af->np; i++) {
		free(af->p[i].alpha);
		free(af->p[i].cl);
		free(af->p[i].cd);
	}
	free(af->p);
	free(af->logre);
	free(af);
}

const char *airfoil_id(const struct airfoil *af)
{
	return af->id;
}

/* Viterna-Corrigan: cl = A1 sin 2a + A2 cos^2 a / sin a,
 * cd = B1 sin^2 a + B2 cos a, fitted to (as, cls, cds) with B1 = cd_max. */
static void viterna_fit(double as, double cls, double cds, double cdmax,
			double *a1, double *a2, double *b1, double *b2)
{
	double s = sin(as), c = cos(as);
	if (cdmax < cds)
		cdmax = cds;
	*b1 = cdmax;
	*a1 = cdmax / 2.0;
	*b2 = (cds - cdmax * s * s) / c;
	*a2 = (cls - cdmax * s * c) * s / (c * c);
}

static void polar_finish(struct polar *p, double cdmax, enum airfoil_viterna_start vs)
{
	double sx = 0, sy = 0, sxx = 0, sxy = 0;
	size_t m = 0;
	p->cd0 = p->cd[0];
	for (size_t i = 0; i < p->n; i++) {
		if (p->cd[i] < p->cd0)
			p->cd0 = p->cd[i];
		if (p->alpha[i] >= -4.0 * DEG && p->alpha[i] <= 6.0 * DEG) {
			sx += p->alpha[i];
			sy += p->cl[i];
			sxx += p->alpha[i] * p->alpha[i];
			sxy += p->alpha[i] * p->cl[i];
			m++;
		}
	}
	double den = (double)m * sxx - sx * sx;
	if (m >= 2 && den > 0) {
		p->cl_alpha = ((double)m * sxy - sx * sy) / den;
		double b = (sy - p->cl_alpha * sx) / (double)m;
		p->alpha0 = p->cl_alpha > 0 ? -b / p->cl_alpha : 0.0;
	} else {
		p->cl_alpha = 2.0 * M_PI; /* thin-airfoil theory */
		p->alpha0 = 0.0;
	}
	if (!(p->cl_alpha > 0.5))
		p->cl_alpha = 2.0 * M_PI;
	size_t k = p->n - 1, km = k;
	for (size_t i = 0; i < p->n; i++) /* the stall point: the largest cl at alpha > 0 */
		if (p->alpha[i] > 0 && p->cl[i] > p->cl[km])
			km = i;
	p->alpha_clmax = p->alpha[km];
	if (vs == AIRFOIL_VITERNA_STALL)
		k = km;
	p->khi = k;
	viterna_fit(p->alpha[k], p->cl[k], p->cd[k], cdmax, &p->a1p, &p->a2p, &p->b1p, &p->b2p);
	/* negative side mirrored: a' = -a, cl' = -cl */
	viterna_fit(-p->alpha[0], -p->cl[0], p->cd[0], cdmax, &p->a1n, &p->a2n, &p->b1n, &p->b2n);
}

/* One polar from its table t (path names it in messages); t is freed. */
static enum rs_status polar_from_table(struct csvdb *t, const char *path, double re, double cdmax,
				       enum airfoil_viterna_start vs, struct polar *p,
				       struct rs_error *err)
{
	enum rs_status st = RS_OK;
	if (!t)
		return err ? err->status : RS_EIO;
	int ca = csvdb_col(t, "alpha_deg", true, err);
	int cl = ca < 0 ? -1 : csvdb_col(t, "cl", true, err);
	int cd = cl < 0 ? -1 : csvdb_col(t, "cd", true, err);
	if (cd < 0) {
		st = RS_ENOTFOUND;
		goto done;
	}
	size_t n = csvdb_rows(t);
	if (n < 2) {
		st = rs_error_set(err, RS_EINVAL, path, 0, 0, "a polar needs at least 2 rows, got %zu", n);
		goto done;
	}
	p->re = re;
	p->n = n;
	p->alpha = malloc(n * sizeof *p->alpha);
	p->cl = malloc(n * sizeof *p->cl);
	p->cd = malloc(n * sizeof *p->cd);
	if (!p->alpha || !p->cl || !p->cd) {
		st = rs_error_set(err, RS_ENOMEM, path, 0, 0, "out of memory");
		goto done;
	}
	for (size_t i = 0; i < n; i++) {
		double a;
		if ((st = csvdb_double(t, i, ca, true, -180, 180, 0, &a, err)) ||
		    (st = csvdb_double(t, i, cl, true, -5, 5, 0, &p->cl[i], err)) ||
		    (st = csvdb_double(t, i, cd, true, 1e-5, 3, 0, &p->cd[i], err)))
			goto done;
		p->alpha[i] = a * DEG;
		if (i > 0 && !(p->alpha[i] > p->alpha[i - 1])) {
			st = rs_error_set(err, RS_EINVAL, path, csvdb_line(t, i), (long)ca + 1,
					  "column 'alpha_deg': angles must increase, got %g after %g",
					  a, p->alpha[i - 1] / DEG);
			goto done;
		}
	}
	if (!(p->alpha[0] < 0 && p->alpha[n - 1] > 0 && p->alpha[n - 1] < 80 * DEG &&
	      p->alpha[0] > -80 * DEG)) {
		st = rs_error_set(err, RS_EINVAL, path, 0, 0,
				  "column 'alpha_deg': the polar must span 0 deg within -80..80 deg");
		goto done;
	}
	polar_finish(p, cdmax, vs);
done:
	csvdb_free(t);
	return st;
}

static enum rs_status load_polar(const char *path, double re, double cdmax,
				 enum airfoil_viterna_start vs, struct polar *p,
				 struct rs_error *err)
{
	return polar_from_table(csvdb_read(path, err), path, re, cdmax, vs, p, err);
}

static int cmp_polar(const void *a, const void *b)
{
	double x = ((const struct polar *)a)->re, y = ((const struct polar *)b)->re;
	return (x > y) - (x < y);
}

struct airfoil *airfoil_parse_polar(const char *id, const char *path, const char *text, size_t len,
				    double re, const struct airfoil_opts *opts, struct rs_error *err)
{
	struct airfoil_opts o;
	struct airfoil *af = calloc(1, sizeof *af);
	if (opts)
		o = *opts;
	else
		airfoil_opts_default(&o);
	if (!af || !(af->p = calloc(1, sizeof *af->p)) || !(af->logre = malloc(sizeof *af->logre))) {
		rs_error_set(err, RS_ENOMEM, path, 0, 0, "out of memory");
		goto fail;
	}
	snprintf(af->id, sizeof af->id, "%s", id);
	af->cd_max = o.cd_max > 0.5 ? o.cd_max : AIRFOIL_CD_MAX_DEFAULT;
	af->low_re = o.low_re;
	if (!(re >= 1e3 && re <= 1e8)) {
		rs_error_set(err, RS_EINVAL, path, 0, 0, "Reynolds number %g outside [1e3, 1e8]", re);
		goto fail;
	}
	af->np = 1; /* so that a failed polar's arrays are freed */
	if (polar_from_table(csvdb_parse(path, text, len, err), path, re, af->cd_max, o.viterna_start,
			     &af->p[0], err))
		goto fail;
	af->logre[0] = log(re);
	return af;
fail:
	airfoil_free(af);
	return NULL;
}

struct airfoil *airfoil_load(const char *dir, const char *id, struct rs_error *err)
{
	return airfoil_load_opts(dir, id, NULL, err);
}

struct airfoil *airfoil_load_opts(const char *dir, const char *id,
				  const struct airfoil_opts *opts, struct rs_error *err)
{
	struct airfoil_opts o;
	char path[1024];
	struct csvdb *t = NULL;
	struct airfoil *af = calloc(1, sizeof *af);
	if (opts)
		o = *opts;
	else
		airfoil_opts_default(&o);
	if (!af) {
		rs_error_set(err, RS_ENOMEM, NULL, 0, 0, "out of memory");
		goto fail;
	}
	snprintf(af->id, sizeof af->id, "%s", id);
	af->cd_max = o.cd_max > 0.5 ? o.cd_max : AIRFOIL_CD_MAX_DEFAULT;
	af->low_re = o.low_re;
	if ((size_t)snprintf(path, sizeof path, "%s/index.csv", dir) >= sizeof path) {
		rs_error_set(err, RS_EINVAL, NULL, 0, 0, "airfoil folder path too long");
		goto fail;
	}
	if (!(t = csvdb_read(path, err)))
		goto fail;
	int cid = csvdb_col(t, "airfoil_id", true, err);
	int cre = cid < 0 ? -1 : csvdb_col(t, "re", true, err);
	int cf = cre < 0 ? -1 : csvdb_col(t, "file", true, err);
	if (cf < 0)
		goto fail;
	size_t rows = csvdb_rows(t);
	af->p = calloc(rows ? rows : 1, sizeof *af->p);
	if (!af->p) {
		rs_error_set(err, RS_ENOMEM, path, 0, 0, "out of memory");
		goto fail;
	}
	for (size_t i = 0; i < rows; i++) {
		if (strcmp(csvdb_str(t, i, cid), id) != 0)
			continue;
		double re;
		char file[1024];
		if (csvdb_double(t, i, cre, true, 1e3, 1e8, 0, &re, err) ||
		    csvdb_text(t, i, cf, true, file, sizeof file, err))
			goto fail;
		for (size_t j = 0; j < af->np; j++)
			if (af->p[j].re == re) {
				rs_error_set(err, RS_EINVAL, path, csvdb_line(t, i), (long)cre + 1,
					     "column 're': airfoil '%s' has two polars at Re %g", id, re);
				goto fail;
			}
		char fpath[2100];
		snprintf(fpath, sizeof fpath, "%s/%s", dir, file);
		if (load_polar(fpath, re, af->cd_max, o.viterna_start, &af->p[af->np], err)) {
			af->np++; /* so that its arrays are freed */
			goto fail;
		}
		af->np++;
	}
	if (af->np == 0) {
		rs_error_set(err, RS_ENOTFOUND, path, 0, 0, "no polars for airfoil '%s'", id);
		goto fail;
	}
	qsort(af->p, af->np, sizeof *af->p, cmp_polar);
	if (!(af->logre = malloc(af->np * sizeof *af->logre))) {
		rs_error_set(err, RS_ENOMEM, path, 0, 0, "out of memory");
		goto fail;
	}
	for (size_t j = 0; j < af->np; j++)
		af->logre[j] = log(af->p[j].re);
	csvdb_free(t);
	return af;
fail:
	csvdb_free(t);
	airfoil_free(af);
	return NULL;
}

/* Viterna from the edge up to 90 deg; flat plate beyond. a in [0, pi]. */
static void viterna_eval(double a, double a1, double a2, double b1, double b2,
			 double cd0, double *cl, double *cd)
{
	double s = sin(a), c = cos(a);
	if (a <= 0.5 * M_PI) {
		*cl = a1 * 2.0 * s * c + a2 * c * c / s;
		*cd = b1 * s * s + b2 * c;
	} else {
		*cl = a1 * 2.0 * s * c;
		*cd = b1 * s * s + cd0 * c * c;
	}
}

static void polar_eval(const struct polar *p, double a, double *cl, double *cd, bool *stalled)
{
	size_t n = p->khi + 1;
	if (a >= p->alpha[0] && a <= p->alpha[n - 1]) {
		size_t lo = 0, hi = n - 1;
		while (hi - lo > 1) {
			size_t mid = (lo + hi) / 2;
			if (p->alpha[mid] <= a)
				lo = mid;
			else
				hi = mid;
		}
		double w = (a - p->alpha[lo]) / (p->alpha[hi] - p->alpha[lo]);
		*cl = p->cl[lo] + w * (p->cl[hi] - p->cl[lo]);
		*cd = p->cd[lo] + w * (p->cd[hi] - p->cd[lo]);
		*stalled = false;
	} else if (a > p->alpha[n - 1]) {
		viterna_eval(a, p->a1p, p->a2p, p->b1p, p->b2p, p->cd0, cl, cd);
		*stalled = true;
	} else {
		viterna_eval(-a, p->a1n, p->a2n, p->b1n, p->b2n, p->cd0, cl, cd);
		*cl = -*cl;
		*stalled = true;
	}
}

/* Index i and weight w of the Re bracket: coefficient = (1-w) p[i] + w p[i+1];
 * log_re is log(re), or NAN to have it computed when needed. */
static void re_bracket(const struct airfoil *af, double re, double log_re, size_t *i, double *w)
{
	size_t np = af->np;
	if (np == 1 || !(re > af->p[0].re)) {
		*i = 0;
		*w = 0;
		return;
	}
	if (re >= af->p[np - 1].re) {
		*i = np - 1;
		*w = 0;
		return;
	}
	size_t k = 0;
	while (k + 2 < np && af->p[k + 1].re <= re)
		k++;
	*i = k;
	*w = ((isnan(log_re) ? log(re) : log_re) - af->logre[k]) / (af->logre[k + 1] - af->logre[k]);
}

void airfoil_eval(const struct airfoil *af, double alpha_rad, double re, double mach,
		  struct airfoil_coeffs *out)
{
	airfoil_eval_log(af, alpha_rad, re, (double)NAN, mach, out);
}

void airfoil_eval_log(const struct airfoil *af, double alpha_rad, double re, double log_re,
		      double mach, struct airfoil_coeffs *out)
{
	double a = alpha_rad;
	if (!isfinite(a))
		a = 0;
	if (a > M_PI || a < -M_PI)
		a = remainder(a, 2.0 * M_PI);
	if (!(re > 0)) {
		re = af->p[0].re;
		log_re = (double)NAN;
	}
	size_t i;
	double w;
	re_bracket(af, re, log_re, &i, &w);
	const struct polar *p = &af->p[i];
	double cl, cd;
	bool st;
	polar_eval(p, a, &cl, &cd, &st);
	double cla = p->cl_alpha, a0 = p->alpha0, cd0 = p->cd0, as = p->alpha_clmax;
	if (w > 0) {
		const struct polar *q = &af->p[i + 1];
		double cl2, cd2;
		bool st2;
		polar_eval(q, a, &cl2, &cd2, &st2);
		cl += w * (cl2 - cl);
		cd += w * (cd2 - cd);
		st = (1.0 - w) * (double)st + w * (double)st2 >= 0.5;
		cla += w * (q->cl_alpha - cla);
		a0 += w * (q->alpha0 - a0);
		cd0 += w * (q->cd0 - cd0);
		as += w * (q->alpha_clmax - as);
	}
	if (re < af->p[0].re && af->low_re == AIRFOIL_LOW_RE_CD_SQRT) {
		double f = sqrt(af->p[0].re / re);
		if (f > 3.0)
			f = 3.0;
		cd *= f;
		cd0 *= f;
	}
	double pg = airfoil_pg_factor(mach);
	out->cl = cl * pg;
	out->cd = cd;
	out->stalled = st;
	out->cl_lin = cla * (a - a0) * pg;
	out->cd0 = cd0;
	out->alpha0 = a0;
	out->alpha_clmax = as;
}

void airfoil_range(const struct airfoil *af, double re, double *lo_rad, double *hi_rad)
{
	size_t i;
	double w;
	re_bracket(af, re, (double)NAN, &i, &w);
	if (w > 0.5)
		i++;
	*lo_rad = af->p[i].alpha[0];
	*hi_rad = af->p[i].alpha[af->p[i].khi];
}
