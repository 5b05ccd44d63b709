#!/usr/bin/env bash
# The install test (ctest label "packaging"), one step per ctest test:
#   packaging_test.sh STEP BUILD_DIR SOURCE_DIR WORK VERSION APP_ID
#   deb       cpack -G "DEB;TGZ" into WORK/pkg; the .deb's name, control fields and file list
#             (packaging/check_install.sh on `dpkg-deb -x` into WORK/root); the tarball holds
#             the same files
#   run       from an unrelated working folder, the unpacked maxq-cli copies the installed
#             example (maxq-cli example) and runs it: batch of both files, analyze, simulate; the
#             results equal the build tree's maxq-cli on its own copy; --version of both
#             programs (maxq offscreen); the man pages list every verb of maxq-cli --help
#   readonly  the unpacked maxq-cli on the installed (read-only) example folder, and on a
#             read-only copy of it, writes nothing there and says to copy the example first
#   validate  desktop-file-validate, appstreamcli validate --no-net, the MIME XML (xmllint and
#             update-mime-database into a scratch folder), man pages without groff warnings
#   lintian   lintian on the .deb: no errors; every warning left is explained in packaging/README.md
#   broken    check_install.sh fails on an incomplete tree, naming what is missing
set -euo pipefail
STEP=$1 BUILD=$(realpath "$2") SRC=$(realpath "$3") WORK=$4 VERSION=$5 APP_ID=$6
DEB=$WORK/pkg/maxq_${VERSION}_amd64.deb
TGZ=$WORK/pkg/maxq_${VERSION}_amd64.tar.gz
ROOT=$WORK/root
fail() { echo "packaging_test $STEP: FAIL: $*" >&2; exit 1; }

case "$STEP" in
deb)
  rm -rf "$WORK"; mkdir -p "$WORK/pkg"
  start=$(date +%s)
  (cd "$BUILD" && cpack --config CPackConfig.cmake -G "DEB;TGZ" -B "$WORK/pkg" >"$WORK/cpack.log" 2>&1) ||
    { cat "$WORK/cpack.log" >&2; fail "cpack failed"; }
  echo "cpack: $(( $(date +%s) - start )) s"
  [ -f "$DEB" ] || fail "no $DEB (cpack wrote: $(ls "$WORK/pkg"))"
  [ -f "$TGZ" ] || fail "no $TGZ (cpack wrote: $(ls "$WORK/pkg"))"
  dpkg-deb -I "$DEB" | tee "$WORK/control.txt"
  for field in "Package: maxq" "Version: $VERSION" "Architecture: amd64" "Section: science" "Maintainer: " \
               "Description: launch-vehicle flight-control analysis workbench" "Depends: .*libqt6widgets6" \
               "Depends: .*libsundials" "Depends: .*libqcustomplot"; do
    grep -q "^ *$field" "$WORK/control.txt" || fail "control field '$field' missing from $DEB"
  done
  dpkg-deb -c "$DEB" > "$WORK/deb-contents.txt"
  dpkg-deb -x "$DEB" "$ROOT"
  bash "$SRC/packaging/check_install.sh" "$ROOT" "$APP_ID"
  # the tarball: the same files under its top folder
  mkdir -p "$WORK/tgz" && tar -xzf "$TGZ" -C "$WORK/tgz"
  top=$WORK/tgz/maxq_${VERSION}_amd64
  diff <(cd "$ROOT" && find . -type f | sort) <(cd "$top" && find . -type f | sort) ||
    fail "the tarball's files differ from the .deb's"
  echo "deb: $(grep -c '^-' "$WORK/deb-contents.txt") files, $(du -k "$DEB" | cut -f1) KiB"
  ;;

