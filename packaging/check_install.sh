#!/usr/bin/env bash
# Checks an unpacked MaxQ install tree (dpkg-deb -x PKG ROOT, or the tarball's top folder):
#   packaging/check_install.sh ROOT [APP_ID]
# Every file the package must hold is there (executables executable), and nothing else is: no
# file outside the folders MaxQ owns, no run outputs in the bundled example. Each problem is one
# line naming the path and what it is for; exit 1 when there is any.
set -uo pipefail
ROOT=${1:?usage: check_install.sh ROOT [APP_ID]}
APP_ID=${2:-org.example.maxq}
P=usr
problems=0
need() {  # need PATH WHAT [x]
  if [ ! -f "$ROOT/$1" ]; then
    echo "check_install: missing from $ROOT: $1 ($2)" >&2; problems=$((problems + 1))
  elif [ "${3:-}" = x ] && [ ! -x "$ROOT/$1" ]; then
    echo "check_install: not executable in $ROOT: $1 ($2)" >&2; problems=$((problems + 1))
  fi
}
need $P/bin/maxq "the workbench" x
need $P/bin/maxq-cli "the command line" x
need $P/lib/maxq/plugins/maxq_render_plugin.so "the plot render plugin that maxq-cli plot/analyze load"
EX=$P/share/maxq/examples/multi-engine-rlb
need $EX/Multi-Eng-RLB.Inp "the bundled example, nominal input file"
need $EX/Eng-Out-RLB.Inp "the bundled example, engine-out input file"
need $EX/README.md "the bundled example's README"
need $EX/Sweeps-RLB.Inp "the bundled example's sweep datasets"
FX=$P/share/maxq/examples/multi-engine-rlb-flex
need $FX/Multi-Eng-RLB-Flex.Inp "the flexible example, nominal input file"
need $FX/Eng-Out-RLB-Flex.Inp "the flexible example, engine-out input file"
need $FX/Multi-Eng-RLB-Flex.Mod "the flexible example's modal data"
need $FX/README.md "the flexible example's README"
DOC=$P/share/doc/maxq
need $DOC/copyright "the licence"
need $DOC/changelog.gz "the Debian changelog"
need $DOC/README.md "the README"
for d in cli gui file-formats example-multi-engine model analysis simulation performance; do
  need $DOC/$d.md "documentation"
done
need $DOC/screenshots/main_window.png "the screenshot the metainfo names"
need $P/share/man/man1/maxq.1.gz "man page maxq(1)"
need $P/share/man/man1/maxq-cli.1.gz "man page maxq-cli(1)"
need $P/share/bash-completion/completions/maxq-cli "bash completion"
need $P/share/applications/$APP_ID.desktop "the desktop entry"
need $P/share/metainfo/$APP_ID.metainfo.xml "the AppStream metainfo"
need $P/share/icons/hicolor/scalable/apps/maxq.svg "the icon"
need $P/share/mime/packages/maxq.xml "the MIME types"

# Nothing else: every file lies in a folder MaxQ owns, and the example holds inputs only.
while IFS= read -r f; do
  case "$f" in
    $P/bin/maxq | $P/bin/maxq-cli) ;;
    $P/lib/maxq/plugins/maxq_render_plugin.so) ;;
    $EX/*.Inp | $EX/README.md) ;;
    $FX/*.Inp | $FX/*.Mod | $FX/README.md) ;;
    $DOC/*) ;;
    $P/share/man/man1/maxq.1.gz | $P/share/man/man1/maxq-cli.1.gz) ;;
    $P/share/bash-completion/completions/maxq-cli) ;;
    $P/share/applications/$APP_ID.desktop | $P/share/metainfo/$APP_ID.metainfo.xml) ;;
    $P/share/icons/hicolor/scalable/apps/maxq.svg | $P/share/mime/packages/maxq.xml) ;;
    *) echo "check_install: unexpected file in $ROOT: $f" >&2; problems=$((problems + 1)) ;;
  esac
done < <(cd "$ROOT" && find . -type f -o -type l | sed 's|^\./||' | sort)

if [ "$problems" -ne 0 ]; then
  echo "check_install: $ROOT: $problems problem(s)" >&2
  exit 1
fi
echo "check_install: $ROOT: complete"
