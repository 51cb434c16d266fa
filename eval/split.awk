# split.awk - the held-out splits of a labelled CMU set, for
# eval/evaluate.sh and eval/evaluate-cross.sh.
#
# Usage: awk -F'\t' -v want=index|queries [-v swapped=1] -f split.awk LIST
#
# LIST is an idxbuild list (VECTOR<TAB>LABEL lines) whose vector files are
# named after CMU takes, SUBJECT_TAKE.vec (a SOURCE- prefix before the
# name is ignored).  It prints the lines of the index (want=index) or of
# its queries (want=queries).  A class whose motions all come from one
# subject is split by take (odd takes in the index, even takes query), any
# other class by subject (odd subjects in the index, even subjects query).
# With swapped set, the second split: the sides swapped, except that a
# class whose swapped index would hold fewer than 2 motions keeps its
# first sides.
{
    n = $1; sub(/.*\//, "", n); sub(/\.vec$/, "", n); sub(/^.*-/, "", n)
    subj = n; sub(/_.*/, "", subj); take = n; sub(/^[^_]*_?/, "", take)
    line[NR] = $0; lab[NR] = $2; s[NR] = subj; t[NR] = take
    if (!(($2, subj) in seen)) { seen[$2, subj] = 1; nsubj[$2]++ }
}
END {
    for (i = 1; i <= NR; i++) {
        odd[i] = (nsubj[lab[i]] == 1 ? t[i] : s[i]) % 2
        if (!odd[i]) even[lab[i]]++
    }
    for (i = 1; i <= NR; i++) {
        inindex = odd[i] == 1
        if (swapped != "" && even[lab[i]] >= 2) inindex = !inindex
        if ((want == "index") == inindex) print line[i]
    }
}
