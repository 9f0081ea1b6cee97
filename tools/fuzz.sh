#!/bin/sh
# make fuzz: build the libFuzzer harnesses (clang, ASan + UBSan) and run each
# for FUZZ_SECONDS from seed corpora made of the shipped data. A finding
# fails the run; its input is kept in fuzz/regressions/<harness>/, which
# tests/cli.sh replays on every `make test`.
set -eu
secs=${1:-60}
cc=${FUZZ_CC:-clang}
out=build-fuzz
san="-fsanitize=address,undefined -fno-sanitize-recover=all"
incs=""; for l in src/*/; do incs="$incs -I${l%/}"; done   # one -I per layer
cflags="-std=c11 -D_DEFAULT_SOURCE -g -O1 $incs $(pkg-config --cflags nlopt inih libcjson plplot)"
libs="$(pkg-config --libs nlopt inih libcjson plplot) -lcsv -lsundials_cvode -lsundials_nvecserial -lsundials_sunmatrixdense -lsundials_sunlinsoldense -lm"
mkdir -p "$out/obj" "$out/corpus"
for f in src/*/*.c; do
  case $f in src/cli/main.c) continue ;; esac
  o="$out/obj/$(basename "$f" .c).o"
  [ "$o" -nt "$f" ] || $cc $cflags $san -fsanitize=fuzzer-no-link -c "$f" -o "$o"
done
# seed corpora (the selector byte first where the harness takes one)
mk() { mkdir -p "$out/corpus/$1"; }
mk csv; i=0
for f in motors.csv propellers.csv data/batteries.csv data/planets.csv data/frames.csv data/airfoils/index.csv; do
  # the header and the first rows: small seeds keep each run short
  { printf "\\$(printf %o $i)"; head -n 20 "$f"; } > "$out/corpus/csv/seed$i"; i=$((i + 1))
done
mk units; k=0; for s in 2.5kg 900g 20min 1500m 15C 22.2V 1e3g 36km/h; do printf '\001%s' "$s" > "$out/corpus/units/u$k"; k=$((k + 1)); done
mk geometry; printf '\000' > "$out/corpus/geometry/p0"; cat data/airfoils/naca4412_ncrit6/re_100000.csv >> "$out/corpus/geometry/p0"
printf '\001' > "$out/corpus/geometry/g1"; cat data/props/apce_10x5_geom.csv >> "$out/corpus/geometry/g1"
mk ini; cp data/missions/*.ini "$out/corpus/ini/"
mk space; cp data/missions/sweep-*.ini "$out/corpus/space/"
# A 16 MiB quarantine for freed memory (ASan's default is 256 MiB): an input
# of 4 KiB allocates far less, so a use after free within an input, or
# within the next few hundred, is still caught, while recycling a quarantine
# that large (fresh pages, page faults) cost up to half of each run.
ASAN_OPTIONS=${ASAN_OPTIONS:-quarantine_size_mb=16}
export ASAN_OPTIONS
status=0
for h in csv units geometry ini space; do
  $cc $cflags $san -fsanitize=fuzzer "fuzz/fuzz_$h.c" $out/obj/*.o $libs -o "$out/fuzz_$h"
  mkdir -p "fuzz/regressions/$h"
  echo "== fuzz_$h for $secs s"
  # -max_len: inputs up to 4 KiB (a parser's bugs do not need the whole
  # database; a kept corpus from older runs may hold larger files)
  if ! "$out/fuzz_$h" -max_total_time="$secs" -max_len=4096 -timeout=10 -rss_limit_mb=2048 -close_fd_mask=3 \
       -artifact_prefix="fuzz/regressions/$h/" -print_final_stats=1 "$out/corpus/$h" 2>"$out/fuzz_$h.log"; then
    echo "fuzz_$h: FINDING (see fuzz/regressions/$h and $out/fuzz_$h.log)"; status=1
  fi
  grep -E "stat::number_of_executed_units|stat::average_exec_per_sec" "$out/fuzz_$h.log" || true
done
exit $status
