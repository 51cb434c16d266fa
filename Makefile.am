## Makefile.am - the whole mocapidx build, non-recursive.

ACLOCAL_AMFLAGS = -I m4

# lib/ is one folder per concern (HACKING.md); every header is included by
# its name alone, so a file can move between them without touching includes.
LIB_DIRS = base bvh body feature index draw
AM_CPPFLAGS = $(LIB_DIRS:%=-I$(srcdir)/lib/%) -I$(srcdir)/prog -D_XOPEN_SOURCE=700 -D_DEFAULT_SOURCE
AM_CFLAGS = -std=c11 -Wall -Wextra -Wshadow

# ---------------------------------------------------------------- library
# "cr": binutils warns that the default "cru" has a meaningless "u".
ARFLAGS = cr
noinst_LIBRARIES = lib/libmocapidx.a
lib_libmocapidx_a_SOURCES =
# lib/base/: the data layer: errors, input and output, matrices, .npy, text, statistics, CRC-32.
lib_libmocapidx_a_SOURCES += lib/base/crc32.c lib/base/crc32.h \
	lib/base/diag.c lib/base/diag.h lib/base/io.c lib/base/io.h \
	lib/base/matrix.c lib/base/matrix.h lib/base/npy.c lib/base/npy.h \
	lib/base/npy_write.c lib/base/stats.c lib/base/stats.h lib/base/text.c \
	lib/base/twocores.c lib/base/twocores.h \
	lib/base/text.h
# lib/bvh/: BVH files: the parser, frames, column names, rotation representations.
lib_libmocapidx_a_SOURCES += lib/bvh/bvh.c lib/bvh/bvh.h \
	lib/bvh/bvh_frames.c lib/bvh/bvh_lex.c lib/bvh/bvh_lex.h \
	lib/bvh/bvh_names.c lib/bvh/rot.c
# lib/body/: the canonical body: kinematics, the 16 joints, frames, root motion, limbs.
lib_libmocapidx_a_SOURCES += lib/body/bodyframe.c lib/body/bodyframe.h \
	lib/body/bodyroot.c lib/body/bodyroot.h lib/body/bonedir.c \
	lib/body/bonedir.h lib/body/bvhpos.c lib/body/bvhpos.h lib/body/dirhist.c \
	lib/body/dirhist.h lib/body/fk.c lib/body/fk.h lib/body/limb.c \
	lib/body/limb.h lib/body/resample.c lib/body/resample.h \
	lib/body/rootmotion.c lib/body/rootmotion.h lib/body/skeleton.c \
	lib/body/skeleton.h
# lib/feature/: a motion into an index vector: the SOM, PCA, windows.
lib_libmocapidx_a_SOURCES += lib/feature/pca.c lib/feature/pca.h \
	lib/feature/som.c lib/feature/som.h lib/feature/som_init.c \
	lib/feature/som_kernels.h lib/feature/window.c lib/feature/window.h
lib_libmocapidx_a_SOURCES += lib/feature/summary.c lib/feature/summary.h
# lib/index/: the index file, similarities, evaluation, the learned metric.
lib_libmocapidx_a_SOURCES += lib/index/eval.c lib/index/eval.h \
	lib/index/index.c lib/index/index.h lib/index/index_format.h \
	lib/index/index_inputs.c lib/index/index_inputs.h lib/index/index_learn.c \
	lib/index/index_learn.h lib/index/index_read.c lib/index/index_write.c \
	lib/index/learn.c lib/index/learn.h lib/index/learn_lda.c \
	lib/index/learn_lda.h lib/index/query.c lib/index/query.h \
	lib/index/strmap.c lib/index/strmap.h
# idxexport's rows (an inner-product space of the index's similarity).
lib_libmocapidx_a_SOURCES += lib/index/export.c lib/index/export.h
# idxsplit's shards.
lib_libmocapidx_a_SOURCES += lib/index/split.c lib/index/split.h
# lib/draw/: pictures: stick figures, SVG, the HTML contact sheet.
lib_libmocapidx_a_SOURCES += lib/draw/sheet.c lib/draw/sheet.h \
	lib/draw/stickfig.c lib/draw/stickfig.h lib/draw/svg.c lib/draw/svg.h

