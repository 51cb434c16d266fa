# examples/Makefile - build a motion index from BVH files, query it, evaluate it.
#
# The whole mocapidx method as make rules: every motion goes through a
# pipeline to one index vector (a pattern rule, so `make -j` converts
# motions in parallel and only changed motions are redone), idxbuild
# collects the vectors with their labels into one index, idxquery ranks the
# index against motions that are not in it, and idxeval measures precision
# and recall by leave-one-out.
#
#   make -f examples/Makefile                    # the index of examples/motions
#   make -f examples/Makefile query eval         # ranked matches, precision/recall
#   make -f examples/Makefile PIPELINE=paper     # the same with the paper's method
#   make -f examples/Makefile MOTIONS=~/mocap OUT=/tmp/idx   # your own BVH files
#
# mocapidx-index(1) runs this Makefile (installed as
# share/mocapidx/Makefile, set to run the installed scripts and programs);
# `make -f share/mocapidx/Makefile MOTIONS=... OUT=...` runs it directly.
#
# PIPELINE chooses how a motion becomes a vector:
#   recommended (the default)  scripts/pipeline (6d rotations, no root, the
#                              frames' column means, deviations and rates of
#                              change); the index
#                              is built with the idxbuild options the script
#                              prints with -I (the similarity it records)
#   paper                      bvh2ang | somtrain | pcavec with the programs'
#                              defaults: the paper's method (weaker, see
#                              README.md); BVH2ANG_FLAGS, SOMTRAIN_FLAGS and
#                              PCAVEC_FLAGS pass options to its stages, e.g.
#                              SOMTRAIN_FLAGS='-x 12 -y 12' (eval/evaluate.sh
#                              explores configurations this way);
#                              MATSTAT_FLAGS, when set, puts matstat with
#                              them in pcavec's place (summary rows, not
#                              principal axes); MAP=no leaves somtrain out
#                              (the last stage summarises the frames, as
#                              scripts/pipeline does)
#   any                        scripts/pipeline-any (mixed skeletons)
#   studio, studio-any         scripts/pipeline -b, scripts/pipeline-any -b
#                              (the root's and the arms' blocks added)
# Changing PIPELINE or those flags remakes the vectors of OUT.  The index
# records the pipeline (idxbuild --pipeline: its name, or for the paper's
# method with stage flags its stages), which mocapidx-search runs on its
# queries.
# IDXBUILD_FLAGS, IDXQUERY_FLAGS and IDXEVAL_FLAGS pass options to the index
# stages with either pipeline.
#
# MOTIONS holds NAME.bvh.gz (or NAME.bvh) files, in folders at any depth
# (files and folders whose names start with '.' are skipped).  A motion's
# NAME is its path relative to MOTIONS without the extension, and its
# entry in the index is named so with each '/' made ':'
# (gestures/wave-left/x.bvh: gestures:wave-left:x), so that files of one
# name in different folders stay apart and idxsheet can look the entry up.
# A path that holds a space (or another character make splits at) cannot
# be a motion.  LABELS says where the labels come from:
#   auto (the default)  file when MOTIONS/labels.tsv exists, else folder
#   file                MOTIONS/labels.tsv: "FILE<TAB>LABEL" lines, FILE
#                       the path relative to MOTIONS ('#' starts a comment);
#                       a motion without a line is an error
#   folder              each motion's folder relative to MOTIONS
#                       (gestures/wave-left/x.bvh: gestures/wave-left; a
#                       motion in MOTIONS itself: '-')
#   none                every entry '-'
# EXCLUDE names a file of motion NAMEs, one a line, left out of the index
# (mocapidx-index --keep-going: the motions that failed).  QUERIES holds
# NAME.bvh.gz (or NAME.bvh) files and, optionally, a labels.tsv, in the
# folder itself.  BIN is a prefix for the programs (empty: found on PATH;
# the top-level `make demo` points it at the build directory; the installed
# Makefile at bindir).  PROGRESS=yes prints "vector NAME" as each vector
# is made (mocapidx-index's progress line counts them).

