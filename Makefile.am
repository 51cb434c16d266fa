## Makefile.am - the whole mocapidx build, non-recursive.

ACLOCAL_AMFLAGS = -I m4

AM_CPPFLAGS = -I$(srcdir)/lib -D_XOPEN_SOURCE=700 -D_DEFAULT_SOURCE
AM_CFLAGS = -std=c11 -Wall -Wextra

# ---------------------------------------------------------------- library
# "cr": binutils warns that the default "cru" has a meaningless "u".
ARFLAGS = cr
noinst_LIBRARIES = lib/libmocapidx.a
lib_libmocapidx_a_SOURCES = \
	lib/diag.c lib/diag.h \
	lib/cli.c lib/cli.h \
	lib/io.c lib/io.h \
	lib/matrix.c lib/matrix.h \
	lib/npy.c lib/npy.h \
	lib/text.c lib/text.h \
	lib/bvh.c lib/bvh.h \
	lib/som.c lib/som.h \
	lib/pca.c lib/pca.h \
	lib/crc32.c lib/crc32.h \
	lib/index.c lib/index.h \
	lib/query.c lib/query.h \
	lib/eval.c lib/eval.h \
	lib/window.c lib/window.h

LDADD = lib/libmocapidx.a

# ---------------------------------------------------------------- programs
bin_PROGRAMS = bvh2ang somtrain pcavec idxbuild idxquery idxeval mat2txt txt2mat matwin
bvh2ang_SOURCES = cmd/bvh2ang.c
somtrain_SOURCES = cmd/somtrain.c
pcavec_SOURCES = cmd/pcavec.c
idxbuild_SOURCES = cmd/idxbuild.c
idxquery_SOURCES = cmd/idxquery.c
idxeval_SOURCES = cmd/idxeval.c
mat2txt_SOURCES = cmd/mat2txt.c
txt2mat_SOURCES = cmd/txt2mat.c
matwin_SOURCES = cmd/matwin.c

dist_man_MANS = \
	man/bvh2ang.1 man/somtrain.1 man/pcavec.1 man/idxbuild.1 \
	man/idxquery.1 man/idxeval.1 man/mat2txt.1 man/txt2mat.1 \
	man/mocapidx-npy.5 man/mocapidx-index.5 man/matwin.1

# ---------------------------------------------------------------- tests
# C drivers that exercise library functions directly; the bats files run them.
check_PROGRAMS = \
	tests/unit/test_npy tests/unit/test_bvh tests/unit/test_som \
	tests/unit/test_pca tests/unit/test_index tests/unit/test_query tests/unit/test_crc tests/unit/test_window \
	tests/fuzz/replay_npy tests/fuzz/replay_index tests/fuzz/replay_bvh
tests_unit_test_npy_SOURCES = tests/unit/test_npy.c
tests_unit_test_bvh_SOURCES = tests/unit/test_bvh.c
tests_unit_test_som_SOURCES = tests/unit/test_som.c
tests_unit_test_pca_SOURCES = tests/unit/test_pca.c
tests_unit_test_index_SOURCES = tests/unit/test_index.c
tests_unit_test_query_SOURCES = tests/unit/test_query.c
tests_unit_test_crc_SOURCES = tests/unit/test_crc.c
tests_unit_test_window_SOURCES = tests/unit/test_window.c
# The fuzz harnesses, driven by a plain main over files: every input a
# fuzzer found is replayed by tests/fuzz.bats (under ASan in CI).
tests_fuzz_replay_npy_SOURCES = tests/fuzz/fuzz_npy.c tests/fuzz/replay.c
tests_fuzz_replay_index_SOURCES = tests/fuzz/fuzz_index.c tests/fuzz/replay.c
tests_fuzz_replay_bvh_SOURCES = tests/fuzz/fuzz_bvh.c tests/fuzz/replay.c

# An LD_PRELOAD shim that makes read() fail mid-stream (tests/faults.bats);
# built without the sanitizer flags of CFLAGS, as it is preloaded.
check_DATA = tests/faults/libfailread.so
tests/faults/libfailread.so: $(srcdir)/tests/faults/failread.c
	@mkdir -p tests/faults
	$(CC) -shared -fPIC -O1 -o $@ $(srcdir)/tests/faults/failread.c -ldl
