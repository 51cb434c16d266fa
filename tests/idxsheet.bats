#!/usr/bin/env bats
# idxsheet: idxquery's TSV to a self-contained HTML contact sheet.
load common

EX="$MOCAPIDX_SRCDIR/examples"

# A small index of three bundled motions (a walk, a run, a dance) and the
# answer to two queries (a walk and a run), as idxquery writes it with -H;
# the query column is set to the query files' names.
setup_file() {
    local d="$BATS_FILE_TMPDIR" f
    for f in 02_01:walk 02_03:run 05_03:dance; do
        bvh2ang "$EX/motions/${f%:*}.bvh.gz" | somtrain | pcavec -o "$d/${f%:*}.vec"
        printf '%s\t%s\n' "$d/${f%:*}.vec" "${f#*:}"
    done > "$d/list.tsv"
    idxbuild -o "$d/small.idx" -f "$d/list.tsv"
    for f in 08_03 09_06; do
        bvh2ang "$EX/queries/$f.bvh.gz" | somtrain | pcavec -o "$d/$f.vec"
        idxquery -H -k 3 "$d/small.idx" < "$d/$f.vec" > "$d/$f.raw"
        awk -F'\t' -v OFS='\t' -v q="$f" 'NR > 1 { $1 = q } 1' "$d/$f.raw" > "$d/$f.tsv"
    done
    { cat "$d/08_03.tsv"; sed 1d "$d/09_06.tsv"; } > "$d/two.tsv"
}

setup() {
    T="$BATS_TEST_TMPDIR"
    D="$BATS_FILE_TMPDIR"
}