# ---------------------------------------------------------------- program support
# What only programs need (they print and exit): see HACKING.md.
noinst_LIBRARIES += prog/libprog.a
prog_libprog_a_SOURCES = prog/cli.c prog/cli.h prog/cli_io.c prog/cli_index.c

LDADD = prog/libprog.a lib/libmocapidx.a

# ---------------------------------------------------------------- programs
bin_PROGRAMS = bvh2ang bvh2pos pos2dir somtrain pcavec idxbuild idxquery idxeval mat2txt txt2mat \
	pos2svg idxsheet matwin
bvh2ang_SOURCES = cmd/bvh2ang.c
bvh2pos_SOURCES = cmd/bvh2pos.c
bin_PROGRAMS += bvh2root
bvh2root_SOURCES = cmd/bvh2root.c
pos2dir_SOURCES = cmd/pos2dir.c
bin_PROGRAMS += pos2limb
pos2limb_SOURCES = cmd/pos2limb.c
somtrain_SOURCES = cmd/somtrain.c
pcavec_SOURCES = cmd/pcavec.c
bin_PROGRAMS += matstat
matstat_SOURCES = cmd/matstat.c
idxbuild_SOURCES = cmd/idxbuild.c
idxquery_SOURCES = cmd/idxquery.c
idxeval_SOURCES = cmd/idxeval.c
mat2txt_SOURCES = cmd/mat2txt.c
txt2mat_SOURCES = cmd/txt2mat.c
pos2svg_SOURCES = cmd/pos2svg.c
idxsheet_SOURCES = cmd/idxsheet.c
matwin_SOURCES = cmd/matwin.c

# Man pages: each is made from its .in file, which gets its .TH date and
# version from configure (MAN_DATE, PACKAGE_VERSION in configure.ac).
# man/anim2bvh.1 is generated too, but installed only with HAVE_ASSIMP (below).
GEN_MANS = man/bvh2ang.1 man/somtrain.1 man/pcavec.1 man/mat2txt.1 man/txt2mat.1 \
	man/idxbuild.1 man/idxquery.1 man/idxeval.1 man/matwin.1 \
	man/bvh2pos.1 man/pos2dir.1 man/pos2svg.1 man/idxsheet.1 \
	man/bvh2root.1 \
	man/pos2limb.1 \
	man/matstat.1 \
	man/mocapidx-npy.5 man/mocapidx-index.5 man/mocapidx.7
man_MANS = $(GEN_MANS)
$(GEN_MANS) man/anim2bvh.1: %: %.in Makefile
	@mkdir -p man
	$(AM_V_GEN)sed -e 's|@MAN_DATE[@]|$(MAN_DATE)|g' \
	  -e 's|@PACKAGE_VERSION[@]|$(PACKAGE_VERSION)|g' $< > $@-t && mv $@-t $@
CLEANFILES = $(GEN_MANS) man/anim2bvh.1
EXTRA_DIST = $(GEN_MANS:=.in)

# ---------------------------------------------------------------- tests
# C drivers that exercise library functions directly; the bats files run them.
check_PROGRAMS = \
	tests/unit/test_npy tests/unit/test_bvh tests/unit/test_som \
	tests/unit/test_pca tests/unit/test_index tests/unit/test_query tests/unit/test_crc tests/unit/test_fk tests/unit/test_window \
	tests/fuzz/replay_npy tests/fuzz/replay_index tests/fuzz/replay_bvh
tests_unit_test_npy_SOURCES = tests/unit/test_npy.c
tests_unit_test_bvh_SOURCES = tests/unit/test_bvh.c
tests_unit_test_som_SOURCES = tests/unit/test_som.c
tests_unit_test_pca_SOURCES = tests/unit/test_pca.c
tests_unit_test_index_SOURCES = tests/unit/test_index.c
tests_unit_test_query_SOURCES = tests/unit/test_query.c
tests_unit_test_crc_SOURCES = tests/unit/test_crc.c
tests_unit_test_fk_SOURCES = tests/unit/test_fk.c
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
CLEANFILES += tests/faults/libfailread.so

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
	tests/bvh2ang.bats tests/bvh2pos.bats \
	tests/somtrain.bats tests/pcavec.bats \
	tests/idxbuild.bats tests/idxquery.bats tests/idxeval.bats \
	tests/fuzz.bats tests/faults.bats tests/limits.bats tests/examples.bats \
	tests/anim2bvh.bats tests/pos2svg.bats tests/idxsheet.bats \
	tests/matwin.bats tests/windows.bats
