# examples/Makefile - build a motion index from BVH files, query it, evaluate it.
#
# The whole mocapidx method as make rules: every motion goes through
# bvh2ang | somtrain | pcavec to one index vector (a pattern rule, so
# `make -j` converts motions in parallel and only changed motions are
# redone), idxbuild collects the vectors with their labels into one index,
# idxquery ranks the index against motions that are not in it, and idxeval
# measures precision and recall by leave-one-out.
#
#   make -f examples/Makefile                    # the index of examples/motions
#   make -f examples/Makefile query eval         # ranked matches, precision/recall
#   make -f examples/Makefile MOTIONS=~/mocap OUT=/tmp/idx   # your own BVH files
#
# MOTIONS holds NAME.bvh.gz (or NAME.bvh) files and a labels.tsv of
# "FILE<TAB>LABEL" lines ('#' starts a comment); QUERIES likewise.  BIN is a
# prefix for the programs (empty: found on PATH; the top-level `make demo`
# points it at the build directory).  The *_FLAGS variables pass options to
# each stage, e.g. SOMTRAIN_FLAGS='-x 12 -y 12'.

EXAMPLES := $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))
MOTIONS ?= $(EXAMPLES)/motions
QUERIES ?= $(EXAMPLES)/queries
OUT ?= out
BIN ?=

BVH2ANG_FLAGS ?=
SOMTRAIN_FLAGS ?=
PCAVEC_FLAGS ?=
IDXBUILD_FLAGS ?=
IDXQUERY_FLAGS ?= -H -k 5
IDXEVAL_FLAGS ?=

# A failing stage must fail the whole pipeline, not only the last program.
SHELL := /bin/bash
.SHELLFLAGS := -o pipefail -c
.DELETE_ON_ERROR:

motion_names = $(sort $(patsubst %.bvh,%,$(patsubst %.bvh.gz,%,$(notdir $(wildcard $(1)/*.bvh.gz $(1)/*.bvh)))))
NAMES := $(call motion_names,$(MOTIONS))
QNAMES := $(call motion_names,$(QUERIES))
VECS := $(NAMES:%=$(OUT)/vec/%.vec)
QVECS := $(QNAMES:%=$(OUT)/query/%.vec)
INDEX := $(OUT)/motions.idx

all: $(INDEX)

# One motion -> one index vector.  pcavec writes through a temporary file
# and renames, so an interrupted build leaves no half-written vector.
$(OUT)/vec/%.vec: $(MOTIONS)/%.bvh.gz | $(OUT)/vec
	$(BIN)bvh2ang $(BVH2ANG_FLAGS) $< | $(BIN)somtrain $(SOMTRAIN_FLAGS) | $(BIN)pcavec $(PCAVEC_FLAGS) -o $@
$(OUT)/vec/%.vec: $(MOTIONS)/%.bvh | $(OUT)/vec
	$(BIN)bvh2ang $(BVH2ANG_FLAGS) $< | $(BIN)somtrain $(SOMTRAIN_FLAGS) | $(BIN)pcavec $(PCAVEC_FLAGS) -o $@
$(OUT)/query/%.vec: $(QUERIES)/%.bvh.gz | $(OUT)/query
	$(BIN)bvh2ang $(BVH2ANG_FLAGS) $< | $(BIN)somtrain $(SOMTRAIN_FLAGS) | $(BIN)pcavec $(PCAVEC_FLAGS) -o $@
$(OUT)/query/%.vec: $(QUERIES)/%.bvh | $(OUT)/query
	$(BIN)bvh2ang $(BVH2ANG_FLAGS) $< | $(BIN)somtrain $(SOMTRAIN_FLAGS) | $(BIN)pcavec $(PCAVEC_FLAGS) -o $@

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

# The labelled list idxbuild reads: "VECFILE<TAB>LABEL" for every motion of
# labels.tsv (a motion without a label line is an error, not a guess).
$(OUT)/list.tsv: $(MOTIONS)/labels.tsv | $(OUT)
	@echo "labels: $< -> $@"
	@awk -F'\t' -v out='$(OUT)/vec' -v dir='$(MOTIONS)' ' \
	  /^#/ || NF == 0 { next } \
	  { f = $$1; sub(/\.(bvh(\.gz)?|fbx|glb|gltf|dae)$$/, "", f); label[f] = $$2 } \
	  END { n = split("$(NAMES)", names, " "); bad = 0; \
	        for (i = 1; i <= n; i++) { \
	          if (!(names[i] in label)) { print "examples: " dir "/labels.tsv: no label for " names[i] > "/dev/stderr"; bad = 1 } \
	          else print out "/" names[i] ".vec\t" label[names[i]] } \
	        exit bad }' $< > $@

$(INDEX): $(VECS) $(OUT)/list.tsv
	$(BIN)idxbuild $(IDXBUILD_FLAGS) -o $@ -f $(OUT)/list.tsv

# Rank the index against each query motion (not in the index).
query: $(INDEX) $(QVECS)
	@for q in $(QNAMES); do \
	  label=$$(awk -F'\t' -v q="$$q" '{ f = $$1; sub(/\.(bvh(\.gz)?|fbx|glb|gltf|dae)$$/, "", f) } f == q { print $$2 }' $(QUERIES)/labels.tsv 2>/dev/null); \
	  echo "== query $$q ($${label:-unlabelled}): best matches in $(INDEX)"; \
	  $(BIN)idxquery $(IDXQUERY_FLAGS) $(INDEX) $(OUT)/query/$$q.vec || exit 1; \
	done

# Leave-one-out precision/recall over the labelled index.
eval: $(OUT)/eval.tsv
	@cat $<
$(OUT)/eval.tsv: $(INDEX)
	$(BIN)idxeval $(IDXEVAL_FLAGS) $< > $@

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
	@echo "Indexed $(words $(NAMES)) motions into $(INDEX)."
	@$(MAKE) --no-print-directory -f $(lastword $(MAKEFILE_LIST)) query
	@echo "== leave-one-out evaluation (idxeval): best-F1 epsilon per label, then mean average precision"
	@$(BIN)idxeval $(IDXEVAL_FLAGS) $(INDEX) | \
	  awk -F'\t' '$$1 == "kind" && n++ { print (n > 2 ? "\n" : "") $$0 } $$1 == "best" || $$1 == "map"'
	@echo "(The whole epsilon sweep: make -f examples/Makefile eval OUT=...; the precision/recall plot: the figure target.)"

.PHONY: demo