CLEANFILES = tests/faults/libfailread.so

TEST_EXTENSIONS = .bats
BATS_LOG_COMPILER = $(BATS)
# VALGRIND_PATH and MOCAPIDX_VALGRIND are empty except under check-valgrind.
VALGRIND_PATH =
MOCAPIDX_VALGRIND =
AM_TESTS_ENVIRONMENT = \
	PATH='$(VALGRIND_PATH)$(abs_top_builddir)':"$$PATH"; export PATH; \
	MOCAPIDX_VALGRIND='$(MOCAPIDX_VALGRIND)'; export MOCAPIDX_VALGRIND; \
	MOCAPIDX_SRCDIR='$(abs_top_srcdir)'; export MOCAPIDX_SRCDIR; \
	MOCAPIDX_BUILDDIR='$(abs_top_builddir)'; export MOCAPIDX_BUILDDIR;

TESTS = \
	tests/npy.bats tests/cli.bats \
	tests/mat2txt.bats tests/txt2mat.bats \
	tests/bvh2ang.bats \
	tests/somtrain.bats tests/pcavec.bats \
	tests/idxbuild.bats tests/idxquery.bats tests/idxeval.bats \
	tests/fuzz.bats tests/faults.bats tests/limits.bats tests/examples.bats \
	tests/matwin.bats tests/windows.bats

EXTRA_DIST = $(TESTS) tests/common.bash tests/data tests/bench \
	tests/fuzz/regress tests/faults/failread.c \
	README.md .ci/run

# ---------------------------------------------------------------- bench
# Benchmarks, not tests: they print figures and never fail on a time.
# zlib_inflate times zlib alone on the CMU files, the floor under bvh2ang's
# gzip figure; built only for the benchmark.
EXTRA_PROGRAMS = tests/bench/zlib_inflate
tests_bench_zlib_inflate_SOURCES = tests/bench/zlib_inflate.c
CLEANFILES += tests/bench/zlib_inflate$(EXEEXT)

bench: all tests/bench/zlib_inflate$(EXEEXT)
	$(AM_TESTS_ENVIRONMENT) MOCAPIDX_ZLIB_INFLATE='$(abs_builddir)/tests/bench/zlib_inflate$(EXEEXT)' \
	  $(SHELL) '$(srcdir)/tests/bench/run'

.PHONY: bench

# ---------------------------------------------------------------- examples
# make demo: build the index of the bundled CMU motions, rank it against
# motions that are not in it, and print leave-one-out precision/recall.
EXAMPLE_FILES = examples/Makefile examples/pr.gnuplot \
	examples/parallel.sh examples/evaluate.sh examples/eval-configs.tsv examples/pipeline \
	examples/windows examples/splice-takes examples/score-windows examples/eval-windows.sh \
	examples/motions/labels.tsv examples/queries/labels.tsv \
	examples/motions/02_01.bvh.gz \
	examples/motions/02_03.bvh.gz \
	examples/motions/05_03.bvh.gz \
	examples/motions/05_08.bvh.gz \
	examples/motions/05_11.bvh.gz \
	examples/motions/05_14.bvh.gz \
	examples/motions/05_15.bvh.gz \
	examples/motions/05_16.bvh.gz \
	examples/motions/06_01.bvh.gz \
	examples/motions/07_01.bvh.gz \
	examples/motions/07_02.bvh.gz \
	examples/motions/08_01.bvh.gz \
	examples/motions/08_02.bvh.gz \
	examples/motions/09_01.bvh.gz \
	examples/motions/09_02.bvh.gz \
	examples/motions/09_03.bvh.gz \
	examples/motions/09_04.bvh.gz \
	examples/motions/09_05.bvh.gz \
	examples/queries/05_10.bvh.gz \
	examples/queries/08_03.bvh.gz \
	examples/queries/09_06.bvh.gz
EXTRA_DIST += $(EXAMPLE_FILES) HACKING.md