run)
  [ -d "$ROOT" ] || fail "no unpacked package at $ROOT (run the deb step first)"
  CLI=$ROOT/usr/bin/maxq-cli
  EXPECT_VERSION="maxq-cli $VERSION"
  [ "$("$CLI" --version)" = "$EXPECT_VERSION" ] || fail "maxq-cli --version says '$("$CLI" --version)', not '$EXPECT_VERSION'"
  gui=$(QT_QPA_PLATFORM=offscreen "$ROOT/usr/bin/maxq" --version)
  [ "$gui" = "MaxQ $VERSION" ] || fail "maxq --version says '$gui', not 'MaxQ $VERSION'"
  # the man page lists every verb the program knows
  verbs=$("$CLI" --help | sed -n '/^verbs:/,/^$/s/^  \([a-z-]*\)  .*/\1/p')
  [ -n "$verbs" ] || fail "no verbs in maxq-cli --help"
  man=$(zcat "$ROOT/usr/share/man/man1/maxq-cli.1.gz")
  for v in $verbs; do
    grep -q "^\.B ${v//-/\\\\-}\$" <<<"$man" || fail "maxq-cli(1) does not list the verb '$v' of maxq-cli --help"
  done
  for o in --project --scene --version; do
    zcat "$ROOT/usr/share/man/man1/maxq.1.gz" | grep -q -- "${o//-/\\\\-}" || fail "maxq(1) does not list $o"
  done
  # both programs on their own copy of the example, from unrelated working folders
  runs=$WORK/runs; rm -rf "$runs"; mkdir -p "$runs/installed" "$runs/build" "$runs/cwd"
  one() {  # one CLI DEST
    local cli=$1 dest=$2 ex=$2/multi-engine-rlb
    (cd "$runs/cwd" && "$cli" example "$dest" >/dev/null) || fail "$cli example $dest failed"
    (cd "$runs/cwd" &&
      "$cli" batch "$ex/Multi-Eng-RLB.Inp" --overwrite --quiet &&
      "$cli" batch "$ex/Eng-Out-RLB.Inp" --overwrite --quiet &&
      QT_QPA_PLATFORM=offscreen "$cli" analyze "$ex" --out "$ex/analysis" >/dev/null &&
      "$cli" simulate "$ex/Eng-Out-RLB.Inp" --csv "$ex/simulate_engine_out.csv" \
        --dataset "Engine 9 Failure at 8 sec, 30 ft/s Wind Shear, Attitude Command (-2, 2, 2) deg" >/dev/null) ||
      fail "$cli: the example run failed in $ex"
  }
  start=$(date +%s)
  one "$CLI" "$runs/installed"
  one "$BUILD/bin/maxq-cli" "$runs/build"
  echo "two example runs: $(( $(date +%s) - start )) s"
  [ -z "$(ls -A "$runs/cwd")" ] || fail "the runs wrote into the working folder: $(ls -A "$runs/cwd")"
  a=$runs/installed/multi-engine-rlb b=$runs/build/multi-engine-rlb
  for f in Multi-Eng-RLB.Qdr Eng-Out-RLB.Qdr sim_nominal.csv sim_engine_out.csv simulate_engine_out.csv \
           analysis/report.json; do
    [ -s "$a/$f" ] || fail "the installed maxq-cli wrote no $f"
  done
  # every result equal, except text that names the folder of the run
  diff -r -q "$a" "$b" > "$runs/diff.txt" || true
  while read -r line; do
    case "$line" in
      Files*differ) f=$(sed 's/^Files \(.*\) and .*/\1/' <<<"$line")
        rel=${f#"$a/"}
        if ! diff <(sed "s|$a|DIR|g" "$a/$rel") <(sed "s|$b|DIR|g" "$b/$rel") >/dev/null; then
          fail "the installed maxq-cli's $rel differs from the build tree's"
        fi ;;
      *) fail "$line" ;;
    esac
  done < "$runs/diff.txt"
  echo "run: $(cd "$a" && find . -type f | wc -l) result files equal to the build tree's"
  ;;

readonly)
  [ -d "$ROOT" ] || fail "no unpacked package at $ROOT"
  CLI=$ROOT/usr/bin/maxq-cli
  EX=$ROOT/usr/share/maxq/examples/multi-engine-rlb
  ro=$WORK/readonly; rm -rf "$ro"; mkdir -p "$ro/cwd"
  cp -r "$EX" "$ro/copy" && chmod -R a-w "$ro/copy"
  trap 'chmod -R u+w "$ro"' EXIT
  check() {  # check DIR WORDS
    local dir=$1 words=$2 before after out rc
    before=$(cd "$dir" && find . -printf '%p %s %T@\n' | sort)
    for cmd in "batch $dir/Multi-Eng-RLB.Inp --overwrite" "analyze $dir --out $dir/analysis" \
               "simulate $dir/Multi-Eng-RLB.Inp --dataset X --csv $dir/x.csv" "import $dir/x.Qdr --matrix K --ascii $dir/README.md" \
               "example $dir"; do
      rc=0; out=$(cd "$ro/cwd" && $CLI $cmd 2>&1) || rc=$?
      [ $rc -eq 1 ] || fail "maxq-cli $cmd: exit $rc, not 1: $out"
      grep -q -- "$words" <<<"$out" || fail "maxq-cli $cmd does not say '$words': $out"
      grep -q "maxq-cli example DIR" <<<"$out" || fail "maxq-cli $cmd does not say how to copy the example: $out"
      echo "maxq-cli ${cmd%% *}: $out"
    done
    after=$(cd "$dir" && find . -printf '%p %s %T@\n' | sort)
    [ "$before" = "$after" ] || fail "maxq-cli wrote into $dir: $(diff <(echo "$before") <(echo "$after"))"
  }
  check "$EX" "installed example folder, which is read-only; nothing was written"
  check "$ro/copy" "the folder is read-only; nothing was written"
  [ -z "$(ls -A "$ro/cwd")" ] || fail "maxq-cli wrote into the working folder"
  ;;

