/* simvec.c: compiled serial vector operations for CVODE (simvec_impl.h).
 * Each function computes what SUNDIALS' serial N_Vector documents for the
 * operation, case by case in the same arithmetic, so that the results are
 * bit-identical (no reassociation: the project builds without -ffast-math
 * and with -std=c11, which keeps floating-point contraction off). */
#include "simvec_impl.h"

#include <math.h>

static sunindextype len(N_Vector v) { return NV_LENGTH_S(v); }
static realtype *dat(N_Vector v) { return NV_DATA_S(v); }

/* y <- a x + y, with the exact cases a = 1 and a = -1 */
static void axpy(realtype a, N_Vector x, N_Vector y)
{
	sunindextype n = len(x);
	const realtype *xd = dat(x);
	realtype *yd = dat(y);
	if (a == 1.0)
		for (sunindextype i = 0; i < n; i++)
			yd[i] += xd[i];
	else if (a == -1.0)
		for (sunindextype i = 0; i < n; i++)
			yd[i] -= xd[i];
	else
		for (sunindextype i = 0; i < n; i++)
			yd[i] += a * xd[i];
}

/* z = s (a x + sgn y) in the forms of the serial vector's special cases:
 * kind 0: x + y, 1: x - y, 2: a x + y, 3: a x - y, 4: a (x + y), 5: a (x - y), 6: a x + b y */
static void lin(int kind, realtype a, realtype b, N_Vector x, N_Vector y, N_Vector z)
{
	sunindextype n = len(x);
	const realtype *xd = dat(x), *yd = dat(y);
	realtype *zd = dat(z);
	switch (kind) {
	case 0: for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] + yd[i]; break;
	case 1: for (sunindextype i = 0; i < n; i++) zd[i] = xd[i] - yd[i]; break;
	case 2: for (sunindextype i = 0; i < n; i++) zd[i] = (a * xd[i]) + yd[i]; break;
	case 3: for (sunindextype i = 0; i < n; i++) zd[i] = (a * xd[i]) - yd[i]; break;
	case 4: for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] + yd[i]); break;
	case 5: for (sunindextype i = 0; i < n; i++) zd[i] = a * (xd[i] - yd[i]); break;
	default: for (sunindextype i = 0; i < n; i++) zd[i] = (a * xd[i]) + (b * yd[i]); break;
	}
}

/* z = a x + b y */
static void linear_sum(realtype a, N_Vector x, realtype b, N_Vector y, N_Vector z)
{
	if (b == 1.0 && z == y)
		axpy(a, x, y);
	else if (a == 1.0 && z == x)
		axpy(b, y, x);
	else if (a == 1.0 && b == 1.0)
		lin(0, 0, 0, x, y, z);
	else if (a == 1.0 && b == -1.0)
		lin(1, 0, 0, x, y, z);
	else if (a == -1.0 && b == 1.0)
		lin(1, 0, 0, y, x, z);
	else if (a == 1.0)
		lin(2, b, 0, y, x, z);
	else if (b == 1.0)
		lin(2, a, 0, x, y, z);
	else if (a == -1.0)
		lin(3, b, 0, y, x, z);
	else if (b == -1.0)
		lin(3, a, 0, x, y, z);
	else if (a == b)
		lin(4, a, 0, x, y, z);
	else if (a == -b)
		lin(5, a, 0, x, y, z);
	else
		lin(6, a, b, x, y, z);
}

static void vconst(realtype c, N_Vector z)
{
	realtype *zd = dat(z);
	for (sunindextype i = 0, n = len(z); i < n; i++)
		zd[i] = c;
}

static void prod(N_Vector x, N_Vector y, N_Vector z)
{
	const realtype *xd = dat(x), *yd = dat(y);
	realtype *zd = dat(z);
	for (sunindextype i = 0, n = len(x); i < n; i++)
		zd[i] = xd[i] * yd[i];
}

static void vdiv(N_Vector x, N_Vector y, N_Vector z)
{
	const realtype *xd = dat(x), *yd = dat(y);
	realtype *zd = dat(z);
	for (sunindextype i = 0, n = len(x); i < n; i++)
		zd[i] = xd[i] / yd[i];
}