# parses FILE...: each page is polyglot: well-formed XML (xmllint), and an
# HTML5 parser (python3-html5lib: the WHATWG algorithm that browsers follow)
# reads it with no parse error (doctype, attribute syntax, trailing "/" on
# an HTML element, mis-nesting, a second body ...), as UTF-8, into the same
# tree as the XML parser (same elements, attributes and text: nothing that a
# browser would close, move or insert), of HTML and SVG elements that exist.
# Not libxml2's HTML4 parser (xmllint --html): it reports "error parsing
# attribute name" when the "/" of a "/>" is the last byte of one of its
# 4000-byte reads, so its verdict moved with the length of the paths that
# the page holds.
parses() {
    xmllint --noout "$@" || return 1
    local py
    py=$(find_python html5lib) || {
        echo "parses: no python3 with html5lib (Debian package python3-html5lib)" >&2
        return 1
    }
    "$py" - "$@" <<'EOF'
import sys
import xml.etree.ElementTree as ET
import html5lib
from html5lib.constants import E

HTML = ("a abbr address area article aside audio b base bdi bdo blockquote body br button "
        "canvas caption cite code col colgroup data datalist dd del details dfn dialog div dl dt "
        "em embed fieldset figcaption figure footer form h1 h2 h3 h4 h5 h6 head header hgroup hr "
        "html i iframe img input ins kbd label legend li link main map mark menu meta meter nav "
        "noscript object ol optgroup option output p picture pre progress q rp rt ruby s samp "
        "script search section select slot small source span strong style sub summary sup table "
        "tbody td template textarea tfoot th thead time title tr track u ul var video wbr").split()
SVG = ("a animate animateMotion animateTransform circle clipPath defs desc ellipse filter "
       "foreignObject g image line linearGradient marker mask metadata mpath path pattern "
       "polygon polyline radialGradient rect set stop style svg switch symbol text textPath "
       "title tspan use view").split()
NS = {"http://www.w3.org/1999/xhtml": ("HTML", set(HTML)),
      "http://www.w3.org/2000/svg": ("SVG", set(SVG))}

def local(name):
    return name.rsplit("}", 1)[-1]

def tokens(el, out):
    """The element's start, text, children, end, then its tail; comments drop out."""
    if isinstance(el.tag, str):
        out.append(("<", local(el.tag), tuple(sorted((local(k), v) for k, v in el.attrib.items()))))
        out.append(("t", el.text or ""))
        for c in el:
            tokens(c, out)
        out.append((">", local(el.tag)))
    out.append(("t", el.tail or ""))

def stream(root):
    raw, out = [], []
    tokens(root, raw)
    text = ""
    for t in raw + [None]:
        if t is not None and t[0] == "t":
            text += t[1]
            continue
        text = " ".join(text.split())
        if text:
            out.append(("t", text))
        text = ""
        if t is not None:
            out.append(t)
    return out

def show(t):
    if t is None:
        return "the end of the page"
    if t[0] == "<":
        return "<%s%s>" % (t[1], "".join(' %s="%s"' % a for a in t[2]))
    if t[0] == ">":
        return "</%s>" % t[1]
    return "text %r" % t[1][:60]

def check(path):
    errs = []
    data = open(path, "rb").read()
    try:
        xroot = ET.fromstring(data)
    except ET.ParseError as e:
        return ["%s: not well-formed XML: %s" % (path, e)]
    p = html5lib.HTMLParser(namespaceHTMLElements=True)
    hroot = p.parse(data, useChardet=False)
    for (line, col), code, dv in p.errors:
        msg = E.get(code, code)
        try:
            msg = msg % dv
        except (TypeError, KeyError, ValueError):
            pass
        errs.append("%s:%s:%s: HTML5 parse error: %s" % (path, line, col, msg))
    if p.documentEncoding != "utf-8":
        errs.append("%s: read as %s, not utf-8 (no <meta charset=\"utf-8\"/>?)" % (path, p.documentEncoding))
    for el in hroot.iter():
        if not isinstance(el.tag, str):
            continue
        ns = el.tag[1:].split("}")[0] if el.tag.startswith("{") else ""
        kind, names = NS.get(ns, (ns or "no namespace", set()))
        if local(el.tag) not in names:
            errs.append("%s: <%s> is not an element of %s" % (path, local(el.tag), kind))
    if local(xroot.tag) != "html" or [local(c.tag) for c in xroot] != ["head", "body"]:
        errs.append("%s: the root is not <html> holding <head> then <body>" % path)
    xs, hs = stream(xroot), stream(hroot)
    for i in range(max(len(xs), len(hs))):
        x = xs[i] if i < len(xs) else None
        h = hs[i] if i < len(hs) else None
        if x != h:
            errs.append("%s: an HTML5 parser builds another tree than the XML one: after %s, XML has %s, HTML5 has %s"
                        % (path, show(xs[i - 1]) if i else "the start", show(x), show(h)))
            break
    return errs

bad = 0
for f in sys.argv[1:]:
    for e in check(f):
        print(e, file=sys.stderr)
        bad = 1
sys.exit(bad)
EOF
}

@test "idxsheet: --help prints the usage on stdout and exits 0; -h too" {
    run idxsheet --help
    expect_status 0 "Usage: idxsheet [OPTION]... -d DIR [FILE]"
    [[ "$output" == *"--dir=DIR"* && "$output" == *"--list=FILE"* ]]
    run idxsheet -h
    expect_status 0 "Usage: idxsheet"
}

@test "idxsheet: --version names the program and the package" {
    run idxsheet --version
    expect_status 0 "idxsheet (mocapidx) "
}