EXAMPLES := $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))
MOTIONS ?= $(EXAMPLES)/motions
QUERIES ?= $(EXAMPLES)/queries
OUT ?= out
INDEX ?= $(OUT)/motions.idx
# `make install` sets BIN, SCRIPTS and SCRIPT_PREFIX in the installed copy:
# the installed programs, and the scripts as bindir/mocapidx-NAME.
BIN ?=
SCRIPTS ?= $(EXAMPLES)/../scripts
SCRIPT_PREFIX ?=
LABELS ?= auto
EXCLUDE ?=
PROGRESS ?=

PIPELINE ?= recommended

BVH2ANG_FLAGS ?=
SOMTRAIN_FLAGS ?=
PCAVEC_FLAGS ?=
MATSTAT_FLAGS ?=
MAP ?= yes
IDXBUILD_FLAGS ?=
IDXQUERY_FLAGS ?= -H -k 5
IDXEVAL_FLAGS ?=

# A failing stage must fail the whole pipeline, not only the last program.
SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
.DELETE_ON_ERROR:
# No built-in rules (RCS, SCCS, suffix rules): make would try each of them
# on every motion file, to see whether it can be remade (an unchanged rerun
# over 20,000 motions took 2m50s with them, 1 to 5 s without).
MAKEFLAGS += --no-builtin-rules
.SUFFIXES:

motion_names = $(sort $(patsubst %.bvh,%,$(patsubst %.bvh.gz,%,$(notdir $(wildcard $(1)/*.bvh.gz $(1)/*.bvh)))))
# Every file under MOTIONS whose name ends in one of the extensions $(1),
# as paths relative to MOTIONS (one find for the whole tree; hidden files
# and folders pruned).
motion_files = $(patsubst ./%,%,$(shell cd '$(MOTIONS)' 2>/dev/null && find . -name '.?*' -prune -o \( $(foreach e,$(1),-name '*.$(e)' -o) -false \) -print))
# The formats anim2bvh reads, when it was built (configure found libassimp).
ANIM_EXTS := fbx glb gltf dae
HAVE_ANIM2BVH := $(if $(shell command -v '$(BIN)anim2bvh' 2>/dev/null),yes)
MOTION_FILES := $(call motion_files,bvh.gz bvh $(if $(HAVE_ANIM2BVH),$(ANIM_EXTS)))
NAMES := $(sort $(patsubst %.bvh,%,$(patsubst %.bvh.gz,%,$(filter %.bvh %.bvh.gz,$(MOTION_FILES)))))
QNAMES := $(call motion_names,$(QUERIES))
VECS := $(NAMES:%=$(OUT)/vec/%.vec)
QVECS := $(QNAMES:%=$(OUT)/query/%.vec)

# One motion ($1) -> one index vector ($2), written through a temporary
# file and renamed, so an interrupted build leaves no half-written vector.
# The pipelines of the scripts: recommended (scripts/pipeline), any
# (scripts/pipeline-any), studio and studio-any (the same with -b).
ifneq ($(filter recommended any studio studio-any,$(PIPELINE)),)
PIPELINE_SCRIPT = $(SCRIPTS)/$(SCRIPT_PREFIX)$(if $(filter recommended studio,$(PIPELINE)),pipeline,pipeline-any)
PIPELINE_SCRIPT_FLAGS = $(if $(filter studio%,$(PIPELINE)),-b)
to_vector = $(PIPELINE_SCRIPT) $(PIPELINE_SCRIPT_FLAGS) $(if $(BIN),-B '$(BIN)') $(1) > $(2).tmp && mv $(2).tmp $(2) || { rm -f $(2).tmp; exit 1; }
PIPELINE_IDXBUILD_FLAGS = $(shell $(PIPELINE_SCRIPT) $(PIPELINE_SCRIPT_FLAGS) -I)
# The script's checksum beside its name: vectors that another version of
# the script made (an upgrade, an edit) are remade, not mixed with new ones.
PIPELINE_ID = $(PIPELINE) $(firstword $(shell cksum < '$(PIPELINE_SCRIPT)'))
PIPELINE_NOTE = the $(PIPELINE) pipeline$(if $(filter recommended,$(PIPELINE)), (make demo PIPELINE=paper: the paper's method), ($(PIPELINE_SCRIPT) $(PIPELINE_SCRIPT_FLAGS)))
else ifeq ($(PIPELINE),paper)
# The last stage: principal axes (pcavec), or summary rows (matstat).
last_stage = $(if $(MATSTAT_FLAGS),matstat $(MATSTAT_FLAGS),pcavec $(PCAVEC_FLAGS))
ifeq ($(MAP),yes)
to_vector = $(BIN)bvh2ang $(BVH2ANG_FLAGS) $(1) | $(BIN)somtrain $(SOMTRAIN_FLAGS) | $(BIN)$(last_stage) -o $(2)
PIPELINE_ID = paper bvh2ang $(BVH2ANG_FLAGS) | somtrain $(SOMTRAIN_FLAGS) | $(last_stage)
else ifeq ($(MAP),no)
to_vector = $(BIN)bvh2ang $(BVH2ANG_FLAGS) $(1) | $(BIN)$(last_stage) -o $(2)
PIPELINE_ID = paper bvh2ang $(BVH2ANG_FLAGS) | $(last_stage)
else
$(error examples/Makefile: MAP is 'yes' (the default) or 'no', not '$(MAP)')
endif
PIPELINE_IDXBUILD_FLAGS =
PIPELINE_NOTE = the paper's method (PIPELINE=paper)
else
$(error examples/Makefile: PIPELINE is 'recommended' (the default), 'paper', 'any', 'studio' or 'studio-any', not '$(PIPELINE)')
endif
# What the index records (idxbuild --pipeline): the pipeline's name, or for
# the paper's method with stage flags (or MAP=no) its stages, which
# mocapidx-search does not run.
PIPELINE_RECORD = $(if $(filter paper,$(PIPELINE)),$(if $(strip $(BVH2ANG_FLAGS)$(SOMTRAIN_FLAGS)$(PCAVEC_FLAGS))$(filter no,$(MAP)),$(strip $(PIPELINE_ID)),paper),$(PIPELINE))

# A stamp: the file named by variable $(1) is rewritten with the value of
# variable $(2) when it holds another (never for make clean), so that what
# depends on it is remade only when that value changes.  (Names, not
# values, as arguments: a value may hold commas.)
same = $(and $(findstring x$(1),x$(2)),$(findstring x$(2),x$(1)))
update_stamp = $(if $(filter-out clean,$(or $(MAKECMDGOALS),all)),$(if $(call same,$(file < $($(1))),$($(2))),,$(shell mkdir -p '$(OUT)' && printf '%s\n' '$($(2))' > '$($(1))')))

# $(OUT)/pipeline.id names the pipeline that made the vectors of OUT (with
# a script's checksum); it is rewritten (and so the vectors remade) only
# when that changes.
PIPELINE_STAMP := $(OUT)/pipeline.id
$(call update_stamp,PIPELINE_STAMP,PIPELINE_ID)

all: $(INDEX)

# No list of motions goes into one command line or one program's string
# (a library of thousands of motions exceeds the kernel's limit on the one
# and awk's on the other): the names go to files, one a line, which the
# recipes read.  $(OUT)/motions.names and $(OUT)/queries.names are written
# through a temporary file and a rename, only when the set of names
# changes, so a motion added or removed remakes what depends on them and an
# unchanged rerun does nothing.  (Set after the other formats below, which
# add their names to NAMES and QNAMES.)
MOTION_LIST := $(OUT)/motions.names
QUERY_LIST := $(OUT)/queries.names
empty :=
space := $(empty) $(empty)
define newline


endef
one_a_line = $(subst $(space),$(newline),$(strip $(1)))

# A motion's vector: to_vector in a subshell, its folder made first when
# the motion is in one; a failure appends the motion's name to
# $(FAILED_LIST) (the lines of parallel jobs are short, so whole) for
# mocapidx-index to report.
FAILED_LIST := $(OUT)/failed.names
vector_recipe = $(if $(filter-out $(OUT)/vec,$(@D)),mkdir -p '$(@D)' && )( $(call $(3),$(1),$(2)) ) \
	$(if $(PROGRESS),&& echo 'vector $*') || { echo '$*' >> '$(FAILED_LIST)'; exit 1; }
$(OUT)/vec/%.vec: $(MOTIONS)/%.bvh.gz $(PIPELINE_STAMP) | $(OUT)/vec
	@$(call vector_recipe,$<,$@,to_vector)
$(OUT)/vec/%.vec: $(MOTIONS)/%.bvh $(PIPELINE_STAMP) | $(OUT)/vec
	@$(call vector_recipe,$<,$@,to_vector)
$(OUT)/query/%.vec: $(QUERIES)/%.bvh.gz $(PIPELINE_STAMP) | $(OUT)/query
	$(call to_vector,$<,$@)
$(OUT)/query/%.vec: $(QUERIES)/%.bvh $(PIPELINE_STAMP) | $(OUT)/query
	$(call to_vector,$<,$@)

# ---- Other formats, through anim2bvh (when it was built: configure found
# libassimp).  NAME.fbx, NAME.glb, NAME.gltf or NAME.dae beside the BVH
# files become $(OUT)/bvh/NAME.bvh (ANIM2BVH_FLAGS, e.g. --fps 30, passed
# to anim2bvh), which goes on as a BVH motion; labels.tsv names them with
# their extension, as it names BVH files.  A BVH file of the same NAME wins.
ANIM2BVH_FLAGS ?=
ifeq ($(HAVE_ANIM2BVH),yes)
anim_names = $(sort $(basename $(notdir $(foreach e,$(ANIM_EXTS),$(wildcard $(1)/*.$(e))))))
NAMES := $(sort $(NAMES) $(basename $(filter $(foreach e,$(ANIM_EXTS),%.$(e)),$(MOTION_FILES))))
QNAMES := $(sort $(QNAMES) $(call anim_names,$(QUERIES)))
VECS := $(NAMES:%=$(OUT)/vec/%.vec)
QVECS := $(QNAMES:%=$(OUT)/query/%.vec)
# The BVH pipeline's recipe: to_vector where the Makefile defines it.
anim_vector = $(if $(value to_vector),$(call to_vector,$(1),$(2)),$(BIN)bvh2ang $(BVH2ANG_FLAGS) $(1) | $(BIN)somtrain $(SOMTRAIN_FLAGS) | $(BIN)pcavec $(PCAVEC_FLAGS) -o $(2))
define anim_rules
$$(OUT)/bvh/%.bvh: $$(MOTIONS)/%.$(1) | $$(OUT)/bvh
	$$(if $$(filter-out $$(OUT)/bvh,$$(@D)),mkdir -p '$$(@D)' && )$$(BIN)anim2bvh $$(ANIM2BVH_FLAGS) -o $$@ $$< \
	  || { echo '$$*' >> '$$(FAILED_LIST)'; exit 1; }
$$(OUT)/bvh/query/%.bvh: $$(QUERIES)/%.$(1) | $$(OUT)/bvh/query
	$$(BIN)anim2bvh $$(ANIM2BVH_FLAGS) -o $$@ $$<
endef
$(foreach e,$(ANIM_EXTS),$(eval $(call anim_rules,$(e))))
$(OUT)/vec/%.vec: $(OUT)/bvh/%.bvh $(PIPELINE_STAMP) | $(OUT)/vec
	@$(call vector_recipe,$<,$@,anim_vector)
$(OUT)/query/%.vec: $(OUT)/bvh/query/%.bvh $(PIPELINE_STAMP) | $(OUT)/query
	$(call anim_vector,$<,$@)
$(OUT)/bvh $(OUT)/bvh/query:
	mkdir -p $@
.PRECIOUS: $(OUT)/bvh/%.bvh $(OUT)/bvh/query/%.bvh
endif
# ---- end of the other formats

# The motions of EXCLUDE left out (after the other formats added theirs).
ifneq ($(EXCLUDE),)
NAMES := $(filter-out $(file < $(EXCLUDE)),$(NAMES))
VECS := $(NAMES:%=$(OUT)/vec/%.vec)
endif

# The name lists (see MOTION_LIST above), written when missing or when
# their names differ; not for `make clean`.
ifneq ($(filter-out clean,$(or $(MAKECMDGOALS),all)),)
ifneq ($(if $(wildcard $(MOTION_LIST)),+)$(file < $(MOTION_LIST)),+$(call one_a_line,$(NAMES)))
$(shell mkdir -p '$(OUT)')
$(file > $(MOTION_LIST).tmp,$(call one_a_line,$(NAMES)))
$(shell mv -f '$(MOTION_LIST).tmp' '$(MOTION_LIST)')
endif
ifneq ($(if $(wildcard $(QUERY_LIST)),+)$(file < $(QUERY_LIST)),+$(call one_a_line,$(QNAMES)))
$(shell mkdir -p '$(OUT)')
$(file > $(QUERY_LIST).tmp,$(call one_a_line,$(QNAMES)))
$(shell mv -f '$(QUERY_LIST).tmp' '$(QUERY_LIST)')
endif
endif

# awk: label[NAME] from the labels.tsv that is the first file operand
# (NAME its first field without the extension; '#' starts a comment).
AWK_LABELS = FILENAME == ARGV[1] { if (!/^\#/ && NF > 0) { f = $$1; sub(/^\.\//, "", f); sub(/\.(bvh(\.gz)?|fbx|glb|gltf|dae)$$/, "", f); label[f] = $$2 }; next }
# The file a recipe writes ($@), through $@.tmp and a rename.
commit = > $@.tmp && mv -f $@.tmp $@ || { rm -f $@.tmp; exit 1; }

# Where the labels come from (LABELS, above); $(OUT)/labels.id names it,
# rewritten (and so the list remade) only when that changes.
LABEL_SOURCE := $(if $(filter auto,$(LABELS)),$(if $(wildcard $(MOTIONS)/labels.tsv),file,folder),$(LABELS))
ifeq ($(filter file folder none,$(LABEL_SOURCE)),)
$(error examples/Makefile: LABELS is 'auto' (the default), 'file', 'folder' or 'none', not '$(LABELS)')
endif
LABEL_FILE := $(if $(filter file,$(LABEL_SOURCE)),$(MOTIONS)/labels.tsv)
LABEL_STAMP := $(OUT)/labels.id
$(call update_stamp,LABEL_STAMP,LABEL_SOURCE)

# The labelled list idxbuild reads: "VECFILE<TAB>LABEL<TAB>ENTRY" for every
# motion of $(MOTION_LIST), ENTRY its name with each '/' made ':', labelled
# from labels.tsv (a motion without a label line is an error, not a
# guess), by its folder or '-'.
$(OUT)/list.tsv: $(LABEL_FILE) $(LABEL_STAMP) $(MOTION_LIST) | $(OUT)
	@echo "labels: $(or $(LABEL_FILE),$(if $(filter folder,$(LABEL_SOURCE)),the folders of $(MOTIONS),'-' for the motions of $(MOTIONS))) -> $@"
	@awk -F'\t' -v out='$(OUT)/vec' -v dir='$(MOTIONS)' -v source='$(LABEL_SOURCE)' ' \
	  $(AWK_LABELS) \
	  NF == 0 { next } \
	  source == "file" && !($$0 in label) { print "examples: " dir "/labels.tsv: no label for " $$0 > "/dev/stderr"; bad = 1; next } \
	  { entry = $$0; gsub("/", ":", entry); \
	    if (source == "file") l = label[$$0]; \
	    else if (source == "folder" && match($$0, /.*\//)) l = substr($$0, 1, RLENGTH - 1); \
	    else l = "-"; \
	    print out "/" $$0 ".vec\t" l "\t" entry } \
	  END { exit bad }' $(or $(LABEL_FILE),/dev/null) $(MOTION_LIST) $(commit)

$(INDEX): $(VECS) $(OUT)/list.tsv
	$(BIN)idxbuild $(PIPELINE_IDXBUILD_FLAGS) --pipeline '$(PIPELINE_RECORD)' $(IDXBUILD_FLAGS) -o $@ -f $(OUT)/list.tsv

# The queries with their labels, "NAME<TAB>LABEL" (LABEL empty for a query
# that QUERIES/labels.tsv, if there is one, does not name).
$(OUT)/queries.tsv: $(QUERY_LIST) $(wildcard $(QUERIES)/labels.tsv) | $(OUT)
	@awk -F'\t' ' \
	  $(AWK_LABELS) \
	  NF > 0 { print $$0 "\t" label[$$0] }' \
	  $(or $(wildcard $(QUERIES)/labels.tsv),/dev/null) $(QUERY_LIST) $(commit)

# Rank the index against each query motion (not in the index).
query: $(INDEX) $(QVECS) $(OUT)/queries.tsv
	@while IFS=$$'\t' read -r q label <&3; do \
	  echo "== query $$q ($${label:-unlabelled}): best matches in $(INDEX)"; \
	  $(BIN)idxquery $(IDXQUERY_FLAGS) $(INDEX) $(OUT)/query/$$q.vec || exit 1; \
	done 3< $(OUT)/queries.tsv

# Leave-one-out precision/recall over the labelled index.
eval: $(OUT)/eval.tsv
	@cat $<
$(OUT)/eval.tsv: $(INDEX)
	$(BIN)idxeval --sweep $(IDXEVAL_FLAGS) $< > $@

# The precision/recall curve (the paper's Figure 4) as a PNG, with gnuplot.
figure: $(OUT)/pr.png
$(OUT)/pr.png: $(OUT)/eval.tsv $(EXAMPLES)/pr.gnuplot
	gnuplot -e "infile='$<'; outfile='$@'" $(EXAMPLES)/pr.gnuplot

$(OUT) $(OUT)/vec $(OUT)/query:
	mkdir -p $@

clean:
	rm -rf $(OUT)

.PHONY: all query eval figure clean

# What `make demo` at the top shows a newcomer: retrieval by example, then
# how well the index separates its classes.
demo: $(INDEX)
	@echo "Indexed $(words $(NAMES)) motions into $(INDEX) with $(PIPELINE_NOTE)."
	@$(MAKE) --no-print-directory -f $(lastword $(MAKEFILE_LIST)) query
	@echo "== leave-one-out evaluation (idxeval): per label the best-F1 epsilon, precision at 5 and mAP; then hubness"
	@$(BIN)idxeval $(IDXEVAL_FLAGS) $(INDEX) | cat -s
	@echo "(The whole epsilon sweep: make -f examples/Makefile eval OUT=...; the precision/recall plot: the figure target.)"
	@$(MAKE) --no-print-directory -f $(lastword $(MAKEFILE_LIST)) $(OUT)/sheet.html
	@echo "== the queries and their matches as stick figures (idxsheet): open $(OUT)/sheet.html in a browser"

.PHONY: demo

# ---------------------------------------------------------------- contact sheet
# make sheet: the answers of the queries as one self-contained HTML page of
# stick figures (idxsheet, see idxsheet(1)): $(OUT)/sheet.html; and the
# strips of the queries (bvh2pos | pos2svg) under PICTURES: for the bundled
# queries, the README's pictures in examples/pictures, else OUT/pictures.
# idxsheet finds each motion by name in MOTIONS and QUERIES; the query
# column is set to the query's file name.
PICTURES ?= $(if $(filter $(EXAMPLES)/queries,$(QUERIES)),$(EXAMPLES)/pictures,$(OUT)/pictures)
SHEET_FLAGS ?=
PICTURE_FLAGS ?= -n 6

sheet: $(OUT)/sheet.html $(QNAMES:%=$(PICTURES)/%.svg)
	@echo "Contact sheet: $(OUT)/sheet.html; pictures: $(PICTURES)/QUERY.svg for the $(words $(QNAMES)) queries of $(QUERIES)"

$(OUT)/answers.tsv: $(INDEX) $(QVECS) $(QUERY_LIST)
	@(while read -r q <&3; do \
	  $(BIN)idxquery $(IDXQUERY_FLAGS) $(INDEX) $(OUT)/query/$$q.vec | \
	    awk -F'\t' -v OFS='\t' -v q="$$q" '$$1 == "query" && $$2 == "rank" { next } { $$1 = q; print }' || exit 1; \
	done 3< $(QUERY_LIST)) $(commit)

$(OUT)/sheet.html: $(OUT)/answers.tsv
	@echo "sheet: $< -> $@"
	@$(BIN)idxsheet $(SHEET_FLAGS) -d $(MOTIONS) -d $(QUERIES) -o $@ $<

picture = mkdir -p $(PICTURES) && $(BIN)bvh2pos $(1) | $(BIN)pos2svg $(PICTURE_FLAGS) \
	--title "$(2) ($$(awk -F'\t' -v q='$(notdir $(1))' '$$1 == q { print $$2 }' $(QUERIES)/labels.tsv))" -o $(3)
$(PICTURES)/%.svg: $(QUERIES)/%.bvh.gz
	$(call picture,$<,$*,$@)
$(PICTURES)/%.svg: $(QUERIES)/%.bvh
	$(call picture,$<,$*,$@)

.PHONY: sheet