/* z = c x, with the exact cases c = 1 (copy) and c = -1 */
static void scale(realtype c, N_Vector x, N_Vector z)
{
	const realtype *xd = dat(x);
	realtype *zd = dat(z);
	sunindextype n = len(x);
	if (z == x)
		for (sunindextype i = 0; i < n; i++)
			zd[i] *= c;
	else if (c == 1.0)
		for (sunindextype i = 0; i < n; i++)
			zd[i] = xd[i];
	else if (c == -1.0)
		for (sunindextype i = 0; i < n; i++)
			zd[i] = -xd[i];
	else
		for (sunindextype i = 0; i < n; i++)
			zd[i] = c * xd[i];
}

static void vabs(N_Vector x, N_Vector z)
{
	const realtype *xd = dat(x);
	realtype *zd = dat(z);
	for (sunindextype i = 0, n = len(x); i < n; i++)
		zd[i] = fabs(xd[i]);
}

static void inv(N_Vector x, N_Vector z)
{
	const realtype *xd = dat(x);
	realtype *zd = dat(z);
	for (sunindextype i = 0, n = len(x); i < n; i++)
		zd[i] = 1.0 / xd[i];
}

static void add_const(N_Vector x, realtype b, N_Vector z)
{
	const realtype *xd = dat(x);
	realtype *zd = dat(z);
	for (sunindextype i = 0, n = len(x); i < n; i++)
		zd[i] = xd[i] + b;
}

static realtype dot_prod(N_Vector x, N_Vector y)
{
	const realtype *xd = dat(x), *yd = dat(y);
	realtype s = 0;
	for (sunindextype i = 0, n = len(x); i < n; i++)
		s += xd[i] * yd[i];
	return s;
}

static realtype max_norm(N_Vector x)
{
	const realtype *xd = dat(x);
	realtype m = 0;
	for (sunindextype i = 0, n = len(x); i < n; i++)
		if (fabs(xd[i]) > m)
			m = fabs(xd[i]);
	return m;
}

/* sum (x_i w_i)^2, in index order */
static realtype wsqr_sum(N_Vector x, N_Vector w)
{
	const realtype *xd = dat(x), *wd = dat(w);
	realtype s = 0;
	for (sunindextype i = 0, n = len(x); i < n; i++) {
		realtype p = xd[i] * wd[i];
		s += p * p;
	}
	return s;
}

/* sqrt(sum (x_i w_i)^2 / N), 0 for a sum <= 0 */
static realtype wrms_norm(N_Vector x, N_Vector w)
{
	realtype s = wsqr_sum(x, w) / (realtype)len(x);
	return s <= 0 ? 0 : sqrt(s);
}

static realtype vmin(N_Vector x)
{
	const realtype *xd = dat(x);
	realtype m = xd[0];
	for (sunindextype i = 1, n = len(x); i < n; i++)
		if (xd[i] < m)
			m = xd[i];
	return m;
}

static void compare(realtype c, N_Vector x, N_Vector z)
{
	const realtype *xd = dat(x);
	realtype *zd = dat(z);
	for (sunindextype i = 0, n = len(x); i < n; i++)
		zd[i] = fabs(xd[i]) >= c ? 1.0 : 0.0;
}

static booleantype inv_test(N_Vector x, N_Vector z)
{
	const realtype *xd = dat(x);
	realtype *zd = dat(z);
	booleantype ok = SUNTRUE;
	for (sunindextype i = 0, n = len(x); i < n; i++) {
		if (xd[i] == 0)
			ok = SUNFALSE;
		else
			zd[i] = 1.0 / xd[i];
	}
	return ok;
}

void simvec_install(N_Vector v)
{
	N_Vector_Ops o = v->ops;
	o->nvlinearsum = linear_sum;
	o->nvconst = vconst;
	o->nvprod = prod;
	o->nvdiv = vdiv;
	o->nvscale = scale;
	o->nvabs = vabs;
	o->nvinv = inv;
	o->nvaddconst = add_const;
	o->nvdotprod = o->nvdotprodlocal = dot_prod;
	o->nvmaxnorm = o->nvmaxnormlocal = max_norm;
	o->nvwrmsnorm = wrms_norm;
	o->nvwsqrsumlocal = wsqr_sum;
	o->nvmin = o->nvminlocal = vmin;
	o->nvcompare = compare;
	o->nvinvtest = o->nvinvtestlocal = inv_test;
}
