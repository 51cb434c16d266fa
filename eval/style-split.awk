# style-split.awk - a studio library's split held out by style, for
# eval/evaluate-studio.sh and eval/block-frontier.sh.
#
# Usage: awk -F'\t' [-v styles='A|B|...'] -f style-split.awk LIST > INDEX 2> QUERIES
#
# LIST is an idxbuild list (VECTOR<TAB>LABEL lines) whose vector files are
# named PREFIX_ACTION_STYLE_ID.vec (bandai2-dev's names).  A line whose STYLE
# is one of styles (default active|elderly|exhausted|feminine) goes to
# standard output, the index's list; every other line to standard error,
# the queries' list.
BEGIN { if (styles == "") styles = "active|elderly|exhausted|feminine" }
{
    n = $1; sub(/.*\//, "", n); k = split(n, f, "_")
    if (f[k - 1] ~ "^(" styles ")$") print > "/dev/stdout"; else print > "/dev/stderr"
}
