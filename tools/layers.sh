#!/bin/sh
# The shape of src/, checked on every `make test` (doc/architecture.md):
#   1. layers: every `#include "x.h"` of src/LAYER/ names a header of LAYER
#      itself or of a layer LAYER may use (the table below); a header that
#      is not in src/ at all is an error too (a system header goes in <>);
#   2. sizes: no file of src/cli/ over CLI_FILE_MAX lines, no function
#      anywhere in src/ over FUNC_MAX lines (a table, an initialised array
#      or struct at file level, may be longer).
#   sh tools/layers.sh [SRC_DIR]   check SRC_DIR (default src)
#   sh tools/layers.sh --self-test run the check on a copy of src/ with a
#                                  deliberately bad include, an oversized
#                                  command file and an oversized function,
#                                  and fail unless it catches each of them
set -u

# Layer order as data: a layer and the layers below it that it may include.
# Bottom to top; "validate" sits beside flight and space, not on them.
LAYER_TABLE='
io:
physics: io
vehicle: physics io
flight: vehicle physics io
space: flight vehicle physics io
validate: vehicle physics io
report: validate space flight vehicle physics io
cli: report validate space flight vehicle physics io
'
CLI_FILE_MAX=500
FUNC_MAX=150
# Functions allowed over FUNC_MAX for now: the solver and controller loops
# below the commands (one control law, one integration, one solve each), not
# yet split. The list may only shrink.
FUNC_EXCEPT='ctrl_step sim_run alloc_solve_ex solve_direct'

check() { # SRC_DIR: prints each violation, returns 1 if any
	src=$1
	status=0
	# header name -> layer
	map=$(for h in "$src"/*/*.h; do
		l=${h%/*}; l=${l##*/}; printf '%s %s\n' "${h##*/}" "$l"; done)
	for f in "$src"/*/*.c "$src"/*/*.h; do
		[ -f "$f" ] || continue
		layer=${f%/*}; layer=${layer##*/}
		allowed=$(printf '%s\n' "$LAYER_TABLE" | sed -n "s/^$layer:\(.*\)$/\1/p")
		if ! printf '%s\n' "$LAYER_TABLE" | grep -q "^$layer:"; then
			echo "$f: layer '$layer' is not in the layer table of tools/layers.sh"; status=1; continue
		fi
		grep -n '^[ \t]*#[ \t]*include[ \t]*"' "$f" | while IFS= read -r line; do
			n=${line%%:*}
			h=$(printf '%s\n' "$line" | sed 's/.*include[ \t]*"\([^"]*\)".*/\1/')
			hl=$(printf '%s\n' "$map" | awk -v h="$h" '$1 == h {print $2; exit}')
			if [ -z "$hl" ]; then
				echo "$f:$n: includes \"$h\", which is no header of $src/ (use <> for a system header)"
				echo x
			elif [ "$hl" != "$layer" ]; then
				ok=no
				for a in $allowed; do [ "$a" = "$hl" ] && ok=yes; done
				if [ $ok = no ]; then
					echo "$f:$n: $layer includes \"$h\" of layer $hl (allowed: $layer${allowed:+,}$(echo $allowed | tr ' ' ','))"
					echo x
				fi
			fi
		done
	done > "$tmpd/inc"
	if grep -q '^x$' "$tmpd/inc"; then grep -v '^x$' "$tmpd/inc"; status=1; fi
	for f in "$src"/cli/*.c "$src"/cli/*.h; do
		[ -f "$f" ] || continue
		n=$(wc -l < "$f")
		if [ "$n" -gt $CLI_FILE_MAX ]; then
			echo "$f: $n lines, more than $CLI_FILE_MAX for a command file"; status=1
		fi
	done
	# A function: a line "{" at column 0 after its signature; its name is on
	# the last column-0 line before it. A column-0 line with "=" before the
	# "{" (an initialised table) is not a function.
	awk -v max=$FUNC_MAX -v except="$FUNC_EXCEPT" '
		FNR == 1 { inf = 0; sig = "" }
		inf && /^\}/ { n = FNR - start + 1
			nm = sig; sub(/\(.*/, "", nm); k = split(nm, w, /[ *]+/); nm = w[k]
			if (n > max && index(" " except " ", " " nm " ") == 0)
				{ printf "%s:%d: function %s has %d lines, more than %d\n", FILENAME, start, nm, n, max; bad = 1 }
			inf = 0; next }
		inf { next }
		/^\{/ { if (sig !~ /=/) { inf = 1; start = FNR }; next }
		/^[A-Za-z_]/ { sig = $0; next }
		/^[ \t]/ && sig != "" && sig !~ /[;{}]/ { sig = sig $0 }
		END { exit bad }' "$src"/*/*.c || status=1
	return $status
}

tmpd=$(mktemp -d)
trap 'rm -rf "$tmpd"' EXIT

if [ "${1:-}" = "--self-test" ]; then
	here=$(dirname "$0")/..
	fails=0
	expect_fail() { # what, then the copy in $tmpd/src has the fault
		if check "$tmpd/src" > "$tmpd/out" 2>&1; then
			echo "layers self-test: '$1' was not caught"; fails=$((fails + 1))
		elif ! grep -q "$2" "$tmpd/out"; then
			echo "layers self-test: '$1' caught with the wrong message:"; cat "$tmpd/out"; fails=$((fails + 1))
		fi
	}
	fresh() { rm -rf "$tmpd/src"; cp -R "$here/src" "$tmpd/src"; }
	fresh
	if ! check "$tmpd/src" > "$tmpd/out" 2>&1; then
		echo "layers self-test: the clean copy fails:"; cat "$tmpd/out"; exit 1
	fi
	# an include that goes up: physics using the sweep
	fresh; printf '#include "sweep.h"\n' >> "$tmpd/src/physics/motor.c"
	expect_fail "physics includes sweep.h" 'physics includes "sweep.h" of layer space'
	# across: validate is beside flight, not on it
	fresh; printf '#include "sim.h"\n' >> "$tmpd/src/validate/stand.h"
	expect_fail "validate includes sim.h" 'validate includes "sim.h" of layer flight'
	# a header that is nowhere in src/
	fresh; printf '#include "nosuch.h"\n' >> "$tmpd/src/io/units.c"
	expect_fail "unknown header" 'no header of'
	# a command file over the limit
	fresh; awk 'BEGIN { for (i = 0; i < 501; i++) print "/* filler */" }' > "$tmpd/src/cli/cli_big.c"
	expect_fail "a 501-line command file" 'cli_big.c: 501 lines'
	# a function over the limit (and a long table that is allowed)
	fresh; { echo 'static const int big_table[] = {'; awk 'BEGIN { for (i = 0; i < 200; i++) print "\t0," }'; echo '};'
		echo 'int long_function(void);'; echo 'int long_function(void)'; echo '{'; echo '	int x = 0;'
		awk 'BEGIN { for (i = 0; i < 150; i++) print "\tx++;" }'; echo '	return x;'; echo '}'; } > "$tmpd/src/io/long.c"
	expect_fail "a 154-line function" 'function long_function has 154 lines'
	if grep -q big_table "$tmpd/out"; then echo "layers self-test: a table was counted as a function"; fails=$((fails + 1)); fi
	if [ $fails -ne 0 ]; then exit 1; fi
	echo "layers self-test: 5 faults caught, the clean tree passes"
	exit 0
fi

src=${1:-src}
if check "$src"; then
	echo "layers: includes go down or sideways; command files <= $CLI_FILE_MAX lines, functions <= $FUNC_MAX"
else
	echo "layers: FAILED (tools/layers.sh, doc/architecture.md)"; exit 1
fi