# Canonical bone directions and the pipeline for mixed skeletons.
TESTS += tests/pos2dir.bats tests/pipeline-any.bats
TESTS += tests/pos2limb.bats
TESTS += tests/matstat.bats
# Entries of several blocks (idxbuild --blocks, format 2.1).
TESTS += tests/blocks.bats
TESTS += tests/bvh2root.bats
# examples/Makefile at 20,000 motions: nothing in it grows with the library.
TESTS += tests/makefile-scale.bats
# Every shell block of README.md, run as written on the bundled motions;
# the README's evaluation and performance figures (doc/) and history (NEWS).
TESTS += tests/readme.bats
EXTRA_DIST += doc NEWS

EXTRA_DIST += $(TESTS) tests/common.bash tests/tiny-takes.sh tests/data tests/bench tests/bvhvariant.py tests/extpatch.py tests/pngstat.py \
	tests/fuzz/regress tests/faults/failread.c tests/unit/check.h \
	README.md .ci/run

# The learned similarity (lib/index/learn.c): its driver and bats file.
check_PROGRAMS += tests/unit/test_learn
tests_unit_test_learn_SOURCES = tests/unit/test_learn.c
TESTS += tests/learn.bats
# idxbuild --learn in the programs (the learned record, idxquery, idxeval).
TESTS += tests/learned.bats

# idxexport: entries and queries as float32 rows for vector engines.
bin_PROGRAMS += idxexport
idxexport_SOURCES = cmd/idxexport.c
GEN_MANS += man/idxexport.1
TESTS += tests/idxexport.bats

# Sharded search: idxsplit, and mocapidx-shards (scripts/shards) merging.
bin_PROGRAMS += idxsplit
idxsplit_SOURCES = cmd/idxsplit.c
GEN_MANS += man/idxsplit.1 man/mocapidx-shards.1
TESTS += tests/idxsplit.bats
# Indexes stored as floats (idxbuild --float32) across the index programs.
TESTS += tests/float32.bats

# ---------------------------------------------------------------- anim2bvh
# anim2bvh: FBX, glTF, Collada ... -> BVH through libassimp, built only when
# configure found assimp (pkg-config); its library code is compiled into
# the program alone, so lib/libmocapidx.a never needs assimp.  Its tests
# skip when it was not built.
ANIM2BVH_SOURCES = cmd/anim2bvh.c lib/anim/anim.c lib/anim/anim.h lib/anim/animint.h \
	lib/anim/animskel.c lib/anim/animout.c lib/anim/quat.c lib/anim/quat.h
if HAVE_ASSIMP
bin_PROGRAMS += anim2bvh
anim2bvh_SOURCES = $(ANIM2BVH_SOURCES)
anim2bvh_CPPFLAGS = $(AM_CPPFLAGS) -I$(srcdir)/lib/anim $(ASSIMP_CFLAGS)
anim2bvh_LDADD = $(LDADD) $(ASSIMP_LIBS)
man_MANS += man/anim2bvh.1
else
# Not installed, but built all the same: tests/cli.bats lints every page.
noinst_DATA = man/anim2bvh.1
endif
# Suppressions for libassimp's own reports under make check-valgrind (the
# file says which; LeakSanitizer's are in tests/valgrind/assimp.lsan, which
# tests/anim2bvh.bats sets).
VALGRIND_SUPPRESSIONS = --suppressions='$(abs_top_srcdir)/tests/valgrind/assimp.supp'
EXTRA_DIST += $(ANIM2BVH_SOURCES) man/anim2bvh.1.in tests/valgrind/assimp.supp \
	tests/valgrind/assimp.lsan tests/bvhfk.py tests/gltfgen.py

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