validate)
  [ -d "$ROOT" ] || fail "no unpacked package at $ROOT"
  S=$ROOT/usr/share
  desktop-file-validate "$S/applications/$APP_ID.desktop" || fail "desktop-file-validate"
  appstreamcli validate --no-net --explain "$S/metainfo/$APP_ID.metainfo.xml" || fail "appstreamcli validate"
  xmllint --noout "$S/mime/packages/maxq.xml" || fail "xmllint maxq.xml"
  mime=$WORK/mime; rm -rf "$mime"; mkdir -p "$mime/packages"
  cp "$S/mime/packages/maxq.xml" "$mime/packages/"
  update-mime-database "$mime" 2>&1 | tee "$WORK/mime.log"
  ! grep -qi "error\|warning\|invalid" "$WORK/mime.log" || fail "update-mime-database complained"
  # globs2 keeps case-insensitive globs in lower case and marks the case-sensitive one ":cs"
  for g in "application/x-maxq-input:*.inp" "application/x-maxq-systems:*.qdr" "application/x-maxq-modal:*.Mod:cs"; do
    grep -qF ":$g" "$mime/globs2" || fail "no glob $g in the MIME database built from maxq.xml"
  done
  for t in application/x-maxq-input application/x-maxq-systems application/x-maxq-modal; do
    grep -q "MimeType=.*$t;" "$S/applications/$APP_ID.desktop" || fail "the desktop entry does not open $t"
    grep -q "<mediatype>$t</mediatype>" "$S/metainfo/$APP_ID.metainfo.xml" || fail "the metainfo does not provide $t"
  done
  grep -q "^Categories=Science;Engineering;" "$S/applications/$APP_ID.desktop" || fail "Categories"
  for m in maxq maxq-cli; do
    w=$(LC_ALL=C.UTF-8 MANROFFSEQ='' MANWIDTH=80 man --warnings -E UTF-8 -l "$S/man/man1/$m.1.gz" 2>&1 >/dev/null)
    [ -z "$w" ] || fail "man $m: $w"
  done
  bash -n "$S/bash-completion/completions/maxq-cli" || fail "bash completion syntax"
  # the completion offers exactly the verbs of the installed maxq-cli --help, and a verb's options
  comp() { PATH=$ROOT/usr/bin:$PATH bash -c 'source "$0"; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _maxq_cli;
    printf "%s\n" "${COMPREPLY[@]}"' "$S/bash-completion/completions/maxq-cli" "$@" | sort | tr '\n' ' '; }
  verbs=$( ("$ROOT/usr/bin/maxq-cli" --help | sed -n '/^verbs:/,/^$/s/^  \([a-z-]*\)  .*/\1/p'; echo --help; echo --version) |
    sort | tr '\n' ' ')
  [ "$(comp maxq-cli "")" = "$verbs" ] || fail "bash completion offers '$(comp maxq-cli "")', not the verbs '$verbs'"
  [ "$(comp maxq-cli batch --ov)" = "--overwrite " ] || fail "bash completion of 'batch --ov': '$(comp maxq-cli batch --ov)'"
  echo "validate: desktop entry, metainfo, MIME types, man pages, completion"
  ;;

lintian)
  [ -f "$DEB" ] || fail "no $DEB"
  rc=0; lintian --tag-display-limit 0 "$DEB" > "$WORK/lintian.txt" 2>&1 || rc=$?
  cat "$WORK/lintian.txt"
  ! grep -q '^E: ' "$WORK/lintian.txt" || fail "lintian reports errors"
  # lintian exits non-zero only for errors (or when it cannot run at all)
  [ $rc -eq 0 ] || grep -q '^[WIP]: ' "$WORK/lintian.txt" || fail "lintian exit $rc"
  for tag in $(sed -n 's/^W: maxq[^:]*: \([a-z0-9-]*\).*/\1/p' "$WORK/lintian.txt" | sort -u); do
    grep -q "\`$tag\`" "$SRC/packaging/README.md" || fail "lintian warning '$tag' is not explained in packaging/README.md"
  done
  echo "lintian: $(grep -c '^E: ' "$WORK/lintian.txt") errors, $(grep -c '^W: ' "$WORK/lintian.txt") warnings"
  ;;

broken)
  [ -d "$ROOT" ] || fail "no unpacked package at $ROOT"
  b=$WORK/broken; rm -rf "$b"; cp -a "$ROOT" "$b"
  rm -r "$b/usr/share/maxq/examples"
  rm "$b/usr/share/man/man1/maxq-cli.1.gz"
  touch "$b/usr/share/stray.txt"
  rc=0; out=$(bash "$SRC/packaging/check_install.sh" "$b" "$APP_ID" 2>&1) || rc=$?
  echo "$out"
  [ $rc -eq 1 ] || fail "check_install.sh passed an incomplete tree (exit $rc)"
  for want in "missing from $b: usr/share/maxq/examples/multi-engine-rlb/Multi-Eng-RLB.Inp" \
              "missing from $b: usr/share/maxq/examples/multi-engine-rlb/Eng-Out-RLB.Inp" \
              "missing from $b: usr/share/man/man1/maxq-cli.1.gz (man page maxq-cli(1))" \
              "unexpected file in $b: usr/share/stray.txt"; do
    grep -qF "$want" <<<"$out" || fail "check_install.sh does not say '$want'"
  done
  ;;
*) fail "unknown step" ;;
esac
