#!/usr/bin/env bash
# What an installed tool is expected to do, tried on the dca binary: --version
# answers without a verb; the bash completion of 'dca completion bash' offers
# the verbs, a verb's flags, an option's choices and files; the man page of
# 'dca man' has a section for every verb and every flag that --help lists, and
# renders without warnings (where groff or man is installed).
#   tests/cli_conventions_test.sh DCA
set -uo pipefail
dca=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0 failed=0

pass() { passed=$((passed + 1)); }
fail() {
  failed=$((failed + 1))
  printf 'FAIL: %s\n  expected: %s\n  got:      %s\n' "$1" "$2" "$3"
}
# check WHAT EXPECTED GOT: passes when they are equal.
check() { if [[ $2 == "$3" ]]; then pass; else fail "$1" "$2" "$3"; fi; }
# check_has WHAT WORD LIST: passes when WORD is one of the lines of LIST.
check_has() {
  if grep -qxF -- "$2" <<< "$3"; then pass; else fail "$1" "$2 among them" "$(tr "\n" " " <<< "$3")"; fi
}

# --- dca --version -----------------------------------------------------------
version=$("$dca" --version 2>&1)
check "dca --version exits 0" 0 $?
re='^dca [0-9]+\.[0-9]+\.[0-9]+ \(physics version [0-9]+, git ([0-9a-f]{7,40}(-dirty)?|unknown), [A-Za-z]+\)$'
if [[ $version =~ $re ]]; then pass; else
  fail "dca --version: one line, version, physics version, git hash, build type" \
    "dca X.Y.Z (physics version N, git HASH, BUILDTYPE)" "$version"
fi

# --- dca completion bash -----------------------------------------------------
"$dca" completion bash > "$tmp/dca.bash"
check "dca completion bash exits 0" 0 $?
"$dca" completion fish > /dev/null 2>&1
rc=$?
if ((rc != 0)); then pass; else fail "dca completion fish is refused" "a non-zero exit" "$rc"; fi
registered=$(bash --norc --noprofile -c 'source "$1" && complete -p dca' _ "$tmp/dca.bash" 2>&1)
check "the script sources cleanly and registers a completion for dca" "complete -F _dca dca" \
  "$registered"

# completions WORD...: COMPREPLY, one per line, for the command line WORD...
# with the cursor at the end of the last word (empty: a new word).
completions() {
  bash --norc --noprofile -c '
    source "$1"; shift
    COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); COMP_LINE="$*"; COMP_POINT=${#COMP_LINE}
    _dca
    printf "%s\n" "${COMPREPLY[@]}"' _ "$tmp/dca.bash" "$@"
}

check "dca st<TAB>" study "$(completions dca st)"
study_opts=$(completions dca study --)
check_has "dca study --<TAB>" --db "$study_opts"
check_has "dca study --<TAB>" --plan "$study_opts"
check_has "dca study --db x.db --<TAB> (an option's value skipped)" --jobs \
  "$(completions dca study --db x.db --)"
check "dca calibrate c<TAB>" contact-angle "$(completions dca calibrate c)"
check_has "dca calibrate contact-angle --<TAB>" --geometry \
  "$(completions dca calibrate contact-angle --)"
check "dca calibrate contact-angle --geometry <TAB>" "$(printf 'sessile\ntube')" \
  "$(completions dca calibrate contact-angle --geometry '')"
check "dca completion <TAB>" bash "$(completions dca completion '')"

mkdir -p "$tmp/files/scenes_dir"
touch "$tmp/files/scene.json"
check "dca run sc<TAB> (a file)" "$(printf 'scene.json\nscenes_dir')" \
  "$(cd "$tmp/files" && completions dca run sc | sort)"
check "dca run -q sc<TAB> (after a flag)" "$(printf 'scene.json\nscenes_dir')" \
  "$(cd "$tmp/files" && completions dca run -q sc | sort)"
check "dca selftest --scenes sc<TAB> (folders only)" scenes_dir \
  "$(cd "$tmp/files" && completions dca selftest --scenes sc)"
check "dca study --threads <TAB> (a number: nothing)" "" "$(completions dca study --threads '')"

# Every verb --help lists is offered after 'dca ', and none else.
verbs() { "$1" "${@:2}" --help | sed -n '/^Subcommands:/,$p' | sed -n 's/^  \([a-z][a-z0-9-]*\) .*/\1/p'; }
check "dca <TAB>: the verbs of dca --help" "$(verbs "$dca" | sort)" "$(completions dca '' | sort)"

# --- dca man -----------------------------------------------------------------
"$dca" man > "$tmp/dca.1"
check "dca man exits 0" 0 $?
check "dca man starts with .TH" ".TH DCA 1" "$(head -1 "$tmp/dca.1" | cut -d' ' -f1-3)"
for s in NAME SYNOPSIS DESCRIPTION "EXIT STATUS" "SEE ALSO"; do
  check_has "dca man has .SH $s" ".SH $s" "$(grep '^\.SH' "$tmp/dca.1")"
done

# section VERB...: the man page's .SS section of that verb, up to the next one.
section() {
  local head=".SS $*"
  head=${head//-/\\-} awk '$0 == ENVIRON["head"] { on = 1; next } /^\.S[SH]/ { on = 0 } on' \
    "$tmp/dca.1"
}
# Each verb (and each verb of a verb, as calibrate's) with every long option
# its --help lists.
check_verb() {
  local text opt sub
  text=$(section "$@")
  if [[ -z $text ]]; then
    fail "dca man has a section for '$*'" ".SS $*" "no such section"
    return
  fi
  pass
  for opt in $("$dca" "$@" --help | grep -oE '^  (-[A-Za-z],)?--[A-Za-z0-9-]+' |
    sed 's/.*,//; s/^ *//'); do
    if grep -qF -- "\\fB${opt//-/\\-}\\fR" <<< "$text"; then pass; else
      fail "dca man's section '$*' has $opt" "\\fB${opt//-/\\-}\\fR" "not there"
    fi
  done
  for sub in $(verbs "$dca" "$@"); do check_verb "$@" "$sub"; done
}
for v in $(verbs "$dca"); do check_verb "$v"; done

if command -v groff > /dev/null; then
  warnings=$(LC_ALL=C.UTF-8 groff -man -Tutf8 -ww -z "$tmp/dca.1" 2>&1)
  check "groff -man -ww renders dca man without warnings" "" "$warnings"
elif command -v man > /dev/null; then
  warnings=$(man --warnings -l "$tmp/dca.1" 2>&1 > /dev/null)
  check "man --warnings renders dca man without warnings" "" "$warnings"
else
  echo "skipped: rendering the man page (neither groff nor man is installed)"
fi

echo "$passed passed, $failed failed"
((failed == 0))