# The scale benchmark's synthetic entries (tests/bench/scale.sh).
EXTRA_PROGRAMS += tests/bench/genwindows
tests_bench_genwindows_SOURCES = tests/bench/genwindows.c
CLEANFILES += tests/bench/genwindows$(EXEEXT)
bench: tests/bench/genwindows$(EXEEXT)

# ---------------------------------------------------------------- examples
# make demo: build the index of the bundled CMU motions, rank it against
# motions that are not in it, and print leave-one-out precision/recall.
# Everything under examples/ (the Makefile route, the bundled motions and
# their labels) and scripts/ (the installed commands) is distributed: a new
# file there needs no list entry.  eval/ (make eval's tooling) is listed by
# its files: the folder's name is also the phony target eval, which
# `make dist` would otherwise run as a prerequisite.
EXTRA_DIST += examples scripts HACKING.md
EXTRA_DIST += eval/block-frontier.sh eval/eval-configs.tsv eval/eval-windows.sh \
	eval/evaluate-cross.sh eval/evaluate-studio.sh eval/evaluate.sh eval/make-vectors.sh \
	eval/score-windows eval/splice-takes eval/split.awk eval/style-split.awk

DEMO_OUT = $(abs_top_builddir)/examples-out
demo: all
	@$(MAKE) --no-print-directory -f '$(srcdir)/examples/Makefile' \
	  BIN='$(abs_top_builddir)/' OUT='$(DEMO_OUT)' \
	  MOTIONS='$(abs_top_srcdir)/examples/motions' QUERIES='$(abs_top_srcdir)/examples/queries' demo

clean-local: clean-fuzz
	rm -rf '$(DEMO_OUT)' '$(abs_top_builddir)/eval-out' '$(abs_top_builddir)/eval-windows-out' \
	  '$(abs_top_builddir)/eval-studio' '$(abs_top_builddir)/eval-frontier'

# make eval: the retrieval-quality table of README.md, every configuration
# of eval/eval-configs.tsv over the shared CMU set (MOCAPIDX_SHARED
# overrides where it is).
eval: all eval-windows
	$(SHELL) '$(srcdir)/eval/evaluate.sh' -B '$(abs_top_builddir)' -w '$(abs_top_builddir)/eval-out' \
	  -d "$${MOCAPIDX_SHARED:-$(abs_top_srcdir)/../shared}/data/cmu"

.PHONY: demo eval

# make eval-cross (part of make eval): eval/evaluate-cross.sh, one index
# of the CMU set and its renamed, rescaled, re-rooted, turned and resampled
# copies (within- and cross-source mAP), then the bvh-edge files joining it.
eval: eval-cross
eval-cross: all
	$(SHELL) '$(srcdir)/eval/evaluate-cross.sh' -B '$(abs_top_builddir)' -w '$(abs_top_builddir)/eval-cross' \
	  -d "$${MOCAPIDX_SHARED:-$(abs_top_srcdir)/../shared}/data/cmu" \
	  -E "$${MOCAPIDX_SHARED:-$(abs_top_srcdir)/../shared}/data/bvh-edge"
.PHONY: eval-cross

# make eval-windows (part of make eval): long takes spliced from labelled
# CMU clips, indexed by window with scripts/windows; segment mAP and
# hit@1 of held-out clips as queries, and the time to index a 10-minute
# take (README, "Long takes").
eval-windows: all
	bash '$(srcdir)/eval/eval-windows.sh' -B '$(abs_top_builddir)' -w '$(abs_top_builddir)/eval-windows-out' \
	  -d "$${MOCAPIDX_SHARED:-$(abs_top_srcdir)/../shared}/data/cmu"
	@echo "== the same takes, with the blocks (scripts/windows -b):"
	bash '$(srcdir)/eval/eval-windows.sh' -B '$(abs_top_builddir)' -b -w '$(abs_top_builddir)/eval-windows-out/b' \
	  -d "$${MOCAPIDX_SHARED:-$(abs_top_srcdir)/../shared}/data/cmu" -m 0

.PHONY: eval-windows