@test "idxsheet: usage errors: an unknown option, no -d nor -l, bad values, two operands" {
    run idxsheet --bogus
    expect_status 2 "Try 'idxsheet --help' for more information."
    run idxsheet "$D/two.tsv"
    expect_status 2 "idxsheet: Give the motions' directory with -d DIR (or a list file with -l)."
    run idxsheet -d "$EX/motions" -n 0 "$D/two.tsv"
    expect_status 2 "idxsheet: -n must be between 1 and 1000, not 0."
    run idxsheet -d "$EX/motions" --view sideways "$D/two.tsv"
    expect_status 2 "idxsheet: --view takes side, front or top, not 'sideways'."
    run idxsheet -d "$EX/motions" --size 90 "$D/two.tsv"
    expect_status 2 "idxsheet: --size takes WIDTHxHEIGHT in pixels, such as 90x150, not '90'."
    run idxsheet -d "$EX/motions" --size 90x9000 "$D/two.tsv"
    expect_status 2 "--size's height must be between 16 and 8192, not 9000."
    run idxsheet -d "$EX/motions" "$D/two.tsv" "$D/two.tsv"
    expect_status 2 "Try 'idxsheet --help'"
    args=(); for i in $(seq 65); do args+=(-d "$EX/motions"); done
    run idxsheet "${args[@]}" "$D/two.tsv"
    expect_status 2 "idxsheet: At most 64 directories (-d) are searched."
}

