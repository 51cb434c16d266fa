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

# A page must be well-formed XML (the page is polyglot) and parse as HTML
# with no error but libxml2's HTML4 table not knowing HTML5 and SVG tags.
parses() {
  xmllint --noout "$1"
  local errs
  errs=$(xmllint --html --noout "$1" 2>&1 | grep 'error' | grep -v 'Tag [a-z]* invalid' || true)
  [ -z "$errs" ] || { echo "$errs" >&2; return 1; }
}

# count XPATH FILE
count() {
  xmllint --xpath "count($1)" "$2"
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
    n=$(count "//tr[td[@class='name']='$name'][td[@class='label']='$label'][td[1]='$rank']" "$T/sheet.html")
    [ "$n" -ge 1 ] || { echo "no row for $q $rank $name" >&2; exit 1; }
  done
  [ "$(count "//tr[@class='match']" "$T/sheet.html")" -eq "$(sed 1d "$D/two.tsv" | wc -l)" ]
  # Two queries, two sections, each with its query drawn on top.
  [ "$(count "//section" "$T/sheet.html")" -eq 2 ]
  [ "$(count "//section[1]/h2/span[.='08_03']" "$T/sheet.html")" -eq 1 ]
  [ "$(count "//section[2]/h2/span[.='09_06']" "$T/sheet.html")" -eq 1 ]
  [ "$(count "//div[@class='query']//*[local-name()='svg'][@class='mocapidx-strip']" "$T/sheet.html")" -eq 2 ]
  # A strip of 8 poses and an animation per match; no note.
  [ "$(count "//tr[@class='match']//*[local-name()='svg'][@class='mocapidx-strip']" "$T/sheet.html")" -eq 6 ]
  [ "$(count "//tr[@class='match']//*[local-name()='svg'][@class='mocapidx-animation']" "$T/sheet.html")" -eq 6 ]
  [ "$(count "(//tr[@class='match'])[1]//*[local-name()='g'][@class='pose']" "$T/sheet.html")" -eq 8 ]
  [ "$(count "//*[@class='note']" "$T/sheet.html")" -eq 0 ]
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
  [ "$(count "//tr[@class='match']" "$T/m.html")" -eq 5 ]
  [ "$(count "//tr[@class='match'][td[@class='name']='02_01']//*[local-name()='svg']" "$T/m.html")" -eq 2 ]
  grep -qF "Not found: no nosuch.bvh or nosuch.bvh.gz in $EX/motions." "$T/m.html"
  grep -qF "Not looked up: the name &#39;../motions/02_01&#39; holds &#39;/&#39; or &#39;..&#39;." "$T/m.html"
  grep -qF "the name &#39;sub/02_01&#39; holds" "$T/m.html"
  grep -qF "the name &#39;..&#39; holds" "$T/m.html"
  [ "$(count "//td[@class='note']" "$T/m.html")" -eq 4 ]
  # The query "q" is not found either: a note in its place.
  [ "$(count "//div[@class='query']/div[@class='note']" "$T/m.html")" -eq 1 ]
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
  [ "$(count "//tr[@class='match'][td[@class='name']='walk']//*[local-name()='svg']" "$T/l.html")" -eq 2 ]
  [ "$(count "//tr[@class='match'][td[@class='name']='02_03']//*[local-name()='svg']" "$T/l.html")" -eq 2 ]
  grep -qF "Not found: no 05_03.bvh or 05_03.bvh.gz in no directory nor the list." "$T/l.html"
  # The list first, then the directories.
  idxsheet -l "$T/list" -d "$EX/motions" "$T/l.tsv" > "$T/l2.html"
  [ "$(count "//tr[@class='match'][td[@class='name']='05_03']//*[local-name()='svg']" "$T/l2.html")" -eq 2 ]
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
  [ "$(count "//div[@class='query']//*[local-name()='svg'][@class='mocapidx-strip']" "$T/w.html")" -eq 1 ]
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
  [ "$(count "//tr[@class='match'][td[@class='name']='02_01']//*[local-name()='svg']" "$T/b.html")" -eq 2 ]
}

@test "idxsheet: -n, --view and --size reach the strips" {
  idxsheet -d "$EX/motions" -d "$EX/queries" -n 4 --view front --size 60x100 "$D/08_03.tsv" > "$T/o.html"
  parses "$T/o.html"
  [ "$(count "(//tr[@class='match'])[1]//*[local-name()='svg'][@class='mocapidx-strip']//*[local-name()='g'][@class='pose']" "$T/o.html")" -eq 4 ]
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
  not_under_valgrind
  make -s -f "$EX/Makefile" BIN="$MOCAPIDX_BUILDDIR/" OUT="$T/out" PICTURES="$T/pictures" sheet
  parses "$T/out/sheet.html"
  [ "$(count "//section" "$T/out/sheet.html")" -eq 3 ]
  for q in 05_10 08_03 09_06; do
    [ "$(count "//section/h2/span[.='$q']" "$T/out/sheet.html")" -eq 1 ]
    cmp "$EX/pictures/$q.svg" "$T/pictures/$q.svg"
  done
  [ "$(count "//*[@class='note']" "$T/out/sheet.html")" -eq 0 ]
  [ "$(count "//tr[@class='match']" "$T/out/sheet.html")" -eq 15 ]
  # make demo writes it too.
  rm "$T/out/sheet.html"
  run make -s -f "$EX/Makefile" BIN="$MOCAPIDX_BUILDDIR/" OUT="$T/out" demo
  expect_status 0 "open $T/out/sheet.html in a browser"
  parses "$T/out/sheet.html"
}