# make eval-studio (part of make eval): the pipelines on a studio library
# whose actions come in 7 styles (bandai2-dev, development data beside the
# tree; skipped without it): leave-one-out and held out by style, then
# long takes spliced from its clips, scored as eval-windows scores CMU's.
eval: eval-studio
eval-studio: all
	@d="$${MOCAPIDX_SHARED:-$(abs_top_srcdir)/../shared}/data/bandai2-dev"; \
	if [ -f "$$d/labels.tsv" ]; then \
	  bash '$(srcdir)/eval/evaluate-studio.sh' -B '$(abs_top_builddir)' \
	    -w '$(abs_top_builddir)/eval-studio' -d "$$d" && \
	  echo "== long takes spliced from its clips (scripts/windows):" && \
	  bash '$(srcdir)/eval/eval-windows.sh' -B '$(abs_top_builddir)' \
	    -w '$(abs_top_builddir)/eval-studio/windows' -d "$$d" -m 0 && \
	  echo "== the same, with the blocks (scripts/windows -b):" && \
	  bash '$(srcdir)/eval/eval-windows.sh' -B '$(abs_top_builddir)' -b \
	    -w '$(abs_top_builddir)/eval-studio/windows-b' -d "$$d" -m 0; \
	else echo "eval-studio: skipped: no $$d/labels.tsv"; fi
.PHONY: eval-studio

# make eval-frontier (part of make eval): scripts/pipeline -b with the
# rotation rows weighed 0.1 to 16 against the other blocks' 0.5, on CMU and
# on the studio library (skipped without it): what one weight gains on one
# library and costs on the other.
eval: eval-frontier
eval-frontier: all
	@s="$${MOCAPIDX_SHARED:-$(abs_top_srcdir)/../shared}/data"; \
	if [ -f "$$s/bandai2-dev/labels.tsv" ] && [ -f "$$s/cmu/labels.tsv" ]; then \
	  bash '$(srcdir)/eval/block-frontier.sh' -B '$(abs_top_builddir)' \
	    -w '$(abs_top_builddir)/eval-frontier' -c "$$s/cmu" -d "$$s/bandai2-dev"; \
	else echo "eval-frontier: skipped: no $$s/bandai2-dev/labels.tsv or $$s/cmu/labels.tsv"; fi
.PHONY: eval-frontier

# ---------------------------------------------------------------- scripts
# make install also installs the scripts of scripts/, as
# mocapidx-NAME in bindir (scripts/pipeline -> mocapidx-pipeline,
# scripts/parallel.sh -> mocapidx-parallel, scripts/windows -> mocapidx-windows,
# scripts/index -> mocapidx-index, scripts/search -> mocapidx-search), with
# their "bindir=" line set to the installed bindir so that they run the
# installed programs whatever PATH holds, and their "version=" and
# "pkgdatadir=" lines (where they have them) to the package's version and
# the installed Makefile's folder.  Another script: one more word here
# (with a "bindir=" line), and a man page man/mocapidx-NAME.1.in.
SCRIPT_COMMANDS = scripts/pipeline scripts/parallel.sh scripts/pipeline-any scripts/windows
SCRIPT_COMMANDS += scripts/index scripts/search
# Sharded search's merge (mocapidx-shards).
SCRIPT_COMMANDS += scripts/shards
install-exec-local:
	$(MKDIR_P) '$(DESTDIR)$(bindir)'
	@for f in $(SCRIPT_COMMANDS); do \
	  n=mocapidx-$$(basename "$$f" .sh); t='$(DESTDIR)$(bindir)/'".$$n.tmp"; \
	  grep -q '^bindir=$$' '$(srcdir)/'"$$f" || { echo "$$f: no 'bindir=' line to set" >&2; exit 1; }; \
	  echo " $$f -> $(DESTDIR)$(bindir)/$$n (bindir=$(bindir))"; \
	  sed -e "s|^bindir=\$$|bindir='$(bindir)'|" -e "s|^version=\$$|version='$(PACKAGE_VERSION)'|" \
	    -e "s|^pkgdatadir=\$$|pkgdatadir='$(pkgdatadir)'|" '$(srcdir)/'"$$f" > "$$t" && \
	  $(INSTALL_SCRIPT) "$$t" '$(DESTDIR)$(bindir)/'"$$n" && rm -f "$$t" || { rm -f "$$t"; exit 1; }; \
	done