@test "idxsheet: a small index's answer: a page that parses, names every match, fetches nothing" {
    idxsheet -d "$EX/motions" -d "$EX/queries" -o "$T/sheet.html" < "$D/two.tsv"
    parses "$T/sheet.html"
    # Every match by name, in its row, with its label and rank.
    sed 1d "$D/two.tsv" | while IFS=$'\t' read -r q rank name label cos angle; do
        n=$(xpath_count "//tr[td[@class='name']='$name'][td[@class='label']='$label'][td[1]='$rank']" "$T/sheet.html")
        [ "$n" -ge 1 ] || { echo "no row for $q $rank $name" >&2; exit 1; }
    done
    [ "$(xpath_count "//tr[@class='match']" "$T/sheet.html")" -eq "$(sed 1d "$D/two.tsv" | wc -l)" ]
    # Two queries, two sections, each with its query drawn on top.
    [ "$(xpath_count "//section" "$T/sheet.html")" -eq 2 ]
    [ "$(xpath_count "//section[1]/h2/span[.='08_03']" "$T/sheet.html")" -eq 1 ]
    [ "$(xpath_count "//section[2]/h2/span[.='09_06']" "$T/sheet.html")" -eq 1 ]
    [ "$(xpath_count "//div[@class='query']//*[local-name()='svg'][@class='mocapidx-strip']" "$T/sheet.html")" -eq 2 ]
    # A strip of 8 poses and an animation per match; no note.
    [ "$(xpath_count "//tr[@class='match']//*[local-name()='svg'][@class='mocapidx-strip']" "$T/sheet.html")" -eq 6 ]
    [ "$(xpath_count "//tr[@class='match']//*[local-name()='svg'][@class='mocapidx-animation']" "$T/sheet.html")" -eq 6 ]
    [ "$(xpath_count "(//tr[@class='match'])[1]//*[local-name()='g'][@class='pose']" "$T/sheet.html")" -eq 8 ]
    [ "$(xpath_count "//*[@class='note']" "$T/sheet.html")" -eq 0 ]
    # Self-contained: no URL of any kind, no script, no external reference.
    ! grep -q 'http://' "$T/sheet.html"
    ! grep -q 'https://' "$T/sheet.html"
    ! grep -q '//' "$T/sheet.html"
    ! grep -qi '<script\|<link\|<img\|@import\|url(' "$T/sheet.html"
}

@test "idxsheet: with or without idxquery's -H header, the same page; deterministic" {
    idxsheet -d "$EX/motions" -d "$EX/queries" "$D/08_03.tsv" > "$T/a.html"
    sed 1d "$D/08_03.tsv" | idxsheet -d "$EX/motions" -d "$EX/queries" > "$T/b.html"
    cmp "$T/a.html" "$T/b.html"
    idxsheet -d "$EX/motions" -d "$EX/queries" "$D/08_03.tsv" > "$T/c.html"
    cmp "$T/a.html" "$T/c.html"
}

@test "idxsheet: missing files and refused names are rows with a note, not an abort" {
    printf 'q\t1\t02_01\twalk\t0.9\t25\nq\t2\tnosuch\twalk\t0.8\t36\nq\t3\t../motions/02_01\twalk\t0.7\t45\nq\t4\tsub/02_01\trun\t0.6\t53\nq\t5\t..\trun\t0.5\t60\n' > "$T/m.tsv"
    mkdir -p "$T/sub"
    run idxsheet -d "$EX/motions" -o "$T/m.html" "$T/m.tsv"
    expect_status 0
    parses "$T/m.html"
    [ "$(xpath_count "//tr[@class='match']" "$T/m.html")" -eq 5 ]
    [ "$(xpath_count "//tr[@class='match'][td[@class='name']='02_01']//*[local-name()='svg']" "$T/m.html")" -eq 2 ]
    grep -qF "Not found: no nosuch.bvh or nosuch.bvh.gz in $EX/motions." "$T/m.html"
    grep -qF "Not looked up: the name &#39;../motions/02_01&#39; holds &#39;/&#39; or &#39;..&#39;." "$T/m.html"
    grep -qF "the name &#39;sub/02_01&#39; holds" "$T/m.html"
    grep -qF "the name &#39;..&#39; holds" "$T/m.html"
    [ "$(xpath_count "//td[@class='note']" "$T/m.html")" -eq 4 ]
    # The query "q" is not found either: a note in its place.
    [ "$(xpath_count "//div[@class='query']/div[@class='note']" "$T/m.html")" -eq 1 ]
}

@test "idxsheet: text from the input is escaped; no markup from data reaches the page" {
    printf '<q>\t1\t02_01\t<script>alert(1)</script>\t0.9\t25\n<q>\t2\ta&b"c\tx'"'"'y\t0.8\t36\n' > "$T/e.tsv"
    idxsheet -d "$EX/motions" "$T/e.tsv" > "$T/e.html"
    parses "$T/e.html"
    ! grep -qi '<script' "$T/e.html"
    grep -qF '&lt;script&gt;alert(1)&lt;/script&gt;' "$T/e.html"
    grep -qF '<td class="name">a&amp;b&quot;c</td><td class="label">x&#39;y</td>' "$T/e.html"
    grep -qF 'Query <span class="name">&lt;q&gt;</span>' "$T/e.html"
    # A directory name with markup in a note.
    mkdir -p "$T/<d>"
    printf 'q\t1\tnosuch\tx\t0.9\t25\n' | idxsheet -d "$T/<d>" > "$T/f.html"
    parses "$T/f.html"
    grep -qF "in $T/&lt;d&gt;." "$T/f.html"
}

@test "idxsheet: NAME.bvh as well as NAME.bvh.gz; the first directory that has it wins" {
    mkdir -p "$T/plain" "$T/other"
    gzip -dc "$EX/motions/02_03.bvh.gz" > "$T/plain/02_01.bvh"
    printf '02_03\t1\t02_01\twalk\t0.9\t25\n' > "$T/one.tsv"
    cp "$EX/motions/02_03.bvh.gz" "$T/other/"
    idxsheet -d "$EX/motions" "$T/one.tsv" > "$T/gz.html"
    idxsheet -d "$T/plain" -d "$EX/motions" "$T/one.tsv" > "$T/plain.html"
    idxsheet -d "$T/other" -d "$EX/motions" -d "$T/plain" "$T/one.tsv" > "$T/second.html"
    parses "$T/plain.html"
    # The plain file holds the run, so its strip differs; order decides.
    ! cmp -s "$T/gz.html" "$T/plain.html"
    cmp "$T/gz.html" "$T/second.html"
    # The same motion plain or gzip: the same drawing.
    gzip -dc "$EX/motions/02_01.bvh.gz" > "$T/plain/02_01.bvh"
    cp "$EX/motions/02_03.bvh.gz" "$T/plain/"
    idxsheet -d "$T/plain" "$T/one.tsv" > "$T/plain2.html"
    cmp "$T/gz.html" "$T/plain2.html"
}

@test "idxsheet: -l LIST names the files; bad list files are errors with the line" {
    mkdir -p "$T/x"
    gzip -dc "$EX/motions/02_01.bvh.gz" > "$T/x/walk.bvh"
    printf '# motions\n\n%s\n%s\n' "$T/x/walk.bvh" "$EX/motions/02_03.bvh.gz" > "$T/list"
    printf 'q\t1\twalk\twalk\t0.9\t25\nq\t2\t02_03\trun\t0.8\t36\nq\t3\t05_03\tdance\t0.7\t45\n' > "$T/l.tsv"
    idxsheet -l "$T/list" "$T/l.tsv" > "$T/l.html"
    parses "$T/l.html"
    [ "$(xpath_count "//tr[@class='match'][td[@class='name']='walk']//*[local-name()='svg']" "$T/l.html")" -eq 2 ]
    [ "$(xpath_count "//tr[@class='match'][td[@class='name']='02_03']//*[local-name()='svg']" "$T/l.html")" -eq 2 ]
    grep -qF "Not found: no 05_03.bvh or 05_03.bvh.gz in no directory nor the list." "$T/l.html"
    # The list first, then the directories.
    idxsheet -l "$T/list" -d "$EX/motions" "$T/l.tsv" > "$T/l2.html"
    [ "$(xpath_count "//tr[@class='match'][td[@class='name']='05_03']//*[local-name()='svg']" "$T/l2.html")" -eq 2 ]
    cd "$T"
    mkdir -p m && cp "$EX/motions/02_01.bvh.gz" m/
    printf 'x/walk.bvh\nx/walk.txt\n' > bad
    run idxsheet -l bad l.tsv
    expect_error 1 "idxsheet: bad:2: 'x/walk.txt' is not a .bvh or .bvh.gz file name."
    printf 'x/walk.bvh\nm/02_01.bvh.gz\nx/../m/02_01.bvh.gz\n' > dup
    run idxsheet -l dup l.tsv
    expect_error 1 "idxsheet: dup:3: 'x/../m/02_01.bvh.gz' names motion '02_01' again (first listed as 'm/02_01.bvh.gz')."
    run idxsheet -l "$T/nosuch" "$T/l.tsv"
    expect_error 1 "idxsheet: $T/nosuch:"
}

@test "idxsheet: lines that are not idxquery's output are errors with their line number" {
    run idxsheet -d "$EX/motions" <<< $'q\t1\t02_01\twalk\t0.9'
    expect_error 1 "idxsheet: (standard input):1: The line has 5 tab-separated fields, not the 6 of idxquery's output (query rank name label cos angle_deg)."
    run idxsheet -d "$EX/motions" <<< $'q\t1\t02_01\twalk\t0.9\t25\tx'
    expect_error 1 "(standard input):1: The line has more than 6 tab-separated fields"
    run idxsheet -d "$EX/motions" <<< $'q\t1\t02_01\twalk\t0.9\t25\nq\tfirst\t02_01\twalk\t0.9\t25'
    expect_error 1 "idxsheet: (standard input):2: The rank 'first' is not a whole number from 1 up."
    run idxsheet -d "$EX/motions" <<< $'q\t0\t02_01\twalk\t0.9\t25'
    expect_error 1 "The rank '0' is not a whole number from 1 up."
    run idxsheet -d "$EX/motions" <<< $'q\t1\t02_01\twalk\t1.5\t25'
    expect_error 1 "(standard input):1: The cosine '1.5' is not a number between -1 and 1."
    run idxsheet -d "$EX/motions" <<< $'q\t1\t02_01\twalk\t0.9\tnan'
    expect_error 1 "(standard input):1: The angle 'nan' is not a number of degrees between 0 and 180."
    run idxsheet -d "$EX/motions" <<< $'q\t1\t\twalk\t0.9\t25'
    expect_error 1 "(standard input):1: The name field is empty."
    run idxsheet -d "$EX/motions" <<< $'\t1\t02_01\twalk\t0.9\t25'
    expect_error 1 "(standard input):1: The query field is empty."
    # The header is only the header on the first line.
    run idxsheet -d "$EX/motions" <<< $'q\t1\t02_01\twalk\t0.9\t25\nquery\trank\tname\tlabel\tcos\tangle_deg'
    expect_error 1 "(standard input):2: The rank 'rank' is not a whole number from 1 up."
    run idxsheet -d "$EX/motions" -o "$T/bad.html" <<< $'q\t1\t02_01'
    expect_error 1 "idxsheet: (standard input):1:"
    [ ! -e "$T/bad.html" ]
    run idxsheet -d "$EX/motions" "$T/nosuch.tsv"
    expect_error 1 "idxsheet: $T/nosuch.tsv:"
}

@test "idxsheet: an empty answer is a page that says so" {
    idxsheet -d "$EX/motions" < /dev/null > "$T/empty.html"
    parses "$T/empty.html"
    grep -qF '<p class="note">No matches in the input.</p>' "$T/empty.html"
    head -n 1 "$D/08_03.tsv" | idxsheet -d "$EX/motions" > "$T/header.html"
    cmp "$T/empty.html" "$T/header.html"
}

@test "idxsheet: window entries NAME@START-END draw those frames; a query NAME:K draws NAME" {
    printf 'walk:2\t1\t02_01@10-70\twalk\t0.9\t25\nwalk:2\t2\t02_01@0-99999\twalk\t0.8\t36\n' > "$T/w.tsv"
    mkdir -p "$T/q"
    cp "$EX/motions/02_01.bvh.gz" "$T/q/walk.bvh.gz"
    idxsheet -d "$EX/motions" -d "$T/q" -n 3 "$T/w.tsv" > "$T/w.html"
    parses "$T/w.html"
    got=$(xmllint --xpath "(//tr[@class='match'])[1]//*[local-name()='svg'][@class='mocapidx-strip']//@data-frame" "$T/w.html" | tr -dc '0-9 ')
    [ "$got" = " 10 40 69" ]
    [ "$(xmllint --xpath "string(((//tr[@class='match'])[1]//*[local-name()='svg'][@class='mocapidx-strip']//*[local-name()='text'][@class='time'])[3])" "$T/w.html")" = "0.49 s" ]
    grep -qF "02_01.bvh.gz has only " "$T/w.html"
    grep -qF "fewer than the window&#39;s end 99999." "$T/w.html"
    # The query walk:2 is walk's file.
    [ "$(xpath_count "//div[@class='query']//*[local-name()='svg'][@class='mocapidx-strip']" "$T/w.html")" -eq 1 ]
    # A query known only by its number (idxquery without names) is a note.
    idxsheet -d "$EX/motions" "$D/08_03.raw" > "$T/n.html"
    grep -qF '<div class="note">Not found: no 1.bvh or 1.bvh.gz in' "$T/n.html"
}

@test "idxsheet: a file that cannot be read as a BVH motion is a row with the reason" {
    mkdir -p "$T/bad"
    printf 'HIERARCHY\nROOT Hips\n{\n' > "$T/bad/broken.bvh"
    # A skeleton with no canonical joints but the hips.
    printf 'HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.1\n0 0 0\n' > "$T/bad/stub.bvh"
    printf 'q\t1\tbroken\twalk\t0.9\t25\nq\t2\t02_01\twalk\t0.8\t36\nq\t3\tstub\twalk\t0.7\t45\n' > "$T/b.tsv"
    run idxsheet -d "$T/bad" -d "$EX/motions" -o "$T/b.html" "$T/b.tsv"
    expect_status 0
    parses "$T/b.html"
    grep -qF "Cannot draw $T/bad/broken.bvh:" "$T/b.html"
    grep -qF "Cannot draw $T/bad/stub.bvh: The skeleton has no joint for the canonical" "$T/b.html"
    [ "$(xpath_count "//tr[@class='match'][td[@class='name']='02_01']//*[local-name()='svg']" "$T/b.html")" -eq 2 ]
}

@test "idxsheet: -n, --view and --size reach the strips" {
    idxsheet -d "$EX/motions" -d "$EX/queries" -n 4 --view front --size 60x100 "$D/08_03.tsv" > "$T/o.html"
    parses "$T/o.html"
    [ "$(xpath_count "(//tr[@class='match'])[1]//*[local-name()='svg'][@class='mocapidx-strip']//*[local-name()='g'][@class='pose']" "$T/o.html")" -eq 4 ]
    [ "$(xmllint --xpath "string((//*[local-name()='svg'][@class='mocapidx-strip'])[1]/@width)" "$T/o.html")" = 240 ]
    [ "$(xmllint --xpath "string((//*[local-name()='svg'][@class='mocapidx-strip'])[1]/@height)" "$T/o.html")" = 100 ]
    idxsheet -d "$EX/motions" -d "$EX/queries" -n 4 --size 60x100 "$D/08_03.tsv" > "$T/s.html"
    ! cmp -s "$T/o.html" "$T/s.html"
}

@test "idxsheet: a failed write is an error" {
    run idxsheet -d "$EX/motions" -o /dev/full "$D/08_03.tsv"
    expect_error 1 "idxsheet: /dev/full:"
}

@test "idxsheet: chromium renders the sheet, figures in red and blue, not a blank page" {
    command -v chromium >/dev/null || skip "chromium not installed"
    need_python
    idxsheet -d "$EX/motions" -d "$EX/queries" -n 6 "$D/two.tsv" > "$T/sheet.html"
    prof=$(mktemp -d)
    timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --user-data-dir="$prof" --screenshot="$T/sheet.png" --window-size=800,600 \
        "file://$T/sheet.html" >/dev/null 2>&1 || true
    rm -rf "$prof"
    [ -s "$T/sheet.png" ]
    read -r w h colours nonwhite red blue <<< "$("$PY" "$MOCAPIDX_SRCDIR/tests/pngstat.py" "$T/sheet.png")"
    echo "png: $w x $h, $colours colours, $nonwhite not white, $red red, $blue blue" >&2
    [ "$w" -eq 800 ] && [ "$colours" -gt 20 ] && [ "$nonwhite" -gt 5000 ]
    [ "$red" -gt 500 ] && [ "$blue" -gt 500 ]
}

@test "idxsheet: make sheet writes the contact sheet of the bundled queries and redraws the README's pictures" {
    need_path_without_space examples/Makefile
    not_under_valgrind
    make -s -f "$EX/Makefile" BIN="$MOCAPIDX_BUILDDIR/" OUT="$T/out" PICTURES="$T/pictures" sheet
    parses "$T/out/sheet.html"
    [ "$(xpath_count "//section" "$T/out/sheet.html")" -eq 3 ]
    for q in 05_10 08_03 09_06; do
        [ "$(xpath_count "//section/h2/span[.='$q']" "$T/out/sheet.html")" -eq 1 ]
        cmp "$EX/pictures/$q.svg" "$T/pictures/$q.svg"
    done
    [ "$(xpath_count "//*[@class='note']" "$T/out/sheet.html")" -eq 0 ]
    [ "$(xpath_count "//tr[@class='match']" "$T/out/sheet.html")" -eq 15 ]
    # make demo writes it too.
    rm "$T/out/sheet.html"
    run make -s -f "$EX/Makefile" BIN="$MOCAPIDX_BUILDDIR/" OUT="$T/out" demo
    expect_status 0 "open $T/out/sheet.html in a browser"
    parses "$T/out/sheet.html"
}

# page FILE POS: a valid page of one SVG of 300-byte <line .../> elements,
# the "/" of the last one's "/>" at byte POS (from 0).
page() {
    local s v
    s=$'<!DOCTYPE html>\n<html lang="en">\n<head>\n<meta charset="utf-8"/>\n<title>t</title>\n</head>\n<body>\n<svg width="10" height="10">\n'
    v=$(printf '%0300d' 0)
    while [ $(( ${#s} + 640 )) -lt "$2" ]; do s+="<line class=\"$v\"/>"$'\n'; done
    v=$(printf "%0$(( $2 - ${#s} - 14 ))d" 0)
    s+="<line class=\"$v\"/>"$'\n</svg>\n</body>\n</html>\n'
    printf '%s' "$s" > "$1"
}

@test "idxsheet: the tests' page check passes a valid page wherever its bytes fall (a \"/>\" at byte 3999, 7999, ...)" {
    local pos files=()
    for pos in 3998 3999 4000 7999 11999 19999 20479 40959; do
        page "$T/p$pos.html" "$pos"
        [ "$(grep -bo '"/>' "$T/p$pos.html" | tail -n 1 | cut -d: -f1)" -eq $((pos - 1)) ]
        files+=("$T/p$pos.html")
    done
    parses "${files[@]}"
}

@test "idxsheet: the tests' page check fails on a broken page: unclosed tag, bad attribute, mis-nesting, unknown element" {
    printf 'q\t1\t02_01\twalk\t0.9\t25\n' | idxsheet -d "$EX/motions" -o "$T/good.html"
    parses "$T/good.html"
    local what expr msg n=0
    while IFS='|' read -r what expr msg; do
        sed "$expr" "$T/good.html" > "$T/bad.html"
        ! cmp -s "$T/good.html" "$T/bad.html" || { echo "$what: the page is unchanged" >&2; return 1; }
        run parses "$T/bad.html"
        [ "$status" -ne 0 ] || { echo "$what: the broken page passes" >&2; return 1; }
        [[ "$output" == *"$msg"* ]] || { echo "$what: no '$msg' in: $output" >&2; return 1; }
        n=$((n + 1))
    done <<'CASES'
unclosed element|s#</em>##|Opening and ending tag mismatch
unquoted attribute|s#<p class="legend">#<p class=legend>#|AttValue: " or ' expected
no space between attributes|s#<p class="legend">#<p class="legend"id="x">#|attributes construct error
an entity XML lacks|s#contact sheet</h1>#contact\&nbsp;sheet</h1>#|Entity 'nbsp' not defined
a duplicate attribute|s#<p class="legend">#<p class="legend" CLASS="x">#|HTML5 parse error: Dropped duplicate attribute
an attribute HTML5 lower-cases|s#<p class="legend">#<p Class="legend">#|XML has <p Class="legend">, HTML5 has <p class="legend">
an SVG attribute's case|s#viewBox=#viewbox=#|an HTML5 parser builds another tree
no doctype|1d|Expected DOCTYPE
an HTML4 doctype|1s#.*#<!DOCTYPE HTML PUBLIC "-//W3C//DTD HTML 4.01//EN" "http://www.w3.org/TR/html4/strict.dtd">#|Erroneous DOCTYPE
a self-closed div|s#<td class="num">1</td>#<td class="num"><div/></td>#|Trailing solidus not allowed on element div
a self-closed title|s#<title>mocapidx contact sheet</title>#<title/>#|Trailing solidus not allowed on element title
a div in a p|s#<p class="legend">\(.*\)</p>#<p class="legend"><div>\1</div></p>#|Unexpected end tag (p)
a second body|s#</body>#</body><body></body>#|Unexpected start tag token (body) in the after body phase
a table row outside tbody|s#</\{0,1\}tbody>##g|after </thead>, XML has <tr class="match">, HTML5 has <tbody>
an HTML element in SVG|0,/<g class="pose/s#<g class="pose#<p/><g class="pose#|Element p not allowed in a non-html context
an unknown HTML element|s#<em>play</em>#<emph>play</emph>#|<emph> is not an element of HTML
an unknown SVG element|s#<rect #<rectangle #|<rectangle> is not an element of SVG
no charset|/<meta charset/d|read as windows-1252, not utf-8
CASES
    [ "$n" -eq 18 ]
}
