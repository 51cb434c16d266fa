## tests/local.mk - the fuzzing and valgrind rules, included by Makefile.am
## (datamash style: one non-recursive build, sub-areas in local.mk files).

# ---------------------------------------------------------------- fuzzing
# make fuzz [FUZZ_SECONDS=N]: build the libFuzzer harnesses with clang,
# ASan and UBSan, and run each for N seconds, seeded from the test
# fixtures (tests/data/HARNESS) and the regression inputs
# (tests/fuzz/regress/HARNESS).  The corpus and any crash land in fuzz-out/.
FUZZ_SECONDS = 60
FUZZ_HARNESSES = npy index bvh
# The harnesses link the whole library, so a new library file needs no entry.
FUZZ_LIB = $(filter %.c,$(lib_libmocapidx_a_SOURCES))
FUZZ_CFLAGS = -g -O1 -std=c11 -fsanitize=fuzzer,address,undefined \
	-fno-sanitize-recover=undefined $(LIB_DIRS:%=-I$(srcdir)/lib/%) -I$(top_builddir) \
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
# The programs' own bats files (tests/PROGRAM.bats, one per program of
# bin_PROGRAMS) and the two that run every program.
VALGRIND_TESTS = tests/npy.bats tests/cli.bats $(bin_PROGRAMS:%=tests/%.bats)
check-valgrind: all
	@command -v valgrind >/dev/null || { echo "check-valgrind needs valgrind (Debian package valgrind)" >&2; exit 1; }
	rm -rf valgrind-bin valgrind-logs && mkdir -p valgrind-bin valgrind-logs
	@for p in $(bin_PROGRAMS); do \
	  { echo '#!/bin/sh'; \
	    echo "exec valgrind -q $(VALGRIND_SUPPRESSIONS) --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite,indirect --show-leak-kinds=definite,indirect --log-file='$(abs_top_builddir)/valgrind-logs/$$p.%p.log' '$(abs_top_builddir)/$$p' \"\$$@\""; \
	  } > valgrind-bin/$$p; chmod +x valgrind-bin/$$p; done
	$(MAKE) $(AM_MAKEFLAGS) check TESTS='$(VALGRIND_TESTS)' \
	  VALGRIND_PATH='$(abs_top_builddir)/valgrind-bin:' MOCAPIDX_VALGRIND=1
	@bad=$$(find valgrind-logs -type f -size +0 | wc -l); \
	 echo "valgrind: $$(ls valgrind-logs | wc -l) program runs checked, $$bad with reports"; \
	 if [ "$$bad" -ne 0 ]; then find valgrind-logs -type f -size +0 | head -n 5 | xargs cat; exit 1; fi
.PHONY: check-valgrind