uninstall-local: uninstall-makefile-route
	@for f in $(SCRIPT_COMMANDS); do \
	  rm -f '$(DESTDIR)$(bindir)/'"mocapidx-$$(basename "$$f" .sh)"; done

# The Makefile route, installed: examples/Makefile as $(pkgdatadir)/Makefile
# (what mocapidx-index runs; make -f it directly as well), its BIN, SCRIPTS
# and SCRIPT_PREFIX set to the installed programs and scripts, with the
# bundled motions and queries (and their labels) beside it, so that
# `make -f $(pkgdatadir)/Makefile demo OUT=...` works from the prefix alone.
MAKEFILE_ROUTE_FILES = examples/pr.gnuplot
install-data-local:
	$(MKDIR_P) '$(DESTDIR)$(pkgdatadir)/motions' '$(DESTDIR)$(pkgdatadir)/queries'
	@t='$(DESTDIR)$(pkgdatadir)/.Makefile.tmp'; \
	echo " examples/Makefile -> $(DESTDIR)$(pkgdatadir)/Makefile"; \
	sed -e 's|^BIN ?=$$|BIN ?= $(bindir)/|' -e 's|^SCRIPTS ?= .*|SCRIPTS ?= $(bindir)|' \
	  -e 's|^SCRIPT_PREFIX ?=$$|SCRIPT_PREFIX ?= mocapidx-|' \
	  -e 's|^PICTURES ?= .*|PICTURES ?= $$(OUT)/pictures|' '$(srcdir)/examples/Makefile' > "$$t" && \
	for v in '^BIN ?= /' '^SCRIPTS ?= /' '^SCRIPT_PREFIX ?= mocapidx-$$' '^PICTURES ?= [$$](OUT)'; do \
	  grep -q "$$v" "$$t" || { echo "examples/Makefile: no line $$v after setting it" >&2; rm -f "$$t"; exit 1; }; \
	done && \
	$(INSTALL_DATA) "$$t" '$(DESTDIR)$(pkgdatadir)/Makefile' && rm -f "$$t" || { rm -f "$$t"; exit 1; }
	$(INSTALL_DATA) $(MAKEFILE_ROUTE_FILES:%=$(srcdir)/%) '$(DESTDIR)$(pkgdatadir)'
	$(INSTALL_DATA) '$(srcdir)'/examples/motions/* '$(DESTDIR)$(pkgdatadir)/motions'
	$(INSTALL_DATA) '$(srcdir)'/examples/queries/* '$(DESTDIR)$(pkgdatadir)/queries'
uninstall-makefile-route:
	rm -f '$(DESTDIR)$(pkgdatadir)/Makefile' $(MAKEFILE_ROUTE_FILES:examples/%='$(DESTDIR)$(pkgdatadir)'/%)
	rm -rf '$(DESTDIR)$(pkgdatadir)/motions' '$(DESTDIR)$(pkgdatadir)/queries'
	-rmdir '$(DESTDIR)$(pkgdatadir)'
.PHONY: uninstall-makefile-route

# The installed commands' man pages, and the tests of the installed product
# (make install into a temporary prefix, only its bin on PATH).
GEN_MANS += man/mocapidx-pipeline.1 man/mocapidx-pipeline-any.1 man/mocapidx-windows.1 \
	man/mocapidx-parallel.1 man/mocapidx-index.1 man/mocapidx-search.1
TESTS += tests/installed.bats

# ---------------------------------------------------------------- fuzzing, valgrind
# make fuzz and make check-valgrind: their rules are in tests/local.mk.
include $(srcdir)/tests/local.mk

# ---------------------------------------------------------------- dead code
# make check-dead: every external symbol that lib/libmocapidx.a and
# prog/libprog.a define has a user among the programs, the test drivers
# and the other library objects (tests/deadcode.sh, run by .ci/run too);
# tests/deadcode.bats proves the check can fail.
check-dead: all $(check_PROGRAMS)
	$(SHELL) $(srcdir)/tests/deadcode.sh .
.PHONY: check-dead
TESTS += tests/deadcode.bats
EXTRA_DIST += tests/deadcode.sh
AM_TESTS_ENVIRONMENT += MOCAPIDX_CC='$(CC)'; export MOCAPIDX_CC;