DEMO_OUT = $(abs_top_builddir)/examples-out
demo: all
	@$(MAKE) --no-print-directory -f '$(srcdir)/examples/Makefile' \
	  BIN='$(abs_top_builddir)/' OUT='$(DEMO_OUT)' \
	  MOTIONS='$(abs_top_srcdir)/examples/motions' QUERIES='$(abs_top_srcdir)/examples/queries' demo

clean-local: clean-fuzz
	rm -rf '$(DEMO_OUT)' '$(abs_top_builddir)/eval-out' '$(abs_top_builddir)/eval-windows-out'

# make eval: the retrieval-quality table of README.md, every configuration
# of examples/eval-configs.tsv over the shared CMU set (MOCAPIDX_SHARED
# overrides where it is).
eval: all eval-windows
	$(SHELL) '$(srcdir)/examples/evaluate.sh' -B '$(abs_top_builddir)' -w '$(abs_top_builddir)/eval-out' \
	  -d "$${MOCAPIDX_SHARED:-$(abs_top_srcdir)/../shared}/data/cmu"

.PHONY: demo eval

# make eval-windows (part of make eval): long takes spliced from labelled
# CMU clips, indexed by window with examples/windows; segment mAP and
# hit@1 of held-out clips as queries, and the time to index a 10-minute
# take (README, "Long takes").
eval-windows: all
	bash '$(srcdir)/examples/eval-windows.sh' -B '$(abs_top_builddir)' -w '$(abs_top_builddir)/eval-windows-out' \
	  -d "$${MOCAPIDX_SHARED:-$(abs_top_srcdir)/../shared}/data/cmu"

.PHONY: eval-windows

# ---------------------------------------------------------------- scripts
# make install also installs the example scripts meant to be run, as
# mocapidx-NAME in bindir (examples/pipeline -> mocapidx-pipeline,
# examples/parallel.sh -> mocapidx-parallel, examples/windows -> mocapidx-windows), with their "bindir=" line set
# to the installed bindir so that they run the installed programs whatever
# PATH holds.  Another script: one more word here (with a "bindir=" line).
EXAMPLE_COMMANDS = examples/pipeline examples/parallel.sh examples/windows
install-exec-local:
	$(MKDIR_P) '$(DESTDIR)$(bindir)'
	@for f in $(EXAMPLE_COMMANDS); do \
	  n=mocapidx-$$(basename "$$f" .sh); t='$(DESTDIR)$(bindir)/'".$$n.tmp"; \
	  grep -q '^bindir=$$' '$(srcdir)/'"$$f" || { echo "$$f: no 'bindir=' line to set" >&2; exit 1; }; \
	  echo " $$f -> $(DESTDIR)$(bindir)/$$n (bindir=$(bindir))"; \
	  sed "s|^bindir=\$$|bindir='$(bindir)'|" '$(srcdir)/'"$$f" > "$$t" && \
	  $(INSTALL_SCRIPT) "$$t" '$(DESTDIR)$(bindir)/'"$$n" && rm -f "$$t" || { rm -f "$$t"; exit 1; }; \
	done
uninstall-local:
	@for f in $(EXAMPLE_COMMANDS); do \
	  rm -f '$(DESTDIR)$(bindir)/'"mocapidx-$$(basename "$$f" .sh)"; done

# ---------------------------------------------------------------- fuzzing
# make fuzz [FUZZ_SECONDS=N]: build the libFuzzer harnesses with clang,
# ASan and UBSan, and run each for N seconds, seeded from the test
# fixtures (tests/data/HARNESS) and the regression inputs
# (tests/fuzz/regress/HARNESS).  The corpus and any crash land in fuzz-out/.
FUZZ_SECONDS = 60
FUZZ_HARNESSES = npy index bvh
FUZZ_LIB = lib/diag.c lib/cli.c lib/io.c lib/matrix.c lib/npy.c lib/bvh.c lib/crc32.c lib/index.c
FUZZ_CFLAGS = -g -O1 -std=c11 -fsanitize=fuzzer,address,undefined \
	-fno-sanitize-recover=undefined -I$(srcdir)/lib -I$(top_builddir) \
	-D_XOPEN_SOURCE=700 -D_DEFAULT_SOURCE -DFUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION

if HAVE_CLANG
fuzz/fuzz_%: $(srcdir)/tests/fuzz/fuzz_%.c $(FUZZ_LIB:%=$(srcdir)/%)
	@mkdir -p fuzz
	$(CLANG) $(FUZZ_CFLAGS) -o $@ $< $(FUZZ_LIB:%=$(srcdir)/%) $(LIBS)

fuzz: $(FUZZ_HARNESSES:%=fuzz/fuzz_%)
	@for h in $(FUZZ_HARNESSES); do \
	  mkdir -p fuzz-out/$$h/corpus fuzz-out/$$h/crashes; \
	  seeds=; for d in $(srcdir)/tests/fuzz/regress/$$h $(srcdir)/tests/data/$$h; do \
	    [ -d "$$d" ] && seeds="$$seeds $$d"; done; \
	  echo "== fuzz $$h for $(FUZZ_SECONDS) s"; \
	  rc=0; ./fuzz/fuzz_$$h -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	    -max_len=1048576 -artifact_prefix=fuzz-out/$$h/crashes/ -print_final_stats=1 \
	    fuzz-out/$$h/corpus $$seeds > fuzz-out/$$h/log 2>&1 || rc=$$?; \
	  grep -E '^(stat::number_of_executed_units|stat::average_exec_per_sec|#[0-9]+ +DONE)' fuzz-out/$$h/log; \
	  if [ $$rc -ne 0 ]; then tail -n 40 fuzz-out/$$h/log; echo "fuzz $$h: failed, input in fuzz-out/$$h/crashes/" >&2; exit 1; fi; \
	done
else
fuzz:
	@echo "make fuzz needs clang with libFuzzer (Debian package clang); configure did not find clang." >&2; exit 1
endif

clean-fuzz:
	rm -rf fuzz fuzz-out valgrind-bin valgrind-logs
.PHONY: fuzz clean-fuzz

# ---------------------------------------------------------------- valgrind
# make check-valgrind: the bats files of the programs again, with every
# program run under valgrind memcheck (wrappers first on PATH).  Any
# memory error or definite/indirect leak makes the program exit 99, which
# fails the test that ran it; the logs are kept in valgrind-logs/.
# MOCAPIDX_VALGRIND=1 lets the slowest tests (whole CMU set) skip.
VALGRIND_TESTS = tests/npy.bats tests/cli.bats tests/mat2txt.bats tests/txt2mat.bats \
	tests/bvh2ang.bats tests/somtrain.bats tests/pcavec.bats \
	tests/idxbuild.bats tests/idxquery.bats tests/idxeval.bats tests/matwin.bats
check-valgrind: all
	@command -v valgrind >/dev/null || { echo "check-valgrind needs valgrind (Debian package valgrind)" >&2; exit 1; }
	rm -rf valgrind-bin valgrind-logs && mkdir -p valgrind-bin valgrind-logs
	@for p in $(bin_PROGRAMS); do \
	  { echo '#!/bin/sh'; \
	    echo "exec valgrind -q --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect --log-file='$(abs_top_builddir)/valgrind-logs/$$p.%p.log' '$(abs_top_builddir)/$$p' \"\$$@\""; \
	  } > valgrind-bin/$$p; chmod +x valgrind-bin/$$p; done
	$(MAKE) $(AM_MAKEFLAGS) check TESTS='$(VALGRIND_TESTS)' \
	  VALGRIND_PATH='$(abs_top_builddir)/valgrind-bin:' MOCAPIDX_VALGRIND=1
	@bad=$$(find valgrind-logs -type f -size +0 | wc -l); \
	 echo "valgrind: $$(ls valgrind-logs | wc -l) program runs checked, $$bad with reports"; \
	 if [ "$$bad" -ne 0 ]; then find valgrind-logs -type f -size +0 | head -n 5 | xargs cat; exit 1; fi
.PHONY: check-valgrind
