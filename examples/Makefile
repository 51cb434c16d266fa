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
# Changing PIPELINE or those flags remakes the vectors of OUT.
# IDXBUILD_FLAGS, IDXQUERY_FLAGS and IDXEVAL_FLAGS pass options to the index
# stages with either pipeline.
#
# MOTIONS holds NAME.bvh.gz (or NAME.bvh) files and a labels.tsv of
# "FILE<TAB>LABEL" lines ('#' starts a comment); QUERIES likewise.  BIN is a
# prefix for the programs (empty: found on PATH; the top-level `make demo`
# points it at the build directory).

EXAMPLES := $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))
MOTIONS ?= $(EXAMPLES)/motions
QUERIES ?= $(EXAMPLES)/queries
OUT ?= out
BIN ?=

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
NAMES := $(call motion_names,$(MOTIONS))
QNAMES := $(call motion_names,$(QUERIES))
VECS := $(NAMES:%=$(OUT)/vec/%.vec)
QVECS := $(QNAMES:%=$(OUT)/query/%.vec)
INDEX := $(OUT)/motions.idx

# One motion ($1) -> one index vector ($2), written through a temporary
# file and renamed, so an interrupted build leaves no half-written vector.
ifeq ($(PIPELINE),recommended)
SCRIPTS ?= $(EXAMPLES)/../scripts
PIPELINE_SCRIPT = $(SCRIPTS)/pipeline
to_vector = $(PIPELINE_SCRIPT) $(if $(BIN),-B '$(BIN)') $(1) > $(2).tmp && mv $(2).tmp $(2) || { rm -f $(2).tmp; exit 1; }
PIPELINE_IDXBUILD_FLAGS = $(shell $(PIPELINE_SCRIPT) -I)
PIPELINE_ID = recommended
PIPELINE_NOTE = the recommended pipeline (make demo PIPELINE=paper: the paper's method)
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
$(error examples/Makefile: PIPELINE is 'recommended' (the default) or 'paper', not '$(PIPELINE)')
endif

# $(OUT)/pipeline.id names the pipeline that made the vectors of OUT; it is
# rewritten (and so the vectors remade) only when that changes.
PIPELINE_STAMP := $(OUT)/pipeline.id
ifneq ($(filter-out clean,$(or $(MAKECMDGOALS),all)),)
ifneq ($(file < $(PIPELINE_STAMP)),$(PIPELINE_ID))
$(shell mkdir -p '$(OUT)' && printf '%s\n' '$(PIPELINE_ID)' > '$(PIPELINE_STAMP)')
endif
endif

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

$(OUT)/vec/%.vec: $(MOTIONS)/%.bvh.gz $(PIPELINE_STAMP) | $(OUT)/vec
	$(call to_vector,$<,$@)
$(OUT)/vec/%.vec: $(MOTIONS)/%.bvh $(PIPELINE_STAMP) | $(OUT)/vec
	$(call to_vector,$<,$@)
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
ANIM_EXTS := fbx glb gltf dae
ifneq ($(shell command -v '$(BIN)anim2bvh' 2>/dev/null),)
anim_names = $(sort $(basename $(notdir $(foreach e,$(ANIM_EXTS),$(wildcard $(1)/*.$(e))))))
NAMES := $(sort $(NAMES) $(call anim_names,$(MOTIONS)))
QNAMES := $(sort $(QNAMES) $(call anim_names,$(QUERIES)))
VECS := $(NAMES:%=$(OUT)/vec/%.vec)
QVECS := $(QNAMES:%=$(OUT)/query/%.vec)
# The BVH pipeline's recipe: to_vector where the Makefile defines it.
anim_vector = $(if $(value to_vector),$(call to_vector,$(1),$(2)),$(BIN)bvh2ang $(BVH2ANG_FLAGS) $(1) | $(BIN)somtrain $(SOMTRAIN_FLAGS) | $(BIN)pcavec $(PCAVEC_FLAGS) -o $(2))
define anim_rules
$$(OUT)/bvh/%.bvh: $$(MOTIONS)/%.$(1) | $$(OUT)/bvh
	$$(BIN)anim2bvh $$(ANIM2BVH_FLAGS) -o $$@ $$<
$$(OUT)/bvh/query/%.bvh: $$(QUERIES)/%.$(1) | $$(OUT)/bvh/query
	$$(BIN)anim2bvh $$(ANIM2BVH_FLAGS) -o $$@ $$<
endef
$(foreach e,$(ANIM_EXTS),$(eval $(call anim_rules,$(e))))
$(OUT)/vec/%.vec: $(OUT)/bvh/%.bvh $(PIPELINE_STAMP) | $(OUT)/vec
	$(call anim_vector,$<,$@)
$(OUT)/query/%.vec: $(OUT)/bvh/query/%.bvh $(PIPELINE_STAMP) | $(OUT)/query
	$(call anim_vector,$<,$@)
$(OUT)/bvh $(OUT)/bvh/query:
	mkdir -p $@
.PRECIOUS: $(OUT)/bvh/%.bvh $(OUT)/bvh/query/%.bvh
endif
# ---- end of the other formats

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
AWK_LABELS = FILENAME == ARGV[1] { if (!/^\#/ && NF > 0) { f = $$1; sub(/\.(bvh(\.gz)?|fbx|glb|gltf|dae)$$/, "", f); label[f] = $$2 }; next }
# The file a recipe writes ($@), through $@.tmp and a rename.
commit = > $@.tmp && mv -f $@.tmp $@ || { rm -f $@.tmp; exit 1; }

# The labelled list idxbuild reads: "VECFILE<TAB>LABEL" for every motion of
# $(MOTION_LIST), labelled from labels.tsv (a motion without a label line
# is an error, not a guess).
$(OUT)/list.tsv: $(MOTIONS)/labels.tsv $(MOTION_LIST) | $(OUT)
	@echo "labels: $< -> $@"
	@awk -F'\t' -v out='$(OUT)/vec' -v dir='$(MOTIONS)' ' \
	  $(AWK_LABELS) \
	  NF == 0 { next } \
	  !($$0 in label) { print "examples: " dir "/labels.tsv: no label for " $$0 > "/dev/stderr"; bad = 1; next } \
	  { print out "/" $$0 ".vec\t" label[$$0] } \
	  END { exit bad }' $< $(MOTION_LIST) $(commit)

$(INDEX): $(VECS) $(OUT)/list.tsv
	$(BIN)idxbuild $(PIPELINE_IDXBUILD_FLAGS) $(IDXBUILD_FLAGS) -o $@ -f $(OUT)/list.tsv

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
